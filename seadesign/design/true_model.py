r"""A linear spring designed against the true model: eq. 8 with the Coulomb sign kept, every limit with friction.

The paper minimises eq. 9, a convex stand-in for the motor energy, under limits with the
transmission's Coulomb friction neglected (Sec. II-B.4). What a designer pays is eq. 8,
and the hardware must survive the limits *with* friction. For a linear spring both are
exactly computable.

**Why it is exact.** At a compliance :math:`\alpha` sample *i* of every scenario (a task at a
tolerance scale) has

.. math:: \dot q_{m,i} = u_i + v_i\alpha,\qquad
          \tau_{m,i} = T_{0,i} + T_{1,i}\alpha + \mu_i s_i,\qquad
          v_{s,i} = V_{0,i} + V_{1,i}\alpha + \frac{R_m}{k_t}\mu_i s_i,

eqs. 7, 1 and 5 with :math:`s_i = \mathrm{sign}(\dot q_{m,i})` (0 within the package's
standstill threshold, :func:`seadesign.model.coulomb_sign`) and :math:`\mu_i` the Coulomb
level of eq. 1 (the direction-dependent gear efficiency is a load-dependent part of it with
the same sign, :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`). Only
:math:`s_i` is not affine, and it changes only at the ends of sample *i*'s *standstill window*
:math:`|u_i + v_i\alpha| \le \theta` around its kink :math:`z_i = -u_i/v_i = \dot q_{l,i}/\dot\tau_{l,i}`.
So, with those :math:`2n` ends sorted,

* eq. 8, :math:`\Delta t\sum_i(\tau_{m,i}^2/k_m^2 + \tau_{m,i}\dot q_{m,i})`, is one quadratic on
  each open piece between ends and has its own value at each end: its coefficients follow
  from one prefix sum of each sample's change at its two ends;
* every peak limit (velocity, torque, current, voltage, elongation) allows, per sample, one
  closed interval on each side of and inside the window: the feasible set is the complement
  of the union of what the samples forbid (:func:`~seadesign.design.intervals.feasible_set`);
* the RMS-current limit is a convex quadratic per piece, one interval per piece.

:func:`~seadesign.design.intervals.minimize_pieces` then returns the global minimum in
O(n log n). Nothing is approximated: the returned design is checked against every limit by
the model's own kernels (:func:`limits_with_friction`) before it is returned.

The supply voltage with the winding inductance, :math:`|R_m i_m + L\,di_m/dt + k_t\dot q_m| \le V`,
is covered with :math:`di_m/dt` taken of the friction-free current (cut at the trajectory's
bandwidth, as :class:`~seadesign.design.drive_limits.InductiveVoltageLimit` states it): with the
Coulomb step kept the current jumps at every kink, so its own derivative would be impulsive.
The term is affine in :math:`\alpha` (a linear filter of an affine current), so the voltage
keeps the form above with :math:`V_0, V_1` shifted by :math:`L` times the derivative's parts,
and the Coulomb step stays in :math:`R_m i_m`.
"""

from __future__ import annotations

import math
from functools import cached_property
from types import SimpleNamespace

import numpy as np

from ..model import (affine_rows, coulomb_level_nm, elongation_rad, motor_current_a,
                     standstill_threshold_rad_per_s)
from .._cache import cached_on
from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .drive_limits import (CurrentLimit, InductiveVoltageLimit, RmsCurrentLimit, WindingTemperatureLimit,
                           bandwidth_harmonic, spectral_derivative)
from .errors import InfeasibleDesignError
from .intervals import abs_affine_interval, feasible_set, minimize_pieces, points_inside
from .true_pieces import event_coefficients, start_sums

__all__ = ["COVERS", "covers", "is_quadratic_limit", "solve", "solve_checked", "limits_with_friction",
           "evaluate_with_friction"]

#: The constraint types this solver covers (a peak velocity norm, or the RMS of velocity).
COVERS = (VelocityLimit, TorqueLimit, VoltageLimit, ElongationLimit, CurrentLimit, RmsCurrentLimit,
          WindingTemperatureLimit, InductiveVoltageLimit)


