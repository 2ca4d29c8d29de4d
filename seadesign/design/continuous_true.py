r"""The spring with continuous compliance against the true model: eq. 8 and the limits with friction kept, improved locally.

Eq. 8 with eq. 1's Coulomb sign kept is not convex in the knot values :math:`c`: the sign of
:math:`\dot q_{m,i}` flips on a hyperplane of :math:`c` per sample, and :math:`\tau_m^2/k_m^2` jumps
there; neither are the torque, current and voltage limits with the Coulomb term. A gradient method
stalls on those jumps, so this module descends by **exact line searches**: along a direction
:math:`d`, every sample's motor velocity :math:`p_i + q_i t` and friction-free torque
:math:`A_i + B_i t` are affine in the step :math:`t`, the sign changes once (at
:math:`t_i = -p_i/q_i`), so eq. 8 is a piecewise quadratic in :math:`t` with its pieces between the
sorted :math:`t_i`, and each per-sample limit is two affine pieces with a jump at :math:`t_i`. The
step is the best of the pieces' minimisers on the connected feasible stretch :math:`[0, t_{max})`
(the first step at which a limit with friction breaks), ranked by the pieces and decided by eq. 8
evaluated by the model's kernels (:mod:`seadesign.model`: eq. 1 with the Coulomb sign, the integrand
of eq. 8, the :math:`\alpha'` term kept). Directions: the Newton step of the local piece, the negative
gradient (Coulomb sign held), then every knot alone both ways; the search stops when none improves.

It starts from each of two points that meet the limits with friction: the stand-in's exact optimum
(:func:`~seadesign.design.continuous.solve_standin`), and the exact true-model optimum over *linear*
springs (:func:`~seadesign.design.true_model.solve_checked`, every knot equal), so the result is never
worse by eq. 8 than the best linear spring. Every iterate meets every limit with friction kept.

The status is ``"local improvement from the stand-in"``: there is **no certificate**, no bound on how
far the global optimum of eq. 8 over the knots may lie below it. When neither start meets the limits
with friction, :class:`~seadesign.design.errors.InfeasibleDesignError` says that none was found (not
that none exists).
"""

from __future__ import annotations

import math

import numpy as np

from ..model import _eq1, _eq5, _power, standstill_threshold_rad_per_s
from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .drive_limits import CurrentLimit
from .errors import InfeasibleDesignError
from .report import FEASIBILITY_RTOL

__all__ = ["improve", "line_search", "STATUS_LOCAL"]

#: The status of every true-model result of this module: no certificate, no bound on the gap to the global optimum.
STATUS_LOCAL = "local improvement from the stand-in"

#: Largest number of line searches.
_MAX_SEARCHES = 300
#: Smallest relative decrease of eq. 8 that a step must bring to be taken (the stopping rule).
_GAIN = 1e-9
#: A round of searches that lowers eq. 8 by less than this (relative) ends the descent.
_ROUND_GAIN = 1e-7
#: Candidate steps per line search evaluated by the kernels (the pieces' lowest minimisers).
_CANDIDATES = 6


