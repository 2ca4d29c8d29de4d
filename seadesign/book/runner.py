"""Notebook parameters: validation inside the notebooks, and rerunning the whole book with papermill.

Each notebook's first code cell (tagged ``parameters``) holds typed,
commented defaults; its second cell calls :func:`validate_parameters`, which
checks every value and resolves it (a preset name to an
:class:`~seadesign.parameters.ActuatorParams`, ``""`` to the committed data
folder, ...).

Rerun every notebook with new parameters (never touching the sources)::

    python -m seadesign.book.runner params.yml --out runs/my-run

``params.yml`` holds parameters for every notebook that has them, and an
optional ``notebooks:`` section for one notebook only::

    actuator_preset: table_i
    frequencies_hz: [1.0, 3.0]
    notebooks:
      04_optimization: {segments: 12}

An unknown name is refused (papermill itself would only log it).
"""

from __future__ import annotations

import argparse
import math
import numbers
import sys
from pathlib import Path
from types import SimpleNamespace

from .._checks import as_bool
from ..parameters import ActuatorParams, ThermalParams, read_mapping_file

__all__ = ["validate_parameters", "notebook_paths", "notebook_parameters", "rerun", "NOTEBOOK_DIR"]

NOTEBOOK_DIR = Path(__file__).resolve().parents[2] / "notebooks"


#: Largest value of each integer parameter: what a notebook's kernel can run in a book build
#: (a larger one passed validation before, started a kernel and ended in a papermill traceback).
INTEGER_MAXIMUM = {
    "segments": 1000,  # every gear ratio and motor of chapters 6 and 8 solves a design with this many
    "stack_springs": 100,
    "n_compliances": 100_000,  # one (samples x compliances) matrix of eq. 8
    "monte_carlo_draws": 10**7,  # seadesign.tasks.MAX_DRAWS
    "gear_ratio_points": 1000,  # one design per point (per motor in chapter 8)
    "sweep_points": 1000,  # one simulated bench trial per point
    "parallel_stiffness_points": 1000,  # one design per point
    "seed": 2**63 - 1,
}
#: Largest magnitude of a real parameter (as seadesign._checks.MAX_MAGNITUDE).
REAL_MAXIMUM = 1e100


def _number(name, v, positive=False, nonneg=False, integer=False):
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise ValueError(f"parameter {name} must be a number, got {v!r}")
    if not math.isfinite(v):  # before the whole-number test: int(nan) has no name in its message
        raise ValueError(f"parameter {name} must be finite, got {v!r}")
    if integer and int(v) != v:
        raise ValueError(f"parameter {name} must be a whole number, got {v!r}")
    if positive and v <= 0:
        raise ValueError(f"parameter {name} must be positive, got {v!r}")
    if nonneg and v < 0:
        raise ValueError(f"parameter {name} must be non-negative, got {v!r}")
    top = INTEGER_MAXIMUM.get(name.split("[")[0], REAL_MAXIMUM) if integer else REAL_MAXIMUM
    if abs(v) > top:
        raise ValueError(f"parameter {name} must be at most {top:g}, got {v!r}")
    return int(v) if integer else float(v)


def _frequencies(name, v):
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        v = [v]
    if not isinstance(v, (list, tuple)) or not v:
        raise ValueError(f"parameter {name} must be a non-empty list of frequencies [Hz], got {v!r}")
    return [_number(f"{name}[{i}]", x, positive=True) for i, x in enumerate(v)]


def _data_dir(name, v):
    from ..data import bench_dir

    if not isinstance(v, str):
        raise ValueError(f"parameter {name} must be a path string, got {v!r}")
    p = bench_dir() if v == "" else Path(v).expanduser().resolve()
    if not p.is_dir():
        raise ValueError(f"parameter {name}: folder {str(p)!r} does not exist")
    return p


PROJECT_ROOT = Path(__file__).resolve().parents[2]
#: Folders no run may write into (at any depth): the data sets and the notebook sources.
def _protected_dirs():
    from ..data import data_root

    # the checkout's folders and the installed data (site-packages/seadesign/_data in a wheel; the same folder
    # as data/ in a checkout); data_root() raises if the data are not installed, as every loader would
    dirs = [PROJECT_ROOT / "data", PROJECT_ROOT / "notebooks", Path(data_root())]
    return tuple(dict.fromkeys(dirs))


