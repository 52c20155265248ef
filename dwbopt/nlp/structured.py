"""The design NLP with structured derivatives: its set-up does not grow with the grid.

Every grid point couples only the free coordinates ``pf`` and its own state angles ``q_j``
(three, or four with a rocker; at an axle point with the opposite corner's ``q'_k`` too).  The points are
grouped by what they need (closures and stroke only; plus the quantities of their targets and
hard constraints; stroke or roll points; with or without the opposite corner).  For each
group, small SX functions of ``(pf, q_j, point data)`` give the point's rows of g, its dense
Jacobian, its share of the objective and of its gradient, and its share of the Lagrangian's
Hessian in three blocks (pf–pf, pf–q_j, q_j–q_j).  Mapped over the group's points, they are
assembled into IPOPT's sparse Jacobian and Hessian by index gathers whose sparsity is known
in advance, and handed to ``nlpsol`` as its ``grad_f``, ``jac_g`` and ``hess_lag``: no
expansion of the whole NLP and no sparsity detection.

The base layout and every point's data (rack, stroke, target values and weights) are NLP
parameters, so one built solver serves every solve of the same structure (other starts, other
targets, other layouts with the same free coordinates).  The rows of g are in the same order,
with the same named blocks, as :mod:`dwbopt.nlp.transcription`'s.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..characteristics.axle import AXLE_INPUTS
from ..characteristics.corner import characteristic_exprs
from ..model import kinematics as km
from ..model.parameters import CORNER
from ..problem.problem import Problem
from .compiled import COMPILED, LOADED, UNCOMPILED, Background, compiled
from .robust import robust_exprs
from .transcription import (
    RowLayout,
    Transcription,
    axle_quantity_exprs,
    free_map,
    grid_values_function,
    loops,
    mirror_signs,
    movement_term,
    n_variables,
    row_layout,
    start_and_bounds,
    state_size,
    target_values,
)

#: How the per-point functions are mapped over a group.  (CasADi's "thread" map was 3-4×
#: slower here: it starts a thread per point.)
PARALLEL = "serial"

#: A group's point functions, by name (their names in a compiled library too).
POINT_FUNCTIONS = ("point_g", "point_grad", "point_jac", "point_hess")


@dataclass
class _Point:
    rows: list[int]          # global rows of g: kingpin, tie rod, position(, rod) (and the
    #                          opposite corner's), then constraints
    constrained: list[str]   # the quantities of its constraint rows
    targets: list[tuple[str, float, float]]   # (quantity, target value, weight factor)
    roll: bool = False       # a roll point: its position row is the roll angle
    mirror: int = -1         # its index among the axle points (−1: none)


def _points(problem: Problem, targets: list[np.ndarray]) -> tuple[list[_Point], RowLayout]:
    """Every point's rows of g (in the shared row layout) and its targets (``targets``: each
    target's values, :func:`target_values`)."""
    layout = row_layout(problem)
    grid = problem.grid
    n, blocks = grid.size, len(loops(problem))
    points = [_Point([b * n + j for b in range(blocks)], [], [], bool(j >= grid.block_size))
              for j in range(n)]
    axle = problem.axle_points
    k = len(axle)
    for i, j in enumerate(axle):
        points[j].mirror = i
        points[j].rows += [blocks * n + b * k + i for b in range(blocks)]
    for row, j, quantity in layout.constrained:
        points[j].rows.append(row)
        points[j].constrained.append(quantity)
    for t, values in zip(problem.targets, targets, strict=True):
        idx = t.selection.indices(problem.grid)
        factor = t.factor(len(idx), problem.normalise)
        for k, j in enumerate(idx):
            points[j].targets.append((t.quantity, float(values[k]), factor))
    return points, layout


@dataclass
class _Group:
    """Points that need the same rows and targets, and their mapped functions."""

    points: np.ndarray
    constrained: tuple[str, ...]
    targets: tuple[str, ...]
    mirror: bool
    g: ca.Function
    grad: ca.Function
    jac: ca.Function
    hess: ca.Function


