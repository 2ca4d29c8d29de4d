r"""A nonlinear spring of eq. 10 designed against the true model, with a certified bound on its optimality gap.

Eq. 10's spring has one compliance :math:`\alpha_s` per torque segment, and sample *i* sees only
the compliance of the segment that holds its load torque (:mod:`seadesign.model`). So eq. 8 with
the Coulomb sign kept is a sum over segments,

.. math:: E(\alpha) = \sum_s f_s(\alpha_s),

each :math:`f_s` a one-dimensional piecewise quadratic with its pieces between the standstill
windows of that segment's samples (as for a linear spring, :mod:`~seadesign.design.true_model`).

**The kinetic energy is closed over the cycle.** Eq. 10's spring makes the motor velocity jump
where the torque crosses a breakpoint (the compliance steps there, and :math:`\dot q_m = r(\dot q_l
- \alpha(\tau)\dot\tau_l)`); the per-sample model neglects those impulses, so its inertial power
:math:`J_m\ddot q_m\dot q_m` no longer sums to zero over the cycle, as it must for any periodic
motion. Summed per segment it can even be concave and unbounded in the compliance: an optimiser
of the per-sample eq. 8 then "gains" energy from the neglected jumps (e.g. -78 J against 62 J for
the best linear spring on the walking ankle with a 0.7-each-way gear), a perpetual-motion artefact.
This solver therefore minimises

.. math:: E'(\alpha) = E(\alpha) - \Delta t\sum_i J_m\ddot q_{m,i}\dot q_{m,i},

eq. 8 with the net inertial work removed, which is zero for every linear spring on a periodic
reading (spectral derivatives) and is what the paper's eq. 9 assumes when it drops the kinetic
term. The design reports both: ``energy_exact_j`` is the kernels' per-sample eq. 8, the
certificate's ``energy_j`` is :math:`E'` and ``kinetic_residue_j`` the difference. Every segment's
:math:`E'` is convex per piece (the cross term left is the viscous one, :math:`b_m r^2\dot\tau_l^2 \ge 0`).

Every peak limit with friction kept (velocity, torque, current, voltage) is a union of intervals
:math:`F_s` of one segment's compliance. Only the peak elongation (two linear rows
:math:`g^\pm\cdot\alpha \le e`, :class:`~seadesign.design.separable.Elongation`) and the RMS
limits (each task's mean square current or motor velocity, :math:`\sum_s q_s(\alpha_s) \le b^2`)
couple the segments.

**The certificate: a Lagrangian dual bound.** For multipliers :math:`\lambda \ge 0` of the
couplings,

.. math:: D(\lambda) = \sum_s \min_{\alpha_s\in F_s}\Big[f_s(\alpha_s) + \lambda^T c_s(\alpha_s)\Big]
          - \lambda^T b \;\le\; E(\alpha) \quad\text{for every feasible } \alpha,

and each inner minimum is a piecewise quadratic minimised exactly on a union of intervals
(:func:`~seadesign.design.intervals.minimize_pieces`, the kernel the linear true model uses). The
best :math:`D` over :math:`\lambda` is the optimum of the convexified problem (each segment's
function replaced by its convex envelope on :math:`F_s`); by the Shapley–Folkman argument at most
one more segment than there are active couplings sits where that envelope is below the function,
so the duality gap is small when segments are many. :func:`solve` maximises :math:`D` (it is
concave) by bisection on its supergradient, coordinate by coordinate, and keeps the best.

**The design: the dual's points, then exact coordinate descent.** Every :math:`\alpha(\lambda)`
met on the way that meets the couplings is a feasible design; the best of them, and the paper's
stand-in optimum where it meets the limits with friction, start a descent that minimises one
segment at a time exactly, the others' share of each coupling held fixed. The result carries
:math:`E` (eq. 8 by the model's kernels), the bound :math:`D`, and the gap :math:`E - D`: the
design is within that gap of the global optimum of eq. 8 under the limits with friction kept.
A gap at rounding level certifies the global optimum.

Not covered (refused, with the reason): objectives other than eq. 8, the peak-power bound, the
voltage with inductance (its :math:`di/dt` couples neighbouring samples across segments), velocity
norms other than the peak and the RMS.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .drive_limits import CurrentLimit, RmsCurrentLimit, WindingTemperatureLimit
from .errors import InfeasibleDesignError, SolverError
from .intervals import feasible_set, in_set, minimize_pieces
from .segment_moves import coupled_pair_moves, descend, pair_moves, repair
from .true_model import _Block, _forbidden

__all__ = ["COVERS", "covers", "solve", "SegmentCertificate"]

#: The limits this solver covers: per-sample peaks, the elongation, the RMS current (and winding temperature) and
#: the RMS motor velocity.
COVERS = (VelocityLimit, TorqueLimit, VoltageLimit, CurrentLimit, ElongationLimit, RmsCurrentLimit,
          WindingTemperatureLimit)

#: Relative gap [-] below which the design is reported as the certified global optimum (rounding of the sums).
CERTIFIED_RTOL = 1e-9


def covers(objective, constraints) -> str | None:
    """None if :func:`solve` covers the problem, else the reason it does not.

    Parameters
    ----------
    objective : WeightedObjective
        Eq. 8 is the only objective (``"energy"``).
    constraints : list of Constraint
        The limits.
    """
    if objective.labels != {"energy": 1.0}:
        return f"model='true' minimises eq. 8 (objective='energy'), got objective {objective.labels}"
    for con in constraints:
        if type(con) not in COVERS:
            return (f"model='true' with segments > 1 does not cover {con.name} (a {type(con).__name__}): it couples "
                    "samples across segments")
        if isinstance(con, VelocityLimit) and con.p not in (math.inf, 2.0):
            return f"model='true' covers peak and RMS velocity limits, not the p = {con.p:g} norm"
    return None


class SegmentCertificate(SimpleNamespace):
    """What :func:`solve` knows of its design's optimality.

    Attributes
    ----------
    energy_j : float
        :math:`E'` of the design, eq. 8 with the cycle's net inertial work removed (module docstring),
        by the solver's sums [J]: what is minimised and bounded.
    kinetic_residue_j : float
        The net inertial work :math:`\\Delta t\\sum J_m\\ddot q_m\\dot q_m` of the design's per-sample
        model [J]: eq. 8 by the kernels is ``energy_j + kinetic_residue_j``.
    lower_bound_j : float
        The best Lagrangian dual bound: no spring of these segments meeting every limit with
        friction kept costs less [J].
    gap_j : float
        ``energy_j - lower_bound_j`` (>= 0 up to rounding) [J].
    gap_rel : float
        ``gap_j`` over ``|energy_j|`` [-].
    certified_optimal : bool
        Whether the gap is at rounding level (``CERTIFIED_RTOL``): the global optimum.
    multipliers : dict
        Coupling name -> the multiplier of the best bound.
    start : str
        Where the best descent started: ``"dual"`` (a point :math:`\\alpha(\\lambda)`), or ``"stand-in"``.
    dual_evaluations : int
        Evaluations of :math:`D` (each: one exact 1-D minimisation per segment).
    """


# ---------------------------------------------------------------------------- per-segment pieces
class _Segment:
    """One segment's eq. 8 (channel 0) and coupling channels (1 ...) as piecewise quadratics, and its set F_s."""

    def __init__(self, pos, enters, a2, A1, A0, set_lo, set_hi):
        self.pos, self.enters = pos, enters
        self.a2, self.A1, self.A0 = a2, A1, A0  # (K,), (K, E + 1), (K, E + 1)
        self.set_lo, self.set_hi = set_lo, set_hi

    def state_of_point(self, x):
        x = np.asarray(x, dtype=float)
        at = np.searchsorted(self.enters, x, side="right") - np.searchsorted(self.enters, x, side="left")
        return np.searchsorted(self.pos, x, side="left") + at

    def channels_at(self, x: float) -> np.ndarray:
        """Every channel's value at compliance ``x`` (K,)."""
        k = int(self.state_of_point(np.array([x]))[0])
        return self.a2 * x * x + self.A1[:, k] * x + self.A0[:, k]

    def channels_many(self, x) -> np.ndarray:
        """Every channel at each compliance of ``x``: (K, len(x))."""
        x = np.asarray(x, dtype=float)
        k = self.state_of_point(x)
        return self.a2[:, None] * x * x + self.A1[:, k] * x + self.A0[:, k]

    def minimise(self, weights, linear, set_lo=None, set_hi=None, sublevels=()):
        """``(x, value)`` minimising ``weights @ channels + linear * x`` on the set (None if empty)."""
        a2 = float(weights @ self.a2)
        a1 = weights @ self.A1 + linear
        a0 = weights @ self.A0
        lo = self.set_lo if set_lo is None else set_lo
        hi = self.set_hi if set_hi is None else set_hi
        try:
            best = minimize_pieces(self.pos, self.state_of_point, a2, a1, a0, lo, hi, sublevels)
        except ValueError:  # concave (or falling) without an upper end: see _unbounded
            raise _Unbounded() from None
        return None if best is None else (best[0], best[1])