PROTECTED_DIRS = _protected_dirs()


def _refuse_protected(name, p: Path):
    for d in PROTECTED_DIRS:
        if p == d or d in p.parents:
            raise ValueError(f"{name}: {str(p)!r} is inside {d.name}/; runs never write into the data or notebook "
                             "folders (choose a folder elsewhere, e.g. runs/NAME)")


def _output_dir(name, v, create=True):
    if not isinstance(v, str):
        raise ValueError(f"parameter {name} must be a path string, got {v!r}")
    if v == "":
        return None
    p = Path(v).expanduser().resolve()
    _refuse_protected(f"parameter {name}", p)
    if p.exists() and not p.is_dir():
        raise ValueError(f"parameter {name}: {str(p)!r} is an existing file, not a folder")
    if create:
        p.mkdir(parents=True, exist_ok=True)
    return p


def _solver(name, v):
    import cvxpy as cp

    if not isinstance(v, str) or v.upper() not in cp.installed_solvers():
        raise ValueError(f"parameter {name} must be one of the installed CVXPY solvers {cp.installed_solvers()}, got {v!r}")
    return v.upper()


def _preset(name, v):
    try:
        return ActuatorParams.preset(v)
    except (ValueError, TypeError):
        raise ValueError(f"parameter {name} must be an actuator preset name ('table_i'), got {v!r}") from None


def _choice(options):
    def check(name, v):
        if v not in options:
            raise ValueError(f"parameter {name} must be one of {options}, got {v!r}")
        return v
    return check


def _csv_path(name, v):
    if not isinstance(v, str):
        raise ValueError(f"parameter {name} must be a path string, got {v!r}")
    if v == "":
        return None
    p = Path(v).expanduser().resolve()
    if not p.is_file():
        raise ValueError(f"parameter {name}: file {str(p)!r} does not exist")
    return p


def _weights(name, v):
    if not isinstance(v, (list, tuple)) or not v:
        raise ValueError(f"parameter {name} must be a non-empty list of weights, got {v!r}")
    return [_number(f"{name}[{i}]", x, nonneg=True) for i, x in enumerate(v)]


def _names(name, v):
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, (list, tuple)) or not v or not all(isinstance(x, str) and x for x in v):
        raise ValueError(f"parameter {name} must be a non-empty list of names, got {v!r}")
    if len(set(v)) != len(v):
        raise ValueError(f"parameter {name} lists a name twice: {v!r}")
    return list(v)


def _name(name, v):
    if not isinstance(v, str) or not v:
        raise ValueError(f"parameter {name} must be a name, got {v!r}")
    return v


def _joints(name, v):
    v = _names(name, v)
    bad = [x for x in v if x not in ("knee", "ankle")]
    if bad:
        raise ValueError(f"parameter {name}: unknown joint(s) {bad}; available: ['knee', 'ankle']")
    return v


def _mix(name, v):
    if not isinstance(v, dict) or not v:
        raise ValueError(f"parameter {name} must be a non-empty mapping of activity name to weight, got {v!r}")
    out = {str(k): _number(f"{name}[{k!r}]", x, nonneg=True) for k, x in v.items()}
    if sum(out.values()) <= 0:
        raise ValueError(f"parameter {name}: the weights must not all be zero, got {v!r}")
    return out


def _mass_range(name, v):
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise ValueError(f"parameter {name} must be [lowest, highest] body mass [kg], got {v!r}")
    lo, hi = (_number(f"{name}[{i}]", x, positive=True) for i, x in enumerate(v))
    if not lo < hi:
        raise ValueError(f"parameter {name} must be increasing, got {v!r}")
    return [lo, hi]


def _fraction(name, v):
    x = _number(name, v, nonneg=True)
    if x >= 1:
        raise ValueError(f"parameter {name} must be below 1, got {v!r}")
    return x


