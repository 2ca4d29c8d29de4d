"""Reading bench logs and gait trajectories into tidy pandas frames and :class:`~seadesign.trajectories.LoadTrajectory`.

Bench logs follow one schema (``data/README.md``); :func:`load_bench` reads
every log of a folder, checks it against the schema, and adds the computed
columns the paper derives (spring torque, motor velocity and acceleration,
supplied voltage from eq. 5). The same loader reads a real bench's logs in that
schema (the ``true_*`` columns are optional: a real bench does not have them).

:func:`~seadesign.gait_data.gait` reads one of the committed public gait trajectories (``data/gait``, checked
against its own manifest) by name and joint; :func:`~seadesign.gait_data.gait_trajectory` reads any CSV in that
layout (``knee_time, knee_position, …``; torques in N·m/kg), e.g. a user's own, scaled by a
body mass.

The data ship with the package: the repository's ``data/`` is the sub-package ``seadesign._data``
of a wheel (setuptools ``package-dir``), found by :func:`data_root` wherever the package is installed.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ._checks import MAX_MAGNITUDE, as_bool, as_int, as_positive
from ._data_files import DATA_PACKAGE, SchemaError, data_path, data_root  # noqa: F401 (re-exported)
from ._data_files import as_folder as _as_folder, manifest_object as _manifest_object
from .parameters import ActuatorParams
from .trajectories import LoadTrajectory, spectral_derivatives

__all__ = [
    "BENCH_COLUMNS",
    "OPTIONAL_COLUMNS",
    "SchemaError",
    "data_root",
    "data_path",
    "bench_dir",
    "read_log",
    "load_bench",
    "load_manifest",
    "add_derived_columns",
    "trial_trajectory",
    "cycle_trajectories",
    "GaitDataError",
    "gait_dir",
    "gait_names",
    "gait",
    "load_gait_manifest",
    "gait_trajectory",
]

#: Required columns of a bench log, with their units.
BENCH_COLUMNS = {
    "frequency_hz": "Hz",
    "stack_springs": "-",
    "trial": "-",
    "time_s": "s",
    "reference_load_position_rad": "rad",
    "reference_load_torque_nm": "N·m",
    "motor_position_rad": "rad",
    "load_position_rad": "rad",
    "motor_current_a": "A",
    "sensor_torque_nm": "N·m",
}
#: Columns only a simulation can log (hidden truth).
OPTIONAL_COLUMNS = {"true_winding_temperature_c": "°C", "true_supply_voltage_v": "V"}



def bench_dir() -> Path:
    """The shipped simulated data set, ``data/bench`` (:func:`data_root`)."""
    return data_path("bench")


def load_manifest(folder=None) -> dict:
    """The data set's ``manifest.json`` (generator configuration, seed, SHA-256 of each file).

    Parameters
    ----------
    folder : path, optional
        Folder holding the manifest (default: the committed data set, :func:`bench_dir`).

    Raises
    ------
    FileNotFoundError
        No ``manifest.json`` in the folder.
    ValueError
        The manifest is not valid JSON, repeats a key, or is not a JSON object
        (:class:`SchemaError`); the message names the file (and the line).
    """
    folder = _as_folder(folder) if folder is not None else bench_dir()
    return _manifest_object(folder / "manifest.json", f"no manifest.json in {folder}")


def read_log(path) -> pd.DataFrame:
    """Read one bench log and check it against the schema.

    Parameters
    ----------
    path : path
        A ``.csv`` or ``.csv.gz`` log.

    Raises
    ------
    SchemaError
        Naming the file and the missing, unexpected, non-numeric or
        non-finite column, or a non-uniform time column.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"bench log {str(path)!r} does not exist or is not a file")
    try:
        df = pd.read_csv(path)
    except Exception as exc:  # pandas raises many kinds
        raise SchemaError(f"{path.name}: not a readable CSV ({exc})") from None
    missing = [c for c in BENCH_COLUMNS if c not in df.columns]
    if missing:
        raise SchemaError(f"{path.name}: missing column(s) {missing}; expected {list(BENCH_COLUMNS)}")
    unexpected = [c for c in df.columns if c not in BENCH_COLUMNS and c not in OPTIONAL_COLUMNS]
    if unexpected:
        raise SchemaError(f"{path.name}: unexpected column(s) {unexpected}")
    if len(df) < 8:
        raise SchemaError(f"{path.name}: only {len(df)} rows")
    for c in df.columns:
        if not pd.api.types.is_numeric_dtype(df[c]):
            raise SchemaError(f"{path.name}: column {c!r} is not numeric (dtype {df[c].dtype})")
        bad = ~(np.abs(df[c].to_numpy(dtype=float)) <= MAX_MAGNITUDE)  # non-finite, or too large for the model
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SchemaError(f"{path.name}: column {c!r} has {int(bad.sum())} non-finite value(s) or value(s) above "
                              f"{MAX_MAGNITUDE:g} in magnitude, first at row {i} (line {i + 2}): {df[c].iloc[i]!r}")
    for c in ("frequency_hz", "stack_springs", "trial"):
        if df[c].nunique() != 1:
            raise SchemaError(f"{path.name}: column {c!r} must be constant within a log")
    for c in ("stack_springs", "trial"):
        v = float(df[c].iloc[0])
        if v != round(v) or v < 1:
            raise SchemaError(f"{path.name}: column {c!r} must hold a positive whole number, got {v!r}")
    if not float(df["frequency_hz"].iloc[0]) > 0:
        raise SchemaError(f"{path.name}: column 'frequency_hz' must be positive, got {df['frequency_hz'].iloc[0]!r}")
    t = df["time_s"].to_numpy()
    steps = np.diff(t)
    if np.any(steps <= 0) or np.max(np.abs(steps - steps.mean())) > 1e-3 * steps.mean():
        raise SchemaError(f"{path.name}: time_s must be uniform and increasing (steps from {steps.min()!r} to "
                          f"{steps.max()!r} s); resample the log first")
    f = float(df["frequency_hz"].iloc[0])
    cycles = t.size * float(steps.mean()) * f
    if abs(cycles - round(cycles)) > 0.5 / (t.size / max(round(cycles), 1)) or round(cycles) < 1:
        raise SchemaError(f"{path.name}: the log holds {cycles:.3g} load cycles at frequency_hz={f:g}; the spectral "
                          "derivatives of the derived columns need whole cycles (trim the log to whole cycles)")
    return df


