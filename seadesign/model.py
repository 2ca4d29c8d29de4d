r"""Electromechanical model of the SEA (Sec. II-A.1, eqs. 1, 3, 5, 7, 8).

Each equation is written once, as an array *kernel* that broadcasts, so that a
trailing axis of designs (compliances, gear ratios, Monte Carlo draws) is
evaluated at once:

* :func:`eq7_motor_velocity` — :math:`\dot q_m = r(\dot q_l - \dot\tau_l\alpha_s)`,
  and its time derivative :func:`motor_acceleration`;
* :func:`eq1_torque_nm` — :math:`\tau_m = I_m\ddot q_m + b_m\dot q_m + \mu_t\,\mathrm{sign}(\dot q_m) - \tau_l/r`,
  with the package's one Coulomb sign convention, :func:`coulomb_sign` (and, beyond the
  paper, a gear efficiency :math:`\eta` and a load-dependent Coulomb level, :func:`coulomb_level_nm`);
* :func:`eq5_voltage_v` — eq. 5 solved for :math:`v_s`;
* :func:`electrical_power_w` — the integrand of eq. 8, :math:`i_m v_s = \tau_m^2/k_m^2 + \tau_m\dot q_m`.

Everything else calls these: the trajectory-level functions below, the
energies of :mod:`seadesign.energy`, the design core (:func:`seadesign.affine.motor_affine`
gives the parts of eqs. 7, 1 and 5 that are affine in the compliance, by
evaluating the same kernels), Monte Carlo and sweeps.

For a nonlinear spring the chain rule gives
:math:`\dot\delta_s = \alpha(\tau_l)\dot\tau_l` and
:math:`\ddot\delta_s = \alpha(\tau_l)\ddot\tau_l`, i.e. eq. 7 with the
compliance of the segment that holds each sample (the :math:`\alpha_{s,i}` of
eq. 9); the impulses of :math:`\ddot\delta_s` where the torque crosses a
breakpoint are neglected, as in the paper's nonlinear formulation. A sample
where :math:`\dot\tau_l = 0` takes the compliance of the segment that holds
its torque: its elongation rate is zero whatever that compliance, which is the
paper's rule :math:`\alpha_{s,i} = \alpha_{s,j}` (last sample with
:math:`\dot\tau_{s,j} \ne 0`) made automatic by indexing compliance by torque.
"""

from __future__ import annotations


import numpy as np

from ._checks import MAX_MAGNITUDE, as_bool
from .parameters import ActuatorParams
from .springs import as_spring
from .trajectories import LoadTrajectory

__all__ = [
    "inertial_work_j",
    "eq7_motor_velocity",
    "motor_acceleration",
    "coulomb_sign",
    "standstill_threshold_rad_per_s",
    "eq1_torque_nm",
    "coulomb_level_nm",
    "eq5_voltage_v",
    "electrical_power_w_kernel",
    "compliance_samples",
    "elongation_rad",
    "motor_position_rad",
    "motor_velocity_rad_per_s",
    "motor_acceleration_rad_per_s2",
    "motor_torque_nm",
    "velocity_sign",
    "motor_current_a",
    "supply_voltage_v",
    "electrical_power_w",
]


# ---------------------------------------------------------------------------- kernels (one per equation)
def _real(name, value):
    """A real, finite array (any shape) or a named error; the kernels' own input check."""
    if value is None or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a real number or array, got {type(value).__name__} {value!r}")
    arr = np.asarray(value)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{name} must be real numbers, got a {arr.dtype} array")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}" if arr.size == 1 else f"{name} must be finite")
    if arr.size and np.max(np.abs(arr)) > MAX_MAGNITUDE:
        raise ValueError(f"{name} must be at most {MAX_MAGNITUDE:g} in magnitude")
    return arr.astype(float, copy=False)


def _positive(name, value):
    arr = _real(name, value)
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be positive, got {value!r}")
    return arr


def _threshold(value):
    t = _real("threshold_rad_per_s", value)
    if np.any(t < 0):
        raise ValueError(f"threshold_rad_per_s must be non-negative, got {value!r}")
    return t


