r"""A nonlinear series spring whose compliance is continuous in torque (hat functions on torque knots).

The piecewise-constant compliance of eq. 10 (:class:`~seadesign.springs.PiecewiseLinearSpring`)
jumps at every breakpoint, so :math:`\alpha'(\tau)` is a sum of Dirac impulses and the motor
acceleration :math:`r(\ddot q_l - \alpha\ddot\tau_l - \alpha'\dot\tau_l^2)` is impulsive there: its
energy depends on the sampling grid. :class:`ContinuousSpring` interpolates the compliance
linearly between torque knots :math:`t_0 < \dots < t_{K-1}`,

.. math:: \alpha(\tau) = \sum_{k=0}^{K-1} c_k\,\varphi_k(\tau),

with the hat functions :math:`\varphi_k` (1 at :math:`t_k`, 0 at the other knots, linear between,
the outer two extended as constants beyond :math:`t_0` and :math:`t_{K-1}`). Then :math:`\alpha'` is
finite (piecewise constant), the elongation :math:`\delta(\tau) = \int_0^\tau\alpha` is piecewise
quadratic in :math:`\tau`, and :math:`\alpha`, :math:`\alpha'` and :math:`\delta` are all *linear* in
the knot values :math:`c` (:func:`hat_matrix`, :func:`hat_slope_matrix`,
:func:`knot_elongation_matrix`): each sample sees two neighbouring knots.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import MAX_MAGNITUDE, as_array, as_bounded, as_int

__all__ = ["ContinuousSpring", "hat_matrix", "hat_slope_matrix", "knot_elongation_matrix", "uniform_knots"]


def _knots(knots_nm) -> np.ndarray:
    t = as_array("knots_nm", knots_nm, min_length=2, max_abs=MAX_MAGNITUDE)
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"knots_nm must be strictly increasing, got {t.tolist()}")
    return t


def _torques(torque_nm) -> np.ndarray:
    return np.asarray(as_array("torque_nm", np.atleast_1d(torque_nm), min_length=1, max_abs=MAX_MAGNITUDE),
                      dtype=float)


def _locate(tau: np.ndarray, t: np.ndarray):
    """Interval ``k`` (``0 … K-2``), the position ``w`` in it (clipped to [0, 1]) and whether inside ``[t_0, t_{K-1}]``."""
    k = np.clip(np.searchsorted(t, tau, side="right") - 1, 0, t.size - 2)
    h = t[k + 1] - t[k]
    w = (tau - t[k]) / h
    inside = (tau >= t[0]) & (tau <= t[-1])
    return k, np.clip(w, 0.0, 1.0), h, inside


def hat_matrix(torque_nm, knots_nm) -> np.ndarray:
    r"""``Φ[i, k] = φ_k(τ_i)``, so that the compliance at each torque is ``Φ @ c`` [-].

    Parameters
    ----------
    torque_nm : array_like
        Torques [N·m].
    knots_nm : array_like
        Strictly increasing torque knots :math:`t_0 … t_{K-1}` [N·m].
    """
    return _hat(_torques(torque_nm), _knots(knots_nm))


def _hat(tau, t):
    k, w, _, _ = _locate(tau, t)
    out = np.zeros((tau.size, t.size))
    rows = np.arange(tau.size)
    out[rows, k] = 1.0 - w
    out[rows, k + 1] += w
    return out


def hat_slope_matrix(torque_nm, knots_nm) -> np.ndarray:
    r"""``D[i, k] = φ_k'(τ_i)`` [1/(N·m)], so that :math:`\alpha'(\tau_i)` is ``D @ c``.

    The slope of the interval that holds :math:`\tau_i` (an interior knot belongs to the
    interval above it, the one-sided derivative there); zero beyond the outer knots, where the
    compliance is constant.

    Parameters
    ----------
    torque_nm : array_like
        Torques [N·m].
    knots_nm : array_like
        Strictly increasing torque knots [N·m].
    """
    return _hat_slope(_torques(torque_nm), _knots(knots_nm))


def _hat_slope(tau, t):
    k, _, h, inside = _locate(tau, t)
    out = np.zeros((tau.size, t.size))
    rows = np.flatnonzero(inside & (tau < t[-1]))
    out[rows, k[rows]] = -1.0 / h[rows]
    out[rows, k[rows] + 1] = 1.0 / h[rows]
    return out


def _primitive(tau, t):
    r"""``G`` with :math:`\int_{t_0}^{\tau}\alpha = G(\tau) c` (below :math:`t_0`: :math:`c_0(\tau - t_0)`)."""
    K = t.size
    h = np.diff(t)
    # at each knot: the trapezoids of the intervals below it
    at_knot = np.zeros((K, K))
    for j in range(K - 1):
        at_knot[j + 1:, j] += 0.5 * h[j]
        at_knot[j + 1:, j + 1] += 0.5 * h[j]
    k, w, hk, _ = _locate(tau, t)
    rows = np.arange(tau.size)
    G = at_knot[k].copy()
    G[rows, k] += hk * (w - 0.5 * w * w)
    G[rows, k + 1] += hk * 0.5 * w * w
    below, above = tau < t[0], tau > t[-1]
    G[below, 0] += tau[below] - t[0]
    G[above, K - 1] += tau[above] - t[-1]
    return G


def knot_elongation_matrix(torque_nm, knots_nm) -> np.ndarray:
    r"""``A`` with :math:`\delta(\tau_i) = \int_0^{\tau_i}\alpha(s)\,ds` equal to ``A @ c`` [N·m].

    Parameters
    ----------
    torque_nm : array_like
        Torques [N·m].
    knots_nm : array_like
        Strictly increasing torque knots [N·m].
    """
    tau, t = _torques(torque_nm), _knots(knots_nm)
    return _primitive(tau, t) - _primitive(np.zeros(1), t)


@dataclass(frozen=True, eq=False)
class ContinuousSpring:
    r"""A nonlinear spring whose compliance is piecewise linear and continuous in torque.

    Parameters
    ----------
    knots_nm : array_like, shape (K,)
        Strictly increasing torque knots :math:`t_0 … t_{K-1}` [N·m], ``K >= 2``.
    compliances_rad_per_nm : array_like, shape (K,)
        The compliance :math:`c_k = \alpha(t_k) \ge 0` at each knot [rad/(N·m)].

    Notes
    -----
    .. math:: \alpha(\tau) = \sum_k c_k\varphi_k(\tau), \qquad
              \delta_s(\tau) = \int_0^\tau \alpha(s)\,ds, \qquad
              \ddot q_m = r\big(\ddot q_l - \alpha(\tau_l)\ddot\tau_l - \alpha'(\tau_l)\dot\tau_l^2\big)

    The compliance is linear between knots and constant beyond the outer ones, so
    :math:`\alpha'` is bounded (piecewise constant, :meth:`compliance_slope_at`) and the motor
    acceleration has no impulses: energies computed on the samples converge as the grid refines
    (unlike eq. 10's piecewise-constant spring). The model's kernels take the
    :math:`\alpha'\dot\tau_l^2` term from :meth:`compliance_slope_at`.

    The samples must resolve the knots: :math:`\alpha'` still jumps at each knot, so the Euler
    sums of eqs. 8 and 9 converge at first order in :math:`\Delta t` with a constant that grows
    with the number of knots a fast torque swing crosses between two samples. Measured
    (``tests/test_continuous_grid.py``, Table I, walking ankle 70 kg at r = 50): 12 knots designed on
    300 and 3 000 samples agree within 0.5 %; a 20-knot design made on 300 samples costs 43.96 J
    by eq. 8 there and 44.55 J on 3 000 (1.3 %; 44.45 / 44.54 J with the acceleration differenced in time).
    """

    knots_nm: np.ndarray
    compliances_rad_per_nm: np.ndarray

    def __post_init__(self):
        t = _knots(self.knots_nm)
        c = as_array("compliances_rad_per_nm", self.compliances_rad_per_nm, min_length=1, max_abs=MAX_MAGNITUDE)
        if c.size != t.size:
            raise ValueError(f"compliances_rad_per_nm needs one value per knot: {t.size} knots_nm, got {c.size} "
                             "compliances")
        if np.any(c < 0):
            raise ValueError(f"compliances_rad_per_nm must be non-negative, got {c.tolist()}")
        t, c = t.copy(), c.copy()
        t.flags.writeable = c.flags.writeable = False
        object.__setattr__(self, "knots_nm", t)
        object.__setattr__(self, "compliances_rad_per_nm", c)

    @classmethod
    def uniform(cls, torque_min_nm: float, torque_max_nm: float, compliances_rad_per_nm) -> "ContinuousSpring":
        """Equally spaced knots over ``[torque_min_nm, torque_max_nm]``, one per compliance.

        Parameters
        ----------
        torque_min_nm, torque_max_nm : float
            The outer knots [N·m].
        compliances_rad_per_nm : array_like
            The compliance at each knot [rad/(N·m)] (at least 2).
        """
        c = as_array("compliances_rad_per_nm", compliances_rad_per_nm, min_length=2)
        return cls(uniform_knots(torque_min_nm, torque_max_nm, c.size), c)

    @property
    def n_knots(self) -> int:
        """Number of knots :math:`K`."""
        return int(self.knots_nm.size)

    @property
    def n_segments(self) -> int:
        """Number of intervals between knots, :math:`K - 1` (the compliance is linear on each)."""
        return self.n_knots - 1

    def compliance_at(self, torque_nm) -> np.ndarray:
        """Compliance :math:`\\alpha(\\tau)` at each torque [rad/(N·m)].

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return np.interp(_torques(torque_nm), self.knots_nm, self.compliances_rad_per_nm)

    def compliance_slope_at(self, torque_nm) -> np.ndarray:
        """:math:`\\alpha'(\\tau) = d\\alpha/d\\tau` at each torque [rad/(N·m)²] (see :func:`hat_slope_matrix`).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return _hat_slope(_torques(torque_nm), self.knots_nm) @ self.compliances_rad_per_nm

    def stiffness_at(self, torque_nm) -> np.ndarray:
        """Tangent stiffness :math:`1/\\alpha(\\tau)` [N·m/rad] (inf where the compliance is 0).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        a = self.compliance_at(torque_nm)
        with np.errstate(divide="ignore"):
            return np.where(a > 0, 1.0 / np.where(a > 0, a, 1.0), np.inf)

    def elongation_rad(self, torque_nm) -> np.ndarray:
        """Elongation :math:`\\delta_s(\\tau) = \\int_0^\\tau\\alpha(s)ds` [rad], zero at zero torque.

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        tau = _torques(torque_nm)
        c, t = self.compliances_rad_per_nm, self.knots_nm
        return _primitive(tau, t) @ c - float((_primitive(np.zeros(1), t) @ c)[0])

    def elongation_matrix(self, torque_nm) -> np.ndarray:
        """``A`` with ``elongation_rad(τ) = A @ compliances`` (:func:`knot_elongation_matrix`).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        return knot_elongation_matrix(torque_nm, self.knots_nm)

    def torque_nm(self, elongation_rad) -> np.ndarray:
        """Inverse map, elongation to torque [N·m]; needs every compliance > 0.

        Parameters
        ----------
        elongation_rad : float or array_like
            Spring elongation [rad], scalar or 1-D.

        Notes
        -----
        The elongation is strictly increasing and piecewise quadratic in torque; on the
        interval that holds the elongation the quadratic is solved in closed form.
        """
        c, t = self.compliances_rad_per_nm, self.knots_nm
        if np.any(c <= 0):
            raise ValueError("compliances_rad_per_nm has a zero knot: the spring is not invertible there")
        d = np.asarray(as_array("elongation_rad", np.atleast_1d(elongation_rad), max_abs=MAX_MAGNITUDE), dtype=float)
        dk = self.elongation_rad(t)
        out = np.empty_like(d)
        below, above = d < dk[0], d > dk[-1]
        out[below] = t[0] + (d[below] - dk[0]) / c[0]
        out[above] = t[-1] + (d[above] - dk[-1]) / c[-1]
        mid = ~(below | above)
        k = np.clip(np.searchsorted(dk, d[mid], side="right") - 1, 0, t.size - 2)
        h, c0, c1 = t[k + 1] - t[k], c[k], c[k + 1]
        # δ = δ_k + c0 s + (c1 - c0) s²/(2h) for s = τ - t_k: the root with s >= 0 (stable form)
        rhs = d[mid] - dk[k]
        a2 = (c1 - c0) / (2.0 * h)
        s = 2.0 * rhs / (c0 + np.sqrt(np.maximum(c0 * c0 + 4.0 * a2 * rhs, 0.0)))
        out[mid] = t[k] + s
        return out

    def energy_j(self, torque_nm) -> np.ndarray:
        """Stored complementary energy :math:`\\int_0^\\tau\\delta\\,d\\tau` [J] (Simpson on each quadratic piece: exact).

        Parameters
        ----------
        torque_nm : float or array_like
            Spring torque [N·m], scalar or 1-D.
        """
        tau = _torques(torque_nm)
        out = np.empty_like(tau)
        for i, x in enumerate(tau):
            pts = np.unique(np.concatenate(([0.0, x], self.knots_nm[(self.knots_nm > min(0, x))
                                                                     & (self.knots_nm < max(0, x))])))
            a, b = pts[:-1], pts[1:]
            m = 0.5 * (a + b)
            # δ is quadratic between consecutive points, so Simpson's rule integrates it exactly
            e = float(np.sum((b - a) / 6.0 * (self.elongation_rad(a) + 4.0 * self.elongation_rad(m)
                                              + self.elongation_rad(b))))
            out[i] = e if x >= 0 else -e
        return out


def uniform_knots(torque_min_nm: float, torque_max_nm: float, n_knots: int) -> np.ndarray:
    """``n_knots`` equally spaced torque knots from ``torque_min_nm`` to ``torque_max_nm`` [N·m].

    Parameters
    ----------
    torque_min_nm, torque_max_nm : float
        The outer knots [N·m].
    n_knots : int
        At least 2.
    """
    lo, hi = as_bounded("torque_min_nm", torque_min_nm), as_bounded("torque_max_nm", torque_max_nm)
    if not hi > lo:
        raise ValueError(f"torque_max_nm must exceed torque_min_nm, got {lo!r}, {hi!r}")
    return np.linspace(lo, hi, as_int("n_knots", n_knots, minimum=2))
