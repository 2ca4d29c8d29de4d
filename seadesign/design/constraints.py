r"""Constraints of the spring design (Sec. II-B.4), one small type each.

Every constraint knows

* ``value(sc, alpha)`` — its value on one scenario at the design vector ``alpha``;
* ``interval(sc)`` — for a linear spring, the compliances that meet it, an interval
  since the constraint is convex in one variable (the exact solver intersects them);
* ``sample_bounds(sc)`` — for a per-sample bound :math:`|y_i| \le b` with :math:`y_i`
  affine in :math:`\alpha_{s(i)}`, the affine parts (the exact nonlinear solver turns
  them into one interval per segment); ``None`` otherwise;
* ``cvxpy(sc, alpha)`` — its CVXPY constraints, normalised by the bound so that the
  solver's tolerance is relative.

Add a constraint by adding a class here and a line to
``seadesign.design.core.CONSTRAINT_KEYWORDS``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np


__all__ = ["Constraint", "VelocityLimit", "TorqueLimit", "VoltageLimit", "ElongationLimit", "PowerBound",
           "StiffnessRatioLimit", "sample_intervals", "interval_affine", "interval_norm"]


def sample_intervals(slope, offset, bound):
    """Per sample, the α-interval where ``|slope·α + offset| <= bound``: ``(lo, hi)`` arrays (broadcast shapes).

    A sample with zero slope does not depend on the compliance: ``(-inf, inf)`` if it meets the
    bound (to 1e-12 relative), the empty ``(inf, -inf)`` otherwise. Every interval computation of
    the design core (one spring, a column per gear ratio, a segment per compliance) reduces these.

    Parameters
    ----------
    slope : ndarray
        Per-sample slope of the bounded quantity in the compliance [unit of bound per rad/(N·m)].
    offset : ndarray
        Per-sample value of the bounded quantity at zero compliance [unit of bound].
    bound : float or ndarray
        Bound on its magnitude (rad/s, N·m, V or rad, as the constraint); broadcasts.
    """
    slope, offset = np.asarray(slope, dtype=float), np.asarray(offset, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (-bound - offset) / slope
        b = (bound - offset) / slope
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    still = slope == 0
    if still.any():
        ok = np.abs(offset) <= bound * (1 + 1e-12)
        lo = np.where(still, np.where(ok, -np.inf, np.inf), lo)
        hi = np.where(still, np.where(ok, np.inf, -np.inf), hi)
    return lo, hi


def interval_affine(slope, offset, bound):
    """α-interval where ``|slope·α + offset| <= bound`` for every sample (α real); empty as ``(inf, -inf)``.

    The intersection of :func:`sample_intervals`: a sample with zero slope gives no bound if
    it meets the bound at every α, an empty interval if it meets it at none.

    Parameters
    ----------
    slope : ndarray
        Per-sample slope of the bounded quantity in the compliance [unit of bound per rad/(N·m)].
    offset : ndarray
        Per-sample value of the bounded quantity at zero compliance [unit of bound].
    bound : float
        Bound on its magnitude (rad/s, N·m, V or rad, as the constraint).
    """
    lo, hi = sample_intervals(slope, offset, bound)
    if not lo.size:
        return -np.inf, np.inf
    return float(np.max(lo)), float(np.min(hi))


def interval_norm(slope, offset, bound, p):
    """α-interval where the normalised p-norm of ``slope·α + offset`` is ``<= bound``.

    Parameters
    ----------
    slope : ndarray
        Per-sample slope of the quantity in the compliance [unit of bound per rad/(N·m)].
    offset : ndarray
        Per-sample value of the quantity at zero compliance [unit of bound].
    bound : float
        Bound on the normalised norm :math:`(\\frac1n\\sum|y_i|^p)^{1/p}` [unit of the quantity].
    p : float
        Norm order, ``>= 1``; ``math.inf`` is the peak (:func:`interval_affine`), 2 the RMS.
    """
    if p == math.inf:
        return interval_affine(slope, offset, bound)
    if p == 2.0:
        a, b, c = np.mean(slope**2), 2 * np.mean(slope * offset), np.mean(offset**2) - bound**2
        if a == 0:
            return (-np.inf, np.inf) if c <= 0 else (np.inf, -np.inf)
        disc = b * b - 4 * a * c
        if disc < 0:
            return np.inf, -np.inf
        s = math.sqrt(disc)
        return (-b - s) / (2 * a), (-b + s) / (2 * a)
    from scipy.optimize import brentq, minimize_scalar

    f = lambda x: np.mean(np.abs(slope * x + offset) ** p) ** (1 / p) - bound  # noqa: E731
    scale = np.max(np.abs(offset)) / max(np.max(np.abs(slope)), 1e-300) + 1.0
    x0 = minimize_scalar(f, bracket=(-scale, scale)).x
    if f(x0) > 0:
        return np.inf, -np.inf
    ends = []
    for direction in (-1.0, 1.0):
        step = scale
        for _ in range(2100):  # guarded doubling: a p-norm of a non-zero affine map grows without bound
            if f(x0 + direction * step) > 0:
                break
            step *= 2.0
        else:
            ends.append(direction * np.inf)
            continue
        edge = x0 + direction * step
        ends.append(brentq(f, min(edge, x0), max(edge, x0), xtol=1e-15))
    return ends[0], ends[1]


class Constraint:
    """Base of the constraint types: ``name`` (as reported) and ``bound``."""

    name = ""
    bound = math.inf

    #: Which of the scenario's affine parts (``velocity``, ``torque``, ``voltage``) a per-sample
    #: limit bounds; None for the other constraints.
    part = None

    def sample_bounds(self, sc):
        """The per-sample affine quantity bounded in magnitude (``sc.parts.<part>``), or None.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        """
        return None if self.part is None else getattr(sc.parts, self.part)

    def value(self, sc, alpha):
        """Largest magnitude of the bounded quantity over the samples at a design [unit of ``bound``].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : ndarray, shape (m,)
            Design vector: the compliance of each of the m segments [rad/(N·m)] (m = 1: linear).
        """
        part = self.sample_bounds(sc)
        return float(np.max(np.abs(part.at(sc.at_samples(alpha)))))

    def interval(self, sc):
        """``(lo, hi)``: the linear-spring compliances [rad/(N·m)] that meet the bound; ``(inf, -inf)`` if none.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        """
        part = self.sample_bounds(sc)
        return interval_affine(part.slope, part.offset, self.bound)

    def segment_box(self, sc, m):
        """Per-segment compliance interval ``(lo, hi)`` (arrays of length m) meeting a per-sample bound.

        Sample *i* sees only its segment's compliance, so ``|y_i| <= b`` is an
        interval on :math:`\\alpha_{s(i)}`; their intersection per segment is exact.
        Empty segments get ``(-inf, inf)``; an infeasible one ``lo > hi``.

        Parameters
        ----------
        sc : Scenario
            The scenario (with a segment index per sample).
        m : int
            Number of segments.
        """
        part = self.sample_bounds(sc)
        lo, hi = np.full(m, -np.inf), np.full(m, np.inf)
        order = np.argsort(sc.segment, kind="stable")
        seg = sc.segment[order]
        cuts = np.flatnonzero(np.diff(seg)) + 1
        for idx in np.split(order, cuts):
            if idx.size:
                lo[sc.segment[idx[0]]], hi[sc.segment[idx[0]]] = interval_affine(part.slope[idx], part.offset[idx],
                                                                                 self.bound)
        return lo, hi

    def cvxpy(self, sc, alpha):
        """CVXPY constraints of this bound on one scenario, normalised by ``bound``.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : cvxpy.Variable, shape (m,)
            The design variable, one compliance per segment [rad/(N·m)].
        """
        import cvxpy as cp

        part = self.sample_bounds(sc)
        if sc.segment is None:
            return [cp.abs(part.offset / self.bound + cp.multiply(part.slope / self.bound, alpha)) <= 1.0]
        # the per-sample bounds of a nonlinear spring collapse exactly to one interval per segment
        lo, hi = self.segment_box(sc, alpha.shape[0])
        empty = np.flatnonzero(lo > hi)
        if empty.size:  # this limit alone leaves a segment no compliance (e.g. a compliance-free sample over it)
            from .errors import InfeasibleDesignError

            raise InfeasibleDesignError(f"{self.name}={self.bound:g} cannot be met by any compliance of segment "
                                        f"{int(empty[0])}", [self.name])
        out = []
        if np.any(np.isfinite(lo)):
            k = np.flatnonzero(np.isfinite(lo))
            out.append(alpha[k] >= lo[k])
        if np.any(np.isfinite(hi)):
            k = np.flatnonzero(np.isfinite(hi))
            out.append(alpha[k] <= hi[k])
        return out

    def tightened(self, factor: float) -> "Constraint":
        """The same constraint with its bound times ``factor`` (for polishing a solver's answer).

        Parameters
        ----------
        factor : float
            Multiplier of ``bound`` [-] (below 1 tightens).
        """
        import dataclasses

        return dataclasses.replace(self, bound=self.bound * factor)


@dataclass(frozen=True)
class VelocityLimit(Constraint):
    r"""A bound on a norm of the motor velocity of eq. 7 [rad/s]: peak (p = ∞), RMS (p = 2) or any p ≥ 1."""

    bound: float
    p: float = math.inf
    part = "velocity"

    @cached_property
    def name(self):
        label = {math.inf: "peak", 2.0: "rms"}.get(self.p, f"p{self.p:g}")
        return f"max_velocity_rad_per_s ({label})"

    def sample_bounds(self, sc):
        """Motor velocity of eq. 7 as offset + slope·α for the peak norm; None for other norms.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        """
        return Constraint.sample_bounds(self, sc) if self.p == math.inf else None

    def value(self, sc, alpha):
        """The ``p``-norm (normalised by the sample count) of motor velocity at a design [rad/s].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : ndarray, shape (m,)
            Design vector: the compliance of each of the m segments [rad/(N·m)] (m = 1: linear).
        """
        v = np.abs(sc.parts.velocity.at(sc.at_samples(alpha)))
        return float(v.max() if self.p == math.inf else np.mean(v**self.p) ** (1.0 / self.p))

    def interval(self, sc):
        """``(lo, hi)``: the linear-spring compliances [rad/(N·m)] that meet the bound (:func:`interval_norm`).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        """
        v = sc.parts.velocity
        return interval_norm(v.slope, v.offset, self.bound, self.p)

    def cvxpy(self, sc, alpha):
        """CVXPY constraint on the normalised ``p``-norm of motor velocity, divided by ``bound``.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : cvxpy.Variable, shape (m,)
            The design variable, one compliance per segment [rad/(N·m)].
        """
        import cvxpy as cp

        if self.p == math.inf:
            return Constraint.cvxpy(self, sc, alpha)
        v = sc.parts.velocity
        a = alpha if sc.segment is None else alpha[sc.segment]
        y = v.offset / self.bound + cp.multiply(v.slope / self.bound, a)
        return [cp.norm(y, self.p) / y.shape[0] ** (1.0 / self.p) <= 1.0]


@dataclass(frozen=True)
class TorqueLimit(Constraint):
    r"""A bound on :math:`|\tau_m|` of eq. 1 with the transmission's Coulomb friction neglected [N·m]."""

    bound: float
    name: str = "max_torque_nm"
    part = "torque"  # friction-neglected eq. 1 as offset + slope·α


@dataclass(frozen=True)
class VoltageLimit(Constraint):
    r"""A bound on :math:`|v_s|` of eq. 5 with friction neglected [V] (the speed–torque line of a DC motor)."""

    bound: float
    name: str = "max_voltage_v"
    part = "voltage"  # friction-neglected eq. 5 as offset + slope·α


@dataclass(frozen=True)
class ElongationLimit(Constraint):
    r"""A bound on :math:`|\delta_s|` [rad].

    With non-negative compliances the elongation :math:`\delta_s(\tau) = \int_0^\tau\alpha`
    is monotone in the torque on each side of zero, so only the smallest and the
    largest load torque bind: two linear constraints in the compliances.
    """

    bound: float
    name: str = "max_elongation_rad"

    def value(self, sc, alpha):
        """Largest spring elongation magnitude, at the smallest or largest load torque [rad].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : ndarray, shape (m,)
            Design vector: the compliance of each of the m segments [rad/(N·m)] (m = 1: linear).
        """
        return float(np.max(np.abs(sc.elongation_rows @ alpha)))

    def interval(self, sc):
        """``(lo, hi)``: the linear-spring compliances [rad/(N·m)] that keep the elongation within ``bound``.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        """
        rows = sc.elongation_rows[:, 0]
        return interval_affine(rows, np.zeros(2), self.bound)

    def cvxpy(self, sc, alpha):
        """Two linear CVXPY constraints (smallest and largest torque), divided by ``bound``.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : cvxpy.Variable, shape (m,)
            The design variable, one compliance per segment [rad/(N·m)].
        """
        import cvxpy as cp

        return [cp.abs((sc.elongation_rows / self.bound) @ alpha) <= 1.0]


@dataclass(frozen=True)
class PowerBound(Constraint):
    r"""A convex upper bound on the peak electrical power [W], friction neglected.

    From :math:`\tau\dot q \le (\beta\tau^2 + \dot q^2/\beta)/2` (AM–GM),
    :math:`i v = \tau^2/k_m^2 + \tau\dot q \le (1/k_m^2 + \beta/2)\tau^2 + \dot q^2/(2\beta)`;
    ``beta`` defaults to the rigid actuator's ratio of RMS motor velocity to RMS torque.
    """

    bound: float
    beta: float | None = None
    name: str = "max_power_w (convex bound)"

    def _parts(self, sc):
        tau, dq = sc.parts.torque, sc.parts.velocity
        beta = self.beta
        if beta is None:
            beta = float(np.sqrt(np.mean(dq.offset**2)) / max(np.sqrt(np.mean(tau.offset**2)), 1e-300)) or 1.0
        return 1.0 / sc.coef.km2 + beta / 2.0, 1.0 / (2.0 * beta), tau, dq

    def value(self, sc, alpha):
        """Peak over the samples of the convex upper bound of electrical power at a design [W].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : ndarray, shape (m,)
            Design vector: the compliance of each of the m segments [rad/(N·m)] (m = 1: linear).
        """
        k1, k2, tau, dq = self._parts(sc)
        a = sc.at_samples(alpha)
        return float(np.max(k1 * tau.at(a) ** 2 + k2 * dq.at(a) ** 2))

    def interval(self, sc):
        """``(lo, hi)``: the linear-spring compliances [rad/(N·m)] whose power bound stays within ``bound``.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        """
        k1, k2, tau, dq = self._parts(sc)
        A = k1 * tau.slope**2 + k2 * dq.slope**2
        B = 2 * (k1 * tau.slope * tau.offset + k2 * dq.slope * dq.offset)
        C = k1 * tau.offset**2 + k2 * dq.offset**2 - self.bound
        flat = A <= 0
        if np.any(flat & (C > 0)):
            return np.inf, -np.inf
        q = ~flat
        if not np.any(q):
            return -np.inf, np.inf
        disc = B[q] ** 2 - 4 * A[q] * C[q]
        if np.any(disc < 0):
            return np.inf, -np.inf
        root = np.sqrt(disc)
        return float(np.max((-B[q] - root) / (2 * A[q]))), float(np.min((-B[q] + root) / (2 * A[q])))

    def cvxpy(self, sc, alpha):
        """CVXPY constraint: the convex power bound at every sample, divided by ``bound``.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its affine parts of eqs. 7, 1 and 5.
        alpha : cvxpy.Variable, shape (m,)
            The design variable, one compliance per segment [rad/(N·m)].
        """
        import cvxpy as cp

        k1, k2, tau, dq = self._parts(sc)
        a = alpha if sc.segment is None else alpha[sc.segment]
        t = tau.offset + cp.multiply(tau.slope, a)
        v = dq.offset + cp.multiply(dq.slope, a)
        return [(k1 / self.bound) * cp.square(t) + (k2 / self.bound) * cp.square(v) <= 1.0]


@dataclass(frozen=True)
class StiffnessRatioLimit(Constraint):
    r"""A bound on the stiffness change between neighbouring segments of a nonlinear spring [-].

    :math:`\alpha_{k+1} \le \rho\,\alpha_k` and :math:`\alpha_k \le \rho\,\alpha_{k+1}` for every
    pair of neighbouring segments (:math:`\rho \ge 1`): linear in the compliances, hence convex; a
    spring whose stiffness jumps by more than :math:`\rho` from one segment to the next cannot be
    made. Its value is the largest neighbour ratio :math:`\max_k \max(\alpha_{k+1}/\alpha_k,
    \alpha_k/\alpha_{k+1})` (1 for a linear spring; inf where one of two neighbours is rigid and the
    other is not). Only the CVXPY program states it (the decomposition solvers do not split it).
    """

    bound: float
    name: str = "max_stiffness_ratio"

    def __post_init__(self):
        from .._checks import as_float

        rho = as_float("max_stiffness_ratio", self.bound)
        if not rho >= 1.0:
            raise ValueError(f"max_stiffness_ratio must be at least 1 (neighbouring stiffnesses within that factor), "
                             f"got {self.bound!r}")
        object.__setattr__(self, "bound", rho)

    #: Compliances enter the CVXPY constraints in mrad/(N·m), so that its tolerance is relative.
    _SCALE = 1e3

    def value(self, sc, alpha):
        """Largest ratio of neighbouring segments' compliances (the same as their stiffnesses') [-].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale (the ratio does not depend on it).
        alpha : ndarray, shape (m,)
            Design vector: the compliance of each of the m segments [rad/(N·m)] (m = 1: linear).
        """
        a = np.asarray(alpha, dtype=float).ravel()
        if a.size < 2:
            return 1.0
        lo, hi = np.minimum(a[:-1], a[1:]), np.maximum(a[:-1], a[1:])
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(hi == 0, 1.0, hi / lo)
        return float(np.max(r))

    def interval(self, sc):
        """``(-inf, inf)``: a linear spring has no neighbours (every compliance meets the bound).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale.
        """
        return -np.inf, np.inf

    def cvxpy(self, sc, alpha):
        """The two linear constraints per neighbouring pair (none for a linear spring).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale (the constraints do not depend on it).
        alpha : cvxpy.Variable, shape (m,)
            The design variable, one compliance per segment [rad/(N·m)].
        """
        if alpha.shape[0] < 2:
            return []
        a = self._SCALE * alpha
        return [a[1:] <= self.bound * a[:-1], a[:-1] <= self.bound * a[1:]]

    def tightened(self, factor: float) -> "Constraint":
        """The same constraint with ``bound - 1`` times ``factor`` (a ratio stays at least 1).

        Parameters
        ----------
        factor : float
            Multiplier of ``bound - 1`` [-] (below 1 tightens).
        """
        return StiffnessRatioLimit(1.0 + (self.bound - 1.0) * factor, self.name)
