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

The inductive voltage :math:`L\,di/dt` is not covered: with the Coulomb step kept the current
jumps at every kink, so its derivative is impulsive (see :mod:`~seadesign.design.drive_limits`).
"""

from __future__ import annotations

import math

import numpy as np

from ..model import (coulomb_level_nm, elongation_rad, motor_torque_nm, motor_velocity_rad_per_s,
                     standstill_threshold_rad_per_s, supply_voltage_v)
from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .drive_limits import CurrentLimit, RmsCurrentLimit
from .errors import InfeasibleDesignError
from .intervals import abs_affine_interval, feasible_set, minimize_pieces

__all__ = ["COVERS", "covers", "solve", "limits_with_friction"]

#: The constraint types this solver covers (a peak velocity norm, or the RMS of velocity).
COVERS = (VelocityLimit, TorqueLimit, VoltageLimit, ElongationLimit, CurrentLimit, RmsCurrentLimit)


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


class _Block:
    """One scenario's per-sample affine channels and Coulomb data (eqs. 7, 1, 5 at a tolerance scale)."""

    def __init__(self, sc):
        act, p = sc.actuator, sc.parts
        n = sc.traj.n_samples
        self.sc, self.n = sc, n
        self.u, self.v = p.velocity.offset, p.velocity.slope
        self.T0, self.T1 = p.torque.offset, p.torque.slope
        self.V0, self.V1 = p.voltage.offset, p.voltage.slope
        mu = coulomb_level_nm(sc.traj.torque_nm, act)
        self.mu = np.broadcast_to(np.asarray(mu, dtype=float), (n,))
        self.kt, self.rm = act.torque_constant_nm_per_a, act.resistance_ohm
        self.km2 = act.motor_constant_nm_per_sqrt_w ** 2
        self.w = sc.weight * sc.traj.dt_s
        thr = standstill_threshold_rad_per_s(sc.traj, act)
        moving = self.v != 0
        self.events = moving & (self.mu != 0)  # samples whose Coulomb sign changes with the compliance
        safe = np.where(moving, self.v, 1.0)
        z = -self.u / safe
        half = thr / np.abs(safe)
        self.enter, self.leave = z - half, z + half  # the standstill window [enter, leave]
        # the sign below the window (α → -∞), inside it, and above it
        still = np.where(np.abs(self.u) <= thr, 0.0, np.sign(self.u))
        self.s_below = np.where(moving, -np.sign(self.v), still)
        self.s_above = np.where(moving, np.sign(self.v), still)

    def energy_coef(self, s):
        """``(a1, a0)`` per sample of eq. 8's integrand times its weight, Coulomb sign ``s``."""
        c = self.T0 + self.mu * s
        a1 = self.w * (2.0 * self.T1 * c / self.km2 + self.T1 * self.u + c * self.v)
        a0 = self.w * (c * c / self.km2 + c * self.u)
        return a1, a0

    @property
    def a2(self) -> float:
        return float(self.w * np.sum(self.T1 * self.T1 / self.km2 + self.T1 * self.v))

    def rms_coef(self, s):
        """``(c1, c0)`` per sample of the mean squared current, Coulomb sign ``s``."""
        c = self.T0 + self.mu * s
        f = 1.0 / (self.n * self.kt * self.kt)
        return 2.0 * f * self.T1 * c, f * c * c

    def peak_channel(self, con):
        """``(offset, slope, coulomb)`` of the quantity a peak limit bounds (Coulomb term times the sign)."""
        if isinstance(con, VelocityLimit):
            return self.u, self.v, np.zeros(self.n)
        if isinstance(con, TorqueLimit):
            return self.T0, self.T1, self.mu
        if isinstance(con, CurrentLimit):
            return self.T0 / self.kt, self.T1 / self.kt, self.mu / self.kt
        if isinstance(con, VoltageLimit):
            return self.V0, self.V1, self.mu * self.rm / self.kt
        raise TypeError(type(con).__name__)