class _Unbounded(Exception):
    """A segment's eq. 8 (or Lagrangian) decreases without bound as its compliance grows."""


def _sample_channels(blk, quad, b):
    r"""Per-sample coefficients of every channel of scenario ``b`` (eq. 8, then each quadratic coupling).

    Returns a function of the Coulomb offsets :math:`c_i = T_{0,i} + \mu_i\sigma_i` giving ``(K, 3, n)``:
    :math:`a_2, a_1, a_0` of eq. 8's :math:`w(\tau_m^2/k_m^2 + (\tau_m - J_m\ddot q_m)\dot q_m)` (the
    kinetic energy closed over the cycle, module docstring) with
    :math:`\tau_m = c + T_1\alpha`, :math:`\dot q_m = u + v\alpha`; of the mean square current
    :math:`\tau_m^2/(n k_t^2)` for an RMS-current coupling of this scenario; of :math:`\dot q_m^2/n`
    for an RMS-velocity one; zeros for another scenario's coupling.
    """
    km2, w, kt2, n = blk.km2, blk.w, blk.kt * blk.kt, blk.n
    u, v, T1 = blk.u, blk.v, blk.T1
    # the inertial power J q̈_m q̇_m, with q̈_m = g0 + g1 α: taken out of eq. 8 (its cycle integral is zero)
    acc = blk.sc.parts.acceleration
    J = blk.act.inertia_kg_m2
    k2, k1, k0 = J * acc.slope * v, J * (acc.offset * v + acc.slope * u), J * acc.offset * u

    def coefs(c):
        rows = [(w * (T1 * T1 / km2 + T1 * v - k2), w * (2 * c * T1 / km2 + c * v + T1 * u - k1),
                 w * (c * c / km2 + c * u - k0))]
        for kind, owner in quad:
            if owner != b:
                z = np.zeros(n)
                rows.append((z, z, z))
            elif kind == "current":
                f = 1.0 / (n * kt2)
                rows.append((f * T1 * T1, 2 * f * c * T1, f * c * c))
            else:  # the motor velocity's mean square: no Coulomb term
                rows.append((v * v / n, 2 * u * v / n, u * u / n))
        return np.array(rows)

    return coefs


