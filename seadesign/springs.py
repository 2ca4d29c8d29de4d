"""Series springs: linear, and piecewise-linear nonlinear springs (eq. 3, eq. 10).

A spring maps torque to elongation, :math:`\\delta_s = f^{-1}(\\tau_s)`. Both
classes describe it by their *compliance* :math:`\\alpha = d\\delta_s/d\\tau_s`
[rad/(N·m)], the design variable of the convex program.

A :class:`PiecewiseLinearSpring` has torque breakpoints
:math:`b_0 < b_1 < \\dots < b_m` and one compliance per segment; its elongation
is zero at zero torque and piecewise linear in torque, so that elongation is a
*linear* function of the compliances (:meth:`PiecewiseLinearSpring.elongation_matrix`),
which keeps the design program convex. Torques outside ``[b_0, b_m]`` extend
the first or last segment.
"""

from __future__ import annotations

import math

from dataclasses import dataclass

import numpy as np

from ._checks import MAX_MAGNITUDE, as_array, as_bounded, as_nonnegative

__all__ = ["LinearSpring", "PiecewiseLinearSpring", "segment_matrix", "elongation_matrix", "as_spring"]


def _elongation_array(elongation_rad):
    return np.asarray(as_array("elongation_rad", np.atleast_1d(elongation_rad), min_length=1, max_abs=MAX_MAGNITUDE),
                      dtype=float)


def _torque_array(torque_nm):
    return np.asarray(as_array("torque_nm", np.atleast_1d(torque_nm), min_length=1, max_abs=MAX_MAGNITUDE), dtype=float)


def _breakpoints(breakpoints_nm) -> np.ndarray:
    b = as_array("breakpoints_nm", breakpoints_nm, min_length=2)
    if np.any(np.diff(b) <= 0):
        raise ValueError(f"breakpoints_nm must be strictly increasing, got {b.tolist()}")
    return b


def segment_matrix(torque_nm, breakpoints_nm) -> np.ndarray:
    """Indicator matrix ``S[i, j] = 1`` if ``torque_nm[i]`` lies in segment ``j``.

    Segment ``j`` is ``[b_j, b_{j+1})``; the last one is closed; torques below
    ``b_0`` belong to the first segment and above ``b_m`` to the last.

    Parameters
    ----------
    torque_nm : array_like
        Torques [N·m].
    breakpoints_nm : array_like
        Increasing segment breakpoints [N·m].
    """
    tau, b = _torque_array(torque_nm), _breakpoints(breakpoints_nm)
    S = np.zeros((tau.size, b.size - 1))
    S[np.arange(tau.size), _segment_index(tau, b)] = 1.0
    return S


def _references(b: np.ndarray, a: np.ndarray):
    """Per segment, a reference torque [N·m] and the elongation there [rad] (see ``elongation_rad``)."""
    c = b[1:-1]  # the inner breakpoints: segment k is [c_{k-1}, c_k), the outer ones extend
    z0 = int(np.searchsorted(c, 0.0, side="right"))  # the segment that holds zero torque
    ref = np.zeros(a.size)
    ref[z0 + 1:] = c[z0:]  # above zero: each segment's lower breakpoint
    ref[:z0] = c[:z0]  # below zero: its upper breakpoint
    # from zero outwards, segment by segment: the elongation at each of those breakpoints
    widths = np.diff(np.concatenate(([0.0], ref[z0 + 1:])))
    up = np.add.accumulate(a[z0:-1] * widths) if widths.size else widths
    widths = np.diff(np.concatenate((ref[:z0], [0.0])))
    down = -np.add.accumulate((a[1:z0 + 1] * widths)[::-1])[::-1] if widths.size else widths
    return ref, np.concatenate((down, [0.0], up))