def covers(objective, constraints) -> str | None:
    """None if this solver covers the problem, else the reason it does not.

    Parameters
    ----------
    objective : WeightedObjective
        Eq. 8 is the only objective of the true model (``"energy"``).
    constraints : list of Constraint
        The limits.
    """
    if objective.labels != {"energy": 1.0}:
        return f"model='true' minimises eq. 8 (objective='energy'), got objective {objective.labels}"
    for con in constraints:
        if type(con) not in COVERS:
            return f"model='true' does not cover {con.name} (a {type(con).__name__})"
        if isinstance(con, VelocityLimit) and con.p not in (math.inf, 2.0):
            return f"model='true' covers peak and RMS velocity limits, not the p = {con.p:g} norm"
    return None


def is_quadratic_limit(con) -> bool:
    """Whether a limit is a quadratic per piece (RMS current, winding temperature, RMS velocity), not per sample.

    Parameters
    ----------
    con : Constraint
        A limit.
    """
    return isinstance(con, RmsCurrentLimit) or (isinstance(con, VelocityLimit) and con.p == 2.0)


class _Windows:
    r"""A trajectory's standstill windows at one compliance scale: what no actuator changes (cached per trajectory).

    With :math:`u_i = r\dot q_{l,i}`, :math:`v_i = -rs\dot\tau_{l,i}` and the threshold
    :math:`\theta = 10^{-9}r\max|\dot q_l|`, the window of a moving sample (:math:`\dot\tau_{l,i} \ne 0`)
    is :math:`z_i \pm \theta/|v_i|` with :math:`z_i = \dot q_{l,i}/(s\dot\tau_{l,i})`: the ratio ``r`` cancels.
    """

    def __init__(self, traj, scale, band):
        qd, td = traj.velocity_rad_per_s, scale * traj.torque_rate_nm_per_s
        moving = td != 0
        self.moving = np.flatnonzero(moving)
        safe = td[self.moving]
        z = qd[self.moving] / safe
        half = band / np.abs(safe)
        enter, leave = z - half, z + half
        m = self.moving.size
        pos = np.concatenate((enter, leave))
        kind = np.concatenate((np.zeros(m, dtype=np.int8), np.ones(m, dtype=np.int8)))
        self.order = np.lexsort((kind, pos))  # entering before leaving at a tie
        self.pos = pos[self.order]
        self.kinds = kind[self.order]  # 0 entering, 1 leaving, in the sorted order (to merge several tasks)
        self.enters = np.sort(enter)
        self.enter, self.leave = enter, leave
        # the Coulomb sign below the window (α → -∞) and above it: sign(v) = -sign(τ̇)
        self.below = np.sign(safe)
        still = np.abs(qd) <= band
        self.still_sign = np.where(still, 0.0, np.sign(qd))[~moving]

    def state_of_point(self, x):
        """The state (number of events applied) at each point ``x``: entering events at ``x`` included."""
        at = np.searchsorted(self.enters, x, side="right") - np.searchsorted(self.enters, x, side="left")
        return np.searchsorted(self.pos, x, side="left") + at

    @cached_property
    def inside(self):
        """:func:`~seadesign.design.intervals.points_inside` of the sorted events (made on first use)."""
        return points_inside(self.pos)

    def sums(self, traj):
        """The events' channel prefix sums (:class:`~seadesign.design.true_pieces.EventSums`), made on first use."""
        sums = self.__dict__.get("_sums")
        if sums is None:
            from .true_pieces import EventSums

            sums = self._sums = EventSums(traj, self)
        return sums


def _rows(act, scale):
    """The channel rows ``(u, v, T0, T1)`` of eqs. 7 and 1 at a compliance scale, ``(4, 5)``, and the events'
    coefficients at unit weight (:func:`~seadesign.design.true_pieces.event_coefficients`), cached per actuator."""
    cache = cached_on(act, "_true_model_rows", dict)
    out = cache.get(scale)
    if out is None:
        rows = affine_rows(act)
        rows = np.array([rows.velocity.offset, scale * rows.velocity.slope, rows.torque.offset,
                         scale * rows.torque.slope])
        km2, lam = act.motor_constant_nm_per_sqrt_w ** 2, act.gear_load_coulomb_fraction / act.gear_ratio
        out = cache[scale] = (rows, event_coefficients(rows, act.coulomb_nm, lam, km2,
                                                       bool(act.gear_load_coulomb_fraction)))
    return out


def _windows(traj, actuator, scale) -> _Windows:
    """The windows of ``traj`` at ``scale`` (the band :math:`\\theta/r` from the package's one threshold)."""
    cache = cached_on(traj, "_true_model_windows", dict)
    w = cache.get(scale)
    if w is None:
        band = standstill_threshold_rad_per_s(traj, actuator) / actuator.gear_ratio  # the same for every r
        w = cache[scale] = _Windows(traj, scale, band)
    return w


class _Block:
    """One scenario's per-sample affine channels and Coulomb data (eqs. 7, 1, 5 at a tolerance scale)."""

    def __init__(self, sc):
        act, p = sc.actuator, sc.parts
        self.sc, self.n = sc, sc.traj.n_samples
        self.win = _windows(sc.traj, act, sc.scale)
        self.u, self.v = p.velocity.offset, p.velocity.slope
        self.T0, self.T1 = p.torque.offset, p.torque.slope
        self.V0, self.V1 = p.voltage.offset, p.voltage.slope
        self.act = act
        self.kt, self.rm = act.torque_constant_nm_per_a, act.resistance_ohm
        self.km2 = act.motor_constant_nm_per_sqrt_w ** 2
        self.w = sc.weight * sc.traj.dt_s
        # eq. 8's coefficients from the events' prefix sums and the actuator's channel rows (module true_pieces)
        s = sc.scale
        self.sums = self.win.sums(sc.traj)
        lam = act.gear_load_coulomb_fraction / act.gear_ratio
        self.load = bool(act.gear_load_coulomb_fraction)
        rows, c10 = _rows(act, s)
        self.a2, self.start1, self.start0 = start_sums(self.sums, rows, act.coulomb_nm, lam, self.km2, self.w)
        self.c10 = self.w * c10  # (2, C): the events' coefficients of a1 and a0

    @cached_property
    def mu(self) -> np.ndarray:
        """The Coulomb level of eq. 1 at each sample [N·m]."""
        mu = coulomb_level_nm(self.sc.traj.torque_nm, self.act)
        return np.broadcast_to(np.asarray(mu, dtype=float), (self.n,))

    @cached_property
    def fixed(self) -> np.ndarray:
        """Whether each sample's Coulomb sign is the same at every compliance (no torque rate)."""
        fixed = np.ones(self.n, dtype=bool)
        fixed[self.win.moving] = False
        return fixed

    @cached_property
    def s0(self) -> np.ndarray:
        """Every sample's sign below all windows: -sign(v) where moving, the fixed sign where not."""
        s0 = np.empty(self.n)
        s0[self.win.moving] = self.win.below
        s0[self.fixed] = self.win.still_sign
        return s0

    def energy_start(self):
        """``(a1, a0)`` of eq. 8 below every window (summed over the samples), weighted."""
        return self.start1, self.start0

    def energy_pieces(self):
        """``(a1, a0)`` of eq. 8 in every state of this scenario's own events, weighted: arrays of ``2m + 1``."""
        a1, a0 = self.c10 @ self.sums.prefix(self.load)
        a1 += self.start1
        a0 += self.start0
        return a1, a0

    @cached_property
    def _events(self):
        """Each event's sample channels and Coulomb offset before and after it (entering: below → 0; leaving: 0 → above)."""
        i = self.win.moving
        s_from = np.concatenate((self.win.below, np.zeros(i.size)))
        s_to = np.concatenate((np.zeros(i.size), -self.win.below))
        mu2, T02, T12 = (np.concatenate((x[i], x[i])) for x in (self.mu, self.T0, self.T1))
        return SimpleNamespace(T1=T12, c_from=T02 + mu2 * s_from, c_to=T02 + mu2 * s_to)

    def energy_deltas(self):
        r"""Change of ``(a1, a0)`` at each event, in the windows' sorted order.

        A sign change :math:`s \to s'` of sample *i* changes :math:`c_i = T_{0,i} + \mu_i s` by
        :math:`\mu_i(s' - s)`, hence :math:`a_1` by :math:`w\mu_i\Delta s(2T_{1,i}/k_m^2 + v_i)` and
        :math:`a_0` by :math:`w(c'^2 - c^2)/k_m^2 + w\mu_i\Delta s\,u_i`: linear in the events' channels
        (:meth:`~seadesign.design.true_pieces.EventSums.rows`).
        """
        d1, d0 = self.c10 @ self.sums.rows(self.load)
        return d1, d0

    def rms(self):
        """Mean squared current: ``c2`` and ``(c1, c0)`` per state of this scenario's own events."""
        f = 1.0 / (self.n * self.kt * self.kt)
        c = self.T0 + self.mu * self.s0
        c1, c0 = 2.0 * f * float(np.sum(self.T1 * c)), f * float(np.sum(c * c))
        e, o = self._events, self.win.order
        d1 = (2.0 * f * e.T1 * (e.c_to - e.c_from))[o]
        d0 = (f * (e.c_to * e.c_to - e.c_from * e.c_from))[o]
        return (f * float(np.sum(self.T1 * self.T1)), np.concatenate(([c1], c1 + np.cumsum(d1))),
                np.concatenate(([c0], c0 + np.cumsum(d0))))

    def peak_channel(self, con):
        """``(offset, slope, coulomb)`` of the quantity a peak limit bounds (Coulomb term times the sign)."""
        if isinstance(con, VelocityLimit):
            return self.u, self.v, None
        if isinstance(con, TorqueLimit):
            return self.T0, self.T1, self.mu
        if isinstance(con, CurrentLimit):
            return self.T0 / self.kt, self.T1 / self.kt, self.mu / self.kt
        if isinstance(con, VoltageLimit):
            return self.V0, self.V1, self.mu * (self.rm / self.kt)
        if isinstance(con, InductiveVoltageLimit):  # V0, V1 shifted by L times the friction-free di/dt's parts
            part = con.sample_bounds(self.sc)
            return part.offset, part.slope, self.mu * (self.rm / self.kt)
        raise TypeError(type(con).__name__)


def _forbidden(block, con):
    """Open intervals of compliance that limit ``con`` forbids on one scenario (two arrays of ends)."""
    if isinstance(con, ElongationLimit):
        peak = block.sc.scale * float(np.max(np.abs(block.sc.traj.torque_nm)))
        if peak == 0:
            return np.empty(0), np.empty(0)
        return np.array([-np.inf, con.bound / peak]), np.array([-con.bound / peak, np.inf])
    o, s, c = block.peak_channel(con)
    B = con.bound
    if c is None:  # no Coulomb term (the velocity): one interval per sample over the whole line
        lo, hi = abs_affine_interval(o, s, B)
        return np.concatenate((np.full(lo.size, -np.inf), hi)), np.concatenate((lo, np.full(lo.size, np.inf)))
    win, i, f = block.win, block.win.moving, block.fixed
    lo_f, hi_f = abs_affine_interval(o[f] + c[f] * block.s0[f], s[f], B)
    oi, si, ci = o[i], s[i], c[i]
    e, lv = win.enter, win.leave
    # the three regions of each moving sample: below its window, the window (sign 0, closed), above it
    lo3, hi3 = abs_affine_interval(np.concatenate((oi + ci * win.below, oi, oi - ci * win.below)),
                                   np.concatenate((si, si, si)), B)
    m = i.size
    a = np.concatenate((np.full(m, -np.inf), np.nextafter(e, -np.inf), lv))
    b = np.concatenate((e, np.nextafter(lv, np.inf), np.full(m, np.inf)))
    # in the closed window an allowed end at or beyond the window's own end keeps that end
    w_lo, w_hi = lo3[m:2 * m], hi3[m:2 * m]
    lo3[m:2 * m] = np.where(w_lo <= e, a[m:2 * m], w_lo)
    hi3[m:2 * m] = np.where(w_hi >= lv, b[m:2 * m], w_hi)
    A = np.concatenate((np.full(lo_f.size, -np.inf), a))
    Bn = np.concatenate((np.full(lo_f.size, np.inf), b))
    LO, HI = np.concatenate((lo_f, lo3)), np.concatenate((hi_f, hi3))
    empty = LO > HI
    # forbidden: (A, LO) and (HI, B), or all of (A, B) where nothing is allowed
    first_hi = np.where(empty, Bn, np.minimum(LO, Bn))
    second_lo = np.where(empty, Bn, np.maximum(HI, A))
    return np.concatenate((A, second_lo)), np.concatenate((first_hi, Bn))


def solve(problem, constraints, lower, upper):
    """Exact minimiser of eq. 8 over linear springs under the limits with friction kept.

    Parameters
    ----------
    problem : DesignProblem
        The scenarios (tasks × tolerance scales) of a linear spring.
    constraints : list of Constraint
        Limits of the types in ``COVERS``.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].

    Returns
    -------
    alpha : float
        The optimal compliance [rad/(N·m)].
    value : float
        Eq. 8 there, weighted over the scenarios [J].

    Raises
    ------
    InfeasibleDesignError
        No compliance meets every limit with friction kept.
    """
    hi_bound = math.inf if upper is None else float(upper)
    blocks = [_Block(sc) for sc in problem.scenarios]
    if len(blocks) == 1:
        blk = blocks[0]
        pos, state_of_point, inside = blk.win.pos, blk.win.state_of_point, blk.win.inside
        merged = None
    else:  # every scenario's events in one sorted list
        allpos = np.concatenate([b.win.pos for b in blocks])
        # entering before leaving at a tie across tasks too, as within one (state_of_point counts entering ends)
        merged = np.lexsort((np.concatenate([b.win.kinds for b in blocks]), allpos))
        pos = allpos[merged]
        enters = np.sort(np.concatenate([b.win.enters for b in blocks]))
        inside = None

        def state_of_point(x):
            at = np.searchsorted(enters, x, side="right") - np.searchsorted(enters, x, side="left")
            return np.searchsorted(pos, x, side="left") + at

    a2 = sum(blk.a2 for blk in blocks)
    if merged is None:  # every state's coefficients from the trajectory's cached prefix sums
        a1, a0 = blocks[0].energy_pieces()
    else:
        starts = [blk.energy_start() for blk in blocks]
        start1, start0 = sum(s[0] for s in starts), sum(s[1] for s in starts)
        deltas = [blk.energy_deltas() for blk in blocks]
        d1 = np.concatenate([d[0] for d in deltas])[merged]
        d0 = np.concatenate([d[1] for d in deltas])[merged]
        a1 = np.concatenate(([start1], start1 + np.cumsum(d1)))
        a0 = np.concatenate(([start0], start0 + np.cumsum(d0)))

    subs, forbidden = {}, {}  # per limit: its quadratic sublevel sets, or what it forbids sample by sample
    for k, con in enumerate(constraints):
        if isinstance(con, RmsCurrentLimit):
            subs[k] = []
            for b, blk in enumerate(blocks):  # mean squared current <= bound², convex per piece
                c2, c1, c0 = blk.rms()
                if merged is not None:  # the scenario's states over the merged events
                    own = np.zeros(pos.size + 1, dtype=np.int64)
                    owner = np.concatenate([np.full(x.win.pos.size, j) for j, x in enumerate(blocks)])[merged]
                    own[1:] = np.cumsum(owner == b)
                    c1, c0 = c1[own], c0[own]
                subs[k].append((c2, c1, c0, con.bound ** 2))
        elif isinstance(con, VelocityLimit) and con.p == 2.0:
            subs[k] = []
            for blk in blocks:  # mean squared motor velocity: no sign, one quadratic everywhere
                n = blk.n
                subs[k].append((float(np.sum(blk.v ** 2)) / n, np.full(pos.size + 1, 2.0 * float(np.sum(blk.u * blk.v)) / n),
                                np.full(pos.size + 1, float(np.sum(blk.u ** 2)) / n), con.bound ** 2))
        else:
            parts = [_forbidden(blk, con) for blk in blocks]
            forbidden[k] = (np.concatenate([lo for lo, _ in parts]), np.concatenate([hi for _, hi in parts]))

    def minimum(ks, feasibility=False):
        """The optimum under the limits ``ks`` only (None if they exclude every compliance); or whether one exists."""
        flo = [forbidden[k][0] for k in ks if k in forbidden]
        if flo:
            set_lo, set_hi = feasible_set(np.concatenate(flo), np.concatenate([forbidden[k][1] for k in ks
                                                                               if k in forbidden]),
                                          float(lower), hi_bound)
        else:  # the compliance bounds alone
            ok = float(lower) <= hi_bound
            set_lo, set_hi = np.array([float(lower)] if ok else []), np.array([hi_bound] if ok else [])
        sub = [q for k in ks if k in subs for q in subs[k]]
        if feasibility and not sub:  # per-sample limits only: feasible exactly where the set is not empty
            return bool(set_lo.size)
        best = minimize_pieces(pos, state_of_point, a2, a1, a0, set_lo, set_hi, sub, inside)
        return best is not None if feasibility else best

    best = minimum(range(len(constraints)))
    if best is None:
        from .true_limits import conflicts

        names, why = conflicts(lambda ks: minimum(ks, feasibility=True), [c.name for c in constraints],
                               float(lower), hi_bound)
        raise InfeasibleDesignError("no linear spring meets every limit with friction kept (true model): " + why,
                                    names)
    return best[0], best[1]


def solve_checked(problem, constraints, lower, upper, report=None):
    """:func:`solve`, then the design evaluated by the model's kernels (the check every true-model design passes).

    The optimum without the per-sample peak limits comes first; where it meets them exactly it is
    the optimum with them, and the feasible set is never built.

    Parameters
    ----------
    problem : DesignProblem
        The scenarios of a linear spring.
    constraints : list of Constraint
        Limits of the types in ``COVERS``.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    report : dict, optional
        Filled with ``"moved_by"``: the per-sample limits that the optimum without them breaks
        (what moved the design; eq. 8 is not convex, so such a limit need not hold with equality
        at the optimum).

    Returns
    -------
    alpha : float
        The optimal compliance [rad/(N·m)].
    value : float
        Eq. 8 by the solver's sums [J].
    table : dict
        Every limit with friction kept, by the kernels.
    energy_j, magnitude_j : float
        Eq. 8 and its magnitude by the kernels [J] (:func:`evaluate_with_friction`).
    """
    tasks = problem.tasks
    weights = [sc.weight for sc in problem.scenarios]

    def evaluate(x):
        return evaluate_with_friction(tasks, problem.actuator, constraints, float(x), problem.scales, weights=weights)

    quadratic = [c for c in constraints if is_quadratic_limit(c)]
    x, value = solve(problem, quadratic, lower, upper)
    table, energy, magnitude = evaluate(x)
    moved_by = ()
    if len(quadratic) < len(constraints) and not all(v <= b for v, b in table.values()):
        moved_by = tuple(k for k, (v, b) in table.items() if not v <= b)
        x, value = solve(problem, constraints, lower, upper)
        table, energy, magnitude = evaluate(x)
    if report is not None:
        report["moved_by"] = moved_by
    return x, value, table, energy, magnitude


def _peaks(traj):
    """``(max |q̇_l|, max |τ_l|)`` of a trajectory [rad/s], [N·m] (cached on the immutable record)."""
    return cached_on(traj, "_true_model_peaks", lambda: (float(np.max(np.abs(traj.velocity_rad_per_s))),
                                                          float(np.max(np.abs(traj.torque_nm)))))


def limits_with_friction(tasks, actuator, constraints, spring, scales=(1.0,), fallback=None) -> dict:
    """``name -> (value, bound)`` of every limit on a spring, Coulomb friction kept, worst task and scale.

    Evaluated by the model's kernels (eqs. 7, 1 and 5 with the Coulomb sign,
    :mod:`seadesign.model`), not by the solver's own sums: the check of every true-model
    design, and what the hardware sees for a design of the paper's stand-in.

    Parameters
    ----------
    tasks : list of Task
        The tasks (:func:`~seadesign.design.problem.as_tasks`).
    actuator : ActuatorParams
        The actuator of tasks that carry none.
    constraints : sequence of Constraint
        The limits.
    spring : LinearSpring, PiecewiseLinearSpring or float
        The spring (a number is a linear compliance [rad/(N·m)]).
    scales : sequence of float, default (1.0,)
        Tolerance scales of the compliance [-].
    fallback : dict, optional
        ``name -> (value, bound)`` for limits without a friction-kept form here (the power bound,
        the voltage with inductance): their entry is taken from it.
    """
    return evaluate_with_friction(tasks, actuator, constraints, spring, scales, fallback)[0]


