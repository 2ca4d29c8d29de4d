r"""Exact decomposition solver for piecewise-linear (nonlinear) springs: the problem, split by segment.

The one-dimensional machinery it calls (per-segment minimisers, coupling multipliers) is
:mod:`~seadesign.design.decomposition`.

With a spring of :math:`m` linear segments (eq. 10, :func:`seadesign.springs.segment_matrix`),
sample :math:`i` sees only the compliance :math:`\alpha_{s(i)}` of the segment :math:`s(i)`
that holds its load torque. :func:`solve` minimises eq. 9 over
:math:`\alpha\in\mathbb R^m` exactly (up to floating point) by exploiting that structure;
:func:`~seadesign.design.design_spring` calls it for ``segments > 1`` where
:func:`applies` says so, and checks and reports the result as for every solver.

Coverage
--------
Energy objectives (eq. 9, with or without Coulomb friction, weighted sums of them) over one or
several tasks and tolerance scales combined by ``aggregate="sum"``, with any of: peak motor
velocity, motor torque, peak current and supply voltage bounds (per-sample limits), the
peak-elongation bound, and RMS motor-velocity and RMS current bounds (the drive limits of
:mod:`~seadesign.design.drive_limits`, friction neglected as there). These stay on the CVXPY
path (:mod:`~seadesign.design.convex`): the peak-power bound, velocity bounds with other p-norms,
``aggregate="max"`` (the worst case) and velocity-norm objectives.

One task at scale 1 with a constant Coulomb level takes its per-segment terms (eq. 9 from the
per-segment Gram matrices of the load channels, the kinks in segment order, the elongation
couplings) from :mod:`~seadesign.design.segmentation`, computed once per trajectory and
breakpoints (:func:`segment_energy`, :func:`elongation_couplings`); with only peak limits it
skips the general problem altogether (:mod:`~seadesign.design.piecewise`).

Proof sketch
------------
**The objective separates.** Eq. 9 is a sum over samples of
:math:`(\gamma_{1i}\alpha + \gamma_{2i})^2/k_m^2 + c_{abs}|\dot q_{l,i} - \dot\tau_{l,i}\alpha|
+ b_m r^2(\dot q_{l,i} - \dot\tau_{l,i}\alpha)^2 + \text{const}` at
:math:`\alpha = \alpha_{s(i)}`. Grouping the samples by segment (and adding the weighted tasks and
tolerance scales, which share the segments) gives :math:`E = \sum_s f_s(\alpha_s)` with

.. math:: f_s(\alpha) = a_{2s}\alpha^2 + a_{1s}\alpha + a_{0s} + \sum_{k\in s} w_k|\alpha - z_k|,

:math:`a_{2s} = \Delta t\sum_{i\in s}(\gamma_{1i}^2/k_m^2 + b_m r^2\dot\tau_{l,i}^2) \ge 0`,
kinks :math:`z_k = \dot q_{l,k}/\dot\tau_{l,k}` and weights
:math:`w_k = \Delta t\,c_{abs}|\dot\tau_{l,k}| \ge 0` (a sample with :math:`\dot\tau_{l,k} = 0`
adds a constant): a convex piecewise quadratic of one variable per segment.

**Per-sample constraints are intervals.** A bound :math:`|\text{slope}_i\,\alpha_{s(i)} +
\text{offset}_i| \le b` (peak motor velocity, supply voltage and motor torque with friction
neglected) involves one segment, so it is an interval of that segment's compliance; with the
compliance bounds the per-sample constraints form a box :math:`[lo_s, hi_s]`.

**Only the extreme torques bind for elongation.** With :math:`\alpha \ge 0` the elongation
:math:`\delta(\tau) = \int_0^\tau \alpha(t)\,dt` is non-decreasing in :math:`\tau`, non-negative for
:math:`\tau \ge 0` and non-positive for :math:`\tau \le 0`; the coefficients of
:math:`\delta(\tau)` (the lengths of :math:`[0,\tau]` in each segment, times the tolerance scale)
grow entry by entry with :math:`|\tau|` on each side. So the bound at every sample of every task
and scale is implied by two linear constraints :math:`g^+\cdot\alpha \le e` and
:math:`g^-\cdot\alpha \le e` at the largest and the smallest torque (largest scale), with
:math:`g^\pm \ge 0`. Their supports share at most the one segment that straddles zero (none
when zero is a breakpoint). An RMS velocity (or current) bound of one scenario is
:math:`\sum_s(p_{2s}\alpha_s^2 + p_{1s}\alpha_s) + p_0 \le nV^2`, :math:`p_{2s} \ge 0`.

**How the multipliers are found.** The problem is convex with linear (elongation) and convex
quadratic (RMS) couplings, so KKT points are global minima.

* *One linear coupling* :math:`g\cdot\alpha \le c`. For a multiplier :math:`\lambda \ge 0` every
  segment's smallest minimiser of :math:`f_s + \lambda g_s\alpha` on its box is
  :math:`\alpha_s(\lambda)`, non-increasing and piecewise linear in :math:`\lambda` (so it stays in
  :math:`[lo_s, \alpha_s(0)]`): with the ends of that interval added as kinks of infinite weight, :math:`\alpha_s = z_k` while
  :math:`-\lambda g_s` lies in the subdifferential :math:`[d^-_k, d^+_k]` at kink :math:`k`,
  and :math:`\alpha_s = -(a_{1s} + S + \lambda g_s)/(2a_{2s})` between (:math:`S` the kinks'
  sign sum there; a jump when :math:`a_{2s} = 0`). The knots :math:`-d^\pm_k/g_s` are known in
  closed form and sorted within a segment, so one merge gives the coupling
  :math:`C(\lambda) = \sum_s g_s\alpha_s(\lambda)` as an exact non-increasing polyline
  (:class:`_Curve`); :math:`C(\lambda) = c` is solved on its linear piece in closed form, and
  where :math:`C` jumps over :math:`c` (segments flat there) the two one-sided minimisers are
  combined so that the constraint is tight. The point is then re-evaluated exactly
  (a Newton step on the exact piece corrects the rounding of the polyline's sums).
* *Two elongation couplings sharing segment 0.* For a fixed :math:`\alpha_0` each side is a
  one-coupling problem with budget :math:`e - g^\pm_0\alpha_0`, whose optimal value
  :math:`V^\pm` is convex in the budget with slope :math:`-\lambda^\pm`. So
  :math:`F(\alpha_0) = f_0(\alpha_0) + V^+ + V^-` is convex, with subgradient
  :math:`f_0'(\alpha_0) + g^+_0\lambda^+(\alpha_0) + g^-_0\lambda^-(\alpha_0)`, monotone and
  piecewise linear with its breakpoints at segment 0's kinks and where a budget meets a vertex
  of a side's polyline (both sets ascending in :math:`\alpha_0`). Every k-th breakpoint
  (:math:`k \approx \sqrt{\text{their number}}`) brackets the root between two of them; the
  breakpoints inside the bracket then give its pieces, on which the subgradient is linear, and
  the root lies on one of them (closed form) or at a breakpoint (a jump). Couplings with
  disjoint supports are independent.
* *RMS bounds* (one per task and tolerance scale) are outer searches on their multipliers
  :math:`\mu_j` (the Lagrangian keeps the same form with :math:`a_2 + \mu p_2`,
  :math:`a_1 + \mu p_1`): the coupling's value is non-increasing in :math:`\mu` (exchange
  argument: :math:`f(x_1) + \mu_1 q(x_1) \le f(x_2) + \mu_1 q(x_2)` and vice versa give
  :math:`(\mu_2 - \mu_1)(q(x_2) - q(x_1)) \le 0`, also with the other constraints kept as
  constraints), so a safeguarded regula falsi (Illinois) brackets the root to adjacent floats
  or a rounding-level residual.

**Termination and optimality.** Every step is a finite pass over sorted arrays except the RMS
search, whose bracket shrinks at least by half every third step. At the end :math:`\alpha`
minimises the Lagrangian on the box for non-negative multipliers, meets the couplings, and each
multiplier is zero or its coupling tight: the KKT conditions of a convex problem, sufficient
for a global minimum.

**Tie-break.** Where the optimum is not unique in a segment (a flat direction: no samples, zero
torque rate everywhere, or a flat piece of :math:`f_s` plus the multiplier terms) the smallest
feasible compliance is taken; at a jump of a coupling, the smallest combination that makes it
tight.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit, sample_intervals
from .drive_limits import CurrentLimit, RmsCurrentLimit, current_parts
from .decomposition import _ARRIVE, _EPS, _LOWER, _TIGHT, _UPPER, _Curve, _Kinks, solve_arrays  # noqa: F401
from .errors import InfeasibleDesignError

__all__ = ["applies", "solve", "segment_energy", "elongation_couplings", "Elongation", "RmsBound", "limit_values"]



def _per_sample(con) -> bool:
    return (type(con) in (TorqueLimit, VoltageLimit, CurrentLimit)
            or (type(con) is VelocityLimit and con.p == math.inf))


def _rms(con) -> bool:
    return (type(con) is VelocityLimit and con.p == 2.0) or isinstance(con, RmsCurrentLimit)


def _rms_part(con, sc):
    """The per-sample quantity whose RMS ``con`` bounds: motor velocity (eq. 7) or current (eq. 1 / k_t)."""
    return current_parts(sc) if isinstance(con, RmsCurrentLimit) else sc.parts.velocity


def applies(problem, obj, cons) -> bool:
    """Whether :func:`solve` covers the problem (see the module's *Coverage*).

    Parameters
    ----------
    problem : DesignProblem
        A nonlinear-spring problem (``problem.breakpoints`` set).
    obj : WeightedObjective
        The objective.
    cons : list of Constraint
        The constraints.
    """
    return (problem.breakpoints is not None and problem.aggregate == "sum" and obj.energy_only
            and all(_per_sample(c) or _rms(c) or isinstance(c, ElongationLimit) for c in cons))


@dataclass(frozen=True)
class Elongation:
    """The two linear couplings of a peak-elongation bound: ``g_plus @ α <= bound``, ``g_minus @ α <= bound``.

    Attributes
    ----------
    g_plus, g_minus : ndarray, shape (m,)
        Non-negative weights [N·m]: the lengths of :math:`[0, \\tau_{max}]` and
        :math:`[\\tau_{min}, 0]` in each segment (times the largest tolerance scale).
    bound : float
        :math:`e` [rad].
    name : str
        As reported in conflicts.
    """

    g_plus: np.ndarray
    g_minus: np.ndarray
    bound: float
    name: str = "max_elongation_rad"

    @functools.cached_property
    def rows(self) -> np.ndarray:
        """``(2, m)``: ``g_plus`` and ``g_minus`` stacked (both couplings in one product)."""
        return np.array([self.g_plus, self.g_minus])

    @functools.cached_property
    def shared(self) -> np.ndarray:
        """The segments both couplings weigh (at most the one that straddles zero)."""
        return ((self.g_plus > 0) & (self.g_minus > 0)).nonzero()[0]


@dataclass(frozen=True)
class RmsBound:
    """A separable convex coupling ``Σ_s (p2_s α_s² + p1_s α_s) + p0 <= c`` (``p2 >= 0``).

    Attributes
    ----------
    p2, p1 : ndarray, shape (m,)
        [(rad/s)²·(N·m/rad)²] and [(rad/s)²·N·m/rad].
    p0, c : float
        [(rad/s)²]; for an RMS bound :math:`V` over :math:`n` samples, ``c = n V²``.
    name : str
        As reported in conflicts.
    """

    p2: np.ndarray
    p1: np.ndarray
    p0: float
    c: float
    name: str

    def value(self, alpha) -> float:
        """Left-hand side at compliances ``alpha`` [(rad/s)²].

        Parameters
        ----------
        alpha : ndarray, shape (m,)
            Segment compliances [rad/(N·m)].
        """
        return float(self.p2 @ (alpha * alpha) + self.p1 @ alpha + self.p0)


# ---------------------------------------------------------------------------- problem data
def _energy_terms(problem, obj):
    """``(a2, a1, z, w, seg, a0)``: per-segment coefficients, kinks and the constant of the weighted eq. 9."""
    fast = _energy_terms_one_pass(problem, obj)
    if fast is not None:
        return fast[:6]
    m = problem.m
    a2, a1 = np.zeros(m), np.zeros(m)
    a0 = 0.0
    zs, ws, ss = [], [], []
    for sc in problem.scenarios:
        for ow, o in obj.parts:
            f = ow * sc.weight
            if f == 0:
                continue
            t = o.terms(sc)
            a2 += f * np.bincount(sc.segment, t.q2, m)
            a1 += f * np.bincount(sc.segment, t.q1, m)
            a0 += f * float(t.q0.sum())
            if t.kink.any():
                # in increasing z when one scenario at scale 1 holds them: the trajectory's kinks, sorted once
                idx = _z_order(sc) if len(problem.scenarios) == 1 and sc.scale == 1.0 else np.flatnonzero(t.kink)
                idx = idx[t.kink[idx]]
                zs.append(t.z[idx])
                ws.append(f * t.w[idx])
                ss.append(sc.segment[idx])
    if not zs:
        return a2, a1, np.zeros(0), np.zeros(0), np.zeros(0, np.intp), a0
    if len(zs) == 1:
        return a2, a1, zs[0], ws[0], ss[0], a0
    return a2, a1, np.concatenate(zs), np.concatenate(ws), np.concatenate(ss), a0


def _energy_terms_one_pass(problem, obj):
    """:func:`_energy_terms` for one task at scale 1 with a constant Coulomb level (:func:`segment_energy`), plus
    the kinks as a :class:`_Kinks`; None when this does not apply."""
    if len(problem.scenarios) != 1 or problem.scenarios[0].scale != 1.0:
        return None
    sc = problem.scenarios[0]
    if sc.actuator.gear_load_coulomb_fraction:
        return None
    heat_w, coulomb_w = (sc.weight * w for w in obj.energy_weights)
    a2, a1, a0, K = segment_energy(sc.segmentation, sc.traj, sc.actuator, heat_w, coulomb_w)
    if K is None:
        return a2, a1, np.zeros(0), np.zeros(0), np.zeros(0, np.intp), a0, None
    return a2, a1, K.z, K.w, K.seg, a0, K


def segment_energy(grouping, traj, actuator, heat_w: float, coulomb_w: float):
    r"""Eq. 9 of one task split by segment, from cached sums: ``(a2, a1, a0, kinks)``.

    The smooth part of eq. 9 in segment :math:`s` is the linear spring's quadratic form
    (:func:`seadesign.energy.eq9_quadratic_sums` on the channels' unit basis, cached per actuator
    by :mod:`seadesign.design.linear`) of the segment's Gram matrix of the load channels; the
    kinks in (segment, z) order and their unit-weight sums are the trajectory's own
    (:mod:`seadesign.design.segmentation`), scaled by the Coulomb weight.

    Parameters
    ----------
    grouping : Segmentation
        The trajectory's segment structure.
    traj : LoadTrajectory
        The task.
    actuator : ActuatorParams
        Motor and transmission, with a constant Coulomb level.
    heat_w, coulomb_w : float
        Weights of eq. 9 and of its Coulomb part
        (:attr:`seadesign.design.objectives.WeightedObjective.energy_weights`, times the task's).

    Returns
    -------
    a2, a1 : ndarray, shape (m,)
        Per-segment coefficients [J·(N·m/rad)², J·N·m/rad].
    a0 : float
        The constant [J].
    kinks : _Kinks or None
        The Coulomb kinks and their weights (None without Coulomb friction).
    """
    from .linear import _TAU, _QD, _actuator_terms, trajectory_sums

    S, A = trajectory_sums(traj), _actuator_terms(actuator)
    dt = S.dt
    quad = grouping.gram @ A.quad.T  # (m, 3): eq. 9's a2, a1, a0 per segment, per unit weight, without Δt
    f = heat_w * dt
    a2, a1 = f * quad[:, 0], f * quad[:, 1]
    a0 = f * (float(quad[:, 2].sum()) - float(S.gram[_TAU, _QD]) / actuator.gear_efficiency)
    c = coulomb_w * dt * A.abs_weight
    if not c > 0:
        return a2, a1, a0, None
    a0 += coulomb_w * dt * A.heat_w * S.n + c * S.still_abs_qd
    unit = grouping.cache.get("kinks")
    if unit is None:
        unit = grouping.cache["kinks"] = _Kinks.grouped(grouping.kink_z, grouping.kink_abs_rate,
                                                        grouping.kink_segment, grouping.m)
    return a2, a1, a0, unit.scaled(c)


def _z_order(sc):
    r"""Indices of the scenario's samples with a torque rate, in increasing :math:`\dot q_l/\dot\tau_l` (cached)."""
    from .linear import trajectory_sums

    return trajectory_sums(sc.traj).z_order


def _kinks_sorted(problem) -> bool:
    """Whether :func:`_energy_terms` returns the kinks in increasing z."""
    return len(problem.scenarios) == 1 and problem.scenarios[0].scale == 1.0


def _box(problem, cons, lower, upper):
    """Compliance box of the per-sample constraints and bounds, and which constraint sets each end."""
    m = problem.m
    names = [_LOWER, _UPPER]
    lo, lo_by = np.full(m, float(lower)), np.zeros(m, np.intp)
    hi, hi_by = np.full(m, math.inf if upper is None else float(upper)), np.ones(m, np.intp)
    for con in cons:
        if not _per_sample(con):
            continue
        k, b = len(names), con.bound
        names.append(con.name)
        for sc in problem.scenarios:
            part = con.sample_bounds(sc)
            lo_i, hi_i = sample_intervals(part.slope, part.offset, b)
            _check_reachable(con, lo_i)
            grouping = sc.segmentation
            _tighten(lo, hi, lo_by, hi_by, grouping.reduce(np.maximum, lo_i, -math.inf),
                     grouping.reduce(np.minimum, hi_i, math.inf), k)
    names = np.array(names, dtype=object)
    return lo, hi, names[lo_by], names[hi_by]


def _check_reachable(con, lo_i):
    """A sample whose value does not depend on the compliance and exceeds the bound (interval ``[inf, -inf]``)."""
    if (lo_i == math.inf).any():
        raise InfeasibleDesignError(f"{limit_values([con], 0.0, None)[con.name]} cannot be met by any compliance "
                                    "(a sample whose value does not depend on the compliance exceeds it)", [con.name])


def _tighten(lo, hi, lo_by, hi_by, seg_lo, seg_hi, k):
    """Narrow the box ``[lo, hi]`` to one limit's per-segment interval, recording limit ``k`` where it sets an end."""
    up = seg_lo > lo
    lo[up], lo_by[up] = seg_lo[up], k
    dn = seg_hi < hi
    hi[dn], hi_by[dn] = seg_hi[dn], k


def elongation_couplings(grouping, con) -> Elongation:
    """The two elongation couplings of one task at scale 1 (its segmentation's rows, kept with it).

    Parameters
    ----------
    grouping : Segmentation
        The task's segment structure.
    con : ElongationLimit
        The limit.
    """
    g = grouping.cache.get("elongation")
    if g is None:
        rows = grouping.elongation_rows
        g = np.maximum(rows[1], 0.0), np.maximum(-rows[0], 0.0)  # the largest torque, and the smallest
        for v in g:
            v.flags.writeable = False
        grouping.cache["elongation"] = g
    return Elongation(*g, con.bound, con.name)


def _elongation(problem, con) -> Elongation:
    if len(problem.scenarios) == 1 and problem.scenarios[0].scale == 1.0:
        return elongation_couplings(problem.scenarios[0].segmentation, con)
    rows = np.concatenate([sc.elongation_rows for sc in problem.scenarios])
    return Elongation(np.max(np.maximum(rows, 0.0), axis=0), np.max(np.maximum(-rows, 0.0), axis=0), con.bound,
                      con.name)


def _rms_bounds(problem, con):
    m = problem.m
    out = []
    for sc in problem.scenarios:
        v = _rms_part(con, sc)
        out.append(RmsBound(np.bincount(sc.segment, v.slope * v.slope, m), np.bincount(sc.segment, 2 * v.slope * v.offset, m),
                            float(v.offset @ v.offset), v.offset.size * con.bound**2, con.name))
    return out


def limit_values(constraints, lower, upper) -> dict:
    """``name -> "name=value"`` of every limit and compliance bound, for the message of an infeasible design.

    Parameters
    ----------
    constraints : list of Constraint
        The limits (each shown with the bound it reports, in the unit its name carries).
    lower, upper : float or None
        The compliance bounds [rad/(N·m)].
    """
    out = {_LOWER: f"{_LOWER}={float(lower):g}"}
    if upper is not None:
        out[_UPPER] = f"{_UPPER}={float(upper):g}"
    for con in constraints:
        bound = float(getattr(con, "reported_bound", con.bound))
        base, paren, rest = con.name.partition(" (")
        out[con.name] = f"{base}={bound:g}{paren}{rest}"  # "max_velocity_rad_per_s=3.2 (peak)"
    return out


def solve(problem, obj, cons, lower, upper):
    """Exact optimal compliances of a nonlinear spring (the problem must satisfy :func:`applies`).

    Parameters
    ----------
    problem : DesignProblem
        Tasks, tolerance scenarios, segments.
    obj : WeightedObjective
        An energy-only objective.
    cons : list of Constraint
        Per-sample limits, an elongation limit and RMS velocity limits.
    lower : float
        Lower compliance bound [rad/(N·m)], ``>= 0``.
    upper : float or None
        Upper compliance bound [rad/(N·m)].

    Returns
    -------
    alpha : ndarray, shape (m,)
        Compliance of each segment [rad/(N·m)].
    solver : str
        ``"separable"``.

    Raises
    ------
    InfeasibleDesignError
        No compliances meet the constraints; ``conflicts`` names those in conflict.
    """
    fast = _energy_terms_one_pass(problem, obj)
    a2, a1, z, w, seg, a0, K = fast if fast is not None else (*_energy_terms(problem, obj), None)
    lo, hi, lo_names, hi_names = _box(problem, cons, lower, upper)
    elong = next((_elongation(problem, c) for c in cons if isinstance(c, ElongationLimit)), None)
    rms = [q for c in cons if _rms(c) for q in _rms_bounds(problem, c)]
    alpha = solve_arrays(a2, a1, z, w, seg, lo, hi, elong, rms, lo_names=lo_names, hi_names=hi_names,
                         z_sorted=_kinks_sorted(problem), kinks=K, limits=limit_values(cons, lower, upper))
    # the objective at the optimum from the same sums (eq. 9 = Σ_s f_s(α_s) + the constant)
    problem.objective_at_optimum = (float(a2 @ (alpha * alpha) + a1 @ alpha) + a0
                                    + float(w @ np.abs(alpha[seg] - z)))
    return alpha, "separable"
