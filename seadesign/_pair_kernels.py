r"""The per-pair kernels of :func:`seadesign.pairs.solve_pairs` (private): one task's channels and Gram forms,
the α-intervals of the limits, the peaks at a compliance, and eq. 9 with kinks shared by every pair.

Channels, in the order of :data:`seadesign.affine.CHANNELS`: :math:`(\dot q_l, \ddot q_l, \tau_l, \dot\tau_l,
\ddot\tau_l)`.
"""

from __future__ import annotations

import numpy as np

from .design.exact import argmin_sorted_batch

_NAMES = ("min_compliance", "velocity", "voltage", "torque", "rms_current", "elongation")
_QD, _QDD, _TAU, _TD, _TDD = range(5)


class _Task:
    """What the pairs need of one activity (channels, Gram matrix, torque statistics)."""

    def __init__(self, task):
        tr = task.trajectory
        self.w, self.dt, self.n, self.duration = float(task.weight), tr.dt_s, tr.n_samples, tr.duration_s
        self.X = np.ascontiguousarray(tr._block[2:])
        self.G = self.X @ self.X.T
        qd, td = self.X[_QD], self.X[_TD]
        self.moving = td != 0
        self.z = qd[self.moving] / td[self.moving]
        self.u = 1.0 / np.abs(td[self.moving])
        self.still_qd = float(np.abs(qd[~self.moving]).max(initial=0.0))
        self.still_abs_qd = float(np.abs(qd[~self.moving]).sum())
        tau = self.X[_TAU]
        self.abs_tau_sum = float(np.abs(tau).sum())
        self.abs_tau_moving = np.abs(tau[self.moving])  # the direction-dependent Coulomb level's samples
        self.still_abs_tau_qd = float(np.abs(tau * qd)[~self.moving].sum())
        self.tau_peak = float(np.abs(tau).max())
        self.tau_rms = float(np.sqrt(np.mean(tau * tau)))


def _rows(p: dict, eta, idx):
    """Offset and slope rows (C, 5) of eqs. 1 and 5 (friction neglected) for the pairs ``idx``, efficiency ``eta``."""
    r, J, b = p["gear_ratio"][idx], p["inertia_kg_m2"][idx], p["viscous_nm_s_per_rad"][idx]
    eta = eta[idx]
    kt, R = p["torque_constant_nm_per_a"][idx], p["resistance_ohm"][idx]
    C = r.size
    ot, st = np.zeros((C, 5)), np.zeros((C, 5))
    ot[:, _QD], ot[:, _QDD], ot[:, _TAU] = b * r, J * r, -1.0 / (r * eta)  # eq. 1: J q̈_m + b q̇_m - τ_l/(rη)
    st[:, _TD], st[:, _TDD] = -b * r, -J * r  # q̇_m = r(q̇_l - α τ̇_l), q̈_m = r(q̈_l - α τ̈_l)
    ou, su = (R / kt)[:, None] * ot, (R / kt)[:, None] * st  # eq. 5: R τ_m/k_t + k_t q̇_m
    ou[:, _QD] += kt * r
    su[:, _TD] -= kt * r
    return ot, st, ou, su


