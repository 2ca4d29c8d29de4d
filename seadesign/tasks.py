"""Design for real tasks (beyond the paper): several tasks, uncertainty, gear-ratio co-design.

The loads are the public gait trajectories (:func:`seadesign.data.gait <seadesign.gait_data.gait>`);
:mod:`seadesign.atlas` builds Chapter 6's tables from these tools.

* :func:`cross_task_costs` — what each single-task optimum costs on the other tasks;
* :func:`uncertainty_scenarios` and :func:`robust_design` — the vertices of an
  uncertainty box (load torque scale, speed, motor constants) as tasks, so that
  :func:`~seadesign.design.design_spring` enforces every constraint in every
  scenario and minimises the expected or worst-case energy (a convex program:
  the scenario energies are convex, and so are their mean and maximum);
* :func:`monte_carlo` — thousands of vectorised draws of the uncertainty,
  violation rates and energy distribution of a design;
* :func:`gear_ratio_sweep` — the optimal spring at each gear ratio (and motor)
  with the fast exact solver.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ._checks import MAX_MAGNITUDE, as_array, as_int, as_nonnegative, as_positive
from .design.batch import SWEEP_OBJECTIVES, design_gear_ratios
from .design import FEASIBILITY_RTOL, InfeasibleDesignError, Task, constraint_values, design_spring
from .model import (_check, electrical_power_w_kernel, eq1_torque_nm, eq5_voltage_v, eq7_motor_velocity,
                    motor_acceleration, standstill_threshold_rad_per_s)
from .parameters import ActuatorParams
from .springs import LinearSpring, as_spring
from .trajectories import LoadTrajectory

__all__ = [
    "cross_task_costs",
    "uncertainty_scenarios",
    "robust_design",
    "MonteCarloResult",
    "monte_carlo",
    "gear_ratio_sweep",
]

def cross_task_costs(tasks: dict, actuator: ActuatorParams, weights: dict | None = None, **design_kw) -> pd.DataFrame:
    """Energy of every single-task optimum (and of the weighted multi-task optimum) on every task.

    Parameters
    ----------
    tasks : dict
        ``{name: LoadTrajectory}``.
    actuator : ActuatorParams
        Motor and transmission parameters shared by every design (Table I).
    weights : dict, optional
        ``{name: weight}`` for the multi-task design (equal by default).
    **design_kw
        Passed to :func:`~seadesign.design.design_spring` (constraints, segments...).

    Returns
    -------
    DataFrame
        One row per design (``"<name> only"`` and ``"weighted"``): its compliance
        (linear designs), the energy per cycle on each task [J], the weighted
        energy, and whether it satisfies the constraints of *every* task (a
        single-task optimum may violate another task's limits, which is why the
        weighted design can cost more than it).
    """
    names = list(tasks)
    w = {k: 1.0 for k in names} if weights is None else dict(weights)
    if set(w) != set(names):
        raise ValueError(f"weights must name the same tasks as tasks: {sorted(names)}, got {sorted(w)}")
    designs = {f"{k} only": design_spring(tasks[k], actuator, **design_kw) for k in names}
    designs["weighted"] = design_spring([Task(tasks[k], w[k], name=k) for k in names], actuator, **design_kw)
    from .energy import energy_convex

    rows = []
    total_w = sum(w.values())
    for label, d in designs.items():
        row = {"design": label}
        if isinstance(d.spring, LinearSpring):
            row["compliance_mrad_per_nm"] = 1e3 * d.spring.compliance_rad_per_nm
        weighted = 0.0
        for k in names:
            e = energy_convex(tasks[k], actuator, d.spring)
            row[f"{k} [J]"] = e
            weighted += w[k] * e / total_w
        row["weighted [J]"] = weighted
        row["feasible on every task"] = _feasible_everywhere(d.spring, [tasks[k] for k in names], actuator, design_kw)
        rows.append(row)
    return pd.DataFrame(rows)


def _feasible_everywhere(spring, trajs, actuator, design_kw) -> bool:
    """Whether a spring (linear or not) meets the design's constraints on every trajectory."""
    limits = {k: v for k, v in design_kw.items()
              if k in ("max_velocity_rad_per_s", "velocity_norm", "max_elongation_rad", "max_torque_nm", "max_voltage_v",
                       "max_power_w", "power_bound_beta", "compliance_tolerance")}
    values = constraint_values(spring, list(trajs), actuator, **limits)
    ok = all(met for _, _, met in values.values())
    lo = design_kw.get("min_compliance_rad_per_nm", 0.0)
    hi = design_kw.get("max_compliance_rad_per_nm")
    a = np.atleast_1d(getattr(spring, "compliances_rad_per_nm", getattr(spring, "compliance_rad_per_nm", None)))
    return bool(ok and np.all(a >= lo * (1 - FEASIBILITY_RTOL)) and (hi is None or np.all(a <= hi * (1 + FEASIBILITY_RTOL))))


