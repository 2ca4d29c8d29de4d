"""The gait-table importer: own columns and units, duplicated end point, several cycles, file checks."""

import warnings

import numpy as np
import pandas as pd
import pytest

import seadesign as sd
from seadesign.data import SchemaError, gait, gait_dir, gait_names
from seadesign.design import design_spring
from seadesign.importer import SignConventionWarning, import_gait
from seadesign.plausibility import PlausibilityWarning

MASS = 70.0
LIMITS = {"max_elongation_rad": 0.3}


def _packaged(name, joint):
    df = pd.read_csv(gait_dir() / f"{name}.csv")
    t = df[f"{joint}_time"].to_numpy()
    n = t.size
    period = n * (t[-1] - t[0]) / (n - 1)
    return df, t, period


def _percent_table(name, joint, points=None):
    """The packaged file as a %-of-cycle, degrees, absolute-N·m table with a duplicated end point."""
    df, t, period = _packaged(name, joint)
    q, tau = df[f"{joint}_position"].to_numpy(), MASS * df[f"{joint}_torque"].to_numpy()
    phase = 100 * (t - t[0]) / period
    if points is not None:  # resampled (periodic linear interpolation), as a 101-point table is made
        phase_new = np.linspace(0, 100, points)[:-1]
        q = np.interp(phase_new, phase, q, period=100)
        tau = np.interp(phase_new, phase, tau, period=100)
        phase = phase_new
    tab = pd.DataFrame({"Gait cycle (%)": phase, f"{joint.title()} angle (deg)": np.degrees(q),
                        f"{joint.title()} moment (Nm)": tau})
    return pd.concat([tab, tab.iloc[[0]].assign(**{"Gait cycle (%)": 100.0})], ignore_index=True), period


