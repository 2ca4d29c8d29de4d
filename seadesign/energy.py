"""Motor energy over a task: the exact expression (eq. 8) and its convex approximation (eq. 9).

Both functions integrate with the Euler rule over the given samples,
:math:`E \\approx \\Delta t\\sum_i(\\cdot)_i`, and return joules over the
whole trajectory (divide by the number of cycles for energy per cycle).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import MAX_MAGNITUDE, as_array, as_bool, as_float, as_positive, same_length
from .model import (_check, _coulomb_level, _eq1, _eq7, _real, compliance_samples, coulomb_level_nm, electrical_power_w, electrical_power_w_kernel, eq1_torque_nm,
                    eq7_motor_velocity, motor_acceleration, motor_affine, motor_current_a, motor_velocity_rad_per_s,
                    standstill_threshold_rad_per_s, velocity_sign)
from .parameters import ActuatorParams
from .springs import as_spring
from .trajectories import LoadTrajectory

__all__ = [
    "EnergyCoefficients",
    "energy_coefficients",
    "coefficients_from_affine",
    "energy_exact",
    "energy_convex",
    "energy_no_regen",
    "inductive_power_w",
    "energy_convex_slope",
    "energy_frictionless",
    "approximation_gap",
    "electrical_energy_per_cycle",
    "energy_exact_curve",
    "energy_convex_curve",
    "eq9_per_sample",
    "eq9_quadratic_sums",
]


@dataclass(frozen=True, eq=False)
class EnergyCoefficients:
    """Per-sample coefficients of eq. 9, so that with :math:`x_i = \\dot q_{l,i} - \\dot\\tau_{l,i}\\alpha_{s,i}`

    .. math:: E \\approx \\Delta t\\sum_i \\big[(\\gamma_{1i}\\alpha_{s,i} + \\gamma_{2i})^2/k_m^2
              + \\mu_t^2/k_m^2 - \\tau_{l,i}\\dot q_{l,i} + c_{abs}|x_i| + b_m r^2 x_i^2\\big].
    """

    dt_s: float
    gamma1: np.ndarray  # [N·m·N·m/rad ... ] coefficient of compliance in the frictionless motor torque
    gamma2: np.ndarray  # [N·m]
    load_velocity: np.ndarray  # [rad/s]
    torque_rate: np.ndarray  # [N·m/s]
    load_power_w: np.ndarray  # τ_l q̇_l / η [W]
    km2: float  # k_m² [N²·m²/W]
    abs_weight: float  # μ_t r + 2 b_m μ_t r / k_m² [N·m]; per sample (array) with a load-dependent Coulomb level
    viscous_weight: float  # b_m r² [N·m·s/rad]
    coulomb_heat_w: float  # μ_t²/k_m² [W]; per sample (array) with a load-dependent Coulomb level

    @classmethod
    def _trusted(cls, **fields):
        """Build without the field checks (for coefficients computed from validated inputs)."""
        obj = object.__new__(cls)
        for k, v in fields.items():
            object.__setattr__(obj, k, v)
        return obj

    def __post_init__(self):
        as_positive("dt_s", self.dt_s)
        as_positive("km2", self.km2)
        v = as_float("viscous_weight", self.viscous_weight)
        if v < 0:
            raise ValueError(f"viscous_weight must be non-negative, got {v!r}")
        for name in ("abs_weight", "coulomb_heat_w"):  # a number, or one per sample (load-dependent Coulomb level)
            w = getattr(self, name)
            arr = np.asarray(w)
            if arr.dtype.kind not in "fiu" or arr.ndim > 1 or not np.all(np.isfinite(arr)) or np.any(arr < 0):
                raise ValueError(f"{name} must be a non-negative number or per-sample array, got {w!r}")
            if arr.ndim == 1 and arr.size != self.gamma1.size:
                raise ValueError(f"{name} has {arr.size} values, the trajectory {self.gamma1.size} samples")
        n = None
        for name in ("gamma1", "gamma2", "load_velocity", "torque_rate", "load_power_w"):
            arr = getattr(self, name)
            if not isinstance(arr, np.ndarray) or arr.ndim != 1 or arr.dtype.kind != "f":
                raise TypeError(f"{name} must be a 1-D float array, got {type(arr).__name__}")
            if n is not None and arr.size != n:
                raise ValueError(f"{name} has {arr.size} samples, the others {n}")
            n = arr.size
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite")


def energy_coefficients(traj: LoadTrajectory, actuator: ActuatorParams) -> EnergyCoefficients:
    """Coefficients of eq. 9 for a trajectory and an actuator.

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).

    Notes
    -----
    :math:`\\gamma_1 = -I_m\\ddot\\tau_l r - b_m\\dot\\tau_l r`,
    :math:`\\gamma_2 = I_m\\ddot q_l r + b_m\\dot q_l r - \\tau_l/r`, so that the
    friction-free motor torque is :math:`\\gamma_1\\alpha_s + \\gamma_2`: the slope and
    offset of eq. 1 from :func:`seadesign.affine.motor_affine`.
    """
    _check(traj, actuator)
    return coefficients_from_affine(traj, actuator, motor_affine(traj, actuator))


def coefficients_from_affine(traj: LoadTrajectory, actuator: ActuatorParams, parts) -> EnergyCoefficients:
    """:class:`EnergyCoefficients` from already computed :class:`~seadesign.affine.MotorAffine` parts.

    Parameters
    ----------
    traj : LoadTrajectory
        The load.
    actuator : ActuatorParams
        Motor and transmission.
    parts : MotorAffine
        :func:`seadesign.affine.motor_affine` of ``traj`` and ``actuator``.
    """
    mu = _coulomb_level(traj.torque_nm, actuator, actuator.gear_ratio)  # μ_t, or μ_t + c_l|τ_l|/r per sample
    km2 = actuator.motor_constant_nm_per_sqrt_w**2
    abs_weight, heat = _coulomb_weights(mu, actuator, km2)
    # built from a validated trajectory and actuator: the field checks of the public constructor are skipped
    return EnergyCoefficients._trusted(
        dt_s=traj.dt_s,
        gamma1=parts.torque.slope,
        gamma2=parts.torque.offset,
        load_velocity=traj.velocity_rad_per_s,
        torque_rate=traj.torque_rate_nm_per_s,
        load_power_w=traj.torque_nm * traj.velocity_rad_per_s / actuator.gear_efficiency,
        km2=km2,
        abs_weight=abs_weight,
        viscous_weight=actuator.viscous_nm_s_per_rad * actuator.gear_ratio**2,
        coulomb_heat_w=heat,
    )


def _coulomb_weights(mu, actuator: ActuatorParams, km2: float):
    r"""Eq. 9's Coulomb weights: :math:`c_{abs} = \mu r + 2 b_m\mu r/k_m^2` [N·m] and :math:`\mu^2/k_m^2` [W]."""
    r, bm = actuator.gear_ratio, actuator.viscous_nm_s_per_rad
    return mu * r + 2.0 * bm * mu * r / km2, mu**2 / km2