def _point_model(problem: Problem, constrained: tuple[str, ...], targets: tuple[str, ...],
                 roll: bool, mirror: bool) -> ca.Function:
    """One point's rows of g and share of the objective, ``(pf, q, base, d) → (g, f)``, as an
    SX function: everything the point's derivatives are made from (:func:`_derived`), and so
    what the compile cache keys them by.  ``roll``: the position row is the roll angle;
    ``mirror``: the point carries the opposite corner too."""
    nf, ns = len(problem.free), state_size(problem)
    nq = 2 * ns if mirror else ns
    pf, q, base = ca.SX.sym("pf", nf), ca.SX.sym("q", nq), ca.SX.sym("base", CORNER.size)
    nt = len(targets)
    data = ca.SX.sym("d", 2 + 2 * nt)     # rack, stroke (or roll), target values, weight factors
    rack, position, tv, fac = data[0], data[1], data[2:2 + nt], data[2 + nt:]
    keep, select = free_map(problem)
    p = base * ca.DM(keep) + ca.DM(select) @ pf
    # Only what this point's rows and targets need (a robust row's key names its quantity).
    needed = {c.rstrip("+-") for c in constrained} | set(targets) | {"roll_angle" if roll else "wheel_stroke"}
    axle_inputs = set(AXLE_INPUTS) if mirror else set()
    mine = q[:ns]
    exprs = characteristic_exprs(p, mine, rack, needed | axle_inputs)
    at = exprs["roll_angle"] if roll else exprs["wheel_stroke"]
    closures = km.loop_closures(p, mine, rack)     # in the row order: kingpin, tie rod, rod
    g_parts = [closures[:2], at - position, closures[2:]]
    if mirror:
        p_mirror = p * ca.DM(mirror_signs())
        theirs = characteristic_exprs(p_mirror, q[ns:], rack,
                                      axle_inputs | {"roll_angle" if roll else "wheel_stroke"})
        # At a roll point the opposite wheel is at the opposite roll.
        at_theirs = theirs["roll_angle"] + position if roll else theirs["wheel_stroke"] - position
        closures = km.loop_closures(p_mirror, q[ns:], rack)
        g_parts += [closures[:2], at_theirs, closures[2:]]
        exprs = exprs | axle_quantity_exprs(p, exprs, theirs, rack, problem.start.side,
                                            problem.start.conventions.axle_settings())
    exprs = robust_exprs(problem, constrained, p, mine, rack, exprs)
    g = ca.vertcat(*g_parts, *[exprs[c] for c in constrained])
    f = ca.SX(0)
    for k, name in enumerate(targets):
        f += fac[k] * (exprs[name] - tv[k]) ** 2
    return ca.Function("point_model", [pf, q, base, data], [g, f], ["pf", "q", "base", "d"],
                       ["g", "f"])


def _derived(model: ca.Function) -> list[ca.Function]:
    """A point's functions from its model: its rows of g; its objective share and gradient;
    its rows and their Jacobian; its share of the Lagrangian's Hessian in three blocks
    (pf–pf, pf–q, q–q)."""
    args = model.sx_in()
    pf, q = args[0], args[1]
    g, f = model(*args)
    nf = pf.numel()
    z = ca.vertcat(pf, q)
    sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", g.numel())
    hess = ca.hessian(sigma * f + ca.dot(lam, g), z)[0]
    grad = ca.gradient(f, z)
    names = model.name_in()
    g_name, grad_name, jac_name, hess_name = POINT_FUNCTIONS
    g_fn = ca.Function(g_name, args, [g], names, ["g"])
    grad_fn = ca.Function(grad_name, args, [f, grad[:nf], grad[nf:]], names, ["f", "gp", "gq"])
    jac_fn = ca.Function(jac_name, args, [g, ca.jacobian(g, z)], names, ["g", "J"])
    hess_fn = ca.Function(hess_name, [*args, sigma, lam], [hess[:nf, :nf], hess[:nf, nf:],
                                                     hess[nf:, nf:]],
                          [*names, "sigma", "lam"], ["Hpp", "Hpq", "Hqq"])
    return [g_fn, grad_fn, jac_fn, hess_fn]


def _mapped(functions: list[ca.Function], n_points: int) -> list[ca.Function]:
    """The point functions over a group: the shared inputs (pf, base, sigma) broadcast, the
    sums over the points (objective, its pf-gradient, the pf–pf Hessian) reduced."""
    g_fn, grad_fn, jac_fn, hess_fn = functions
    return [g_fn.map("g_map", PARALLEL, n_points, [0, 2], []),
            grad_fn.map("grad_map", PARALLEL, n_points, [0, 2], [0, 1]),
            jac_fn.map("jac_map", PARALLEL, n_points, [0, 2], []),
            hess_fn.map("hess_map", PARALLEL, n_points, [0, 2, 4], [0])]