def evaluate_with_friction(tasks, actuator, constraints, spring, scales=(1.0,), fallback=None, weights=None):
    r"""The limits with friction kept, eq. 8 and its magnitude, from one evaluation of eqs. 7 and 1 per scenario.

    Parameters
    ----------
    tasks : list of Task
        The tasks.
    actuator : ActuatorParams
        The actuator of tasks that carry none.
    constraints : sequence of Constraint
        The limits.
    spring : LinearSpring, PiecewiseLinearSpring or float
        The spring (a number is a linear compliance [rad/(N·m)]).
    scales : sequence of float, default (1.0,)
        Tolerance scales of the compliance [-].
    fallback : dict, optional
        Entries for limits without a friction-kept form here (as for :func:`limits_with_friction`).
    weights : sequence of float, optional
        Weight of each (task, scale) scenario in eq. 8, in the order tasks × scales (default:
        the task's weight shared between its scales).

    Returns
    -------
    limits : dict
        As :func:`limits_with_friction`.
    energy_j : float
        Eq. 8, weighted [J].
    magnitude_j : float
        :math:`\Delta t\sum|i_m v_s|`, weighted [J]: the size against which eq. 8's rounding is judged.
    """
    from ..model import _eq1, _eq5, _eq7, _motor_state, _power
    from .report import _scaled

    linear = isinstance(spring, float)  # a linear compliance [rad/(N·m)]

    worst = {con.name: -math.inf for con in constraints if isinstance(con, COVERS)}
    energy = magnitude = 0.0
    j = 0
    for t in tasks:
        tr, act = t.trajectory, t.actuator or actuator
        kt = act.torque_constant_nm_per_a
        for s in scales:
            w = t.weight / len(scales) if weights is None else weights[j]
            j += 1
            sp = _scaled(spring, s)
            if linear:  # eqs. 7 and 1 with the Coulomb sign, once: the kernels of _motor_state at one compliance
                r = act.gear_ratio
                peak_qd, peak_tau = _peaks(tr)
                dq = _eq7(tr.velocity_rad_per_s, tr.torque_rate_nm_per_s, sp, r)
                # the package's standstill threshold (standstill_threshold_rad_per_s) from the cached peak |q̇_l|
                tau = _eq1(_eq7(tr.acceleration_rad_per_s2, tr.torque_accel_nm_per_s2, sp, r), dq, tr.torque_nm, act,
                           1e-9 * r * (peak_qd + 1e-300), True, r)
            else:
                dq, tau = _motor_state(tr, act, sp, True)  # eqs. 7 and 1 with the Coulomb sign, once
            power = _power(tau, dq, act.motor_constant_nm_per_sqrt_w ** 2)
            energy += w * tr.dt_s * float(power.sum())
            magnitude += w * tr.dt_s * float(np.abs(power).sum())
            abs_tau = None
            for con in constraints:
                if not isinstance(con, COVERS):
                    continue
                if isinstance(con, VelocityLimit):
                    v = np.abs(dq)
                    val = float(v.max()) if con.p == math.inf else float(np.mean(v ** con.p) ** (1.0 / con.p))
                elif isinstance(con, ElongationLimit):  # a linear spring's |α τ_l| peaks where |τ_l| does
                    val = abs(sp) * peak_tau if linear else float(np.abs(elongation_rad(tr, sp)).max())
                elif isinstance(con, VoltageLimit):
                    val = float(np.abs(_eq5(tau, dq, kt, act.resistance_ohm)).max())
                elif isinstance(con, InductiveVoltageLimit):  # L di/dt of the friction-free current (module doc)
                    if not tr.periodic:
                        raise ValueError("winding_inductance_h needs a periodic trajectory (di/dt is a spectral "
                                         "derivative)")
                    di = spectral_derivative(motor_current_a(tr, act, sp, friction=False), tr.dt_s,
                                             bandwidth_harmonic(tr))
                    val = float(np.max(np.abs(_eq5(tau, dq, kt, act.resistance_ohm) + con.inductance_h * di)))
                elif isinstance(con, TorqueLimit):
                    abs_tau = np.abs(tau) if abs_tau is None else abs_tau
                    val = float(abs_tau.max())
                elif isinstance(con, RmsCurrentLimit):
                    val = float(np.sqrt(np.mean(tau * tau))) / kt
                    if isinstance(con, WindingTemperatureLimit):
                        val = con.temperature(val)
                else:  # the peak current
                    abs_tau = np.abs(tau) if abs_tau is None else abs_tau
                    val = float(abs_tau.max()) / kt
                worst[con.name] = max(worst[con.name], val)
    out = {}
    for con in constraints:
        if isinstance(con, COVERS):
            out[con.name] = (worst[con.name], getattr(con, "reported_bound", con.bound))
        elif fallback is not None and con.name in fallback:
            out[con.name] = tuple(fallback[con.name])
    return out, energy, magnitude