def add_derived_columns(df: pd.DataFrame, stack_compliance_rad_per_nm: float, actuator: ActuatorParams,
                        max_harmonic_per_cycle: int = 15) -> pd.DataFrame:
    """Add the quantities the paper computes from a log.

    * ``elongation_rad`` :math:`\\delta_s = q_l - q_m/r`;
    * ``spring_torque_nm`` :math:`\\delta_s/\\alpha_{nominal}` (the stack's nominal compliance);
    * ``motor_velocity_rad_per_s``, ``motor_acceleration_rad_per_s2``: spectral
      derivatives of the motor encoder over the whole (periodic) log, keeping
      harmonics up to ``max_harmonic_per_cycle`` times the load frequency (the
      raw derivative of a 14-bit encoder at 300 Hz is dominated by quantisation);
    * ``supply_voltage_v`` from eq. 5, :math:`v_s = i_m R_m + k_t\\dot q_m`, as the paper did;
    * ``electrical_power_w`` :math:`i_m v_s`; ``cycle`` (0-based load cycle).

    Parameters
    ----------
    df : DataFrame
        One log (:func:`read_log`).
    stack_compliance_rad_per_nm : float
        Nominal compliance of the log's spring stack [rad/(N·m)].
    actuator : ActuatorParams
        For :math:`r`, :math:`R_m`, :math:`k_t`.
    max_harmonic_per_cycle : int, default 15
        Low-pass of the derivatives, in harmonics of the load frequency (at least 1).
    """
    _check_log("df", df, ("frequency_hz", "time_s", "load_position_rad", "motor_position_rad", "motor_current_a"))
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    stack_compliance_rad_per_nm = as_positive("stack_compliance_rad_per_nm", stack_compliance_rad_per_nm)
    max_harmonic_per_cycle = as_int("max_harmonic_per_cycle", max_harmonic_per_cycle, minimum=1)
    df = df.copy()
    r = actuator.gear_ratio
    f = float(df["frequency_hz"].iloc[0])
    t = df["time_s"].to_numpy()
    dt = float((t[-1] - t[0]) / (t.size - 1))
    cycles = max(1, int(round(t.size * dt * f)))
    df["elongation_rad"] = df["load_position_rad"] - df["motor_position_rad"] / r
    df["spring_torque_nm"] = df["elongation_rad"] / stack_compliance_rad_per_nm
    qm = df["motor_position_rad"].to_numpy()
    _, v, a = spectral_derivatives(qm, dt, max_harmonic=cycles * max_harmonic_per_cycle)
    df["motor_velocity_rad_per_s"] = v
    df["motor_acceleration_rad_per_s2"] = a
    df["supply_voltage_v"] = df["motor_current_a"] * actuator.resistance_ohm + actuator.torque_constant_nm_per_a * v
    df["electrical_power_w"] = df["motor_current_a"] * df["supply_voltage_v"]
    df["cycle"] = np.floor((t - t[0]) * f + 1e-9).astype(int)
    return df


