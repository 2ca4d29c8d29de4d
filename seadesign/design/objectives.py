r"""Objectives of the spring design, one small type each.

Every objective knows

* ``value(sc, a)`` — its value for one :class:`~seadesign.design.problem.Scenario`
  at per-sample compliances ``a`` (a trailing axis of designs broadcasts);
* ``terms(sc)`` — for a sum over samples that is piecewise quadratic in one
  compliance, the coefficients :math:`(a_2, a_1, a_0, z, w)` of
  :math:`a_2\alpha^2 + a_1\alpha + a_0 + \sum_k w_k|\alpha - z_k|` per sample
  (``None`` otherwise) — what the exact solvers use;
* ``cvxpy(sc, a)`` — its CVXPY expression.

:class:`Energy` is eq. 9 (``coulomb=False``: :math:`\mu_t = 0`, the earlier
frictionless formulation); :class:`VelocityNorm` is a normalised p-norm of
eq. 7 (RMS for p = 2, peak for p = ∞).
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._checks import as_float, as_nonnegative
from ..energy import eq9_per_sample, eq9_quadratic_sums

__all__ = ["Objective", "Energy", "VelocityNorm", "WeightedObjective", "parse_objective", "OBJECTIVES", "SampleTerms"]

_EMPTY = np.zeros(0)

#: Objective names understood by :func:`~seadesign.design.design_spring`.
OBJECTIVES = ("energy", "energy_frictionless", "rms_velocity", "peak_velocity")


@dataclass(frozen=True)
class SampleTerms:
    r"""Per-sample pieces of :math:`\sum_i [q_{2,i}\alpha_i^2 + q_{1,i}\alpha_i + q_{0,i} + w_i|\alpha_i - z_i|]`.

    ``kink`` marks the samples with a kink (:math:`w_i > 0`); the others' absolute
    values are constants already in ``q0``.
    """

    q2: np.ndarray
    q1: np.ndarray
    q0: np.ndarray
    z: np.ndarray
    w: np.ndarray
    kink: np.ndarray

    def scaled(self, factor: float) -> "SampleTerms":
        """All coefficients times ``factor`` (the kinks ``z`` unchanged).

        Parameters
        ----------
        factor : float
            Multiplier of ``q2``, ``q1``, ``q0`` and ``w`` [-] (e.g. a scenario weight).
        """
        return SampleTerms(factor * self.q2, factor * self.q1, factor * self.q0, self.z, factor * self.w, self.kink)


class Objective(abc.ABC):
    """Base of the objective types: each defines :meth:`value` and :meth:`cvxpy`."""

    label = ""
    separable = True  # a sum over samples (splits by segment)

    @abc.abstractmethod
    def value(self, sc, a):
        """The objective's value for one scenario (J for energy, rad/s for velocity norms).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : float or ndarray
            Compliance at each sample [rad/(N·m)]: a scalar (linear spring), ``(n,)``, or with a
            trailing axis of designs that broadcasts.
        """

    def terms(self, sc):
        """Piecewise-quadratic sample terms (:class:`SampleTerms`), or None.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        """
        return None

    @abc.abstractmethod
    def cvxpy(self, sc, a):
        """The objective as a CVXPY expression for one scenario.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : cvxpy.Expression
            The design variable: the scalar compliance of a linear spring, or the ``(m,)`` segment
            compliances [rad/(N·m)].
        """


@dataclass(frozen=True)
class Energy(Objective):
    r"""Motor energy per task, eq. 9 [J] (``coulomb=False``: eq. 9 with :math:`\mu_t = 0`).

    With :math:`x_i = \dot q_{l,i} - \dot\tau_{l,i}\alpha_i` each sample contributes
    :math:`\Delta t[(\gamma_{1i}\alpha_i + \gamma_{2i})^2/k_m^2 + \mu_t^2/k_m^2 - \tau_{l,i}\dot q_{l,i}
    + c_{abs}|x_i| + b_m r^2 x_i^2]`, a convex piecewise quadratic of :math:`\alpha_i`
    with its kink at :math:`z_i = \dot q_{l,i}/\dot\tau_{l,i}` (motor at rest).
    """

    coulomb: bool = True

    @property
    def label(self):
        return "energy" if self.coulomb else "energy_frictionless"

    def value(self, sc, a):
        """Eq. 9 for one scenario [J] (one value per design along a trailing axis of ``a``).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : float or ndarray
            Compliance at each sample [rad/(N·m)]: a scalar (linear spring), ``(n,)``, or with a
            trailing axis of designs that broadcasts.
        """
        # a solver's compliances may sit a few ulps below zero (interior-point round-off); eq. 9 there is eq. 9 at 0
        per = eq9_per_sample(sc.coef, np.maximum(a, 0.0), coulomb=self.coulomb)
        return sc.coef.dt_s * per.sum(axis=0)

    def terms(self, sc):
        """Eq. 9 as per-sample :class:`SampleTerms` (kinks where the motor rests, weights already times Δt).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        """
        c = sc.coef
        dt = c.dt_s
        g1, g2, qd, td = c.gamma1, c.gamma2, c.load_velocity, c.torque_rate
        mu = 1.0 if self.coulomb else 0.0
        q2 = dt * (g1 * g1 / c.km2 + c.viscous_weight * td * td)
        q1 = dt * (2.0 * g1 * g2 / c.km2 - 2.0 * c.viscous_weight * qd * td)
        q0 = dt * (g2 * g2 / c.km2 + mu * c.coulomb_heat_w - c.load_power_w + c.viscous_weight * qd * qd)
        abs_w = c.abs_weight * mu  # a float, or per sample with a load-dependent Coulomb level
        kink = (td != 0) & (np.asarray(abs_w) > 0)
        safe_td = np.where(kink, td, 1.0)
        z = np.where(kink, qd / safe_td, 0.0)
        w = np.where(kink, dt * abs_w * np.abs(td), 0.0)
        if np.any(np.asarray(abs_w) > 0):
            q0 = q0 + np.where(kink, 0.0, dt * abs_w * np.abs(qd))
        return SampleTerms(q2, q1, q0, z, w, kink)

    def linear_sums(self, sc):
        """``(a2, a1, a0, z, w)`` of this scenario's energy for one compliance, from dot products.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        """
        c = sc.coef
        dt, km2, bw = c.dt_s, c.km2, c.viscous_weight
        g1, g2, qd, td = c.gamma1, c.gamma2, c.load_velocity, c.torque_rate
        a2, a1, a0 = (float(v) for v in eq9_quadratic_sums(np.dot, g1, g2, qd, td, float(c.load_power_w.sum()), dt,
                                                          km2, bw))
        abs_w = c.abs_weight if self.coulomb else 0.0
        if np.ndim(abs_w):  # per-sample Coulomb level (load-dependent gear friction)
            a0 += dt * float(np.sum(c.coulomb_heat_w))
            with np.errstate(divide="ignore", invalid="ignore"):
                z = qd / td
            w = dt * abs_w * np.abs(td)
            still = td == 0
            if still.any():
                a0 += dt * float((abs_w[still] * np.abs(qd[still])).sum())
            keep = ~still & (abs_w > 0)
            return a2, a1, a0, z[keep], w[keep]
        if abs_w > 0:
            a0 += dt * c.coulomb_heat_w * td.size
            with np.errstate(divide="ignore", invalid="ignore"):
                z = qd / td
            w = (dt * abs_w) * np.abs(td)
            still = td == 0
            if still.any():  # no kink: |q̇_l| is a constant
                a0 += dt * abs_w * float(np.abs(qd[still]).sum())
                z, w = z[~still], w[~still]
            return a2, a1, a0, z, w
        return a2, a1, a0, _EMPTY, _EMPTY

    def cvxpy(self, sc, a):
        """Eq. 9 as a CVXPY expression: the quadratic part summed per segment plus the Coulomb 1-norm [J].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : cvxpy.Expression
            The design variable: the scalar compliance of a linear spring, or the ``(m,)`` segment
            compliances [rad/(N·m)].
        """
        import cvxpy as cp

        c = sc.coef
        mu = 1.0 if self.coulomb else 0.0
        t = self.terms(sc)
        if sc.segment is None:
            quad = float(t.q2.sum()) * cp.square(a) + float(t.q1.sum()) * a + float(t.q0.sum())
        else:  # eq. 9's quadratic part is a sum of one quadratic per segment
            m = a.shape[0]
            q2 = np.bincount(sc.segment, t.q2, minlength=m)
            q1 = np.bincount(sc.segment, t.q1, minlength=m)
            quad = cp.sum(cp.multiply(q2, cp.square(a))) + q1 @ a + float(t.q0.sum())
        if mu and np.any(np.asarray(c.abs_weight) > 0):
            idx = np.flatnonzero(t.kink)
            if idx.size:
                a_k = a if sc.segment is None else a[sc.segment[idx]]
                wk = np.broadcast_to(c.abs_weight, c.torque_rate.shape)[idx]
                quad = quad + c.dt_s * cp.norm1(cp.multiply(wk, c.load_velocity[idx])
                                                - cp.multiply(wk * c.torque_rate[idx], a_k))
        return quad


