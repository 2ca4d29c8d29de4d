"""A design atlas on the public gait data (Chapter 6): one optimal spring per joint and activity.

Every function here takes real load trajectories (:func:`seadesign.data.gait <seadesign.gait_data.gait>`)
and returns tidy :class:`pandas.DataFrame` rows that the chapter prints:

* :func:`design_cell` — for one trajectory and actuator: the unconstrained and
  the constrained optimum (of the true model by default — eq. 8 with every limit
  met with friction kept — or of the paper's stand-in, eq. 9, with ``model="convex"``;
  or the constraints that make it infeasible, as
  :class:`~seadesign.design.InfeasibleDesignError` names them),
  the energy per cycle against the rigid actuator, peak motor velocity, torque
  and electrical power, and the winding temperature after an hour of the
  activity (eq. 6, :mod:`seadesign.thermal`);
* :func:`design_atlas` — that cell for every joint and activity, at the
  paper's gear ratio and at each activity's best ratio from a sweep
  (:func:`best_gear_ratio`);
* :func:`derivative_comparison` — the optimum from the published derivative
  columns against the one from re-differentiating the cycle spectrally, with
  the computed reason for the difference;
* :func:`activity_mix` and :func:`variation_study` (in :mod:`seadesign.atlas_studies`,
  re-exported here) — one spring for a mix of activities, and robust against
  nominal design under body mass, cadence and tolerances;
* :func:`nonlinear_gain` — the energy a piecewise-linear spring saves against
  the best linear one.

Energies are per cycle (per transfer for sit-to-stand) [J]; compliances
[rad/(N·m)] in the designs and [mrad/(N·m)] in the tables.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd

from . import data as _data
from . import tasks as _tasks
from ._atlas_checks import (CONSTRAINT_SHORT, _check_limits, _check_mapping, _check_records, _check_traj, _str_sequence,
                            _task_key, short_conflicts)
from ._checks import MAX_MAGNITUDE, as_array, as_bounded, as_int, as_nonnegative, as_positive
from .atlas_studies import MAX_DRAWS, activity_mix, variation_study
from .design import FEASIBILITY_RTOL, InfeasibleDesignError, design_spring
from .energy import approximation_gap, energy_convex, energy_exact
from .model import motor_current_a
from .parameters import ActuatorParams, ThermalParams
from .thermal import ThermalRunawayError, winding_temperature_constant_current
from .trajectories import LoadTrajectory, OpenCycleWarning, cycle_gap

__all__ = [
    "CONSTRAINT_SHORT",
    "MAX_DRAWS",
    "paper_limits",
    "load_tasks",
    "activity_label",
    "short_conflicts",
    "hour_temperature_c",
    "design_cell",
    "best_gear_ratio",
    "design_atlas",
    "atlas_table",
    "derivative_comparison",
    "activity_mix",
    "variation_study",
    "nonlinear_gain",
]


def paper_limits(max_elongation_deg: float = 15.0) -> dict:
    """The paper's actuator limits as :func:`~seadesign.design.design_spring` keywords.

    The actuator's maximum velocity (Table I: 2455 rpm) and supply voltage
    (36 V, eq. 5 with friction neglected), and a spring elongation limit.

    Parameters
    ----------
    max_elongation_deg : float, default 15
        Elongation limit [deg].
    """
    d = as_positive("max_elongation_deg", as_bounded("max_elongation_deg", max_elongation_deg))
    return dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(d), max_voltage_v=True)


def load_tasks(names=None, joints=("knee", "ankle"), body_mass_kg: float = 70.0, derivatives: str = "default",
               extra_csv=None, max_harmonic: int | None = None) -> dict:
    """Committed gait trajectories as ``{(name, joint): LoadTrajectory}``, each read as :func:`seadesign.data.gait <seadesign.gait_data.gait>` reads it.

    Parameters
    ----------
    names : sequence of str, optional
        Names of :func:`seadesign.data.gait_names <seadesign.gait_data.gait_names>` (all by default).
    joints : sequence of {"knee", "ankle"}
    body_mass_kg : float, default 70
        Body mass that scales the torques [kg].
    derivatives : {"default", "periodic", "published", "spectral"}
        As in :func:`seadesign.data.gait <seadesign.gait_data.gait>`: by default a cycle is read by its 10-harmonic periodic
        fit and a transfer (sit-to-stand) with its published derivatives. The spectral route's
        :class:`~seadesign.trajectories.OpenCycleWarning` is silenced (the gaps are reported by
        :func:`derivative_comparison`).
    extra_csv : path, optional
        A user's own CSV in the same layout, added under its file stem. ``"default"`` and
        ``"periodic"`` read it as a cycle (the 10-harmonic fit, or ``max_harmonic``).
    max_harmonic : int, optional
        Harmonics of the fit [-], as in :func:`seadesign.data.gait <seadesign.gait_data.gait>`.
    """
    names = _data.gait_names() if names is None else _str_sequence("names", names)
    joints = _str_sequence("joints", joints)
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OpenCycleWarning)
        for n in names:
            for j in joints:
                out[(n, j)] = _data.gait(n, j, body_mass_kg, derivatives=derivatives, max_harmonic=max_harmonic)
        if extra_csv is not None:
            from pathlib import Path

            stem = Path(extra_csv).stem
            if stem in names:
                raise ValueError(f"extra_csv {str(extra_csv)!r} has the same name as a committed trajectory ({stem!r})")
            own = "periodic" if derivatives in ("default", "periodic") else derivatives  # a user's file: a cycle
            for j in joints:
                out[(stem, j)] = _data.gait_trajectory(extra_csv, j, body_mass_kg, derivatives=own,
                                                       max_harmonic=max_harmonic)
    return out


def activity_label(name: str) -> str:
    """The activity of a committed trajectory (``"walk_Winter"`` → ``"walking"``); the name itself otherwise.

    Parameters
    ----------
    name : str
        A gait trajectory name.
    """
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, got {name!r}")
    files = _data.load_gait_manifest()["files"]
    return files[name]["activity"] if name in files else name



def hour_temperature_c(traj: LoadTrajectory, actuator: ActuatorParams, spring, thermal: ThermalParams,
                       duration_s: float = 3600.0) -> float:
    """Winding temperature after ``duration_s`` of repeating the task (eq. 6) [°C].

    The design's current trace (eq. 1 with friction, :math:`i_m = \\tau_m/k_t`)
    enters eq. 6 through its mean square: the winding's thermal time constants
    (minutes) are far longer than a gait cycle (about a second), so the
    temperature after an hour from the RMS current equals that from the
    cycle-by-cycle trace to well below 0.1 K (checked in ``tests/test_atlas.py``).
    Returns ``inf`` on thermal runaway (:class:`~seadesign.thermal.ThermalRunawayError`),
    the only meaning of ``inf`` here; a malformed argument raises, naming it.

    Parameters
    ----------
    duration_s : float, default 3600
        Time spent on the activity [s].
    traj : LoadTrajectory
        The load trajectory.
    actuator : ActuatorParams
        Motor and transmission.
    spring : LinearSpring, PiecewiseLinearSpring or float
        The series spring (a number is a linear compliance [rad/(N·m)]).
    thermal : ThermalParams
        Thermal network of the winding (eq. 6).
    """
    d = as_positive("duration_s", as_bounded("duration_s", duration_s))
    _check_traj("traj", traj)
    _check_records(actuator, thermal, need_thermal=True)
    i_rms = float(np.sqrt(np.mean(motor_current_a(traj, actuator, spring) ** 2)))
    try:
        res = winding_temperature_constant_current(i_rms, d, actuator, thermal, n_points=2)
    except ThermalRunawayError:
        return math.inf
    return float(res.winding_c[-1])


MODELS = ("true", "convex")


def _check_model(model) -> str:
    if model not in MODELS:
        raise ValueError(f"model must be 'true' (eq. 8, every limit with friction kept) or 'convex' (the paper's "
                         f"stand-in: eq. 9, limits with friction neglected), got {model!r}")
    return model


def _model_energy(design, model: str) -> float:
    """The energy the design's model minimises: eq. 8 for the true model, eq. 9 for the stand-in [J]."""
    return design.energy_exact_j if model == "true" else design.energy_convex_j