def _forbidden(block, con):
    """Open intervals of compliance that limit ``con`` forbids on one scenario (ends, two arrays)."""
    if isinstance(con, ElongationLimit):
        tau = block.sc.traj.torque_nm
        peak = block.sc.scale * float(np.max(np.abs(tau)))
        if peak == 0:
            return np.empty(0), np.empty(0)
        return np.array([-np.inf, con.bound / peak]), np.array([-con.bound / peak, np.inf])
    o, s, c = block.peak_channel(con)
    B = con.bound
    ev = block.events & (c != 0)
    lo_out, hi_out = [], []
    # samples without a sign change: one interval over the whole line
    fixed = ~ev
    sgn = block.s_above[fixed]
    lo, hi = abs_affine_interval(o[fixed] + c[fixed] * sgn, s[fixed], B)
    _minus(lo_out, hi_out, -np.inf, np.inf, lo, hi)
    if np.any(ev):
        e, lv = block.enter[ev], block.leave[ev]
        oe, se, ce = o[ev], s[ev], c[ev]
        below, above = block.s_below[ev], block.s_above[ev]
        lo, hi = abs_affine_interval(oe + ce * below, se, B)
        _minus(lo_out, hi_out, -np.inf, e, lo, hi)
        lo, hi = abs_affine_interval(oe, se, B)  # in the window the sign is 0
        # the window is closed: what it forbids reaches one ulp beyond its ends
        _minus(lo_out, hi_out, np.nextafter(e, -np.inf), np.nextafter(lv, np.inf), lo, hi, closed=(e, lv))
        lo, hi = abs_affine_interval(oe + ce * above, se, B)
        _minus(lo_out, hi_out, lv, np.inf, lo, hi)
    return np.concatenate(lo_out), np.concatenate(hi_out)


def _minus(lo_out, hi_out, a, b, lo, hi, closed=None):
    """Append the open intervals of region ``(a, b)`` outside ``[lo, hi]`` (per sample)."""
    a = np.broadcast_to(a, np.shape(lo))
    b = np.broadcast_to(b, np.shape(lo))
    empty = lo > hi
    if closed is not None:  # a closed region: the allowed part keeps its own closed ends
        lo = np.where(lo <= closed[0], a, lo)
        hi = np.where(hi >= closed[1], b, hi)
    # forbidden: (a, lo) and (hi, b), or all of (a, b) where nothing is allowed
    lo_out.append(np.where(empty, a, a))
    hi_out.append(np.where(empty, b, np.minimum(lo, b)))
    lo_out.append(np.where(empty, b, np.maximum(hi, a)))
    hi_out.append(np.where(empty, b, b))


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
    # the breakpoints (window ends) of every scenario, entering before leaving at a tie
    pos, kind, owner, index = [], [], [], []
    for b, blk in enumerate(blocks):
        idx = np.flatnonzero(blk.events)
        pos += [blk.enter[idx], blk.leave[idx]]
        kind += [np.zeros(idx.size, dtype=np.int8), np.ones(idx.size, dtype=np.int8)]
        owner += [np.full(2 * idx.size, b)]
        index += [idx, idx]
    pos, kind = np.concatenate(pos), np.concatenate(kind)
    owner = np.concatenate(owner) if owner else np.empty(0, dtype=int)
    index = np.concatenate(index) if index else np.empty(0, dtype=int)
    order = np.lexsort((kind, pos))
    pos, kind, owner, index = pos[order], kind[order], owner[order], index[order]

    a2 = sum(blk.a2 for blk in blocks)
    d1, d0 = np.zeros(pos.size), np.zeros(pos.size)
    start1 = start0 = 0.0
    rms = [(c, blk) for c in constraints if isinstance(c, RmsCurrentLimit) for blk in blocks]
    rms_vel = [(c, blk) for c in constraints if isinstance(c, VelocityLimit) and c.p == 2.0 for blk in blocks]
    sub = []
    for b, blk in enumerate(blocks):
        s1, s0 = blk.energy_coef(blk.s_below)
        start1, start0 = start1 + float(np.sum(s1)), start0 + float(np.sum(s0))
        for k, (s_from, s_to) in enumerate(((blk.s_below, 0.0), (0.0, blk.s_above))):
            sel = (owner == b) & (kind == k)
            i = index[sel]
            f1, f0 = blk.energy_coef(np.broadcast_to(s_from, (blk.n,)))
            t1, t0 = blk.energy_coef(np.broadcast_to(s_to, (blk.n,)))
            d1[sel], d0[sel] = (t1 - f1)[i], (t0 - f0)[i]
    a1 = np.concatenate(([start1], start1 + np.cumsum(d1)))
    a0 = np.concatenate(([start0], start0 + np.cumsum(d0)))
    for con, blk in rms:  # mean squared current <= bound², one convex quadratic per piece
        sub.append(_rms_states(blk, blk.rms_coef, pos, kind, owner, index, blocks.index(blk), con.bound ** 2,
                               float(np.sum(blk.T1 ** 2)) / (blk.n * blk.kt ** 2)))
    for con, blk in rms_vel:  # mean squared motor velocity: no sign, one quadratic everywhere
        n = blk.n
        sub.append((float(np.sum(blk.v ** 2)) / n, np.full(pos.size + 1, 2.0 * float(np.sum(blk.u * blk.v)) / n),
                    np.full(pos.size + 1, float(np.sum(blk.u ** 2)) / n), con.bound ** 2))

    flo, fhi = [], []
    for con in constraints:
        if isinstance(con, RmsCurrentLimit) or (isinstance(con, VelocityLimit) and con.p == 2.0):
            continue
        for blk in blocks:
            lo, hi = _forbidden(blk, con)
            flo.append(lo)
            fhi.append(hi)
    set_lo, set_hi = feasible_set(np.concatenate(flo) if flo else np.empty(0),
                                  np.concatenate(fhi) if fhi else np.empty(0), float(lower), hi_bound)
    enters = pos[kind == 0]

    def state_of_point(x):
        at = np.searchsorted(enters, x, side="right") - np.searchsorted(enters, x, side="left")
        return np.searchsorted(pos, x, side="left") + at

    best = minimize_pieces(pos, state_of_point, a2, a1, a0, set_lo, set_hi, sub)
    if best is None:
        names = [c.name for c in constraints]
        raise InfeasibleDesignError(
            "no linear spring meets every limit with friction kept (true model): " + ", ".join(names), names)
    return best[0], best[1]


def _rms_states(blk, coef, pos, kind, owner, index, b, level, c2):
    """Per-state coefficients of one scenario's mean squared current (its own events only change it)."""
    s1, s0 = coef(blk.s_below)
    d1, d0 = np.zeros(pos.size), np.zeros(pos.size)
    for k, (s_from, s_to) in enumerate(((blk.s_below, 0.0), (0.0, blk.s_above))):
        sel = (owner == b) & (kind == k)
        i = index[sel]
        f1, f0 = coef(np.broadcast_to(s_from, (blk.n,)))
        t1, t0 = coef(np.broadcast_to(s_to, (blk.n,)))
        d1[sel], d0[sel] = (t1 - f1)[i], (t0 - f0)[i]
    c1 = np.concatenate(([float(np.sum(s1))], float(np.sum(s1)) + np.cumsum(d1)))
    c0 = np.concatenate(([float(np.sum(s0))], float(np.sum(s0)) + np.cumsum(d0)))
    return c2, c1, c0, level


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
    from .report import _scaled

    out = {}
    for con in constraints:
        if not isinstance(con, COVERS):
            if fallback is not None and con.name in fallback:
                out[con.name] = tuple(fallback[con.name])
            continue
        worst = -math.inf
        for t in tasks:
            tr, act = t.trajectory, t.actuator or actuator
            for s in scales:
                sp = _scaled(spring, s)
                if isinstance(con, VelocityLimit):
                    v = np.abs(motor_velocity_rad_per_s(tr, act, sp))
                    val = float(v.max()) if con.p == math.inf else float(np.mean(v ** con.p) ** (1.0 / con.p))
                elif isinstance(con, ElongationLimit):
                    val = float(np.max(np.abs(elongation_rad(tr, sp))))
                elif isinstance(con, VoltageLimit):
                    val = float(np.max(np.abs(supply_voltage_v(tr, act, sp, friction=True))))
                else:
                    tau = motor_torque_nm(tr, act, sp, friction=True)
                    if isinstance(con, TorqueLimit):
                        val = float(np.max(np.abs(tau)))
                    else:
                        i = tau / act.torque_constant_nm_per_a
                        val = float(np.sqrt(np.mean(i * i))) if isinstance(con, RmsCurrentLimit) else float(
                            np.max(np.abs(i)))
                worst = max(worst, val)
        out[con.name] = (worst, con.bound)
    return out
