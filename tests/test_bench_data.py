"""The simulated bench and its committed data set."""

import json
import warnings
import math

import numpy as np
import pandas as pd
import pytest

import seadesign as sd
from seadesign import data, testbed
from seadesign.design import design_spring
from seadesign.energy import electrical_energy_per_cycle
from seadesign.friction import identify_friction


@pytest.fixture(scope="module")
def bench():
    return data.load_bench()


@pytest.fixture(scope="module")
def manifest():
    return data.load_manifest()


def test_manifest_hashes_match(manifest):
    folder = data.bench_dir()
    assert manifest["synthetic"] is True
    for entry in manifest["files"]:
        assert testbed._sha256(folder / entry["file"]) == entry["sha256"], entry["file"]
    assert len(manifest["files"]) == 3 * 4 * manifest["config"]["trials"]


@pytest.mark.slow
def test_regenerating_one_trial_reproduces_the_file(tmp_path, manifest):
    config = testbed.BenchConfig.from_dict(manifest["config"])
    testbed.generate_dataset(tmp_path, config, only=[(4.0, 6, 2)], show_progress=False)
    name = testbed.trial_filename(4.0, 6, 2)
    new = pd.read_csv(tmp_path / name)
    old = pd.read_csv(data.bench_dir() / name)
    pd.testing.assert_frame_equal(new, old, rtol=1e-9, atol=1e-12)
    with pytest.raises(FileExistsError, match="refusing to overwrite"):
        testbed.generate_dataset(tmp_path, config, only=[(4.0, 6, 2)], show_progress=False)


def test_schema_errors_name_the_problem(tmp_path):
    src = data.bench_dir() / testbed.trial_filename(2.0, 4, 1)
    df = pd.read_csv(src)
    df.drop(columns=["sensor_torque_nm"]).to_csv(tmp_path / "a.csv", index=False)
    with pytest.raises(data.SchemaError, match="missing column.*sensor_torque_nm"):
        data.read_log(tmp_path / "a.csv")
    bad = df.copy()
    bad.loc[5, "motor_current_a"] = np.nan
    bad.to_csv(tmp_path / "b.csv", index=False)
    with pytest.raises(data.SchemaError, match="motor_current_a.*non-finite.*row 5"):
        data.read_log(tmp_path / "b.csv")
    df.rename(columns={"motor_current_a": "current"}).to_csv(tmp_path / "c.csv", index=False)
    with pytest.raises(data.SchemaError, match="missing column"):
        data.read_log(tmp_path / "c.csv")


def test_real_log_without_truth_columns_loads(tmp_path):
    df = pd.read_csv(data.bench_dir() / testbed.trial_filename(1.0, 5, 1))
    df.drop(columns=list(data.OPTIONAL_COLUMNS)).to_csv(tmp_path / "mine.csv", index=False)
    out = data.load_bench(tmp_path, compliances={5: 0.0061})
    assert "spring_torque_nm" in out and "true_supply_voltage_v" not in out


def test_trajectories_satisfy_paper_constraints(bench):
    act = sd.ActuatorParams.table_i()
    assert np.max(np.abs(bench["elongation_rad"])) <= math.radians(15)
    assert np.max(np.abs(bench["motor_velocity_rad_per_s"])) <= act.max_velocity_rad_per_s
    assert np.max(np.abs(bench["true_supply_voltage_v"])) < act.voltage_v


def test_identified_friction_agrees_with_simulated(bench, manifest):
    truth = manifest["config"]["truth"]
    g = bench[bench.stack_springs == 6]
    fit = identify_friction(g.sensor_torque_nm, g.spring_torque_nm, g.motor_velocity_rad_per_s, 50.0,
                            velocity_deadband_rad_per_s=0.5)
    # Tolerance: the spring torque uses the nominal stack compliance, which the manifest shows is
    # off by < 1 %, and the transmission inertia (not in eq. 13) adds a small bias: 5 % is ample.
    assert fit.coulomb_nm == pytest.approx(truth["coulomb_kinetic_nm"], rel=0.05)
    assert fit.viscous_nm_s_per_rad == pytest.approx(truth["transmission_viscous_nm_s_per_rad"], rel=0.05)


