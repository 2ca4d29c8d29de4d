"""Spec sheets of designs and selections: what a designer hands on, as a dict, JSON, CSV, Markdown and a figure.

:func:`spec_sheet` (also ``SpringDesign.spec()``) gathers, for a
:class:`~seadesign.design.SpringDesign` or a :class:`~seadesign.actuator.Selection` (its
winner, or a named motor):

* the spring: compliance and stiffness, or for a nonlinear spring each segment's, the
  torque–deflection curve, the count of rigid segments and the segments that hold no sample;
* energies per cycle — eq. 8 (exact), eq. 9 (convex), eq. 8 without regeneration — against the
  rigid actuator (compliance 0), with the saving; the weighted *mean* over the tasks (weights
  normalised, energy per cycle as :func:`~seadesign.actuator.design_actuator` reports it) and
  each task's own;
* every limit's peak with the transmission's Coulomb friction kept (the model kernels of
  :mod:`seadesign.model`), its bound (imposed, or the actuator's rating when not imposed) and
  the margin, next to the friction-neglected value the design constrained;
* the winding temperature (eq. 6) after ``duration_s`` at the mix's RMS current and at steady
  state, with pass/fail against the maximum winding temperature (the motor's, or given);
* the motor and gearbox with their datasheet sources where known, the solver and the
  certificate (every constraint met to ``FEASIBILITY_RTOL``).

:meth:`SpecSheet.figure` draws the torque–deflection curve with the task's operating samples
and the motor's operating points on its speed–torque plane (matplotlib, the ``book`` extra).
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._spec_formats import csv_rows, jsonable, markdown

__all__ = ["spec_sheet", "SpecSheet"]

#: What the true model (``model="true"``) constrains where the stand-in neglects the Coulomb friction.
_TRUE_MODEL = {"max_torque_nm": "eq. 1, Coulomb friction kept", "max_voltage_v": "eq. 5, Coulomb friction kept",
               "max_current_a": "τm/kt, Coulomb friction kept", "max_rms_current_a": "τm/kt, Coulomb friction kept"}

#: Limit keyword -> (label, unit, what the design constrained on the paper's stand-in).
_LIMITS = {
    "max_velocity_rad_per_s": ("peak motor velocity", "rad/s", "eq. 7"),
    "max_torque_nm": ("peak motor torque", "N·m", "eq. 1, Coulomb friction neglected"),
    "max_voltage_v": ("peak supply voltage", "V", "eq. 5, Coulomb friction neglected"),
    "max_current_a": ("peak motor current", "A", "τm/kt, Coulomb friction neglected"),
    "max_rms_current_a": ("RMS motor current", "A", "τm/kt, Coulomb friction neglected"),
    "max_elongation_rad": ("peak spring elongation", "rad", "spring elongation δs"),
    "max_power_w": ("peak electrical power", "W", "convex upper bound, friction neglected"),
}


@dataclass(frozen=True, eq=False)
class SpecSheet:
    """A spec sheet: :meth:`to_dict`, :meth:`to_json`, :meth:`to_csv`, :meth:`to_markdown`, :meth:`figure`, :meth:`write`.

    Attributes
    ----------
    data : dict
        The sheet (JSON-serialisable; SI units in the keys).
    """

    data: dict
    _design: object = field(default=None, repr=False)

    @property
    def headline(self) -> str:
        """One line: spring, energy against rigid, saving, worst margin, winding temperature."""
        return self.data["headline"]

    def to_dict(self) -> dict:
        """A deep copy of the sheet as plain Python objects."""
        return json.loads(self.to_json())
    def to_json(self, indent: int = 2) -> str:
        """The sheet as JSON (non-finite numbers as null).

        Parameters
        ----------
        indent : int, default 2
            Spaces per indentation level.
        """
        return json.dumps(jsonable(self.data), indent=indent, ensure_ascii=False, allow_nan=False)

    def to_csv(self) -> str:
        """The sheet as CSV rows ``section,item,quantity,value,unit``."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["section", "item", "quantity", "value", "unit"])
        w.writerows(csv_rows(self.data))
        return buf.getvalue()

    def to_markdown(self) -> str:
        """The sheet as a Markdown page."""
        return markdown(self.data)

    def figure(self, path=None):
        """Torque–deflection curve and the motor's speed–torque plane (matplotlib); saved to ``path`` if given.

        Parameters
        ----------
        path : path, optional
            File to save (``.png``, ``.svg``, ``.pdf``).
        """
        try:
            import matplotlib

            if path is not None:
                matplotlib.use("Agg", force=False)
            import matplotlib.pyplot as plt
        except ImportError:
            raise ImportError("the spec sheet's figure needs matplotlib: pip install 'seadesign[book]'") from None
        fig = _figure(self, plt)
        if path is not None:
            fig.savefig(path, dpi=120, bbox_inches="tight")
            plt.close(fig)
        return fig

    def write(self, folder, stem: str = "spec", figure: bool = True) -> dict:
        """Write ``{stem}.json``, ``.csv``, ``.md`` (and ``.png``) into ``folder``; return ``{kind: path}``.

        Parameters
        ----------
        folder : path
            Created if needed.
        stem : str, default "spec"
            File name stem.
        figure : bool, default True
            Also write the figure (needs matplotlib).
        """
        if not isinstance(stem, str) or not stem or "/" in stem:
            raise ValueError(f"stem must be a file name without a folder, got {stem!r}")
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"json": out / f"{stem}.json", "csv": out / f"{stem}.csv", "markdown": out / f"{stem}.md"}
        paths["json"].write_text(self.to_json() + "\n", encoding="utf-8")
        paths["csv"].write_text(self.to_csv(), encoding="utf-8")
        paths["markdown"].write_text(self.to_markdown(), encoding="utf-8")
        if figure:
            paths["figure"] = out / f"{stem}.png"
            self.figure(paths["figure"])
        return paths


