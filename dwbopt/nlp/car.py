"""The whole car's design NLP: both axles' NLPs side by side, the car's free rates, and the car
quantities as rows and targets.

``x = [x_front; x_rear; z]``: each axle problem's own variables (its free coordinates and states,
:mod:`dwbopt.nlp.transcription`) and ``z`` the car's free rates
(:data:`~dwbopt.problem.car_problem.CAR_RATES`).  The rows of g are the front's, the rear's,
then one per car constraint, and with a Pareto pair the ε row last (each axle's own ε row is
gathered into it); the objective is both axles' plus Σ weight·(value − target)² over the car
targets.  The car quantities
(:func:`dwbopt.characteristics.car.car_exprs`, the analysis' own expressions) are taken at each
axle's design point from that point's states, so they couple only the two axles' free
coordinates, their design states and ``z``: one small SX function, :func:`car_model`.

Two assemblies, as for an axle: ``expanded`` composes the axles' expanded NLPs and the car model
and lets CasADi differentiate the whole; ``structured`` takes each axle's structured derivatives
(block-diagonal in the car's Jacobian and Hessian) and adds the car model's own, differentiated
once over the few variables it reads.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from ..analysis.car import car_parameters, car_values
from ..characteristics.car import CAR_INPUTS, CAR_PARAMETERS, car_exprs
from ..characteristics.catalogue import CAR_QUANTITY_NAMES
from ..characteristics.corner import characteristic_exprs
from ..model.car import CAR_AXLES
from ..model.parameters import CORNER
from ..problem.car_problem import CarProblem, design_point
from .compliance import compliance_exprs
from .expanded import transcribe_expanded
from .structured import transcribe
from .transcription import Transcription, free_map, nlp_mechanism


def car_model(problem: CarProblem, between: tuple[str, str] | None = None) -> ca.Function:
    """``(v, base_front, base_rear, d) → (g, f, values)``: the car constraints' rows (and with
    ``between = (A, B)`` the car targets of group B, the car's share of the ε row, last), the
    other car targets' share of the objective and every car quantity, from ``v`` = [the front's
    free coordinates; its design-point states; the rear's; the car's free rates], each axle's
    base parameter vector and ``d`` the :data:`CAR_PARAMETERS` (a free rate's entry is
    ``z``'s)."""
    parts, inputs, bases = [], {}, []
    for axle in CAR_AXLES:
        sub = problem.axle(axle)
        mech = nlp_mechanism(sub)
        pf = ca.SX.sym(f"{axle}_pf", len(sub.free))
        q = ca.SX.sym(f"{axle}_q", mech.n_states)
        base = ca.SX.sym(f"{axle}_base", CORNER.size)
        keep, select = free_map(sub)
        p = base * ca.DM(keep) + ca.DM(select) @ pf
        exprs = characteristic_exprs(mech, p, q, ca.SX(0), CAR_INPUTS)
        # A corner without a compliance block is rigid: no compliance steer; without a bar,
        # nothing twists (its stand-in points' twist would meet a rate of 0).
        exprs["lateral_compliance_steer"] = ca.SX(0)
        if not sub.start.has("anti_roll_bar"):
            exprs["arb_ratio"] = ca.SX(0)
        if sub.start.compliance is not None:
            exprs |= compliance_exprs(sub, mech, p, q, ca.SX(0), ("lateral_compliance_steer",))
        inputs[axle] = {n: exprs[n] for n in CAR_INPUTS}
        parts += [pf, q]
        bases.append(base)
    z = ca.SX.sym("z", len(problem.rates))
    data = ca.SX.sym("d", len(CAR_PARAMETERS))
    params = {n: data[i] for i, n in enumerate(CAR_PARAMETERS)}
    for k, rate in enumerate(problem.rates):
        params[f"{rate.axle}_{rate.kind}"] = z[k]
    exprs = car_exprs(inputs["front"], inputs["rear"], params)
    shares = {False: ca.SX(0), True: ca.SX(0)}
    for t in problem.targets:
        shares[between is not None and t.group == between[1]] += (
            t.weight * (exprs[t.quantity] - t.target) ** 2)
    f = shares[False]
    g = ca.vertcat(*[exprs[c.quantity] for c in problem.constraints],
                   *([shares[True]] if between is not None else []))
    values = ca.vertcat(*[exprs[n] for n in CAR_QUANTITY_NAMES])
    v = ca.vertcat(*parts, z)
    return ca.Function("car_model", [v, *bases, data], [g, f, values],
                       ["v", "base_front", "base_rear", "d"], ["g", "f", "values"])


@dataclass
class CarTranscription:
    """The car's NLP (see the module's text) and where each part of it lies."""

    problem: CarProblem
    front: Transcription
    rear: Transcription
    nlp: dict
    x0: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    values: ca.Function               # (x, p) → every car quantity, catalogue order
    row_map: dict[str, np.ndarray]    # each axle's rows of g → the car's rows
    axle_nlps: dict[str, ca.Function]  # each axle's (x[, p]) → (f, g)
    p0: np.ndarray | None = None
    derivatives: dict | None = None
    compilation: str = "uncompiled"
    between: tuple[str, str] | None = None   # a Pareto pair: the last row is the ε row

    def axle(self, axle: str) -> Transcription:
        return self.front if axle == "front" else self.rear

    def columns(self, axle: str) -> slice:
        """The axle's variables in x."""
        return slice(*_span({"front": self.front, "rear": self.rear}, axle))

    def rows(self, axle: str) -> np.ndarray:
        """The car's rows of the axle's rows of g (an axle's ε row is the car's)."""
        return self.row_map[axle]

    def axle_g(self, axle: str, x: np.ndarray) -> np.ndarray:
        """The axle's own rows of g at the car's ``x`` (its ε row its own share)."""
        p0 = self.axle(axle).p0
        args = [x[self.columns(axle)]] + ([p0] if p0 is not None else [])
        return np.asarray(self.axle_nlps[axle](*args)[1]).ravel()

    @cached_property
    def start_values(self) -> dict[str, float]:
        """The car quantities of the problem's start, by the analysis path (once)."""
        return car_values(self.problem.car)

    @property
    def rates(self) -> slice:
        """The car's free rates in x."""
        start = self.front.n_variables + self.rear.n_variables
        return slice(start, start + len(self.problem.rates))

    @property
    def car_rows(self) -> slice:
        """The car constraints' rows."""
        start = self.n_constraints - len(self.problem.constraints) - (self.between is not None)
        return slice(start, start + len(self.problem.constraints))

    @property
    def epsilon_row(self) -> int:
        """The ε row (a Pareto pair's)."""
        return self.n_constraints - 1

    @property
    def n_variables(self) -> int:
        return len(self.x0)

    @property
    def n_constraints(self) -> int:
        return len(self.lbg)


def _gathered(problem: CarProblem, parts: dict[str, Transcription]) -> np.ndarray:
    """The indices in x of :func:`car_model`'s ``v``."""
    out, offset = [], 0
    for axle in CAR_AXLES:
        tr, sub = parts[axle], problem.axle(axle)
        nf, ns = len(sub.free), tr.n_states
        j = design_point(sub)
        out += [offset + np.arange(nf), offset + nf + ns * j + np.arange(ns)]
        offset += tr.n_variables
    out.append(offset + np.arange(len(problem.rates)))
    return np.concatenate(out).astype(int)


def _row_map(parts: dict[str, Transcription], m_model: int, between: tuple | None
             ) -> tuple[dict[str, np.ndarray], int]:
    """Each axle's rows of g → the car's: the front's, the rear's, then the car model's (its
    constraints, and last the ε row, where each axle's own ε row goes too); and the car's
    number of rows."""
    eps = between is not None
    m_f, m_r = (parts[a].n_constraints - eps for a in CAR_AXLES)
    m = m_f + m_r + m_model
    out = {"front": np.arange(m_f), "rear": m_f + np.arange(m_r)}
    if eps:
        out = {a: np.append(rows, m - 1) for a, rows in out.items()}
    return out, m


def transcribe_car(problem: CarProblem, construction: str = "structured",
                   compile: bool = False, between: tuple[str, str] | None = None
                   ) -> CarTranscription:
    """The car's NLP in ``construction`` (``structured``, its axles' point functions compiled
    when ``compile``, or ``expanded``).

    With ``between = (A, B)``: the ε-constraint NLP of a Pareto front, minimise every target
    (of either axle or the car) not in group B, with those of group B as the last row, ≤ ε
    (+inf as built)."""
    parts = {a: (transcribe_expanded(problem.axle(a), between) if construction == "expanded"
                 else transcribe(problem.axle(a), compile=compile, between=between))
             for a in CAR_AXLES}
    front, rear = parts["front"], parts["rear"]
    nz = len(problem.rates)
    x = ca.MX.sym("x", front.n_variables + rear.n_variables + nz)
    xs = {a: x[slice(*_span(parts, a))] for a in CAR_AXLES}
    structured = construction != "expanded"
    p = (ca.MX.sym("p", len(front.p0) + len(rear.p0)) if structured else ca.MX.sym("p", 0))
    ps = ({"front": p[:len(front.p0)], "rear": p[len(front.p0):]} if structured
          else {"front": None, "rear": None})

    axle_nlps = {a: ca.Function(f"{a}_nlp", [parts[a].nlp["x"]]
                                + ([parts[a].nlp["p"]] if structured else []),
                                [parts[a].nlp["f"], parts[a].nlp["g"]]) for a in CAR_AXLES}

    def axle_nlp(a: str) -> tuple[ca.MX, ca.MX]:
        return axle_nlps[a](xs[a], *([ps[a]] if structured else []))

    model = car_model(problem, between)
    m_model = model.size_out(0)[0]
    row_map, m = _row_map(parts, m_model, between)
    gather = ca.DM(ca.Sparsity.triplet(m, front.n_constraints + rear.n_constraints,
                                       np.concatenate([row_map["front"], row_map["rear"]]).tolist(),
                                       list(range(front.n_constraints + rear.n_constraints))), 1.0)
    gathered = _gathered(problem, parts)
    v = x[gathered.tolist()]
    bases = [ca.DM(problem.axle(a).start.params()) for a in CAR_AXLES]
    data = car_parameters(problem.car)
    d = ca.DM([data[n] for n in CAR_PARAMETERS])
    g_car, f_car, values = model(v, *bases, d)
    (f_f, g_f), (f_r, g_r) = axle_nlp("front"), axle_nlp("rear")
    f = f_f + f_r + f_car
    g = ca.mtimes(gather, ca.vertcat(g_f, g_r)) + ca.vertcat(ca.MX(m - m_model, 1), g_car)
    nlp = {"x": x, "f": f, "g": g} | ({"p": p} if structured else {})
    derivatives = (_derivatives(parts, x, p, ps, xs, f, g, (model, (v, *bases, d)), gathered,
                                gather) if structured else None)
    rates0 = np.array([problem.rate_start(r) for r in problem.rates])
    lower = np.array([r.lower for r in problem.rates])
    upper = np.array([r.upper for r in problem.rates])
    lbg, ubg = np.full(m, -np.inf), np.full(m, np.inf)
    for a in CAR_AXLES:
        keep = slice(0, len(row_map[a]) - (between is not None))
        lbg[row_map[a][keep]], ubg[row_map[a][keep]] = parts[a].lbg[keep], parts[a].ubg[keep]
    for k, c in enumerate(problem.constraints):
        i = m - m_model + k
        lbg[i] = -np.inf if c.lower is None else c.lower
        ubg[i] = np.inf if c.upper is None else c.upper
    p0 = np.concatenate([front.p0, rear.p0]) if structured else None
    compilation = front.compilation if front.compilation == rear.compilation else (
        f"front {front.compilation}, rear {rear.compilation}")
    return CarTranscription(
        problem, front, rear, nlp,
        np.concatenate([front.x0, rear.x0, np.clip(rates0, lower, upper)]),
        np.concatenate([front.lbx, rear.lbx, lower]), np.concatenate([front.ubx, rear.ubx, upper]),
        lbg, ubg, ca.Function("car_values", [x, p], [values]), row_map, axle_nlps, p0,
        derivatives, compilation, between)


def _span(parts: dict[str, Transcription], axle: str) -> tuple[int, int]:
    nf = parts["front"].n_variables
    return (0, nf) if axle == "front" else (nf, nf + parts["rear"].n_variables)


def model_derivatives(model: ca.Function) -> tuple[ca.Function, ca.Function]:
    """The car model differentiated once, in SX, over its few variables ``v``:
    ``(v, base_front, base_rear, d) → (grad_v f, jac_v g)`` and, with ``(lam_f, lam_g)`` too,
    the upper triangle of the Hessian of lam_f·f + lam_g·g."""
    args = [ca.SX.sym(name, model.size_in(i)) for i, name in enumerate(model.name_in())]
    g, f, _ = model(*args)
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", g.numel())
    v = args[0]
    hess = ca.triu(ca.hessian(lam_f * f + ca.dot(lam_g, g), v)[0])
    return (ca.Function("car_model_gradient", args, [ca.gradient(f, v), ca.jacobian(g, v)]),
            ca.Function("car_model_hessian", [*args, lam_f, lam_g], [hess]))


def _derivatives(parts: dict[str, Transcription], x: ca.MX, p: ca.MX, ps: dict, xs: dict,
                 f: ca.MX, g: ca.MX, car: tuple, gathered: np.ndarray, gather: ca.DM) -> dict:
    """nlpsol's ``grad_f``, ``jac_g`` and ``hess_lag``: each axle's structured derivatives in
    their blocks, their rows put in the car's by ``gather`` (an axle's ε row into the car's),
    plus the car model's, put in place by a constant selection (``gathered``: the car model's
    variables in x, in increasing order, so that its upper triangle stays one)."""
    model, args = car
    front, rear = parts["front"], parts["rear"]
    nx = x.numel()
    nz = nx - front.n_variables - rear.n_variables
    m_f, m_r = front.n_constraints, rear.n_constraints
    m, m_c = gather.size1(), model.size_out(0)[0]
    lam_f = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", m)
    lam_axles = ca.mtimes(gather.T, lam_g)
    grads, jacs, hessians = [], [], []
    for a, lam in (("front", lam_axles[:m_f]), ("rear", lam_axles[m_f:])):
        der = parts[a].derivatives
        grads.append(der["grad_f"](xs[a], ps[a])[1])
        jacs.append(der["jac_g"](xs[a], ps[a])[1])
        hessians.append(der["hess_lag"](xs[a], ps[a], lam_f, lam))
    select = ca.DM(ca.Sparsity.triplet(nx, len(gathered), gathered.tolist(),
                                       list(range(len(gathered)))), 1.0)
    first, second = model_derivatives(model)
    grad_v, jac_v = first(*args)
    hess_v = second(*args, lam_f, lam_g[m - m_c:])
    grad = ca.vertcat(*grads, ca.MX.zeros(nz, 1)) + ca.mtimes(select, grad_v)
    jac_axles = ca.mtimes(gather, ca.horzcat(ca.diagcat(*jacs), ca.MX(m_f + m_r, nz)))
    jac = jac_axles + ca.vertcat(ca.MX(m - m_c, nx), ca.mtimes(jac_v, select.T))
    hess = (ca.diagcat(*hessians, ca.MX(nz, nz))
            + ca.mtimes(ca.mtimes(select, hess_v), select.T))
    return {
        "grad_f": ca.Function("car_grad_f", [x, p], [f, ca.densify(grad)], ["x", "p"],
                              ["f", "grad_f_x"]),
        "jac_g": ca.Function("car_jac_g", [x, p], [g, jac], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("car_hess_l", [x, p, lam_f, lam_g], [hess],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }
