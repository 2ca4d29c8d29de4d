""":func:`~seadesign.design.design_spring`: the orchestrator over the objective and constraint types.

The path of a call: :func:`~seadesign.design.problem.as_tasks` and
:func:`~seadesign.design.objectives.parse_objective` read the arguments;
:func:`~seadesign.design.build_constraints` turns the keyword limits into constraint objects
(``CONSTRAINT_KEYWORDS``); the checked arguments become a
:class:`~seadesign.design.solvers.Request`, and :func:`~seadesign.design.solvers.dispatch`
hands it to the first solver of the table ``SOLVERS`` that declares it covers it (the true
model, the one-pass paths, the exact linear and separable solvers, the CVXPY program); every
solver checks its design against every constraint before it is returned;
:class:`~seadesign.design.report.SpringDesign` reports lazily.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .._checks import as_float, as_int, as_nonnegative, as_positive
from ..parameters import ActuatorParams
from ..springs import LinearSpring, as_spring
from .constraints import ElongationLimit, PowerBound, StiffnessRatioLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .drive_limits import CurrentLimit, InductiveVoltageLimit, RmsCurrentLimit, winding_temperature_limit
from .objectives import parse_objective
from .problem import DesignProblem, as_tasks, compliance_bounds, normalised, resolve_breakpoints
from .solvers import Request, dispatch
from .report import FEASIBILITY_RTOL, SpringDesign, constraint_table

__all__ = ["design_spring", "constraint_values", "build_constraints", "CONSTRAINT_KEYWORDS", "MAX_SEGMENTS"]

#: Largest number of spring segments (the CVXPY program holds a samples × segments structure).
MAX_SEGMENTS = 10_000


def _velocity(actuator, value, velocity_norm="peak"):
    v = actuator.max_velocity_rad_per_s if value is True else as_positive("max_velocity_rad_per_s", value)
    if velocity_norm in ("peak", math.inf):
        p = math.inf
    elif velocity_norm == "rms":
        p = 2.0
    else:
        if isinstance(velocity_norm, str):
            raise ValueError(f"velocity_norm must be 'peak', 'rms' or a number >= 1, got {velocity_norm!r}")
        p = as_float("velocity_norm", velocity_norm)
        if p < 1:
            raise ValueError(f"velocity_norm must be 'peak', 'rms' or a number >= 1, got {velocity_norm!r}")
    return VelocityLimit(v, p)


def _power(actuator, value, power_bound_beta=None):
    beta = None if power_bound_beta is None else as_positive("power_bound_beta", power_bound_beta)
    return PowerBound(as_positive("max_power_w", value), beta)


def _voltage(actuator, value, winding_inductance_h=None):
    v = actuator.voltage_v if value is True else as_positive("max_voltage_v", value)
    if winding_inductance_h is None or as_nonnegative("winding_inductance_h", winding_inductance_h) == 0:
        return VoltageLimit(v)
    return InductiveVoltageLimit(v, as_positive("winding_inductance_h", winding_inductance_h))


def _current(actuator, value):
    if value is True:
        raise TypeError("max_current_a must be a number [A] (ActuatorParams holds no peak-current rating), got True")
    return CurrentLimit(as_positive("max_current_a", value))


def _rms_current(actuator, value):
    i = (actuator.continuous_torque_nm / actuator.torque_constant_nm_per_a if value is True
         else as_positive("max_rms_current_a", value))
    return RmsCurrentLimit(i)


#: Keyword of :func:`design_spring` → builder of its constraint (``True`` takes the actuator's rating).
def _temperature(actuator, value, thermal=None):
    if value is True:
        raise TypeError("max_winding_temperature_c must be a number [°C], got True")
    return winding_temperature_limit(value, actuator, thermal)


CONSTRAINT_KEYWORDS = {
    "max_power_w": _power,
    "max_velocity_rad_per_s": _velocity,
    "max_elongation_rad": lambda act, v: ElongationLimit(as_positive("max_elongation_rad", v)),
    "max_torque_nm": lambda act, v: TorqueLimit(act.continuous_torque_nm if v is True else as_positive("max_torque_nm", v)),
    "max_voltage_v": _voltage,
    "max_current_a": _current,
    "max_rms_current_a": _rms_current,
    "max_winding_temperature_c": _temperature,
    "max_stiffness_ratio": lambda act, v: StiffnessRatioLimit(v),
}
_MODIFIERS = {"max_velocity_rad_per_s": "velocity_norm", "max_power_w": "power_bound_beta",
              "max_voltage_v": "winding_inductance_h", "max_winding_temperature_c": "thermal"}
_KNOWN_LIMITS = frozenset(CONSTRAINT_KEYWORDS) | frozenset(_MODIFIERS.values())


def build_constraints(actuator: ActuatorParams, **limits) -> list:
    """Constraint objects from :func:`design_spring`'s keyword limits (``None`` or ``False``: no constraint).

    Parameters
    ----------
    actuator : ActuatorParams
        Gives the ratings that ``True`` stands for.
    **limits
        ``max_velocity_rad_per_s``, ``velocity_norm``, ``max_elongation_rad``,
        ``max_torque_nm``, ``max_voltage_v``, ``winding_inductance_h``, ``max_power_w``,
        ``power_bound_beta``, ``max_current_a``, ``max_rms_current_a``, ``max_winding_temperature_c``, ``thermal``.
    """
    unknown = limits.keys() - _KNOWN_LIMITS
    if unknown:
        raise TypeError(f"unknown limit(s) {sorted(unknown)}; known: {sorted(CONSTRAINT_KEYWORDS)}")
    _check_modifiers(limits)
    out = []
    for key, build in CONSTRAINT_KEYWORDS.items():
        value = limits.get(key)
        if value is None or value is False:
            continue
        if key == "max_elongation_rad" and value is True:
            raise TypeError("max_elongation_rad must be a number [rad], got True")
        extra = {} if key not in _MODIFIERS else {_MODIFIERS[key]: limits.get(_MODIFIERS[key],
                                                                             "peak" if key == "max_velocity_rad_per_s" else None)}
        out.append(build(actuator, value, **extra))
    return out


def _check_modifiers(limits) -> None:
    """Every modifier checked whether or not its limit is set (a bad value is never silently unused)."""
    from ..parameters import ThermalParams

    norm = limits.get("velocity_norm", "peak")
    if norm not in ("peak", "rms", math.inf):
        if isinstance(norm, str):
            raise ValueError(f"velocity_norm must be 'peak', 'rms' or a number >= 1, got {norm!r}")
        if as_float("velocity_norm", norm) < 1:
            raise ValueError(f"velocity_norm must be 'peak', 'rms' or a number >= 1, got {norm!r}")
    if limits.get("winding_inductance_h") is not None:
        as_nonnegative("winding_inductance_h", limits["winding_inductance_h"])
    if limits.get("power_bound_beta") is not None:
        as_positive("power_bound_beta", limits["power_bound_beta"])
    th = limits.get("thermal")
    if th is not None and not isinstance(th, ThermalParams):
        raise TypeError(f"thermal must be a ThermalParams, got {type(th).__name__} {th!r}")


def _scales(compliance_tolerance) -> list:
    if type(compliance_tolerance) is float and compliance_tolerance == 0.0:
        return [1.0]
    tol = as_nonnegative("compliance_tolerance", compliance_tolerance)
    if tol >= 1:
        raise ValueError(f"compliance_tolerance must be below 1, got {tol!r}")
    return [1.0] if tol == 0 else [1.0 - tol, 1.0 + tol]


def design_spring(
    traj,
    actuator: ActuatorParams,
    objective="energy",
    segments: int = 1,
    *,
    weights: Sequence[float] | None = None,
    breakpoints_nm=None,
    max_velocity_rad_per_s=None,
    velocity_norm="peak",
    max_elongation_rad: float | None = None,
    max_torque_nm=None,
    max_voltage_v=None,
    max_power_w: float | None = None,
    power_bound_beta: float | None = None,
    max_current_a: float | None = None,
    max_rms_current_a=None,
    max_winding_temperature_c: float | None = None,
    thermal=None,
    winding_inductance_h: float | None = None,
    max_stiffness_ratio: float | None = None,
    min_compliance_rad_per_nm: float | None = None,
    max_compliance_rad_per_nm: float | None = None,
    compliance_tolerance: float = 0.0,
    aggregate: str = "sum",
    method: str = "auto",
    solver: str | None = None,
    model: str = "convex",
    knots=None,
) -> SpringDesign:
    """Globally optimal series spring for one or several load trajectories.

    Call forms::

        design_spring(traj, actuator)                          # linear spring, eq. 9, exact solver
        design_spring(traj, actuator, "rms_velocity")          # minimise RMS motor velocity (eq. 7)
        design_spring(traj, actuator, segments=20)             # nonlinear spring (eq. 10)
        design_spring([walk, stairs], actuator, weights=[0.8, 0.2], max_velocity_rad_per_s=True)
        design_spring(traj, actuator, {"energy": 1.0, "rms_velocity": 1e-3})
        design_spring(traj, actuator, model="true", max_voltage_v=True)  # eq. 8, limits with friction kept

    Parameters
    ----------
    traj : LoadTrajectory, Task, or sequence of them
        The task(s). With several, the objective is their weighted mean (the weights are
        normalised to sum to 1, as a share of the cycles) and every constraint holds for every task.
    actuator : ActuatorParams
        Motor and transmission (a :class:`Task` may carry its own).
    objective : str, tuple or dict, default "energy"
        ``"energy"`` (eq. 9), ``"energy_frictionless"`` (eq. 9 with
        :math:`\\mu_t = 0`), ``"rms_velocity"``, ``"peak_velocity"``,
        ``("velocity_norm", p)`` (normalised p-norm of eq. 7), or a dict of
        these to non-negative weights (a weighted sum).
    segments : int, default 1
        1 for a linear spring; ``m > 1`` for a piecewise-linear spring with
        ``m`` torque segments.
    weights : sequence of float, optional
        Task weights (overrides those of :class:`Task` objects), normalised to sum to 1 for ``aggregate="sum"``.
    breakpoints_nm : array_like, optional
        Torque breakpoints of the segments (``segments + 1`` increasing
        values); equal widths over the torque range and zero by default.
    max_velocity_rad_per_s : float or True, optional
        Bound on the ``velocity_norm`` of motor velocity [rad/s]; ``True``
        uses the actuator's maximum velocity; ``None``/``False``: none.
    velocity_norm : "peak", "rms" or float, default "peak"
        Which norm of motor velocity the bound applies to.
    max_elongation_rad : float, optional
        Bound on :math:`|\\delta_s|` [rad] (the paper's bench: 15° = 0.2618 rad).
    max_torque_nm : float or True, optional
        Bound on :math:`|\\tau_m|` [N·m] with the transmission's Coulomb friction
        *neglected* (Sec. II-B.4: with it the constraint is not convex);
        ``True`` uses the continuous torque rating; ``None``/``False``: none.
    max_voltage_v : float or True, optional
        Bound on :math:`|v_s|` from eq. 5 [V], friction neglected (the DC
        motor speed–torque line: affine in the compliance, hence convex);
        ``True`` uses the supply voltage; ``None``/``False``: none.
    max_power_w : float, optional
        Bound on the peak electrical power [W] through the convex upper
        bound :math:`i v \\le (1/k_m^2 + \\beta/2)\\tau_m^2 + \\dot q_m^2/(2\\beta)`
        (AM–GM, friction neglected): a spring that meets it meets the true
        peak power bound (conservative).
    power_bound_beta : float, optional
        The :math:`\\beta` of that bound [rad/(s·N·m)]; default: ratio of RMS motor velocity
        to RMS motor torque of a rigid actuator.
    max_current_a : float, optional
        Driver peak current, :math:`\\max|\\tau_m/k_t|` [A], Coulomb friction neglected
        (:class:`~seadesign.design.drive_limits.CurrentLimit`).
    max_rms_current_a : float or True, optional
        Thermal limit, RMS of :math:`\\tau_m/k_t` [A], Coulomb friction neglected: a convex
        2-norm (:class:`~seadesign.design.drive_limits.RmsCurrentLimit`); ``True`` uses the
        continuous current :math:`\\tau_{cont}/k_t`.
    max_winding_temperature_c : float, optional
        Bound on the steady winding temperature of eq. 6 [°C] with the thermal network ``thermal``:
        exactly a bound on the RMS current
        (:class:`~seadesign.design.drive_limits.WindingTemperatureLimit`; friction neglected for
        ``model="convex"``, kept for ``model="true"``). The constraint table reports the temperature.
    thermal : ThermalParams, optional
        The winding's thermal network for ``max_winding_temperature_c``.
    winding_inductance_h : float, optional
        With ``max_voltage_v``: include :math:`L\\,di_m/dt` in the supply voltage [H], by a
        spectral derivative of the periodic current
        (:class:`~seadesign.design.drive_limits.InductiveVoltageLimit`).
    max_stiffness_ratio : float, optional
        A nonlinear spring's stiffness may change by at most this factor :math:`\\rho \\ge 1` between
        neighbouring segments (:class:`~seadesign.design.constraints.StiffnessRatioLimit`, linear
        in the compliances; stated by the CVXPY program). Every linear spring meets it.
    min_compliance_rad_per_nm, max_compliance_rad_per_nm : float, optional
        Bounds on every compliance [rad/(N·m)]. The lower one by default (None): 0 for a linear
        spring, ``NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM`` (1e-6, a stiffness of 1e6 N·m/rad) for a
        nonlinear one, so that every segment's torque–deflection line inverts; no upper one.
    compliance_tolerance : float, default 0
        Relative manufacturing tolerance ``x``: every constraint must hold
        for the compliance scaled by ``1 - x`` and ``1 + x``, and the
        objective is evaluated at both ends (robust design).
    aggregate : {"sum", "max"}, default "sum"
        How task (and tolerance) objectives combine: weighted sum
        (expected energy) or weighted maximum (worst case; still convex).
    method : {"auto", "exact", "cvxpy"}
        ``"exact"``: the exact solver of a linear spring
        (:mod:`~seadesign.design.exact`) or, for ``segments > 1``, the
        decomposition solver (:mod:`~seadesign.design.separable`), which covers
        energy objectives with ``aggregate="sum"`` and every constraint but the
        power bound, the voltage bound with inductance and velocity norms other
        than the peak and the RMS; ``"cvxpy"``: the CVXPY program
        (:mod:`~seadesign.design.convex`); ``"auto"``: exact where it applies.
        One task without a tolerance, an eq. 9 objective and peak velocity, torque,
        voltage and elongation limits take a one-pass path to the same exact answer
        (:mod:`~seadesign.design.linear`, :mod:`~seadesign.design.piecewise`), from
        sums cached on the trajectory (:mod:`~seadesign.design.segmentation`).
    solver : str, optional
        CVXPY solver name for ``method="cvxpy"``. By default a nonlinear spring whose program is a
        QP (eq. 9, ``aggregate="sum"``, peak and elongation limits) is handed to Clarabel directly
        (:mod:`~seadesign.design.qp`), everything else goes through the CVXPY program with
        ``"CLARABEL"`` (an interior-point solver accurate to ~1e-8); naming a solver, e.g.
        ``"CLARABEL"``, always takes the CVXPY program.
    model : {"convex", "true"}, default "convex"
        ``"convex"``: the paper's method, eq. 9 and the limits with Coulomb friction neglected
        (a convex program). ``"true"``: what the user pays, eq. 8 with the Coulomb sign kept
        and every limit with friction kept (eq. 1's Coulomb term, the direction-dependent gear
        exactly), minimised exactly for a linear spring by
        :mod:`~seadesign.design.true_model` (peak velocity, RMS velocity, elongation, torque,
        peak and RMS current, voltage without inductance; several tasks, weights and
        tolerances; ``objective="energy"``), and for eq. 10's nonlinear spring (``segments > 1``)
        by :mod:`~seadesign.design.true_segments` (peak velocity, torque, current, voltage
        without inductance, elongation, RMS current and velocity, winding temperature), which
        returns its best spring with a certified lower bound on the optimum (the result's
        ``certificate``, a :class:`~seadesign.design.true_segments.SegmentCertificate`;
        ``status`` ``"optimal"`` when the gap is at rounding level, else ``"bounded"``).
        Either way the result reports both energies and every limit with friction kept
        (:attr:`SpringDesign.limits_with_friction`).
    knots : int or array_like, optional
        A spring whose compliance is continuous in torque
        (:class:`~seadesign.springs_continuous.ContinuousSpring`, hat functions on these torque
        knots [N·m], or this many equally spaced over the tasks' torque range), its motor
        acceleration with the :math:`\\alpha'(\\tau)\\dot\\tau^2` term: ``model="convex"`` minimises
        eq. 9 with that term exactly (a QP, :mod:`~seadesign.design.continuous`), ``model="true"``
        improves eq. 8 from there under the limits with friction kept, a local improvement without a
        certificate (:mod:`~seadesign.design.continuous_true`). Not with ``segments > 1``.

    Returns
    -------
    SpringDesign
        Checked against every constraint it was given (to
        ``seadesign.design.report.FEASIBILITY_RTOL``) before it is returned.

    Raises
    ------
    InfeasibleDesignError
        No spring satisfies the constraints; names those in conflict.
    SolverError
        The solver did not reach an optimal point that meets the constraints.

    Examples
    --------
    >>> import math, seadesign as sd
    >>> d = design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(),
    ...                   max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15))
    >>> round(1e3 * d.compliance_rad_per_nm, 2)  # mrad/(N·m): A_q/A_tau, the motor rests
    8.0
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    tasks = as_tasks(traj, weights)
    obj = parse_objective(objective)
    if aggregate == "sum":  # a weight is a task's share of the cycles: energies are a weighted mean per cycle
        tasks = normalised(tasks)
    segments = as_int("segments", segments, minimum=1)
    if segments > MAX_SEGMENTS:
        raise ValueError(f"segments must be at most {MAX_SEGMENTS}, got {segments}")
    if solver is not None:
        import cvxpy as cp

        if not isinstance(solver, str) or solver.upper() not in cp.installed_solvers():
            raise ValueError(f"solver must be one of the installed CVXPY solvers {cp.installed_solvers()}, "
                             f"got {solver!r}")
    if method not in ("auto", "exact", "cvxpy"):
        raise ValueError(f"method must be 'auto', 'exact' or 'cvxpy', got {method!r}")
    if aggregate not in ("sum", "max"):
        raise ValueError(f"aggregate must be 'sum' or 'max', got {aggregate!r}")
    lower, upper = compliance_bounds(min_compliance_rad_per_nm, max_compliance_rad_per_nm, segments)
    scales = _scales(compliance_tolerance)
    breakpoints = resolve_breakpoints(tasks, segments, breakpoints_nm)
    cons = build_constraints(actuator, max_velocity_rad_per_s=max_velocity_rad_per_s, velocity_norm=velocity_norm,
                             max_elongation_rad=max_elongation_rad, max_torque_nm=max_torque_nm,
                             max_voltage_v=max_voltage_v, max_power_w=max_power_w, power_bound_beta=power_bound_beta,
                             max_current_a=max_current_a, max_rms_current_a=max_rms_current_a,
                             max_winding_temperature_c=max_winding_temperature_c, thermal=thermal,
                             winding_inductance_h=winding_inductance_h,
                             # every linear spring meets a neighbour-stiffness bound (it is checked all the same)
                             max_stiffness_ratio=max_stiffness_ratio if segments > 1 else None)
    if max_stiffness_ratio is not None and segments == 1:
        StiffnessRatioLimit(max_stiffness_ratio)  # checked (a number >= 1) though a linear spring meets it
    from ..plausibility import check_limits

    check_limits(actuator, max_elongation_rad=max_elongation_rad, max_velocity_rad_per_s=max_velocity_rad_per_s,
                 max_voltage_v=max_voltage_v, max_torque_nm=max_torque_nm, stacklevel=3)  # "15 rad: degrees?"
    if model not in ("convex", "true"):
        raise ValueError(f"model must be 'convex' (eq. 9, the paper's stand-in) or 'true' (eq. 8, limits with "
                         f"friction kept), got {model!r}")
    if model == "true" and (method == "cvxpy" or solver is not None):
        raise ValueError("model='true' is not a convex program: method='cvxpy' and solver do not apply to it")
    return dispatch(Request(tasks, actuator, obj, cons, segments, breakpoints, scales, aggregate, lower, upper,
                            method, solver, model, {} if knots is None else {"knots": knots}))