def _design_metrics(traj, actuator, design, thermal, duration_s, model) -> dict:
    return {
        "compliance_mrad_per_nm": 1e3 * design.spring.compliance_rad_per_nm,
        "energy_j": _model_energy(design, model),
        "energy_convex_j": design.energy_convex_j,
        "energy_exact_j": design.energy_exact_j,
        "peak_velocity_rad_per_s": design.peak_velocity_rad_per_s,
        "peak_torque_nm": design.peak_torque_nm,
        "peak_power_w": design.peak_power_w,
        "winding_temperature_c": hour_temperature_c(traj, actuator, design.spring, thermal, duration_s),
        "active": short_conflicts(design.active_constraints),
    }


def design_cell(traj: LoadTrajectory, actuator: ActuatorParams, limits: dict, thermal: ThermalParams,
                duration_s: float = 3600.0, model: str = "true") -> dict:
    """Unconstrained and constrained linear optimum for one task, as one table row.

    Parameters
    ----------
    traj : LoadTrajectory
        The task (one cycle).
    actuator : ActuatorParams
        Motor and transmission (its gear ratio is used).
    limits : dict
        Constraints for :func:`~seadesign.design.design_spring` (e.g. :func:`paper_limits`).
    thermal : ThermalParams
        For the winding temperature after ``duration_s``.
    duration_s : float, default 3600
        Time spent on the activity [s].
    model : {"true", "convex"}, default "true"
        ``"true"``: minimise eq. 8 with every limit met with the transmission's Coulomb friction
        kept (what the user pays and the hardware sees). ``"convex"``: the paper's stand-in,
        eq. 9 with the limits' friction neglected; its design is then checked with friction kept.

    Returns
    -------
    dict
        ``gear_ratio``, ``model``; ``unconstrained_mrad_per_nm``, ``unconstrained_j``;
        ``rigid_j`` (the rigid actuator, zero compliance); ``feasible`` (every limit met with
        friction kept), ``feasible_stand_in`` (every limit met as the model states it: the same
        as ``feasible`` for the true model) and ``conflicts`` (short names, "" when feasible: the
        limits in conflict, or for a stand-in design the limits it breaks with friction kept,
        prefixed "with friction: "); and for a cell with a design the constrained optimum's
        ``compliance_mrad_per_nm``, ``energy_j`` (the model's energy: eq. 8 for ``"true"``,
        eq. 9 for ``"convex"``; ``unconstrained_j`` and ``rigid_j`` are the same energy),
        ``energy_convex_j`` (eq. 9), ``energy_exact_j`` (eq. 8), ``saving_pct`` (against rigid),
        ``peak_velocity_rad_per_s``, ``peak_torque_nm``, ``peak_power_w`` (with friction),
        ``winding_temperature_c`` and ``active`` constraints (NaN or "" when infeasible).
    """
    _check_traj("traj", traj)
    _check_records(actuator, thermal, need_thermal=True)
    _check_limits(limits)
    as_positive("duration_s", duration_s)
    model = _check_model(model)
    free = design_spring(traj, actuator, model=model)
    rigid = energy_exact(traj, actuator, 0.0) if model == "true" else energy_convex(traj, actuator, 0.0)
    row = {"gear_ratio": actuator.gear_ratio, "model": model,
           "unconstrained_mrad_per_nm": 1e3 * free.spring.compliance_rad_per_nm,
           "unconstrained_j": _model_energy(free, model), "rigid_j": rigid}
    nan = dict.fromkeys(("compliance_mrad_per_nm", "energy_j", "energy_convex_j", "energy_exact_j", "saving_pct",
                         "peak_velocity_rad_per_s", "peak_torque_nm", "peak_power_w", "winding_temperature_c"), np.nan)
    try:
        d = design_spring(traj, actuator, model=model, **limits)
    except InfeasibleDesignError as exc:
        row.update(feasible=False, feasible_stand_in=False, conflicts=short_conflicts(exc.conflicts), **nan, active="")
        return row
    broken = [k for k, (v, b) in d.limits_with_friction.items() if not v <= b * (1 + FEASIBILITY_RTOL)]
    row.update(feasible=not broken, feasible_stand_in=True,
               conflicts="with friction: " + short_conflicts(broken) if broken else "",
               **_design_metrics(traj, actuator, d, thermal, duration_s, model))
    row["saving_pct"] = _saving_pct(rigid - row["energy_j"], rigid)
    return row