def _segments(problem, constraints, lower, upper):
    """The per-segment pieces and feasible sets, the coupling list, and each segment's sample count."""
    m = problem.m
    quad = []  # (kind, scenario, level, name)
    for con in constraints:
        if isinstance(con, RmsCurrentLimit) or (isinstance(con, VelocityLimit) and con.p == 2.0):
            kind = "current" if isinstance(con, RmsCurrentLimit) else "velocity"
            for b in range(len(problem.scenarios)):
                quad.append((kind, b, con.bound ** 2, con.name))
    peaks = [c for c in constraints if not isinstance(c, (ElongationLimit, RmsCurrentLimit))
             and not (isinstance(c, VelocityLimit) and c.p == 2.0)]
    K = 1 + len(quad)
    per = [dict(pos=[], kind=[], d1=[], d0=[], s1=np.zeros(K), s0=np.zeros(K), a2=np.zeros(K), flo=[], fhi=[],
                fby=[]) for _ in range(m)]
    for b, sc in enumerate(problem.scenarios):
        blk = _Block(sc)
        coefs = _sample_channels(blk, [(k, o) for k, o, _, _ in quad], b)
        win = blk.win
        sigma0 = blk.s0
        c_start = blk.T0 + blk.mu * sigma0
        C0 = coefs(c_start)  # (K, 3, n)
        seg = sc.segment
        for s in range(m):
            idx = np.flatnonzero(seg == s)
            per[s]["a2"] += C0[:, 0, idx].sum(axis=1)
            per[s]["s1"] += C0[:, 1, idx].sum(axis=1)
            per[s]["s0"] += C0[:, 2, idx].sum(axis=1)
        # the events: entering (below -> 0) and leaving (0 -> above) of each moving sample
        mv = win.moving
        if mv.size:
            below = win.below
            for to, frm, at, kind in ((np.zeros(mv.size), below, win.enter, 0), (-below, np.zeros(mv.size), win.leave, 1)):
                c_from = blk.T0[mv] + blk.mu[mv] * frm
                c_to = blk.T0[mv] + blk.mu[mv] * to
                full_from, full_to = c_start.copy(), c_start.copy()
                full_from[mv], full_to[mv] = c_from, c_to
                D = coefs(full_to)[:, :, mv] - coefs(full_from)[:, :, mv]  # (K, 3, |mv|)
                sg = seg[mv]
                for s in np.unique(sg):
                    j = np.flatnonzero(sg == s)
                    per[s]["pos"].append(at[j])
                    per[s]["kind"].append(np.full(j.size, kind, dtype=np.int8))
                    per[s]["d1"].append(D[:, 1, j])
                    per[s]["d0"].append(D[:, 2, j])
        # what each peak limit forbids, sample by sample, grouped by segment
        inv = np.full(blk.n, -1)
        inv[mv] = np.arange(mv.size)
        for con in peaks:
            o, sl, cc = blk.peak_channel(con)
            for s in range(m):
                idx = np.flatnonzero(seg == s)
                if not idx.size:
                    continue
                moving = inv[idx] >= 0
                k = inv[idx[moving]]
                view = SimpleNamespace(
                    win=SimpleNamespace(enter=win.enter[k], leave=win.leave[k], below=win.below[k],
                                        moving=np.flatnonzero(moving)),
                    fixed=~moving, s0=sigma0[idx],
                    peak_channel=lambda _c, o=o, sl=sl, cc=cc, idx=idx: (o[idx], sl[idx], None if cc is None
                                                                         else cc[idx]))
                flo, fhi = _forbidden(view, con)
                per[s]["flo"].append(flo)
                per[s]["fhi"].append(fhi)
                per[s]["fby"].append(np.full(flo.size, peaks.index(con)))
    hi_bound = math.inf if upper is None else float(upper)
    segs, empty = [], []
    for s, p in enumerate(per):
        if p["pos"]:
            pos = np.concatenate(p["pos"])
            kind = np.concatenate(p["kind"])
            order = np.lexsort((kind, pos))  # entering before leaving at a tie, as the linear model's windows
            pos = pos[order]
            d1 = np.concatenate(p["d1"], axis=1)[:, order]
            d0 = np.concatenate(p["d0"], axis=1)[:, order]
            enters = np.sort(np.concatenate(p["pos"])[np.concatenate(p["kind"]) == 0])
        else:
            pos = enters = np.empty(0)
            d1 = d0 = np.zeros((K, 0))
        A1 = np.concatenate((p["s1"][:, None], p["s1"][:, None] + np.cumsum(d1, axis=1)), axis=1)
        A0 = np.concatenate((p["s0"][:, None], p["s0"][:, None] + np.cumsum(d0, axis=1)), axis=1)
        if p["flo"]:
            set_lo, set_hi = feasible_set(np.concatenate(p["flo"]), np.concatenate(p["fhi"]), float(lower), hi_bound)
        else:
            set_lo, set_hi = np.array([float(lower)]), np.array([hi_bound])
        if not set_lo.size:
            empty.append((s, p))
        segs.append(_Segment(pos, enters, p["a2"], A1, A0, set_lo, set_hi))
    if empty:
        names = []
        for s, p in empty:  # the limits that alone empty the segment's set
            fby = np.concatenate(p["fby"])
            flo, fhi = np.concatenate(p["flo"]), np.concatenate(p["fhi"])
            for j, con in enumerate(peaks):
                if con.name not in names and not feasible_set(flo[fby == j], fhi[fby == j], float(lower),
                                                              hi_bound)[0].size:
                    names.append(con.name)
        names = names or [c.name for c in peaks]
        raise InfeasibleDesignError(
            f"no spring of {m} segments meets every limit with friction kept (true model): in segment(s) "
            f"{[s for s, _ in empty]} {' + '.join(names)} exclude every compliance", names)
    return segs, quad