@dataclass(frozen=True)
class VelocityNorm(Objective):
    r"""Normalised p-norm of the motor velocity of eq. 7 [rad/s]: :math:`(\frac1n\sum|\dot q_m|^p)^{1/p}`, peak for p = ∞."""

    p: float = 2.0

    @property
    def label(self):
        return {2.0: "rms_velocity", math.inf: "peak_velocity"}.get(self.p, f"velocity_norm_p{self.p:g}")

    @property
    def separable(self):
        return False

    def value(self, sc, a):
        """The normalised ``p``-norm of motor velocity for one scenario [rad/s].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : float or ndarray
            Compliance at each sample [rad/(N·m)]: a scalar (linear spring), ``(n,)``, or with a
            trailing axis of designs that broadcasts.
        """
        v = np.abs(sc.parts.velocity.offset.reshape((-1,) + (1,) * (np.ndim(a) - 1))
                   + sc.parts.velocity.slope.reshape((-1,) + (1,) * (np.ndim(a) - 1)) * a)
        return v.max(axis=0) if self.p == math.inf else np.mean(v**self.p, axis=0) ** (1.0 / self.p)

    def cvxpy(self, sc, a):
        """The normalised ``p``-norm of motor velocity as a CVXPY expression [rad/s].

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : cvxpy.Expression
            The design variable: the scalar compliance of a linear spring, or the ``(m,)`` segment
            compliances [rad/(N·m)].
        """
        import cvxpy as cp

        v = sc.parts.velocity.offset + cp.multiply(sc.parts.velocity.slope, _at_samples(sc, a))
        if self.p == math.inf:
            return cp.norm(v, "inf")
        return cp.norm(v, self.p) / v.shape[0] ** (1.0 / self.p)