def eq9_quadratic_sums(dot, gamma1, gamma2, load_velocity, torque_rate, load_power_sum_w, dt_s: float,
                       km2: float, viscous_weight: float):
    r"""The smooth part of eq. 9 for one compliance :math:`\alpha`: :math:`a_2\alpha^2 + a_1\alpha + a_0` [J].

    :math:`\Delta t\sum_i[(\gamma_{1i}\alpha + \gamma_{2i})^2/k_m^2 - \tau_{l,i}\dot q_{l,i}/\eta
    + b_m r^2(\dot q_{l,i} - \dot\tau_{l,i}\alpha)^2]` expanded in powers of :math:`\alpha`
    (the Coulomb terms are added by the caller). Written once, for any inner product
    ``dot``: of per-sample arrays (``numpy.dot``), or of coefficient rows over the load
    channels with the trajectory's Gram matrix (the one-pass linear design).

    Parameters
    ----------
    dot : callable
        Inner product over the samples, ``dot(u, v)`` [product of the units]; it may return one
        sum per group of samples (e.g. per spring segment), and then so do the results.
    gamma1, gamma2, load_velocity, torque_rate : ndarray
        :math:`\gamma_1` [N·m²/rad], :math:`\gamma_2` [N·m], :math:`\dot q_l` [rad/s] and
        :math:`\dot\tau_l` [N·m/s], in the form ``dot`` takes.
    load_power_sum_w : float or ndarray
        :math:`\sum_i\tau_{l,i}\dot q_{l,i}/\eta` [W] (one per group when ``dot`` groups).
    dt_s : float
        Sample period [s].
    km2 : float
        :math:`k_m^2` [N²·m²/W].
    viscous_weight : float
        :math:`b_m r^2` [N·m·s/rad].

    Returns
    -------
    tuple
        ``(a2, a1, a0)`` [J·(N·m/rad)², J·N·m/rad, J], floats or one per group.
    """
    a2 = dt_s * (dot(gamma1, gamma1) / km2 + viscous_weight * dot(torque_rate, torque_rate))
    a1 = dt_s * (2.0 * dot(gamma1, gamma2) / km2 - 2.0 * viscous_weight * dot(load_velocity, torque_rate))
    a0 = dt_s * (dot(gamma2, gamma2) / km2 - load_power_sum_w + viscous_weight * dot(load_velocity, load_velocity))
    return a2, a1, a0