# ---------------------------------------------------------------------------- the couplings
class _Couplings:
    """The coupling rows: elongation (linear, two rows) and the quadratic channels (one per task and RMS limit)."""

    def __init__(self, problem, constraints, quad):
        from .separable import _elongation

        el = next((c for c in constraints if isinstance(c, ElongationLimit)), None)
        self.G = np.zeros((0, problem.m))
        self.e = np.zeros(0)
        self.names = []
        if el is not None:
            E = _elongation(problem, el)
            self.G, self.e = E.rows, np.array([E.bound, E.bound])
            self.names += [el.name + " (largest torque)", el.name + " (smallest torque)"]
        self.levels = np.array([q[2] for q in quad])
        self.names += [f"{q[3]} (scenario {q[1]})" for q in quad]
        self.nl = self.G.shape[0]
        self.n = self.nl + len(quad)

    def linear_only(self) -> "_Couplings":
        """The same elongation rows without the quadratic couplings (phase 1 minimises those instead)."""
        out = object.__new__(_Couplings)
        out.G, out.e, out.nl, out.n = self.G, self.e, self.nl, self.nl
        out.levels, out.names = np.zeros(0), self.names[: self.nl]
        return out

    def usage(self, segs, alpha) -> np.ndarray:
        """Each coupling's left-hand side at ``alpha``."""
        lin = self.G @ alpha
        quadv = np.sum([sg.channels_at(float(x))[1:] for sg, x in zip(segs, alpha)], axis=0) if len(segs) else 0
        return np.concatenate((lin, np.atleast_1d(quadv)[: self.n - self.nl]))

    def rhs(self) -> np.ndarray:
        return np.concatenate((self.e, self.levels))

    def meets(self, use) -> bool:
        rhs = self.rhs()
        return bool(np.all(use <= rhs + 1e-12 * np.maximum(np.abs(rhs), 1e-300)))