def transcribe(problem: Problem, compile: bool = False, wait: bool = False) -> Transcription:
    """The NLP of ``problem`` with structured derivatives (see the module's text); with
    ``compile``, the point functions come from the compile cache (:mod:`.compiled`): loaded
    when warm, else uncompiled while they are compiled in the background, or, with ``wait``,
    compiled first."""
    grid = problem.grid
    n, nf, ns = grid.size, len(problem.free), state_size(problem)
    nx = n_variables(problem)
    n_mirror = len(problem.axle_points)
    targets = target_values(problem)
    points, layout = _points(problem, targets)
    m = len(layout.rows)

    keys: dict[tuple, list[int]] = {}
    for j, pt in enumerate(points):
        key = (tuple(pt.constrained), tuple(t[0] for t in pt.targets), pt.roll, pt.mirror >= 0)
        keys.setdefault(key, []).append(j)
    groups, done = [], []
    later = Background(_derived)    # every cold group's library, compiled by one process
    for (constrained, aims, roll, mirror), members in keys.items():
        model = _point_model(problem, constrained, aims, roll, mirror)
        # Compiled: keyed by the model itself, so that any change to what it is made of is a
        # new library; a warm cache differentiates nothing.
        point = (compiled(model, _derived, POINT_FUNCTIONS, wait, done.append, later) if compile
                 else _derived(model))
        fns = _mapped(point, len(members))
        groups.append(_Group(np.array(members), constrained, aims, mirror, *fns))

    later.start()
    # Parameters: the base layout, then each group's point data, column by column.
    positions, racks = np.where(grid.is_roll, grid.point_rolls, grid.point_strokes), grid.point_racks
    data_values = []
    for grp in groups:
        d = np.array([[racks[j], positions[j]]
                      + [t[1] for t in points[j].targets] + [t[2] for t in points[j].targets]
                      for j in grp.points]).T
        data_values.append(d)
    sizes = [d.size for d in data_values]
    p = ca.MX.sym("p", CORNER.size + sum(sizes))
    x = ca.MX.sym("x", nx)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", m)
    pf, qs = x[:nf], ca.reshape(x[nf:nf + ns * n], ns, n)
    q_mirror = ca.reshape(x[nf + ns * n:], ns, n_mirror)
    base = p[:CORNER.size]

    offset = CORNER.size
    g_parts, g_rows = [], []
    f_total, grad_p = 0, 0
    grad_q, grad_q_at = [], []
    jac_nz, jac_r, jac_c = [], [], []
    hpp, hpq, hqq = 0, [], []
    hpq_r, hpq_c, hqq_r, hqq_c = [], [], [], []
    for grp, size, d in zip(groups, sizes, data_values, strict=True):
        nq = 2 * ns if grp.mirror else ns
        iu, ju = np.triu_indices(nq)
        n_g, m_g = len(grp.points), nq + len(grp.constrained)
        data = ca.reshape(p[offset:offset + size], d.shape[0], n_g)
        offset += size
        q = qs[:, grp.points.tolist()]
        row_ids = np.array([points[j].rows for j in grp.points]).T        # m_g × n_g
        q_cols = nf + ns * grp.points[None, :] + np.arange(ns)[:, None]   # ns × n_g
        if grp.mirror:
            k = np.array([points[j].mirror for j in grp.points])
            q = ca.vertcat(q, q_mirror[:, k.tolist()])
            # The opposite corner's states come after every design state: the local upper
            # triangle stays the global one.
            q_cols = np.vstack([q_cols, nf + ns * n + ns * k[None, :] + np.arange(ns)[:, None]])

        g_parts.append(ca.vec(grp.g(pf, q, base, data)))
        g_rows.append(row_ids.T.ravel())

        f, gp, gq = grp.grad(pf, q, base, data)
        f_total += f
        grad_p += gp
        grad_q.append(ca.vec(gq))
        grad_q_at.append(q_cols.T.ravel())

        _, jac = grp.jac(pf, q, base, data)       # m_g × (nz·n_g), point k in columns k·nz…
        jac_nz.append(ca.vec(jac))
        nz = nf + nq
        cols = np.concatenate([np.repeat(np.arange(nf)[:, None], n_g, 1), q_cols])  # nz × n_g
        jac_r.append(np.broadcast_to(row_ids[:, None, :], (m_g, nz, n_g)).transpose(2, 1, 0).ravel())
        jac_c.append(np.broadcast_to(cols[None, :, :], (m_g, nz, n_g)).transpose(2, 1, 0).ravel())

        lam = ca.reshape(lam_g[row_ids.T.ravel().tolist()], m_g, n_g)
        h_pp, h_pq, h_qq = grp.hess(pf, q, base, data, lam_f, lam)
        hpp += h_pp
        hpq.append(ca.vec(h_pq))                  # nf × (nq·n_g)
        hpq_r.append(np.tile(np.arange(nf), nq * n_g))
        hpq_c.append(np.repeat(q_cols.T.ravel(), nf))
        # Upper triangles of the nq × nq blocks, picked from vec(h_qq) in one gather.
        pick = ((nq * np.arange(n_g)[:, None] + ju[None, :]) * nq + iu[None, :]).ravel()
        hqq.append(ca.vec(h_qq)[pick.tolist()])
        hqq_r.append(q_cols[iu].T.ravel())
        hqq_c.append(q_cols[ju].T.ravel())

    x0, lbx, ubx = start_and_bounds(problem)
    p0 = np.concatenate([problem.start.params()] + [d.T.ravel() for d in data_values])
    start = float(ca.Function("start_objective", [x, p], [f_total])(x0, p0))
    if problem.minimise_movement:   # a term of the free coordinates alone
        term, gradient, hessian = movement_term(problem, pf, start)
        f_total, grad_p, hpp = f_total + term, grad_p + gradient, hpp + lam_f * hessian

    order = np.argsort(np.concatenate(g_rows), kind="stable")
    g = ca.vertcat(*g_parts)[order.tolist()]
    grad_q_order = np.argsort(np.concatenate(grad_q_at) - nf, kind="stable")
    grad = ca.vertcat(grad_p, ca.vertcat(*grad_q)[grad_q_order.tolist()])

    rows_j, cols_j = np.concatenate(jac_r), np.concatenate(jac_c)
    perm = np.lexsort((rows_j, cols_j))
    jac_sp = ca.Sparsity.triplet(m, nx, rows_j[perm].tolist(), cols_j[perm].tolist())
    jac_g = ca.MX(jac_sp, ca.vertcat(*jac_nz)[perm.tolist()])

    iu_p, ju_p = np.triu_indices(nf)
    h_vals = [ca.vec(hpp)[(ju_p * nf + iu_p).tolist()], *hpq, *hqq]
    h_r = np.concatenate([iu_p, *hpq_r, *hqq_r])
    h_c = np.concatenate([ju_p, *hpq_c, *hqq_c])
    perm_h = np.lexsort((h_r, h_c))
    hess_sp = ca.Sparsity.triplet(nx, nx, h_r[perm_h].tolist(), h_c[perm_h].tolist())
    hess = ca.MX(hess_sp, ca.vertcat(*h_vals)[perm_h.tolist()])

    derivatives = {
        # Dense: IPOPT's interface copies the gradient's nonzeros as if it were (a sparse one
        # would be read into the wrong variables).
        "grad_f": ca.Function("nlp_grad_f", [x, p], [f_total, ca.densify(grad)], ["x", "p"],
                              ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [x, p], [g, jac_g], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [hess],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }
    values, params, axle_values = grid_values_function(problem, x)
    return Transcription(problem, {"x": x, "p": p, "f": f_total, "g": g}, x0, lbx, ubx, layout.lbg,
                         layout.ubg, layout.rows, layout.blocks,
                         [np.array(v) for v in targets], nf, values, params, p0=p0,
                         derivatives=derivatives, axle_values=axle_values, n_states=ns,
                         compilation=compilation(done), start_objective=start)


def compilation(done: list[str]) -> str:
    """What the compile cache did for a transcription's groups of points, in words."""
    n, loaded = len(done), done.count(LOADED)
    if not done or UNCOMPILED in done:
        return UNCOMPILED            # not asked to, no compiler, or one that failed
    if loaded == n:
        return "compiled (from the cache)"
    if COMPILED in done:
        return "compiled now"
    share = "" if loaded == 0 else f"{loaded} of {n} point groups compiled, the rest "
    return f"{share or 'uncompiled this time: '}compiling in the background for the next solve"