def _broadcast(**arrays):
    try:
        return np.broadcast_shapes(*(np.shape(a) for a in arrays.values()))
    except ValueError:
        shown = ", ".join(f"{k} {np.shape(a)}" for k, a in arrays.items())
        raise ValueError(f"array shapes do not broadcast: {shown}") from None


def _eq7(qd, td, alpha, r):
    return r * (qd - td * alpha)


def _eq1(ddq, dq, tau_l, actuator, threshold, friction, r):
    tau = actuator.inertia_kg_m2 * ddq + actuator.viscous_nm_s_per_rad * dq - tau_l / (r * actuator.gear_efficiency)
    if friction and (actuator.coulomb_nm or actuator.gear_load_coulomb_fraction):
        tau = tau + _coulomb_level(tau_l, actuator, r) * _sign(dq, threshold)
    return tau


def _coulomb_level(tau_l, actuator, r):
    if not actuator.gear_load_coulomb_fraction:
        return actuator.coulomb_nm
    return actuator.coulomb_nm + actuator.gear_load_coulomb_fraction * np.abs(tau_l) / r


def _sign(dq, threshold):
    return np.where(np.abs(dq) <= threshold, 0.0, np.sign(dq))


def _eq5(tau, dq, kt, rm):
    return rm * tau / kt + kt * dq


def _power(tau, dq, km2):
    return tau * tau / km2 + tau * dq


def eq7_motor_velocity(load_velocity_rad_per_s, torque_rate_nm_per_s, compliance_rad_per_nm, gear_ratio):
    r"""Eq. 7, motor velocity affine in the compliance [rad/s].

    Parameters
    ----------
    load_velocity_rad_per_s : array_like
        :math:`\dot q_l` [rad/s].
    torque_rate_nm_per_s : array_like
        :math:`\dot\tau_l` [N·m/s].
    compliance_rad_per_nm : array_like
        :math:`\alpha_s` of each sample [rad/(N·m)] (broadcasts: a trailing axis of designs).
    gear_ratio : float or array_like
        :math:`r` [-].

    Notes
    -----
    .. math:: \dot q_m(t) = r\,(\dot q_l(t) - \dot\tau_l(t)\,\alpha_s)

    Examples
    --------
    >>> float(eq7_motor_velocity(1.0, 10.0, 0.1, 50.0))  # the spring absorbs the whole motion
    0.0
    """
    qd = _real("load_velocity_rad_per_s", load_velocity_rad_per_s)
    td = _real("torque_rate_nm_per_s", torque_rate_nm_per_s)
    a = _real("compliance_rad_per_nm", compliance_rad_per_nm)
    r = _positive("gear_ratio", gear_ratio)
    _broadcast(load_velocity_rad_per_s=qd, torque_rate_nm_per_s=td, compliance_rad_per_nm=a, gear_ratio=r)
    return _eq7(qd, td, a, r)


def motor_acceleration(load_acceleration_rad_per_s2, torque_accel_nm_per_s2, compliance_rad_per_nm, gear_ratio):
    r"""Eq. 7 differentiated in time, :math:`\ddot q_m = r(\ddot q_l - \ddot\tau_l\alpha_s)` [rad/s²].

    Parameters
    ----------
    load_acceleration_rad_per_s2 : array_like
        :math:`\ddot q_l` [rad/s²].
    torque_accel_nm_per_s2 : array_like
        :math:`\ddot\tau_l` [N·m/s²].
    compliance_rad_per_nm : array_like
        :math:`\alpha_s` [rad/(N·m)].
    gear_ratio : float or array_like
        :math:`r` [-].
    """
    qdd = _real("load_acceleration_rad_per_s2", load_acceleration_rad_per_s2)
    tdd = _real("torque_accel_nm_per_s2", torque_accel_nm_per_s2)
    a = _real("compliance_rad_per_nm", compliance_rad_per_nm)
    r = _positive("gear_ratio", gear_ratio)
    _broadcast(load_acceleration_rad_per_s2=qdd, torque_accel_nm_per_s2=tdd, compliance_rad_per_nm=a, gear_ratio=r)
    return _eq7(qdd, tdd, a, r)