def spec_sheet(obj, *, duration_s: float = 3600.0, thermal=None, max_winding_temperature_c: float | None = None,
               motor=None, ambient_temperature_c: float = 25.0, notes=()) -> SpecSheet:
    """The spec sheet of a :class:`~seadesign.design.SpringDesign` or a :class:`~seadesign.actuator.Selection`.

    Parameters
    ----------
    obj : SpringDesign or Selection
        A design, or a selection (its winner's design unless ``motor`` names another).
    duration_s : float, default 3600
        How long the task mix runs, for the winding temperature [s].
    thermal : ThermalParams, optional
        Thermal network of the winding; the motor's (``seadesign.motors.thermal_from_motor``) when
        known, Table I's otherwise.
    max_winding_temperature_c : float, optional
        Pass/fail limit of the winding [°C]; the motor record's when known.
    motor : str or Motor, optional
        A catalogue motor (name or record) for the datasheet sources; with a selection, which
        motor's design to report (default: the winner).
    ambient_temperature_c : float, default 25
        Ambient temperature of a motor record's thermal network [°C] (a given ``thermal`` has its own).
    notes : sequence of str
        More notes for the sheet (e.g. plausibility findings).

    Returns
    -------
    SpecSheet
    """
    from ._checks import as_float, as_positive
    from .design import SpringDesign

    duration = as_positive("duration_s", duration_s)
    t_max = None if max_winding_temperature_c is None else as_float("max_winding_temperature_c",
                                                                     max_winding_temperature_c)
    selection = None
    if not isinstance(obj, SpringDesign):
        if not (hasattr(obj, "designs") and hasattr(obj, "best") and hasattr(obj, "winner")):
            raise TypeError(f"obj must be a SpringDesign or a Selection, got {type(obj).__name__}")
        selection = obj
        name = motor if isinstance(motor, str) else getattr(motor, "name", None) or obj.winner
        if name not in obj.designs:
            raise ValueError(f"motor {name!r} has no feasible design in the selection; designs: {sorted(obj.designs)}")
        design, motor = obj.designs[name], name
    else:
        design = obj
    record = _motor_record(motor)
    if t_max is None and record is not None:
        t_max = record.max_winding_temperature_c
    data = _design_data(design, record)
    data["thermal"] = _thermal(design, record, thermal, duration, t_max,
                               as_float("ambient_temperature_c", ambient_temperature_c))
    if selection is not None:
        data["kind"] = "selection"
        data["selection"] = _selection_data(selection, motor)
    data["notes"] = [*data.get("notes", []), *[str(n) for n in notes]]
    data["headline"] = _headline(data)
    return SpecSheet(data, design)