def uncertainty_scenarios(traj: LoadTrajectory, actuator: ActuatorParams, torque_scale_tolerance: float = 0.0,
                          speed_tolerance: float = 0.0, motor_tolerance: float = 0.0) -> list[Task]:
    """The vertices of an uncertainty box as :class:`~seadesign.design.Task` objects.

    Parameters
    ----------
    traj : LoadTrajectory
        Nominal load trajectory (joint position and torque per sample).
    actuator : ActuatorParams
        Nominal motor and transmission parameters (Table I).
    torque_scale_tolerance : float
        Load torque scaled by ``1 ± x`` (e.g. body mass).
    speed_tolerance : float
        Task duration scaled by ``1 ± y`` (walking speed): velocities scale by
        ``1/(1 ± y)``, accelerations by its square.
    motor_tolerance : float
        Torque constant and winding resistance each off by ``± z``.

    Returns
    -------
    list of Task
        Equal weights; the nominal scenario is not included unless every
        tolerance is zero.
    """
    x = as_nonnegative("torque_scale_tolerance", torque_scale_tolerance)
    y = as_nonnegative("speed_tolerance", speed_tolerance)
    z = as_nonnegative("motor_tolerance", motor_tolerance)
    for name, v in (("torque_scale_tolerance", x), ("speed_tolerance", y), ("motor_tolerance", z)):
        if v >= 1:
            raise ValueError(f"{name} must be below 1, got {v!r}")
    torque = sorted({1 - x, 1 + x})
    speed = sorted({1 - y, 1 + y})
    kts = sorted({1 - z, 1 + z})
    out = []
    for b, s, kt, rm in itertools.product(torque, speed, kts, kts):
        tr = traj.scaled(torque_scale=b, time_scale=s, label=f"torque×{b:g}, time×{s:g}")
        act = actuator.replace(torque_constant_nm_per_a=actuator.torque_constant_nm_per_a * kt,
                               resistance_ohm=actuator.resistance_ohm * rm)
        out.append(Task(tr, 1.0, act, name=f"torque×{b:g} time×{s:g} kt×{kt:g} Rm×{rm:g}"))
    return out


def robust_design(traj: LoadTrajectory, actuator: ActuatorParams, objective: str = "expected",
                  spring_tolerance: float = 0.0, torque_scale_tolerance: float = 0.0, speed_tolerance: float = 0.0,
                  motor_tolerance: float = 0.0, **design_kw):
    """Spring whose constraints hold in every scenario of the uncertainty box.

    ``objective="expected"`` minimises the mean energy over the box's
    vertices; ``"worst"`` minimises the largest. ``spring_tolerance`` is the
    manufacturing tolerance of the compliance (±). Both are convex programs
    (the exact 1-D solver for linear springs).

    Parameters
    ----------
    traj : LoadTrajectory
        Nominal load trajectory (joint position and torque per sample).
    actuator : ActuatorParams
        Nominal motor and transmission parameters (Table I).
    objective : {"expected", "worst"}
        Minimise the mean or the largest energy over the scenarios.
    spring_tolerance : float
        Compliance tolerance (±, relative).
    torque_scale_tolerance, speed_tolerance, motor_tolerance : float
        As in :func:`uncertainty_scenarios`.
    **design_kw
        Constraints for :func:`~seadesign.design.design_spring`.
    """
    if objective not in ("expected", "worst"):
        raise ValueError(f"objective must be 'expected' or 'worst', got {objective!r}")
    spring_tolerance = as_nonnegative("spring_tolerance", spring_tolerance)
    if spring_tolerance >= 1:
        raise ValueError(f"spring_tolerance must be below 1, got {spring_tolerance!r}")
    scen = uncertainty_scenarios(traj, actuator, torque_scale_tolerance, speed_tolerance, motor_tolerance)
    return design_spring(scen, actuator, compliance_tolerance=spring_tolerance,
                         aggregate="sum" if objective == "expected" else "max", **design_kw)


