"""The closed-form path in its fastest form, for many states of one layout."""

from __future__ import annotations

import shutil

import casadi as ca

from ..model.layout import Layout

FORWARD_POINTS = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "spindle_point",
                  "wheel_centre")


def compiler_available() -> bool:
    return shutil.which("gcc") is not None


def jit_options(jit: bool = True) -> dict:
    """CasADi's options for a function JIT-compiled at -O3 (none without a C compiler)."""
    if jit and compiler_available():
        return {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O3"], "verbose": False}}
    return {}


def folded_states_function(name: str, layout: Layout, rows, n: int, jit: bool = True,
                           threads: int = 2) -> ca.Function:
    """``rows(p, q, x_rs)`` (a function of the layout's parameter vector and one state of its
    mechanism) in its fastest form, for many states of one layout: the layout's numbers folded
    into the expressions, JIT-compiled where a C compiler is present, mapped over ``n`` states
    on ``threads`` threads: (q, x_rs) rows → the rows."""
    q, rack = ca.SX.sym("q", layout.mechanism.n_states), ca.SX.sym("rack")
    base = ca.Function(name, [q, rack], [rows(ca.DM(layout.params()), q, rack)],
                       {"cse": True} | jit_options(jit))
    return base.map(n, "thread", threads) if threads > 1 else base.map(n)


def forward_function(layout: Layout, n: int, jit: bool = True, threads: int = 2) -> ca.Function:
    """The closed-form path for one layout: (θ_L, x_rs) rows → the moving points.

    The layout's numbers are folded into the model's expressions (so the hardpoint-only part is
    computed once, not per state), the result is JIT-compiled when a C compiler is present,
    and mapped over ``n`` states on ``threads`` threads.  Output: 15 × n, the points of
    ``FORWARD_POINTS`` stacked.
    """
    mech = layout.mechanism
    p, _, rack = mech.symbols()
    theta_l = ca.SX.sym(mech.driving)
    q, _ = mech.closed_form(p, theta_l, rack)
    st = mech.state(p, q, rack)
    points = ca.vertcat(*[getattr(st, name) for name in FORWARD_POINTS])
    folded = ca.substitute(points, p, ca.DM(layout.params()))
    base = ca.Function("forward", [theta_l, rack], [folded], jit_options(jit))
    return base.map(n, "thread", threads) if threads > 1 else base.map(n)
