r"""The CVXPY path's program for a nonlinear spring as one sparse QP, handed to Clarabel directly.

The program is the one :func:`~seadesign.design.convex.cvxpy_program` states for an energy
objective (``aggregate="sum"``) with per-sample peak limits and the elongation limit — the same
minimiser — written with the structure CVXPY cannot see:

* per segment :math:`s`, eq. 9 is :math:`a_{2s}\alpha_s^2 + a_{1s}\alpha_s + a_{0s} +
  f_s(\alpha_s)` with the Coulomb part :math:`f_s(\alpha) = \sum_{k\in s} w_k|\alpha - z_k|`
  (:func:`seadesign.design.separable` builds these sums);
* :math:`f_s` is convex and piecewise linear, so it is the largest of its pieces: with one
  epigraph variable :math:`t_s` per segment, :math:`t_s \ge S_k\alpha_s + c_k` for the piece right
  of each kink (slope :math:`S_k = \sum_i w_i\,\mathrm{sign}(z_k^+ - z_i)`) and for the piece left
  of the first, instead of one auxiliary variable and two rows per sample;
* the per-sample limits are a box per segment, and the elongation limit two rows.

So the QP has :math:`2m` variables and at most ``n + 2m + 2`` sparse rows, built from sorted arrays in
one pass. A presolve drops the rows that cannot be active: the elongation couplings have
non-negative weights, so their multipliers only add a non-negative slope to each :math:`f_s`, and
some optimum lies below each segment's own smallest minimiser on its box (a flat stretch above it
costs nothing and only loosens the couplings); the pieces of :math:`f_s` wholly outside the
tightened box are never the largest there. Clarabel solves it to its interior-point tolerance (~1e-8); the
caller checks and polishes the point as for the CVXPY program (:func:`~seadesign.design.convex.solve_cvxpy`).
An infeasible QP is handed back (None) so that the CVXPY program names the conflicting limits.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .constraints import ElongationLimit

__all__ = ["applies", "solve_once"]

SOLVER_NAME = "CLARABEL (direct QP)"
#: Clarabel's duality-gap and feasibility tolerances for the direct QP.
_TOL = 1e-11


def clarabel_qp(P, q, A, b, refine: bool = True):
    """Clarabel on ``min ½xᵀPx + qᵀx`` s.t. ``A x <= b``, at the package's tight tolerances.

    Clarabel's default gaps (1e-8) are relative to the normalised QP, whose constant parts can dwarf
    an energy that nearly cancels: such a design stopped 8.5e-6 (relative) above the optimum (found by
    ``tests/test_separable.py``). Tighter gaps (``_TOL``) cost an iteration or two.

    Parameters
    ----------
    P, q, A, b
        The QP (``P``, ``A`` sparse CSC).
    refine : bool, default True
        Clarabel's iterative refinement (off where the caller checks and polishes the point).

    Returns
    -------
    x : sequence of float
        The solver's point.
    status : str
        Clarabel's status.
    elapsed_s : float
        Solve time [s].
    """
    import clarabel

    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.iterative_refinement_enable = bool(refine)
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = _TOL
    t0 = time.perf_counter()
    sol = clarabel.DefaultSolver(P, q, A, b, [clarabel.NonnegativeConeT(A.shape[0])], settings).solve()
    return sol.x, str(sol.status), time.perf_counter() - t0


def applies(problem, objective, constraints) -> bool:
    """Whether the direct QP states the problem: a nonlinear spring, eq. 9, ``aggregate="sum"``, peak limits.

    Parameters
    ----------
    problem : DesignProblem
        Tasks, scenarios and segments.
    objective : WeightedObjective
        The objective.
    constraints : list of Constraint
        The constraints.
    """
    from .separable import _per_sample

    return (problem.breakpoints is not None and problem.aggregate == "sum" and objective.energy_only
            and all(_per_sample(c) or isinstance(c, ElongationLimit) for c in constraints))


def solve_once(problem, objective, constraints, lower, upper):
    """Build the QP and solve it with Clarabel: ``(alpha, solver name, status, solve time [s])`` or None.

    Parameters
    ----------
    problem : DesignProblem
        A problem :func:`applies` covers.
    objective : WeightedObjective
        An energy objective.
    constraints : list of Constraint
        Peak limits and the elongation limit.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].

    Returns
    -------
    tuple or None
        None when Clarabel finds the QP infeasible (or the box is empty).
    """
    from scipy import sparse

    from .errors import InfeasibleDesignError
    from .separable import _box, _elongation, _energy_terms, _Kinks

    m = problem.m
    a2, a1, z, w, seg, _ = _energy_terms(problem, objective)
    try:
        lo, hi, _, _ = _box(problem, constraints, lower, upper)
    except InfeasibleDesignError:
        return None
    if np.any(lo > hi):
        return None
    K = _Kinks(z, w, seg, m)
    # compliances in units of a typical kink (where the motor rests): a well-scaled QP; the median, since a
    # sample with a near-zero torque rate puts its kink arbitrarily far away
    scale = float(np.median(np.abs(K.z))) if K.nk else 0.0
    scale = scale if scale > 0 else 1e-3
    # presolve: the elongation couplings have non-negative weights, so their multipliers only add a
    # non-negative slope to each segment's f_s; an optimum then lies below each segment's own smallest
    # minimiser on its box, which tightens the box (and prunes the pieces of f_s above it)
    hi = np.minimum(hi, K.argmin(a2, a1, lo, hi)) if any(isinstance(c, ElongationLimit) for c in constraints) else hi

    # epigraph rows  S σ u_s - t_s <= -c : the piece right of every kink, and the piece left of each segment's first
    wz = K.w * K.z
    cz = np.concatenate([[0.0], np.cumsum(wz)])
    ends = K.start + K.cnt
    zw = cz[ends] - cz[K.start]  # Σ w z per segment
    below_wz = cz[1:] - cz[K.start][K.seg]  # Σ_{i <= k} w z within the segment
    slopes = np.concatenate([K.S_right, -K.W])
    icpt = np.concatenate([zw[K.seg] - 2.0 * below_wz, zw])
    rows_seg = np.concatenate([K.seg, np.arange(m)])
    # a piece that lies wholly outside its segment's box is below f_s on the box: its row is never active
    nxt = np.full(K.nk, math.inf)  # right end of the piece right of kink k: the next kink of the segment
    if K.nk:
        same = K.seg[1:] == K.seg[:-1]
        nxt[:-1][same] = K.z[1:][same]
    first_z = np.full(m, math.inf)  # right end of the piece left of each segment's first kink
    has = K.cnt > 0
    first_z[has] = K.z[K.start[has]]
    left_end = np.concatenate([K.z, np.full(m, -math.inf)])
    right_end = np.concatenate([nxt, first_z])
    keep = (right_end >= lo[rows_seg]) & (left_end <= hi[rows_seg])
    slopes, icpt, rows_seg = slopes[keep], icpt[keep], rows_seg[keep]

    # A x <= b in one sparse build: epigraph rows, box rows (u_s <= hi_s/σ, -u_s <= -lo_s/σ), elongation rows
    n_epi = slopes.size
    up = np.flatnonzero(np.isfinite(hi))
    seg_ids = np.arange(m)
    el_rows = [c for c in constraints if isinstance(c, ElongationLimit)]
    g = np.zeros((0, m))
    if el_rows:
        el = _elongation(problem, el_rows[0])
        g = np.vstack([el.g_plus, el.g_minus]) * (scale / el.bound)
    gi, gj = np.nonzero(g)
    r0, r1, r2 = n_epi, n_epi + up.size, n_epi + up.size + m
    rows = np.concatenate([np.arange(n_epi), np.arange(n_epi), r0 + np.arange(up.size), r1 + seg_ids, r2 + gi])
    cols = np.concatenate([rows_seg, m + rows_seg, up, seg_ids, gj])
    vals = np.concatenate([slopes * scale, -np.ones(n_epi), np.ones(up.size), -np.ones(m), g[gi, gj]])
    A = sparse.csc_matrix((vals, (rows, cols)), shape=(r2 + g.shape[0], 2 * m))
    b = np.concatenate([-icpt, hi[up] / scale, -lo / scale, np.ones(g.shape[0])])
    # the objective in units of its own compliance-dependent size, so that the solver's tolerances are relative
    # to it (an energy whose compliance-dependent part is tiny would otherwise sit below the absolute gap)
    size = float(np.sum(np.abs(2.0 * a2 * scale * scale) + np.abs(a1 * scale)) + np.sum(np.abs(slopes * scale))
                 + np.sum(np.abs(icpt))) / max(m, 1)
    size = size if size > 0 and math.isfinite(size) else 1.0
    diag = np.concatenate([2.0 * a2 * scale * scale, np.zeros(m)]) / size
    P = sparse.csc_matrix((diag, (np.arange(2 * m), np.arange(2 * m))), shape=(2 * m, 2 * m))
    q = np.concatenate([a1 * scale, np.ones(m)]) / size

    x, status, elapsed = clarabel_qp(P, q, A, b, refine=False)  # the point is checked and polished by the caller
    if "Infeasible" in status:
        return None
    if status not in ("Solved", "AlmostSolved"):
        from .errors import SolverError

        raise SolverError(f"Clarabel returned status {status!r} on the direct QP", status)
    alpha = np.clip(np.asarray(x[:m], dtype=float) * scale, lo, hi)
    return alpha, SOLVER_NAME, "optimal" if status == "Solved" else "optimal_inaccurate", elapsed