def eq9_per_sample(coef: EnergyCoefficients, alpha, coulomb: bool = True) -> np.ndarray:
    """The summand of eq. 9 at each sample [W], for per-sample compliances ``alpha`` [rad/(N·m)].

    The energy is ``coef.dt_s * sum`` over samples.

    Parameters
    ----------
    coef : EnergyCoefficients
        Per-sample coefficients of eq. 9 (:func:`energy_coefficients`).
    alpha : float or array_like
        Compliance [rad/(N·m)], non-negative (round-off down to -1e-15 accepted): one value, one per sample ``(n,)``, or ``(n, k)`` for ``k``
        designs at once.
    coulomb : bool, default True
        Keep the Coulomb terms; ``False`` drops them (:math:`\\mu_t = 0`).
    """
    if not isinstance(coef, EnergyCoefficients):
        raise TypeError(f"coef must be an EnergyCoefficients, got {type(coef).__name__}")
    mu = 1.0 if as_bool("coulomb", coulomb) else 0.0
    alpha = _real("alpha", alpha)
    # eqs. 7-9 model a spring: a negative compliance is not one. A solver's round-off below zero
    # (1e-15 rad/(N·m) is a stiffness of 1e15 N·m/rad) is accepted.
    if np.size(alpha) and float(np.min(alpha)) < -(1e-15 + 1e-12 * float(np.max(np.abs(alpha)))):
        raise ValueError(f"alpha must be non-negative (a compliance [rad/(N·m)]), got min {float(np.min(alpha))!r}")
    n = coef.gamma1.size
    if np.ndim(alpha) >= 1 and np.shape(alpha)[0] not in (1, n):
        raise ValueError(f"alpha must be a compliance, one per sample ({n}), or (samples, designs); got shape "
                         f"{np.shape(alpha)}")
    shape = (-1,) + (1,) * (np.ndim(alpha) - 1) if np.ndim(alpha) > 1 else (-1,)
    col = lambda v: np.reshape(v, shape)  # noqa: E731
    x = col(coef.load_velocity) - col(coef.torque_rate) * alpha
    cw = lambda v: col(v) if np.ndim(v) else v  # noqa: E731 - per-sample or constant Coulomb weights
    heat = (col(coef.gamma1) * alpha + col(coef.gamma2)) ** 2 / coef.km2 + mu * cw(coef.coulomb_heat_w)
    return heat - col(coef.load_power_w) + mu * cw(coef.abs_weight) * np.abs(x) + coef.viscous_weight * x**2


def _compliance_grid(values) -> np.ndarray:
    alpha = as_array("compliances_rad_per_nm", np.atleast_1d(values), max_abs=MAX_MAGNITUDE)
    if np.any(alpha < 0):
        raise ValueError(f"compliances_rad_per_nm must be non-negative, got min {alpha.min()!r}")
    return alpha


def _warn_if_open(traj: LoadTrajectory, name: str):
    if not traj.periodic:
        import warnings

        warnings.warn(
            f"{name}: the trajectory is not marked periodic; eq. 9 assumes equal initial and final "
            "kinematics and kinetics (Sec. II-B.2)",
            UserWarning,
            stacklevel=3,
        )