def _efficiency(name, v):
    x = _number(name, v, positive=True)
    if x > 1:
        raise ValueError(f"parameter {name} must be in (0, 1], got {v!r}")
    return x


#: Largest ratio of the fixed output stage between a catalogue gearbox and the joint (a belt or cable stage;
#: a larger reduction belongs in the gearbox, whose ratings the search checks).
OUTPUT_STAGE_RATIO_MAXIMUM = 100.0


def _stage_ratio(name, v):
    x = _number(name, v, positive=True)
    if x > OUTPUT_STAGE_RATIO_MAXIMUM:
        raise ValueError(f"parameter {name} must be at most {OUTPUT_STAGE_RATIO_MAXIMUM:g} (a fixed stage behind the "
                         f"gearbox), got {v!r}")
    return x


def _motor_names(name, v):
    v = _names(name, v)
    from ..motors import load_catalogue

    available = sorted(load_catalogue())
    bad = [x for x in v if x not in available]
    if bad:
        raise ValueError(f"parameter {name}: unknown motor(s) {bad}; the catalogue has {available}")
    return v


def _check_gait_names(out):
    """Activity names must be committed gait trajectories (or the stem of ``gait_csv``)."""
    if not any(k in out for k in ("activities", "activity_mix", "variation_activity")):
        return
    from ..data import gait_names

    available = gait_names() + ([out["gait_csv"].stem] if out.get("gait_csv") is not None else [])
    for key in ("activities", "activity_mix", "variation_activity"):
        if key not in out:
            continue
        given = [out[key]] if isinstance(out[key], str) else list(out[key])
        bad = [x for x in given if x not in available]
        if bad:
            raise ValueError(f"parameter {key}: unknown activity name(s) {bad}; available: {available}")


#: Every parameter any notebook may take, with its check.
def _flag(name, v):
    if not isinstance(v, bool):
        raise ValueError(f"parameter {name} must be true or false, got {v!r}")
    return v


CHECKS = {
    "quick": _flag,
    "actuator_preset": _preset,
    "frequencies_hz": _frequencies,
    "frequency_hz": lambda n, v: _number(n, v, positive=True),
    "gear_ratio": lambda n, v: _number(n, v, positive=True),
    "data_dir": _data_dir,
    "output_dir": _output_dir,
    "solver": _solver,
    "segments": lambda n, v: _number(n, v, positive=True, integer=True),
    "stack_springs": lambda n, v: _number(n, v, positive=True, integer=True),
    "max_elongation_deg": lambda n, v: _number(n, v, positive=True),
    "compliance_min_mrad_per_nm": lambda n, v: _number(n, v, nonneg=True),
    "compliance_max_mrad_per_nm": lambda n, v: _number(n, v, positive=True),
    "n_compliances": lambda n, v: _number(n, v, positive=True, integer=True),
    "ambient_temperature_c": lambda n, v: _number(n, v),
    "hour_current_a": lambda n, v: _number(n, v, nonneg=True),
    "hour_duration_s": lambda n, v: _number(n, v, positive=True),
    "velocity_deadband_rad_per_s": lambda n, v: _number(n, v, nonneg=True),
    "joint": _choice(("knee", "ankle")),
    "model": _choice(("true", "convex")),  # the true model (eq. 8, limits with friction kept) or the paper's stand-in
    "body_mass_kg": lambda n, v: _number(n, v, positive=True),
    "gait_csv": _csv_path,
    "motors_file": _csv_path,
    "task_weights": _weights,
    "spring_tolerance": lambda n, v: _number(n, v, nonneg=True),
    "torque_scale_tolerance": lambda n, v: _number(n, v, nonneg=True),
    "motor_tolerance": lambda n, v: _number(n, v, nonneg=True),
    "monte_carlo_draws": lambda n, v: _number(n, v, positive=True, integer=True),
    "gear_ratio_min": lambda n, v: _number(n, v, positive=True),
    "gear_ratio_max": lambda n, v: _number(n, v, positive=True),
    "gear_ratio_points": lambda n, v: _number(n, v, positive=True, integer=True),
    "seed": lambda n, v: _number(n, v, nonneg=True, integer=True),
    "sweep_frequency_hz": lambda n, v: _number(n, v, positive=True),
    "sweep_min_mrad_per_nm": lambda n, v: _number(n, v, positive=True),
    "sweep_max_mrad_per_nm": lambda n, v: _number(n, v, positive=True),
    "sweep_points": lambda n, v: _number(n, v, positive=True, integer=True),
    "activities": _names,
    "joints": _joints,
    "activity_mix": _mix,
    "variation_activity": _name,
    "body_mass_range_kg": _mass_range,
    "cadence_tolerance": _fraction,
    "max_motor_velocity_rpm": lambda n, v: _number(n, v, positive=True),
    "supply_voltage_v": lambda n, v: _number(n, v, positive=True),
    "max_winding_temperature_c": lambda n, v: _number(n, v),
    "motors": _motor_names,
    "gear_efficiency": _efficiency,
    "output_stage_ratio": _stage_ratio,  # the fixed stage between a catalogue gearbox and the joint (chapter 7)
    "output_stage_efficiency": _efficiency,
    "transmission_coulomb_nm": lambda n, v: _number(n, v, nonneg=True),
    "parallel_stiffness_max_nm_per_rad": lambda n, v: _number(n, v, positive=True),
    "parallel_stiffness_points": lambda n, v: _number(n, v, positive=True, integer=True),
}