class _GramForms:
    r"""The quadratic forms of eqs. 1 and 5's rows (friction neglected) with one task's Gram matrix, pairs ``A``.

    Eq. 1's offset and slope rows are :math:`o = (br, Jr, -1/(r\eta), 0, 0)` and :math:`s = (0, 0, 0, -br, -Jr)`
    over the channels :math:`(\dot q_l, \ddot q_l, \tau_l, \dot\tau_l, \ddot\tau_l)`; eq. 5's have the same
    pattern with :math:`(a\,br + k_t r, a\,Jr, -a/(r\eta))`, :math:`a = R/k_t`. So :math:`s^TGs`,
    :math:`o^TGs` and :math:`o^TGo` are one :math:`3\times6` matrix of entries of :math:`G` times the six
    products of the three row entries, per pair. Attributes ``sGs``, ``oGs``, ``oGo`` (eq. 1) are full-length
    arrays, NaN outside ``A``.
    """

    def __init__(self, p, eta, t, A, P):
        G = self.G = t.G
        c = np.zeros((3, 6))
        c[0, :3] = G[_TD, _TD], 2 * G[_TD, _TDD], G[_TDD, _TDD]
        c[1, :5] = -G[_QD, _TD], -(G[_QD, _TDD] + G[_QDD, _TD]), -G[_QDD, _TDD], -G[_TAU, _TD], -G[_TAU, _TDD]
        c[2] = G[_QD, _QD], 2 * G[_QD, _QDD], G[_QDD, _QDD], 2 * G[_QD, _TAU], 2 * G[_QDD, _TAU], G[_TAU, _TAU]
        self.c = c
        r = p["gear_ratio"][A]
        self.br, self.jr, self.g = p["viscous_nm_s_per_rad"][A] * r, p["inertia_kg_m2"][A] * r, -1.0 / (r * eta[A])
        self.sGs, self.oGs, self.oGo = (_scatter(v, A, P) for v in self._forms(self.br, self.jr, self.g))

    def _forms(self, br, jr, g):
        return self.c @ np.stack((br * br, br * jr, jr * jr, br * g, jr * g, g * g))

    def voltage(self, p, A):
        """``(sGs, oGs, oGo)`` of eq. 5's rows for the pairs ``A`` (those of the constructor)."""
        kt = p["torque_constant_nm_per_a"][A]
        a = p["resistance_ohm"][A] / kt
        return tuple(self._forms(a * self.br + kt * p["gear_ratio"][A], a * self.jr, a * self.g))

    def velocity(self, p, A):
        """``(sGs, oGs, oGo)`` of eq. 7's rows for the pairs ``A``."""
        r2, G = p["gear_ratio"][A] ** 2, self.G
        return r2 * G[_TD, _TD], -r2 * G[_QD, _TD], r2 * G[_QD, _QD]


def _scatter(v, at, size):
    out = np.full(size, np.nan)
    out[at] = v
    return out