def test_energy_finite_and_close_to_convex_near_optimum(bench, manifest):
    act = sd.ActuatorParams.table_i()
    comp = manifest["stack_compliances_rad_per_nm"]
    for (f, n, trial), g in bench.groupby(["frequency_hz", "stack_springs", "trial"]):
        e = electrical_energy_per_cycle(g.time_s, g.motor_current_a, g.supply_voltage_v, f)
        assert np.all(np.isfinite(e)) and e.size == 10
    # away from the standstill kink (6 springs) the predictions match the measured energy of the trial.
    # Measured here: eq. 8 is 1.1 % and eq. 9 0.35 % from it. Tolerances: eq. 8 differs from the log by the
    # bench's sensor noise and its friction model (the synthetic bench draws them); eq. 9 in addition drops the
    # Coulomb cross terms (0.7 % of eq. 8 on this trial). 2 % and 3 % keep a margin over those and refuse a 5 % error.
    g = bench[(bench.stack_springs == 6) & (bench.frequency_hz == 2.0) & (bench.trial == 1)]
    e = electrical_energy_per_cycle(g.time_s, g.motor_current_a, g.supply_voltage_v, 2.0).sum()
    tr = data.trial_trajectory(g)
    assert sd.energy_exact(tr, act, comp["6"]["nominal_rad_per_nm"]) == pytest.approx(e, rel=0.02)
    assert sd.energy_convex(tr, act, comp["6"]["nominal_rad_per_nm"]) == pytest.approx(e, rel=0.03)
    # measured optimum lands between the stacks that bracket it
    opt = design_spring(data.trial_trajectory(g), act).compliance_rad_per_nm
    assert comp["4"]["nominal_rad_per_nm"] - 5e-4 < opt < comp["3"]["nominal_rad_per_nm"]


def test_gait_files_load(gait_dir):
    assert data.gait_dir() == gait_dir and gait_dir.is_dir()
    assert data.gait_names() == ["walk_Winter", "run_Novacheck", "stairAscent_Riener", "stairDescent_Riener",
                                 "sitToStand_Roebroeck"]
    for name in data.gait_names():
        raw = pd.read_csv(gait_dir / f"{name}.csv")
        for joint in ("knee", "ankle"):
            tr = data.gait(name, joint, body_mass_kg=75, derivatives="published")  # the file's own columns
            assert tr.n_samples == 300 and np.all(np.isfinite(tr.torque_rate_nm_per_s))
            np.testing.assert_allclose(tr.torque_nm, 75 * raw[f"{joint}_torque"])
            np.testing.assert_allclose(tr.torque_rate_nm_per_s, 75 * raw[f"{joint}_torqueFirstDerivative"])
            np.testing.assert_allclose(tr.velocity_rad_per_s, raw[f"{joint}_velocity"])
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", sd.OpenCycleWarning)  # most published cycles do not close exactly
                sp = data.gait(name, joint, body_mass_kg=75, derivatives="spectral")
            assert sp.n_samples == 300 and np.all(np.isfinite(sp.torque_rate_nm_per_s))
    same = data.gait_trajectory(gait_dir / "walk_Winter.csv", "ankle", 70)  # a file's own columns by default
    np.testing.assert_array_equal(same.torque_nm, data.gait("walk_Winter", "ankle", derivatives="published").torque_nm)
    with pytest.warns(sd.OpenCycleWarning, match="position_rad misses its start"):
        data.gait("walk_Winter", "knee", derivatives="spectral")  # 0.069 rad at start, 0.039 rad at end
    with pytest.raises(ValueError, match="joint"):
        data.gait("walk_Winter", "hip")
    with pytest.raises(ValueError, match="derivatives must be .*'published' or 'spectral', got 'file'"):
        data.gait("walk_Winter", derivatives="file")
    with pytest.raises(ValueError, match="body_mass_kg must be positive"):
        data.gait("walk_Winter", body_mass_kg=-70)
    with pytest.raises(ValueError, match="not periodic"):
        data.gait("walk_Winter", derivatives="spectral", allow_open=False)
    with pytest.raises(ValueError, match=r"unknown gait trajectory 'walk'; available: \['walk_Winter'"):
        data.gait("walk")


