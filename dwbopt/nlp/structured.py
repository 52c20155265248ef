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

from ..compiled import COMPILED, LOADED, UNCOMPILED, Background, compiled
from ..model.parameters import CORNER
from ..problem.problem import Problem
from .formulation import groups, point_data, point_model, points
from .transcription import (
    Transcription,
    epsilon_rows,
    grid_values_function,
    movement_term,
    n_variables,
    nlp_mechanism,
    start_and_bounds,
    target_values,
)

#: How the per-point functions are mapped over a group.  (CasADi's "thread" map was 3-4×
#: slower here: it starts a thread per point.)
PARALLEL = "serial"

#: A group's point functions, by name (their names in a compiled library too).
POINT_FUNCTIONS = ("point_g", "point_grad", "point_jac", "point_hess")


@dataclass
class _Group:
    """Points that need the same rows and targets, and their mapped functions."""

    points: np.ndarray
    constrained: tuple[str, ...]
    mirror: bool
    g: ca.Function
    grad: ca.Function
    jac: ca.Function
    hess: ca.Function


def _derived(model: ca.Function) -> list[ca.Function]:
    """A point's functions from its model (:func:`.formulation.point_model`): its rows of g;
    its objective share and gradient (and its ε share's, when it has one); its rows and their
    Jacobian; its share of the Lagrangian's Hessian in three blocks (pf–pf, pf–q, q–q), the ε
    row's multiplier ``lam_eps`` weighting its ε share."""
    args = model.sx_in()
    pf, q = args[0], args[1]
    g, f, *eps = model(*args)
    nf = pf.numel()
    z = ca.vertcat(pf, q)
    sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", g.numel())
    lagrangian = sigma * f + ca.dot(lam, g)
    shares, share_names = [f], ["f", "gp", "gq"]
    extra = []
    if eps:
        lam_eps = ca.SX.sym("lam_eps")
        lagrangian += lam_eps * eps[0]
        shares.append(eps[0])
        share_names += ["f_eps", "gp_eps", "gq_eps"]
        extra = [lam_eps]
    hess = ca.hessian(lagrangian, z)[0]
    grads = []
    for share in shares:
        grad = ca.gradient(share, z)
        grads += [share, grad[:nf], grad[nf:]]
    names = model.name_in()
    g_name, grad_name, jac_name, hess_name = POINT_FUNCTIONS
    g_fn = ca.Function(g_name, args, [g], names, ["g"])
    grad_fn = ca.Function(grad_name, args, grads, names, share_names)
    jac_fn = ca.Function(jac_name, args, [g, ca.jacobian(g, z)], names, ["g", "J"])
    hess_fn = ca.Function(hess_name, [*args, sigma, lam, *extra], [hess[:nf, :nf], hess[:nf, nf:],
                                                             hess[nf:, nf:]],
                          [*names, "sigma", "lam", *(["lam_eps"] if eps else [])],
                          ["Hpp", "Hpq", "Hqq"])
    return [g_fn, grad_fn, jac_fn, hess_fn]


def _mapped(functions: list[ca.Function], n_points: int) -> list[ca.Function]:
    """The point functions over a group: the shared inputs (pf, base, sigma, lam_eps)
    broadcast, the sums over the points (objective shares, their pf-gradients, the pf–pf
    Hessian) reduced."""
    g_fn, grad_fn, jac_fn, hess_fn = functions
    eps = grad_fn.n_out() == 6
    return [g_fn.map("g_map", PARALLEL, n_points, [0, 2], []),
            grad_fn.map("grad_map", PARALLEL, n_points, [0, 2], [0, 1, 3, 4] if eps else [0, 1]),
            jac_fn.map("jac_map", PARALLEL, n_points, [0, 2], []),
            hess_fn.map("hess_map", PARALLEL, n_points, [0, 2, 4, 6] if eps else [0, 2, 4], [0])]