def _dual_point(segs, cp, lam, obj):
    """``(D(λ), α(λ))``: the dual function and the segments' minimisers at multipliers ``lam``.

    ``obj`` weighs the channels in the objective (eq. 8 alone: ``[1, 0, ...]``); a quadratic coupling's
    multiplier adds to its channel's weight.
    """
    weights = obj.copy()
    weights[1:1 + cp.n - cp.nl] += lam[cp.nl:]
    lin = lam[: cp.nl] @ cp.G if cp.nl else np.zeros(len(segs))
    alpha, total = np.empty(len(segs)), 0.0
    for s, sg in enumerate(segs):
        x, v = sg.minimise(weights, float(lin[s]))
        alpha[s], total = x, total + v
    return total - float(lam @ cp.rhs()), alpha


def _maximise_dual(segs, cp, record, obj, sweeps=4, steps=40):
    """Coordinate-wise bisection on the supergradient of the concave dual; returns ``(best D, λ, evaluations)``."""
    lam = np.zeros(cp.n)
    best_d, best_lam = -math.inf, lam.copy()
    evals = 0
    rhs = cp.rhs()

    def at(lm):
        nonlocal evals, best_d, best_lam
        evals += 1
        try:
            d, a = _dual_point(segs, cp, lm, obj)
        except _Unbounded:  # D = -inf here: every multiplier should grow (a supergradient of +inf)
            return -math.inf, np.full(cp.n, math.inf)
        use = cp.usage(segs, a)
        record(a, use)
        if d > best_d:
            best_d, best_lam = d, lm.copy()
        return d, use - rhs  # the value and a supergradient

    d, g = at(lam)
    for _ in range(sweeps):
        moved = False
        for j in range(cp.n):
            if lam[j] == 0 and g[j] <= 0:
                continue  # the coupling is met by the unconstrained minimisers: its multiplier stays 0
            lo, hi = 0.0, max(lam[j], 1.0)
            base = lam.copy()
            scale = 1.0
            while True:  # bracket: a multiplier at which the coupling is met
                base[j] = hi * scale
                _, gg = at(base)
                if gg[j] <= 0 or hi * scale > 1e30:
                    hi = hi * scale
                    break
                lo, scale = hi * scale, scale * 10.0
            for _ in range(steps):
                mid = 0.5 * (lo + hi)
                base[j] = mid
                _, gg = at(base)
                if gg[j] > 0:
                    lo = mid
                else:
                    hi = mid
                if hi - lo <= 1e-12 * hi:
                    break
            new = best_lam.copy()
            if not np.array_equal(new, lam):
                moved = True
            lam = new
            d, g = at(lam)
        if not moved:
            break
    return best_d, best_lam, evals


