r"""A linear spring in one pass: the common design (one task, peak limits, eq. 9) without the general problem.

For a linear spring every quantity the design needs is linear in the five load
channels :math:`X = (\dot q_l, \ddot q_l, \tau_l, \dot\tau_l, \ddot\tau_l)` (the last
five rows of the trajectory's storage, :data:`seadesign.affine.CHANNELS`):

* motor velocity (eq. 7), friction-free torque (eq. 1) and voltage (eq. 5) are
  ``offset + slope·α`` with ``offset = o @ X`` and ``slope = s @ X`` for coefficient
  rows ``o, s`` that :func:`seadesign.affine.affine_rows` gets by evaluating the
  kernels on the channels' unit basis (cached per actuator);
* the smooth part of eq. 9, :math:`a_2\alpha^2 + a_1\alpha + a_0`, is a set of inner
  products of such rows, hence quadratic forms of the trajectory's ``5 × 5`` Gram
  matrix :math:`XX^T` (:func:`seadesign.energy.eq9_quadratic_sums` with that inner
  product), computed once per trajectory;
* the Coulomb term :math:`c\sum_i|\dot q_{l,i} - \dot\tau_{l,i}\alpha|` has its kinks
  :math:`z_i = \dot q_{l,i}/\dot\tau_{l,i}` and weights :math:`\propto|\dot\tau_{l,i}|`
  from the trajectory alone: they are sorted and accumulated once per trajectory,
  and the exact minimiser is one pass of :func:`~seadesign.design.exact.argmin_sorted`.

Each peak limit is then one row of a ``(k, n)`` matrix and all their compliance
intervals, and their values at the optimum, come from a handful of array
operations. :func:`~seadesign.design.design_spring` takes this path when it
applies (one task without a tolerance, a linear spring, an eq. 9 objective, peak
velocity, torque, voltage and elongation limits, a constant Coulomb level);
otherwise :func:`solve` returns None and the general problem
(:class:`~seadesign.design.problem.DesignProblem`) is built. Both paths give the
same design; a property test holds them together.
"""

from __future__ import annotations

import math

import numpy as np

from .._cache import cached_on
from ..energy import _coulomb_weights, eq9_quadratic_sums
from ..model import affine_rows
from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit, sample_intervals
from .exact import _argmin_sorted, intersect

__all__ = ["solve", "trajectory_sums", "peak_kinds", "is_flat"]

_PEAK = {VelocityLimit: "velocity", TorqueLimit: "torque", VoltageLimit: "voltage"}
_QD, _TAU, _TD = 0, 2, 3  # rows of the load channels: velocity, torque, torque rate


class _Sums:
    """What a linear design needs of one trajectory, whatever the actuator (computed once per trajectory)."""

    __slots__ = ("X", "gram", "gram_flat", "dt", "zs", "z_order", "abs_td", "cum_abs_td", "cum_abs_tdz",
                 "total_abs_td", "total_abs_tdz", "still_abs_qd", "tau_peak", "moving", "n")

    def __init__(self, traj):
        X = traj._block[2:]
        self.X, self.n = X, X.shape[1]
        self.gram = X @ X.T
        self.gram_flat = self.gram.ravel()
        self.dt = traj.dt_s
        qd, td = X[_QD], X[_TD]
        moving = td != 0
        self.moving = bool(moving.any())
        with np.errstate(divide="ignore", invalid="ignore"):
            z = qd[moving] / td[moving]  # compliance at which the motor rests at each sample (eq. 7)
        order = z.argsort()  # ties (equal kinks) in any order: only the order of their sums changes
        self.zs = z[order]
        self.z_order = np.flatnonzero(moving)[order]  # sample indices in increasing z
        self.abs_td = abs_td = np.abs(td[moving])[order]
        self.cum_abs_td = np.concatenate(([0.0], np.cumsum(abs_td)))
        # |τ̇_l| z = sign(τ̇_l) q̇_l, accumulated in the same order
        self.cum_abs_tdz = np.concatenate(([0.0], np.cumsum((np.sign(td[moving]) * qd[moving])[order])))
        self.total_abs_td, self.total_abs_tdz = float(self.cum_abs_td[-1]), float(self.cum_abs_tdz[-1])
        self.still_abs_qd = float(np.abs(qd[~moving]).sum())
        tau = X[_TAU]
        self.tau_peak = max(-float(tau.min()), float(tau.max()))


