"""Regression tests for the second round of "no silent wrong answer": one test per example of the issue.

Each test checks the behaviour a user sees (the value, or the error and the name in it), never the source.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

import seadesign as sd
from seadesign import atlas, energy, model, motors, parallel, thermal
from seadesign.book import runner
from seadesign.motors import MissingThermalDataError, MotorCatalogueError, catalogue_dir, load_motor_file
from seadesign.thermal import ThermalRunawayError
from seadesign.trajectories import LoadTrajectory

ACT = sd.ActuatorParams.table_i()
THERM = sd.ThermalParams.table_i()
MAXON = "maxon_ec45flat_30w_36v"


def _traj(q, tau, n=64):
    t = np.arange(n) / n
    return LoadTrajectory.from_samples(t, q, tau)


# ------------------------------------------------------------------ sentinels (thermal, motors, atlas)
@pytest.mark.parametrize("current", [-1.0, float("nan"), float("inf")])
def test_bad_current_is_a_named_error_not_runaway(current):
    with pytest.raises(ValueError, match="current_rms_a") as exc:
        thermal.winding_temperature_constant_current(current, 3600.0, ACT, THERM)
    assert not isinstance(exc.value, ThermalRunawayError)


@pytest.mark.parametrize("duration", [0.0, -5.0, float("nan")])
def test_bad_duration_is_a_named_error_not_runaway(duration):
    with pytest.raises(ValueError, match="duration_s") as exc:
        thermal.winding_temperature_constant_current(1.0, duration, ACT, THERM)
    assert not isinstance(exc.value, ThermalRunawayError)


def test_runaway_is_its_own_error():
    i = 1.01 * thermal.runaway_current_a(ACT, THERM)
    with pytest.raises(ThermalRunawayError, match="runaway"):
        thermal.winding_temperature_constant_current(i, 1e6, ACT, THERM)
    with pytest.raises(ThermalRunawayError):
        thermal.steady_state_temperature(i, ACT, THERM)


def test_atlas_hour_temperature_inf_means_runaway_only():
    sin2 = LoadTrajectory.sinusoid(2.0)
    # sheds nothing and heats in milliseconds: the winding runs away within the hour
    hot = THERM.replace(r_wh_k_per_w=1e4, r_ha_k_per_w=1e4, c_wa_j_per_k=1e-3, c_ha_j_per_k=1e-3)
    assert atlas.hour_temperature_c(sin2, ACT, 0.0, hot) == math.inf
    for bad in (0.0, -5.0, float("nan")):
        with pytest.raises(ValueError, match="duration_s"):
            atlas.hour_temperature_c(sin2, ACT, 0.0, THERM, duration_s=bad)
    with pytest.raises(TypeError, match="thermal"):
        atlas.hour_temperature_c(sin2, ACT, 0.0, None)


@pytest.mark.parametrize("ambient", [float("nan"), -300.0, "25"])
def test_thermal_from_motor_bad_ambient_is_not_missing_data(ambient):
    m = motors.motor(MAXON)
    with pytest.raises((TypeError, ValueError), match="ambient_temperature_c") as exc:
        motors.thermal_from_motor(m, ambient_temperature_c=ambient)
    assert not isinstance(exc.value, MissingThermalDataError)


def test_thermal_from_motor_missing_data_is_its_own_error():
    m = motors.motor(MAXON)
    bare = type(m)(**{**{f: getattr(m, f) for f in m.__dataclass_fields__},
                      "thermal_resistance_winding_housing_k_per_w": None})
    with pytest.raises(MissingThermalDataError, match="thermal_resistance_winding_housing_k_per_w"):
        motors.thermal_from_motor(bare)


@pytest.mark.parametrize("kw, name", [({"rms_current_a": -1.0}, "rms_current_a"),
                                      ({"rms_current_a": float("nan")}, "rms_current_a"),
                                      ({"rms_current_a": float("inf")}, "rms_current_a"),
                                      ({"duration_s": 0.0}, "duration_s"), ({"duration_s": -5.0}, "duration_s"),
                                      ({"duration_s": float("nan")}, "duration_s"),
                                      ({"ambient_temperature_c": float("nan")}, "ambient_temperature_c"),
                                      ({"ambient_temperature_c": -300.0}, "ambient_temperature_c")])
def test_actuator_hour_winding_temperature_refuses_bad_input(kw, name):
    """inf means runaway and NaN means no thermal data, nothing else (uses the two error classes of this change)."""
    from seadesign.actuator import hour_winding_temperature_c

    m = motors.motor(MAXON)
    act = motors.actuator_from_motor(m, 50.0, coulomb_friction_nm=0.0, max_velocity_rad_per_s="no_load")
    args = {"rms_current_a": 1.0, "duration_s": 3600.0, **kw}
    with pytest.raises(ValueError, match=name):
        hour_winding_temperature_c(m, act, args.pop("rms_current_a"), **args)
    assert math.isfinite(hour_winding_temperature_c(m, act, 1.0))


def test_pareto_mask_refuses_none():
    from seadesign.actuator import pareto_mask

    with pytest.raises(TypeError, match="cost_a"):
        pareto_mask(None, [1.0])


# ------------------------------------------------------------------ parallel spring: the analytic optimum
def test_parallel_optimum_of_a_sinusoid_is_analytic():
    sin2 = LoadTrajectory.sinusoid(2.0)
    w = 2 * np.pi * 2.0
    k_inertia = ACT.inertia_kg_m2 * ACT.gear_ratio**2 * w**2
    want = np.max(np.abs(sin2.torque_nm)) / np.max(np.abs(sin2.position_rad)) + k_inertia
    assert want == pytest.approx(172.374, abs=1e-3)
    k = parallel.optimal_parallel_stiffness(sin2, ACT, 0.0)
    # Brent to ~1e-13 relative on a kink (the motor at rest): 1e-6 relative is 1000x above what it reaches,
    # and 3 orders below the old answer's error (125 vs 172, 27 %)
    assert k == pytest.approx(want, rel=1e-6)
    f = lambda x: energy.energy_convex(parallel.series_path_trajectory(sin2, x), ACT, 0.0)  # noqa: E731
    assert f(k) <= f(want) + 1e-12
    assert f(k) == pytest.approx(0.92621, abs=1e-5)


def test_parallel_optimum_with_zero_load_torque_cancels_the_inertia():
    s = LoadTrajectory.sinusoid(2.0)
    z = LoadTrajectory(s.time_s, s.position_rad, s.velocity_rad_per_s, s.acceleration_rad_per_s2,
                       0 * s.torque_nm, 0 * s.torque_nm, 0 * s.torque_nm, periodic=True)
    want = ACT.inertia_kg_m2 * ACT.gear_ratio**2 * (2 * np.pi * 2.0) ** 2
    assert want == pytest.approx(47.374, abs=1e-3)
    assert parallel.optimal_parallel_stiffness(z, ACT, 0.0) == pytest.approx(want, rel=1e-6)


def test_parallel_optimum_agrees_with_a_grid():
    tr = _traj(0.3 * np.sin(2 * np.pi * np.arange(64) / 64), 8 * np.sin(2 * np.pi * np.arange(64) / 64 + 0.4))
    k = parallel.optimal_parallel_stiffness(tr, ACT, 0.004)
    grid = np.linspace(0.0, 200.0, 4001)
    e = [energy.energy_convex(parallel.series_path_trajectory(tr, x), ACT, 0.004) for x in grid]
    f = energy.energy_convex(parallel.series_path_trajectory(tr, k), ACT, 0.004)
    assert f <= min(e) + 1e-12  # convex: the exact minimiser is at least as good as every grid point
    assert abs(k - grid[int(np.argmin(e))]) <= grid[1] - grid[0]


@pytest.mark.parametrize("bounds", [None, 3.0, (0.0,), ("0", None), (5.0, 1.0)])
def test_parallel_bounds_are_named(bounds):
    with pytest.raises((TypeError, ValueError), match="bounds_nm_per_rad"):
        parallel.optimal_parallel_stiffness(LoadTrajectory.sinusoid(2.0), ACT, 0.0, bounds_nm_per_rad=bounds)


# ------------------------------------------------------------------ atlas: zero torque and constant torque
def test_atlas_zero_torque_saves_nothing():
    z = _traj(np.zeros(64), np.zeros(64))
    still = ACT.replace(coulomb_nm=0.0)  # no Coulomb heat either: every energy is exactly 0 J
    row = atlas.design_cell(z, still, atlas.paper_limits(), THERM)
    assert row["rigid_j"] == 0.0 and row["saving_pct"] == 0.0
    assert atlas.design_cell(z, ACT, atlas.paper_limits(), THERM)["saving_pct"] == 0.0
    moving = _traj(0.04 * np.sin(2 * np.pi * np.arange(64) / 64), np.zeros(64))
    for tr, act in ((z, still), (z, ACT), (moving, ACT)):
        g = atlas.nonlinear_gain(tr, act, atlas.paper_limits())
        assert g["saving_j"] == 0.0 and g["saving_pct"] == 0.0


def test_derivative_comparison_constant_torque_is_zero_percent():
    c = _traj(np.full(64, 0.3), np.full(64, 2.0))
    row = atlas.derivative_comparison({("c", "knee"): c}, {("c", "knee"): c}, ACT).iloc[0]
    assert row.difference_pct == 0.0 and row.torque_rate_rms_diff_pct == 0.0


@pytest.mark.parametrize("fn, args", [
    (atlas.design_cell, (LoadTrajectory.sinusoid(2.0), ACT, None, THERM)),
    (atlas.nonlinear_gain, (LoadTrajectory.sinusoid(2.0), ACT, None)),
    (atlas.best_gear_ratio, (LoadTrajectory.sinusoid(2.0), ACT, [30.0, 50.0], None)),
    (atlas.activity_mix, ({"a": LoadTrajectory.sinusoid(2.0)}, {"a": 1.0}, ACT, None)),
])
def test_limits_none_is_named(fn, args):
    with pytest.raises(TypeError, match="limits"):
        fn(*args)


# ------------------------------------------------------------------ the motor loader: checked, not coerced
def _motor_file(tmp_path, edit):
    raw = yaml.safe_load((catalogue_dir() / f"{MAXON}.yaml").read_text(encoding="utf-8"))
    edit(raw)
    p = tmp_path / "edited.yaml"
    p.write_text(yaml.safe_dump(raw, allow_unicode=True, sort_keys=False), encoding="utf-8")
    return p


@pytest.mark.parametrize("key", ["name", "manufacturer", "model", "part_number"])
@pytest.mark.parametrize("value", [None, ["a", "b"], 3, ""])
def test_motor_text_fields_are_checked_not_coerced(tmp_path, key, value):
    if key == "part_number" and value is None:  # a record may leave its part number out: null is accepted as absent
        p = _motor_file(tmp_path, lambda raw: raw.__setitem__(key, value))
        assert load_motor_file(p).part_number in (None, "")
        return
    p = _motor_file(tmp_path, lambda raw: raw.__setitem__(key, value))
    with pytest.raises(MotorCatalogueError, match=rf"edited\.yaml, line \d+: motor .*field '{key}'"):
        load_motor_file(p)


def test_motor_huge_value_names_the_file(tmp_path):
    def edit(raw):
        raw["values"]["nominal_voltage_v"] = {"value": 1e200, "published": "1e200 V", "source": "maxon_2012"}
    with pytest.raises(MotorCatalogueError, match=r"edited\.yaml, line \d+: .*'nominal_voltage_v'.*1e\+200"):
        load_motor_file(_motor_file(tmp_path, edit))


@pytest.mark.parametrize("published_rpm_per_v, refused", [(121.8, True), (149.0, True), (135.0, False)])
def test_kt_kv_product_is_checked_both_ways(tmp_path, published_rpm_per_v, refused):
    # k_t = 0.0706 N·m/A; 121.8 rpm/V gives k_t k_v = 0.90 (below 1 by 10 %), 149 rpm/V gives 1.10
    def edit(raw):
        raw["values"]["speed_constant_rad_per_s_per_v"] = {
            "value": published_rpm_per_v * 2 * math.pi / 60, "published": f"{published_rpm_per_v} rpm/V",
            "source": "maxon_2012"}
        raw["values"].pop("no_load_speed_rad_per_s")
        raw["not_published"]["no_load_speed_rad_per_s"] = "removed for this test"
    p = _motor_file(tmp_path, edit)
    if refused:
        with pytest.raises(MotorCatalogueError, match="speed_constant_rad_per_s_per_v"):
            load_motor_file(p)
    else:
        assert load_motor_file(p).speed_constant_rad_per_s_per_v == pytest.approx(135.0 * 2 * math.pi / 60)


# ------------------------------------------------------------------ lengths, signs and ordering
def test_velocity_sign_checks_the_length():
    sin2 = LoadTrajectory.sinusoid(2.0)
    with pytest.raises(ValueError, match="dq"):
        model.velocity_sign(np.zeros(10), sin2, ACT)
    with pytest.raises(ValueError, match="dq"):
        model.velocity_sign(1.0, sin2, ACT)
    dq = model.motor_velocity_rad_per_s(sin2, ACT, 0.004)
    np.testing.assert_array_equal(model.velocity_sign(dq, sin2, ACT)[np.abs(dq) > 1e-3],
                                  np.sign(dq)[np.abs(dq) > 1e-3])


def test_eq9_per_sample_refuses_a_negative_compliance():
    c = energy.energy_coefficients(LoadTrajectory.sinusoid(2.0), ACT)
    with pytest.raises(ValueError, match="alpha"):
        energy.eq9_per_sample(c, -0.01)
    with pytest.raises(ValueError, match="alpha"):
        energy.eq9_per_sample(c, np.array([0.01, -1e-9])[None, :])


def test_electrical_energy_refuses_unsorted_times():
    t = np.arange(10) * 0.1
    with pytest.raises(ValueError, match="time_s"):
        energy.electrical_energy_per_cycle(t[::-1], np.ones(10), np.ones(10), 2.0)
    with pytest.raises(ValueError, match="time_s"):
        energy.electrical_energy_per_cycle(np.r_[t[:5], t[5:] + 0.05], np.ones(10), np.ones(10), 2.0)
    # 1 A at 1 V for two whole cycles of 0.5 s: 0.5 J each
    np.testing.assert_allclose(energy.electrical_energy_per_cycle(t, np.ones(10), np.ones(10), 2.0), [0.5, 0.5])


def test_trajectory_uniformity_is_relative():
    n = 20
    t = np.cumsum(np.where(np.arange(n) % 2, 1e-14, 3e-13))  # steps vary by ~190 % of their mean
    z = np.zeros(n)
    with pytest.raises(ValueError, match="uniformly sampled"):
        LoadTrajectory(t, z, z, z, z, z, z)
    LoadTrajectory(np.arange(n) * 1e-14, z, z, z, z, z, z)  # uniform tiny steps are fine


@pytest.mark.parametrize("value", [[[1.0, 2.0], [3.0]], [1.0, [2.0, 3.0]]])
def test_ragged_arrays_are_named(value):
    from seadesign._checks import as_array

    with pytest.raises(ValueError, match="torque_nm must be a rectangular array"):
        as_array("torque_nm", value)
    with pytest.raises((TypeError, ValueError), match="current_a"):
        thermal.winding_temperature([0.0, 1.0], value, ACT, THERM)


# ------------------------------------------------------------------ the runner's range checks
@pytest.mark.parametrize("key, value", [("n_compliances", 10**12), ("segments", 10**8), ("segments", float("nan")),
                                        ("sweep_points", float("inf")), ("monte_carlo_draws", 10**12),
                                        ("gear_efficiency", 1.2), ("gear_efficiency", float("nan")),
                                        ("gear_ratio", 1e300)])
def test_runner_range_checks(key, value):
    with pytest.raises(ValueError, match=rf"parameter {key}"):
        runner.validate_parameters(False, **{key: value})


@pytest.mark.parametrize("key, value", [("n_compliances", 100_000), ("segments", 1000), ("gear_efficiency", 1.0),
                                        ("gear_efficiency", 0.5)])
def test_runner_accepts_the_largest_valid_values(key, value):
    assert getattr(runner.validate_parameters(False, **{key: value}), key) == value