# ----------------------------------------------------------------------------- contents

def _motor_record(motor):
    from .motors import Motor, load_catalogue

    if motor is None or isinstance(motor, Motor):
        return motor
    if not isinstance(motor, str):
        raise TypeError(f"motor must be a catalogue motor name or a Motor, got {type(motor).__name__}")
    return load_catalogue().get(motor)


def _tasks(design):
    return [(t, t.actuator or design._actuator) for t in design._tasks]


def _weights(design):
    w = np.array([t.weight for t, _ in _tasks(design)], dtype=float)
    return w / w.sum() if w.sum() > 0 else np.full(w.size, 1.0 / w.size)


def _spring(design) -> dict:
    from .springs import LinearSpring

    sp = design.spring
    if isinstance(sp, LinearSpring):
        a = sp.compliance_rad_per_nm
        return {"type": "linear", "compliance_rad_per_nm": a, "compliance_mrad_per_nm": 1e3 * a,
                "stiffness_nm_per_rad": math.inf if a == 0 else 1.0 / a}
    a = np.asarray(sp.compliances_rad_per_nm, dtype=float)
    b = np.asarray(sp.breakpoints_nm, dtype=float)
    with np.errstate(divide="ignore"):
        k = np.where(a > 0, 1.0 / np.where(a > 0, a, 1.0), np.inf)
    curve = [float(x) for x in sp.elongation_rad(b)] if hasattr(sp, "elongation_rad") else None
    return {"type": "piecewise-linear", "segments": int(sp.n_segments), "breakpoints_nm": b.tolist(),
            "compliances_rad_per_nm": a.tolist(), "stiffnesses_nm_per_rad": k.tolist(),
            "rigid_segments": len(design.rigid_segments), "empty_segments": list(design.empty_segments),
            "curve": {"torque_nm": b.tolist(), "elongation_rad": curve}}


def _task_rows(design) -> list:
    from .energy import energy_convex, energy_exact, energy_no_regen

    rows = []
    for (t, act), r in zip(_tasks(design), design.per_task):
        tr = t.trajectory
        rigid = {"rigid_energy_exact_j": energy_exact(tr, act, 0.0), "rigid_energy_convex_j": energy_convex(tr, act, 0.0),
                 "rigid_energy_no_regen_j": energy_no_regen(tr, act, 0.0)}
        rows.append({"task": r["task"], "weight": float(t.weight), "duration_s": tr.duration_s,
                     "energy_exact_j": r["energy_exact_j"], "energy_convex_j": r["energy_convex_j"],
                     "energy_no_regen_j": r["energy_no_regen_j"], **rigid})
    return rows


def _energy(rows, w) -> dict:
    def mean(key):
        return float(sum(wi * r[key] for wi, r in zip(w, rows)))

    out = {"per": "cycle (weighted mean over the tasks, weights normalised)"}
    for eq, key in (("eq8_exact", "energy_exact_j"), ("eq9_convex", "energy_convex_j"),
                    ("no_regen", "energy_no_regen_j")):
        e, rigid = mean(key), mean(f"rigid_{key}")
        out[f"{eq}_j"], out[f"rigid_{eq}_j"] = e, rigid
        out[f"saving_{eq}_pct"] = 100.0 * (rigid - e) / rigid if rigid > 0 else 0.0
    return out