@dataclass(frozen=True, eq=False)
class MonteCarloResult:
    """Per-draw results of :func:`monte_carlo` (arrays of length ``draws``) and violation rates."""

    energy_j: np.ndarray
    peak_velocity_rad_per_s: np.ndarray
    peak_elongation_rad: np.ndarray
    peak_voltage_v: np.ndarray
    violations: dict
    elapsed_s: float

    @property
    def violation_rate(self) -> float:
        """Fraction of draws that violate at least one limit."""
        any_v = np.zeros(self.energy_j.size, dtype=bool)
        for v in self.violations.values():
            any_v |= v
        return float(any_v.mean())


#: Largest number of Monte Carlo draws (memory: six arrays of this length).
MAX_DRAWS = 10**7


def monte_carlo(spring, traj: LoadTrajectory, actuator: ActuatorParams, draws: int = 10000, seed: int = 0,
                spring_tolerance: float = 0.0, torque_scale_tolerance: float = 0.0, speed_tolerance: float = 0.0,
                motor_tolerance: float = 0.0, max_velocity_rad_per_s: float | None = None,
                max_elongation_rad: float | None = None, max_voltage_v: float | None = None,
                chunk: int = 2000) -> MonteCarloResult:
    """Sample the uncertainty uniformly within its tolerances and evaluate a spring, vectorised.

    Each draw scales the spring's compliance by ``1 + ε_s``, the load torque by
    ``1 + ε_τ``, the task duration by ``1 + ε_t``, and :math:`k_t`, :math:`R_m`
    by independent ``1 + ε``; every ε is uniform in ± its tolerance. Energy is
    the exact eq. 8 (with Coulomb friction), per trajectory; limits are
    checked on peak motor velocity, elongation and eq. 5 voltage.

    Parameters
    ----------
    spring : LinearSpring, PiecewiseLinearSpring or float
        The design to check.
    traj : LoadTrajectory
        Nominal load trajectory (joint position and torque per sample).
    actuator : ActuatorParams
        Nominal motor and transmission parameters (Table I).
    draws : int, default 10000
        Number of draws.
    seed : int, default 0
        Seed of the random generator.
    spring_tolerance, torque_scale_tolerance, speed_tolerance, motor_tolerance : float
        Half-widths of the uniform distributions (relative).
    max_velocity_rad_per_s, max_elongation_rad, max_voltage_v : float, optional
        Limits to count violations of [rad/s], [rad], [V].
    chunk : int, default 2000
        Draws evaluated at once (memory: samples × chunk).
    """
    _check(traj, actuator)
    sp = as_spring(spring)
    n_draws = as_int("draws", draws, minimum=1)
    chunk = as_int("chunk", chunk, minimum=1)
    seed = as_int("seed", seed, minimum=0)
    rng = np.random.default_rng(seed)
    if n_draws > MAX_DRAWS:
        raise ValueError(f"draws must be at most {MAX_DRAWS}, got {n_draws}")
    tol = {k: as_nonnegative(k, v) for k, v in dict(spring_tolerance=spring_tolerance,
                                                      torque_scale_tolerance=torque_scale_tolerance,
                                                      speed_tolerance=speed_tolerance,
                                                      motor_tolerance=motor_tolerance).items()}
    for k, v in tol.items():
        if v >= 1:  # a relative half-width of 1 or more lets a compliance, torque, duration or constant reach 0
            raise ValueError(f"{k} must be below 1 (a relative half-width), got {v!r}")
    u = lambda t: rng.uniform(-t, t, n_draws)  # noqa: E731
    e_s, e_tau, e_t = u(tol["spring_tolerance"]), u(tol["torque_scale_tolerance"]), u(tol["speed_tolerance"])
    e_kt, e_rm = u(tol["motor_tolerance"]), u(tol["motor_tolerance"])
    t0 = time.perf_counter()
    out = {k: np.empty(n_draws) for k in ("e", "v", "d", "u")}
    r = actuator.gear_ratio
    threshold = standstill_threshold_rad_per_s(traj, actuator)
    for start in range(0, n_draws, chunk):
        sl = slice(start, min(start + chunk, n_draws))
        b = (1 + e_tau[sl])[None, :]
        s = (1 + e_t[sl])[None, :]
        ks = (1 + e_s[sl])[None, :]
        tau = traj.torque_nm[:, None] * b
        alpha = sp.compliance_at(tau.ravel()).reshape(tau.shape) * ks
        # the draw's load: velocities over s, torque rates times b over s, accelerations over s² (eq. 7, eq. 1)
        dq = eq7_motor_velocity(traj.velocity_rad_per_s[:, None] / s, traj.torque_rate_nm_per_s[:, None] * b / s,
                                alpha, r)
        ddq = motor_acceleration(traj.acceleration_rad_per_s2[:, None] / s**2,
                                 traj.torque_accel_nm_per_s2[:, None] * b / s**2, alpha, r)
        torque = eq1_torque_nm(ddq, dq, tau, actuator, threshold)
        kt = actuator.torque_constant_nm_per_a * (1 + e_kt[sl])[None, :]
        rm = actuator.resistance_ohm * (1 + e_rm[sl])[None, :]
        volt = eq5_voltage_v(torque, dq, kt, rm)
        power = electrical_power_w_kernel(torque, dq, kt**2 / rm)
        out["e"][sl] = traj.dt_s * s[0] * power.sum(axis=0)
        out["v"][sl] = np.max(np.abs(dq), axis=0)
        elong = sp.elongation_rad(tau.ravel()).reshape(tau.shape) * ks
        out["d"][sl] = np.max(np.abs(elong), axis=0)
        out["u"][sl] = np.max(np.abs(volt), axis=0)
    viol = {}
    if max_velocity_rad_per_s is not None:
        viol["velocity"] = out["v"] > as_positive("max_velocity_rad_per_s", max_velocity_rad_per_s)
    if max_elongation_rad is not None:
        viol["elongation"] = out["d"] > as_positive("max_elongation_rad", max_elongation_rad)
    if max_voltage_v is not None:
        viol["voltage"] = out["u"] > as_positive("max_voltage_v", max_voltage_v)
    return MonteCarloResult(out["e"], out["v"], out["d"], out["u"], viol, time.perf_counter() - t0)


