"""The symbolic model as ``casadi.Function`` objects, built once per process and cached.

The same expressions serve the design NLP (:mod:`dwbopt.nlp.transcription`); here they are
evaluated numerically, mapped over many states.  Every function is of one mechanism
(:mod:`dwbopt.model.mechanisms`, a layout's :attr:`~dwbopt.model.layout.Layout.mechanism`),
and cached by it.
"""

from __future__ import annotations

import threading
from functools import lru_cache

import casadi as ca
import numpy as np

from ..characteristics import corner as ch
from ..compiled import as_is, compiled
from ..compiled import wanted as compiler_wanted
from ..model import kinematics as km
from ..model.mechanisms import Mechanism
from ..model.parameters import CORNER, OPTIONAL_GROUPS


@lru_cache(maxsize=4)
def closed_form_function(mechanism: Mechanism) -> tuple[tuple[str, ...], ca.Function]:
    """(the names of the reach rows, (p, θ, x_rs) → (q, reach, s, ds/dθ)) on the closed-form
    branch, θ the mechanism's driving coordinate; each reach row is the named closure's
    (a magnitude above 1: it cannot close)."""
    p, _, rack = mechanism.symbols()
    drive = ca.SX.sym(mechanism.driving)
    q, reach = mechanism.closed_form(p, drive, rack)
    stroke = km.stroke_of(p, mechanism.state(p, q, rack))
    dstroke = ca.jacobian(stroke, drive)
    return tuple(reach), ca.Function("closed_form", [p, drive, rack],
                                     [q, ca.vertcat(*reach.values()), stroke, dstroke],
                                     ["p", "drive", "rack"], ["q", "reach", "stroke", "dstroke"])


@lru_cache(maxsize=4)
def _characteristics(mechanism: Mechanism) -> tuple[tuple[str, ...], ca.Function]:
    p, q, rack = mechanism.symbols()
    exprs = ch.characteristic_exprs(mechanism, p, q, rack)
    return tuple(exprs), ca.Function("characteristics", [p, q, rack], [ca.vertcat(*exprs.values())],
                                     ["p", "q", "rack"], ["values"])


def output_names(mechanism: Mechanism) -> tuple[str, ...]:
    """Names of :func:`characteristics_function`'s rows."""
    return _characteristics(mechanism)[0]


def characteristics_function(mechanism: Mechanism) -> ca.Function:
    """(p, q, x_rs) → every characteristic, state point and closure, in ``output_names()`` order."""
    return _characteristics(mechanism)[1]


@lru_cache(maxsize=4)
def _links(mechanism: Mechanism) -> tuple[tuple[str, ...], ca.Function]:
    """The rocker's and the drop link's loop arguments and the rocker's angle: what a state
    needs beyond the mechanism's closed form."""
    p, q, rack = mechanism.symbols()
    st = mechanism.state(p, q, rack)
    exprs = {"rocker_reach": st.rocker_reach, "droplink_reach": st.droplink_reach,
             "rocker_angle": st.rocker_angle * ch.DEG}
    return tuple(exprs), ca.Function("links", [p, q, rack], [ca.vertcat(*exprs.values())])


@lru_cache(maxsize=1)
def upright_function() -> tuple[tuple[str, ...], ca.Function]:
    """(names, p → the upright dimensions of ch. 3.4.3)."""
    p = ca.SX.sym("p", CORNER.size)
    exprs = ch.upright_dimensions(p)
    return tuple(exprs), ca.Function("upright", [p], [ca.vertcat(*exprs.values())])


@lru_cache(maxsize=16)
def _some(mechanism: Mechanism, quantities: tuple[str, ...]) -> tuple[tuple[str, ...], ca.Function]:
    p, q, rack = mechanism.symbols()
    built = ch.characteristic_exprs(mechanism, p, q, rack, quantities)
    names, links = _links(mechanism)
    return (*quantities, *names), ca.Function(
        "quantities", [p, q, rack], [ca.vertcat(*[built[n] for n in quantities], links(p, q, rack))])


def state_function(mechanism: Mechanism, quantities: tuple[str, ...] | None = None
                   ) -> tuple[tuple[str, ...], ca.Function]:
    """(names, (p, q, x_rs) → their values): every characteristic, state point and closure
    (``quantities`` None, :func:`characteristics_function`); or only ``quantities`` (built from
    the groups they need) and the rocker's and drop link's loops and the rocker's angle, which
    every analysed state needs (an empty tuple: those alone)."""
    return (_characteristics(mechanism) if quantities is None
            else _some(mechanism, tuple(quantities)))


