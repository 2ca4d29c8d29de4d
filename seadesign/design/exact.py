r"""The exact solver for a linear spring: one compliance, convex piecewise-quadratic energy.

Eq. 9 of a linear spring is :math:`a_2\alpha^2 + a_1\alpha + a_0 + \sum_k w_k|\alpha - z_k|`
with :math:`a_2 \ge 0`, :math:`w_k \ge 0` and kinks :math:`z_k = \dot q_{l,k}/\dot\tau_{l,k}`
(the compliances at which the motor stops at sample :math:`k`). Its subgradient
:math:`2a_2\alpha + a_1 + \sum_k w_k\,\mathrm{sign}(\alpha - z_k)` is monotone, so sorting the
kinks once and sweeping the cumulative weights finds the minimiser exactly: on
the piece where the subgradient crosses zero it is the stationary point of a
quadratic, or a kink. Every constraint of a linear spring is an interval of
compliance (:mod:`~seadesign.design.constraints`); a convex function of one
variable is minimised on an interval at its unconstrained minimiser clipped to
the interval.

Ties (a flat objective) go to the smallest compliance.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InfeasibleDesignError, SolverError

__all__ = ["piecewise_quadratic_argmin", "argmin_sorted", "argmin_sorted_batch", "argmin_sorted_ranges", "linear_terms",
           "feasible_interval", "intersect", "solve_linear", "convex_scalar_min"]


def piecewise_quadratic_argmin(a2, a1, z, wz, lo, hi) -> float:
    """Exact minimiser of ``a2 α² + a1 α + Σ wz_i|α - z_i|`` on ``[lo, hi]`` (convex: a2 >= 0, wz >= 0).

    Parameters
    ----------
    a2, a1 : float
        Quadratic and linear coefficients.
    z, wz : ndarray
        Kinks [rad/(N·m)] and their non-negative weights.
    lo, hi : float
        The feasible interval (``hi`` may be inf).
    """
    if z.size:
        order = np.argsort(z, kind="stable")
        zs = z[order]
        return argmin_sorted(a2, a1, zs, np.concatenate(([0.0], np.cumsum(wz[order]))), lo, hi)
    return argmin_sorted(a2, a1, z, np.zeros(1), lo, hi)


def argmin_sorted(a2, a1, zs, cum, lo, hi, scale: float = 1.0) -> float:
    """:func:`piecewise_quadratic_argmin` with the kinks sorted and their weights accumulated.

    The subgradient just right of kink ``j``, :math:`2a_2z_j + a_1 + 2W_{j+1} - W`, increases
    with ``j`` (also in floating point, as :math:`a_2z_j + sW_{j+1}` for the weight scale
    ``s``), so one binary search over the kinks finds the piece where it crosses zero.

    Parameters
    ----------
    a2, a1 : float
        Quadratic and linear coefficients.
    zs : ndarray, shape (k,)
        Kinks in increasing order [rad/(N·m)].
    cum : ndarray, shape (k + 1,)
        ``0`` followed by the cumulative sums of their non-negative weights (times ``scale``).
    lo, hi : float
        The feasible interval (``hi`` may be inf).
    scale : float, default 1
        Factor of every weight in ``cum`` [-]; 0 leaves no kink.
    """
    return _argmin_sorted(a2, a1, zs, cum, lo, hi, scale)[0]


def _argmin_sorted(a2, a1, zs, cum, lo, hi, scale):
    """:func:`argmin_sorted` and the number of kinks below the minimiser (None where it was clipped)."""
    k = zs.shape[0]
    if k and scale > 0:
        total = float(cum[k])
        # first kink where the subgradient's upper end reaches 0 (k: none)
        q, t = a2 / scale, a1 / scale
        if scale >= 1e-200 and abs(q) < 1e200 and math.isfinite(t):  # (a2/s) z_j + W_{j+1}: one operation fewer
            j = int(np.searchsorted(q * zs + cum[1:], 0.5 * (total - t), side="left"))
        else:  # a weight scale so small that a2/s (or its products with the kinks) would overflow
            j = int(np.searchsorted(a2 * zs + scale * cum[1:], 0.5 * (scale * total - a1), side="left"))
        s_j = scale * (2.0 * float(cum[j]) - total)  # Σ w sign(α - z) on the piece left of kink j
        if j < k and 2.0 * a2 * float(zs[j]) + a1 + s_j <= 0.0:
            x = float(zs[j])  # 0 is inside the subgradient at this kink
        elif a2 > 0:
            x = -(a1 + s_j) / (2.0 * a2)  # stationary point of piece j
        elif j == k:
            x = math.inf  # a2 = 0 and the slope right of the last kink is still negative: decreasing
        else:
            x = -math.inf  # a2 = 0, j = 0 and the slope left of the first kink is positive: increasing
        clipped = min(max(x, lo), hi)
        return clipped, (j if clipped == x else None)
    if a2 > 0:
        return min(max(-a1 / (2 * a2), lo), hi), None
    if a1 >= 0:
        return lo, None  # increasing, or flat: the smallest feasible compliance (documented tie-break)
    return hi, None


def linear_terms(problem, objective):
    """``(a2, a1, a0, z, w)`` of the weighted energy of every scenario, for a linear spring.

    Parameters
    ----------
    problem : DesignProblem
        A problem with ``segments == 1``.
    objective : WeightedObjective
        An energy-only objective.
    """
    a2 = a1 = a0 = 0.0
    zs, ws = [], []
    for sc in problem.scenarios:
        for ow, obj in objective.parts:
            if ow == 0:
                continue
            f = sc.weight * ow
            b2, b1, b0, z, w = obj.linear_sums(sc)
            a2, a1, a0 = a2 + f * b2, a1 + f * b1, a0 + f * b0
            if z.size:
                zs.append(z)
                ws.append(f * w if f != 1.0 else w)
    if len(zs) == 1:
        return a2, a1, a0, zs[0], ws[0]
    z = np.concatenate(zs) if zs else np.zeros(0)
    w = np.concatenate(ws) if ws else np.zeros(0)
    return a2, a1, a0, z, w


def feasible_interval(problem, constraints, lower, upper):
    """The compliances that meet every constraint in every scenario, or :class:`InfeasibleDesignError`.

    Parameters
    ----------
    problem : DesignProblem
        A linear-spring problem.
    constraints : list of Constraint
        The constraints.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    """
    intervals = []
    for con in constraints:
        lo, hi = -np.inf, np.inf
        for sc in problem.scenarios:
            a, b = con.interval(sc)
            lo, hi = max(lo, a), min(hi, b)
        intervals.append((con, lo, hi))
    return intersect(intervals, lower, upper)


def intersect(intervals, lower, upper):
    """The intersection of the constraints' compliance intervals and the bounds, or :class:`InfeasibleDesignError`.

    Parameters
    ----------
    intervals : list of (Constraint, float, float)
        Each constraint with the interval of compliances that meet it [rad/(N·m)].
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    """
    named = [("min_compliance_rad_per_nm", lower, np.inf)]
    if upper is not None:
        named.append(("max_compliance_rad_per_nm", -np.inf, upper))
    for con, lo, hi in intervals:
        if not lo <= hi:
            raise InfeasibleDesignError(f"{con.name}={con.bound:g} cannot be met by any compliance", [con.name])
        named.append((con.name, lo, hi))
    lo_name, lo = max(((n, a) for n, a, _ in named), key=lambda t: t[1])
    hi_name, hi = min(((n, b) for n, _, b in named), key=lambda t: t[1])
    if lo > hi * (1 + 1e-12) + 1e-15:
        shown = "; ".join(f"{n} needs [{a:.6g}, {b:.6g}] rad/(N·m)" for n, a, b in named if n in (lo_name, hi_name))
        raise InfeasibleDesignError(f"no compliance satisfies the constraints: {shown}", [lo_name, hi_name])
    return lo, max(lo, hi)


def solve_linear(problem, objective, lo, hi):
    """Minimise the objective of a linear spring on ``[lo, hi]``; returns ``(compliance, solver name)``.

    Parameters
    ----------
    problem : DesignProblem
        A linear-spring problem.
    objective : WeightedObjective
        The objective.
    lo, hi : float
        Feasible interval [rad/(N·m)].
    """
    if problem.aggregate == "sum" and objective.energy_only:
        a2, a1, a0, z, w = linear_terms(problem, objective)
        x = piecewise_quadratic_argmin(a2, a1, z, w, lo, hi)
        problem.objective_at_optimum = a2 * x * x + a1 * x + a0 + float(w @ np.abs(x - z))
        return x, "piecewise-quadratic"
    if objective.rms_only and len(problem.scenarios) == 1:
        v = problem.scenarios[0].parts.velocity
        ss = float(v.slope @ v.slope)
        x = -float(v.offset @ v.slope) / ss if ss > 0 else lo
        return min(max(x, lo), hi), "least-squares"

    def f(a):
        vals = [sc.weight * objective.value(sc, a) for sc in problem.scenarios]
        return float(max(vals) if problem.aggregate == "max" else sum(vals))

    return convex_scalar_min(f, lo, hi, problem.kink_scale), "convex-scalar"


def convex_scalar_min(f, lo, hi, kink_scale: float) -> float:
    """Minimise a convex function of one variable on ``[lo, hi]`` (bounded Brent to ~1e-13 relative).

    Parameters
    ----------
    f : callable
        Convex function of a float.
    lo, hi : float
        Interval (``hi`` may be inf: then a finite bracket is found by guarded doubling).
    kink_scale : float
        A compliance beyond which the motor velocity only grows [rad/(N·m)].
    """
    from scipy.optimize import minimize_scalar

    if not np.isfinite(hi):
        hi = max(lo, 0.0) + 10.0 * kink_scale
        for _ in range(200):  # a convex objective that still decreases here is unbounded below
            if f(hi * 2) >= f(hi):  # no longer decreasing: the convex minimiser lies below 2h, not below h
                hi *= 2
                break
            hi *= 2
        else:
            raise SolverError("the objective keeps decreasing with compliance: set max_compliance_rad_per_nm",
                              "unbounded")
    if hi - lo <= 0:
        return lo
    best = float(minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13 * max(1.0, hi)}).x)
    if f(hi) < f(best):
        best = hi
    if f(lo) <= f(best):  # ties go to the smallest compliance
        best = lo
    return best


def argmin_sorted_batch(a2, a1, zs, cum, scale, lo, hi) -> np.ndarray:
    """:func:`argmin_sorted` for ``K`` problems that share their kinks, with a weight scale per problem.

    Problem ``k`` minimises ``a2[k] α² + a1[k] α + scale[k] Σ_j w_j|α - zs_j|`` on
    ``[lo[k], hi[k]]`` (e.g. one gear ratio per column: the kinks do not depend on the
    ratio and the Coulomb weights scale with it). The binary search over the kinks runs
    for all problems at once: :math:`O(K\\log k)` work, no ``(k, K)`` array.

    Parameters
    ----------
    a2, a1 : ndarray, shape (K,)
        Quadratic and linear coefficients.
    zs : ndarray, shape (k,)
        Shared kinks in increasing order [rad/(N·m)].
    cum : ndarray, shape (k + 1,)
        ``0`` followed by the cumulative sums of the shared non-negative weights.
    scale : ndarray, shape (K,)
        Non-negative factor of the weights of each problem [-].
    lo, hi : ndarray, shape (K,)
        Feasible intervals (``hi`` may be inf).

    Returns
    -------
    ndarray, shape (K,)
        The minimisers, with the same tie-break as :func:`argmin_sorted` (smallest compliance).
    """
    a2, a1, scale = np.asarray(a2, float), np.asarray(a1, float), np.asarray(scale, float)
    k = zs.shape[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        free = np.where(a2 > 0, -a1 / np.where(a2 > 0, 2.0 * a2, 1.0), np.where(a1 >= 0, -np.inf, np.inf))
    if k == 0:
        return np.minimum(np.maximum(free, lo), hi)
    total = float(cum[k])
    target = 0.5 * (scale * total - a1)
    a = np.zeros(a2.shape, np.intp)
    b = np.full(a2.shape, k, np.intp)
    for _ in range(k.bit_length() + 1):  # first kink where the subgradient's upper end reaches 0 (k: none)
        open_ = a < b
        if not open_.any():
            break
        mid = (a + b) // 2
        m_ = np.minimum(mid, k - 1)
        up = a2 * zs[m_] + scale * cum[m_ + 1] >= target
        b = np.where(open_ & up, mid, b)
        a = np.where(open_ & ~up, mid + 1, a)
    j = a
    jc = np.minimum(j, k - 1)
    s_j = scale * (2.0 * cum[j] - total)
    at_kink = (j < k) & (2.0 * a2 * zs[jc] + a1 + s_j <= 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        stationary = -(a1 + s_j) / np.where(a2 > 0, 2.0 * a2, 1.0)
    x = np.where(at_kink, zs[jc], np.where(a2 > 0, stationary, np.where(j == k, np.inf, -np.inf)))
    x = np.where(scale > 0, x, free)  # weightless kinks: the smooth part alone (flat: the smallest compliance)
    return np.minimum(np.maximum(x, lo), hi)


def argmin_sorted_ranges(a2, a1, zs, cum, start, count, scale, lo, hi) -> np.ndarray:
    """:func:`argmin_sorted_batch` where problem ``p`` has its own run of the kinks, ``zs[start_p:start_p + count_p]``.

    For the segments of a nonlinear spring at many gear ratios at once: the kinks sorted by
    (segment, z) once, each (segment, ratio) problem searching its segment's run, the weights
    scaled by the ratio.

    Parameters
    ----------
    a2, a1 : ndarray, shape (P,)
        Quadratic and linear coefficients.
    zs : ndarray, shape (k,)
        Kinks, increasing within each run [rad/(N·m)].
    cum : ndarray, shape (k + 1,)
        ``0`` followed by the cumulative sums of the non-negative weights, in the order of ``zs``.
    start, count : ndarray of int, shape (P,)
        Each problem's run.
    scale : ndarray, shape (P,)
        Non-negative factor of the weights of each problem [-].
    lo, hi : ndarray, shape (P,)
        Feasible intervals.

    Returns
    -------
    ndarray, shape (P,)
        The minimisers (smallest, as :func:`argmin_sorted`).
    """
    a2, a1, scale = np.asarray(a2, float), np.asarray(a1, float), np.asarray(scale, float)
    start, count = np.asarray(start, np.intp), np.asarray(count, np.intp)
    with np.errstate(divide="ignore", invalid="ignore"):
        free = np.where(a2 > 0, -a1 / np.where(a2 > 0, 2.0 * a2, 1.0), np.where(a1 >= 0, -np.inf, np.inf))
    k = zs.shape[0]
    if k == 0:
        return np.minimum(np.maximum(free, lo), hi)
    base = cum[start]
    total = cum[start + count] - base
    target = 0.5 * (scale * total - a1)
    a = np.zeros(a2.shape, np.intp)
    b = count.copy()
    for _ in range(int(count.max(initial=0)).bit_length() + 1):
        open_ = a < b
        if not open_.any():
            break
        mid = (a + b) // 2
        i = np.minimum(start + mid, k - 1)
        up = a2 * zs[i] + scale * (cum[i + 1] - base) >= target
        b = np.where(open_ & up, mid, b)
        a = np.where(open_ & ~up, mid + 1, a)
    j = a
    i = np.minimum(start + j, k - 1)
    s_j = scale * (2.0 * (cum[start + j] - base) - total)
    at_kink = (j < count) & (2.0 * a2 * zs[i] + a1 + s_j <= 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        stationary = -(a1 + s_j) / np.where(a2 > 0, 2.0 * a2, 1.0)
    x = np.where(at_kink, zs[i], np.where(a2 > 0, stationary, np.where(j == count, np.inf, -np.inf)))
    x = np.where((scale > 0) & (count > 0), x, free)
    return np.minimum(np.maximum(x, lo), hi)
