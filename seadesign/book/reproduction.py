"""The paper's quantitative claims recomputed from the (synthetic) bench data.

Each function returns plain numbers or tidy frames; the notebooks plot them
and :func:`seadesign.book.claims.scorecard` lists every claim beside the
paper's value. No value of the paper is typed here: they are all in
``seadesign.book.claims.CLAIMS``.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from .. import data as _data
from ..design import design_spring
from ..energy import electrical_energy_per_cycle, energy_convex, energy_exact
from ..friction import identify_friction, motor_side_torque_nm, spring_side_torque_nm
from ..parameters import ActuatorParams, ThermalParams
from ..thermal import runaway_current_a, winding_temperature, winding_temperature_constant_current
from ..trajectories import LoadTrajectory

__all__ = [
    "thermal_check",
    "hour_at_current",
    "friction_check",
    "optimal_compliances",
    "figure7_table",
    "figure7_shape",
    "figure7_curves",
    "bench_compliance_sweep",
    "virtual_sweep",
    "sweep_cache_dir",
    "sweep_summary",
    "predicted_rms_current",
    "most_motion_stack",
    "beyond_summary",
]

def _runs(bench: pd.DataFrame):
    return bench.groupby(["frequency_hz", "stack_springs", "trial"], sort=True)


def thermal_check(bench: pd.DataFrame, actuator: ActuatorParams, thermal: ThermalParams) -> dict:
    """Winding temperature from each trial's measured current (eq. 6, Sec. III-A).

    Parameters
    ----------
    bench : DataFrame
        Bench logs (:func:`seadesign.data.load_bench`).
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    thermal : ThermalParams
        Thermal network of the winding (Table I, eq. 6).

    Returns
    -------
    dict
        ``per_trial`` (frame: frequency, stack, trial, RMS current, largest
        change from the measured current, from the constant RMS current, and the
        simulation's true change), ``hottest`` (the key of the trial with the
        highest RMS current), ``trace`` and ``rms_trace`` (its
        :class:`~seadesign.thermal.ThermalResult` for the measured and the RMS current).
    """
    rows, traces = [], {}
    for key, g in _runs(bench):
        i = g["motor_current_a"].to_numpy()
        t = g["time_s"].to_numpy()
        res = winding_temperature(t, i, actuator, thermal)
        rms = float(np.sqrt(np.mean(i**2)))
        res_rms = winding_temperature(t, np.full(t.size, rms), actuator, thermal)
        traces[key] = (res, res_rms, (t, i))
        row = dict(zip(["frequency_hz", "stack_springs", "trial"], key))
        row.update(rms_current_a=rms, max_change_k=res.max_rise_k, max_change_rms_k=res_rms.max_rise_k,
                   duration_s=float(t[-1] - t[0] + (t[1] - t[0])))
        if "true_winding_temperature_c" in g:
            tw = g["true_winding_temperature_c"].to_numpy()
            row["true_max_change_k"] = float(np.max(np.abs(tw - thermal.ambient_temperature_c)))
        rows.append(row)
    per = pd.DataFrame(rows)
    hot = per.loc[per["rms_current_a"].idxmax()]
    key = (hot["frequency_hz"], hot["stack_springs"], hot["trial"])
    trace, rms_trace, current = traces[key]
    return {"per_trial": per, "hottest": key, "trace": trace, "rms_trace": rms_trace, "hottest_current": current}


def hour_at_current(actuator: ActuatorParams, thermal: ThermalParams, current_a: float, duration_s: float,
                    target_c: float) -> dict:
    """Winding temperature after an hour at a constant RMS current, and what would give the paper's value.

    Returns the temperature with eq. 6 as written (resistance rising with
    temperature), without the copper coefficient, with the per-phase
    resistance (half the terminal resistance) and with the three-phase loss
    :math:`\\tfrac32 i_q^2 R_{phase}` (0.75 of the terminal resistance), the
    current that gives ``target_c`` under eq. 6, the resistance that would, and
    the ambient temperature that would.

    Parameters
    ----------
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    thermal : ThermalParams
        Thermal network of the winding (Table I, eq. 6).
    current_a : float
        Constant RMS current [A].
    duration_s : float
        Duration [s].
    target_c : float
        The temperature to reconcile (the paper's, :mod:`~seadesign.book.claims`) [°C].
    """
    def final(i, th=thermal):
        return float(winding_temperature_constant_current(i, duration_s, actuator, th, n_points=2).winding_c[-1])

    no_cu = thermal.replace(copper_coefficient_per_k=0.0)
    hi = min(2.0 * current_a, runaway_current_a(actuator, thermal))
    while True:  # the bracket's upper end: the largest current (up to twice the given one) eq. 6 can still model
        try:
            final(hi)
            break
        except ValueError:  # thermal runaway within the duration
            hi *= 0.95
    current_for_target = brentq(lambda i: final(i) - target_c, 0.1, hi)
    rise = final(current_a) - thermal.ambient_temperature_c

    def final_with_resistance(r_ohm):
        return float(winding_temperature_constant_current(current_a, duration_s, actuator.replace(resistance_ohm=r_ohm),
                                                          thermal, n_points=2).winding_c[-1])

    return {
        "final_c": final(current_a),
        "final_per_phase_resistance_c": final_with_resistance(actuator.resistance_ohm / 2),
        "final_three_phase_power_c": final_with_resistance(0.75 * actuator.resistance_ohm),
        "final_without_copper_coefficient_c": final(current_a, no_cu),
        "current_for_target_a": current_for_target,
        "ambient_for_target_c": target_c - rise,
        "resistance_for_target_ohm": brentq(
            lambda r: float(winding_temperature_constant_current(current_a, duration_s, actuator.replace(resistance_ohm=r),
                                                                 thermal, n_points=2).winding_c[-1]) - target_c,
            0.01, actuator.resistance_ohm),
    }


def most_motion_stack(bench: pd.DataFrame) -> int:
    """The stack whose trials move the motor most (largest RMS motor velocity): the one friction is best seen on.

    Parameters
    ----------
    bench : DataFrame
        Bench logs with derived columns.
    """
    v = bench.groupby("stack_springs")["motor_velocity_rad_per_s"].apply(lambda x: float(np.sqrt(np.mean(x**2))))
    return int(v.idxmax())


def friction_check(bench: pd.DataFrame, actuator: ActuatorParams, stack: int | None = None,
                   deadband_rad_per_s: float = 0.5,
                   motor_viscous_nm_s_per_rad: float = 0.0) -> dict:
    """Friction fit (eq. 13) on one stack's trials, and the RMS errors of eqs. 12 and 13 per frequency.

    The fit uses every frequency of ``stack`` (by default the stack that moves
    the motor most, :func:`most_motion_stack`). Eq. 12's motor-side viscous term uses
    ``motor_viscous_nm_s_per_rad`` (0 by default: the paper lumps all viscous
    friction into the transmission, Sec. III-B).

    Parameters
    ----------
    bench : DataFrame
        Bench logs with derived columns.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    stack : int, optional
        Stack whose trials are fitted (default: :func:`most_motion_stack`).
    deadband_rad_per_s : float, default 0.5
        Velocity dead band of the fit [rad/s].
    motor_viscous_nm_s_per_rad : float, default 0
        Motor-side viscous coefficient of eq. 12 [N·m·s/rad].
    """
    if stack is None:
        stack = most_motion_stack(bench)
    g = bench[bench.stack_springs == stack]
    if g.empty:
        raise ValueError(f"stack={stack!r}: no trials with that many springs in the data")
    fit = identify_friction(g.sensor_torque_nm, g.spring_torque_nm, g.motor_velocity_rad_per_s, actuator.gear_ratio,
                            velocity_deadband_rad_per_s=deadband_rad_per_s)
    rows = []
    for f, gf in g.groupby("frequency_hz"):
        m13 = spring_side_torque_nm(gf.spring_torque_nm, gf.motor_velocity_rad_per_s, actuator.gear_ratio,
                                    max(fit.coulomb_nm, 0.0), max(fit.viscous_nm_s_per_rad, 0.0))
        m12 = motor_side_torque_nm(gf.motor_current_a, gf.motor_velocity_rad_per_s, gf.motor_acceleration_rad_per_s2,
                                   actuator, motor_viscous_nm_s_per_rad)
        y = gf.sensor_torque_nm.to_numpy()
        rows.append({"frequency_hz": f, "rms_eq12_mnm": 1e3 * float(np.sqrt(np.mean((y - m12) ** 2))),
                     "rms_eq13_mnm": 1e3 * float(np.sqrt(np.mean((y - m13) ** 2)))})
    return {"fit": fit, "rms": pd.DataFrame(rows), "stack": int(stack)}


def optimal_compliances(bench: pd.DataFrame, actuator: ActuatorParams, frequencies_hz=None, solver_method: str = "auto"):
    """Optimal linear compliance (eq. 9) per frequency, from the reference and from each measured trial.

    Returns a frame with one row per trial: the optimum from the measured
    trajectory, the measured position and torque amplitudes (first harmonic)
    and their ratio, and the reference optimum (eq. 11 as commanded).

    Parameters
    ----------
    bench : DataFrame
        Bench logs with derived columns.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    frequencies_hz : sequence, optional
        Frequencies to include (all by default).
    solver_method : str, default "auto"
        ``method`` of :func:`~seadesign.design.design_spring`.
    """
    rows = []
    for key, g in _runs(bench):
        f = key[0]
        if frequencies_hz is not None and f not in frequencies_hz:
            continue
        tr = _data.trial_trajectory(g)
        best = design_spring(tr, actuator, method=solver_method)
        n = tr.n_samples
        cycles = int(round(n * tr.dt_s * f))
        q1 = 2 * abs(np.fft.rfft(tr.position_rad)[cycles]) / n
        q_ref = 2 * abs(np.fft.rfft(g["reference_load_position_rad"].to_numpy())[cycles]) / n
        t1 = 2 * abs(np.fft.rfft(tr.torque_nm)[cycles]) / n
        ref = design_spring(LoadTrajectory.sinusoid(f), actuator, method=solver_method)
        rows.append({"frequency_hz": f, "stack_springs": key[1], "trial": key[2],
                     "optimum_measured_mrad_per_nm": 1e3 * best.compliance_rad_per_nm,
                     "optimum_reference_mrad_per_nm": 1e3 * ref.compliance_rad_per_nm,
                     "position_amplitude_rad": q1, "reference_position_amplitude_rad": q_ref,
                     "torque_amplitude_nm": t1,
                     "amplitude_ratio_mrad_per_nm": 1e3 * q1 / t1})
    return pd.DataFrame(rows)


def figure7_table(bench: pd.DataFrame, actuator: ActuatorParams, compliances: dict) -> pd.DataFrame:
    """Per-cycle energy of every trial: electrical (current × eq. 5 voltage) and convex (eq. 9).

    ``compliances`` maps stack size to nominal compliance [rad/(N·m)]. The
    convex prediction uses each cycle's measured load position and spring
    torque, as the paper did.

    Parameters
    ----------
    bench : DataFrame
        Bench logs with derived columns.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    compliances : dict
        ``{stack size: nominal compliance [rad/(N·m)]}``.
    """
    rows = []
    for (f, n, trial), g in _runs(bench):
        e_el = electrical_energy_per_cycle(g.time_s, g.motor_current_a, g.supply_voltage_v, f)
        alpha = compliances[int(n)]
        for k, (c, tr) in enumerate(zip(e_el, _data.cycle_trajectories(g))):
            rows.append({"frequency_hz": f, "stack_springs": int(n), "compliance_mrad_per_nm": 1e3 * alpha,
                         "trial": int(trial), "cycle": k, "electrical_j": float(c),
                         "convex_j": energy_convex(tr, actuator, alpha)})
    return pd.DataFrame(rows)


def figure7_curves(bench: pd.DataFrame, actuator: ActuatorParams, compliances_rad_per_nm) -> dict:
    """Eq. 9 against compliance for the measured trajectories of each frequency (mean per cycle over its trials).

    Parameters
    ----------
    bench : DataFrame
        Bench logs with derived columns.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    compliances_rad_per_nm : array_like
        Compliances of the curve [rad/(N·m)].

    Returns
    -------
    dict
        ``{frequency_hz: (compliances [mrad/(N·m)], energy per cycle [J])}``.
    """
    from ..energy import energy_convex_curve

    x = np.asarray(compliances_rad_per_nm, dtype=float)
    out = {}
    for f, gf in bench.groupby("frequency_hz"):
        curves = []
        for _, g in gf.groupby(["stack_springs", "trial"]):
            tr = _data.trial_trajectory(g)
            cycles = int(round(tr.n_samples * tr.dt_s * f))
            curves.append(energy_convex_curve(tr, actuator, x) / cycles)
        out[float(f)] = (1e3 * x, np.mean(curves, axis=0))
    return out


def figure7_shape(table: pd.DataFrame, optima: pd.DataFrame) -> pd.DataFrame:
    """Per frequency: which stack has the least mean measured energy, is the mean curve convex, and where the optimum is.

    Parameters
    ----------
    table : DataFrame
        :func:`figure7_table`.
    optima : DataFrame
        :func:`optimal_compliances`."""
    rows = []
    for f, g in table.groupby("frequency_hz"):
        m = g.groupby("compliance_mrad_per_nm")[["electrical_j", "convex_j"]].mean().sort_index()
        x = m.index.to_numpy()
        slopes = np.diff(m["electrical_j"].to_numpy()) / np.diff(x)
        opt = optima[optima.frequency_hz == f]["optimum_measured_mrad_per_nm"].mean()
        k = int(np.argmin(m["electrical_j"].to_numpy()))
        neighbours = x[max(k - 1, 0)], x[min(k + 1, x.size - 1)]
        rows.append({"frequency_hz": f, "best_stack_mrad_per_nm": float(x[k]),
                     "best_convex_stack_mrad_per_nm": float(x[int(np.argmin(m["convex_j"].to_numpy()))]),
                     "measured_curve_convex": bool(np.all(np.diff(slopes) >= 0)),
                     "optimum_mrad_per_nm": float(opt),
                     "optimum_between_neighbours": bool(neighbours[0] <= opt <= neighbours[1]),
                     "mean_abs_error_pct": float(100 * np.mean(np.abs(g.convex_j - g.electrical_j) / g.electrical_j))})
    return pd.DataFrame(rows)


def predicted_rms_current(actuator: ActuatorParams, frequency_hz: float, compliance_rad_per_nm: float) -> float:
    """RMS motor current that eq. 1 predicts for the commanded eq. 11 trajectory [A].

    Parameters
    ----------
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    frequency_hz : float
        Load frequency [Hz].
    compliance_rad_per_nm : float
        Spring compliance [rad/(N·m)].
    """
    from ..model import motor_current_a

    f, alpha = frequency_hz, compliance_rad_per_nm
    tr = LoadTrajectory.sinusoid(f, cycles=1)
    return float(np.sqrt(np.mean(motor_current_a(tr, actuator, alpha) ** 2)))


def beyond_summary(actuator: ActuatorParams, body_mass_kg: float = 70.0, draws: int = 10000, seed: int = 1,
                   gear_ratios=None) -> pd.DataFrame:
    """What the paper did not do (Chapter 6), on the public gait data (``data/gait``), as rows for the scorecard.

    Parameters
    ----------
    actuator : ActuatorParams
        Motor and transmission parameters (Table I) at the paper's gear ratio.
    body_mass_kg : float, default 70
        Body mass that scales the torques [kg].
    draws : int, default 10000
        Monte Carlo draws.
    seed : int, default 1
        Monte Carlo seed.
    gear_ratios : array_like, optional
        Ratios of the gear sweeps (default 60 ratios from 5 to 150, log-spaced) [-].
    """
    from .. import atlas, data

    ratios = np.geomspace(5, 150, 60) if gear_ratios is None else np.asarray(gear_ratios, dtype=float)
    limits = atlas.paper_limits()
    walk = data.gait("walk_Winter", "knee", body_mass_kg)
    ankle = data.gait("walk_Winter", "ankle", body_mass_kg)
    b = atlas.best_gear_ratio(walk, actuator, ratios, limits)
    act = actuator.replace(gear_ratio=b["best_ratio"])
    at_paper = atlas.design_cell(walk, actuator, limits, ThermalParams.table_i())
    lin = design_spring(walk, act, model="true", **limits)  # the true model, as the atlas's sweep that chose r
    rigid = energy_exact(walk, act, 0.0)
    nl = atlas.nonlinear_gain(ankle, actuator.replace(gear_ratio=atlas.best_gear_ratio(ankle, actuator, ratios, limits)
                                                      ["best_ratio"]), limits)
    import warnings

    from ..plausibility import PlausibilityWarning

    with warnings.catch_warnings():  # the per-kilogram load (1 kg) is deliberate: the study scales it by mass
        warnings.simplefilter("ignore", PlausibilityWarning)
        per_kg = data.gait("walk_Winter", "knee", 1.0)
    var = atlas.variation_study(per_kg, act, limits, body_mass_kg, draws=draws, seed=seed)
    t = var["table"].set_index("design")
    rows = [
        (f"knee, walking (Winter), {body_mass_kg:g} kg, Table I limits at r = {actuator.gear_ratio:g}",
         "feasible" if at_paper["feasible"] else f"infeasible ({at_paper['conflicts']} limit)"),
        ("best gear ratio for knee walking (sweep 5–150, 60 ratios)",
         f"r = {b['best_ratio']:.1f} (feasible {b['window'][0]:.1f}–{b['window'][1]:.1f}): "
         f"{1e3 * lin.compliance_rad_per_nm:.2f} mrad/(N·m), {lin.energy_exact_j:.2f} J/cycle by eq. 8 (limits with "
         f"friction kept) vs {rigid:.2f} J rigid ({100 * (1 - lin.energy_exact_j / rigid):.0f} % less)"),
        ("nonlinear ankle spring, walking, 12 segments (eq. 10, designed on the stand-in)",
         f"{nl['saving_j']:.2f} J/cycle ({nl['saving_pct']:.1f} %) below the best linear spring by eq. 9; "
         f"{nl['linear'].energy_exact_j - nl['nonlinear'].energy_exact_j:.2f} J/cycle by eq. 8"),
        ("Monte Carlo violation rate (50–110 kg, cadence ±15 %, spring ±10 %, motor ±5 %)",
         f"nominal {t.loc['nominal', 'violation_pct']:.1f} %, robust {t.loc['robust', 'violation_pct']:.1f} % "
         f"({draws} draws)"),
        ("peak electrical power of the knee walking optimum",
         f"{lin.peak_power_w:.1f} W at r = {b['best_ratio']:.1f}"),
    ]
    return pd.DataFrame(rows, columns=["beyond the paper", "result"])


def bench_compliance_sweep(config, actuator: ActuatorParams, frequency_hz: float, compliances_rad_per_nm) -> pd.DataFrame:
    """Run the simulated bench with virtual springs of any compliance, and compare energy with eq. 9.

    The bench had only four stacks; a simulator can try any spring. Each virtual
    spring runs one trial (``config.cycles`` logged cycles); returned per
    compliance: mean electrical energy per cycle (current × eq. 5 voltage), the
    eq. 9 prediction from that run's measured trajectory, and the eq. 9 optimum
    of that trajectory.

    Parameters
    ----------
    config : seadesign.testbed.BenchConfig
        Bench configuration (e.g. from the data set's manifest).
    actuator : ActuatorParams
        Motor and transmission parameters (Table I) of the simulated bench and of eq. 9.
    frequency_hz : float
        Load frequency [Hz].
    compliances_rad_per_nm : sequence of float
        Virtual spring compliances [rad/(N·m)].
    """
    from ..testbed import simulate_trials

    alphas = [float(a) for a in compliances_rad_per_nm]
    logs = simulate_trials(config, frequency_hz, [(0, k + 1) for k in range(len(alphas))], actuator,
                           compliances_rad_per_nm=alphas)
    rows = []
    for a, log in zip(alphas, logs):
        g = _data.add_derived_columns(log, a, actuator)
        e = electrical_energy_per_cycle(g.time_s, g.motor_current_a, g.supply_voltage_v, frequency_hz)
        tr = _data.trial_trajectory(g)
        cycles = e.size
        rows.append({"compliance_mrad_per_nm": 1e3 * a, "electrical_j": float(e.mean()),
                     "convex_j": energy_convex(tr, actuator, a) / cycles,
                     "optimum_mrad_per_nm": 1e3 * design_spring(tr, actuator).compliance_rad_per_nm})
    return pd.DataFrame(rows)


def sweep_cache_dir() -> Path | None:
    """Folder where :func:`virtual_sweep` keeps its results between notebooks, or None (no file cache).

    Chapter 5, the scorecard and the landing page show the same sweep, each in its own
    kernel; the first computes it, the others read it. The folder is
    ``$SEADESIGN_CACHE_DIR`` when that variable is set (an empty value turns the cache
    off), else ``_build/.cache`` of the source checkout the package runs from (``make
    clean`` empties it), else None (an installed package: every call simulates).
    """
    env = os.environ.get("SEADESIGN_CACHE_DIR")
    if env is not None:
        return Path(env) if env else None
    root = Path(__file__).resolve().parents[2]
    if (root / "_config.yml").is_file() and (root / "seadesign" / "testbed.py").is_file():
        return root / "_build" / ".cache"
    return None


def _code_digest(pkg: Path | None = None) -> str:
    """SHA-256 of every source file of the package ``pkg`` (any change to the code invalidates the cache)."""
    h = hashlib.sha256(np.__version__.encode())
    pkg = Path(__file__).resolve().parents[1] if pkg is None else Path(pkg)
    for f in sorted(pkg.rglob("*.py")):
        h.update(str(f.relative_to(pkg)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def _cached_sweep(key: dict, compute) -> pd.DataFrame:
    """``compute()``, or its result stored under ``key`` by an earlier call with the same inputs and code."""
    folder = sweep_cache_dir()
    if folder is None:
        return compute()
    text = json.dumps(key, sort_keys=True)
    path = folder / f"virtual_sweep-{hashlib.sha256(text.encode()).hexdigest()[:24]}.json"
    try:
        stored = json.loads(path.read_text())
        if stored["key"] == text:
            return pd.DataFrame(stored["columns"], columns=stored["order"])
    except (OSError, ValueError, KeyError, TypeError):
        pass  # no file yet, or one this code cannot read: simulate
    out = compute()
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        # json writes a float as its repr, which reads back bit for bit
        tmp.write_text(json.dumps({"key": text, "order": list(out.columns),
                                   "columns": {c: [float(v) for v in out[c]] for c in out.columns}}))
        os.replace(tmp, path)  # atomic: a notebook running at the same time reads the old file or the new one
    except OSError:
        pass  # a read-only checkout: the result is still returned, the next call simulates again
    return out


def virtual_sweep(setup, actuator: ActuatorParams, frequency_hz: float, min_mrad_per_nm: float,
                  max_mrad_per_nm: float, points: int):
    """Chapter 5's virtual-spring sweep on the simulated bench (None for a data set that was not simulated).

    The scorecard and the landing page call this too, with Chapter 5's parameters, so all
    three show the same sweep. It is simulated once: the result is kept in
    :func:`sweep_cache_dir` under its inputs (the simulator's configuration, the actuator,
    the frequency, the compliances) and a digest of the package's code, so a rerun with
    other parameters, or changed code, simulates again.

    Parameters
    ----------
    setup : BookSetup
        From :func:`~seadesign.book.pages.book_setup` (its manifest holds the simulator's configuration).
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    frequency_hz : float
        Load frequency [Hz].
    min_mrad_per_nm, max_mrad_per_nm : float
        Ends of the sweep [mrad/(N·m)].
    points : int
        Number of virtual springs (evenly spaced).
    """
    config = setup.bench_config()
    if config is None:
        return None
    grid = 1e-3 * np.linspace(min_mrad_per_nm, max_mrad_per_nm, int(points))

    def compute():
        out = bench_compliance_sweep(config, actuator, frequency_hz, grid)
        out.insert(0, "frequency_hz", float(frequency_hz))
        return out

    key = {"config": config.to_dict(), "actuator": actuator.to_dict(), "frequency_hz": float(frequency_hz),
           "compliances_rad_per_nm": [float(a) for a in grid], "code": _code_digest()}
    return _cached_sweep(key, compute)


def sweep_summary(sweep: pd.DataFrame) -> dict:
    """Where a virtual-spring sweep has its least electrical energy, against the eq. 9 optimum.

    Parameters
    ----------
    sweep : DataFrame
        :func:`virtual_sweep`.

    Returns
    -------
    dict
        ``frequency_hz``, ``best_mrad_per_nm`` (least electrical energy), ``predicted_mrad_per_nm``
        (mean eq. 9 optimum of the runs), ``offset_mrad_per_nm`` (their distance), ``step_mrad_per_nm``,
        ``nearest_mrad_per_nm`` (the virtual spring nearest the optimum) and, there,
        ``electrical_at_optimum_j``, ``convex_at_optimum_j`` and ``error_at_optimum_pct``.
    """
    best = sweep.loc[sweep.electrical_j.idxmin()]
    pred = float(sweep.optimum_mrad_per_nm.mean())
    near = sweep.iloc[int((sweep.compliance_mrad_per_nm - pred).abs().argmin())]
    return {"frequency_hz": float(sweep.frequency_hz.iloc[0]) if "frequency_hz" in sweep else float("nan"),
            "best_mrad_per_nm": float(best.compliance_mrad_per_nm), "predicted_mrad_per_nm": pred,
            "offset_mrad_per_nm": abs(float(best.compliance_mrad_per_nm) - pred),
            "step_mrad_per_nm": float(np.diff(sweep.compliance_mrad_per_nm).min()),
            "nearest_mrad_per_nm": float(near.compliance_mrad_per_nm),
            "electrical_at_optimum_j": float(near.electrical_j), "convex_at_optimum_j": float(near.convex_j),
            "error_at_optimum_pct": float(100 * (near.convex_j / near.electrical_j - 1))}
