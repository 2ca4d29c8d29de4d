"""Reading bench logs and gait trajectories into tidy pandas frames and :class:`~seadesign.trajectories.LoadTrajectory`.

Bench logs follow one schema (``data/README.md``); :func:`load_bench` reads
every log of a folder, checks it against the schema, and adds the computed
columns the paper derives (spring torque, motor velocity and acceleration,
supplied voltage from eq. 5). The same loader reads a real bench's logs in that
schema (the ``true_*`` columns are optional: a real bench does not have them).

:func:`gait` reads one of the committed public gait trajectories (``data/gait``, checked
against its own manifest) by name and joint; :func:`gait_trajectory` reads any CSV in that
layout (``knee_time, knee_position, …``; torques in N·m/kg), e.g. a user's own, scaled by a
body mass.

The data ship with the package: the repository's ``data/`` is the sub-package ``seadesign._data``
of a wheel (setuptools ``package-dir``), found by :func:`data_root` wherever the package is installed.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from ._checks import MAX_MAGNITUDE, as_bool, as_int, as_positive
from .plausibility import check_body_mass, check_gait_columns
from .parameters import ActuatorParams, load_json_file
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

GAIT_SUFFIXES = ("time", "position", "velocity", "acceleration", "torque", "torqueFirstDerivative",
                 "torqueSecondDerivative")


class SchemaError(ValueError):
    """A log or CSV does not match the expected schema."""


DATA_PACKAGE = "seadesign._data"  #: the sub-package of the shipped data (the repository's ``data/`` folder)


def data_root() -> Path:
    """The folder of the shipped data (``gait/``, ``motors/``, ``bench/``, ...): the package ``seadesign._data``.

    A wheel installs ``data/`` as that package. setuptools' editable finder does not import a sub-package
    without ``__init__.py``: the folder is then read from its mapping (or, in a checkout, taken from beside
    the package) and registered, so that ``importlib.resources.files("seadesign._data")`` works everywhere.
    """
    try:
        module = sys.modules.get(DATA_PACKAGE) or importlib.import_module(DATA_PACKAGE)
    except ModuleNotFoundError:
        module = _register_data_package()
    folders = [Path(p) for p in getattr(module, "__path__", ()) if Path(p).is_dir()]
    if not folders:
        raise FileNotFoundError(f"the package data ({DATA_PACKAGE}) are not installed; reinstall seadesign")
    return folders[0]


def _register_data_package():
    """``seadesign._data`` as a package over the checkout's ``data/`` (editable install or checkout)."""
    from importlib.resources.abc import TraversableResources

    class FolderLoader(TraversableResources):  # loader and resource reader of one folder (self.folder)
        files = lambda self: self.folder  # noqa: E731
        create_module = exec_module = lambda self, arg: None  # noqa: E731
        get_resource_reader = lambda self, name: self  # noqa: E731

    mappings = [getattr(sys.modules.get(getattr(f, "__module__", "")), "MAPPING", None) for f in sys.meta_path]
    candidates = [Path(m[DATA_PACKAGE]) for m in mappings if isinstance(m, dict) and DATA_PACKAGE in m]
    candidates.append(Path(__file__).resolve().parents[1] / "data")  # a checkout on sys.path
    for folder in (c for c in candidates if c.is_dir()):
        (loader := FolderLoader()).folder = folder
        spec = importlib.util.spec_from_loader(DATA_PACKAGE, loader, is_package=True)
        spec.submodule_search_locations = [str(folder)]
        return sys.modules.setdefault(DATA_PACKAGE, importlib.util.module_from_spec(spec))
    raise FileNotFoundError(f"the package data ({DATA_PACKAGE}) are not in {[str(c) for c in candidates]}; reinstall")


def data_path(*parts: str) -> Path:
    """A file or folder of the shipped data, e.g. ``data_path("gait", "walk_Winter.csv")`` (:func:`data_root`).

    Parameters
    ----------
    *parts : str
        Relative path components inside the data folder.
    """
    if any(not isinstance(p, str) or not p or Path(p).is_absolute() or ".." in Path(p).parts for p in parts):
        raise ValueError(f"parts must be relative names inside the data folder, got {parts!r}")
    return data_root().joinpath(*parts)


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