def _peaks(design) -> dict:
    """Worst-task peaks with Coulomb friction kept (and the friction-independent kinematic ones)."""
    from .model import (electrical_power_w, elongation_rad, motor_current_a, motor_torque_nm, motor_velocity_rad_per_s,
                        supply_voltage_v)

    worst = {k: 0.0 for k in _LIMITS}
    points = []
    for t, act in _tasks(design):
        tr, sp = t.trajectory, design.spring
        v = motor_velocity_rad_per_s(tr, act, sp)
        tau = motor_torque_nm(tr, act, sp, friction=True)
        i = motor_current_a(tr, act, sp, friction=True)
        here = {"max_velocity_rad_per_s": np.max(np.abs(v)), "max_torque_nm": np.max(np.abs(tau)),
                "max_voltage_v": np.max(np.abs(supply_voltage_v(tr, act, sp, friction=True))),
                "max_current_a": np.max(np.abs(i)), "max_rms_current_a": np.sqrt(np.mean(i * i)),
                "max_elongation_rad": np.max(np.abs(elongation_rad(tr, sp))),
                "max_power_w": np.max(electrical_power_w(tr, act, sp, friction=True))}
        worst = {k: max(worst[k], float(here[k])) for k in worst}
        points.append({"task": t.name or tr.label, "velocity_rad_per_s": v, "torque_nm": tau,
                       "elongation_rad": elongation_rad(tr, sp), "load_torque_nm": tr.torque_nm})
    return worst, points


def _limits(design) -> list:
    act = design._actuator
    worst, _ = _peaks(design)
    imposed = {name.split(" ")[0]: (name, v, b) for name, (v, b) in design.constraints.items()}
    ratings = {"max_velocity_rad_per_s": (act.max_velocity_rad_per_s, "rating: max. velocity"),
               "max_voltage_v": (act.voltage_v, "rating: supply voltage"),
               "max_rms_current_a": (act.continuous_torque_nm / act.torque_constant_nm_per_a,
                                     "rating: continuous torque / kt")}
    rows = []
    for key, (label, unit, what) in _LIMITS.items():
        if key in imposed:
            name, cval, bound = imposed[key]
            source = f"imposed ({name})"
            if getattr(design, "model", "convex") == "true":
                what = _TRUE_MODEL.get(key, what)
        else:  # not a limit of the design: nothing was constrained
            what = "–"
            if key in ratings:
                bound, source = ratings[key]
                cval = None
            else:
                bound, source, cval = None, "none", None
        value = worst[key]
        if key == "max_velocity_rad_per_s" and key in imposed and "(peak)" not in imposed[key][0]:
            value = imposed[key][1]  # a velocity norm other than the peak: the constrained norm itself
        margin = None if bound is None or bound <= 0 else 100.0 * (bound - value) / bound
        rows.append({"limit": key, "quantity": label, "unit": unit, "value_with_friction": value, "bound": bound,
                     "margin_pct": margin, "bound_source": source, "constrained_value": cval, "constrained": what,
                     "met": None if bound is None else bool(value <= bound * (1 + 1e-9))})
    return rows


def _rms_current(design) -> float:
    from .model import motor_current_a

    num = den = 0.0
    for (t, act), w in zip(_tasks(design), _weights(design)):
        i = motor_current_a(t.trajectory, act, design.spring, friction=True)
        num, den = num + w * t.trajectory.duration_s * float(np.mean(i * i)), den + w * t.trajectory.duration_s
    return math.sqrt(num / den) if den > 0 else 0.0