@lru_cache(maxsize=64)
def part_outputs(mechanism: Mechanism, quantities: tuple[str, ...] | None,
                 group: str) -> tuple[str, ...]:
    """The outputs of :func:`state_function` of ``quantities`` that depend on the points of the
    optional ``group`` (the rocker, the anti-roll bar; by the structure of their expressions):
    what a state loses when that part alone cannot assemble."""
    names, f = state_function(mechanism, quantities)
    columns = {CORNER.field(point).offset + i for point in OPTIONAL_GROUPS[group] for i in range(3)}
    rows, cols = f.jac_sparsity(0, 0).get_triplet()
    hit = {r for r, c in zip(rows, cols, strict=True) if c in columns}
    return tuple(name for r, name in enumerate(names) if r in hit)


def mapped(mechanism: Mechanism, which: str | tuple[str, ...] | None, n: int) -> ca.Function:
    """``"closed_form"``, or :func:`state_function` of ``which``, mapped over ``n`` states;
    compiled once :func:`compile_analysis` is on and its library is ready."""
    base = (closed_form_function(mechanism)[1] if which == "closed_form"
            else state_function(mechanism, which)[1])
    if _compiling and which is not None:
        base = _compiled(base)
    return _map(base, n)


@lru_cache(maxsize=128)
def _map(base: ca.Function, n: int) -> ca.Function:
    return base.map(n)


#: Whether :func:`mapped` hands out compiled functions (:func:`compile_analysis`).
_compiling = False
_ready: dict[int, ca.Function] = {}
_started: set[int] = set()
_kept: dict[int, ca.Function] = {}
_lock = threading.Lock()


def compile_analysis() -> None:
    """From now on in this process, each closed form and each set of quantities :func:`mapped`
    is asked for is compiled (the compile cache, :mod:`dwbopt.compiled`) in a thread of its
    own, and used once ready; until then, and for every characteristic at once (a large
    function, slow to compile), the virtual machine.  For a process that answers many small
    requests, the web app's: a command's single analysis is over before a compiler would be."""
    global _compiling
    _compiling = compiler_wanted()


def _compiled(base: ca.Function) -> ca.Function:
    key = id(base)      # the bases are cached objects; _kept holds each, so no id is reused
    with _lock:
        _kept[key] = base
        if key in _ready:
            return _ready[key]
        if key in _started:
            return base
        _started.add(key)

    def build() -> None:
        try:
            fn = compiled(base, as_is, [base.name()], wait=True)[0]
        except (OSError, RuntimeError):   # no usable compiler: the virtual machine stays
            return
        with _lock:
            _ready[key] = fn

    threading.Thread(target=build, daemon=True, name="dwbopt-compile").start()
    return base


def on_numpy(fn: ca.Function, *args: np.ndarray) -> np.ndarray:
    """``fn``'s one output at ``args`` (each an array of its input's shape, rows × columns),
    evaluated on numpy's own memory: converting a million values to and from CasADi's matrices
    takes longer than the statics or kinematics of as many states.  CasADi's memory is column
    by column, so each argument goes in as its transpose, and the result comes back as one.  A
    vector or a number is broadcast over the columns like CasADi's own call does."""
    if not fn.sparsity_out(0).is_dense():    # the buffer holds the nonzeros only
        return np.asarray(ca.densify(fn(*args)))
    out = np.empty((fn.size2_out(0), fn.size1_out(0)))
    held = []
    for i, a in enumerate(args):
        a = np.asarray(a, dtype=float)
        a = a[:, None] if a.ndim == 1 else a
        held.append(np.ascontiguousarray(np.broadcast_to(a, (fn.size1_in(i), fn.size2_in(i))).T))
    buffer, evaluate = fn.buffer()
    for i, a in enumerate(held):
        buffer.set_arg(i, memoryview(a.ravel()))
    buffer.set_res(0, memoryview(out.ravel()))
    evaluate()
    if buffer.ret() != 0:
        raise RuntimeError(f"the evaluation of {fn.name()} failed")
    return out.T
