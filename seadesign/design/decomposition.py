r"""The one-dimensional machinery of the exact nonlinear-spring solver (:mod:`~seadesign.design.separable`).

Each segment's eq. 9 is a convex piecewise quadratic :math:`f_s(\alpha) = a_{2s}\alpha^2 + a_{1s}\alpha
+ \sum_k w_k|\alpha - z_k|` on a box; the elongation limits couple the segments through one
linear form per side, and the RMS limits through one quadratic each. This module holds what
solves that: every segment's minimiser at once (:class:`_Kinks`), each side's coupling as an exact
polyline in its multiplier (:class:`_Curve`), the multiplier search, the shared segment of two
binding sides, and :func:`solve_arrays`, the solver on plain arrays that
:mod:`~seadesign.design.separable` (which builds those arrays from a design problem) and the
gear-ratio sweep call. The proof of exactness is in :mod:`~seadesign.design.separable`.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InfeasibleDesignError, SolverError

__all__ = ["solve_arrays"]

_EPS = np.finfo(float).eps
_LOWER, _UPPER = "min_compliance_rad_per_nm", "max_compliance_rad_per_nm"
#: Relative slack within which a coupling counts as met or tight (far below FEASIBILITY_RTOL).
_TIGHT = 1e-12
#: Relative rounding of a multiplier within which a minimiser counts as arrived at a kink.
_ARRIVE = 1e-14


class _Kinks:
    """Kinks sorted by (segment, z), with per-segment cumulative weights."""

    def __init__(self, z, w, seg, m, z_sorted: bool = False):
        order = np.arange(z.size) if z_sorted else np.argsort(z)
        small = np.int16 if m < 2**15 else np.intp  # a stable radix sort for 16-bit keys
        order = order[np.argsort(seg[order].astype(small), kind="stable")]  # exact (segment, z) order
        self._sums(z[order], w[order], seg[order], m)

    @classmethod
    def grouped(cls, z, w, seg, m):
        """From kinks already in (segment, z) order (e.g. a :class:`~seadesign.design.segmentation.Segmentation`'s)."""
        self = object.__new__(cls)
        self._sums(z, w, seg, m)
        return self

    def _sums(self, z, w, seg, m):
        self.m = m
        self.z, self.w, self.seg = z, w, seg
        self.nk = self.z.size
        self.cnt = np.bincount(self.seg, minlength=m)
        ends = np.add.accumulate(self.cnt)
        self.start = ends - self.cnt
        c0 = np.concatenate([[0.0], np.add.accumulate(self.w)])
        self.W = c0[ends] - c0[self.start]  # total weight per segment
        # Σ w sign(α - z) just right of each kink, and just left of it (the previous kink's right value)
        self.S_right = 2 * (c0[1:] - c0[self.start][self.seg]) - self.W[self.seg]
        self.S_left = np.empty(self.nk)
        if self.nk:
            self.S_left[1:] = self.S_right[:-1]
            first = self.start[self.cnt > 0]
            self.S_left[first] = -self.W[self.seg[first]]

    def scaled(self, c: float) -> "_Kinks":
        """The same kinks with every weight times ``c > 0`` (the sums scale with it)."""
        out = object.__new__(type(self))
        out.m, out.z, out.seg, out.nk, out.cnt, out.start = self.m, self.z, self.seg, self.nk, self.cnt, self.start
        out.w, out.W, out.S_right, out.S_left = c * self.w, c * self.W, c * self.S_right, c * self.S_left
        return out

    def ends(self, lo, hi):
        """``(s_at(lo, False), s_at(hi, True))`` in one pass: the sign sums and kink counts at a box's ends."""
        if not self.nk:
            zero = np.zeros(self.m), np.zeros(self.m, np.intp)
            return zero, zero
        below = np.empty((2, self.nk), bool)
        np.less_equal(self.z, lo[self.seg], out=below[0])
        np.less(self.z, hi[self.seg], out=below[1])
        has = self.cnt > 0
        n = np.zeros((2, self.m), np.intp)
        n[:, has] = np.add.reduceat(below, self.start[has], axis=1)
        idx = np.minimum(self.start + n, self.nk - 1)
        S = np.where(n < self.cnt, self.S_left[idx], self.W)
        return (S[0], n[0]), (S[1], n[1])

    def argmin(self, A2, A1, lo, hi):
        """Smallest minimiser of A2 α² + A1 α + Σ w|α - z| on [lo, hi], every segment at once."""
        m = self.m
        if self.nk:
            d_right = 2 * A2[self.seg] * self.z + (A1[self.seg] + self.S_right)
            j = np.bincount(self.seg, d_right < 0, m).astype(np.intp)  # kinks left of the minimiser
            has = j < self.cnt
            idx = np.minimum(self.start + j, self.nk - 1)
            zk = self.z[idx]
            S = np.where(has, self.S_left[idx], self.W)  # on the piece that ends at kink idx
            prev = np.where(j > 0, self.z[np.maximum(self.start + j - 1, 0)], -np.inf)
        else:
            has, zk, S, prev = np.zeros(m, bool), np.zeros(m), np.zeros(m), np.full(m, -np.inf)
        base = A1 + S
        at_kink = has & (2 * A2 * zk + base <= 0)
        pos = A2 > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            root = np.where(pos, -base / np.where(pos, 2 * A2, 1.0), np.where(base < 0, np.inf, -np.inf))
        root = np.maximum(np.where(has, np.minimum(root, zk), root), prev)  # on its piece despite rounding
        return np.minimum(np.maximum(np.where(at_kink, zk, root), lo), hi)


class _Curve:
    r"""The coupling :math:`C(\lambda) = \sum_s g_s\alpha_s(\lambda)` of one side, as an exact polyline.

    Built for the segments ``segs`` (``g > 0``, finite ``lo < hi``); ``ends`` is
    ``K.ends(lo, hi)``, shared by both sides. Each segment's kinks inside its
    box, framed by the box ends (kinks of infinite weight), give the multiplier thresholds
    ``mu_p = -d⁺/g`` (the minimiser arrives at the kink) and ``mu_m = -d⁻/g`` (it leaves it),
    non-increasing along the segment's block.
    """

    @classmethod
    def build(cls, K, A2, A1, lo, hi, sides, ends):
        """The curves of several sides ``[(g, segs), ...]`` (disjoint ``segs``), their kinks in one pass.

        ``hi`` is the minimiser at zero multiplier (so ``alpha0 = hi[segs]``)."""
        (S_lo, n_le), (S_hi, n_lt) = ends
        sizes = [sg.size for _, sg in sides]
        segs = np.concatenate([sg for _, sg in sides])
        gs = np.concatenate([g[sg] for g, sg in sides])
        ns = segs.size
        k_in = (n_lt - n_le)[segs]  # kinks strictly inside the box: a contiguous run of each segment
        kb = k_in + 2
        top = np.add.accumulate(kb)
        off = top - kb
        N = int(top[-1]) if ns else 0
        j = np.arange(ns).repeat(kb)
        x, Sl, Sr = np.empty(N), np.empty(N), np.empty(N)
        first, last = off, top - 1
        x[first], Sr[first], Sl[first] = lo[segs], S_lo[segs], 0.0
        x[last], Sl[last], Sr[last] = hi[segs], S_hi[segs], 0.0
        tot = N - 2 * ns
        if tot:
            run = np.arange(tot) - (np.add.accumulate(k_in) - k_in).repeat(k_in)
            src = (K.start + n_le)[segs].repeat(k_in) + run
            dst = (first + 1).repeat(k_in) + run
            x[dst], Sl[dst], Sr[dst] = K.z[src], K.S_left[src], K.S_right[src]
        a2, a1 = A2[segs], A1[segs]
        gj = gs[j]
        d = 2 * a2[j] * x + a1[j]
        mu_p, mu_m = -(d + Sr) / gj, -(d + Sl) / gj
        mu_p[last], mu_m[first] = -np.inf, np.inf
        curved = a2 > 0
        rate = np.where(curved, -gs / np.where(curved, 2 * a2, 1.0), 0.0)  # dα/dλ on a piece
        # the slope of each segment just right of λ = 0 (leaving a kink at 0 has happened)
        k0 = top - np.add.reduceat(mu_p <= 0, off) if ns else top
        slope0 = np.where(mu_m[k0] > 0, 0.0, rate)
        # the events λ > 0 of each side: where a minimiser arrives at a kink and where it leaves it
        sq = (gs * rate)[j]  # dC/dλ of each kink's segment on a piece (<= 0)
        enter = (mu_p > 0) & (mu_p < np.inf)  # the minimiser arrives at the kink: its slope goes to 0
        leave = (mu_m > 0) & (mu_m < np.inf) & curved[j]  # ... and leaves it: back to the segment's rate
        jump = None
        if not curved.all():  # a2 = 0: the minimiser jumps from the next kink down to this one as it arrives
            jump = np.zeros(N)
            flat = ~curved[j][:-1]
            jump[:-1][flat] = (gj[:-1] * (x[:-1] - x[1:]))[flat]
        out, s0 = [], 0
        for (g, _), size in zip(sides, sizes):
            cv = object.__new__(cls)
            n0 = int(off[s0]) if size else 0
            n1 = int(top[s0 + size - 1]) if size else 0
            sl, kn = slice(s0, s0 + size), slice(n0, n1)
            cv.segs, cv.g, cv.a2, cv.a1, cv.rate = segs[sl], gs[sl], a2[sl], a1[sl], rate[sl]
            cv.off, cv.top = off[sl] - n0, top[sl] - n0
            cv.x, cv.Sl, cv.mu_p, cv.mu_m = x[kn], Sl[kn], mu_p[kn], mu_m[kn]
            cv.Cmin = float(cv.g @ lo[cv.segs])
            cv.alpha0 = hi[cv.segs]
            cv.C0 = float(cv.g @ cv.alpha0)
            e, lv = enter[kn], leave[kn]
            lam = np.concatenate((mu_p[kn][e], mu_m[kn][lv]))
            dB = np.concatenate((-sq[kn][e], sq[kn][lv]))
            J = None if jump is None else np.concatenate((jump[kn][e], np.zeros(int(lv.sum()))))
            cv._polyline(lam, dB, J, float(cv.g @ slope0[sl]))
            out.append(cv)
            s0 += size
        return out

    def _polyline(self, lam, dB, J, B0):
        r""":math:`C(\lambda)` through its events (multiplier, slope change, jump or None), from :math:`C(0)`.

        Vertices ``(PL, PY)`` in increasing :math:`\lambda`; a jump is a vertical drop, two vertices at one
        :math:`\lambda` (without jumps, one vertex per event)."""
        order = lam.argsort()
        lam, dB = lam[order], dB[order]
        ne = lam.size
        after = np.empty(ne)
        if ne:
            B_before = np.empty(ne)
            B_before[0] = B0
            np.add.accumulate(dB[:-1], out=B_before[1:])
            B_before[1:] += B0
            step = np.empty(ne)
            step[0] = lam[0]
            np.subtract(lam[1:], lam[:-1], out=step[1:])
            inc = B_before * step
            if J is not None:
                J = J[order]
                inc += J
            np.add.accumulate(inc, out=after)
            after += self.C0
        if J is None:
            PY, PL = np.empty(ne + 1), np.empty(ne + 1)
            PY[1:], PL[1:] = after, lam
        else:
            PY, PL = np.empty(2 * ne + 1), np.empty(2 * ne + 1)
            PY[1::2], PY[2::2] = after - J, after
            PL[1::2] = PL[2::2] = lam
        PY[0], PL[0] = self.C0, 0.0
        self.PY = np.maximum(np.minimum.accumulate(PY), self.Cmin)  # non-increasing, down to Σ g lo
        self.PL = PL
        self._nPY = -self.PY
        # piece k joins vertices k and k+1: its dλ/d(-C) (0 where C is flat) and its end, for the inverses below
        drop = self.PY[:-1] - self.PY[1:]
        self._inv = np.zeros(PY.size)
        np.divide(PL[1:] - PL[:-1], drop, out=self._inv[:-1], where=drop > 0)
        self._next = np.empty(PY.size)
        self._next[:-1], self._next[-1] = PL[1:], PL[-1]

    def state(self, lam, left=False):
        """Minimisers at multiplier ``lam`` (or their limit from below) and their rates dα/dλ.

        A kink whose arrival threshold lies within rounding of ``lam`` (``_ARRIVE``, relative) counts as
        reached: ``lam`` from the polyline carries rounding, and a minimiser a few ulps of λ short of a
        box end at zero compliance would otherwise sit a tiny distance above it (found by the tests)."""
        passed = (self.mu_p < lam) if left else (self.mu_p <= lam * (1 + _ARRIVE))
        k0 = self.top - np.add.reduceat(passed, self.off)
        at = lam <= self.mu_m[k0]
        piece = -(self.a1 + self.Sl[k0] + lam * self.g) / (2 * self.a2)
        return np.where(at, self.x[k0], piece), np.where(at, 0.0, self.rate)

    def lam_min(self, b):
        r"""Smallest multiplier with :math:`C(\lambda) \le b` (0 when ``b >= C(0)``), for an array of budgets."""
        b = np.asarray(b, dtype=float)
        last = self.PY.size - 1
        if not last:
            return np.zeros_like(b)
        i = self._nPY.searchsorted(-b, "left")  # the first vertex with C <= b
        k = np.minimum(np.maximum(i - 1, 0), last - 1)  # on the piece that ends there
        lam = np.minimum(self.PL[k] + (self.PY[k] - b) * self._inv[k], self._next[k])
        return np.where(i == 0, 0.0, np.where(i > last, self.PL[last], lam))

    def lam_max(self, b):
        r"""Largest multiplier with :math:`C(\lambda) \ge b` (0 when ``b > C(0)``, inf when ``b <= Σ g lo``)."""
        b = np.asarray(b, dtype=float)
        last = self.PY.size - 1
        i = self._nPY.searchsorted(-b, "right") - 1  # the last vertex with C >= b
        k = np.minimum(np.maximum(i, 0), last)  # on the piece that starts there
        lam = np.minimum(self.PL[k] + (self.PY[k] - b) * self._inv[k], self._next[k])
        return np.where(i < 0, 0.0, np.where(i >= last, np.inf, lam))

    def meet(self, b):
        """Minimisers of the side for budget ``b`` (``g @ α <= b``, tight when the multiplier is positive)."""
        if self.C0 <= b:
            return self.alpha0
        tol = _TIGHT * max(abs(b), self.C0)
        lam = float(self.lam_min(b))
        a = self.alpha0
        for _ in range(8):  # the polyline's λ, checked exactly; a Newton step on the exact piece if rounding shows
            a, rate = self.state(lam)
            c = float(self.g @ a)
            if c > b + tol:  # λ too small
                lam = self._step(lam, b - c, float(self.g @ rate), up=True)
                continue
            if c >= b - tol:
                return a
            aL, rateL = self.state(lam, left=True)
            cL = float(self.g @ aL)
            if cL >= b - tol:  # C jumps over b at λ: the combination that is tight
                return a + min(max((b - c) / (cL - c), 0.0), 1.0) * (aL - a) if cL > c else a
            lam = self._step(lam, b - cL, float(self.g @ rateL), up=False)  # λ too large
        return a

    def _step(self, lam, gap, slope, up):
        """Newton step on the current piece, or to the neighbouring vertex where the piece is flat."""
        if slope < 0:
            return max(lam + gap / slope, 0.0)
        k = self.PL.searchsorted(lam, "right" if up else "left")
        return float(self.PL[min(k, self.PL.size - 1)] if up else self.PL[max(k - 1, 0)])


def _conflicts(first, names, mask):
    return [first] + sorted({str(n) for n in names[mask]} - {first})


def _elongation_solve(K, A2, A1, lo, hi, el, lo_names):
    """Minimiser on the box with the elongation couplings, for fixed RMS multipliers (A2, A1 include them)."""
    alpha = K.argmin(A2, A1, lo, hi)
    if el is None:
        return alpha
    e = el.bound
    if (el.rows @ alpha <= e * (1 + _TIGHT)).all():
        return alpha
    for g, at_lo in zip(el.rows, el.rows @ lo):
        if at_lo > e * (1 + _TIGHT):
            raise InfeasibleDesignError(f"{el.name} cannot be met even at the smallest compliances the others allow",
                                        _conflicts(el.name, lo_names, (g > 0) & (lo > 0)))
    shared = el.shared
    if shared.size > 1:
        raise SolverError("the elongation couplings share more than one segment", "not_separable")
    # the curves divide by zero curvature and meet infinite multipliers where a budget runs out: both handled
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _coupled(K, A2, A1, lo, alpha, el, lo_names, shared)


def _coupled(K, A2, A1, lo, top, el, lo_names, shared):
    """:func:`_elongation_solve` once a coupling is over its bound at the box minimiser ``top``."""
    e = el.bound
    gp, gm = el.g_plus, el.g_minus
    # a positive multiplier only lowers a minimiser: the box of each side's curve is [lo, α(0)]
    alpha = top.copy()
    ends = K.ends(lo, top)
    over_p, over_m = gp @ top > e * (1 + _TIGHT), gm @ top > e * (1 + _TIGHT)
    if over_p != over_m:  # one side over its bound: its coupling alone, the other's multiplier zero if it then holds
        g, other = (gp, gm) if over_p else (gm, gp)
        sup = g > 0
        free = sup & (lo < top)
        fixed = float(g[sup & ~free] @ lo[sup & ~free])
        one = alpha.copy()
        cv, = _Curve.build(K, A2, A1, lo, top, [(g, free.nonzero()[0])], ends)
        one[cv.segs] = cv.meet(e - fixed)
        _take_back(one, g, e, lo)
        if other @ one <= e * (1 + _TIGHT):  # KKT: this side tight with its multiplier, the other slack with none
            return one
    parts, budgets = [], []
    for g in (gp, gm):
        sup = g > 0
        sup[shared] = False
        free = sup & (lo < top)
        budgets.append(e - float(g[sup & ~free] @ lo[sup & ~free]))
        parts.append((g, free.nonzero()[0]))
    sides = list(zip(_Curve.build(K, A2, A1, lo, top, parts, ends), budgets))
    if shared.size:
        s0 = int(shared[0])
        alpha[s0] = _shared_compliance(K, A2, A1, lo, top, s0, gp[s0], gm[s0], sides, el, lo_names)
        sides = [(cv, b - g[s0] * alpha[s0]) for (cv, b), g in zip(sides, (gp, gm))]
    for cv, b in sides:
        alpha[cv.segs] = cv.meet(b)
    if (el.rows @ alpha > e).any():
        for g in (gp, gm):
            _take_back(alpha, g, e, lo)
    return alpha


def _take_back(alpha, g, e, lo):
    """A compliance far below its free value is a difference of nearly equal terms: the rounding of meet() can
    leave a coupling over its bound by more than a few ulps. Take the excess back, least squares on the side."""
    over = float(g @ alpha) - e
    if over > 0:
        movable = (g > 0) & (alpha > lo)
        if movable.any():
            gs = g[movable]
            alpha[movable] = np.maximum(alpha[movable] - over * gs / float(gs @ gs), lo[movable])


def _shared_compliance(K, A2, A1, lo, hi, s0, gp0, gm0, sides, el, lo_names):
    r"""Optimal compliance of the segment both elongation sides share: the root of
    :math:`f_0'(\alpha_0) + g^+_0\lambda^+(\alpha_0) + g^-_0\lambda^-(\alpha_0)`."""
    (cp, bp), (cm, bm) = sides
    lo0 = lo[s0]
    xmax = min(hi[s0], (bp - cp.Cmin) / gp0, (bm - cm.Cmin) / gm0)
    if xmax < lo0 * (1 - _TIGHT):
        raise InfeasibleDesignError(f"{el.name} cannot be met even at the smallest compliances the others allow",
                                    _conflicts(el.name, lo_names, ((el.g_plus > 0) | (el.g_minus > 0)) & (lo > 0)))
    xmax = max(xmax, lo0)
    if xmax <= lo0:
        return lo0
    a, s = K.start[s0], K.cnt[s0]
    z0, w0 = K.z[a:a + s], K.w[a:a + s]
    cw = np.concatenate([[0.0], np.add.accumulate(w0)])

    two_a2, a1_w, two_cw = 2 * A2[s0], A1[s0] - cw[-1], 2 * cw

    def grad(x, right):
        df = two_a2 * x + a1_w + two_cw[z0.searchsorted(x, "right" if right else "left")]
        if right:
            return df + gp0 * cp.lam_max(bp - gp0 * x) + gm0 * cm.lam_max(bm - gm0 * x)
        return df + gp0 * cp.lam_min(bp - gp0 * x) + gm0 * cm.lam_min(bm - gm0 * x)

    # the subgradient is monotone and linear between breakpoints: segment 0's kinks, and where a budget meets a
    # vertex of a side's polyline (both ascending in α0: PY does not increase); it may jump at one (a side's
    # multiplier jumps where its curve is flat). First every k-th breakpoint brackets the root (no sort of them
    # all); then, between the two found, the pieces of consecutive breakpoints. A breakpoint's position carries
    # rounding, so its one-sided values are not read at it: each piece's end values are extrapolated from two
    # points inside it
    sets = [z0, (bp - cp.PY) / gp0, (bm - cm.PY) / gm0]
    stride = max(int(math.sqrt(sum(v.size for v in sets))), 1)
    inner = [v[v.searchsorted(lo0, "right"):v.searchsorted(xmax, "left")] for v in sets]
    pts = np.concatenate([[lo0]] + [v[stride - 1::stride] for v in inner])
    neg = grad(pts, True) < 0
    if not neg[0]:
        return lo0  # non-negative just right of the lower bound: the optimum is at it
    xa = float(pts[neg].max())
    xb = float(pts[~neg].min()) if not neg.all() else xmax
    inner = [v[v.searchsorted(xa, "right"):v.searchsorted(xb, "left")] for v in inner]
    x = np.concatenate([[xa]] + inner + [[xb]])
    x.sort()
    x = x[np.concatenate([[True], x[1:] - x[:-1] > 1e-13 * np.maximum(np.abs(x[1:]), 1e-300)])]  # near-copies
    if x[-1] < xb:
        x[-1] = xb
    if x.size == 1:
        return float(x[0])
    xa, xb = x[:-1], x[1:]
    q1, q3 = xa + 0.25 * (xb - xa), xa + 0.75 * (xb - xa)
    g13 = grad(np.concatenate([q1, q3]), True)  # one vectorised evaluation for both interior points
    g1, g3 = g13[:q1.size], g13[q1.size:]
    slope = (g3 - g1) / (q3 - q1)  # a side's multiplier is unbounded where its budget runs out: inf, nan
    ga, gb = g1 - slope * (q1 - xa), g3 + slope * (xb - q3)  # just right of xa, just left of xb
    ga, gb = np.where(np.isfinite(ga), ga, g1), np.where(np.isfinite(gb), gb, g3)
    reach = gb >= 0
    if not reach.any():
        return float(x[-1])  # it jumps over zero at the bracket's end, or is still negative at the largest allowed
    j = int(reach.argmax())
    if ga[j] >= 0 or not np.isfinite(gb[j]):
        return float(xa[j])  # the subgradient jumps over zero at this breakpoint (or is zero there)
    return float(min(max(xa[j] + (-ga[j]) / (gb[j] - ga[j]) * (xb[j] - xa[j]), xa[j]), xb[j]))


def _rms_search(solve_mu, rms, k, mu, scale):
    """Minimiser with the multipliers of ``rms[:k]`` searched (innermost first), ``mu[k:]`` fixed."""
    if k == 0:
        return solve_mu(mu)
    q = rms[k - 1]

    def phi(x):
        mu2 = mu.copy()
        mu2[k - 1] = x
        a = _rms_search(solve_mu, rms, k - 1, mu2, scale)
        return q.value(a) - q.c, a

    fa, pa = phi(0.0)
    if fa <= 0:
        return pa
    tol = 8 * _EPS * max(abs(q.c), 1e-300)
    xa, xb = 0.0, scale[k - 1]
    fb, pb = phi(xb)
    for _ in range(80):  # 4**80 times the natural scale: beyond it the bound is out of reach
        if fb <= tol:
            break
        xa, fa, pa = xb, fb, pb
        xb *= 4.0
        fb, pb = phi(xb)
    else:
        raise InfeasibleDesignError(f"{q.name} cannot be met with the other constraints",
                                    [q.name])
    wa, wb = fa, fb  # Illinois weights
    side = stall = 0
    width = xb - xa
    while abs(fb) > tol and np.nextafter(xa, xb) < xb:
        x = xb - wb * (xb - xa) / (wb - wa)
        if stall >= 2 or not xa < x < xb:
            x, stall = 0.5 * (xa + xb), 0
        fx, px = phi(x)
        if fx > tol:
            xa, fa, pa, wa = x, fx, px, fx
            wb, side = (0.5 * wb if side == -1 else wb), -1
        else:
            xb, fb, pb, wb = x, fx, px, fx
            wa, side = (0.5 * wa if side == 1 else wa), 1
        stall = stall + 1 if xb - xa > 0.5 * width else 0
        width = xb - xa
    if fb < -tol and fa > tol:  # a jump between adjacent multipliers: the tight combination
        return pa + fa / (fa - fb) * (pb - pa)
    return pb


def _with_values(exc, limits):
    """The error again, its message opening with every conflicting limit and its value."""
    shown = [limits.get(c, c) for c in exc.conflicts]
    if len(shown) > 1:
        head = f"no spring meets {', '.join(shown[:-1])} and {shown[-1]} together"
    else:
        head = f"{shown[0]} cannot be met" if shown else "no spring meets the limits"
    return InfeasibleDesignError(f"{head}: {exc}", exc.conflicts)


def solve_arrays(a2, a1, z, w, seg, lo, hi, elongation=None, rms=(), *, lo_names=None,
                 hi_names=None, z_sorted: bool = False, kinks=None, limits=None) -> np.ndarray:
    r"""Exact smallest minimiser of :math:`\sum_s f_s(\alpha_s)` on a box with elongation and RMS couplings.

    :math:`f_s(\alpha) = a_{2s}\alpha^2 + a_{1s}\alpha + \sum_{k: seg_k = s} w_k|\alpha - z_k|`.

    Parameters
    ----------
    a2, a1 : array_like, shape (m,)
        Quadratic [J·(N·m/rad)²] (``>= 0``) and linear [J·N·m/rad] coefficients.
    z, w, seg : array_like, shape (k,)
        Kinks [rad/(N·m)], their weights [J·N·m/rad] (``>= 0``) and segments.
    lo, hi : array_like, shape (m,)
        Box [rad/(N·m)]: ``0 <= lo <= hi``, ``hi`` may be inf.
    elongation : seadesign.design.separable.Elongation, optional
        The two elongation couplings.
    rms : sequence of RmsBound
        Separable convex couplings.
    lo_names, hi_names : array_like of str, shape (m,), optional
        The constraint that sets each box end (for the conflicts of an infeasible problem).
    z_sorted : bool, default False
        The kinks ``z`` are already in increasing order (only the stable sort by segment remains).
    kinks : _Kinks, optional
        ``z, w, seg`` already grouped in (segment, z) order, with their sums (the private ``_Kinks``
        of :func:`~seadesign.design.separable.segment_energy`); then they are not sorted again.
    limits : dict, optional
        ``name -> "name=value"`` (:func:`~seadesign.design.separable.limit_values`): an infeasible problem's message then names
        every conflicting limit with its value.

    Returns
    -------
    ndarray, shape (m,)
        Compliances [rad/(N·m)].

    Raises
    ------
    InfeasibleDesignError
        The box is empty or a coupling cannot be met; ``conflicts`` names the constraints, and the
        message opens with each of them and its value.
    ValueError
        The objective is unbounded below on the box.
    """
    try:
        return _solve_arrays(a2, a1, z, w, seg, lo, hi, elongation, rms, lo_names, hi_names, z_sorted, kinks)
    except InfeasibleDesignError as exc:
        raise _with_values(exc, limits or {}) from None


def _solve_arrays(a2, a1, z, w, seg, lo, hi, elongation, rms, lo_names, hi_names, z_sorted, kinks):
    a2, a1 = np.asarray(a2, dtype=float), np.asarray(a1, dtype=float)
    m = a2.size
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    lo_names = np.full(m, _LOWER, dtype=object) if lo_names is None else np.asarray(lo_names, dtype=object)
    hi_names = np.full(m, _UPPER, dtype=object) if hi_names is None else np.asarray(hi_names, dtype=object)
    bad = lo > hi + _TIGHT * np.maximum(np.abs(lo), np.where(np.isfinite(hi), np.abs(hi), 0.0))
    if bad.any():
        s = int(np.flatnonzero(bad)[0])
        pair = list(dict.fromkeys([str(lo_names[s]), str(hi_names[s])]))
        raise InfeasibleDesignError(f"segment {s} has no feasible compliance: {lo_names[s]} needs at least "
                                    f"{lo[s]:.6g} rad/(N·m) there, {hi_names[s]} allows at most {hi[s]:.6g}", pair)
    hi = np.maximum(hi, lo)
    K = kinks if kinks is not None else _Kinks(np.asarray(z, dtype=float), np.asarray(w, dtype=float),
                                               np.asarray(seg, dtype=np.intp), m, z_sorted)
    unbounded = ~np.isfinite(hi) & (a2 == 0) & (a1 + K.W < 0)
    for q in rms:
        unbounded &= q.p2 == 0
    if unbounded.any():
        raise ValueError(f"the objective is unbounded below: segment {int(np.flatnonzero(unbounded)[0])} decreases "
                         "without limit; give it an upper bound")
    for q in rms:  # the smallest value the box allows
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(q.p2 > 0, -q.p1 / (2 * q.p2), np.where(q.p1 > 0, -np.inf, np.inf))
        x = np.where((q.p2 == 0) & (q.p1 == 0), lo, np.clip(x, lo, hi))
        if q.value(x) > q.c * (1 + _TIGHT):
            clip_lo, clip_hi = (x == lo) & (q.p1 > 0), (x == hi) & (q.p1 < 0)
            raise InfeasibleDesignError(f"{q.name} is above its bound at every compliance the box allows",
                                        [q.name] + sorted({str(n) for n in np.concatenate(
                                            [lo_names[clip_lo], hi_names[clip_hi]])}))

    def solve_mu(mu):
        A2, A1 = a2.copy(), a1.copy()
        for u, q in zip(mu, rms):
            if u:
                A2 += u * q.p2
                A1 += u * q.p1
        return _elongation_solve(K, A2, A1, lo, hi, elongation, lo_names)

    if not rms:
        return solve_mu(())
    curv = float(a2.sum()) + 1e-300
    scale = [max(curv / (float(q.p2.sum()) + 1e-300), 1e-300) for q in rms]
    try:
        return _rms_search(solve_mu, list(rms), len(rms), np.zeros(len(rms)), scale)
    except InfeasibleDesignError as exc:
        names = list(exc.conflicts) + ([elongation.name] if elongation is not None else [])
        raise InfeasibleDesignError(str(exc), list(dict.fromkeys(names))) from None
