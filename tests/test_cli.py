"""The command line: python -m seadesign design|select PARAMS.yml --out DIR."""

import json
import subprocess
import sys

import pytest

from seadesign.cli import main, plan

DESIGN = """\
joint: ankle
body_mass_kg: 80
activities: [walk_Winter, stairAscent_Riener]
task_weights: [0.8, 0.2]
max_elongation_deg: 15
max_winding_temperature_c: 200
"""


def _run(*args):
    return subprocess.run([sys.executable, "-m", "seadesign", *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def test_design_writes_the_spec_sheet(tmp_path):
    params = tmp_path / "params.yml"
    params.write_text(DESIGN)
    out = tmp_path / "out"
    r = _run("design", params, "--out", out)
    assert r.returncode == 0, r.stderr
    files = {p.name for p in out.iterdir()}
    assert files == {"spec.json", "spec.csv", "spec.md", "spec.png"}
    sheet = json.loads((out / "spec.json").read_text())
    from seadesign.data import gait
    from seadesign.design import Task, design_spring
    import seadesign as sd
    import math

    d = design_spring([Task(gait("walk_Winter", "ankle", 80), 0.8), Task(gait("stairAscent_Riener", "ankle", 80), 0.2)],
                      sd.ActuatorParams.table_i(), max_elongation_rad=math.radians(15))
    assert sheet["spring"]["compliance_rad_per_nm"] == pytest.approx(d.compliance_rad_per_nm, rel=1e-9)
    assert sheet["energy"]["eq8_exact_j"] == pytest.approx(d.energy_exact_j, rel=1e-9)
    md = (out / "spec.md").read_text()
    assert f"{1 / d.compliance_rad_per_nm:.4g}" in md and f"{d.energy_exact_j:.4g}" in md
    assert f"{1 / d.compliance_rad_per_nm:.4g}" in r.stdout
    assert str(d.compliance_rad_per_nm)[:8] in (out / "spec.csv").read_text()
    assert (out / "spec.png").read_bytes()[:4] == b"\x89PNG"


def test_select_writes_the_spec_sheet_of_the_winner(tmp_path):
    params = tmp_path / "sel.yml"
    params.write_text("joint: ankle\nactivities: [walk_Winter]\nmotors: [tmotor_u8_kv100_table_i]\n"
                      "gear_ratio_min: 40\ngear_ratio_max: 80\ngear_ratio_points: 3\n")
    out = tmp_path / "sel"
    assert main(["select", str(params), "--out", str(out)]) == 0
    sheet = json.loads((out / "spec.json").read_text())
    assert sheet["kind"] == "selection" and sheet["motor"]["name"] == "tmotor_u8_kv100_table_i"
    assert (out / "candidates.csv").read_text().count("\n") == 4
    assert (out / "spec.png").is_file()


@pytest.mark.parametrize("text, message", [
    ("body_mass_kg: -3\n", "parameter body_mass_kg must be positive"),
    ("activities: [walk_Nobody]\n", "unknown activity name"),
    ("segmnts: 4\n", "not read by"),
    ("max_elongation_deg: 0.01\nmax_motor_velocity_rpm: 10\n", "cannot be met"),
    ("gait_csv: missing.csv\n", "does not exist"),
])
def test_bad_parameters_write_nothing(tmp_path, capsys, text, message):
    params = tmp_path / "p.yml"
    params.write_text(text)
    out = tmp_path / "out"
    assert main(["design", str(params), "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_a_bad_gait_csv_is_refused_before_writing(tmp_path, capsys):
    bad = tmp_path / "mine.csv"
    bad.write_text("knee_time,knee_position\n0,1\n")
    params = tmp_path / "p.yml"
    params.write_text(f"gait_csv: {bad}\n")
    out = tmp_path / "out"
    assert main(["design", str(params), "--out", str(out)]) == 2
    assert "parameter gait_csv" in capsys.readouterr().err and not out.exists()


def test_refuses_non_empty_output_and_data_folder(tmp_path, capsys):
    params = tmp_path / "p.yml"
    params.write_text("max_elongation_deg: 15\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("x")
    assert main(["design", str(params), "--out", str(out)]) == 2
    assert "not empty" in capsys.readouterr().err
    from seadesign.book.runner import PROJECT_ROOT

    assert main(["design", str(params), "--out", str(PROJECT_ROOT / "data" / "x")]) == 2
    assert "inside data/" in capsys.readouterr().err


def test_unit_mistakes_are_warned(tmp_path, capsys):
    params = tmp_path / "p.yml"
    params.write_text("max_motor_velocity_rpm: 23443\nmax_elongation_deg: 15\nactivities: [run_Novacheck]\n")
    assert main(["design", str(params), "--out", str(tmp_path / "o")]) == 0
    sheet = json.loads((tmp_path / "o" / "spec.json").read_text())
    assert any("rpm?" in n for n in sheet["notes"])


def test_plan_refuses_two_motors_for_design():
    with pytest.raises(ValueError, match="'design' takes one motor"):
        plan("design", {"motors": ["tmotor_u8_kv100_table_i", "maxon_ec45flat_70w_36v"], "gear_ratio": 50})