def bench_contents(folder) -> dict:
    """Frequencies [Hz] and spring stacks of the bench logs in a folder (from their first rows).

    Parameters
    ----------
    folder : path
        A folder of bench logs.

    Returns
    -------
    dict
        ``{"frequencies_hz": sorted list, "stack_springs": sorted list}``.
    """
    import pandas as pd

    freqs, stacks = set(), set()
    for path in sorted(list(Path(folder).glob("*.csv.gz")) + list(Path(folder).glob("*.csv"))):
        try:
            row = pd.read_csv(path, nrows=1, usecols=["frequency_hz", "stack_springs"])
        except Exception as exc:  # noqa: BLE001 - pandas raises many kinds; name the file
            raise ValueError(f"{path}: not a readable bench log ({type(exc).__name__}: {exc})") from None
        freqs.add(float(row["frequency_hz"].iloc[0]))
        stacks.add(int(row["stack_springs"].iloc[0]))
    return {"frequencies_hz": sorted(freqs), "stack_springs": sorted(stacks)}


def _check_against_bench(out: dict):
    """Refuse frequencies and stacks that the bench folder has no logs of, listing those it has."""
    folder = out["data_dir"]
    have = bench_contents(folder)
    for name in ("frequencies_hz", "frequency_hz"):
        if name not in out:
            continue
        asked = out[name] if isinstance(out[name], list) else [out[name]]
        missing = [f for f in asked if not any(abs(f - g) <= 1e-9 * max(1.0, g) for g in have["frequencies_hz"])]
        if missing:
            raise ValueError(f"parameter {name}: no bench logs at {missing} Hz in {folder}; available: "
                             f"{have['frequencies_hz']} Hz")
    if "stack_springs" in out and out["stack_springs"] not in have["stack_springs"]:
        raise ValueError(f"parameter stack_springs: no bench logs of a {out['stack_springs']}-spring stack in "
                         f"{folder}; available: {have['stack_springs']}")