def _as_folder(folder) -> Path:
    """``folder`` as a Path, or ``TypeError`` naming it."""
    if not isinstance(folder, (str, Path)) and not hasattr(folder, "__fspath__"):
        raise TypeError(f"folder must be a path, got {type(folder).__name__} {folder!r:.80}")
    return Path(folder)


def _manifest_object(path: Path, missing: str) -> dict:
    """The JSON object of a manifest file; every error names the file."""
    if not path.is_file():
        raise FileNotFoundError(missing)
    man = load_json_file(path, "manifest")
    if not isinstance(man, dict):
        raise SchemaError(f"{path}: the manifest must be a JSON object, got {type(man).__name__}")
    return man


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


class GaitDataError(ValueError):
    """A committed gait file is missing, unknown, or differs from its manifest (checksum)."""


def gait_dir() -> Path:
    """The shipped public gait data set, ``data/gait`` (:func:`data_root`)."""
    return data_root() / "gait"


def load_gait_manifest(folder=None) -> dict:
    """The gait data set's own ``manifest.json`` (file, SHA-256, rows, activity, citation of each file).

    ``folder`` defaults to :func:`gait_dir`.

    Parameters
    ----------
    folder : path, optional
        Folder holding the manifest (default: the committed data set).
    """
    folder = _as_folder(folder) if folder is not None else gait_dir()
    try:
        return _manifest_object(folder / "manifest.json", f"no manifest.json in {folder}")
    except (FileNotFoundError, ValueError) as exc:
        raise GaitDataError(str(exc)) from None


def gait_names() -> list[str]:
    """Names of the committed gait trajectories (file stems, e.g. ``"walk_Winter"``), in manifest order."""
    return list(load_gait_manifest()["files"])


def gait(name: str, joint: str = "knee", body_mass_kg: float = 70.0, derivatives: str = "default",
         allow_open: bool = True, verify: bool = True, max_harmonic: int | None = None) -> LoadTrajectory:
    """One committed public gait trajectory by name and joint, scaled by a body mass, read as what it is.

    A cyclic activity (walking, running, stairs) is read *periodically* by default: its position
    and torque are re-differentiated over one cycle with a 10-harmonic Fourier fit, which closes
    the slightly open published cycle, so that eq. 9's dropped boundary terms vanish as the paper
    assumes and eq. 8 counts no change of stored energy as work (:mod:`seadesign.cycles`). A
    transfer (sit-to-stand) does not return to its start and is read with its published
    derivatives. The published derivatives of a cycle are one argument away
    (``derivatives="published"``).

    Parameters
    ----------
    name : str
        A name of :func:`gait_names` (``"walk_Winter"``, ``"run_Novacheck"``,
        ``"stairAscent_Riener"``, ``"stairDescent_Riener"``, ``"sitToStand_Roebroeck"``).
    joint : {"knee", "ankle"}
    body_mass_kg : float, default 70
        Multiplies the mass-normalised torques [kg].
    derivatives : {"default", "periodic", "published", "spectral"}
        ``"default"``: ``"periodic"`` for a cycle, ``"published"`` for a transfer
        (:func:`seadesign.cycles.activity_kind`). ``"periodic"``: the 10-harmonic Fourier fit
        (``"spectral"`` with ``max_harmonic=10``; the fit closes the cycle on purpose, so no
        :class:`~seadesign.trajectories.OpenCycleWarning`; refused for a transfer).
        ``"published"`` and ``"spectral"`` (every harmonic, or ``max_harmonic``): as in
        :func:`gait_trajectory`.
    allow_open : bool, default True
        As in :func:`gait_trajectory` (``False`` refuses an open cycle, also with the periodic reading).
    verify : bool, default True
        Check the file's SHA-256 against ``data/gait/manifest.json``.
    max_harmonic : int, optional
        Harmonics of the fit [-]: with ``"spectral"``, or with ``"default"`` and
        ``"periodic"`` on a cycle in place of 10 (refused with a published reading).

    Raises
    ------
    ValueError
        Unknown name (the message lists the available ones).
    GaitDataError
        The file is missing or was modified (checksum mismatch).
    """
    verify = as_bool("verify", verify)
    man = load_gait_manifest()
    if not isinstance(name, str) or name not in man["files"]:
        raise ValueError(f"unknown gait trajectory {name!r}; available: {list(man['files'])}")
    entry = man["files"][name]
    path = gait_dir() / entry["file"]
    if not path.is_file():
        raise GaitDataError(f"{path} is missing (listed in data/gait/manifest.json)")
    if verify:
        got = hashlib.sha256(path.read_bytes()).hexdigest()
        if got != entry["sha256"]:
            raise GaitDataError(f"{entry['file']} was modified: SHA-256 {got} differs from the manifest's "
                                f"{entry['sha256']}; restore it from SOURCE.md's repository and commit")
    if derivatives not in ("default", "periodic", "published", "spectral"):
        raise ValueError(f"derivatives must be 'default', 'periodic', 'published' or 'spectral', got {derivatives!r}")
    label = f"{name} {joint} ({as_positive('body_mass_kg', body_mass_kg):g} kg)"
    if derivatives in ("default", "periodic"):
        from .cycles import reading_options

        reading = reading_options(name, "default" if derivatives == "default" else "periodic")["derivatives"]
        if reading == "published" and max_harmonic is not None:  # a transfer, read as published
            raise ValueError(f"max_harmonic={max_harmonic!r} needs a Fourier fit; {name!r} is a transfer, read "
                             "with its published derivatives (derivatives='default')")
        derivatives = "published" if reading == "published" else "periodic"
    return gait_trajectory(path, joint, body_mass_kg, derivatives=derivatives, allow_open=allow_open,
                           max_harmonic=max_harmonic, label=label)