def _quadratic_interval(A, B, C):
    """α-interval where ``A α² + B α + C <= 0`` (A >= 0), empty as (inf, -inf)."""
    lo, hi = np.full(A.shape, -np.inf), np.full(A.shape, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = B * B - 4.0 * A * C
        sq = np.sqrt(np.maximum(disc, 0.0))
        quad = A > 0
        # roots in the cancellation-free form
        qq = -0.5 * (B + np.copysign(sq, B))
        r1, r2 = qq / np.where(quad, A, 1.0), C / np.where(qq != 0, qq, 1.0)
        r2 = np.where(qq != 0, r2, r1)
        lo = np.where(quad, np.minimum(r1, r2), lo)
        hi = np.where(quad, np.maximum(r1, r2), hi)
        empty = quad & (disc < 0)
        lin = ~quad & (B != 0)
        lo = np.where(lin & (B < 0), -C / B, lo)
        hi = np.where(lin & (B > 0), -C / B, hi)
        empty |= ~quad & (B == 0) & (C > 0)
    return np.where(empty, np.inf, lo), np.where(empty, -np.inf, hi)


def _peak_interval(o, s, bound, args: bool = False):
    r"""α-interval where ``|o_i + α s_i| <= bound`` for every sample (rows of pairs): (lo, hi) per row.

    Per sample the interval is :math:`-o_i/s_i \pm B/|s_i|`; a sample with :math:`s_i = 0` does not depend on
    the compliance and either meets the bound or empties the row's interval. With ``args``, also the samples
    that set each row's ends (a row with compliance-free samples gives those samples as well).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / s
        c = o * inv
        np.negative(c, out=c)
        h = np.abs(inv, out=inv)
        h *= bound[:, None]
        a = np.subtract(c, h)
        lo = a.max(axis=1)
        c += h
        hi = c.min(axis=1)
        arg = [a.argmax(axis=1), c.argmin(axis=1)] if args and a.shape[1] else []
    still = s == 0
    rows = np.flatnonzero(still.any(axis=1))
    for k in rows:  # rare: recompute the rows with compliance-free samples
        m = ~still[k]
        bad = np.abs(o[k, still[k]]).max() > bound[k] * (1 + 1e-12)
        lo_k = np.max(-o[k, m] / s[k, m] - bound[k] / np.abs(s[k, m]), initial=-np.inf)
        hi_k = np.min(-o[k, m] / s[k, m] + bound[k] / np.abs(s[k, m]), initial=np.inf)
        lo[k], hi[k] = (np.inf, -np.inf) if bad else (lo_k, hi_k)
        if args:
            arg.append(np.flatnonzero(still[k]))
    return (lo, hi, arg) if args else (lo, hi)


#: Pairs whose intervals on every sample name the samples the others are solved on first.
_PILOT = 256


def _meets(lo, hi):
    """Where an interval ``[lo, hi]`` is not empty (round-off of 1e-12 relative allowed)."""
    return lo <= hi * (1 + 1e-12) + 1e-15


class _PeakLimits:
    """The peak limits of eqs. 7, 1 and 5 for blocks of pairs: intervals in α on chosen samples, peaks at an α."""

    def __init__(self, p, T, lim, use_torque, rows):
        self.p, self.T, self.lim, self.use_torque = p, T, lim, use_torque
        self.ot, self.st, self.ou, self.su = rows
        self.r = p["gear_ratio"]
        self.vel = [np.arange(t.z.size) for t in T]  # moving samples used for the velocity limit, per task
        self.smp = [{2: np.arange(t.n), 3: np.arange(t.n)} for t in T]  # samples for the voltage and torque limits

    def pick_samples(self, pilot, most: int = 8):
        """Per task and limit, keep the ``most`` samples that set the ends of the pilot pairs' intervals most often."""
        vel, smp = [], []
        res = self.intervals(pilot, every_sample=True, args=True)[1]
        for ends in res:
            keep = {}
            for k, e in ends.items():
                u, c = np.unique(np.concatenate(e).astype(np.intp) if len(e) else np.zeros(0, np.intp),
                                 return_counts=True)
                keep[k] = np.sort(u[np.argsort(-c, kind="stable")[:most]])
            vel.append(keep.get(1, np.zeros(0, np.intp)))
            smp.append(keep)
        self.vel, self.smp = vel, smp

    def intervals(self, ix, every_sample: bool = False, args: bool = False):
        """The α-intervals of the peak limits of pairs ``ix``, per task ``{limit: (lo, hi)}`` intersected over them."""
        p, r = self.p, self.r[ix]
        total, ends = {}, []
        for t, vs, ss in zip(self.T, self.vel, self.smp):
            z, u = (t.z, t.u) if every_sample else (t.z[vs], t.u[vs])
            res, end = {}, {}
            if "velocity" in self.lim:
                B = p["max_speed_rad_per_s"][ix] / r  # |q̇_l - α τ̇_l| <= ω_max/r: z_i ± B/|τ̇_l,i|
                h = np.multiply.outer(B, u)
                a = np.subtract(z, h)
                lo = np.max(a, axis=1, initial=-np.inf)
                h += z
                hi = np.min(h, axis=1, initial=np.inf)
                if args and z.size:
                    end[1] = [a.argmax(axis=1), h.argmin(axis=1)]
                bad = t.still_qd > B * (1 + 1e-12)
                res[1] = (np.where(bad, np.inf, lo), np.where(bad, -np.inf, hi))
            rows = []
            if "voltage" in self.lim:
                rows.append((2, self.ou, self.su, p["voltage_v"][ix]))
            if self.use_torque:
                tm = p["max_torque_nm"][ix]
                rows.append((3, self.ot, self.st, np.where(np.isfinite(tm), tm, 1e300)))
            for k, o, s, B in rows:
                X = t.X if every_sample else t.X[:, ss[k]]
                out = _peak_interval(o[ix] @ X, s[ix] @ X, B, args=args)
                res[k] = out[:2]
                if args:
                    end[k] = out[2]
            for k, (lo, hi) in res.items():
                total[k] = (np.maximum(total[k][0], lo), np.minimum(total[k][1], hi)) if k in total else (lo, hi)
            ends.append(end)
        return ix, (ends if args else total)

    def at(self, ix, x):
        """The peaks of velocity, voltage and torque (rows) at compliances ``x`` over every sample, max over tasks."""
        r, xc = self.r[ix][:, None], x[:, None]
        rows = np.concatenate((r * (np.eye(5)[_QD] - xc * np.eye(5)[_TD]), self.ou[ix] + xc * self.su[ix],
                               self.ot[ix] + xc * self.st[ix]))
        pk = np.max([np.abs(rows @ t.X).max(axis=1) for t in self.T], axis=0)
        return pk.reshape(3, ix.size).T

    def met(self, ix, pk, rtol):
        """Whether the peaks ``pk`` (3, len(ix)) of pairs ``ix`` meet the limits applied."""
        p, tol = self.p, 1 + rtol
        ok = np.ones(ix.size, dtype=bool)
        for k, (name, bound) in enumerate((("velocity", p["max_speed_rad_per_s"]), ("voltage", p["voltage_v"]),
                                           ("torque", p["max_torque_nm"]))):
            if name in self.lim and (name != "torque" or self.use_torque):
                b = bound[ix]
                ok &= ~np.isfinite(b) | (pk[k] <= b * tol)
        return ok


class _Eq9:
    """Eq. 9 summed over the tasks for pairs ``f``: smooth part from the Gram matrices, kinks shared by all pairs.

    With a direction-dependent efficiency the Coulomb level is :math:`\\mu_i = \\mu + c_l|\\tau_{l,i}|/r` per
    sample, so the kink weights are :math:`(1 + 2b/k_m^2)(\\mu r|\\dot\\tau_{l,i}| + c_l|\\tau_{l,i}\\dot\\tau_{l,i}|)`:
    two shared weight sets, each scaled per pair.
    """

    def __init__(self, p, T, forms, eta, cl, f):
        kt, R = p["torque_constant_nm_per_a"][f], p["resistance_ohm"][f]
        km2 = kt ** 2 / R
        bm, rf, mu, eta, cl = p["viscous_nm_s_per_rad"][f], p["gear_ratio"][f], p["coulomb_nm"][f], eta[f], cl[f]
        a2, a1, a0 = np.zeros(f.size), np.zeros(f.size), np.zeros(f.size)
        k1 = 1.0 + 2.0 * bm / km2  # eq. 9's Coulomb weight per unit μ r (seadesign.energy._coulomb_weights)
        zs, w1, w2 = [], [], []
        for t, fm in zip(T, forms):
            vw = bm * rf * rf
            fw = t.w * t.dt
            a2 += fw * (fm.sGs[f] / km2 + vw * t.G[_TD, _TD])
            a1 += fw * (2.0 * fm.oGs[f] / km2 - 2.0 * vw * t.G[_QD, _TD])
            a0 += fw * (fm.oGo[f] / km2 - t.G[_TAU, _QD] / eta + vw * t.G[_QD, _QD])
            c = cl / rf  # μ_i = μ + c |τ_l,i|: Σ μ_i² = n μ² + 2 μ c Σ|τ| + c² Σ τ²
            a0 += fw * (t.n * mu * mu + 2.0 * mu * c * t.abs_tau_sum + c * c * t.G[_TAU, _TAU]) / km2
            a0 += fw * k1 * (mu * rf * t.still_abs_qd + cl * t.still_abs_tau_qd)
            zs.append(t.z)
            w1.append(fw / t.u)
            w2.append(fw * t.abs_tau_moving / t.u)
        z = np.concatenate(zs)
        order = np.argsort(z, kind="stable")
        self.z = z[order]
        cum = lambda v: np.concatenate(([0.0], np.cumsum(v)))  # noqa: E731
        w1, w2 = np.concatenate(w1)[order], np.concatenate(w2)[order]
        self.cum = (cum(w1), cum(w2))
        self.cwz = (cum(w1 * self.z), cum(w2 * self.z))
        self.a2, self.a1, self.a0 = a2, a1, a0
        self.s = (k1 * mu * rf, k1 * cl)

    def argmin(self, lo, hi, at=slice(None)):
        """The minimisers on ``[lo, hi]`` for the pairs ``at`` (positions in ``f``)."""
        s1, s2 = self.s[0][at], self.s[1][at]
        if not s2.any():
            return argmin_sorted_batch(self.a2[at], self.a1[at], self.z, self.cum[0], s1, lo, hi)
        return argmin_two_weights(self.a2[at], self.a1[at], self.z, self.cum, (s1, s2), lo, hi)

    def energy(self, x, at=slice(None)):
        """Eq. 9 (summed over the tasks with their weights) at ``x`` for the pairs ``at`` [J]."""
        i = np.searchsorted(self.z, x)
        e = self.a2[at] * x * x + self.a1[at] * x + self.a0[at]
        for s, c, cz in zip(self.s, self.cum, self.cwz):
            e = e + s[at] * (x * (2.0 * c[i] - c[-1]) - (2.0 * cz[i] - cz[-1]))
        return e


def argmin_two_weights(a2, a1, zs, cums, scales, lo, hi) -> np.ndarray:
    r""":func:`~seadesign.design.exact.argmin_sorted_batch` with two shared weight sets, each scaled per problem.

    Problem ``k`` minimises :math:`a_{2k}\alpha^2 + a_{1k}\alpha + \sum_j (s_{1k}w_{1j} + s_{2k}w_{2j})|\alpha - z_j|`
    on ``[lo[k], hi[k]]``.

    Parameters
    ----------
    a2, a1 : ndarray, shape (K,)
        Quadratic (non-negative) and linear coefficients.
    zs : ndarray, shape (k,)
        Shared kinks in increasing order [rad/(N·m)].
    cums : (ndarray, ndarray), each shape (k + 1,)
        ``0`` followed by the cumulative sums of each set of non-negative weights.
    scales : (ndarray, ndarray), each shape (K,)
        Non-negative factors of the two weight sets per problem.
    lo, hi : ndarray, shape (K,)
        Feasible intervals (``hi`` may be inf).

    Returns
    -------
    ndarray, shape (K,)
        The minimisers (the smallest where the minimum is flat).

    Notes
    -----
    The subgradient :math:`2a_2\alpha + a_1 + \sum_j W_j\,\mathrm{sign}(\alpha - z_j)` is non-decreasing; a
    binary search over the kinks for all problems at once finds the first kink where its upper end
    reaches 0, then the minimiser is that kink or the stationary point of the piece before it, clipped.
    """
    (c1, c2), (s1, s2) = cums, scales
    a2, a1 = np.asarray(a2, float), np.asarray(a1, float)
    k = zs.shape[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        free = np.where(a2 > 0, -a1 / np.where(a2 > 0, 2.0 * a2, 1.0), np.where(a1 >= 0, -np.inf, np.inf))
    if k == 0:
        return np.minimum(np.maximum(free, lo), hi)
    total = s1 * c1[k] + s2 * c2[k]
    target = 0.5 * (total - a1)
    a, b = np.zeros(a2.shape, np.intp), np.full(a2.shape, k, np.intp)
    for _ in range(k.bit_length() + 1):
        open_ = a < b
        if not open_.any():
            break
        mid = (a + b) // 2
        m_ = np.minimum(mid, k - 1)
        up = a2 * zs[m_] + s1 * c1[m_ + 1] + s2 * c2[m_ + 1] >= target
        b = np.where(open_ & up, mid, b)
        a = np.where(open_ & ~up, mid + 1, a)
    j, jc = a, np.minimum(a, k - 1)
    s_j = 2.0 * (s1 * c1[j] + s2 * c2[j]) - total
    at_kink = (j < k) & (2.0 * a2 * zs[jc] + a1 + s_j <= 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        stationary = -(a1 + s_j) / np.where(a2 > 0, 2.0 * a2, 1.0)
    x = np.where(at_kink, zs[jc], np.where(a2 > 0, stationary, np.where(j == k, np.inf, -np.inf)))
    x = np.where(total > 0, x, free)
    return np.minimum(np.maximum(x, lo), hi)


def _conflicts(L, H, names, prefix: str = "") -> np.ndarray:
    """Per column, the limits whose intervals cannot meet: one empty on its own, or the two that cross."""
    if L.shape[1] == 0:
        return np.zeros(0, dtype=object)
    own = L > H * (1 + 1e-12) + 1e-15
    code = np.where(own.any(axis=0), own.argmax(axis=0) * (len(names) + 1) + len(names),
                    L.argmax(axis=0) * (len(names) + 1) + H.argmin(axis=0))
    codes, inverse = np.unique(code, return_inverse=True)
    text = np.empty(codes.size, dtype=object)
    for i, c in enumerate(codes):
        a, b = divmod(int(c), len(names) + 1)
        text[i] = prefix + (names[a] if b == len(names) else ", ".join(dict.fromkeys((names[a], names[b]))))
    return text[inverse.ravel()]
