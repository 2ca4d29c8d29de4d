"""Spec sheets of designs and selections: contents, formats, figure."""

import csv
import io
import json
import math

import pytest

import seadesign as sd
from seadesign.actuator import design_actuator
from seadesign.data import gait
from seadesign.design import design_spring
from seadesign.energy import energy_exact
from seadesign.spec import SpecSheet, spec_sheet


@pytest.fixture(scope="module")
def design():
    return design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), max_velocity_rad_per_s=True,
                         max_elongation_rad=math.radians(15))


def test_design_sheet_contents(design):
    s = design.spec()
    assert isinstance(s, SpecSheet)
    d = s.to_dict()
    assert d["spring"]["compliance_rad_per_nm"] == pytest.approx(design.compliance_rad_per_nm)
    assert d["spring"]["stiffness_nm_per_rad"] == pytest.approx(1 / design.compliance_rad_per_nm)
    e = d["energy"]
    assert e["eq8_exact_j"] == pytest.approx(design.energy_exact_j)
    assert e["eq9_convex_j"] == pytest.approx(design.energy_convex_j)
    assert e["no_regen_j"] == pytest.approx(design.energy_no_regen_j)
    rigid = energy_exact(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), 0.0)
    assert e["rigid_eq8_exact_j"] == pytest.approx(rigid)
    assert e["saving_eq8_exact_pct"] == pytest.approx(100 * (rigid - design.energy_exact_j) / rigid)
    lim = {r["limit"]: r for r in d["limits"]}
    assert lim["max_elongation_rad"]["bound"] == pytest.approx(math.radians(15))
    assert lim["max_elongation_rad"]["value_with_friction"] == pytest.approx(design.peak_elongation_rad)
    assert lim["max_torque_nm"]["value_with_friction"] == pytest.approx(design.peak_torque_nm)
    assert lim["max_voltage_v"]["bound_source"].startswith("rating")
    th = d["thermal"]
    assert th["winding_steady_c"] >= th["winding_after_duration_c"] >= th["ambient_c"]
    assert th["pass"] is None
    assert d["certificate"]["all_constraints_met"] is True
    assert d["solver"]["method"] == design.method


def test_weighted_tasks_are_a_mean_per_cycle():
    act = sd.ActuatorParams.table_i()
    walk, stairs = gait("walk_Winter", "ankle"), gait("stairAscent_Riener", "ankle")
    d = design_spring([walk, stairs], act, weights=[80, 20], max_elongation_rad=0.3)
    e = d.spec().data["energy"]
    per = [r["energy_exact_j"] for r in d.per_task]
    assert e["eq8_exact_j"] == pytest.approx(0.8 * per[0] + 0.2 * per[1])


def test_formats(design, tmp_path):
    s = design.spec(max_winding_temperature_c=100.0)
    assert s.data["thermal"]["pass"] is True
    j = json.loads(s.to_json())
    assert j["headline"] == s.headline
    rows = list(csv.reader(io.StringIO(s.to_csv())))
    assert rows[0] == ["section", "item", "quantity", "value", "unit"]
    assert ["spring", "", "stiffness_nm_per_rad", "125.0", "N·m/rad"] in rows
    md = s.to_markdown()
    assert "| stiffness | 125 | N·m/rad |" in md and "## Winding temperature" in md
    paths = s.write(tmp_path)
    assert set(paths) == {"json", "csv", "markdown", "figure"}
    assert all(p.stat().st_size > 0 for p in paths.values())


def test_nonlinear_sheet_with_a_catalogue_motor():
    d = design_spring(gait("walk_Winter", "ankle"), sd.ActuatorParams.table_i(), segments=4, max_elongation_rad=0.3)
    s = spec_sheet(d, motor="tmotor_u8_kv100_table_i", max_winding_temperature_c=125.0)
    sp = s.data["spring"]
    assert sp["segments"] == 4 and len(sp["stiffnesses_nm_per_rad"]) == 4
    assert len(sp["curve"]["elongation_rad"]) == 5
    assert s.data["motor"]["name"] == "tmotor_u8_kv100_table_i"
    assert "Table I" in s.data["motor"]["sources"]["torque_constant_nm_per_a"]
    assert s.data["thermal"]["thermal_source"].startswith("motor record")
    assert "Datasheet sources" in s.to_markdown()


def test_selection_sheet():
    sel = design_actuator([gait("walk_Winter", "ankle")], ["tmotor_u8_kv100_table_i"], [50, 100],
                          coulomb_friction_nm=0.036, progress=False)
    s = spec_sheet(sel)
    assert s.data["kind"] == "selection" and s.data["selection"]["winner"] == sel.winner
    assert s.data["selection"]["candidates"] == 2
    assert s.data["motor"]["name"] == sel.winner
    assert s.data["energy"]["eq9_convex_j"] == pytest.approx(float(sel.best["energy_convex_j"].iloc[0]))
    assert "## Selection" in s.to_markdown()
    with pytest.raises(ValueError, match="no feasible design"):
        spec_sheet(sel, motor="no_such_motor")


def test_bad_arguments(design):
    with pytest.raises(TypeError, match="obj must be a SpringDesign or a Selection"):
        spec_sheet(42)
    with pytest.raises(ValueError, match="duration_s must be positive"):
        design.spec(duration_s=-1)
    with pytest.raises(ValueError, match="stem must be a file name"):
        design.spec().write("/tmp", stem="a/b")


def test_selection_spec_method():
    from seadesign.actuator import Selection

    assert hasattr(Selection, "spec")
    sel = design_actuator([gait("walk_Winter", "ankle")], ["tmotor_u8_kv100_table_i"], [50],
                          coulomb_friction_nm=0.036, progress=False)
    assert sel.spec().data["kind"] == "selection"


@pytest.mark.parametrize("model, voltage_on", [("convex", "eq. 5, Coulomb friction neglected"),
                                               ("true", "eq. 5, Coulomb friction kept")])
def test_the_sheet_says_what_each_limit_was_designed_on(model, voltage_on):
    d = design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), model=model, max_voltage_v=True,
                      max_elongation_rad=math.radians(15))
    lim = {r["limit"]: r for r in d.spec().to_dict()["limits"]}
    assert lim["max_voltage_v"]["constrained"] == voltage_on
    assert lim["max_elongation_rad"]["constrained"] == "spring elongation δs"
    # a quantity the design did not limit was constrained on nothing, whatever its rating
    assert lim["max_rms_current_a"]["bound_source"].startswith("rating")
    assert lim["max_rms_current_a"]["constrained"] == lim["max_torque_nm"]["constrained"] == "–"
