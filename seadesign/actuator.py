r"""Choosing the actuator: motor × gear ratio × series spring, under every limit, over several activities.

:func:`design_actuator` designs, for every motor of the catalogue (``seadesign.motors``)
and every gear ratio, the globally optimal series spring (:func:`~seadesign.design.design_spring`:
by default the true model, eq. 8 summed over the activities with their weights under every
limit with the transmission's Coulomb friction kept; ``model="convex"`` for the paper's
stand-in, eq. 9 with the limits' friction neglected, whose designs are then checked with
friction kept and called feasible only if they pass) under the motor's and driver's limits —
maximum speed (eq. 7), supply voltage (eq. 5, optionally with :math:`L\,di/dt`), RMS current
(the thermal limit) and peak current, each applied when the catalogue publishes the rating —
and returns a :class:`Selection`: a tidy table of every candidate (feasible, or the
constraints that make it infeasible), the best candidate per motor, and the Pareto front of
energy per cycle against a size measure of the motor.

Energy per cycle
    Each task's trajectory is one cycle (as :func:`seadesign.data.gait <seadesign.gait_data.gait>` gives); the table's
    energies are the weighted *mean* over the tasks, :math:`\sum_k w_k E_k/\sum_k w_k` [J per
    cycle], weights read as shares of cycles. The design minimises :math:`\sum_k w_k E_k`, the
    same minimiser.

The size axis
    The Pareto front is drawn against a *published* quantity, by default the continuous torque
    [N·m] (a larger motor has more); ``size="rotor_inertia_kg_m2"`` or ``"mass_kg"`` (published by
    some records of ``data/motors/``, not by the five first ones) may be chosen. Nothing is
    estimated. For motor and gearbox masses from real catalogues, see :mod:`seadesign.selection`.

Hour-long winding temperature
    For the best candidate of each motor with a thermal model
    (``seadesign.motors.thermal_from_motor``), eq. 6 is integrated for one hour
    (:func:`~seadesign.thermal.winding_temperature_constant_current`) at the RMS current of the
    activity mix with Coulomb friction (the time-weighted mean square of
    :func:`~seadesign.model.motor_current_a`, each task weighted by its weight × its duration).
    A constant current with the same RMS heats the winding like the periodic one when the cycle
    (about a second) is much shorter than the thermal time constants (tens of seconds and more),
    since the copper loss is :math:`i^2R`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ._checks import as_array, as_bool, as_float, as_int, as_nonnegative, as_positive
from .design import FEASIBILITY_RTOL, InfeasibleDesignError, SolverError, design_spring
from .selection import _tasks
from .thermal import ABSOLUTE_ZERO_C, MODEL_CEILING_C
from .model import motor_current_a
from .motors import Motor, MissingMotorDataError, actuator_from_motor, load_catalogue, thermal_from_motor
from .parameters import ActuatorParams
from .selection import pareto_mask  # re-exported: the one implementation (validated, O(n log n))

__all__ = ["design_actuator", "Selection", "LIMITS", "SIZE_MEASURES", "pareto_mask", "hour_winding_temperature_c",
           "mix_rms_current_a",
           "candidate_actuator"]

#: The limits :func:`design_actuator` can apply, each taken from the motor record.
LIMITS = ("velocity", "voltage", "rms_current", "current")
#: Published motor quantities usable as the Pareto front's size axis, with their labels.
SIZE_MEASURES = {
    "continuous_torque_nm": "continuous torque [N·m] (published)",
    "rotor_inertia_kg_m2": "rotor inertia [kg·m²] (published)",
    "mass_kg": "motor mass [kg]",
}
#: The transmission keywords of ``seadesign.motors.actuator_from_motor`` (what ``transmission=`` may hold).
_TRANSMISSION_KEYS = frozenset({"transmission_inertia_kg_m2", "transmission_viscous_nm_s_per_rad",
                                "max_velocity_rad_per_s", "voltage_v"})
#: Candidates above which the sweep runs in parallel (joblib) when ``n_jobs`` allows.
PARALLEL_THRESHOLD = 4000


def candidate_actuator(m: Motor, gear_ratio: float, *, coulomb_friction_nm: float, gear_efficiency: float = 1.0,
                       direction_dependent: bool = False, **transmission) -> ActuatorParams:
    """``seadesign.motors.actuator_from_motor`` with a gear efficiency (constant or direction-dependent).

    Parameters
    ----------
    m : Motor
        The catalogue motor.
    gear_ratio : float
        :math:`r` [-].
    coulomb_friction_nm : float
        Transmission Coulomb friction, motor side [N·m].
    gear_efficiency : float, default 1
        :math:`\\eta` in (0, 1] [-].
    direction_dependent : bool, default False
        See :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`.
    **transmission
        ``transmission_inertia_kg_m2``, ``transmission_viscous_nm_s_per_rad``, ``voltage_v``, … of
        ``seadesign.motors.actuator_from_motor``.

    Notes
    -----
    A motor whose maximum speed is not published gets its published no-load speed at nominal
    voltage as the velocity limit (the speed it cannot exceed at that voltage).
    """
    if not isinstance(m, Motor):
        raise TypeError(f"m must be a catalogue Motor (seadesign.motors.load_catalogue), got {type(m).__name__}")
    unknown = sorted(set(transmission) - _TRANSMISSION_KEYS)
    if unknown:
        raise TypeError(f"transmission: unknown keyword(s) {unknown}; those of actuator_from_motor are "
                        f"{sorted(_TRANSMISSION_KEYS)}")
    if m.max_speed_rad_per_s is None and "max_velocity_rad_per_s" not in transmission:
        transmission = {**transmission, "max_velocity_rad_per_s": "no_load"}  # the published speed it reaches
    eta = as_positive("gear_efficiency", gear_efficiency)  # named as the caller knows it, not as "efficiency"
    if eta > 1.0:
        raise ValueError(f"gear_efficiency must be in (0, 1], got {gear_efficiency!r}")
    act = actuator_from_motor(m, gear_ratio, coulomb_friction_nm=coulomb_friction_nm, **transmission)
    return act.with_gear_efficiency(eta, direction_dependent)


def _limits_for(m: Motor, act: ActuatorParams, limits, inductance: bool, extra: dict) -> tuple[dict, list]:
    """design_spring keyword limits for one motor, and the names of those applied."""
    kw, applied = dict(extra), []
    if "velocity" in limits:
        kw["max_velocity_rad_per_s"] = True
        applied.append("velocity" if m.max_speed_rad_per_s is not None else "velocity (no-load speed)")
    if "voltage" in limits:
        kw["max_voltage_v"] = True
        applied.append("voltage")
        if inductance and m.inductance_h is not None:
            kw["winding_inductance_h"] = m.inductance_h
            applied[-1] = "voltage (with L di/dt)"
    if "rms_current" in limits and m.continuous_current_a is not None:
        kw["max_rms_current_a"] = m.continuous_current_a
        applied.append("rms_current")
    elif "rms_current" in limits:
        kw["max_rms_current_a"] = True  # τ_cont / k_t
        applied.append("rms_current (τ_cont/k_t)")
    if "current" in limits and m.peak_current_a is not None:
        kw["max_current_a"] = m.peak_current_a
        applied.append("current")
    return kw, applied


def mix_rms_current_a(tasks, act, spring) -> float:
    """Time-weighted RMS motor current of an activity mix, Coulomb friction kept [A].

    Each task counts by its share of cycles times its cycle's duration: the winding heats with
    the mean of :math:`i_m^2` over the time spent, not over the cycles.

    Parameters
    ----------
    tasks : LoadTrajectory, Task or sequence of them
        The activities with their weights (shares of cycles; a trajectory counts once).
    act : ActuatorParams
        The actuator of tasks that carry none.
    spring : LinearSpring, PiecewiseLinearSpring or float
        The series spring (a number is a linear compliance [rad/(N·m)]).
    """
    from .design.problem import as_tasks

    tasks = as_tasks(tasks, name="tasks")  # refuses None, an empty list, a list holding anything else
    if not isinstance(act, ActuatorParams):
        raise TypeError(f"act must be ActuatorParams, got {type(act).__name__}")
    num = den = 0.0
    for t in tasks:
        i = motor_current_a(t.trajectory, t.actuator or act, spring, friction=True)
        share = t.weight * t.trajectory.duration_s
        num += share * float(np.mean(i * i))
        den += share
    return math.sqrt(num / den) if den > 0 else 0.0


def hour_winding_temperature_c(m: Motor, act: ActuatorParams, rms_current_a: float, duration_s: float = 3600.0,
                               ambient_temperature_c: float = 25.0) -> float:
    """Winding temperature after ``duration_s`` at a constant RMS current (eq. 6) [°C]; NaN without thermal data.

    Parameters
    ----------
    m : Motor
        Gives the thermal network (``seadesign.motors.thermal_from_motor``).
    act : ActuatorParams
        Gives the winding resistance at ambient.
    rms_current_a : float
        RMS winding current [A].
    duration_s : float, default 3600
        Duration [s].
    ambient_temperature_c : float, default 25
        [°C].

    Returns
    -------
    float
        The winding temperature, ``inf`` when eq. 6 runs away (the copper coefficient makes the
        loss grow faster than the network sheds it), NaN when the motor has no thermal model.

    Raises
    ------
    TypeError, ValueError
        Naming ``m``, ``act``, ``rms_current_a`` (finite, non-negative), ``duration_s`` (finite,
        positive) or ``ambient_temperature_c`` (a temperature): a bad argument is refused, never
        answered with a sentinel.
    """
    from .motors import MissingThermalDataError
    from .thermal import ThermalRunawayError, winding_temperature_constant_current

    # every argument checked first, so that each sentinel means one thing: NaN only "no thermal data",
    # inf only "thermal runaway"
    if not isinstance(m, Motor):
        raise TypeError(f"m must be a Motor, got {type(m).__name__}")
    if not isinstance(act, ActuatorParams):
        raise TypeError(f"act must be an ActuatorParams, got {type(act).__name__}")
    rms_current_a = as_nonnegative("rms_current_a", rms_current_a)
    duration_s = as_positive("duration_s", duration_s)
    ambient_temperature_c = as_float("ambient_temperature_c", ambient_temperature_c)
    if not ABSOLUTE_ZERO_C < ambient_temperature_c < MODEL_CEILING_C:
        raise ValueError(f"ambient_temperature_c must be a temperature in ({ABSOLUTE_ZERO_C}, {MODEL_CEILING_C}) °C, "
                         f"got {ambient_temperature_c!r}")
    try:
        th = thermal_from_motor(m, ambient_temperature_c=ambient_temperature_c)
    except MissingThermalDataError:
        return float("nan")
    try:
        res = winding_temperature_constant_current(rms_current_a, duration_s, act, th, n_points=61)
    except ThermalRunawayError:
        return float("inf")
    return float(res.winding_c[-1])


def _one(m: Motor, r: float, tasks, base: dict, limits, inductance, extra, segments, model, design_kw) -> dict:
    none = dict(feasible=False, feasible_stand_in=False, compliance_mrad_per_nm=np.nan, energy_j=np.nan,
                energy_convex_j=np.nan, energy_exact_j=np.nan, energy_no_regen_j=np.nan, rms_current_a=np.nan,
                peak_velocity_rad_per_s=np.nan, method="", status="", _design=None)
    try:
        act = candidate_actuator(m, r, **base)
    except MissingMotorDataError as exc:  # the record cannot be modelled: a row that says why, not a crash
        return {"motor": m.name, "gear_ratio": float(r), "limits": "", "model": model,
                "binding": f"not modelled: {exc}", **none}
    kw, applied = _limits_for(m, act, limits, inductance, extra)
    row = {"motor": m.name, "gear_ratio": float(r), "limits": ", ".join(applied), "model": model}
    try:
        d = design_spring(tasks, act, segments=segments, model=model, **kw, **design_kw)
    except InfeasibleDesignError as exc:
        row.update(binding=", ".join(exc.conflicts), **none)
        return row
    except SolverError as exc:
        row.update(binding=f"solver: {exc.status}", **none)
        return row
    comp = d.spring.compliance_rad_per_nm if segments == 1 else float(np.max(d.spring.compliances_rad_per_nm))
    # called feasible only if every limit holds with friction kept (a stand-in design may break one)
    broken = [f"{k} {v:.4g} > {b:.4g}" for k, (v, b) in d.limits_with_friction.items()
              if not v <= b * (1 + FEASIBILITY_RTOL)]
    row.update(feasible=not broken, feasible_stand_in=True,
               binding="breaks with friction kept: " + ", ".join(broken) if broken
               else ", ".join(d.active_constraints) or "none",
               compliance_mrad_per_nm=1e3 * comp,
               # design_spring's energies are already the weighted mean per cycle (it normalises the weights)
               energy_j=d.energy_exact_j if model == "true" else d.energy_convex_j,
               energy_convex_j=d.energy_convex_j, energy_exact_j=d.energy_exact_j,
               energy_no_regen_j=d.energy_no_regen_j,
               rms_current_a=mix_rms_current_a(tasks, act, d.spring),
               peak_velocity_rad_per_s=d.peak_velocity_rad_per_s, method=d.method, status=d.status, _design=d)
    return row


def _chunk(jobs, tasks, base, limits, inductance, extra, segments, model, design_kw):
    return [_one(m, r, tasks, base, limits, inductance, extra, segments, model, design_kw) for m, r in jobs]


@dataclass(frozen=True)
class Selection:
    """The result of :func:`design_actuator`.

    Attributes
    ----------
    candidates : pandas.DataFrame
        One row per motor × gear ratio: ``motor``, ``gear_ratio``, ``limits`` (applied), ``model``,
        ``feasible`` (every limit met with friction kept), ``feasible_stand_in`` (a design was
        found under the model's own limits: for the stand-in a design that then breaks a limit
        with friction kept has ``feasible`` False), ``binding`` (active constraints of a feasible
        design, those in conflict, or "breaks with friction kept: …" with the values),
        ``compliance_mrad_per_nm`` (largest segment's for a nonlinear spring), ``energy_j`` (the
        model's energy: eq. 8 for ``"true"``, eq. 9 for ``"convex"``), ``energy_convex_j``
        (eq. 9), ``energy_exact_j`` (eq. 8), ``energy_no_regen_j`` — all per cycle, weighted mean
        over the tasks [J] — ``rms_current_a`` (activity mix, with friction) and
        ``peak_velocity_rad_per_s``, ``method`` and ``status`` (the solver of a design and what it
        knows: ``"optimal"``, or ``"bounded"`` for eq. 10's spring on the true model with a gap to its
        certified bound; empty without a design). A motor whose record cannot be modelled (e.g. no
        viscous friction) has rows with ``binding`` "not modelled: …".
    best : pandas.DataFrame
        The best feasible candidate of each motor (lowest ``energy_j``), with the motor's size measure,
        its hour-long winding temperature (eq. 6, NaN without thermal data), the motor's maximum
        winding temperature, and ``pareto`` (on the energy–size front).
    designs : dict
        ``motor -> SpringDesign`` of the best candidates.
    size : str
        The column used as the Pareto front's second axis; ``size_label`` says what it is.
    size_label : str
        Axis label.
    elapsed_s : float
        Wall time of the sweep [s].
    model : str
        ``"true"`` or ``"convex"``: the model the springs were designed on.
    """

    candidates: object
    best: object
    designs: dict
    size: str
    size_label: str
    elapsed_s: float
    model: str = "true"

    @property
    def pareto(self):
        """The rows of ``best`` on the Pareto front, by increasing size."""
        return self.best[self.best["pareto"]].sort_values(self.size)

    def spec(self, **options):
        """The selection's spec sheet (:func:`seadesign.spec.spec_sheet`): dict, JSON, CSV, Markdown and a figure.

        Parameters
        ----------
        **options
            Passed to :func:`seadesign.spec.spec_sheet`.
        """
        from .spec import spec_sheet

        return spec_sheet(self, **options)

    @property
    def winner(self) -> str:
        """The motor of the lowest-energy feasible candidate overall."""
        if self.best.empty:
            raise InfeasibleDesignError("no motor has a feasible candidate", [])
        return str(self.best.sort_values("energy_j").iloc[0]["motor"])


def design_actuator(tasks, motors=None, gear_ratios=None, *, weights=None, coulomb_friction_nm: float,
                    gear_efficiency: float = 1.0, direction_dependent: bool = False, segments: int = 1,
                    limits=LIMITS, inductance: bool = False, max_elongation_rad: float | None = None,
                    size: str = "continuous_torque_nm", transmission: dict | None = None,
                    ambient_temperature_c: float = 25.0, n_jobs: int | None = None, progress: bool = True,
                    model: str = "true", **design_kwargs) -> Selection:
    r"""Co-select motor, gear ratio and series spring for one or several activities.

    Parameters
    ----------
    tasks : LoadTrajectory, Task or sequence of them
        The activities, one cycle each (e.g. :func:`seadesign.data.gait <seadesign.gait_data.gait>`).
    motors : dict, sequence of str or of Motor, optional
        The motors; the whole catalogue by default (``seadesign.motors.load_catalogue``).
    gear_ratios : array_like
        Gear ratios to try [-].
    weights : sequence of float, optional
        Activity weights (shares of cycles); those of the tasks otherwise.
    coulomb_friction_nm : float
        Transmission Coulomb friction, motor side [N·m] (the transmission's, not the motor's:
        no default).
    gear_efficiency : float, default 1
        Transmission efficiency :math:`\eta` [-].
    direction_dependent : bool, default False
        ``True``: :math:`\eta` driving, :math:`1/\eta` back-driven
        (:meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`); the design minimises
        exact energy (eq. 8) with the true model, its convex approximation (eq. 9 with a
        load-dependent Coulomb level) with ``model="convex"``.
    segments : int, default 1
        1 for a linear series spring; more for a piecewise-linear one.
    limits : sequence of str, default all of ``LIMITS``
        Which limits to apply: ``"velocity"`` (the motor's maximum speed), ``"voltage"`` (its
        nominal voltage), ``"rms_current"`` (its continuous current, or :math:`\tau_{cont}/k_t`
        when only the torque is published), ``"current"`` (its peak current, when published —
        none of the present records publishes one). Met with the transmission's Coulomb friction
        kept (the true model), or neglected in the design and checked with it (``model="convex"``;
        :mod:`seadesign.design.drive_limits`).
    inductance : bool, default False
        Include :math:`L\,di/dt` in the voltage limit (motors with a published inductance).
    max_elongation_rad : float, optional
        Series spring elongation limit [rad].
    size : str, default "continuous_torque_nm"
        The Pareto front's second axis, a key of ``SIZE_MEASURES``.
    transmission : dict, optional
        More keywords of ``seadesign.motors.actuator_from_motor``
        (``transmission_inertia_kg_m2``, ``transmission_viscous_nm_s_per_rad``).
    ambient_temperature_c : float, default 25
        For the hour-long winding temperature [°C].
    n_jobs : int, optional
        joblib workers for a large sweep (more than ``PARALLEL_THRESHOLD`` candidates); ``1``
        never parallelises; default: all cores.
    progress : bool, default True
        Show a tqdm progress bar.
    model : {"true", "convex"}, default "true"
        ``"true"``: each spring minimises eq. 8 under every limit with friction kept (a linear
        spring exactly; eq. 10's spring, ``segments > 1``, with its certified bound, see
        :func:`~seadesign.design.design_spring`). ``"convex"``: the paper's stand-in (eq. 9, limits
        with friction neglected), every design checked with friction kept.
    **design_kwargs
        More arguments of :func:`~seadesign.design.design_spring` (``objective``, ``aggregate``,
        ``compliance_tolerance``, ``max_torque_nm``, ...).

    Returns
    -------
    Selection

    Examples
    --------
    >>> import seadesign as sd
    >>> from seadesign.data import gait
    >>> sel = design_actuator([gait("walk_Winter", "ankle")], ["tmotor_u8_kv100_table_i"], [50, 100],
    ...                       coulomb_friction_nm=0.036, progress=False)
    >>> list(sel.candidates["gear_ratio"])
    [50.0, 100.0]
    """
    import pandas as pd
    from tqdm import tqdm

    t0 = time.perf_counter()
    task_list = _tasks(tasks, weights)
    motor_list = _motors(motors)
    if gear_ratios is None:
        raise TypeError("gear_ratios is required (an array of gear ratios)")
    # checked as given: a string, a boolean or a string element is refused, never converted
    ratios = as_array("gear_ratios", gear_ratios if isinstance(gear_ratios, (list, tuple, np.ndarray))
                      else [gear_ratios])
    if np.any(ratios <= 0):
        raise ValueError(f"gear_ratios must be positive, got min {ratios.min()!r}")
    if isinstance(limits, str) or not isinstance(limits, (list, tuple, set, frozenset)):
        raise TypeError(f"limits must be a sequence of names from {LIMITS}, got {limits!r:.80}")
    bad = {x for x in limits if not isinstance(x, str)} or set(limits) - set(LIMITS)
    if bad:
        raise ValueError(f"limits must be a sequence of {LIMITS}, got {sorted(bad)!r}")
    if size not in SIZE_MEASURES:
        raise ValueError(f"size must be one of {sorted(SIZE_MEASURES)}, got {size!r}")
    missing = [m.name for m in motor_list if getattr(m, size) is None]
    if missing:
        raise ValueError(f"size={size!r} is not published for motor(s) {missing}; choose another size measure")
    segments = as_int("segments", segments, minimum=1)
    if model not in ("true", "convex"):
        raise ValueError(f"model must be 'true' (eq. 8, limits with friction kept) or 'convex' (the paper's "
                         f"stand-in), got {model!r}")
    ambient_temperature_c = as_float("ambient_temperature_c", ambient_temperature_c)
    if not ABSOLUTE_ZERO_C < ambient_temperature_c < MODEL_CEILING_C:
        raise ValueError(f"ambient_temperature_c must be a temperature in ({ABSOLUTE_ZERO_C}, {MODEL_CEILING_C}) °C, "
                         f"got {ambient_temperature_c!r}")
    if transmission is not None and not isinstance(transmission, dict):
        raise TypeError(f"transmission must be a dict of actuator_from_motor keywords, got {transmission!r:.80}")
    unknown = sorted(set(transmission or {}) - _TRANSMISSION_KEYS)
    if unknown:
        raise TypeError(f"transmission: unknown keyword(s) {unknown}; allowed: {sorted(_TRANSMISSION_KEYS)}")
    if n_jobs is not None:
        n_jobs = as_int("n_jobs", n_jobs)
        if n_jobs == 0 or n_jobs < -1:
            raise ValueError(f"n_jobs must be a positive number of workers or -1 (all cores), got {n_jobs!r}")
    progress = as_bool("progress", progress)
    base = dict(coulomb_friction_nm=as_nonnegative("coulomb_friction_nm", coulomb_friction_nm),
                gear_efficiency=as_positive("gear_efficiency", gear_efficiency),
                direction_dependent=as_bool("direction_dependent", direction_dependent), **(transmission or {}))
    extra = {} if max_elongation_rad is None else {"max_elongation_rad": max_elongation_rad}
    jobs = [(m, float(r)) for m in motor_list for r in ratios]
    args = (task_list, base, tuple(limits), as_bool("inductance", inductance), extra, segments, model, design_kwargs)
    parallel = len(jobs) > PARALLEL_THRESHOLD and n_jobs != 1
    if parallel:
        from joblib import Parallel, delayed

        workers = n_jobs or -1
        size_chunk = max(1, len(jobs) // 32)
        chunks = [jobs[k:k + size_chunk] for k in range(0, len(jobs), size_chunk)]
        gen = Parallel(n_jobs=workers, return_as="generator")(delayed(_chunk)(c, *args) for c in chunks)
        rows = []
        for part in tqdm(gen, total=len(chunks), disable=not progress, desc="motor × gear ratio (chunks)"):
            rows.extend(part)
    else:
        rows = [_one(m, r, *args) for m, r in tqdm(jobs, disable=not progress, desc="motor × gear ratio")]
    designs_all = [row.pop("_design") for row in rows]
    cand = pd.DataFrame(rows)
    best_rows, designs = [], {}
    by_name = {m.name: m for m in motor_list}
    for name in [m.name for m in motor_list]:
        sub = cand[(cand["motor"] == name) & cand["feasible"]]
        if sub.empty:
            continue
        k = int(sub["energy_j"].idxmin())
        m = by_name[name]
        d = designs_all[k]
        designs[name] = d
        act = candidate_actuator(m, cand.at[k, "gear_ratio"], **base)
        row = cand.loc[k].to_dict()
        row[size] = getattr(m, size)
        row["winding_1h_c"] = hour_winding_temperature_c(m, act, row["rms_current_a"],
                                                         ambient_temperature_c=ambient_temperature_c)
        row["max_winding_c"] = m.max_winding_temperature_c if m.max_winding_temperature_c is not None else np.nan
        best_rows.append(row)
    best = pd.DataFrame(best_rows)
    if not best.empty:
        best["pareto"] = pareto_mask(best["energy_j"], best[size])
    return Selection(cand, best, designs, size, SIZE_MEASURES[size], time.perf_counter() - t0, model)


def _motors(motors) -> list:
    if motors is None:
        return list(load_catalogue().values())
    if isinstance(motors, dict):
        items = list(motors.values())
    elif isinstance(motors, (str, Motor)):
        items = [motors]
    elif isinstance(motors, (list, tuple)):
        items = list(motors)
    else:
        raise TypeError(f"motors must be a motor name, a Motor, a dict or a sequence of them, got "
                        f"{type(motors).__name__} {motors!r:.60}")
    if not items:
        raise ValueError("motors must name at least one motor, got an empty sequence")
    cat = None
    out = []
    for item in items:
        if isinstance(item, Motor):
            out.append(item)
        elif isinstance(item, str):
            cat = cat or load_catalogue()
            if item not in cat:
                raise ValueError(f"motors: unknown motor {item!r}; the catalogue has {sorted(cat)}")
            out.append(cat[item])
        else:
            raise TypeError(f"motors must hold motor names or Motor records, got {type(item).__name__}")
    return out