def _thermal(design, record, thermal, duration, t_max, ambient_c) -> dict:
    from .parameters import ThermalParams
    from .thermal import steady_state_temperature, winding_temperature_constant_current

    source = "given"
    if thermal is None and record is not None:
        from .motors import thermal_from_motor

        try:
            thermal = thermal_from_motor(record, ambient_temperature_c=ambient_c)
            source = f"motor record {record.name}"
        except ValueError:
            thermal = None
    if thermal is None:
        thermal, source = ThermalParams.table_i(), "Table I (no motor thermal data given)"
    if not isinstance(thermal, ThermalParams):
        raise TypeError(f"thermal must be a ThermalParams, got {type(thermal).__name__}")
    act = design._actuator
    i = _rms_current(design)
    try:
        after = float(winding_temperature_constant_current(i, duration, act, thermal, n_points=2).winding_c[-1])
    except ValueError:
        after = math.inf
    try:
        steady = float(steady_state_temperature(i, act, thermal)[0])
    except ValueError:
        steady = math.inf
    ok = None if t_max is None else bool(after <= t_max)
    return {"rms_current_a": i, "duration_s": duration, "winding_after_duration_c": after, "winding_steady_c": steady,
            "ambient_c": thermal.ambient_temperature_c, "max_winding_c": t_max, "pass": ok,
            "pass_steady": None if t_max is None else bool(steady <= t_max), "thermal_source": source}


def _motor(design, record) -> dict:
    act = design._actuator
    out = {"actuator": act.to_dict(), "gearbox": {"gear_ratio": act.gear_ratio, "gear_efficiency": act.gear_efficiency,
                                                  "coulomb_nm": act.coulomb_nm,
                                                  "load_coulomb_fraction": act.gear_load_coulomb_fraction}}
    if record is not None:
        sources = {}
        for f, key in sorted(record.value_sources.items()):
            src = record.sources.get(key)
            sources[f] = src.get("title", str(src)) if isinstance(src, dict) else str(src)
        out["motor"] = {"name": record.name, "manufacturer": record.manufacturer, "model": record.model,
                        "part_number": record.part_number, "file": Path(record.path).name if record.path else None,
                        "sources": sources}
    else:
        out["motor"] = None
    return out


def _design_data(design, record) -> dict:
    from .design import FEASIBILITY_RTOL
    from .design.problem import NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM as FLOOR

    rows = _task_rows(design)
    ratios = {k: (v / b if b > 0 else math.inf) for k, (v, b) in design.constraints.items()}
    worst = max(ratios, key=ratios.get) if ratios else None
    data = {"kind": "design", "spring": _spring(design), "energy": _energy(rows, _weights(design)), "tasks": rows,
            "limits": _limits(design), **_motor(design, record),
            "solver": {"method": design.method, "solver": design.solver, "status": design.status,
                       "solve_time_s": design.solve_time_s, "objective": dict(design.objective),
                       "objective_value": design.objective_value, "optimum_unique": design.optimum_unique,
                       "active_constraints": list(design.active_constraints)},
            "certificate": {"all_constraints_met": all(v <= b * (1 + FEASIBILITY_RTOL)
                                                       for v, b in design.constraints.values()),
                            "feasibility_rtol": FEASIBILITY_RTOL, "tightest_constraint": worst,
                            "tightest_ratio": ratios.get(worst) if worst else None,
                            "checked": "every constraint evaluated at the returned spring, worst task and scenario"},
            "notes": []}
    sp, notes = data["spring"], data["notes"]
    if sp["type"] != "linear":  # rigid (at most the default smallest compliance) and empty segments, if any
        notes += [f"{sp['rigid_segments']} of {sp['segments']} segments are rigid (compliance at most {FLOOR:g} "
                  "rad/(N·m))"] * bool(sp["rigid_segments"])
        notes += [f"segments {sp['empty_segments']} hold no sample of the load: no data set their "
                  "compliance"] * bool(sp["empty_segments"])
    for r in data["limits"]:
        if r["met"] is False:
            data["notes"].append(f"{r['quantity']} with Coulomb friction kept, {r['value_with_friction']:.4g} "
                                 f"{r['unit']}, exceeds its bound {r['bound']:.4g} ({r['bound_source']})")
    return data


def _selection_data(sel, motor) -> dict:
    best = sel.best
    keep = [c for c in ("motor", "gear_ratio", "feasible", "binding", "compliance_mrad_per_nm", "energy_convex_j",
                        "energy_exact_j", "energy_no_regen_j", "rms_current_a", "winding_1h_c", "max_winding_c",
                        "pareto", sel.size) if c in best.columns]
    cand = sel.candidates
    return {"reported_motor": motor, "winner": sel.winner, "size_measure": sel.size_label,
            "candidates": int(len(cand)), "feasible_candidates": int(cand["feasible"].sum()),
            "best_per_motor": best[keep].to_dict(orient="records"), "elapsed_s": sel.elapsed_s}