class _Task:
    """One task at knot values ``c``: eqs. 7 (with α'), 1 and 5 by the kernels, and their rows in ``c``."""

    def __init__(self, rows, weight):
        self.k, self.w = rows, weight
        act, tr = rows.actuator, rows.traj
        self.act, self.tau_l = act, tr.torque_nm
        self.W = weight * tr.dt_s
        self.r = act.gear_ratio
        self.km2 = act.motor_constant_nm_per_sqrt_w ** 2
        self.kt, self.rm = act.torque_constant_nm_per_a, act.resistance_ohm
        self.theta = standstill_threshold_rad_per_s(tr, act)
        self.mu = rows.mu

    def state(self, c):
        """``(q̇_m, τ_m)`` with the Coulomb sign kept [rad/s, N·m], at ``c`` (K,) or at the columns of ``c`` (K, m)."""
        if np.ndim(c) == 1:
            dq = self.k.velocity[0] + self.k.velocity[1] @ c
            ddq = self.k.acceleration[0] + self.k.acceleration[1] @ c
            return dq, _eq1(ddq, dq, self.tau_l, self.act, self.theta, True, self.r)
        dq = self.k.velocity[0][:, None] + self.k.velocity[1] @ c
        ddq = self.k.acceleration[0][:, None] + self.k.acceleration[1] @ c
        return dq, _eq1(ddq, dq, self.tau_l[:, None], self.act, self.theta, True, self.r)

    def energy(self, c):
        """Eq. 8, weighted [J], by the kernels (one per column of a 2-D ``c``)."""
        dq, tau = self.state(c)
        e = self.W * np.sum(_power(tau, dq, self.km2), axis=0)
        return float(e) if np.ndim(c) == 1 else e

    def gradient(self, c):
        """Eq. 8's gradient in ``c`` and the Hessian of its quadratic piece (Coulomb sign held)."""
        dq, tau = self.state(c)
        M, V = self.k.torque[1], self.k.velocity[1]
        # d(τ²/k² + τ q̇)/dc = (2τ/k² + q̇) dτ/dc + τ dq̇/dc, dτ/dc the friction-free torque rows
        g = self.W * ((2.0 * tau / self.km2 + dq) @ M + tau @ V)
        MV = M.T @ V
        H = self.W * (2.0 * (M.T @ M) / self.km2 + MV + MV.T)
        return g, H

    def channel(self, con, c, state=None):
        """The quantity a per-sample limit bounds (friction kept), its rows in ``c`` and its Coulomb coefficient."""
        dq, tau = self.state(c) if state is None else state
        mu = self.mu if np.ndim(dq) == 1 else self.mu[:, None]
        if isinstance(con, VelocityLimit):
            return dq, self.k.velocity[1], 0.0
        if isinstance(con, TorqueLimit):
            return tau, self.k.torque[1], mu
        if isinstance(con, CurrentLimit):
            return tau / self.kt, self.k.torque[1] / self.kt, mu / self.kt
        if isinstance(con, VoltageLimit):
            return (_eq5(tau, dq, self.kt, self.rm), _eq5(self.k.torque[1], self.k.velocity[1], self.kt, self.rm),
                    mu * self.rm / self.kt)
        raise TypeError(type(con).__name__)