def _saving_pct(saving_j: float, reference_j: float) -> float:
    """``saving_j`` in % of ``|reference_j|``; 0 % when both are 0 (a task that needs no energy saves none)."""
    if reference_j == 0.0:
        return 0.0 if saving_j == 0.0 else math.copysign(math.inf, saving_j)
    return 100.0 * saving_j / abs(reference_j)


def best_gear_ratio(traj, actuator: ActuatorParams, gear_ratios, limits: dict, model: str = "true") -> dict:
    """The gear ratio of a sweep whose constrained optimum uses least energy, and the feasible window.

    Parameters
    ----------
    traj : LoadTrajectory or sequence of Task
        The task(s), as for :func:`seadesign.tasks.gear_ratio_sweep`.
    gear_ratios : array_like
        Ratios to try [-].
    limits : dict
        Constraints.
    actuator : ActuatorParams
        Motor and transmission.
    model : {"true", "convex"}, default "true"
        As for :func:`design_cell`: the ratio whose eq. 8 optimum with friction-kept limits is
        least, or (``"convex"``) whose eq. 9 stand-in optimum is least among those that also meet
        every limit with friction kept.

    Returns
    -------
    dict
        ``best_ratio`` (NaN when none is feasible), ``window`` (smallest and
        largest feasible ratio, or None), ``contiguous`` (whether every ratio
        between them is feasible) and the ``sweep`` DataFrame
        (:func:`seadesign.tasks.gear_ratio_sweep`; a ratio counts as feasible when it meets every
        limit with friction kept, column ``feasible_with_friction``).
    """
    _check_limits(limits)
    model = _check_model(model)
    gear_ratios = as_array("gear_ratios", gear_ratios, max_abs=MAX_MAGNITUDE)
    sweep = _tasks.gear_ratio_sweep(traj, actuator, gear_ratios, model=model, **limits)
    ok = sweep[sweep.feasible_with_friction]
    if ok.empty:
        return {"best_ratio": math.nan, "window": None, "contiguous": False, "sweep": sweep}
    energy = ok.energy_exact_j if model == "true" else ok.energy_convex_j
    best = float(ok.loc[energy.idxmin(), "gear_ratio"])
    lo, hi = float(ok.gear_ratio.min()), float(ok.gear_ratio.max())
    inside = sweep[(sweep.gear_ratio >= lo) & (sweep.gear_ratio <= hi)]
    return {"best_ratio": best, "window": (lo, hi), "contiguous": bool(inside.feasible_with_friction.all()),
            "sweep": sweep}