def _check_log(name: str, log, columns) -> None:
    """Raise naming ``name`` unless ``log`` is a non-empty DataFrame holding ``columns``."""
    if not isinstance(log, pd.DataFrame):
        raise TypeError(f"{name} must be a pandas DataFrame (a bench log), got {type(log).__name__}")
    missing = [c for c in columns if c not in log.columns]
    if missing:
        raise SchemaError(f"{name}: missing column(s) {missing}")
    if len(log) < 8:
        raise SchemaError(f"{name}: only {len(log)} rows")


def load_bench(folder=None, actuator: ActuatorParams | None = None, derived: bool = True,
               compliances: dict | None = None) -> pd.DataFrame:
    """Read every bench log of a folder into one tidy frame.

    Parameters
    ----------
    folder : path, optional
        Folder of ``*.csv.gz``/``*.csv`` logs (default: the committed
        synthetic data set, :func:`bench_dir`).
    actuator : ActuatorParams, optional
        For the derived columns (Table I by default).
    derived : bool, default True
        Add :func:`add_derived_columns`.
    compliances : dict, optional
        ``{stack_springs: nominal compliance [rad/(N·m)]}``; read from the
        folder's manifest by default (a real bench supplies its own).
    """
    folder = _as_folder(folder) if folder is not None else bench_dir()
    if not folder.is_dir():
        raise FileNotFoundError(f"bench folder {folder} does not exist")
    paths = sorted(list(folder.glob("*.csv.gz")) + list(folder.glob("*.csv")))
    if not paths:
        raise FileNotFoundError(f"no *.csv or *.csv.gz logs in {folder}")
    act = ActuatorParams.table_i() if actuator is None else actuator
    if not isinstance(act, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(act).__name__}")
    derived = as_bool("derived", derived)
    if derived and compliances is None:
        man = load_manifest(folder)
        try:
            compliances = {k: v["nominal_rad_per_nm"] for k, v in man["stack_compliances_rad_per_nm"].items()}
        except (KeyError, TypeError, AttributeError):
            raise SchemaError(f"{folder / 'manifest.json'}: no 'stack_compliances_rad_per_nm' with "
                              "'nominal_rad_per_nm' entries") from None
        compliances = _check_compliances(compliances, f"{folder / 'manifest.json'}: stack_compliances_rad_per_nm")
    elif derived:
        compliances = _check_compliances(compliances, "compliances")
    frames = []
    for p in paths:
        df = read_log(p)
        if derived:
            n = int(df["stack_springs"].iloc[0])
            if n not in compliances:
                raise SchemaError(f"{p.name}: no compliance known for stack_springs={n}; known: {sorted(compliances)}")
            df = add_derived_columns(df, compliances[n], act)
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    return out.sort_values(["frequency_hz", "stack_springs", "trial", "time_s"], kind="stable").reset_index(drop=True)