def _exit(y, b, bound):
    """First ``t >= 0`` at which ``|y + b t|`` exceeds ``bound`` (``y`` within it), inf if never."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(b > 0, (bound - y) / b, np.where(b < 0, (-bound - y) / b, np.inf))
    return np.maximum(t, 0.0)


def _signs(t, p, q):
    """The Coulomb sign just after the start (``s1``), the kink ``t_k > 0`` and the sign after it."""
    s_now = np.where(np.abs(p) <= t.theta, 0.0, np.sign(p))
    s1 = np.where(s_now != 0, s_now, np.sign(q))  # leaving a standstill, the sign of the motion
    with np.errstate(divide="ignore", invalid="ignore"):
        tk = np.where((q != 0) & (s1 == -np.sign(q)), -p / q, np.inf)
    return s_now, s1, np.where(np.isfinite(tk) & (tk > 0), tk, np.inf), np.sign(q)


def _t_max(ts, constraints, c, d, lower, upper, states):
    """The first step along ``d`` at which a limit with friction, the elongation or a bound breaks."""
    tmax = math.inf
    with np.errstate(divide="ignore", invalid="ignore"):
        lo = np.where(d < 0, (lower - c) / d, np.inf)
        tmax = min(tmax, float(np.min(np.maximum(lo, 0.0))))
        if upper is not None:
            tmax = min(tmax, float(np.min(np.maximum(np.where(d > 0, (upper - c) / d, np.inf), 0.0))))
    for con in constraints:
        if isinstance(con, ElongationLimit):
            e = np.vstack([t.k.elongation_rows for t in ts])
            tmax = min(tmax, float(np.min(_exit(e @ c, e @ d, con.bound * (1 + FEASIBILITY_RTOL)))))
            continue
        B = con.bound * (1 + FEASIBILITY_RTOL)
        for t, st in zip(ts, states):
            y, rows, kappa = t.channel(con, c, st)
            p, q = st[0], t.k.velocity[1] @ d
            s_now, s1, tk, s2 = _signs(t, p, q)
            b = rows @ d
            y1 = y + kappa * (s1 - s_now)  # just after the start
            if np.any(np.abs(y1) > B):
                return 0.0
            first = _exit(y1, b, B)
            y2 = np.where(np.isfinite(tk), y1 + b * np.where(np.isfinite(tk), tk, 0.0) + kappa * (s2 - s1), y1)
            after = np.where(np.abs(y2) > B, tk, tk + _exit(y2, b, B))
            tmax = min(tmax, float(np.min(np.where(first < tk, first, after))))
    return tmax


def line_search(ts, constraints, c, d, lower, upper, e0, states=None):
    """The best step along ``d`` on ``[0, t_max)``: ``(t, energy)``, or None if no step lowers eq. 8 below ``e0``.

    Parameters
    ----------
    ts : list of _Task
        The tasks.
    constraints : list of Constraint
        The limits (friction kept).
    c, d : ndarray
        The point [rad/(N·m)] and the direction.
    lower, upper : float or None
        Bounds on every knot value [rad/(N·m)].
    e0 : float
        Eq. 8 at ``c`` [J].
    states : list, optional
        Each task's ``(q̇_m, τ_m)`` at ``c`` (computed if not given).
    """
    states = [t.state(c) for t in ts] if states is None else states
    tmax = _t_max(ts, constraints, c, d, lower, upper, states)
    if not tmax > 0:
        return None
    pos, c1d, c0d, C2, C1, C0 = [], [], [], 0.0, 0.0, 0.0
    for t, (dq, tau) in zip(ts, states):
        p, q = dq, t.k.velocity[1] @ d
        s_now, s1, tk, s2 = _signs(t, p, q)
        A = tau - t.mu * s_now  # friction-free torque at c
        Bt = t.k.torque[1] @ d
        km2 = t.km2
        # the piece quadratic of τ²/k² + τ q̇ with τ = A + μs + Bt, q̇ = p + qt (eq. 8's integrand along d)
        a = A + t.mu * s1
        C2 += t.W * float(np.sum(Bt * Bt / km2 + Bt * q))
        C1 += t.W * float(np.sum(2.0 * a * Bt / km2 + a * q + Bt * p))
        C0 += t.W * float(np.sum(a * a / km2 + a * p))
        k = np.isfinite(tk) & (tk < tmax)
        a2 = A[k] + t.mu[k] * s2[k]
        a1 = a[k]
        pos.append(tk[k])
        c1d.append(t.W * (2.0 * (a2 - a1) * Bt[k] / km2 + (a2 - a1) * q[k]))
        c0d.append(t.W * ((a2 * a2 - a1 * a1) / km2 + (a2 - a1) * p[k]))
    pos, c1d, c0d = np.concatenate(pos), np.concatenate(c1d), np.concatenate(c0d)
    order = np.argsort(pos)
    ends = np.concatenate(([0.0], pos[order], [tmax if math.isfinite(tmax) else max(1.0, 2 * pos.max(initial=1.0))]))
    b1 = C1 + np.concatenate(([0.0], np.cumsum(c1d[order])))
    b0 = C0 + np.concatenate(([0.0], np.cumsum(c0d[order])))
    lo, hi = ends[:-1], ends[1:]
    if not math.isfinite(tmax) and C2 <= 0:
        hi[-1] = max(hi[-1], 1e3 * hi[-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        vert = np.where(C2 > 0, -b1 / (2.0 * C2), np.where(b1 < 0, hi, lo))
    # inside each piece (an open interval: the ends are kinks or the first break)
    width = hi - lo
    tt = np.clip(vert, lo + 1e-9 * width, hi - 1e-9 * width)
    val = C2 * tt * tt + b1 * tt + b0
    ok = width > 0
    cand = tt[ok][np.argsort(val[ok])[:_CANDIDATES]]
    if cand.size == 0:
        return None
    X = c[:, None] + d[:, None] * cand[None, :]
    e = sum(t.energy(X) for t in ts)  # decided by the kernels, all candidates at once
    good = (e < e0 - _GAIN * abs(e0)) & _meets(ts, constraints, X, lower, upper)
    if not np.any(good):
        return None
    i = int(np.argmin(np.where(good, e, np.inf)))
    return float(cand[i]), float(e[i])


def _meets(ts, constraints, c, lower, upper):
    """Every limit with friction kept (the kernels), the elongation and the bounds, to ``FEASIBILITY_RTOL``.

    A bool for ``c`` (K,), one per column for ``c`` (K, m).
    """
    ok = np.all(c >= lower * (1 - FEASIBILITY_RTOL) - 1e-300, axis=0)
    if upper is not None:
        ok &= np.all(c <= upper * (1 + FEASIBILITY_RTOL), axis=0)
    states = [t.state(c) for t in ts] if any(not isinstance(x, ElongationLimit) for x in constraints) else None
    for con in constraints:
        B = con.bound * (1 + FEASIBILITY_RTOL)
        if isinstance(con, ElongationLimit):
            ok &= np.max(np.abs(np.vstack([t.k.elongation_rows for t in ts]) @ c), axis=0) <= B
            continue
        for t, st in zip(ts, states):
            ok &= np.max(np.abs(t.channel(con, c, st)[0]), axis=0) <= B
    return bool(ok) if np.ndim(c) == 1 else ok


def _smooth_directions(ts, c, lower):
    """The Newton step of the local quadratic piece (when it is convex) and the negative gradient, on the free knots."""
    K = c.size
    gh = [t.gradient(c) for t in ts]
    g, H = sum(x[0] for x in gh), sum(x[1] for x in gh)
    free = (c > lower * (1 + 1e-12) + 1e-300) | (g < 0)
    dirs = []
    if np.any(free):
        Hf = H[np.ix_(free, free)]
        w = np.linalg.eigvalsh(Hf)
        if w[0] > 1e-12 * max(w[-1], 1e-300):
            d = np.zeros(K)
            d[free] = -np.linalg.solve(Hf, g[free])
            dirs.append(d)
        d = np.where(free, -g, 0.0)
        if np.any(d):
            dirs.append(d * (np.max(np.abs(c)) + 1e-12) / np.max(np.abs(d)))
    return dirs


def _descend(ts, constraints, c, lower, upper):
    """Exact line searches from ``c``: ``(c, energy, searches)``.

    Rounds of: the Newton and gradient directions while they improve, then one sweep over every knot
    alone, both ways. It stops when a round lowers eq. 8 by less than ``_ROUND_GAIN`` (relative), or
    after ``_MAX_SEARCHES`` line searches.
    """
    K = c.size
    e = sum(t.energy(c) for t in ts)
    searches = 0

    states = [t.state(c) for t in ts]

    def search(d):
        nonlocal c, e, searches, states
        searches += 1
        step = line_search(ts, constraints, c, d, lower, upper, e, states)
        if step is None:
            return False
        c = np.maximum(c + step[0] * d, lower)
        e = sum(t.energy(c) for t in ts)
        states = [t.state(c) for t in ts]
        return True

    while searches < _MAX_SEARCHES:
        e_round = e
        improved = True
        while improved and searches < _MAX_SEARCHES:
            improved = any(search(d) for d in _smooth_directions(ts, c, lower))
        for k in range(K):
            size = max(abs(float(c[k])), float(np.max(np.abs(c))) * 1e-3 + 1e-12)
            for sgn in (1.0, -1.0):
                d = np.zeros(K)
                d[k] = sgn * size
                if searches < _MAX_SEARCHES and search(d):
                    break
        if not e < e_round - _ROUND_GAIN * abs(e_round):
            break
    return c, e, searches


def improve(tasks, actuator, constraints, rows, c0, lower, upper, linear_start=None):
    """Improve eq. 8 locally under the limits with friction kept, from the stand-in and the best linear spring.

    Parameters
    ----------
    tasks : list of Task
        The tasks (weights normalised).
    actuator : ActuatorParams
        The actuator of tasks that carry none.
    constraints : list of Constraint
        Limits of the types in :data:`~seadesign.design.continuous.COVERS`.
    rows : list of KnotRows
        Each task's rows (from the stand-in's solve).
    c0 : ndarray
        The stand-in's knot values [rad/(N·m)].
    lower, upper : float or None
        Bounds on every knot value [rad/(N·m)].
    linear_start : float, optional
        A linear compliance that meets the limits with friction kept (the true-model linear optimum)
        [rad/(N·m)]: a second start, every knot at it.

    Returns
    -------
    c : ndarray
        Knot values [rad/(N·m)] meeting every limit with friction kept.
    info : dict
        ``"status"`` (:data:`STATUS_LOCAL`), ``"start"`` (``"stand-in"`` or ``"linear true"``),
        ``"searches"`` (line searches run).

    Raises
    ------
    InfeasibleDesignError
        Neither start meets every limit with friction kept.
    """
    ts = [_Task(kr, t.weight) for kr, t in zip(rows, tasks)]
    starts = []
    if _meets(ts, constraints, c0, lower, upper):
        starts.append(("stand-in", np.array(c0, dtype=float)))
    if linear_start is not None:
        x = np.full(c0.size, float(linear_start))
        if _meets(ts, constraints, x, lower, upper):
            starts.append(("linear true", x))
    if not starts:
        names = [con.name for con in constraints]
        raise InfeasibleDesignError(
            "neither the stand-in's optimum nor a linear spring meets every limit with friction kept, and the local "
            "search needs a start that does (true model; not a proof that no continuous-compliance spring does): "
            + ", ".join(names), names)
    best = None
    total = 0
    for name, x in starts:
        c, e, n = _descend(ts, constraints, x, lower, upper)
        total += n
        if best is None or e < best[1]:
            best = (c, e, name)
    return best[0], {"status": STATUS_LOCAL, "start": best[2], "searches": total}
