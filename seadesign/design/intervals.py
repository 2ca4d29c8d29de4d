r"""One-dimensional kernels of the exact designs: unions of intervals and piecewise quadratics on them.

A linear spring has one design variable, the compliance :math:`\alpha`. Whatever the
model, a design reduces to two objects on the real line:

* a **feasible set**, the points that every per-sample limit allows. Each sample allows a
  union of closed intervals; the set every sample allows is the complement of the union of
  what each forbids (:func:`feasible_set`), found with one sort;
* an **objective** that is a quadratic on each *piece* between sorted breakpoints, with
  its own value *at* each breakpoint (eq. 8 with the Coulomb sign kept is such a function:
  at a breakpoint some motor velocity is zero and its sign is 0, neither side's).

:func:`minimize_pieces` returns the global minimiser of such a function on such a set,
exactly (up to rounding): on every elementary open interval it clips the vertex of that
piece's quadratic into the interval (and into any per-piece sublevel set, e.g. an RMS
limit, which is one interval per piece for a convex quadratic), and it evaluates every
elementary end point with its own value. Everything is vectorised: O(N log N) for N
breakpoints and interval ends.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["abs_affine_interval", "feasible_set", "in_set", "quadratic_sublevel", "minimize_pieces",
           "minimize_rows", "points_inside"]


def abs_affine_interval(offset, slope, bound):
    r"""The closed interval :math:`\{\alpha : |o + s\alpha| \le B\}` per sample, ``(lo, hi)`` arrays.

    Parameters
    ----------
    offset, slope : ndarray
        :math:`o_i, s_i` of the affine quantity (same shape).
    bound : float
        :math:`B \ge 0` [unit of the quantity].

    Returns
    -------
    lo, hi : ndarray
        The interval's ends; ``(-inf, inf)`` where ``s = 0`` and ``|o| <= B``, and an empty
        interval ``(inf, -inf)`` where ``s = 0`` and ``|o| > B``.
    """
    o, s = np.asarray(offset, dtype=float), np.asarray(slope, dtype=float)
    moving = s != 0
    safe = np.where(moving, s, 1.0)
    a, b = (-bound - o) / safe, (bound - o) / safe
    lo = np.where(moving, np.minimum(a, b), np.where(np.abs(o) <= bound, -np.inf, np.inf))
    hi = np.where(moving, np.maximum(a, b), np.where(np.abs(o) <= bound, np.inf, -np.inf))
    return lo, hi


def feasible_set(forbidden_lo, forbidden_hi, lower: float, upper: float):
    """The closed intervals of ``[lower, upper]`` outside every open interval ``(forbidden_lo, forbidden_hi)``.

    The half-lines among the forbidden intervals (most of what peak limits forbid) only move the
    two outer ends, so they are reduced first and only the bounded intervals that reach between
    those ends are sorted.

    Parameters
    ----------
    forbidden_lo, forbidden_hi : ndarray
        Open intervals that some sample forbids (empty ones, ``lo >= hi``, are ignored).
    lower, upper : float
        The compliance bounds [rad/(N·m)] (``upper`` may be inf).

    Returns
    -------
    lo, hi : ndarray
        Disjoint, sorted closed intervals (a single point where ``lo == hi``); empty arrays if
        nothing is feasible.
    """
    fl, fh = np.ravel(forbidden_lo), np.ravel(forbidden_hi)
    keep = fl < fh
    fl, fh = fl[keep], fh[keep]
    left, right = fl == -np.inf, fh == np.inf
    if np.any(left & right):
        return np.empty(0), np.empty(0)
    # the set lies in [lo_end, hi_end]: the half-lines (-inf, a) and (b, inf) are open at a and b
    lo_end = max(float(lower), float(np.max(fh[left])) if left.any() else -np.inf)
    hi_end = min(float(upper), float(np.min(fl[right])) if right.any() else np.inf)
    if not lo_end <= hi_end:
        return np.empty(0), np.empty(0)
    inner = ~left & ~right & (fh > lo_end) & (fl < hi_end)  # a bounded interval that reaches into it
    fl, fh = fl[inner], fh[inner]
    order = np.argsort(fl, kind="stable")
    fl, fh = fl[order], fh[order]
    reach = np.maximum.accumulate(fh) if fh.size else fh
    gap_lo = np.concatenate(([-np.inf], reach))  # a gap starts where every earlier interval has ended
    gap_hi = np.concatenate((fl, [np.inf]))
    ok = gap_hi >= gap_lo
    lo, hi = np.maximum(gap_lo[ok], lo_end), np.minimum(gap_hi[ok], hi_end)
    ok = (hi >= lo) & (lo < np.inf) & (hi > -np.inf)
    return lo[ok], hi[ok]


def in_set(x, set_lo, set_hi) -> np.ndarray:
    """Whether each ``x`` lies in the sorted disjoint closed intervals ``[set_lo, set_hi]``.

    Parameters
    ----------
    x : ndarray
        Points.
    set_lo, set_hi : ndarray
        From :func:`feasible_set`.
    """
    j = np.searchsorted(set_lo, x, side="right") - 1
    ok = j >= 0
    jj = np.where(ok, j, 0)
    return ok & (x <= set_hi[jj]) if set_hi.size else np.zeros(np.shape(x), dtype=bool)


def quadratic_sublevel(c2, c1, c0, level):
    r"""The interval :math:`\{\alpha : c_2\alpha^2 + c_1\alpha + c_0 \le L\}` for convex quadratics (``c2 >= 0``).

    Parameters
    ----------
    c2, c1, c0 : ndarray
        Coefficients, one quadratic per entry (``c2 >= 0``).
    level : float or ndarray
        :math:`L`.

    Returns
    -------
    lo, hi : ndarray
        The ends; ``(inf, -inf)`` where the set is empty.
    """
    c2, c1, c0 = (np.asarray(c, dtype=float) for c in (c2, c1, c0))
    c0 = c0 - level
    quad = c2 > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = c1 * c1 - 4.0 * c2 * c0
        root = np.sqrt(np.maximum(disc, 0.0))
        # the two roots without cancellation: q = -(c1 + sign(c1)·√disc)/2, roots q/c2 and c0/q
        q = -0.5 * (c1 + np.where(c1 >= 0, root, -root))
        r1 = np.where(q != 0, c0 / np.where(q != 0, q, 1.0), 0.0)
        r2 = q / np.where(quad, c2, 1.0)
        qlo, qhi = np.minimum(r1, r2), np.maximum(r1, r2)
        qlo, qhi = np.where(disc >= 0, qlo, np.inf), np.where(disc >= 0, qhi, -np.inf)
        # linear (c2 = 0): c1 α + c0 <= 0
        lin_lo = np.where(c1 < 0, -c0 / np.where(c1 != 0, c1, 1.0), np.where((c1 == 0) & (c0 > 0), np.inf, -np.inf))
        lin_hi = np.where(c1 > 0, -c0 / np.where(c1 != 0, c1, 1.0), np.where((c1 == 0) & (c0 > 0), -np.inf, np.inf))
    lo, hi = np.where(quad, qlo, lin_lo), np.where(quad, qhi, lin_hi)
    everywhere = np.isposinf(level) & np.ones_like(c0, dtype=bool)  # no finite quadratic reaches an infinite level
    return np.where(everywhere, -np.inf, lo), np.where(everywhere, np.inf, hi)


def minimize_pieces(breaks, state_of_point, a2, a1, a0, set_lo, set_hi, sublevels=(), inside=None):
    r"""Global minimiser of a piecewise quadratic on a union of closed intervals.

    The function is :math:`a_2\alpha^2 + a_{1,k}\alpha + a_{0,k}` with state ``k`` on the open
    interval between the ``(k-1)``-th and ``k``-th sorted breakpoints (state 0 below the first),
    and state ``state_of_point[j]`` *at* the distinct breakpoint ``j``.

    Parameters
    ----------
    breaks : ndarray, shape (N,)
        Sorted breakpoints, repeats allowed (one per event).
    state_of_point : callable
        ``points -> states``: the state at each point (a breakpoint's own state at a breakpoint).
    a2 : float
        The quadratic coefficient, the same in every state.
    a1, a0 : ndarray, shape (N + 1,)
        The other coefficients of each state.
    set_lo, set_hi : ndarray
        The feasible set (:func:`feasible_set`), inside the compliance bounds.
    sublevels : sequence of (c2, c1, c0, level)
        Further constraints ``c2 α² + c1[k] α + c0[k] <= level`` per state ``k`` (e.g. an RMS
        limit), each convex in every state (``c2 >= 0``).
    inside : tuple of ndarray, optional
        :func:`points_inside` of ``breaks``, when the caller keeps it (e.g. per trajectory).

    Returns
    -------
    tuple or None
        ``(alpha, value, state)`` of the minimiser, or None if nothing is feasible.
        Among minimisers within rounding the smallest compliance is returned.
    """
    if set_lo.size == 0:
        return None
    if set_lo.size == 1 and not sublevels and a2 > 0:  # the common case, with fewer and smaller arrays
        return _minimize_interval(breaks, state_of_point, a2, a1, a0, float(set_lo[0]), float(set_hi[0]),
                                  points_inside(breaks) if inside is None else inside)
    # candidates 1: every end of the set that is not a breakpoint, with its own state
    pts = np.unique(np.concatenate((set_lo, set_hi)))
    pts = pts[np.isfinite(pts)]
    j = np.searchsorted(breaks, pts)
    at_break = (j < breaks.size) & (breaks[np.minimum(j, breaks.size - 1)] == pts) if breaks.size else np.zeros(
        pts.size, dtype=bool)
    pts = pts[~at_break]  # a breakpoint's own value is a rounding artefact but for an isolated point
    pk = state_of_point(pts)
    ok = _meets(sublevels, pk, pts)
    pts, pk = pts[ok], pk[ok]
    # candidates 2: the open elementary intervals (a piece inside one interval of the set), no sort needed
    left, right, k = _pieces_in(breaks, set_lo, set_hi)
    lo, hi = left, right
    for c2, c1, c0, level in sublevels:
        slo, shi = quadratic_sublevel(c2, c1[k], c0[k], level)
        lo, hi = np.maximum(lo, slo), np.minimum(hi, shi)
    live = lo <= hi
    lo, hi, k, left, right = lo[live], hi[live], k[live], left[live], right[live]
    b1 = a1[k]
    if a2 > 0:  # convex in every piece: its vertex, clipped
        seg_x, seg_k = np.clip(-b1 / (2.0 * a2), lo, hi), k
    else:  # linear or concave in every piece: an end of each interval
        seg_x, seg_k = np.concatenate((lo, hi)), np.concatenate((k, k))
        left, right = np.concatenate((left, left)), np.concatenate((right, right))
        grows = np.isinf(seg_x) & (a2 == 0) & (a1[seg_k] * np.sign(seg_x) >= 0)  # an end it increases towards
        seg_x, seg_k, left, right = seg_x[~grows], seg_k[~grows], left[~grows], right[~grows]
    if np.any(~np.isfinite(seg_x)):
        raise ValueError("the energy decreases without bound as the compliance grows: give max_compliance_rad_per_nm")
    # an open interval's infimum at one of its ends: a point just inside (the end belongs to another state)
    width = right - left
    step = np.minimum(0.25 * width, 1e-12 * np.maximum(np.abs(seg_x), 1e-300))
    seg_x = np.where(seg_x <= left, left + step, np.where(seg_x >= right, right - step, seg_x))
    if seg_x.size == 0 and pts.size == 0 and breaks.size:  # only isolated feasible points remain: breakpoints
        pts = np.unique(breaks[in_set(breaks, set_lo, set_hi)])
        pk = state_of_point(pts)
        ok = _meets(sublevels, pk, pts)
        pts, pk = pts[ok], pk[ok]
    cand_x = np.concatenate((pts, seg_x))
    cand_k = np.concatenate((pk, seg_k))
    if cand_x.size == 0:
        return None
    value = a2 * cand_x * cand_x + a1[cand_k] * cand_x + a0[cand_k]
    best = float(np.min(value))
    tie = value <= _tie_level(best)
    j = int(np.flatnonzero(tie)[np.argmin(cand_x[tie])])
    xb, kb = float(cand_x[j]), int(cand_k[j])
    return xb, float(value[j]), kb


def minimize_rows(breaks, state_of_point, a2, a1, a0, lo: float, hi: float):
    r""":func:`minimize_pieces` for ``K`` functions at once, each convex in every piece, on one interval.

    Row ``j`` is :math:`a_{2,j}\alpha^2 + a_{1,jk}\alpha + a_{0,jk}` in state ``k`` on
    :math:`[\mathrm{lo}, \mathrm{hi}]`, over the same breakpoints (e.g. one design per gear
    ratio: the standstill windows do not depend on it). The candidates and the choice among
    them are :func:`minimize_pieces`'s, as 2-D arrays (rows × the pieces inside the interval).

    Parameters
    ----------
    breaks : ndarray, shape (N,)
        Sorted breakpoints, repeats allowed.
    state_of_point : callable
        ``points -> states`` (as for :func:`minimize_pieces`).
    a2 : ndarray, shape (K,)
        Quadratic coefficients, all positive.
    a1, a0 : ndarray, shape (K, N + 1)
        The other coefficients of each row and state.
    lo, hi : float
        The interval, ``lo <= hi`` (``hi`` may be inf) [rad/(N·m)].

    Returns
    -------
    alpha, value : ndarray, shape (K,)
        The minimiser of each row (the smallest among minimisers within rounding) and its value.
    """
    K, n = a2.size, breaks.size
    kl, kh = int(breaks.searchsorted(lo, "right")), int(breaks.searchsorted(hi, "left"))
    ends = [e for e, at in ((lo, kl > 0 and breaks[kl - 1] == lo), (hi, kh < n and breaks[kh] == hi))
            if math.isfinite(e) and not at]
    if not ends and hi <= lo and math.isfinite(lo):  # an isolated point at a breakpoint
        ends = [lo]
    cand_x, cand_v = [], []
    if hi > lo:  # the non-empty pieces kl … kh, the same for every row
        inner = breaks[kl:kh]
        left, right = np.concatenate(((lo,), inner)), np.concatenate((inner, (hi,)))
        live = np.flatnonzero(right > left)
        left, right, cols = left[live], right[live], kl + live
        b1 = a1[:, cols]
        x = b1 * (-0.5 / a2)[:, None]  # the vertex, clipped into its piece and then moved just inside an end
        quarter = 0.25 * (right - left)
        with np.errstate(invalid="ignore"):  # an infinite end is never an end the vertex is clipped to
            in_left = left + np.minimum(quarter, 1e-12 * np.maximum(np.abs(left), 1e-300))
            in_right = right - np.minimum(quarter, 1e-12 * np.maximum(np.abs(right), 1e-300))
        x = np.where(x <= left, in_left, np.where(x >= right, in_right, x))
        cand_x.append(x)
        cand_v.append(a2[:, None] * x * x + b1 * x + a0[:, cols])
    if ends:
        pts = np.array(ends)
        k = state_of_point(pts)
        cand_x.append(np.broadcast_to(pts, (K, pts.size)))
        cand_v.append(a2[:, None] * pts * pts + a1[:, k] * pts + a0[:, k])
    if not cand_x:
        return np.full(K, np.nan), np.full(K, np.nan)
    cx, cv = np.concatenate(cand_x, axis=1), np.concatenate(cand_v, axis=1)
    best = cv.min(axis=1)
    tie = cv <= _tie_level(best)[:, None]
    pick = np.argmin(np.where(tie, cx, np.inf), axis=1)
    rows = np.arange(K)
    return cx[rows, pick], cv[rows, pick]


def points_inside(breaks):
    r"""Each piece's points just inside its ends, whether it is empty, and its ends: five arrays of ``N + 1``.

    Piece ``k`` lies between breakpoints ``k - 1`` and ``k`` (infinite ends outside them); the point
    just inside an end is the end moved by :math:`\min(w/4, 10^{-12}|x|)` towards the piece's inside,
    as :func:`minimize_pieces` places an infimum at an open end.

    Parameters
    ----------
    breaks : ndarray, shape (N,)
        Sorted breakpoints.
    """
    left = np.concatenate(([-np.inf], breaks))
    right = np.concatenate((breaks, [np.inf]))
    quarter = 0.25 * (right - left)
    with np.errstate(invalid="ignore"):
        in_left = left + np.minimum(quarter, 1e-12 * np.maximum(np.abs(left), 1e-300))
        in_right = right - np.minimum(quarter, 1e-12 * np.maximum(np.abs(right), 1e-300))
    return in_left, in_right, right <= left, left, right


def _minimize_interval(breaks, state_of_point, a2, a1, a0, lo, hi, inside):
    """:func:`minimize_pieces` on one interval ``[lo, hi]`` without sublevels, ``a2 > 0``: the same candidates.

    The pieces' candidates are ordered as the pieces are, so among ties the first is the smallest.
    """
    n = breaks.size
    kl, kh = int(breaks.searchsorted(lo, "right")), int(breaks.searchsorted(hi, "left"))
    # the ends that are not breakpoints, with their own state (kl above lo, kh below hi; no event at either)
    ends = [(e, k) for e, k, at in ((lo, kl, kl > 0 and breaks[kl - 1] == lo), (hi, kh, kh < n and breaks[kh] == hi))
            if math.isfinite(e) and not at]
    if not ends and hi <= lo and math.isfinite(lo):  # an isolated point at a breakpoint: its own state
        ends = [(lo, int(state_of_point(np.array([lo]))[0]))]
    cands = [(e, a2 * e * e + float(a1[k]) * e + float(a0[k]), k) for e, k in ends]
    best = min((c[1] for c in cands), default=math.inf)
    if hi > lo:  # pieces kl … kh, between lo, the breakpoints inside and hi: views of the kept arrays
        in_left, in_right, empty = (a[kl:kh + 1] for a in inside[:3])
        left, right = inside[3][kl:kh + 1], inside[4][kl:kh + 1]
        b1, b0 = a1[kl:kh + 1], a0[kl:kh + 1]
        x = b1 * (-0.5 / a2)  # the vertex, clipped into its (non-empty) piece and then moved just inside an end
        x = np.where(x <= left, in_left, np.where(x >= right, in_right, x))
        v = a2 * x * x + b1 * x + b0
        v[empty] = np.inf
        for j in {0, kh - kl}:  # the first and last pieces end at lo and hi: their candidates again, as numbers
            lj = lo if j == 0 else float(left[j])
            rj = hi if j == kh - kl else float(right[j])
            if not rj > lj:
                v[j] = np.inf
                continue
            c1, xj = float(b1[j]), min(max(float(b1[j]) * (-0.5 / a2), lj), rj)
            step = min(0.25 * (rj - lj), 1e-12 * max(abs(xj), 1e-300))
            xj = lj + step if xj <= lj else rj - step if xj >= rj else xj
            x[j], v[j] = xj, a2 * xj * xj + c1 * xj + float(b0[j])
        best = min(best, float(v.min()))
        tie = v <= _tie_level(best)
        j = int(tie.argmax())
        if tie[j]:  # the candidates follow the pieces' order: the first tie is the smallest
            cands.append((float(x[j]), float(v[j]), kl + j))
    if not cands:
        return None
    level = _tie_level(best)
    return min((c for c in cands if c[1] <= level), key=lambda c: c[0])

def _pieces_in(breaks, set_lo, set_hi):
    """The open elementary intervals of the pieces inside the set: ``(left, right, state)`` of each non-empty one.

    Piece ``k`` is the open interval between the ``(k-1)``-th and ``k``-th sorted breakpoints; each
    set interval ``[L, H]`` meets the pieces from the one just above ``L`` to the one just below ``H``.
    """
    n = breaks.size
    kl = np.searchsorted(breaks, set_lo, side="right")  # the piece just above L: breakpoints <= L
    kh = np.searchsorted(breaks, set_hi, side="left")  # the piece just below H: breakpoints < H
    cnt = np.where(set_hi > set_lo, kh - kl + 1, 0)
    j = np.repeat(np.arange(cnt.size), cnt)
    k = np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt) + kl[j]
    pl = np.where(k > 0, breaks[np.maximum(k - 1, 0)] if n else 0.0, -np.inf)
    pr = np.where(k < n, breaks[np.minimum(k, n - 1)] if n else 0.0, np.inf)
    left, right = np.maximum(pl, set_lo[j]), np.minimum(pr, set_hi[j])
    ok = right > left
    return left[ok], right[ok], k[ok]


def _tie_level(best):
    """The largest value that ties with ``best`` (1e-12 relative, for rounding); ties go to the smallest compliance."""
    return best + 1e-12 * np.maximum(np.abs(best), 1e-300) + 1e-300


def _meets(sublevels, k, x) -> np.ndarray:
    ok = np.ones(x.shape, dtype=bool)
    for c2, c1, c0, level in sublevels:
        ok &= c2 * x * x + c1[k] * x + c0[k] <= level
    return ok