def validate_parameters(_create_dirs: bool = True, **values) -> SimpleNamespace:
    """Check a notebook's parameters and resolve them.

    Returns a namespace with the resolved values: ``actuator`` (from
    ``actuator_preset``), ``thermal`` (Table I, at ``ambient_temperature_c``
    if given), ``data_dir`` and ``output_dir`` as paths (``output_dir`` None
    when ""), and every other value checked.

    Parameters
    ----------
    _create_dirs : bool, default True
        Create ``output_dir`` if it does not exist (``False``: check the path only, as :func:`rerun` does).
    **values
        Notebook parameters by name (the ``parameters`` cell's names); unknown names are refused.

    Raises
    ------
    ValueError
        Naming the parameter and the bad value, or an unknown parameter.
    """
    unknown = sorted(set(values) - set(CHECKS))
    if unknown:
        raise ValueError(f"unknown parameter(s) {unknown}; known: {sorted(CHECKS)}")
    out = {name: (_output_dir(name, v, create=_create_dirs) if name == "output_dir" else CHECKS[name](name, v))
           for name, v in values.items()}
    if "data_dir" in out or "frequencies_hz" in out:  # frequencies_hz always selects bench logs (default data set)
        if "data_dir" not in out:
            out["data_dir"] = CHECKS["data_dir"]("data_dir", "")
        _check_against_bench(out)
    if "actuator_preset" in out:
        out["actuator"] = out["actuator_preset"]
        out["actuator_preset"] = values["actuator_preset"]
    th = ThermalParams.table_i()
    if "ambient_temperature_c" in out:
        th = th.replace(ambient_temperature_c=out["ambient_temperature_c"])
    out["thermal"] = th
    if "compliance_max_mrad_per_nm" in out and out["compliance_max_mrad_per_nm"] <= out.get("compliance_min_mrad_per_nm", 0):
        raise ValueError("parameter compliance_max_mrad_per_nm must exceed compliance_min_mrad_per_nm")
    if "sweep_max_mrad_per_nm" in out and out["sweep_max_mrad_per_nm"] <= out.get("sweep_min_mrad_per_nm", 0):
        raise ValueError("parameter sweep_max_mrad_per_nm must exceed sweep_min_mrad_per_nm")
    if "gear_ratio_max" in out and out["gear_ratio_max"] <= out.get("gear_ratio_min", 0):
        raise ValueError("parameter gear_ratio_max must exceed gear_ratio_min")
    _check_gait_names(out)
    _check_gait_csv(out)
    return SimpleNamespace(**out)


def _check_gait_csv(out):
    """A user's ``gait_csv`` read in full for every joint the chapter uses, before any kernel starts."""
    if out.get("gait_csv") is None:
        return
    from ..data import gait_trajectory

    joints = list(out.get("joints", [])) + ([out["joint"]] if isinstance(out.get("joint"), str) else [])
    for joint in dict.fromkeys(joints or ["knee", "ankle"]):
        try:
            gait_trajectory(out["gait_csv"], joint, out.get("body_mass_kg", 70.0), derivatives="periodic")  # as read
        except (TypeError, ValueError, KeyError) as exc:
            raise ValueError(f"parameter gait_csv: {out['gait_csv']} cannot be used for the {joint}: {exc}") from None


def notebook_paths(folder: Path | None = None) -> list[Path]:
    """The book's notebooks in reading order.

    Parameters
    ----------
    folder : path, optional
        Folder to list (``NN_*.ipynb``); the book's ``notebooks/`` by default.
    """
    folder = Path(folder) if folder else NOTEBOOK_DIR
    return sorted(p for p in folder.glob("[0-9][0-9]_*.ipynb"))


def notebook_parameters(path) -> dict:
    """Parameter names of a notebook with their default, type and help (``papermill.inspect_notebook``).

    Parameters
    ----------
    path : str or path
        An existing notebook file.
    """
    import papermill as pm

    if not isinstance(path, (str, Path)) or not Path(path).is_file():
        raise FileNotFoundError(f"notebook {path!r} does not exist")
    return pm.inspect_notebook(str(path))