def gear_ratio_sweep(traj, actuator: ActuatorParams, gear_ratios, motors: dict | None = None, **design_kw) -> pd.DataFrame:
    """Optimal spring at each gear ratio (and motor), with the exact solvers.

    Linear springs, and nonlinear ones (``segments=m``), with peak limits and the elongation limit
    are designed for every ratio at once (:func:`~seadesign.design.batch.design_gear_ratios`;
    for a linear spring on the stand-in also with ``objective="energy_frictionless"``,
    ``"rms_velocity"`` or ``"peak_velocity"`` and with ``max_rms_current_a``); other arguments run
    :func:`~seadesign.design.design_spring` ratio by ratio.

    Parameters
    ----------
    traj : LoadTrajectory or sequence
        The task(s), as for :func:`~seadesign.design.design_spring`.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I), swept when ``motors`` is not given.
    gear_ratios : array_like
        Ratios to try [-].
    motors : dict, optional
        ``{name: ActuatorParams}``; the gear ratio of each is replaced. Default: ``{"actuator": actuator}``.
    **design_kw
        Constraints and objective for :func:`~seadesign.design.design_spring`, and its ``model``
        (``"convex"``, the paper's stand-in, by default here; ``"true"``: eq. 8 with every limit
        with friction kept).

    Returns
    -------
    DataFrame
        motor, gear_ratio, feasible (every limit as the model states it), feasible_with_friction
        (every limit met with friction kept: what the hardware sees; equal to feasible for
        ``model="true"``), compliance, energy (eq. 9 and eq. 8), peak velocity, peak power, the
        infeasibility reason.

    Notes
    -----
    The gear ratio enters eq. 9 non-convexly, so the sweep guarantees the
    global optimum of the spring *at each ratio* and the best ratio only to
    the sweep's resolution.
    """
    ratios = as_array("gear_ratios", gear_ratios, max_abs=MAX_MAGNITUDE)
    if np.any(ratios <= 0):
        raise ValueError(f"gear_ratios must be positive, got {gear_ratios!r}")
    motors = motors or {"actuator": actuator}
    batch_kw = {"max_velocity_rad_per_s", "max_elongation_rad", "max_torque_nm", "max_voltage_v", "max_current_a",
                "max_rms_current_a", "min_compliance_rad_per_nm", "max_compliance_rad_per_nm", "weights", "segments",
                "breakpoints_nm", "model", "objective"}
    linear_stand_in = (design_kw.get("segments", 1) == 1 and "breakpoints_nm" not in design_kw
                       and design_kw.get("model", "convex") != "true")
    vectorised = (set(design_kw) <= batch_kw and design_kw.get("velocity_norm", "peak") == "peak"
                  and design_kw.get("objective", "energy") in SWEEP_OBJECTIVES
                  and (linear_stand_in or (design_kw.get("objective", "energy") == "energy"
                                           and design_kw.get("max_rms_current_a") is None)))
    true_model = design_kw.get("model", "convex") == "true"
    rows = []
    for name, act in motors.items():
        if not isinstance(act, ActuatorParams):
            raise TypeError(f"motors[{name!r}] must be an ActuatorParams, got {type(act).__name__}")
        if vectorised and (true_model or not act.gear_load_coulomb_fraction):  # one call over every ratio
            b = design_gear_ratios(traj, act, ratios, **design_kw)
            for k, g in enumerate(ratios):
                row = {"motor": name, "gear_ratio": float(g), "feasible": bool(b.feasible[k]),
                       "reason": ", ".join(b.conflicts[k]), "feasible_with_friction": bool(b.feasible_with_friction[k])}
                if b.feasible[k]:  # a nonlinear spring has no single compliance (NaN, as in the loop below)
                    row.update(compliance_mrad_per_nm=1e3 * b.compliance_rad_per_nm[k] if b.compliances_rad_per_nm is None
                               else np.nan,
                               energy_convex_j=b.energy_convex_j[k], energy_exact_j=b.energy_exact_j[k],
                               peak_velocity_rad_per_s=b.peak_velocity_rad_per_s[k], peak_power_w=b.peak_power_w[k])
                rows.append(row)
            continue
        for g in ratios:
            a = act.replace(gear_ratio=float(g))
            row = {"motor": name, "gear_ratio": float(g)}
            try:
                d = design_spring(traj, a, **design_kw)
            except InfeasibleDesignError as exc:
                row.update(feasible=False, reason=", ".join(exc.conflicts), feasible_with_friction=False)
            else:
                row.update(feasible=True, reason="", feasible_with_friction=d.feasible_with_friction,
                           compliance_mrad_per_nm=1e3 * d.spring.compliance_rad_per_nm
                           if isinstance(d.spring, LinearSpring) else np.nan,
                           energy_convex_j=d.energy_convex_j, energy_exact_j=d.energy_exact_j,
                           peak_velocity_rad_per_s=d.peak_velocity_rad_per_s, peak_power_w=d.peak_power_w)
            rows.append(row)
    return pd.DataFrame(rows)