def design_atlas(loads: dict, actuator: ActuatorParams, limits: dict, thermal: ThermalParams, gear_ratios,
                 duration_s: float = 3600.0, model: str = "true") -> pd.DataFrame:
    """:func:`design_cell` for every task, at the actuator's gear ratio and at each task's best ratio.

    Parameters
    ----------
    loads : dict
        ``{(name, joint): LoadTrajectory}`` (:func:`load_tasks`).
    actuator : ActuatorParams
        The paper's actuator (Table I, r = 50) or another.
    limits : dict
        Constraints (:func:`paper_limits`).
    thermal : ThermalParams
        Winding thermal network.
    gear_ratios : array_like
        Ratios of the sweep [-].
    duration_s : float, default 3600
        Time spent on each activity for the thermal check [s].
    model : {"true", "convex"}, default "true"
        As for :func:`design_cell`.

    Returns
    -------
    DataFrame
        One row per task and ratio (``ratio`` is ``"paper"`` or ``"best"``),
        with ``name``, ``joint``, ``activity``, the feasible window of the sweep
        (``window_min``, ``window_max``) and :func:`design_cell`'s columns.
        A task with no feasible ratio in the sweep has an empty ``"best"`` row.
    """
    _check_mapping("loads", loads, _task_key)
    _check_records(actuator, thermal, need_thermal=True)
    model = _check_model(model)
    rows = []
    for (name, joint), tr in loads.items():
        base = {"name": name, "joint": joint, "activity": activity_label(name)}
        b = best_gear_ratio(tr, actuator, gear_ratios, limits, model=model)
        win = b["window"] or (math.nan, math.nan)
        base.update(window_min=win[0], window_max=win[1])
        rows.append({**base, "ratio": "paper", **design_cell(tr, actuator, limits, thermal, duration_s, model)})
        if math.isnan(b["best_ratio"]):
            rows.append({**base, "ratio": "best", "gear_ratio": math.nan, "model": model, "feasible": False,
                         "feasible_stand_in": False, "conflicts": "no feasible ratio in the sweep"})
        else:
            act = actuator.replace(gear_ratio=b["best_ratio"])
            rows.append({**base, "ratio": "best", **design_cell(tr, act, limits, thermal, duration_s, model)})
    return pd.DataFrame(rows)