def _at_samples(sc, a):
    """A CVXPY variable at each sample: itself for a linear spring, indexed by segment otherwise."""
    return a if sc.segment is None else a[sc.segment]


@dataclass(frozen=True)
class WeightedObjective:
    """A weighted sum of objectives: ``((weight, Objective), ...)``."""

    parts: tuple

    @cached_property
    def labels(self) -> dict:
        """``{label: weight}`` as reported."""
        return {o.label: w for w, o in self.parts}

    @cached_property
    def energy_only(self) -> bool:
        """Whether every weighted part is an eq. 9 energy (piecewise quadratic, separable)."""
        return all(isinstance(o, Energy) for w, o in self.parts if w > 0)

    @cached_property
    def energy_weights(self):
        """``(w, w_c)``: the total weight of the eq. 9 parts and of those with Coulomb friction; None if not energy-only."""
        if not self.energy_only:
            return None
        total = sum(w for w, o in self.parts if w > 0)
        return total, sum(w for w, o in self.parts if w > 0 and o.coulomb)

    @cached_property
    def rms_only(self) -> bool:
        """Whether the objective is the RMS motor velocity alone."""
        return all(isinstance(o, VelocityNorm) and o.p == 2.0 for w, o in self.parts if w > 0)

    def value(self, sc, a):
        """Weighted value for one scenario (broadcast over a trailing axis of ``a``).

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : float or ndarray
            Compliance at each sample [rad/(N·m)]: a scalar (linear spring), ``(n,)``, or with a
            trailing axis of designs that broadcasts.
        """
        return sum(w * o.value(sc, a) for w, o in self.parts if w != 0)

    def cvxpy(self, sc, a):
        """CVXPY expression for one scenario: the weighted sum of its parts' expressions.

        Parameters
        ----------
        sc : Scenario
            One task at one compliance scale, with its coefficients of eq. 9 and affine parts of eq. 7.
        a : cvxpy.Expression
            The design variable: the scalar compliance of a linear spring, or the ``(m,)`` segment
            compliances [rad/(N·m)].
        """
        import cvxpy as cp

        terms = [w * o.cvxpy(sc, a) for w, o in self.parts if w != 0]
        return terms[0] if len(terms) == 1 else cp.sum(terms)


def parse_objective(objective) -> WeightedObjective:
    """An objective name, ``("velocity_norm", p)`` or ``{name: weight}`` as a :class:`WeightedObjective`.

    Parameters
    ----------
    objective : str, tuple or dict
        See :func:`~seadesign.design.design_spring`.
    """
    if isinstance(objective, str):
        known = _BY_NAME.get(objective)
        if known is not None:
            return known
        objective = {objective: 1.0}
    elif isinstance(objective, tuple) and len(objective) == 2 and objective[0] == "velocity_norm":
        objective = {objective: 1.0}
    if not isinstance(objective, dict) or not objective:
        raise TypeError(f"objective must be a name, ('velocity_norm', p) or a dict of them to weights, got {objective!r}")
    parts = []
    for name, weight in objective.items():
        if isinstance(name, tuple):
            if len(name) != 2 or name[0] != "velocity_norm":
                raise ValueError(f"objective {name!r}: a tuple objective must be ('velocity_norm', p)")
            p = name[1]
            p = math.inf if p == math.inf else as_float("objective p", p)
            if p < 1:
                raise ValueError(f"objective ('velocity_norm', p) needs p >= 1, got {p!r}")
            obj = VelocityNorm(p)
        elif name == "energy":
            obj = Energy(True)
        elif name == "energy_frictionless":
            obj = Energy(False)
        elif name == "rms_velocity":
            obj = VelocityNorm(2.0)
        elif name == "peak_velocity":
            obj = VelocityNorm(math.inf)
        else:
            raise ValueError(f"objective must be one of {OBJECTIVES} or ('velocity_norm', p), got {name!r}")
        parts.append((as_nonnegative(f"objective weight of {name!r}", weight), obj))
    if all(w == 0 for w, _ in parts):
        raise ValueError("objective weights must not all be zero")
    return WeightedObjective(tuple(parts))


#: The named objectives, parsed once (records are frozen).
_BY_NAME = {name: parse_objective({name: 1.0}) for name in OBJECTIVES}