def solve(problem, constraints, lower, upper, start=None):
    """The best spring of eq. 10 found for eq. 8 under the limits with friction kept, and its certificate.

    Parameters
    ----------
    problem : DesignProblem
        The scenarios of a nonlinear spring (``problem.m`` segments).
    constraints : list of Constraint
        Limits of the types in ``COVERS``.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    start : ndarray, optional
        Further start for the descent (e.g. the paper's stand-in optimum), used if it meets every limit
        with friction kept.

    Returns
    -------
    alpha : ndarray, shape (m,)
        The segments' compliances [rad/(N·m)].
    certificate : SegmentCertificate
        The design's eq. 8, the dual bound and the gap.

    Raises
    ------
    InfeasibleDesignError
        A segment's peak limits exclude every compliance, or the couplings cannot be met (the dual
        grows without bound, or the smallest elongation already breaks its bound).
    SolverError
        No point meeting every coupling was found, although infeasibility is not proven.
    """
    segs, quad = _segments(problem, constraints, lower, upper)
    cp = _Couplings(problem, constraints, quad)
    _implied_caps(segs, cp)
    try:
        return _solve(segs, cp, quad, start)
    except _Unbounded:
        raise ValueError(
            "eq. 8 of eq. 10's spring decreases without bound as a segment's compliance grows: within one torque "
            "segment the kinetic terms of eq. 8 need not cancel over the cycle (the spring's velocity jumps at the "
            "breakpoints, whose impulses eq. 10 neglects), so nothing but a limit holds the compliance: give "
            "max_compliance_rad_per_nm or max_elongation_rad") from None


def _implied_caps(segs, cp):
    """Each segment's largest compliance that the elongation rows allow with every other segment at its smallest.

    Valid for every feasible spring (the rows are non-negative), so the sets may be cut there: the
    Lagrangian is then bounded on every segment that the elongation limit reaches.
    """
    if not cp.nl:
        return
    low = np.array([sg.set_lo[0] for sg in segs])
    for s, sg in enumerate(segs):
        caps = [(cp.e[j] - (cp.G[j] @ low - cp.G[j, s] * low[s])) / cp.G[j, s] for j in range(cp.nl)
                if cp.G[j, s] > 0]
        if not caps:
            continue
        cap = min(caps)
        hi = np.minimum(sg.set_hi, cap)
        keep = sg.set_lo <= hi
        if not keep.any():
            raise InfeasibleDesignError(
                "no spring of these segments meets the peak elongation with friction kept (true model): the "
                "smallest compliances the peak limits allow already exceed it", ["max_elongation_rad"])
        sg.set_lo, sg.set_hi = sg.set_lo[keep], hi[keep]


