r"""Motor and driver limits beyond the paper's Sec. II-B.4: current, RMS current, voltage with inductance.

All three are written on the parts of eq. 1 and eq. 5 that are affine in the compliance
(``Scenario.parts``), so each is the norm of an
affine function of the compliances, hence convex; like the paper's torque constraint they
neglect the transmission's Coulomb friction (``friction=False`` of eq. 1, and with it the
load-dependent part of a direction-dependent gear efficiency), so the torque they bound is
:math:`\tau_m = \gamma_1\alpha + \gamma_2` and the current :math:`i_m = \tau_m/k_t`.

* :class:`CurrentLimit` — peak driver current, :math:`\max_i|i_{m,i}| \le I_{pk}`;
* :class:`RmsCurrentLimit` — the thermal limit,
  :math:`\sqrt{\tfrac1n\sum_i i_{m,i}^2} \le I_{cont}`: a 2-norm, convex; for a linear spring
  a quadratic in :math:`\alpha`, so its feasible compliances are an interval between the roots
  (as the RMS velocity bound);
* :class:`WindingTemperatureLimit` — the steady winding temperature of eq. 6 below
  :math:`T_{max}`, which is exactly an RMS-current limit (below);
* :class:`InductiveVoltageLimit` — :math:`|R_m i_m + L\,di_m/dt + k_t\dot q_m| \le V`, eq. 5
  with the winding inductance. :math:`di_m/dt` needs one derivative more than a
  :class:`~seadesign.trajectories.LoadTrajectory` carries (:math:`\dddot\tau_l`); it is the
  *spectral derivative* :math:`D` of the periodic current (FFT over the trajectory's whole
  period, :func:`~seadesign.trajectories.spectral_derivatives`), applied to the offset and
  to the slope of the affine torque separately: :math:`D(\gamma_1\alpha + \gamma_2) =
  \alpha D\gamma_1 + D\gamma_2` for a linear spring, so the voltage stays affine in
  :math:`\alpha` and the bound convex. For a nonlinear spring the derivative mixes samples
  of different segments, :math:`D(\gamma_1\odot\alpha_{s(\cdot)})`, still linear in the
  compliances: the value and the CVXPY form use the dense derivative matrix; the exact
  linear solver's interval covers linear springs only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Affine
from ..trajectories import spectral_derivatives
from .constraints import Constraint, interval_affine, interval_norm

__all__ = ["CurrentLimit", "RmsCurrentLimit", "WindingTemperatureLimit", "winding_temperature_limit",
           "InductiveVoltageLimit", "current_parts", "spectral_derivative", "bandwidth_harmonic", "BANDWIDTH_TAIL"]


def current_parts(sc) -> Affine:
    r"""Motor current :math:`i_m = \tau_m/k_t` with friction neglected, as offset + slope·α [A].

    Parameters
    ----------
    sc : Scenario
        One task at one compliance scale (its ``parts.torque`` and ``actuator``).
    """
    kt = sc.actuator.torque_constant_nm_per_a
    return Affine(sc.parts.torque.offset / kt, sc.parts.torque.slope / kt)


#: Fraction of a load channel's (mean-free) spectral energy left above the cut-off of :func:`bandwidth_harmonic`.
BANDWIDTH_TAIL = 1e-6


def bandwidth_harmonic(traj) -> int:
    r"""The trajectory's bandwidth as a harmonic: the cut-off of the inductive voltage's :math:`di_m/dt`.

    The smallest harmonic :math:`K` above which both the load torque and the load position hold
    less than ``BANDWIDTH_TAIL`` (1e-6) of their spectral energy (mean removed). A derivative over
    every harmonic to Nyquist amplifies a log's flat noise floor in proportion to the harmonic
    (a gait table's torque above harmonic ~25, say); cut at the signal's own bandwidth,
    :math:`L\,di/dt` agrees with central differences in time on such data, and is exact on a
    band-limited trajectory (e.g. the paper's sinusoids, :math:`K = 1`). Cached on the trajectory.

    Parameters
    ----------
    traj : LoadTrajectory
        The load.

    Returns
    -------
    int
        :math:`K \ge 1`.
    """
    from .._cache import cached_on
    from ..trajectories import LoadTrajectory

    if not isinstance(traj, LoadTrajectory):
        raise TypeError(f"traj must be a LoadTrajectory, got {type(traj).__name__}")

    def make():
        k = 1
        for x in (traj.torque_nm, traj.position_rad):
            power = np.abs(np.fft.rfft(x - np.mean(x))) ** 2
            total = float(np.sum(power[1:]))
            if total == 0.0:
                continue
            tail = np.cumsum(power[::-1])[::-1] / total  # tail[j]: energy in harmonics >= j
            above = np.flatnonzero(tail[1:] >= BANDWIDTH_TAIL)  # harmonics j >= 1 with a tail still over it
            k = max(k, int(above[-1]) + 1 if above.size else 1)
        return k

    return cached_on(traj, "_bandwidth_harmonic", make)


def spectral_derivative(x, dt_s: float, max_harmonic: int | None = None) -> np.ndarray:
    """Time derivative of a periodic sample sequence (one whole period) by the FFT [unit/s].

    Parameters
    ----------
    x : array_like
        Samples of one period (first sample not repeated); a trailing axis broadcasts.
    dt_s : float
        Sample period [s].
    max_harmonic : int, optional
        Keep harmonics ``0 … max_harmonic`` only (:func:`bandwidth_harmonic`); all by default.
    """
    from .._checks import as_array, as_int, as_positive

    try:
        nd = np.ndim(x)
    except ValueError:  # ragged: as_array names it
        nd = 1
    x = as_array("x", x, ndim=nd if nd in (1, 2) else 1, min_length=2)
    dt_s = as_positive("dt_s", dt_s)
    if max_harmonic is not None:
        max_harmonic = as_int("max_harmonic", max_harmonic, minimum=0)
    if x.ndim == 1:
        return spectral_derivatives(x, dt_s, max_harmonic)[1]
    return np.stack([spectral_derivatives(x[:, k], dt_s, max_harmonic)[1] for k in range(x.shape[1])], axis=1)


@dataclass(frozen=True)
class CurrentLimit(Constraint):
    r"""Peak driver current :math:`\max|\tau_m/k_t| \le I_{pk}` [A], Coulomb friction neglected (as the torque limit)."""

    bound: float
    name: str = "max_current_a"

    def sample_bounds(self, sc):
        return current_parts(sc)


@dataclass(frozen=True)
class RmsCurrentLimit(Constraint):
    r"""Thermal limit: RMS motor current :math:`\le` the continuous current [A], Coulomb friction neglected.

    :math:`\sqrt{\frac1n\sum_i(\gamma_{1i}\alpha_{s(i)} + \gamma_{2i})^2}/k_t \le I_{cont}`: the
    normalised 2-norm of an affine function of the compliances, convex. The neglected Coulomb
    term adds at most :math:`\mu_t/k_t` to the RMS current (triangle inequality), a bound the
    caller can subtract from :math:`I_{cont}` to make the limit conservative.
    """

    bound: float
    name: str = "max_rms_current_a"

    def value(self, sc, alpha):
        i = current_parts(sc).at(sc.at_samples(alpha))
        return float(np.sqrt(np.mean(i * i)))

    def interval(self, sc):
        i = current_parts(sc)
        return interval_norm(i.slope, i.offset, self.bound, 2.0)

    def cvxpy(self, sc, alpha):
        import cvxpy as cp

        i = current_parts(sc)
        a = alpha if sc.segment is None else alpha[sc.segment]
        y = i.offset / self.bound + cp.multiply(i.slope / self.bound, a)
        return [cp.norm(y, 2) / math.sqrt(y.shape[0]) <= 1.0]


@dataclass(frozen=True)
class WindingTemperatureLimit(RmsCurrentLimit):
    r"""Steady winding temperature of eq. 6 at most :math:`T_{max}` [°C]: exactly an RMS-current limit.

    ``bound`` is the equivalent RMS current [A] (:func:`winding_temperature_limit`); the
    constraint table reports the temperature (``reported_bound`` is :math:`T_{max}`).

    Notes
    -----
    With the winding resistance :math:`R(T) = R_{m@a}(1 + \alpha_{Cu}(T - T_a))` the steady state
    of eq. 6 under a current whose period is short against the thermal time constants
    depends on the mean of :math:`i^2` only, and rises monotonically with it until runaway:

    .. math:: T_w - T_a = \frac{\overline{i^2}R_{m@a}R_{th}}{1 - \alpha_{Cu}\overline{i^2}R_{m@a}R_{th}}
              \le \Delta T \iff \overline{i^2} \le \frac{\Delta T}{R_{m@a}R_{th}(1 + \alpha_{Cu}\Delta T)},

    :math:`R_{th} = R_{wh} + R_{ha}`, :math:`\Delta T = T_{max} - T_a`.
    """

    bound: float
    temperature_c: float = math.inf
    actuator: object = None
    thermal: object = None
    name: str = "max_winding_temperature_c"

    @property
    def reported_bound(self) -> float:
        """The temperature limit :math:`T_{max}` [°C], as the constraint table shows it."""
        return self.temperature_c

    def temperature(self, rms_current_a: float) -> float:
        """Steady winding temperature at an RMS current [°C] (eq. 6; inf for thermal runaway: no steady state).

        Parameters
        ----------
        rms_current_a : float
            RMS winding current [A].
        """
        from ..thermal import steady_state_temperature

        try:
            return steady_state_temperature(rms_current_a, self.actuator, self.thermal)[0]
        except ValueError:  # no steady state: the winding heats without bound
            return math.inf

    def value(self, sc, alpha):
        return self.temperature(RmsCurrentLimit.value(self, sc, alpha))


def winding_temperature_limit(temperature_c: float, actuator, thermal) -> WindingTemperatureLimit:
    r"""The RMS-current limit equivalent to a steady winding temperature :math:`T_{max}` [°C] (eq. 6).

    Parameters
    ----------
    temperature_c : float
        :math:`T_{max}` [°C], above the ambient temperature of ``thermal``.
    actuator : ActuatorParams
        Gives :math:`R_{m@a}`, the winding resistance at ambient [Ω].
    thermal : ThermalParams
        Gives :math:`R_{wh}, R_{ha}, \alpha_{Cu}, T_a`.

    Returns
    -------
    WindingTemperatureLimit
        Its ``bound`` is :math:`\sqrt{\Delta T/(R_{m@a}R_{th}(1 + \alpha_{Cu}\Delta T))}` [A].
    """
    from .._checks import as_float
    from ..parameters import ActuatorParams, ThermalParams

    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be ActuatorParams (needed by max_winding_temperature_c), got "
                        f"{type(actuator).__name__}")
    if not isinstance(thermal, ThermalParams):
        raise TypeError(f"thermal must be a ThermalParams (needed by max_winding_temperature_c), got "
                        f"{type(thermal).__name__} {thermal!r}")
    t_max = as_float("max_winding_temperature_c", temperature_c)
    rise = t_max - thermal.ambient_temperature_c
    if rise <= 0:
        raise ValueError(f"max_winding_temperature_c must be above the ambient temperature "
                         f"{thermal.ambient_temperature_c:g} °C, got {t_max!r}")
    r_total = thermal.r_wh_k_per_w + thermal.r_ha_k_per_w
    mean_sq = rise / (actuator.resistance_ohm * r_total * (1.0 + thermal.copper_coefficient_per_k * rise))
    return WindingTemperatureLimit(bound=math.sqrt(mean_sq), temperature_c=t_max, actuator=actuator, thermal=thermal)


@dataclass(frozen=True)
class InductiveVoltageLimit(Constraint):
    r"""Supply voltage with the winding inductance, :math:`|R_m i_m + L\,di_m/dt + k_t\dot q_m| \le V` [V].

    Coulomb friction neglected; :math:`di_m/dt` is the spectral derivative of the periodic
    affine current (module docstring) up to the trajectory's bandwidth
    (:func:`bandwidth_harmonic`), so the voltage is affine in the compliances.
    """

    bound: float
    inductance_h: float = 0.0
    name: str = "max_voltage_v (with L di/dt)"

    def _derivatives(self, sc):
        if not sc.traj.periodic:
            raise ValueError("winding_inductance_h needs a periodic trajectory (di/dt is a spectral derivative)")
        i = current_parts(sc)
        return spectral_derivative(i.offset, sc.traj.dt_s, bandwidth_harmonic(sc.traj)), i

    def _voltage(self, sc, alpha):
        a = sc.at_samples(alpha)
        d_off, i = self._derivatives(sc)
        di = d_off + spectral_derivative(i.slope * np.broadcast_to(a, i.slope.shape), sc.traj.dt_s,
                                         bandwidth_harmonic(sc.traj))
        return sc.parts.voltage.at(a) + self.inductance_h * di

    def value(self, sc, alpha):
        return float(np.max(np.abs(self._voltage(sc, np.asarray(alpha, dtype=float)))))

    def sample_bounds(self, sc):
        if sc.segment is not None:
            return None  # the derivative mixes segments: not a per-sample bound
        d_off, i = self._derivatives(sc)
        v = sc.parts.voltage
        return Affine(v.offset + self.inductance_h * d_off,
                      v.slope + self.inductance_h * spectral_derivative(i.slope, sc.traj.dt_s,
                                                                        bandwidth_harmonic(sc.traj)))

    def interval(self, sc):
        part = self.sample_bounds(sc)
        if part is None:
            raise ValueError("the inductive voltage limit has a compliance interval for a linear spring only")
        return interval_affine(part.slope, part.offset, self.bound)

    def cvxpy(self, sc, alpha):
        import cvxpy as cp

        if sc.segment is None:
            return Constraint.cvxpy(self, sc, alpha)
        n = sc.traj.n_samples
        d_off, i = self._derivatives(sc)
        D = spectral_derivative(np.eye(n), sc.traj.dt_s, bandwidth_harmonic(sc.traj))  # column k: of unit sample k
        onehot = np.zeros((n, alpha.shape[0]))
        onehot[np.arange(n), sc.segment] = 1.0
        v = sc.parts.voltage
        M = (np.diag(v.slope) + self.inductance_h * D @ np.diag(i.slope)) @ onehot
        off = v.offset + self.inductance_h * d_off
        return [cp.abs(off / self.bound + (M / self.bound) @ alpha) <= 1.0]