def _check_compliances(compliances, what: str) -> dict:
    """``{stack: compliance}`` with whole-number stacks and positive finite compliances [rad/(N·m)]."""
    if not isinstance(compliances, dict) or not compliances:
        raise TypeError(f"{what} must be a non-empty dict {{stack_springs: compliance_rad_per_nm}}, got {compliances!r}")
    out = {}
    for k, v in compliances.items():
        try:
            n = float(k)
        except (TypeError, ValueError):
            raise ValueError(f"{what}: stack {k!r} is not a whole number of springs") from None
        if isinstance(k, bool) or n != round(n) or n < 1:
            raise ValueError(f"{what}: stack {k!r} is not a whole number of springs")
        out[int(n)] = as_positive(f"{what}[{k!r}]", v)
    return out


#: Columns of a derived log that :func:`trial_trajectory` reads.
_TRIAL_COLUMNS = ("frequency_hz", "time_s", "load_position_rad", "spring_torque_nm")


def trial_trajectory(log: pd.DataFrame, max_harmonic_per_cycle: int = 10, label: str = "") -> LoadTrajectory:
    """The *measured* load trajectory of one trial (load encoder and spring torque).

    Whole cycles are differentiated spectrally, keeping harmonics up to
    ``max_harmonic_per_cycle`` times the load frequency.

    Parameters
    ----------
    log : DataFrame
        One trial with derived columns (:func:`add_derived_columns`).
    max_harmonic_per_cycle : int, default 10
        Harmonics kept per load cycle (at least 1).
    label : str
        Name shown in plots.

    Raises
    ------
    TypeError, ValueError
        Naming ``log`` (not a frame, a missing column, too few rows, or samples
        that are not whole periodic cycles), ``max_harmonic_per_cycle`` or ``label``.
    """
    _check_log("log", log, _TRIAL_COLUMNS)
    max_harmonic_per_cycle = as_int("max_harmonic_per_cycle", max_harmonic_per_cycle, minimum=1)
    if not isinstance(label, str):
        raise TypeError(f"label must be a str, got {label!r}")
    f = float(log["frequency_hz"].iloc[0])
    t = log["time_s"].to_numpy()
    try:
        cycles = max(1, int(round(t.size * (t[1] - t[0]) * f)))
        return LoadTrajectory.from_samples(t, log["load_position_rad"].to_numpy(),
                                           log["spring_torque_nm"].to_numpy(),
                                           max_harmonic=cycles * max_harmonic_per_cycle, closure_tolerance=0.05,
                                           label=label or f"measured {f:g} Hz")
    except (TypeError, ValueError) as exc:
        raise ValueError(f"log (time_s, load_position_rad, spring_torque_nm, frequency_hz={f!r}): {exc}") from None


def cycle_trajectories(log: pd.DataFrame, max_harmonic: int = 10) -> list[LoadTrajectory]:
    """One measured :class:`~seadesign.trajectories.LoadTrajectory` per whole load cycle of a trial.

    Parameters
    ----------
    log : DataFrame
        One trial with derived columns.
    max_harmonic : int, default 10
        Harmonics kept per cycle.

    Raises
    ------
    TypeError, ValueError
        As :func:`trial_trajectory`, naming ``log`` (and the ``cycle``).
    """
    _check_log("log", log, _TRIAL_COLUMNS + ("cycle",))
    max_harmonic = as_int("max_harmonic", max_harmonic, minimum=1)
    out = []
    for k, c in log.groupby("cycle", sort=True):
        try:
            out.append(trial_trajectory(c, max_harmonic_per_cycle=max_harmonic))
        except (TypeError, ValueError) as exc:
            raise type(exc)(f"cycle {k} of {str(exc).removeprefix('log')}") from None
    return out


# the gait data set lives in its own module; a script finds it here (``seadesign.data.gait``)
from .gait_data import (GAIT_SUFFIXES, GaitDataError, gait, gait_dir, gait_names, gait_trajectory,  # noqa: E402,F401
                        load_gait_manifest)
