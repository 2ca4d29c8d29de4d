"""The command line: ``python -m seadesign design PARAMS.yml --out DIR`` and ``select``.

Both read a YAML (or JSON) file in the conventions of the book's runner
(:mod:`seadesign.book.runner`: the same parameter names, checked by its
:func:`~seadesign.book.runner.validate_parameters` — name, type, range and against the data),
check everything, design, and only then write the spec sheet (``spec.json``, ``spec.csv``,
``spec.md``) and its figure (``spec.png``, with matplotlib) into ``--out``; ``select`` also writes
every candidate (``candidates.csv``). A bad parameter, a gait file that does not load, or an
infeasible design writes nothing.

Parameters used (all optional)::

    actuator_preset: table_i         # design: the actuator (or motors: [name] with gear_ratio)
    motors: [maxon_ec45flat_70w_36v]  # design: one catalogue motor; select: the candidates (default: all)
    gear_ratio: 50                    # design, with a catalogue motor
    gear_ratio_min: 20                # select: the gear ratios swept
    gear_ratio_max: 150
    gear_ratio_points: 27
    transmission_coulomb_nm: 0.036    # with a catalogue motor [N·m, motor side]
    gear_efficiency: 0.9
    joint: ankle
    body_mass_kg: 80
    activities: [walk_Winter]         # packaged gait trajectories (or activity_mix: {name: weight})
    task_weights: [1.0]
    gait_csv: my_walk.csv             # a table in the packaged layout (its stem is an activity name)
    segments: 1                       # > 1: a piecewise-linear spring
    max_elongation_deg: 15
    max_motor_velocity_rpm: 2455
    supply_voltage_v: 36              # a supply-voltage limit [V]
    ambient_temperature_c: 25
    hour_duration_s: 3600             # the winding temperature after this time
    max_winding_temperature_c: 125    # its pass/fail limit
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path

__all__ = ["main", "plan", "run"]

DEFAULTS = {"joint": "knee", "body_mass_kg": 70.0, "hour_duration_s": 3600.0}
#: The runner's parameters the command line reads; any other is refused (it would be ignored).
USED = {"actuator_preset", "motors", "gear_ratio", "gear_ratio_min", "gear_ratio_max", "gear_ratio_points",
        "transmission_coulomb_nm", "gear_efficiency", "joint", "body_mass_kg", "activities", "activity_mix",
        "task_weights", "gait_csv", "segments", "max_elongation_deg", "max_motor_velocity_rpm", "supply_voltage_v",
        "ambient_temperature_c", "hour_duration_s", "max_winding_temperature_c", "quick"}


def _tasks(p):
    """The tasks of the parameters (packaged gait trajectories and/or ``gait_csv``), with weights."""
    from .data import gait, gait_names, gait_trajectory
    from .design import Task

    csv = getattr(p, "gait_csv", None)
    mix = getattr(p, "activity_mix", None)
    names = list(mix) if mix else list(getattr(p, "activities", None) or ([] if csv else ["walk_Winter"]))
    weights = list(mix.values()) if mix else getattr(p, "task_weights", None)
    if csv is not None and (not names or csv.stem not in names):
        names.append(csv.stem)
    if weights is not None and len(weights) != len(names):
        raise ValueError(f"parameter task_weights: {len(weights)} weight(s) for {len(names)} activit(ies) {names}")
    weights = weights or [1.0] * len(names)
    tasks = []
    for name, w in zip(names, weights):
        if csv is not None and name == csv.stem and name not in gait_names():
            try:
                tr = gait_trajectory(csv, p.joint, p.body_mass_kg, derivatives="periodic")  # read as a cycle
            except (TypeError, ValueError) as exc:
                raise ValueError(f"parameter gait_csv: {exc}") from None
        else:
            tr = gait(name, p.joint, p.body_mass_kg)
        tasks.append(Task(tr, weight=float(w), name=f"{name} {p.joint}"))
    return tasks


def _limits(p) -> dict:
    kw = {}
    if getattr(p, "max_elongation_deg", None) is not None:
        kw["max_elongation_rad"] = math.radians(p.max_elongation_deg)
    if getattr(p, "max_motor_velocity_rpm", None) is not None:
        kw["max_velocity_rad_per_s"] = p.max_motor_velocity_rpm * 2 * math.pi / 60
    if getattr(p, "supply_voltage_v", None) is not None:
        kw["max_voltage_v"] = p.supply_voltage_v
    return kw


def _check_output(out, force: bool) -> Path:
    from .book.runner import _refuse_protected

    from .data import data_root

    path = Path(out).expanduser().resolve()
    _refuse_protected("--out", path)
    root = data_root().resolve()  # the installed data (site-packages/seadesign/_data in a wheel)
    if path == root or root in path.parents:
        raise ValueError(f"--out: {str(path)!r} is inside the package data {root}; choose a folder elsewhere")
    if path.exists() and not path.is_dir():
        raise FileExistsError(f"--out {str(path)!r} is an existing file, not a folder")
    if path.exists() and any(path.iterdir()) and not force:
        raise FileExistsError(f"--out {path} is not empty; pass --force to write into it")
    return path


def plan(command: str, params: dict):
    """Validate the parameters of ``command`` (``"design"`` or ``"select"``); return the resolved namespace.

    Parameters
    ----------
    command : {"design", "select"}
    params : dict
        The parameter file's mapping (the runner's names).

    Raises
    ------
    ValueError
        Naming the parameter (from :func:`seadesign.book.runner.validate_parameters`, or an unused
        name, or a combination the command cannot take).
    """
    from .book.runner import validate_parameters

    if command not in ("design", "select"):
        raise ValueError(f"command must be 'design' or 'select', got {command!r}")
    if not isinstance(params, dict):
        raise ValueError(f"the parameter file must hold a mapping of names to values, got {type(params).__name__}")
    if "notebooks" in params:
        raise ValueError("the parameter file has a 'notebooks' section: that is for the book's runner "
                         "(python -m seadesign.book.runner), not for the command line")
    unused = sorted(set(params) - USED)
    if unused:
        raise ValueError(f"parameter(s) {unused} are not read by 'python -m seadesign {command}' (they would be "
                         f"ignored); it reads {sorted(USED)}")
    p = validate_parameters(_create_dirs=False, **{**DEFAULTS, **params})
    if command == "design":
        motors = getattr(p, "motors", None)
        if motors is not None and len(motors) != 1:
            raise ValueError(f"parameter motors: 'design' takes one motor, got {motors}; use 'select' for several")
        if motors and "actuator_preset" in params:
            raise ValueError("give actuator_preset or motors (with gear_ratio), not both")
        if motors and getattr(p, "gear_ratio", None) is None:
            raise ValueError("parameter gear_ratio is required with a catalogue motor")
    return p


def _actuator(p):
    from .parameters import ActuatorParams

    motors = getattr(p, "motors", None)
    if not motors:
        act = getattr(p, "actuator", None) or ActuatorParams.table_i()
        return (act.replace(gear_ratio=p.gear_ratio) if getattr(p, "gear_ratio", None) else act), None
    from .actuator import candidate_actuator
    from .motors import load_catalogue

    m = load_catalogue()[motors[0]]
    act = candidate_actuator(m, p.gear_ratio, coulomb_friction_nm=getattr(p, "transmission_coulomb_nm", 0.036),
                             gear_efficiency=getattr(p, "gear_efficiency", 1.0))
    return act, m


def run(command: str, params: dict, out, force: bool = False, figure: bool = True) -> dict:
    """Validate, design (or select), then write the spec sheet into ``out``; return ``{kind: path}``.

    Parameters
    ----------
    command : {"design", "select"}
    params : dict
        The parameter file's mapping.
    out : path
        Output folder (refused inside the data or notebook folders; must be empty unless ``force``).
    force : bool, default False
        Write into a non-empty folder.
    figure : bool, default True
        Write the figure (skipped with a note when matplotlib is missing).
    """
    from .plausibility import check_actuator, check_limits

    p = plan(command, params)
    target = _check_output(out, force)
    tasks = _tasks(p)
    limits = _limits(p)
    notes = []
    if command == "design":
        from .design import design_spring

        act, motor = _actuator(p)
        notes += check_actuator(act, warn=False) + check_limits(act, warn=False, **limits)
        d = design_spring(tasks, act, segments=int(getattr(p, "segments", 1)), **limits)
        subject, extra = d, None
    else:
        import numpy as np

        from .actuator import design_actuator

        ratios = np.linspace(getattr(p, "gear_ratio_min", 20.0), getattr(p, "gear_ratio_max", 150.0),
                             int(getattr(p, "gear_ratio_points", 27)))
        limits.pop("max_velocity_rad_per_s", None)  # the motors' own ratings (velocity, voltage, currents)
        limits.pop("max_voltage_v", None)
        subject = design_actuator(tasks, getattr(p, "motors", None), ratios,
                                  coulomb_friction_nm=getattr(p, "transmission_coulomb_nm", 0.036),
                                  gear_efficiency=getattr(p, "gear_efficiency", 1.0),
                                  segments=int(getattr(p, "segments", 1)), progress=False, **limits)
        motor, extra = None, subject.candidates
    options = dict(duration_s=p.hour_duration_s, max_winding_temperature_c=getattr(p, "max_winding_temperature_c", None),
                   ambient_temperature_c=p.thermal.ambient_temperature_c, notes=notes)
    if command == "design":
        sheet = subject.spec(thermal=None if motor is not None else p.thermal, motor=motor, **options)
    else:  # Selection.spec() where the class has it
        sheet = subject.spec(**options) if hasattr(subject, "spec") else _spec(subject, **options)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        figure = False
        print("note: no figure (matplotlib is not installed: pip install 'seadesign[book]')", file=sys.stderr)
    paths = sheet.write(target, figure=figure)
    if extra is not None:
        paths["candidates"] = target / "candidates.csv"
        extra.to_csv(paths["candidates"], index=False)
    return {"headline": sheet.headline, **paths}


def _spec(selection, **options):
    """The spec sheet of a selection."""
    from .spec import spec_sheet

    return spec_sheet(selection, **options)


def main(argv=None) -> int:
    """Entry point of ``python -m seadesign`` and the ``seadesign`` script; returns the exit status (0, or 2 on an error).

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default: ``sys.argv[1:]``).
    """
    from .parameters import read_mapping_file

    parser = argparse.ArgumentParser(prog="python -m seadesign",
                                     description="Design a series spring, or select motor, gear and spring, from a "
                                                 "parameter file (the book's runner's names); writes a spec sheet.")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, what in (("design", "design the series spring of one actuator"),
                       ("select", "select motor x gear ratio x spring from the catalogue")):
        s = sub.add_parser(name, help=what, description=what)
        s.add_argument("params", help="YAML or JSON parameter file")
        s.add_argument("--out", required=True, help="output folder for the spec sheet and figure")
        s.add_argument("--force", action="store_true", help="write into a non-empty output folder")
        s.add_argument("--no-figure", action="store_true", help="do not draw the figure")
    args = parser.parse_args(argv)
    from .design import InfeasibleDesignError, SolverError

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            _, params = read_mapping_file(args.params)
            result = run(args.command, params, args.out, force=args.force, figure=not args.no_figure)
        for w in caught:
            print(f"warning: {w.message}", file=sys.stderr)
    except (ValueError, TypeError, FileExistsError, FileNotFoundError, InfeasibleDesignError, SolverError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(result.pop("headline"))
    for kind, path in result.items():
        print(f"wrote {kind}: {path}")
    return 0