def _solve(segs, cp, quad, start):
    K = 1 + len(quad)
    energy = np.zeros(K)
    energy[0] = 1.0
    feasible = []  # (eq. 8, α, origin)

    visited = []  # every dual point met: (α, its coupling use), for the repaired starts below

    def recorder(origin):
        def record(a, use_or_none=None):
            if use_or_none is not None and origin == "dual":
                visited.append(a.copy())
            if cp.meets(cp.usage(segs, a)):
                feasible.append((float(np.sum([sg.channels_at(float(x))[0] for sg, x in zip(segs, a)])), a.copy(),
                                 origin))
        return record

    if cp.n:
        bound, lam, evals = _maximise_dual(segs, cp, recorder("dual"), energy)
        repaired = recorder("dual, repaired")
        for a in visited[-12:]:  # the points nearest the best multipliers, scaled into the elongation
            repaired(repair(segs, cp, a))
    else:  # no coupling: every segment's own minimum, exactly
        bound, alpha0 = _dual_point(segs, cp, np.zeros(0), energy)
        lam, evals = np.zeros(0), 1
        recorder("dual")(alpha0)
    if bound == -math.inf:  # no multiplier bounds the Lagrangian: nothing holds some segment's compliance
        raise _Unbounded()
    if not math.isfinite(bound) or bound > 1e300:
        raise InfeasibleDesignError("no spring of these segments meets the couplings with friction kept (true model): "
                                    "the dual bound grows without limit", [n.split(" (")[0] for n in cp.names])
    if start is not None:
        start = np.asarray(start, dtype=float)
        inside = all(bool(in_set(np.array([x]), sg.set_lo, sg.set_hi)[0]) for sg, x in zip(segs, start))
        if inside:
            recorder("stand-in")(start)
    if not feasible and quad:  # phase 1: the RMS couplings' sum, each over its level, under the elongation alone
        cp1 = cp.linear_only()
        phase = np.concatenate(([0.0], 1.0 / cp.levels))
        keep = []
        b1, _, e1 = _maximise_dual(segs, cp1, lambda a, use=None: keep.append(a.copy()), phase) if cp1.n else (
            *_dual_point(segs, cp1, np.zeros(0), phase)[:1], None, 1)
        evals += e1
        if cp1.n == 0:
            keep.append(_dual_point(segs, cp1, np.zeros(0), phase)[1])
        if b1 > len(quad) * (1 + 1e-9):  # Σ use/level <= (number of couplings) is necessary: proven infeasible
            raise InfeasibleDesignError(
                "no spring of these segments meets the RMS limits with friction kept (true model): even the least "
                f"current the elongation allows exceeds them (bound {b1:.6g} > {len(quad)})",
                sorted({q[3] for q in quad}))
        record = recorder("phase 1")
        for a in keep:
            if cp1.meets(cp1.usage(segs, a)):
                record(descend(segs, cp1, a, phase)[0])
                if feasible:
                    break
    if not feasible:
        if cp.nl:
            smallest = np.array([sg.set_lo[0] for sg in segs])
            if np.any(cp.G @ smallest > cp.e * (1 + 1e-12)):
                raise InfeasibleDesignError(
                    "no spring of these segments meets the peak elongation with friction kept (true model): the "
                    "smallest compliances the peak limits allow already exceed it", ["max_elongation_rad"])
        raise SolverError("the true-model segment solver found no spring that meets every coupling (elongation, "
                          "RMS); infeasibility is not proven", "no feasible point")
    feasible.sort(key=lambda t: t[0])
    best_e, best_a, origin = math.inf, None, None
    def certified(e):
        return e - bound <= CERTIFIED_RTOL * max(abs(e), 1e-300)

    descended = []
    for e0, a0, org in feasible[:3] + [f for f in feasible if f[2] == "stand-in"]:
        a, e = descend(segs, cp, a0, energy)
        descended.append((e, a, org))
        if certified(e):
            break
    best_e, best_a, origin = min(descended, key=lambda t: t[0])
    if not certified(best_e):  # trade segments along tight couplings from the best, then descend again
        for _ in range(8):
            moved_a, moved = pair_moves(segs, cp, best_a, energy)
            if not moved:
                moved_a, moved = coupled_pair_moves(segs, cp, best_a, energy)
            if not moved:
                break
            best_a, best_e = descend(segs, cp, moved_a, energy)
            if certified(best_e):
                break
    gap = best_e - bound
    rel = gap / max(abs(best_e), 1e-300)
    cert = SegmentCertificate(energy_j=best_e, kinetic_residue_j=None, lower_bound_j=float(bound), gap_j=float(gap),
                              gap_rel=float(rel),
                              certified_optimal=bool(rel <= CERTIFIED_RTOL),
                              multipliers=dict(zip(cp.names, (float(x) for x in lam))), start=origin,
                              dual_evaluations=evals)
    return best_a, cert