def _fmt(v, digits):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def atlas_table(atlas: pd.DataFrame) -> pd.DataFrame:
    """The atlas as rounded text columns with units, for printing (NaN → "").

    Columns: joint, activity, r, unconstrained α* and E, constrained α* (or
    "infeasible: <binding constraints>", or for a stand-in design that breaks a limit with
    friction kept, its compliance and "breaks with friction: <limits>"), its energy by eq. 8 and
    by eq. 9, rigid E, saving, peak motor velocity, torque, power, winding temperature after the
    hour, active constraints, feasible window of the sweep. The free, rigid and saving columns
    use the model's own energy (eq. 8 for the true model, eq. 9 for the stand-in).

    Parameters
    ----------
    atlas : DataFrame
        The result of :func:`design_atlas` (non-empty).
    """
    if not isinstance(atlas, pd.DataFrame) or atlas.empty:
        raise TypeError(f"atlas must be a non-empty DataFrame from design_atlas, got {type(atlas).__name__}")
    need = ("joint", "activity", "gear_ratio", "feasible", "conflicts", "compliance_mrad_per_nm", "energy_j",
            "saving_pct", "peak_velocity_rad_per_s", "peak_torque_nm", "peak_power_w", "winding_temperature_c",
            "active", "window_min", "window_max")
    missing = [c for c in need if c not in atlas.columns]
    if missing:
        raise ValueError(f"atlas: missing column(s) {missing} (pass the result of design_atlas)")
    out = []
    for _, r in atlas.iterrows():
        out.append({
            "joint": r.joint, "activity": r.activity, "r": _fmt(r.gear_ratio, 1),
            "free α [mrad/Nm]": _fmt(r.get("unconstrained_mrad_per_nm"), 2),
            "free E [J]": _fmt(r.get("unconstrained_j"), 1),
            "α* [mrad/Nm]": (_fmt(r.compliance_mrad_per_nm, 2) if r.feasible else
                             f"{_fmt(r.compliance_mrad_per_nm, 2)}, breaks {r.conflicts}" if r.get("feasible_stand_in")
                             else f"infeasible: {r.conflicts}"),
            "E* eq. 8 [J]": _fmt(r.get("energy_exact_j"), 1), "E* eq. 9 [J]": _fmt(r.get("energy_convex_j"), 1),
            "rigid E [J]": _fmt(r.get("rigid_j"), 1),
            "saving [%]": _fmt(r.saving_pct, 0), "peak q̇m [rad/s]": _fmt(r.peak_velocity_rad_per_s, 0),
            "peak τm [Nm]": _fmt(r.peak_torque_nm, 2), "peak P [W]": _fmt(r.peak_power_w, 0),
            "Tw 1 h [°C]": _fmt(r.winding_temperature_c, 1), "active": r.active if isinstance(r.active, str) else "",
            "feasible r": "" if math.isnan(r.window_min) else f"{r.window_min:.1f}–{r.window_max:.1f}",
        })
    return pd.DataFrame(out)