def rerun(params: dict, out_dir, notebooks=None, force: bool = False, kernel_name: str | None = None) -> list[Path]:
    """Execute the notebooks with ``params`` into ``out_dir`` (papermill), refusing unknown names.

    Parameters
    ----------
    params : dict
        Global parameters (given to every notebook that declares them) and an
        optional ``"notebooks": {stem: {...}}`` section.
    out_dir : path
        Receives the executed notebooks and (through each notebook's
        ``output_dir`` parameter, unless set) their figures under ``figures/``.
    notebooks : list of str, optional
        Stems to run (default: all).
    force : bool
        Allow a non-empty ``out_dir``.
    kernel_name : str, optional
        Jupyter kernel to execute with (papermill's ``kernel_name``); the notebooks' own by default.
    """
    import papermill as pm

    if params is not None and not isinstance(params, dict):
        raise TypeError(f"params must be a mapping of parameter names to values, got {type(params).__name__}")
    force = as_bool("force", force)
    params = dict(params or {})
    per_nb = params.pop("notebooks", {}) or {}
    if not isinstance(per_nb, dict):
        raise ValueError(f"the 'notebooks' section must map notebook names to parameter mappings, got {per_nb!r}")
    for stem, extra in per_nb.items():
        if not isinstance(extra, dict):
            raise ValueError(f"notebooks: {stem}: expected a mapping of parameter names to values, got {extra!r}")
    paths = notebook_paths()
    stems = [p.stem for p in paths]
    if notebooks:
        missing = sorted(set(notebooks) - set(stems))
        if missing:
            raise ValueError(f"unknown notebook(s) {missing}; known: {stems}")
        paths = [p for p in paths if p.stem in notebooks]
    bad_nb = sorted(set(per_nb) - set(stems))
    if bad_nb:
        raise ValueError(f"notebooks section names unknown notebook(s) {bad_nb}; known: {stems}")
    declared = {p.stem: notebook_parameters(p) for p in paths}
    all_names = set().union(*[set(d) for d in declared.values()]) if declared else set()
    unknown = sorted(set(params) - all_names)
    if unknown:
        raise ValueError(f"unknown parameter(s) {unknown}: no notebook declares them; declared: {sorted(all_names)}")
    for stem, extra in per_nb.items():
        if stem in declared:
            bad = sorted(set(extra) - set(declared[stem]))
            if bad:
                raise ValueError(f"notebook {stem} has no parameter(s) {bad}; it declares {sorted(declared[stem])}")
    out = Path(out_dir).expanduser().resolve()
    _refuse_protected("out_dir", out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"out_dir {str(out)!r} is an existing file, not a folder")
    if out.exists() and any(out.iterdir()) and not force:
        raise FileExistsError(f"{out} is not empty; pass --force to write into it")
    # Every notebook's parameters are checked (names, types, ranges, data) before any kernel starts
    # or any file is written.
    plan = []
    for p in paths:
        mine = {k: v for k, v in params.items() if k in declared[p.stem]}
        mine.update(per_nb.get(p.stem, {}))
        if "output_dir" in declared[p.stem] and "output_dir" not in mine:
            mine["output_dir"] = str(out / "figures" / p.stem)
        for k, v in list(mine.items()):
            if k in ("data_dir", "gait_csv", "output_dir", "motors_file") and isinstance(v, str) and v:
                mine[k] = str(Path(v).expanduser().resolve())
        defaults = {k: _default_value(spec) for k, spec in declared[p.stem].items()}
        try:
            validate_parameters(_create_dirs=False, **{**defaults, **mine})
        except (ValueError, TypeError) as exc:
            raise ValueError(f"notebook {p.stem}: {exc}") from None
        plan.append((p, mine))
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for p, mine in plan:
        target = out / p.name
        pm.execute_notebook(str(p), str(target), parameters=mine, cwd=str(p.parent), kernel_name=kernel_name,
                            progress_bar=False)
        written.append(target)
    return written


def _default_value(spec: dict):
    """The Python value of a papermill-declared default (its source text)."""
    import ast

    text = spec.get("default")
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        raise ValueError(f"parameter {spec.get('name')}: default {text!r} is not a literal") from None


def _load_params(path: str) -> dict:
    return read_mapping_file(path)[1]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m seadesign.book.runner",
                                     description="Rerun the book's notebooks with new parameters (papermill).")
    parser.add_argument("params", help="YAML or JSON parameter file")
    parser.add_argument("--out", required=True, help="output folder for executed notebooks and figures")
    parser.add_argument("--only", action="append", help="run only this notebook stem (repeatable)")
    parser.add_argument("--force", action="store_true", help="write into a non-empty output folder")
    args = parser.parse_args(argv)
    try:
        written = rerun(_load_params(args.params), args.out, notebooks=args.only, force=args.force)
    except (ValueError, TypeError, FileExistsError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for w in written:
        print(f"wrote {w}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