def energy_exact(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> float:
    """Motor energy with Coulomb friction kept exactly (eq. 8, before approximation) [J].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].

    Notes
    -----
    .. math:: E_m = \\int_{t_0}^{t_f} i_m v_s\\,dt
                  = \\int_{t_0}^{t_f}\\Big(\\frac{\\tau_m^2}{k_m^2} + \\tau_m\\dot q_m\\Big)dt

    with :math:`\\tau_m` from eq. 1 including :math:`\\mu_t\\,\\mathrm{sign}(\\dot q_m)`
    (:math:`\\mathrm{sign}(0)=0`). This function is not convex in the
    compliance; it is what a bench with the design model's physics would
    consume. Regenerated energy counts as recovered.

    Examples
    --------
    At :math:`\\alpha = A_q/A_\\tau` the motor of the 2 Hz sinusoid rests, so
    :math:`\\mathrm{sign}(\\dot q_m) = 0` and no Coulomb heat is spent:

    >>> traj = LoadTrajectory.sinusoid(2.0)
    >>> round(energy_exact(traj, ActuatorParams.table_i(), 0.008), 4)
    0.0356
    """
    _check(traj, actuator)
    return _eq8(electrical_power_w(traj, actuator, spring, friction=True), traj.dt_s)


def _eq8(power_w, dt_s, regenerate: bool = True) -> float:
    r"""Eq. 8 by the Euler rule over the samples [J]; ``regenerate=False``: :math:`\int\max(i_m v_s, 0)dt`."""
    return float(dt_s * np.sum(power_w if regenerate else np.maximum(power_w, 0.0)))


def inductive_power_w(traj: LoadTrajectory, actuator: ActuatorParams, spring, winding_inductance_h: float) -> np.ndarray:
    r"""Power into the winding inductance, :math:`L\,i_m\,di_m/dt` [W], per sample.

    Parameters
    ----------
    traj : LoadTrajectory
        The load, periodic (one whole cycle).
    actuator : ActuatorParams
        Motor and transmission.
    spring : LinearSpring, PiecewiseLinearSpring or float
        The series spring (a number is a linear compliance [rad/(N·m)]).
    winding_inductance_h : float
        Winding inductance :math:`L` [H], non-negative.

    Notes
    -----
    The current is eq. 1's :math:`i_m = \tau_m/k_t` with the transmission's Coulomb friction
    neglected, and :math:`di_m/dt` its spectral derivative up to the trajectory's bandwidth
    (:func:`~seadesign.design.drive_limits.bandwidth_harmonic`), as in the voltage limit with
    inductance. With the Coulomb step kept the current jumps at every motor reversal, so
    :math:`L\,di_m/dt` would be impulsive; the energy of those jumps, :math:`L\,\Delta(i_m^2)/2`
    each, is left out here (said so wherever this power is used). Over a period this power
    integrates to zero (the inductance stores and returns); it matters only where the driver
    cannot regenerate (:func:`energy_no_regen`).
    """
    from .design.drive_limits import bandwidth_harmonic  # the cut-off lives with the voltage limit that uses it
    from .trajectories import spectral_derivatives

    _check(traj, actuator)
    inductance = as_float("winding_inductance_h", winding_inductance_h)
    if not inductance >= 0.0 or not np.isfinite(inductance):
        raise ValueError(f"winding_inductance_h must be a finite non-negative inductance [H], got {winding_inductance_h!r}")
    if not traj.periodic:
        raise ValueError("winding_inductance_h needs a periodic trajectory (di/dt is a spectral derivative over one cycle)")
    current = motor_current_a(traj, actuator, spring, friction=False)
    di = spectral_derivatives(current, traj.dt_s, bandwidth_harmonic(traj))[1]
    return inductance * current * di


def energy_no_regen(traj: LoadTrajectory, actuator: ActuatorParams, spring,
                    winding_inductance_h: float | None = None) -> float:
    r"""Motor energy when the driver cannot return energy to the supply [J].

    Parameters
    ----------
    traj : LoadTrajectory
        The load.
    actuator : ActuatorParams
        Motor and transmission.
    spring : LinearSpring, PiecewiseLinearSpring or float
        The series spring (a number is a linear compliance [rad/(N·m)]).
    winding_inductance_h : float, optional
        Winding inductance [H]: the power into it, :math:`L\,i_m\,di_m/dt`
        (:func:`inductive_power_w`), is added to the integrand. Without it (the default) the
        winding is a resistance, as in eqs. 5 and 8.

    Notes
    -----
    .. math:: E_{nr} = \int_{t_0}^{t_f}\max(i_m v_s + L\,i_m\,di_m/dt,\; 0)\,dt \ge E_m \text{ (eq. 8)}

    with :math:`i_m v_s` the integrand of eq. 8 (Coulomb friction kept): the regenerated
    power is dissipated in the driver (e.g. a braking resistor) instead of recovered.
    With regeneration the inductive term integrates to zero over a cycle, so eq. 8 has none;
    without it, the energy the inductance returns is lost too. Euler rule over the samples,
    as eq. 9. Not convex in the compliance (the pointwise maximum of a non-convex integrand);
    reported, not optimised.
    """
    _check(traj, actuator)
    power = electrical_power_w(traj, actuator, spring, friction=True)
    if winding_inductance_h is not None:
        power = power + inductive_power_w(traj, actuator, spring, winding_inductance_h)
    return _eq8(power, traj.dt_s, regenerate=False)


def energy_convex(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> float:
    """Convex approximation of the motor energy (eq. 9) [J].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].

    Notes
    -----
    .. math::
        E_m \\approx \\Delta t\\sum_{i=1}^n\\Big(\\frac{\\gamma_{1i}^2\\alpha_{s,i}^2}{k_m^2}
        + \\frac{2\\gamma_{1i}\\gamma_{2i}\\alpha_{s,i}}{k_m^2} + \\frac{\\gamma_{2i}^2}{k_m^2}
        + \\frac{\\mu_t^2}{k_m^2} - \\tau_{l,i}\\dot q_{l,i}
        + \\Big(\\mu_t r + \\frac{2 b_m\\mu_t r}{k_m^2}\\Big)|\\dot q_{l,i} - \\dot\\tau_{l,i}\\alpha_{s,i}|
        + b_m r^2(\\dot q_{l,i} - \\dot\\tau_{l,i}\\alpha_{s,i})^2\\Big)

    It follows from eq. 8 by taking :math:`\\mathrm{sign}^2(\\dot q_m)\\approx 1`,
    dropping :math:`-2\\mu_t\\tau_l\\,\\mathrm{sign}(\\dot q_m)/(r k_m^2)`, and using
    periodicity to drop :math:`\\oint I_m\\ddot q_m\\dot q_m`,
    :math:`\\oint\\tau_l\\dot\\tau_l` and :math:`\\oint\\ddot q_m\\,\\mathrm{sign}(\\dot q_m)`.
    (The text of the paper prints the dropped Coulomb cross term without its
    factor 2; the expansion of :math:`\\tau_m^2` gives 2.)

    Beyond the paper: a constant gear efficiency :math:`\\eta` divides :math:`\\tau_l` in
    :math:`\\gamma_2` and the load power (:math:`-\\tau_l\\dot q_l/\\eta`); a load-dependent
    Coulomb level :math:`\\mu_i = \\mu_t + c_l|\\tau_{l,i}|/r` (direction-dependent efficiency)
    replaces :math:`\\mu_t` sample by sample, with the same two approximations (the dropped
    cross term :math:`-2\\mu_i\\tau_{l,i}\\mathrm{sign}(\\dot q_m)/(r\\eta k_m^2)`, and
    :math:`\\oint\\mu\\,\\ddot q_m\\mathrm{sign}(\\dot q_m)`, which no longer vanishes over a
    period when :math:`\\mu` varies); :func:`approximation_gap` shows both.

    Examples
    --------
    The paper's 2 Hz sinusoid (eq. 11, one cycle at 300 Hz) with Table I:

    >>> traj = LoadTrajectory.sinusoid(2.0)
    >>> act = ActuatorParams.table_i()
    >>> round(energy_convex(traj, act, 0.008), 4)  # 8 mrad/(N·m) = A_q/A_tau
    0.0448
    >>> round(energy_convex(traj, act, 0.0), 4)  # rigid actuator
    0.9939
    """
    _check(traj, actuator)
    _warn_if_open(traj, "energy_convex")
    if hasattr(spring, "compliance_slope_at"):  # continuous compliance: its α'(τ)τ̇² term kept, as in eqs. 7 and 8
        return energy_convex_slope(traj, actuator, spring)
    c = energy_coefficients(traj, actuator)
    return float(c.dt_s * np.sum(eq9_per_sample(c, compliance_samples(traj, spring))))


def _shifted(coef: EnergyCoefficients, shift) -> EnergyCoefficients:
    """The coefficients with :math:`\\gamma_2` moved by the :math:`\\alpha'` torque of each sample."""
    fields = dict(coef.__dict__)
    fields["gamma2"] = coef.gamma2 + shift
    return EnergyCoefficients._trusted(**fields)


def energy_convex_slope(traj, actuator, spring) -> float:
    r"""Eq. 9 with the :math:`\alpha'` term kept, for a spring with continuous compliance [J].

    Parameters
    ----------
    traj : LoadTrajectory
        The load.
    actuator : ActuatorParams
        Motor and transmission.
    spring : ContinuousSpring, LinearSpring or float
        The spring (a linear one has :math:`\alpha' = 0`: this is then :func:`~seadesign.energy.energy_convex`).

    Notes
    -----
    :func:`~seadesign.energy.eq9_per_sample` with :math:`\gamma_{2,i}` moved by
    :math:`-I_m r\alpha'(\tau_{l,i})\dot\tau_{l,i}^2` (eq. 1 of the acceleration term), so that
    :math:`\gamma_{1i}\alpha_i + \gamma_{2i}` is the friction-free motor torque with the term kept.
    :func:`~seadesign.energy.energy_convex` hands a spring with continuous compliance to this
    function; for the other springs it evaluates eq. 9 as printed (a piecewise-constant compliance
    has no finite :math:`\alpha'`).
    """
    _check(traj, actuator)
    sp = as_spring(spring)
    coef = energy_coefficients(traj, actuator)
    alpha = compliance_samples(traj, sp)
    slope = getattr(sp, "compliance_slope_at", None)
    if slope is not None:
        r = actuator.gear_ratio
        acc = _eq7(0.0, traj.torque_rate_nm_per_s ** 2, slope(traj.torque_nm), r)
        coef = _shifted(coef, _eq1(acc, 0.0, 0.0, actuator, 0.0, False, r))
    return float(coef.dt_s * np.sum(eq9_per_sample(coef, alpha)))


def energy_frictionless(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> float:
    """Eq. 9 with the transmission's Coulomb friction neglected (:math:`\\mu_t = 0`) [J].

    The convex quadratic of the earlier frictionless formulation (ref. [8] of
    the paper); viscous friction :math:`b_m` is kept.

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I); its ``coulomb_nm`` is ignored.
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    """
    _check(traj, actuator)
    return energy_convex(traj, actuator.replace(coulomb_nm=0.0), spring)


def approximation_gap(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> dict:
    """The terms eq. 9 drops from eq. 8, each integrated [J].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].

    Returns
    -------
    dict
        ``"coulomb_load_cross"``: :math:`-\\frac{2}{r\\eta k_m^2}\\int\\mu\\tau_l\\,\\mathrm{sign}(\\dot q_m)`
        (:math:`\\mu = \\mu_t`, or :math:`\\mu_t + c_l|\\tau_l|/r` per sample, :func:`~seadesign.model.coulomb_level_nm`);
        ``"sign_squared"``: :math:`\\frac{\\mu_t^2}{k_m^2}\\int(\\mathrm{sign}^2(\\dot q_m) - 1)`;
        ``"coulomb_inertia"``: :math:`\\frac{2 I_m\\mu_t}{k_m^2}\\int\\ddot q_m\\,\\mathrm{sign}(\\dot q_m)`;
        ``"periodic_terms"``: :math:`\\int (2\\gamma_1\\alpha+2\\gamma_2) I_m \\ddot q_m /k_m^2\\ldots`,
        the discrete residue of the integrals that vanish over a period;
        ``"total"``: their sum, equal to ``energy_exact - energy_convex``.
    """
    from .model import motor_acceleration_rad_per_s2

    _check(traj, actuator)
    dt = traj.dt_s
    km2 = actuator.motor_constant_nm_per_sqrt_w**2
    r, im = actuator.gear_ratio, actuator.inertia_kg_m2
    mu = coulomb_level_nm(traj.torque_nm, actuator)  # μ_t, or μ_t + c_l|τ_l|/r per sample
    dq = motor_velocity_rad_per_s(traj, actuator, spring)
    ddq = motor_acceleration_rad_per_s2(traj, actuator, spring)
    sg = velocity_sign(dq, traj, actuator)
    out = {
        "coulomb_load_cross": float(-2 / (r * actuator.gear_efficiency * km2) * dt * np.sum(mu * traj.torque_nm * sg)),
        "sign_squared": float(dt / km2 * np.sum(mu**2 * (sg**2 - 1))),
        "coulomb_inertia": float(2 * im / km2 * dt * np.sum(mu * ddq * sg)),
    }
    total = energy_exact(traj, actuator, spring) - energy_convex(traj, actuator, spring)
    out["periodic_terms"] = float(total - sum(out.values()))
    out["total"] = float(total)
    return out


def electrical_energy_per_cycle(time_s, current_a, voltage_v, frequency_hz) -> np.ndarray:
    """Electrical energy :math:`\\int i_m v_s\\,dt` of each whole load cycle [J].

    Parameters
    ----------
    time_s, current_a, voltage_v : array_like
        Uniformly sampled log [s], [A], [V]; ``time_s`` strictly increasing, its steps
        equal to 1e-4 of their mean (else ``ValueError`` naming ``time_s``).
    frequency_hz : float
        Load frequency [Hz]; cycle ``k`` is ``[t0 + k/f, t0 + (k+1)/f)``.

    Returns
    -------
    ndarray
        Energy of each complete cycle [J] (Euler rule, as eq. 9).
    """
    t = as_array("time_s", time_s, min_length=2)
    i = as_array("current_a", current_a, min_length=2)
    v = as_array("voltage_v", voltage_v, min_length=2)
    same_length(time_s=t, current_a=i, voltage_v=v)
    f = as_positive("frequency_hz", frequency_hz)
    steps = np.diff(t)
    if np.any(steps <= 0):  # unsorted times would give negative cycle energies
        k = int(np.flatnonzero(steps <= 0)[0])
        raise ValueError(f"time_s must be strictly increasing; time_s[{k}]={t[k]!r}, time_s[{k + 1}]={t[k + 1]!r}")
    dt = float((t[-1] - t[0]) / (t.size - 1))
    if np.max(np.abs(steps - dt)) > 1e-4 * dt:  # the Euler rule with one dt needs uniform samples
        k = int(np.argmax(np.abs(steps - dt)))
        raise ValueError(f"time_s must be uniformly sampled; step {k} is {steps[k]!r} s, the mean step is {dt!r} s")
    cycle = np.floor((t - t[0]) * f + 1e-9).astype(int)
    if 1.0 / f < 2 * dt:
        raise ValueError(f"frequency_hz={f!r} gives cycles shorter than two samples (dt = {dt:.3g} s)")
    n_full = int(np.floor((t[-1] - t[0] + dt) * f + 1e-9))
    if n_full < 1:
        raise ValueError(f"the log ({t[-1] - t[0] + dt:.3g} s) holds no whole cycle at frequency_hz={f!r}")
    power = i * v
    return np.array([dt * power[cycle == k].sum() for k in range(n_full)])


def energy_exact_curve(traj: LoadTrajectory, actuator: ActuatorParams, compliances_rad_per_nm) -> np.ndarray:
    """:func:`energy_exact` of a linear spring at many compliances at once [J].

    Vectorised over the compliances (one matrix of samples × compliances), for
    grid searches and plots.

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    compliances_rad_per_nm : array_like
        Linear-spring compliances to evaluate [rad/(N·m)].
    """
    _check(traj, actuator)
    alpha = _compliance_grid(compliances_rad_per_nm)[None, :]
    r = actuator.gear_ratio
    dq = eq7_motor_velocity(traj.velocity_rad_per_s[:, None], traj.torque_rate_nm_per_s[:, None], alpha, r)
    ddq = motor_acceleration(traj.acceleration_rad_per_s2[:, None], traj.torque_accel_nm_per_s2[:, None], alpha, r)
    tau = eq1_torque_nm(ddq, dq, traj.torque_nm[:, None], actuator, standstill_threshold_rad_per_s(traj, actuator))
    return traj.dt_s * np.sum(electrical_power_w_kernel(tau, dq, actuator.motor_constant_nm_per_sqrt_w**2), axis=0)


def energy_convex_curve(traj: LoadTrajectory, actuator: ActuatorParams, compliances_rad_per_nm) -> np.ndarray:
    """:func:`energy_convex` of a linear spring at many compliances at once [J].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    compliances_rad_per_nm : array_like
        Linear-spring compliances to evaluate [rad/(N·m)].
    """
    _check(traj, actuator)
    c = energy_coefficients(traj, actuator)
    return c.dt_s * eq9_per_sample(c, _compliance_grid(compliances_rad_per_nm)[None, :]).sum(axis=0)