def _import(source, joint, period, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        return import_gait(source, joint, time_unit="%", stride_time_s=period, position_unit="deg",
                           torque_unit="N*m", **kw)


@pytest.mark.parametrize("joint", ["knee", "ankle"])
def test_round_trip_at_own_samples(tmp_path, actuator, joint):
    tab, period = _percent_table("walk_Winter", joint)
    path = tmp_path / "table.csv"
    tab.to_csv(path, sep=";", decimal=",", index=False)  # a semicolon, decimal-comma export
    imp = _import(path, joint, period, body_mass_kg=MASS)
    assert imp.dropped_end_point and imp.n_cycles == 1 and imp.trajectory.n_samples == 300
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        ref = gait("walk_Winter", joint, MASS, derivatives="spectral")
    d0, d1 = design_spring(ref, actuator, **LIMITS), design_spring(imp.trajectory, actuator, **LIMITS)
    assert d1.compliance_rad_per_nm == pytest.approx(d0.compliance_rad_per_nm, rel=1e-6)
    assert d1.energy_convex_j == pytest.approx(d0.energy_convex_j, rel=1e-6)
    assert d1.energy_exact_j == pytest.approx(d0.energy_exact_j, rel=1e-6)


@pytest.mark.parametrize("joint", ["knee", "ankle"])
def test_round_trip_resampled_to_101_points(actuator, joint):
    """101 points of the cycle (a 10-harmonic Fourier fit on both sides, as the authors' toolbox): within 1 %."""
    tab, period = _percent_table("walk_Winter", joint, points=101)
    assert len(tab) == 101
    imp = _import(tab, joint, period, max_harmonic=10)
    assert imp.trajectory.n_samples == 100
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        ref = gait("walk_Winter", joint, MASS, derivatives="spectral", max_harmonic=10)
    d0, d1 = design_spring(ref, actuator, **LIMITS), design_spring(imp.trajectory, actuator, **LIMITS)
    assert d1.compliance_rad_per_nm == pytest.approx(d0.compliance_rad_per_nm, rel=0.01)
    assert d1.energy_convex_j == pytest.approx(d0.energy_convex_j, rel=0.01)


def test_per_kg_torque_needs_body_mass(tmp_path):
    tab, period = _percent_table("walk_Winter", "knee")
    with pytest.raises(TypeError, match="body_mass_kg is required"):
        import_gait(tab, "knee", time_unit="%", stride_time_s=period, position_unit="deg", torque_unit="N*m/kg")


def test_percent_time_needs_stride_time():
    tab, _ = _percent_table("walk_Winter", "knee")
    with pytest.raises(TypeError, match="stride_time_s or cadence_steps_per_min"):
        import_gait(tab, "knee", time_unit="%", position_unit="deg", torque_unit="N*m")


def test_cadence_gives_the_stride_time():
    tab, period = _percent_table("walk_Winter", "knee")
    imp = _import(tab, "knee", period)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        by_cadence = import_gait(tab, "knee", time_unit="%", cadence_steps_per_min=120 / period, position_unit="deg",
                                 torque_unit="N*m")
    assert by_cadence.trajectory.duration_s == pytest.approx(imp.trajectory.duration_s, rel=1e-12)


def test_missing_column_lists_the_columns_found(tmp_path):
    path = tmp_path / "t.csv"
    pd.DataFrame({"a": np.arange(20.0), "b": np.arange(20.0)}).to_csv(path, index=False)
    with pytest.raises(SchemaError, match=r"no position column found; the table's columns are \['a', 'b'\]"):
        import_gait(path, stride_time_s=1.0, torque_unit="N*m")
    with pytest.raises(SchemaError, match=r"columns \{'torque': 'moment'\} not in the table; its columns are"):
        import_gait(path, columns={"position": "a", "torque": "moment"}, stride_time_s=1.0, torque_unit="N*m")


def test_nan_is_refused_with_the_line(tmp_path):
    tab, period = _percent_table("walk_Winter", "knee")
    tab.iloc[5, 1] = np.nan
    with pytest.raises(SchemaError, match=r"first at data row 5 \(line 7\)"):
        _import(tab, "knee", period)


def _two_cycles(tab, period):
    second = tab.iloc[:-1].copy()
    second.iloc[:, 2] *= 1.1  # the second stride is a little stronger
    second["Gait cycle (%)"] += 100
    return pd.concat([tab.iloc[:-1], second, tab.iloc[[-1]].assign(**{"Gait cycle (%)": 200.0})], ignore_index=True)


def test_two_cycles_refused_with_their_count():
    tab, period = _percent_table("walk_Winter", "knee")
    with pytest.raises(SchemaError, match="holds 2 cycles"):
        _import(_two_cycles(tab, period), "knee", period)


def test_two_cycles_averaged_with_their_spread_and_as_tasks(actuator):
    tab, period = _percent_table("walk_Winter", "knee")
    imp = _import(_two_cycles(tab, period), "knee", period, cycles="average")
    assert imp.n_cycles == 2 and imp.trajectory.n_samples == 300
    one = _import(tab, "knee", period)
    np.testing.assert_allclose(imp.trajectory.torque_nm, 1.05 * one.trajectory.torque_nm, rtol=1e-12, atol=1e-12)
    assert imp.spread["torque_std_nm"].max() > 0 and imp.spread["position_std_rad"].max() == pytest.approx(0, abs=1e-12)
    tasks = imp.tasks()
    assert len(tasks) == 2 and sum(t.weight for t in tasks) == pytest.approx(1.0)
    design_spring(tasks, actuator, **LIMITS)


def test_restarting_time_is_several_cycles():
    tab, period = _percent_table("walk_Winter", "knee")
    both = pd.concat([tab, tab], ignore_index=True)  # 0..100 %, 0..100 %
    with pytest.raises(SchemaError, match="holds 2 cycles"):
        _import(both, "knee", period)
    assert _import(both, "knee", period, cycles="average").n_cycles == 2


def test_two_cycles_in_seconds_detected():
    df, t, period = _packaged("walk_Winter", "knee")
    q, tau = np.tile(df["knee_position"], 2), np.tile(df["knee_torque"], 2)
    tab = pd.DataFrame({"time": np.arange(q.size) * period / t.size, "knee_position": q, "knee_torque": tau})
    with pytest.raises(SchemaError, match="holds 2 cycles"):
        import_gait(tab, "knee", body_mass_kg=MASS)


def test_duplicated_end_point_in_seconds_dropped():
    df, t, period = _packaged("walk_Winter", "knee")
    tab = df[["knee_time", "knee_position", "knee_torque"]]
    tab = pd.concat([tab, tab.iloc[[0]].assign(knee_time=period)], ignore_index=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        imp = import_gait(tab, "knee", body_mass_kg=MASS)
    assert imp.dropped_end_point and imp.trajectory.n_samples == 300


def test_sign_convention_check():
    tab, period = _percent_table("walk_Winter", "knee")
    flipped = tab.copy()
    flipped.iloc[:, 1] *= -1
    flipped.iloc[:, 2] *= -1
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        imp = import_gait(flipped, "knee", time_unit="%", stride_time_s=period, position_unit="deg", torque_unit="N*m")
    signs = [str(w.message) for w in caught if issubclass(w.category, SignConventionWarning)]
    assert len(signs) == 2 and "flexion positive" in signs[0] and "torque is mostly negative" in signs[1]
    assert imp.findings[-2:] == tuple(signs)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SignConventionWarning)
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        _import(tab, "knee", period)  # the convention's own sign: no warning


def test_degrees_read_as_radians_warn():
    tab, period = _percent_table("walk_Winter", "knee")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        with pytest.warns(PlausibilityWarning, match="degrees?"):
            import_gait(tab, "knee", time_unit="%", stride_time_s=period, torque_unit="N*m")


def test_time_in_percent_read_as_seconds_warns():
    tab, period = _percent_table("walk_Winter", "knee")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        with pytest.warns(PlausibilityWarning, match="percent of the cycle"):
            import_gait(tab.iloc[:-1], "knee", position_unit="deg", torque_unit="N*m")


def test_absolute_torque_given_as_per_kg_warns():
    tab, period = _percent_table("walk_Winter", "knee")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        with pytest.warns(PlausibilityWarning, match="already in N·m"):
            import_gait(tab, "knee", time_unit="%", stride_time_s=period, position_unit="deg",
                        torque_unit="N*m/kg", body_mass_kg=MASS)


def test_velocity_column_checked_against_position():
    df, t, period = _packaged("walk_Winter", "knee")
    tab = pd.DataFrame({"time": t, "angle": np.degrees(df["knee_position"]), "vel": df["knee_velocity"],
                        "moment": df["knee_torque"]})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        with pytest.warns(PlausibilityWarning, match="velocity column is not the derivative"):
            import_gait(tab, "knee", columns={"time": "time", "position": "angle", "torque": "moment",
                                              "velocity": "vel"}, position_unit="deg", velocity_unit="deg/s",
                        body_mass_kg=MASS)


def test_unit_of_the_wrong_dimension_is_refused():
    tab, period = _percent_table("walk_Winter", "knee")
    with pytest.raises(ValueError, match="position_unit='N\\*m' is not a unit of rad"):
        import_gait(tab, "knee", time_unit="%", stride_time_s=period, position_unit="N*m", torque_unit="N*m")


def test_packaged_files_raise_no_plausibility_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", PlausibilityWarning)
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        for name in gait_names():
            for joint in ("knee", "ankle"):
                gait(name, joint, MASS)
                gait(name, joint, MASS, derivatives="spectral")


def test_packaged_layout_found_by_name():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.OpenCycleWarning)
        imp = import_gait(gait_dir() / "run_Novacheck.csv", "ankle", body_mass_kg=MASS)
        ref = gait("run_Novacheck", "ankle", MASS, derivatives="spectral")
    assert imp.columns == {"time": "ankle_time", "position": "ankle_position", "torque": "ankle_torque",
                           "velocity": "ankle_velocity"}
    assert imp.findings == () and not imp.dropped_end_point
    np.testing.assert_array_equal(imp.trajectory.torque_accel_nm_per_s2, ref.torque_accel_nm_per_s2)