def gait_trajectory(path, joint: str = "knee", body_mass_kg: float = 70.0, derivatives: str = "published",
                    allow_open: bool = True, label: str | None = None,
                    max_harmonic: int | None = None) -> LoadTrajectory:
    """Read a gait-trajectory CSV (the public data set's layout, or a user's own) into a :class:`~seadesign.trajectories.LoadTrajectory`.

    Parameters
    ----------
    path : path
        CSV with columns ``{joint}_time, {joint}_position, {joint}_velocity,
        {joint}_acceleration, {joint}_torque, {joint}_torqueFirstDerivative,
        {joint}_torqueSecondDerivative`` (s, rad, rad/s, rad/s², N·m/kg,
        N·m/(kg·s), N·m/(kg·s²); positive knee flexion / ankle
        plantarflexion; load torques), one cycle, uniformly sampled.
    joint : {"knee", "ankle"}
    body_mass_kg : float, default 70
        Multiplies the mass-normalised torques [kg].
    derivatives : {"published", "periodic", "spectral"}
        ``"published"`` (default: a file of unknown activity keeps its own
        columns) uses the file's velocity, acceleration and torque-derivative
        columns as released by their authors; ``"spectral"`` re-differentiates
        position and torque over one cycle with the FFT (consistent with eq. 9's
        periodicity; a cycle whose end misses its start by more than 1 % of its
        range is closed by removing a linear drift, with an
        :class:`~seadesign.trajectories.OpenCycleWarning`); ``"periodic"`` is
        the periodic reading of a cycle (:mod:`seadesign.cycles`): ``"spectral"``
        with a 10-harmonic fit (or ``max_harmonic``), closing the cycle on
        purpose, so without the warning.
    allow_open : bool, default True
        With ``"spectral"``: close an open cycle (warn) rather than refuse.
        With ``"published"`` the file's derivatives are used as they are (a
        real cycle may be slightly open, and sit-to-stand is a transfer, not a
        cycle: :func:`seadesign.atlas.derivative_comparison` reports the gaps);
        ``allow_open=False`` then refuses a file whose position or torque does
        not close in value and slope, with the tolerances of
        :meth:`~seadesign.trajectories.LoadTrajectory.from_samples`.
    label : str, optional
        Name shown in plots (default: file, joint and mass).
    max_harmonic : int, optional
        With ``"spectral"``: keep harmonics up to this order (a Fourier fit, e.g. 10 as the authors' toolbox).

    Raises
    ------
    FileNotFoundError
        ``path`` is not a file (missing, or a directory).
    SchemaError
        The file cannot be parsed (the message names the file and the line),
        a column is missing, a value is not a finite number or is above
        ``seadesign._checks.MAX_MAGNITUDE``, the time column is not
        uniform and increasing, or (``allow_open=False``) the cycle is open.
    ValueError
        A bad ``joint``, ``derivatives`` or ``body_mass_kg`` (also one that
        takes a torque above ``seadesign._checks.MAX_MAGNITUDE``).
    """
    if joint not in ("knee", "ankle"):
        raise ValueError(f"joint must be 'knee' or 'ankle', got {joint!r}")
    if derivatives not in ("published", "periodic", "spectral"):
        raise ValueError(f"derivatives must be 'published', 'periodic' or 'spectral', got {derivatives!r}")
    m = as_positive("body_mass_kg", body_mass_kg)
    allow_open = as_bool("allow_open", allow_open)
    if label is not None and not isinstance(label, str):
        raise TypeError(f"label must be a str, got {label!r}")
    if max_harmonic is not None:
        max_harmonic = as_int("max_harmonic", max_harmonic, minimum=1)
        if derivatives == "published":
            raise ValueError(f"max_harmonic={max_harmonic} needs derivatives='spectral' or 'periodic', got "
                             f"{derivatives!r}")
    path = _as_folder(path)
    if not path.is_file():
        raise FileNotFoundError(f"gait CSV {path} does not exist or is not a file")
    try:
        df = pd.read_csv(path)
    except Exception as exc:  # pandas raises many kinds; its message names the line
        raise SchemaError(f"{path}: not a readable CSV ({type(exc).__name__}: {exc})") from None
    cols = [f"{joint}_{s}" for s in GAIT_SUFFIXES]
    missing = [c for c in cols if c not in df.columns]
    if missing:
        raise SchemaError(f"{path.name}: missing gait column(s) {missing}; expected {cols}; found {list(df.columns)[:20]}"
                          " (other names, delimiter or decimal comma? read it with seadesign.importer.import_gait)")
    if len(df) < 8:
        raise SchemaError(f"{path.name}: only {len(df)} data rows")
    for c in cols:
        v = pd.to_numeric(df[c], errors="coerce").to_numpy(dtype=float)
        bad = ~(np.abs(v) <= MAX_MAGNITUDE)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SchemaError(f"{path.name}: column {c!r} has a non-finite, non-numeric or huge (above "
                              f"{MAX_MAGNITUDE:g}) value at line {i + 2} (data row {i}): {df[c].iloc[i]!r}")
    g = {s: df[f"{joint}_{s}"].to_numpy(dtype=float) for s in GAIT_SUFFIXES}
    check_body_mass(m, stacklevel=3)  # unit mistakes: warnings naming the likely cause (and the file checks)
    check_gait_columns(*(g[k] for k in ("time", "position", "torque", "velocity")), where=path.name, stacklevel=3)
    peak = max(float(np.max(np.abs(g[s]))) for s in ("torque", "torqueFirstDerivative", "torqueSecondDerivative"))
    if m * peak > MAX_MAGNITUDE:
        raise ValueError(f"body_mass_kg={m!r} scales the torques of {path.name} (peak {peak:g} per kg) above "
                         f"{MAX_MAGNITUDE:g} (they would overflow in the model)")
    name = label or f"{path.stem} {joint} ({m:g} kg)"
    try:
        if derivatives == "periodic":
            from .cycles import PERIODIC_HARMONICS
            from .trajectories import OpenCycleWarning

            with warnings.catch_warnings():  # the fit closes the published cycle on purpose
                warnings.simplefilter("ignore", OpenCycleWarning)
                return LoadTrajectory.from_samples(g["time"], g["position"], m * g["torque"], periodic=True,
                                                   allow_open=allow_open, label=name,
                                                   max_harmonic=PERIODIC_HARMONICS if max_harmonic is None
                                                   else max_harmonic)
        if derivatives == "spectral":
            return LoadTrajectory.from_samples(g["time"], g["position"], m * g["torque"], periodic=True,
                                               allow_open=allow_open, max_harmonic=max_harmonic, label=name)
        if not allow_open:  # the closure check of from_samples (value and slope), on the file's samples
            LoadTrajectory.from_samples(g["time"], g["position"], m * g["torque"], periodic=True, allow_open=False)
        return LoadTrajectory(g["time"], g["position"], g["velocity"], g["acceleration"], m * g["torque"],
                              m * g["torqueFirstDerivative"], m * g["torqueSecondDerivative"], periodic=True, label=name)
    except (TypeError, ValueError) as exc:
        raise SchemaError(f"{path.name} ({joint}_* columns): {exc}") from None