_KINDS = ("velocity", "torque", "voltage")


class _ActuatorTerms:
    """What a linear design needs of one actuator: the rows of eqs. 7, 1, 5 and of eq. 9's sums."""

    __slots__ = ("offsets", "slopes", "quad", "abs_weight", "heat_w", "_stacked")

    def __init__(self, actuator):
        rows = affine_rows(actuator)
        self.offsets = np.array([getattr(rows, k).offset for k in _KINDS])
        self.slopes = np.array([getattr(rows, k).slope for k in _KINDS])
        km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
        r = actuator.gear_ratio
        unit = np.eye(5)
        # eq. 9's smooth sums are bilinear in the channel rows: a2, a1, a0 = quad @ vec(G) for any Gram matrix G
        # (the load-power term, Σ τ q̇ / η, is one entry of G and is added by the caller)
        self.quad = np.array([
            eq9_quadratic_sums(lambda u, v, k=k: _outer(u, v)[k], rows.torque.slope, rows.torque.offset,
                               unit[_QD], unit[_TD], 0.0, 1.0, km2, actuator.viscous_nm_s_per_rad * r * r)
            for k in range(25)]).T
        self.abs_weight, self.heat_w = _coulomb_weights(actuator.coulomb_nm, actuator, km2)
        self._stacked = {}

    def stacked(self, kinds: tuple) -> np.ndarray:
        """The offset rows of ``kinds``, then their slope rows: ``(2k, 5)``."""
        out = self._stacked.get(kinds)
        if out is None:
            idx = [_KINDS.index(kind) for kind in kinds]
            out = self._stacked[kinds] = np.concatenate((self.offsets[idx], self.slopes[idx]))
        return out


def _outer(u, v):
    return np.outer(u, v).ravel()


def _actuator_terms(actuator) -> _ActuatorTerms:
    """The per-actuator terms, cached on the (frozen) record."""
    return cached_on(actuator, "_linear_terms", lambda: _ActuatorTerms(actuator))




def trajectory_sums(traj) -> _Sums:
    """The per-trajectory sums of the one-pass design, cached on the (immutable) trajectory.

    Parameters
    ----------
    traj : LoadTrajectory
        A validated trajectory.
    """
    return cached_on(traj, "_linear_sums", lambda: _Sums(traj))


def _feasible(constraints, kinds, O, P, tau_peak, lower, upper):
    """The compliance interval that meets every limit (peak rows ``O + P α``, elongation), or the error."""
    if O is not None and O.shape[0]:
        bc = np.array([con.bound for con, kind in zip(constraints, kinds) if kind is not None])[:, None]
        lo_i, hi_i = sample_intervals(P, O, bc)
        lo_k, hi_k = lo_i.max(axis=1), hi_i.min(axis=1)
    intervals = []
    j = 0
    for con, kind in zip(constraints, kinds):
        if kind is None:  # elongation |α τ_l| <= bound: only the largest |τ_l| binds
            half = con.bound / tau_peak if tau_peak > 0 else math.inf
            intervals.append((con, -half, half))
            continue
        intervals.append((con, float(lo_k[j]), float(hi_k[j])))
        j += 1
    return intersect(intervals, lower, upper)


def _values(x, constraints, kinds, peaks, tau_peak):
    """``name -> (value, bound)`` of every limit at compliance ``x`` (``peaks``: the peak limits' values, in order)."""
    table = {}
    it = iter(peaks)
    for con, kind in zip(constraints, kinds):
        table[con.name] = (abs(x) * tau_peak if kind is None else next(it), con.bound)
    return table


def peak_kinds(constraints):
    """The kind of each limit (``"velocity"``, ``"torque"``, ``"voltage"``; None for the elongation limit), or
    None when a limit is none of these (or a velocity bound is not on the peak) and the one-pass paths decline.

    Parameters
    ----------
    constraints : list of Constraint
        The limits of the design.
    """
    kinds = []
    for con in constraints:
        kind = _PEAK.get(type(con))
        if kind is None and type(con) is not ElongationLimit:
            return None
        if kind == "velocity" and con.p != math.inf:
            return None
        kinds.append(kind)
    return kinds