def constraint_values(spring, traj, actuator: ActuatorParams, *, max_velocity_rad_per_s=None, velocity_norm="peak",
                      max_elongation_rad=None, max_torque_nm=None, max_voltage_v=None, max_power_w=None,
                      power_bound_beta=None, max_current_a=None, max_rms_current_a=None,
                      max_winding_temperature_c=None, thermal=None, winding_inductance_h=None,
                      compliance_tolerance: float = 0.0) -> dict:
    """Every constraint of :func:`design_spring` evaluated on a given spring, worst task.

    Parameters
    ----------
    spring : LinearSpring, PiecewiseLinearSpring or float
        The spring to check (a bare number is a linear compliance [rad/(N·m)]).
    traj : LoadTrajectory, Task or sequence of them
        The task(s); each constraint is evaluated on the worst.
    actuator : ActuatorParams
        Motor and transmission.
    max_velocity_rad_per_s : float or True, optional
        Bound on the ``velocity_norm`` of motor velocity [rad/s]; ``True``: the actuator's maximum velocity.
    velocity_norm : "peak", "rms" or float, default "peak"
        Which norm of motor velocity ``max_velocity_rad_per_s`` bounds.
    max_elongation_rad : float, optional
        Bound on the spring elongation :math:`|\\delta_s|` [rad].
    max_torque_nm : float or True, optional
        Bound on the friction-neglected motor torque :math:`|\\tau_m|` [N·m]; ``True``: the continuous rating.
    max_voltage_v : float or True, optional
        Bound on the friction-neglected supply voltage :math:`|v_s|` (eq. 5) [V]; ``True``: the supply voltage.
    max_power_w : float, optional
        Bound on the convex upper bound of peak electrical power [W] (as for :func:`design_spring`).
    power_bound_beta : float, optional
        The :math:`\\beta` of that power bound [rad/(s·N·m)]; default as for :func:`design_spring`.
    max_current_a, max_rms_current_a : float or True, optional
        Bounds on the peak and RMS motor current [A], friction neglected (as for :func:`design_spring`).
    max_winding_temperature_c : float, optional
        Bound on the steady winding temperature [°C] (as for :func:`design_spring`).
    thermal : ThermalParams, optional
        The thermal network of ``max_winding_temperature_c``.
    winding_inductance_h : float, optional
        Winding inductance [H] for the voltage bound with :math:`L\\,di/dt` (as for :func:`design_spring`).
    compliance_tolerance : float, default 0
        Relative manufacturing tolerance ``x`` [-]: each constraint is evaluated at the compliance
        scaled by ``1 - x`` and ``1 + x``.

    Returns
    -------
    dict
        ``name -> (value, bound, met)`` with ``met`` true when
        ``value <= bound * (1 + FEASIBILITY_RTOL)``.
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    sp = as_spring(spring)
    tasks = as_tasks(traj, None)
    if isinstance(sp, LinearSpring):
        breakpoints, alpha, m = None, np.array([sp.compliance_rad_per_nm]), 1
    else:
        breakpoints, alpha, m = sp.breakpoints_nm, sp.compliances_rad_per_nm, sp.n_segments
    problem = DesignProblem(tasks, actuator, m, breakpoints, _scales(compliance_tolerance), "sum")
    cons = build_constraints(actuator, max_velocity_rad_per_s=max_velocity_rad_per_s, velocity_norm=velocity_norm,
                             max_elongation_rad=max_elongation_rad, max_torque_nm=max_torque_nm,
                             max_voltage_v=max_voltage_v, max_power_w=max_power_w, power_bound_beta=power_bound_beta,
                             max_current_a=max_current_a, max_rms_current_a=max_rms_current_a,
                             max_winding_temperature_c=max_winding_temperature_c, thermal=thermal,
                             winding_inductance_h=winding_inductance_h)
    return {k: (v, b, bool(v <= b * (1 + FEASIBILITY_RTOL))) for k, (v, b) in
            constraint_table(problem, cons, alpha).items()}