def test_gait_manifest_matches_files(gait_dir):
    import hashlib

    man = data.load_gait_manifest()
    refs = (gait_dir / "References.txt").read_text(encoding="utf-8")
    readme = (gait_dir / "README.md").read_text(encoding="utf-8")
    source = (gait_dir / "SOURCE.md").read_text(encoding="utf-8")
    assert man["source"]["commit"] in source
    for name, e in man["files"].items():
        p = gait_dir / e["file"]
        assert e["file"] == f"{name}.csv"
        assert hashlib.sha256(p.read_bytes()).hexdigest() == e["sha256"]
        assert f"{e['sha256']}  {e['file']}" in source  # the checksums SOURCE.md recorded at the copy
        assert len(pd.read_csv(p)) == e["rows"]
        assert e["doi"] in readme and e["citation"].split(",")[0] in refs


def test_modified_gait_file_is_refused(tmp_path, monkeypatch):
    import shutil

    folder = tmp_path / "gait"
    shutil.copytree(data.gait_dir(), folder)
    with open(folder / "run_Novacheck.csv", "a") as fh:
        fh.write("\n")
    from seadesign import gait_data  # where data.gait looks its folder and manifest up

    monkeypatch.setattr(gait_data, "gait_dir", lambda: folder)
    monkeypatch.setattr(gait_data, "load_gait_manifest", lambda folder_=None: json.loads((folder / "manifest.json").read_text()))
    data.gait("walk_Winter")  # untouched file loads
    with pytest.raises(data.GaitDataError, match="run_Novacheck.csv was modified"):
        data.gait("run_Novacheck")
    (folder / "walk_Winter.csv").unlink()
    with pytest.raises(data.GaitDataError, match="missing"):
        data.gait("walk_Winter")


def test_gait_csv_wrong_column(tmp_path, gait_dir):
    df = pd.read_csv(gait_dir / "walk_Winter.csv").rename(columns={"knee_torque": "knee_moment"})
    df.to_csv(tmp_path / "x.csv", index=False)
    with pytest.raises(data.SchemaError, match="knee_torque"):
        data.gait_trajectory(tmp_path / "x.csv")


def test_gait_csv_parse_errors_name_file_and_line(tmp_path, gait_dir):
    lines = (gait_dir / "walk_Winter.csv").read_text().splitlines()
    bad = tmp_path / "ragged.csv"
    bad.write_text("\n".join(lines[:5] + [lines[5] + ",1,2"] + lines[6:]) + "\n")
    with pytest.raises(data.SchemaError, match=r"ragged.csv: not a readable CSV .*line 6"):
        data.gait_trajectory(bad)
    text = tmp_path / "text.csv"
    cells = lines[9].split(",")
    cells[11] = "n/a"  # knee_torque
    text.write_text("\n".join(lines[:9] + [",".join(cells)] + lines[10:]) + "\n")
    with pytest.raises(data.SchemaError, match=r"text.csv: column 'knee_torque' .* at line 10"):
        data.gait_trajectory(text)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        data.gait_trajectory(tmp_path / "none.csv")


def test_bench_config_validation():
    with pytest.raises(ValueError, match="stacks"):
        testbed.BenchConfig(stacks=(3, 9))
    with pytest.raises(ValueError, match="frequencies_hz"):
        testbed.BenchConfig(frequencies_hz=(7.0,))