def standstill_threshold_rad_per_s(traj: LoadTrajectory, actuator: ActuatorParams) -> float:
    r"""Motor speed below which eq. 1 treats the motor as at rest [rad/s].

    :math:`10^{-9}\,r\max|\dot q_l|`: a motor velocity this small is the
    rounding noise of an exact standstill (e.g. eq. 7 at
    :math:`\alpha = A_q/A_\tau` for a sinusoid), so it gets the paper's
    :math:`\mathrm{sign}(0) = 0`.

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    """
    _check(traj, actuator)
    return 1e-9 * actuator.gear_ratio * (float(np.max(np.abs(traj.velocity_rad_per_s))) + 1e-300)


def coulomb_sign(motor_velocity_rad_per_s, threshold_rad_per_s: float) -> np.ndarray:
    r""":math:`\mathrm{sign}(\dot q_m)` of eq. 1, with :math:`|\dot q_m| \le` threshold as 0.

    The one place where the Coulomb sign convention of the package lives.

    Parameters
    ----------
    motor_velocity_rad_per_s : array_like
        Motor velocity [rad/s], any shape.
    threshold_rad_per_s : float
        Standstill threshold [rad/s] (:func:`standstill_threshold_rad_per_s`).
    """
    return _sign(_real("motor_velocity_rad_per_s", motor_velocity_rad_per_s), _threshold(threshold_rad_per_s))