def transcribe(problem: Problem, compile: bool = False, wait: bool = False,
               between: tuple[str, str] | None = None) -> Transcription:
    """The NLP of ``problem`` with structured derivatives (see the module's text); with
    ``compile``, the point functions come from the compile cache (:mod:`.compiled`): loaded
    when warm, else uncompiled while they are compiled in the background, or, with ``wait``,
    compiled first.

    With ``between = (A, B)``: the ε-constraint NLP of a Pareto front, minimise the targets of
    group A with those of group B as one more row, block ``epsilon``, ≤ ε (ε is its upper bound,
    ``ubg``, +inf as built)."""
    grid = problem.grid
    mech = nlp_mechanism(problem)
    n, nf, ns = grid.size, len(problem.free), mech.n_states
    nx = n_variables(problem)
    n_mirror = len(problem.axle_points)
    targets = target_values(problem)
    pts, layout = points(problem, targets, between)
    m = len(layout.rows) + (between is not None)
    eps_row = m - 1

    built, done = [], []
    later = Background(_derived)    # every cold group's library, compiled by one process
    for key, members in groups(pts).items():
        model = point_model(problem, key)
        # Compiled: keyed by the model itself, so that any change to what it is made of is a
        # new library; a warm cache differentiates nothing.
        point = (compiled(model, _derived, POINT_FUNCTIONS, wait, done.append, later) if compile
                 else _derived(model))
        fns = _mapped(point, len(members))
        built.append(_Group(np.array(members), key[0], key[4], *fns))

    later.start()
    # Parameters: the base layout, then each group's point data, column by column.
    data_values = [point_data(problem, pts, grp.points) for grp in built]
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
    f_eps, grad_p_eps = 0, 0          # the ε row: its value and its pf-gradient
    grad_q, grad_q_at = [], []
    jac_nz, jac_r, jac_c = [], [], []
    hpp, hpq, hqq = 0, [], []
    hpq_r, hpq_c, hqq_r, hqq_c = [], [], [], []
    for grp, size, d in zip(built, sizes, data_values, strict=True):
        nq = 2 * ns if grp.mirror else ns
        iu, ju = np.triu_indices(nq)
        n_g, m_g = len(grp.points), nq + len(grp.constrained)
        data = ca.reshape(p[offset:offset + size], d.shape[0], n_g)
        offset += size
        q = qs[:, grp.points.tolist()]
        row_ids = np.array([pts[j].rows for j in grp.points]).T           # m_g × n_g
        q_cols = nf + ns * grp.points[None, :] + np.arange(ns)[:, None]   # ns × n_g
        if grp.mirror:
            k = np.array([pts[j].mirror for j in grp.points])
            q = ca.vertcat(q, q_mirror[:, k.tolist()])
            # The opposite corner's states come after every design state: the local upper
            # triangle stays the global one.
            q_cols = np.vstack([q_cols, nf + ns * n + ns * k[None, :] + np.arange(ns)[:, None]])

        g_parts.append(ca.vec(grp.g(pf, q, base, data)))
        g_rows.append(row_ids.T.ravel())

        f, gp, gq, *eps = grp.grad(pf, q, base, data)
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
        if eps:     # this group's share of the ε row: its states' columns here, pf's below
            f_eps += eps[0]
            grad_p_eps += eps[1]
            jac_nz.append(ca.vec(eps[2]))
            jac_r.append(np.full(nq * n_g, eps_row))
            jac_c.append(q_cols.T.ravel())

        lam = ca.reshape(lam_g[row_ids.T.ravel().tolist()], m_g, n_g)
        h_pp, h_pq, h_qq = grp.hess(pf, q, base, data, lam_f, lam, *([lam_g[eps_row]] if eps else []))
        hpp += h_pp
        hpq.append(ca.vec(h_pq))                  # nf × (nq·n_g)
        hpq_r.append(np.tile(np.arange(nf), nq * n_g))
        hpq_c.append(np.repeat(q_cols.T.ravel(), nf))
        # Upper triangles of the nq × nq blocks, picked from vec(h_qq) in one gather.
        pick = ((nq * np.arange(n_g)[:, None] + ju[None, :]) * nq + iu[None, :]).ravel()
        hqq.append(ca.vec(h_qq)[pick.tolist()])
        hqq_r.append(q_cols[iu].T.ravel())
        hqq_c.append(q_cols[ju].T.ravel())
    if between is not None:
        jac_nz.append(ca.densify(ca.MX.zeros(nf, 1) + grad_p_eps))
        jac_r.append(np.full(nf, eps_row))
        jac_c.append(np.arange(nf))

    x0, lbx, ubx = start_and_bounds(problem)
    p0 = np.concatenate([problem.start.params()] + [d.T.ravel() for d in data_values])
    start = float(ca.Function("start_objective", [x, p], [f_total])(x0, p0))
    if problem.minimise_movement:   # a term of the free coordinates alone
        term, gradient, hessian = movement_term(problem, pf, start)
        f_total, grad_p, hpp = f_total + term, grad_p + gradient, hpp + lam_f * hessian

    order = np.argsort(np.concatenate(g_rows), kind="stable")
    g = ca.vertcat(*g_parts)[order.tolist()]
    if between is not None:
        g = ca.vertcat(g, ca.MX(f_eps) if isinstance(f_eps, int) else f_eps)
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
    rows, blocks, lbg, ubg = epsilon_rows(layout, between)
    values, params, axle_values = grid_values_function(problem, x)
    return Transcription(problem, {"x": x, "p": p, "f": f_total, "g": g}, x0, lbx, ubx, lbg,
                         ubg, rows, blocks, [np.array(v) for v in targets], nf, values, params,
                         p0=p0, derivatives=derivatives, axle_values=axle_values, mechanism=mech,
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