def solve(traj, actuator, objective, constraints, lower, upper):
    """Design a linear spring for one task in one pass, or None when this path does not apply.

    Parameters
    ----------
    traj : LoadTrajectory
        The task.
    actuator : ActuatorParams
        Motor and transmission.
    objective : WeightedObjective
        The objective (this path takes eq. 9 energies only).
    constraints : list of Constraint
        The limits (this path takes peak velocity, torque, voltage and elongation).
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].

    Returns
    -------
    tuple or None
        ``(compliance, constraint table, objective value, flat)``: the exact optimum
        [rad/(N·m)], ``name -> (value, bound)`` at it, eq. 9 there [J], and whether the
        objective is flat in the compliance.
    """
    if actuator.gear_load_coulomb_fraction:
        return None
    weights = objective.energy_weights
    if weights is None:
        return None
    heat_w, coulomb_w = weights
    kinds = peak_kinds(constraints)
    if kinds is None:
        return None
    peak = [(con, kind) for con, kind in zip(constraints, kinds) if kind is not None]

    S = trajectory_sums(traj)
    A = _actuator_terms(actuator)
    dt, G = S.dt, S.gram
    quad = A.quad @ S.gram_flat  # eq. 9's a2, a1, a0 per unit weight, without the load power and Δt
    f = heat_w * dt
    a2, a1 = f * float(quad[0]), f * float(quad[1])
    a0 = f * (float(quad[2]) - float(G[_TAU, _QD]) / actuator.gear_efficiency)
    c = coulomb_w * dt * A.abs_weight  # weight of Σ|q̇_l - τ̇_l α| (and of |τ̇_l| at each kink)
    if c > 0:
        a0 += coulomb_w * dt * A.heat_w * S.n + c * S.still_abs_qd

    # every peak limit is a row of offsets and one of slopes over the channels: at a compliance x, the
    # limits' values are one product (O + x·P) @ X; the rows over the samples only if an interval is needed
    k = len(peak)
    if k:
        rows = A.stacked(tuple(kind for _, kind in peak))  # (2k, 5): offsets, then slopes
        r_off, r_slope = rows[:k], rows[k:]
    # the minimiser on the compliance bounds alone; if it meets every limit it is the optimum
    x, i = _argmin_sorted(a2, a1, S.zs, S.cum_abs_td, lower, math.inf if upper is None else upper, c)
    table = _values(x, constraints, kinds, np.abs((r_off + x * r_slope) @ S.X).max(axis=1).tolist() if k else (),
                    S.tau_peak)
    if not all(v <= b for v, b in table.values()):
        OP = rows @ S.X if k else None
        O, P = (OP[:k], OP[k:]) if k else (None, None)
        lo, hi = _feasible(constraints, kinds, O, P, S.tau_peak, lower, upper)
        x, i = _argmin_sorted(a2, a1, S.zs, S.cum_abs_td, lo, hi, c)
        table = _values(x, constraints, kinds, np.abs(O + P * x).max(axis=1).tolist() if k else (), S.tau_peak)
    value = a2 * x * x + a1 * x + a0
    if c > 0:  # Σ_i |q̇_l,i - τ̇_l,i x| = Σ |τ̇_l,i||x - z_i| (moving samples) + Σ |q̇_l,i| (still ones)
        if i is None:  # the minimiser was clipped to a bound: count the kinks below it
            i = int(np.searchsorted(S.zs, x))
        cum, cumz = S.cum_abs_td, S.cum_abs_tdz
        value += c * (x * (2.0 * float(cum[i]) - S.total_abs_td) - (2.0 * float(cumz[i]) - S.total_abs_tdz))
    return x, table, float(value), is_flat(S, A)


def is_flat(S, A) -> bool:
    """No torque rate and no γ1 (eq. 1's slope): no compliance changes anything.

    Parameters
    ----------
    S : _Sums
        The trajectory's cached sums (:func:`trajectory_sums`).
    A : _ActuatorTerms
        The actuator's cached rows.
    """
    return not S.moving and not np.any(A.slopes[1] @ S.X)