def eq1_torque_nm(motor_acceleration_rad_per_s2, motor_velocity_rad_per_s, load_torque_nm, actuator: ActuatorParams,
                  threshold_rad_per_s: float = 0.0, friction: bool = True, gear_ratio=None) -> np.ndarray:
    r"""Eq. 1, the motor's equation of motion, on arrays [N·m].

    The single implementation of eq. 1 in the package. Arrays broadcast, so a
    trailing axis of designs (compliances, draws) is evaluated at once.

    Parameters
    ----------
    motor_acceleration_rad_per_s2, motor_velocity_rad_per_s : array_like
        :math:`\ddot q_m` [rad/s²] and :math:`\dot q_m` [rad/s].
    load_torque_nm : array_like
        :math:`\tau_l` [N·m].
    actuator : ActuatorParams
        :math:`I_m, b_m, \mu_t, r`, the gear efficiency :math:`\eta` and the load-dependent
        Coulomb fraction :math:`c_l` (both default to the paper's model, 1 and 0).
    threshold_rad_per_s : float, default 0
        Standstill threshold of :func:`coulomb_sign` [rad/s].
    friction : bool, default True
        Include the Coulomb term (``False``: friction neglected, Sec. II-B.4, including
        the load-dependent part :math:`c_l`).
    gear_ratio : float or array_like, optional
        :math:`r` instead of the actuator's (an array broadcasts: a sweep of ratios).

    Notes
    -----
    .. math:: \tau_m = I_m\ddot q_m + b_m\dot q_m + \big(\mu_t + c_l|\tau_l|/r\big)\,\mathrm{sign}(\dot q_m)
              - \tau_l/(r\eta)

    The paper's eq. 1 is :math:`\eta = 1, c_l = 0`. A constant :math:`\eta` keeps the
    torque affine in the compliance (the program stays convex); :math:`c_l` is a Coulomb
    friction whose level varies with the known load torque, convex-approximated like
    :math:`\mu_t` in eq. 9 (see :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`
    for the direction-dependent efficiency it represents).

    Examples
    --------
    >>> act = ActuatorParams.table_i()
    >>> round(float(eq1_torque_nm(0.0, 0.0, 5.0, act)), 6)  # holding 5 N·m through r = 50
    -0.1
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    friction = as_bool("friction", friction)
    ddq = _real("motor_acceleration_rad_per_s2", motor_acceleration_rad_per_s2)
    dq = _real("motor_velocity_rad_per_s", motor_velocity_rad_per_s)
    tau_l = _real("load_torque_nm", load_torque_nm)
    r = actuator.gear_ratio if gear_ratio is None else _positive("gear_ratio", gear_ratio)
    _broadcast(motor_acceleration_rad_per_s2=ddq, motor_velocity_rad_per_s=dq, load_torque_nm=tau_l, gear_ratio=r)
    return _eq1(ddq, dq, tau_l, actuator, _threshold(threshold_rad_per_s), friction, r)


def coulomb_level_nm(load_torque_nm, actuator: ActuatorParams):
    r"""Coulomb friction level of eq. 1 at each sample, :math:`\mu_i = \mu_t + c_l|\tau_{l,i}|/r` [N·m].

    A float :math:`\mu_t` when :math:`c_l = 0` (the paper's constant friction), an array otherwise.

    Parameters
    ----------
    load_torque_nm : array_like
        :math:`\tau_l` [N·m].
    actuator : ActuatorParams
        :math:`\mu_t`, :math:`c_l` (``gear_load_coulomb_fraction``) and :math:`r`.
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    return _coulomb_level(_real("load_torque_nm", load_torque_nm), actuator, actuator.gear_ratio)


def eq5_voltage_v(torque_nm, motor_velocity_rad_per_s, torque_constant_nm_per_a, resistance_ohm) -> np.ndarray:
    r"""Eq. 5 solved for the supply voltage, :math:`v_s = R_m\tau_m/k_t + k_t\dot q_m` [V].

    Parameters
    ----------
    torque_nm, motor_velocity_rad_per_s : array_like
        :math:`\tau_m` [N·m], :math:`\dot q_m` [rad/s] (broadcast).
    torque_constant_nm_per_a, resistance_ohm : float or array_like
        :math:`k_t` [N·m/A], :math:`R_m` [Ω].

    Notes
    -----
    Eq. 5, :math:`\tau_m = v_s k_t/R_m - \dot q_m k_t^2/R_m`, with the
    inductance neglected as in the paper.
    """
    tau = _real("torque_nm", torque_nm)
    dq = _real("motor_velocity_rad_per_s", motor_velocity_rad_per_s)
    kt = _positive("torque_constant_nm_per_a", torque_constant_nm_per_a)
    rm = _positive("resistance_ohm", resistance_ohm)
    _broadcast(torque_nm=tau, motor_velocity_rad_per_s=dq, torque_constant_nm_per_a=kt, resistance_ohm=rm)
    return _eq5(tau, dq, kt, rm)


def electrical_power_w_kernel(torque_nm, motor_velocity_rad_per_s, motor_constant_sq):
    r"""The integrand of eq. 8, :math:`i_m v_s = \tau_m^2/k_m^2 + \tau_m\dot q_m` [W].

    Parameters
    ----------
    torque_nm, motor_velocity_rad_per_s : array_like
        :math:`\tau_m` [N·m] and :math:`\dot q_m` [rad/s].
    motor_constant_sq : float or array_like
        :math:`k_m^2 = k_t^2/R_m` [N²·m²/W].
    """
    tau = _real("torque_nm", torque_nm)
    dq = _real("motor_velocity_rad_per_s", motor_velocity_rad_per_s)
    km2 = _positive("motor_constant_sq", motor_constant_sq)
    _broadcast(torque_nm=tau, motor_velocity_rad_per_s=dq, motor_constant_sq=km2)
    return _power(tau, dq, km2)


# ---------------------------------------------------------------------------- trajectory-level functions
def _check(traj, actuator, need_actuator: bool = True):
    if not isinstance(traj, LoadTrajectory):
        raise TypeError(f"traj must be a LoadTrajectory, got {type(traj).__name__}")
    if (need_actuator or actuator is not None) and not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")


def compliance_samples(traj: LoadTrajectory, spring) -> np.ndarray:
    """Compliance :math:`\\alpha_{s,i}` at each sample's load torque [rad/(N·m)].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    """
    _check(traj, None, need_actuator=False)
    return as_spring(spring).compliance_at(traj.torque_nm)


def elongation_rad(traj: LoadTrajectory, spring) -> np.ndarray:
    """Spring elongation :math:`\\delta_s = f^{-1}(\\tau_l)` [rad] (eq. 3).

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    """
    _check(traj, None, need_actuator=False)
    return as_spring(spring).elongation_rad(traj.torque_nm)


def motor_position_rad(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> np.ndarray:
    """Motor position :math:`q_m = r(q_l - \\delta_s)` [rad], from :math:`\\delta_s := q_l - q_m/r`.

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    """
    _check(traj, actuator)
    return actuator.gear_ratio * (traj.position_rad - elongation_rad(traj, spring))


def motor_velocity_rad_per_s(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> np.ndarray:
    r"""Motor velocity, affine in compliance (eq. 7, :func:`eq7_motor_velocity`) [rad/s].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].

    Examples
    --------
    >>> traj = LoadTrajectory.sinusoid(2.0)
    >>> v = motor_velocity_rad_per_s(traj, ActuatorParams.table_i(), 0.008)  # α = 0.04/5: the motor rests
    >>> bool(abs(v).max() < 1e-9)
    True
    """
    _check(traj, actuator)
    return _eq7(traj.velocity_rad_per_s, traj.torque_rate_nm_per_s, compliance_samples(traj, spring), actuator.gear_ratio)


def motor_acceleration_rad_per_s2(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> np.ndarray:
    """Motor acceleration :math:`\\ddot q_m = r(\\ddot q_l - \\ddot\\tau_l\\alpha_s)` [rad/s²].

    For a :class:`~seadesign.springs_continuous.ContinuousSpring` also
    :math:`-r\\alpha'(\\tau_l)\\dot\\tau_l^2` (its compliance varies continuously with torque).

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    """
    _check(traj, actuator)
    return _acceleration(traj, spring, compliance_samples(traj, spring), actuator.gear_ratio)


def _acceleration(traj, spring, alpha, r):
    r"""Eq. 7 differentiated, plus :math:`-r\alpha'(\tau_l)\dot\tau_l^2` for a spring that offers its slope.

    A :class:`~seadesign.springs_continuous.ContinuousSpring` has a finite :math:`\alpha'`
    (``compliance_slope_at``); the linear and eq. 10's springs do not offer one (their term is zero
    or impulsive, neglected as in the paper).
    """
    ddq = _eq7(traj.acceleration_rad_per_s2, traj.torque_accel_nm_per_s2, alpha, r)
    slope = getattr(spring, "compliance_slope_at", None)
    if slope is not None:
        ddq = ddq + _eq7(0.0, traj.torque_rate_nm_per_s ** 2, slope(traj.torque_nm), r)
    return ddq


def velocity_sign(dq, traj: LoadTrajectory, actuator: ActuatorParams) -> np.ndarray:
    r""":math:`\mathrm{sign}(\dot q_m)` with round-off treated as standstill.

    :func:`coulomb_sign` with the threshold :func:`standstill_threshold_rad_per_s`.

    Parameters
    ----------
    dq : array_like
        Motor velocity [rad/s], one per sample of ``traj`` (shape ``(n,)`` or ``(n, k)``).
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample (sets the threshold).
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    """
    dq = _real("dq", dq)
    _check(traj, actuator)
    if np.ndim(dq) == 0 or np.shape(dq)[0] != traj.n_samples:
        raise ValueError(f"dq must hold one motor velocity per sample of traj ({traj.n_samples}), got shape "
                         f"{np.shape(dq)}")
    return _sign(dq, standstill_threshold_rad_per_s(traj, actuator))


def motor_torque_nm(traj: LoadTrajectory, actuator: ActuatorParams, spring, friction: bool = True) -> np.ndarray:
    r"""Electromagnetic motor torque from the equation of motion (eq. 1, :func:`eq1_torque_nm`) [N·m].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    friction : bool, default True
        Include the transmission's Coulomb friction :math:`\mu_t\,\mathrm{sign}(\dot q_m)`.
        ``False`` gives the friction-neglected torque used for convex torque
        and voltage constraints (Sec. II-B.4).

    Notes
    -----
    .. math:: \tau_m = I_m\ddot q_m + b_m\dot q_m + \mu_t\,\mathrm{sign}(\dot q_m) - \tau_l/r

    with :math:`\mathrm{sign}(0) = 0`.
    """
    return _motor_state(traj, actuator, spring, friction)[1]


def _motor_state(traj, actuator, spring, friction):
    """``(q̇_m, τ_m)`` at the spring's compliances: eq. 7 and eq. 1 evaluated once for the functions below."""
    _check(traj, actuator)
    alpha = compliance_samples(traj, spring)
    r = actuator.gear_ratio
    friction = as_bool("friction", friction)
    dq = _eq7(traj.velocity_rad_per_s, traj.torque_rate_nm_per_s, alpha, r)
    ddq = _acceleration(traj, spring, alpha, r)
    return dq, _eq1(ddq, dq, traj.torque_nm, actuator, standstill_threshold_rad_per_s(traj, actuator), friction, r)


def motor_current_a(traj: LoadTrajectory, actuator: ActuatorParams, spring, friction: bool = True) -> np.ndarray:
    """q-axis motor current :math:`i_m = \\tau_m/k_t` [A].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    friction : bool, default True
        Include the Coulomb term :math:`\\mu_t\\,\\mathrm{sign}(\\dot q_m)` of eq. 1, as in
        :func:`motor_torque_nm`.
    """
    return motor_torque_nm(traj, actuator, spring, friction) / actuator.torque_constant_nm_per_a


def supply_voltage_v(traj: LoadTrajectory, actuator: ActuatorParams, spring, friction: bool = True) -> np.ndarray:
    """Supply voltage from eq. 5 (:func:`eq5_voltage_v`, inductance neglected) [V].

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    friction : bool, default True
        Include the Coulomb term :math:`\\mu_t\\,\\mathrm{sign}(\\dot q_m)` of eq. 1, as in
        :func:`motor_torque_nm`.
    """
    dq, tau = _motor_state(traj, actuator, spring, friction)
    return _eq5(tau, dq, actuator.torque_constant_nm_per_a, actuator.resistance_ohm)


def electrical_power_w(traj: LoadTrajectory, actuator: ActuatorParams, spring, friction: bool = True) -> np.ndarray:
    """Electrical power :math:`i_m v_s = \\tau_m^2/k_m^2 + \\tau_m\\dot q_m` [W] (:func:`electrical_power_w_kernel`).

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    friction : bool, default True
        Include the Coulomb term :math:`\\mu_t\\,\\mathrm{sign}(\\dot q_m)` of eq. 1, as in
        :func:`motor_torque_nm`.
    """
    dq, tau = _motor_state(traj, actuator, spring, friction)
    return _power(tau, dq, actuator.motor_constant_nm_per_sqrt_w ** 2)


def inertial_work_j(traj: LoadTrajectory, actuator: ActuatorParams, spring) -> float:
    r"""Net work of the rotor inertia over the trajectory, :math:`\Delta t\sum_i J_m\ddot q_{m,i}\dot q_{m,i}` [J].

    Zero for every periodic motion whose acceleration is the derivative of its velocity (a linear
    spring on a periodic reading, to rounding): the kinetic energy returns to its start. Not zero
    for eq. 10's spring, whose motor velocity jumps where the torque crosses a breakpoint: the
    per-sample model (:func:`motor_acceleration_rad_per_s2`) neglects the jumps' impulses, so its
    eq. 8 holds this much work that no real rotor gives back (or takes) over the cycle.

    Parameters
    ----------
    traj : LoadTrajectory
        Load trajectory: joint position, torque and their derivatives per sample.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    spring : LinearSpring, PiecewiseLinearSpring or float
        Series spring, or a linear spring's compliance [rad/(N·m)].
    """
    _check(traj, actuator)
    alpha = compliance_samples(traj, spring)
    r = actuator.gear_ratio
    dq = _eq7(traj.velocity_rad_per_s, traj.torque_rate_nm_per_s, alpha, r)
    ddq = _acceleration(traj, spring, alpha, r)
    return traj.dt_s * actuator.inertia_kg_m2 * float(np.sum(ddq * dq))


# the affine parts live in seadesign.affine (they evaluate the kernels above); importable from here as before
from .affine import CHANNELS, Affine, MotorAffine, affine_rows, motor_affine  # noqa: E402,F401