def _segment_index(tau: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Segment ``0 … m-1`` of each validated torque (the outer segments extend to ±inf)."""
    return np.searchsorted(b[1:-1], tau, side="right")


def elongation_matrix(torque_nm, breakpoints_nm) -> np.ndarray:
    """Matrix ``A`` with ``elongation = A @ compliances`` (zero at zero torque).

    ``A[i, j]`` is the signed length of the part of ``[0, τ_i]`` that lies in
    segment ``j`` [N·m]; the outer segments extend to ±∞.

    Parameters
    ----------
    torque_nm : array_like
        Torques [N·m].
    breakpoints_nm : array_like
        Increasing segment breakpoints [N·m].
    """
    return _elongation_matrix(_torque_array(torque_nm), _breakpoints(breakpoints_nm))


def _elongation_matrix(tau: np.ndarray, b: np.ndarray) -> np.ndarray:
    """:func:`elongation_matrix` of validated torques and breakpoints."""
    lo, hi = b[:-1].copy(), b[1:].copy()
    lo[0], hi[-1] = -np.inf, np.inf
    t = tau[:, None]
    pos = np.maximum(np.minimum(t, hi) - np.maximum(0.0, lo), 0.0)
    neg = np.maximum(np.minimum(0.0, hi) - np.maximum(t, lo), 0.0)
    return np.where(t >= 0, pos, -neg)


@dataclass(frozen=True)
class LinearSpring:
    """A linear spring, :math:`\\tau_s = k_s \\delta_s`, :math:`\\alpha_s = 1/k_s`.

    Parameters
    ----------
    compliance_rad_per_nm : float
        Compliance :math:`\\alpha_s` [rad/(N·m)]; 0 is a rigid connection.
    """

    compliance_rad_per_nm: float

    @classmethod
    def _trusted(cls, compliance_rad_per_nm: float) -> "LinearSpring":
        """From a solver's compliance (a finite float >= 0, checked here without the general conversions)."""
        if type(compliance_rad_per_nm) is not float or not 0.0 <= compliance_rad_per_nm < math.inf:
            return cls(compliance_rad_per_nm)
        obj = object.__new__(cls)
        object.__setattr__(obj, "compliance_rad_per_nm", compliance_rad_per_nm)
        return obj

    def __post_init__(self):
        object.__setattr__(
            self, "compliance_rad_per_nm", as_nonnegative("compliance_rad_per_nm", self.compliance_rad_per_nm)
        )
        if self.compliance_rad_per_nm > MAX_MAGNITUDE:
            raise ValueError(f"compliance_rad_per_nm must be at most {MAX_MAGNITUDE:g}, got {self.compliance_rad_per_nm!r}")

    n_segments = 1

    @property
    def stiffness_nm_per_rad(self) -> float:
        """Stiffness :math:`k_s = 1/\\alpha_s` [N·m/rad] (inf if rigid)."""
        return np.inf if self.compliance_rad_per_nm == 0 else 1.0 / self.compliance_rad_per_nm

    def compliance_at(self, torque_nm) -> np.ndarray:
        """Compliance at each torque [rad/(N·m)] (constant).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        tau = _torque_array(torque_nm)
        return np.full(tau.shape, self.compliance_rad_per_nm)

    def elongation_rad(self, torque_nm) -> np.ndarray:
        """Elongation :math:`\\delta_s = \\alpha_s\\tau_s` [rad].

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return self.compliance_rad_per_nm * _torque_array(torque_nm)

    def torque_nm(self, elongation_rad) -> np.ndarray:
        """Torque for an elongation, :math:`\\tau_s = \\delta_s/\\alpha_s` [N·m].

        Parameters
        ----------
        elongation_rad : float or array_like
            Spring elongation [rad], scalar or 1-D.
        """
        d = _elongation_array(elongation_rad)
        if self.compliance_rad_per_nm == 0:
            raise ValueError("compliance_rad_per_nm is 0: a rigid spring has no torque-elongation inverse")
        return d / self.compliance_rad_per_nm

    def energy_j(self, torque_nm) -> np.ndarray:
        """Stored elastic energy :math:`\\alpha\\tau^2/2` [J].

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        tau = _torque_array(torque_nm)
        return 0.5 * self.compliance_rad_per_nm * tau**2


@dataclass(frozen=True, eq=False)
class PiecewiseLinearSpring:
    """A nonlinear spring made of ``m`` linear torque segments (eq. 10).

    Parameters
    ----------
    breakpoints_nm : array_like, shape (m + 1,)
        Strictly increasing torque breakpoints :math:`b_0 … b_m` [N·m].
    compliances_rad_per_nm : array_like, shape (m,)
        Compliance :math:`\\alpha_j \\ge 0` of each segment [rad/(N·m)].

    Notes
    -----
    :math:`\\delta_s(\\tau) = \\int_0^\\tau \\alpha(s)\\,ds`, so the spring is
    conservative and :math:`\\delta_s(0) = 0`. With every
    :math:`\\alpha_j > 0` it is invertible, as Sec. II-A.1 requires.

    **Grid dependence.** The compliance jumps at every breakpoint, so the motor velocity
    :math:`r(\\dot q_l - \\alpha(\\tau_l)\\dot\\tau_l)` jumps wherever the torque crosses one and
    the :math:`-r\\alpha'(\\tau_l)\\dot\\tau_l^2` term of the motor acceleration is a train of
    impulses. The package neglects that term for this spring, as the paper does; kept (the
    acceleration as the time difference of the motor velocity, as the authors' toolbox computes
    it), eq. 8 grows as the samples refine. Measured (``tests/test_continuous_grid.py``; Table I,
    70 kg, 20-harmonic fit of the walking cycle, a 20-segment design): walking ankle at r = 50,
    44.85 / 46.21 / 49.31 J on 300 / 1 000 / 3 000 samples; walking knee at r = 18.8,
    11.94 / 13.64 / 17.44 J. A :class:`~seadesign.springs_continuous.ContinuousSpring` of 20 knots
    on the same loads: 44.45 / 44.51 / 44.54 J and 11.25 / 11.29 / 11.30 J.
    """

    breakpoints_nm: np.ndarray
    compliances_rad_per_nm: np.ndarray

    def __post_init__(self):
        b = as_array("breakpoints_nm", self.breakpoints_nm, min_length=2, max_abs=MAX_MAGNITUDE)
        a = as_array("compliances_rad_per_nm", self.compliances_rad_per_nm, min_length=1, max_abs=MAX_MAGNITUDE)
        if np.any(np.diff(b) <= 0):
            raise ValueError(f"breakpoints_nm must be strictly increasing, got {b.tolist()}")
        if a.size != b.size - 1:
            raise ValueError(
                f"compliances_rad_per_nm needs one value per segment: {b.size - 1} segments from "
                f"breakpoints_nm, got {a.size} compliances"
            )
        if np.any(a < 0):
            raise ValueError(f"compliances_rad_per_nm must be non-negative, got {a.tolist()}")
        object.__setattr__(self, "breakpoints_nm", b)
        object.__setattr__(self, "compliances_rad_per_nm", a)

    @classmethod
    def _trusted(cls, breakpoints_nm: np.ndarray, compliances_rad_per_nm: np.ndarray) -> "PiecewiseLinearSpring":
        """From validated breakpoints and a solver's compliances (finite, non-negative: checked here)."""
        a = np.array(compliances_rad_per_nm, dtype=float)
        if a.shape != (breakpoints_nm.size - 1,) or not np.all(np.isfinite(a)) or np.any(a < 0):
            return cls(breakpoints_nm, compliances_rad_per_nm)  # the full checks, and their error
        a.flags.writeable = False
        b = breakpoints_nm
        if b.flags.writeable:
            b = b.copy()
            b.flags.writeable = False
        obj = object.__new__(cls)
        object.__setattr__(obj, "breakpoints_nm", b)
        object.__setattr__(obj, "compliances_rad_per_nm", a)
        return obj

    @property
    def n_segments(self) -> int:
        """Number of segments :math:`m`."""
        return int(self.compliances_rad_per_nm.size)

    @classmethod
    def uniform(cls, torque_min_nm: float, torque_max_nm: float, compliances_rad_per_nm) -> "PiecewiseLinearSpring":
        """Segments of equal width over ``[torque_min_nm, torque_max_nm]``.

        Parameters
        ----------
        torque_min_nm, torque_max_nm : float
            Torque range covered by the segments [N·m].
        compliances_rad_per_nm : array_like
            One compliance per segment [rad/(N·m)]."""
        a = as_array("compliances_rad_per_nm", compliances_rad_per_nm)
        torque_min_nm = as_bounded("torque_min_nm", torque_min_nm)
        torque_max_nm = as_bounded("torque_max_nm", torque_max_nm)
        if not torque_max_nm > torque_min_nm:
            raise ValueError(f"torque_max_nm must exceed torque_min_nm, got {torque_min_nm!r}, {torque_max_nm!r}")
        return cls(np.linspace(torque_min_nm, torque_max_nm, a.size + 1), a)

    def compliance_at(self, torque_nm) -> np.ndarray:
        """Compliance of the segment that holds each torque [rad/(N·m)].

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return self.compliances_rad_per_nm[_segment_index(_torque_array(torque_nm), self.breakpoints_nm)]

    def elongation_rad(self, torque_nm) -> np.ndarray:
        """Elongation :math:`\\delta_s(\\tau)` [rad], zero at zero torque.

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.

        Notes
        -----
        Row ``i`` of :func:`elongation_matrix` times the compliances, evaluated in O(1) per torque:
        the elongation is linear with slope :math:`\\alpha_k` on the segment :math:`k` that holds
        :math:`\\tau`, so :math:`\\delta_s(\\tau) = \\delta_s(c_k) + \\alpha_k(\\tau - c_k)` for a
        reference point :math:`c_k` of that segment: zero in the segment that holds zero (so
        :math:`\\delta_s(0) = 0` exactly), else its breakpoint nearer zero, whose elongation is the
        sum of the segments' lengths times their compliances between it and zero (O(m)).
        """
        tau, b, a = _torque_array(torque_nm), self.breakpoints_nm, self.compliances_rad_per_nm
        k = _segment_index(tau, b)
        ref, at_ref = _references(b, a)
        return at_ref[k] + a[k] * (tau - ref[k])

    def elongation_matrix(self, torque_nm) -> np.ndarray:
        """``A`` with ``elongation_rad(τ) = A @ compliances`` (see :func:`elongation_matrix`).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return elongation_matrix(torque_nm, self.breakpoints_nm)

    def segment_matrix(self, torque_nm) -> np.ndarray:
        """Indicator of each torque's segment (see :func:`segment_matrix`).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return segment_matrix(torque_nm, self.breakpoints_nm)

    def torque_nm(self, elongation_rad) -> np.ndarray:
        """Inverse map, elongation to torque [N·m]; needs every compliance > 0.

        Parameters
        ----------
        elongation_rad : float or array_like
            Spring elongation [rad], scalar or 1-D.
        """
        if np.any(self.compliances_rad_per_nm <= 0):
            raise ValueError("compliances_rad_per_nm has a zero segment: the spring is not invertible there")
        d = _elongation_array(elongation_rad)
        tb = self.breakpoints_nm
        db = self.elongation_rad(tb)
        a = self.compliances_rad_per_nm
        out = np.interp(d, db, tb)
        below, above = d < db[0], d > db[-1]
        out[below] = tb[0] + (d[below] - db[0]) / a[0]
        out[above] = tb[-1] + (d[above] - db[-1]) / a[-1]
        return out

    def energy_j(self, torque_nm) -> np.ndarray:
        """Stored complementary elastic energy :math:`\\int_0^\\tau \\delta\\,d\\tau` [J], never negative.

        Exact for the piecewise-linear elongation: on each segment the
        integrand is linear, so the integral is a sum of trapezoids between
        zero, the breakpoints inside :math:`[0, \\tau]` and :math:`\\tau`. For
        :math:`\\tau < 0` both the interval and the elongation are negative and
        the energy is positive, as for the linear spring's :math:`\\alpha\\tau^2/2`.

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        tau = _torque_array(torque_nm)
        grid = np.union1d(self.breakpoints_nm, [0.0])
        out = np.empty_like(tau)
        for i, t in enumerate(tau):
            pts = np.sort(np.concatenate([[0.0, t], grid[(grid > min(0, t)) & (grid < max(0, t))]]))
            e = np.trapezoid(self.elongation_rad(pts), pts)  # integral over [min(0,τ), max(0,τ)]
            out[i] = e if t >= 0 else -e
        return out


def as_spring(spring):
    """Accept a spring object or a bare compliance [rad/(N·m)].

    Parameters
    ----------
    spring : LinearSpring, PiecewiseLinearSpring, ContinuousSpring or float
        The series spring (a number is a linear compliance [rad/(N·m)]).
    """
    from .springs_continuous import ContinuousSpring

    if isinstance(spring, (LinearSpring, PiecewiseLinearSpring, ContinuousSpring)):
        return spring
    if isinstance(spring, (int, float, np.floating, np.integer)) and not isinstance(spring, bool):
        return LinearSpring(float(spring))
    raise TypeError(
        f"spring must be a LinearSpring, a PiecewiseLinearSpring, a ContinuousSpring or a compliance in rad/(N·m), "
        f"got {type(spring).__name__} {spring!r}"
    )