def _headline(d) -> str:
    sp, e, th = d["spring"], d["energy"], d["thermal"]
    what = (f"linear spring {sp['stiffness_nm_per_rad']:.4g} N·m/rad ({sp['compliance_mrad_per_nm']:.4g} mrad/(N·m))"
            if sp["type"] == "linear" else f"{sp['segments']}-segment spring")
    margins = [r for r in d["limits"] if r["margin_pct"] is not None]
    tight = min(margins, key=lambda r: r["margin_pct"]) if margins else None
    m = f"; tightest margin {tight['margin_pct']:.3g} % ({tight['quantity']})" if tight else ""
    ok = {True: "pass", False: "FAIL", None: "no limit given"}[th["pass"]]
    motor = f"{d['motor']['name']}, " if d.get("motor") else ""
    return (f"{motor}gear ratio {d['gearbox']['gear_ratio']:g}: {what}; {e['eq8_exact_j']:.4g} J per cycle (eq. 8) "
            f"against {e['rigid_eq8_exact_j']:.4g} J rigid, saving {e['saving_eq8_exact_pct']:.3g} %{m}; winding "
            f"{th['winding_after_duration_c']:.4g} °C after {th['duration_s']:g} s ({ok})")


def _figure(sheet, plt):
    d, design = sheet.data, sheet._design
    act = design._actuator
    _, points = _peaks(design)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    tmin = min(float(np.min(p["load_torque_nm"])) for p in points)
    tmax = max(float(np.max(p["load_torque_nm"])) for p in points)
    grid = np.linspace(tmin, tmax, 200)
    sp = design.spring
    curve = sp.elongation_rad(grid) if hasattr(sp, "elongation_rad") else sp.compliance_rad_per_nm * grid
    ax1.plot(np.degrees(curve), grid, "k-", lw=2, label="spring")
    for p in points:
        ax1.plot(np.degrees(p["elongation_rad"]), p["load_torque_nm"], ".", ms=2, label=p["task"])
    ax1.set_xlabel("deflection [deg]")
    ax1.set_ylabel("spring torque [N·m]")
    ax1.set_title("torque–deflection")
    ax1.legend(fontsize=7)
    kt, rm, v_s = act.torque_constant_nm_per_a, act.resistance_ohm, act.voltage_v
    w = np.linspace(-1.1 * v_s / kt, 1.1 * v_s / kt, 50)
    for sign in (1, -1):  # the DC motor's speed–torque lines at the supply voltage (eq. 5)
        ax2.plot(w, kt * (sign * v_s - kt * w) / rm, "r--", lw=1, label="supply voltage" if sign > 0 else None)
    for sign in (1, -1):
        ax2.axvline(sign * act.max_velocity_rad_per_s, color="0.4", ls=":", lw=1,
                    label="max. velocity" if sign > 0 else None)
        ax2.axhline(sign * act.continuous_torque_nm, color="b", ls=":", lw=1,
                    label="continuous torque" if sign > 0 else None)
    for p in points:
        ax2.plot(p["velocity_rad_per_s"], p["torque_nm"], ".", ms=2, label=p["task"])
    peak_tau = max(float(np.max(np.abs(p["torque_nm"]))) for p in points)
    ax2.set_ylim(-1.5 * max(peak_tau, act.continuous_torque_nm), 1.5 * max(peak_tau, act.continuous_torque_nm))
    ax2.set_xlabel("motor velocity [rad/s]")
    ax2.set_ylabel("motor torque (with friction) [N·m]")
    ax2.set_title("motor operating points")
    ax2.legend(fontsize=7)
    fig.suptitle(d["headline"], fontsize=8)
    fig.tight_layout()
    return fig