def derivative_comparison(published: dict, spectral: dict, actuator: ActuatorParams,
                          closure_tolerance: float = 0.01, model: str = "convex") -> pd.DataFrame:
    """Unconstrained optimum from the published derivative columns against the spectral re-differentiation.

    Parameters
    ----------
    published, spectral : dict
        ``{(name, joint): LoadTrajectory}`` from :func:`load_tasks` with
        ``derivatives="published"`` and ``"spectral"`` (same keys).
    actuator : ActuatorParams
    closure_tolerance : float, default 0.01
        The gap above which the spectral route closed the cycle by removing a
        linear drift (the loader's default) [-].
    model : {"convex", "true"}, default "convex"
        The model of both unconstrained optima (:func:`~seadesign.design.design_spring`'s
        ``model``): eq. 9, the paper's, or eq. 8 with the Coulomb sign kept.

    Returns
    -------
    DataFrame
        Per task: both optima [mrad/(N·m)] and energies [J], their relative
        difference [%] (0 when equal, e.g. both rigid for a constant torque; inf when
        only the published optimum is 0), the cycle gaps of position and torque [% of range]
        (:func:`~seadesign.trajectories.cycle_gap`), the RMS difference of
        the torque rate between the two routes [% of the published RMS], the
        residue of the integrals eq. 9 drops because they vanish on a closed
        cycle, at the published optimum (``periodic_residue_j``,
        :func:`~seadesign.energy.approximation_gap`) [J], and ``reason``:
        which of these explains the difference (text built from the numbers).
    """
    tol = as_nonnegative("closure_tolerance", closure_tolerance)
    _check_mapping("published", published)
    _check_mapping("spectral", spectral)
    _check_records(actuator)
    if set(published) != set(spectral):
        raise ValueError("published and spectral must hold the same tasks")
    rows = []
    for key, p in published.items():
        s = spectral[key]
        dp, ds = design_spring(p, actuator, model=model), design_spring(s, actuator, model=model)
        ap, as_ = dp.spring.compliance_rad_per_nm, ds.spring.compliance_rad_per_nm
        gq, gt = cycle_gap(p.position_rad), cycle_gap(p.torque_nm)
        rate_rms_diff = float(np.sqrt(np.mean((s.torque_rate_nm_per_s - p.torque_rate_nm_per_s) ** 2)))
        rate_rms = float(np.sqrt(np.mean(p.torque_rate_nm_per_s ** 2)))
        # a constant torque has no rate on either route: 0 % apart, not 0/0
        rate_diff = rate_rms_diff / rate_rms if rate_rms > 0 else (0.0 if rate_rms_diff == 0 else math.inf)
        residue = approximation_gap(p, actuator, dp.spring)["periodic_terms"]
        opened = [f"{what} {100 * g:.1f} %" for what, g in (("position", gq), ("torque", gt)) if g > tol]
        if opened:
            reason = (f"open cycle ({', '.join(opened)} of range): the re-differentiation removes a linear drift; "
                      f"eq. 9 on the published cycle drops {residue:+.2f} J of non-vanishing periodic terms")
        else:
            reason = f"closed cycle: finite vs FFT derivatives (torque rate {100 * rate_diff:.0f} % RMS apart)"
        rows.append({"name": key[0], "joint": key[1], "activity": activity_label(key[0]),
                     "published_mrad_per_nm": 1e3 * ap, "spectral_mrad_per_nm": 1e3 * as_,
                     "difference_pct": 0.0 if as_ == ap else (100 * (as_ - ap) / ap if ap > 0 else math.inf),
                     "published_j": dp.energy_convex_j, "spectral_j": ds.energy_convex_j,
                     "position_gap_pct": 100 * gq, "torque_gap_pct": 100 * gt,
                     "torque_rate_rms_diff_pct": 100 * rate_diff, "periodic_residue_j": residue, "reason": reason})
    return pd.DataFrame(rows)


def nonlinear_gain(traj: LoadTrajectory, actuator: ActuatorParams, limits: dict, segments: int = 12) -> dict:
    """Energy a piecewise-linear spring saves against the best linear spring, same limits.

    Parameters
    ----------
    traj : LoadTrajectory
    actuator : ActuatorParams
    limits : dict
    segments : int, default 12
        Torque segments of the nonlinear spring (equal widths over the torque range).

    Returns
    -------
    dict
        ``linear`` and ``nonlinear`` designs (the same, linear, design for a task
        with no load torque: no spring elongates), ``saving_j`` [J per cycle]
        and ``saving_pct`` (of the linear optimum's magnitude; 0 when both energies are 0,
        e.g. a zero-torque task).
    """
    _check_traj("traj", traj)
    _check_records(actuator)
    _check_limits(limits)
    lin = design_spring(traj, actuator, **limits)
    if not np.any(traj.torque_nm):
        # no load torque: no spring elongates, every spring is the rigid one and saves 0 J
        as_int("segments", segments, minimum=1)
        nl = lin
    else:
        nl = design_spring(traj, actuator, segments=segments, **limits)
    saving = lin.energy_convex_j - nl.energy_convex_j
    return {"linear": lin, "nonlinear": nl, "saving_j": saving,
            "saving_pct": _saving_pct(saving, lin.energy_convex_j)}

