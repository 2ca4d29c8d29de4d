"""The spec sheet's text formats: JSON-ready values, CSV rows and the Markdown page of :class:`seadesign.spec.SpecSheet`."""

from __future__ import annotations

import json
import math

import numpy as np

__all__ = ["jsonable", "csv_rows", "markdown", "fmt"]


def jsonable(x):
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, (np.bool_, bool, np.integer)):
        return bool(x) if isinstance(x, (np.bool_, bool)) else int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    return x


def _unit_of(key: str) -> str:
    from .units import unit_of

    unit = unit_of(key) or ("%" if key.endswith("_pct") else "")
    for a, b in (("**2", "²"), ("**0.5", "^½"), ("*", "·"), ("ohm", "Ω"), ("degC", "°C")):
        unit = unit.replace(a, b)
    return unit


def csv_rows(d):
    for key in ("spring", "energy", "thermal", "gearbox", "actuator", "solver", "certificate"):
        for k, v in (d.get(key) or {}).items():
            if isinstance(v, dict):
                continue
            yield [key, "", k, json.dumps(jsonable(v), ensure_ascii=False) if isinstance(v, list) else jsonable(v),
                   _unit_of(k)]
    for r in d["limits"]:
        for k in ("value_with_friction", "bound", "margin_pct", "constrained_value"):
            yield ["limits", r["limit"], k, jsonable(r[k]), "%" if k == "margin_pct" else r["unit"]]
    for r in d["tasks"]:
        for k, v in r.items():
            if k != "task":
                yield ["tasks", r["task"], k, jsonable(v), _unit_of(k)]
    if d.get("motor"):
        for f, src in d["motor"]["sources"].items():
            yield ["motor", d["motor"]["name"], f"source of {f}", src, ""]


def fmt(x, digits=4):
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(x)
    if isinstance(x, float) and not math.isfinite(x):
        return "∞" if x > 0 else "−∞"
    return f"{x:.{digits}g}" if isinstance(x, (float, np.floating)) else str(x)


def _table(header, rows) -> list:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    out += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in rows]
    return out + [""]


def markdown(d) -> str:
    sp, e, th, s = d["spring"], d["energy"], d["thermal"], d["solver"]
    lines = [f"# Spec sheet ({d['kind']})", "", f"**{d['headline']}**", "", "## Spring", ""]
    if sp["type"] == "linear":
        lines += _table(["quantity", "value", "unit"], [["stiffness", sp["stiffness_nm_per_rad"], "N·m/rad"],
                                                        ["compliance", sp["compliance_mrad_per_nm"], "mrad/(N·m)"]])
    else:
        b = sp["breakpoints_nm"]
        lines += [f"{sp['segments']} segments, {sp['rigid_segments']} rigid.", ""]
        lines += _table(["segment", "torque from [N·m]", "to [N·m]", "compliance [mrad/(N·m)]", "stiffness [N·m/rad]"],
                        [[k + 1, b[k], b[k + 1], 1e3 * a, kk] for k, (a, kk) in
                         enumerate(zip(sp["compliances_rad_per_nm"], sp["stiffnesses_nm_per_rad"]))])
    lines += [f"## Energy per {e['per']}", ""]
    lines += _table(["energy", "design [J]", "rigid [J]", "saving [%]"],
                    [["eq. 8 (exact)", e["eq8_exact_j"], e["rigid_eq8_exact_j"], e["saving_eq8_exact_pct"]],
                     ["eq. 9 (convex)", e["eq9_convex_j"], e["rigid_eq9_convex_j"], e["saving_eq9_convex_pct"]],
                     ["eq. 8 without regeneration", e["no_regen_j"], e["rigid_no_regen_j"], e["saving_no_regen_pct"]]])
    if len(d["tasks"]) > 1:
        lines += _table(["task", "weight", "eq. 8 [J]", "eq. 9 [J]", "no regen. [J]", "rigid eq. 8 [J]"],
                        [[r["task"], r["weight"], r["energy_exact_j"], r["energy_convex_j"], r["energy_no_regen_j"],
                          r["rigid_energy_exact_j"]] for r in d["tasks"]])
    lines += ["## Limits (peaks with Coulomb friction kept, worst task)", ""]
    lines += _table(["quantity", "value", "bound", "margin [%]", "unit", "bound from", "designed on"],
                    [[r["quantity"], r["value_with_friction"], r["bound"], r["margin_pct"], r["unit"],
                      r["bound_source"], r["constrained"]] for r in d["limits"]])
    ok = {True: "pass", False: "**FAIL**", None: "no maximum given"}
    lines += ["## Winding temperature (eq. 6)", ""]
    lines += _table(["quantity", "value", "unit"],
                    [["RMS current (mix, friction kept)", th["rms_current_a"], "A"],
                     [f"winding after {fmt(th['duration_s'])} s", th["winding_after_duration_c"], "°C"],
                     ["winding at steady state", th["winding_steady_c"], "°C"],
                     ["maximum winding temperature", th["max_winding_c"], "°C"],
                     ["after the duration", ok[th["pass"]], ""], ["at steady state", ok[th["pass_steady"]], ""]])
    lines += [f"Thermal network: {th['thermal_source']}; ambient {fmt(th['ambient_c'])} °C.", ""]
    g = d["gearbox"]
    lines += ["## Motor and gearbox", ""]
    if d.get("motor"):
        m = d["motor"]
        lines += [f"{m['manufacturer']} {m['model']} (`{m['name']}`" + (f", {m['file']}" if m.get("file") else "")
                  + f"); gear ratio {fmt(g['gear_ratio'])}, efficiency {fmt(g['gear_efficiency'])}, Coulomb friction "
                  f"{fmt(g['coulomb_nm'])} N·m (motor side).", ""]
        srcs = sorted(set(m["sources"].values()))
        lines += ["Datasheet sources:", ""] + [f"- {s_}" for s_ in srcs] + [""]
    else:
        lines += [f"Gear ratio {fmt(g['gear_ratio'])}, efficiency {fmt(g['gear_efficiency'])}, Coulomb friction "
                  f"{fmt(g['coulomb_nm'])} N·m (motor side); motor: no catalogue record given (no datasheet source).", ""]
    lines += _table(["actuator parameter", "value", "unit"],
                    [[k, v, _unit_of(k)] for k, v in d["actuator"].items()])
    if d.get("selection"):
        sel = d["selection"]
        lines += ["## Selection", "", f"{sel['feasible_candidates']} of {sel['candidates']} candidates feasible; "
                  f"winner {sel['winner']}; reported {sel['reported_motor']}.", ""]
        if sel["best_per_motor"]:
            cols = list(sel["best_per_motor"][0])
            lines += _table(cols, [[r[c] for c in cols] for r in sel["best_per_motor"]])
    c = d["certificate"]
    lines += ["## Solver and certificate", "",
              f"{s['method']}/{s['solver']} {s['status']} in {1e3 * s['solve_time_s']:.3g} ms; objective "
              f"{s['objective']} = {fmt(s['objective_value'])}; unique optimum: {fmt(s['optimum_unique'])}; active "
              f"constraints: {', '.join(s['active_constraints']) or 'none'}.", "",
              f"All constraints met to rtol {c['feasibility_rtol']:g}: {fmt(c['all_constraints_met'])} ({c['checked']}); "
              f"tightest: {c['tightest_constraint'] or '–'} at {fmt(c['tightest_ratio'])} of its bound.", ""]
    if d.get("notes"):
        lines += ["## Notes", ""] + [f"- {n}" for n in d["notes"]] + [""]
    return "\n".join(lines)
