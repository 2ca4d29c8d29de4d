"""Every public constructor and function refuses malformed input with an error naming the argument."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import seadesign as sd
from seadesign import energy, friction, thermal
from seadesign.design import design_spring

A = sd.ActuatorParams.table_i()
TH = sd.ThermalParams.table_i()
TR = sd.LoadTrajectory.sinusoid(2.0)
T = np.arange(64) / 64.0
Q = 0.1 * np.sin(2 * np.pi * T)
TAU = 3.0 * np.sin(2 * np.pi * T + 0.2)

POSITIVE = [math.nan, math.inf, -math.inf, 0.0, -1.0, "3", None, [1.0]]
NONNEG = [math.nan, math.inf, -1e-3, "x", None]
FINITE = [math.nan, math.inf, "x", None]
INTEGER = [1.5, "2", None, True, 0]
ARRAY = ["empty", "nan", "inf", "text", "none", "2d", "short"]


def bad_array(kind, good):
    good = np.asarray(good, dtype=float)
    return {
        "empty": np.array([]),
        "nan": np.where(np.arange(good.size) == good.size // 2, np.nan, good),
        "inf": np.where(np.arange(good.size) == 1, np.inf, good),
        "text": "not an array",
        "none": None,
        "2d": np.vstack([good, good]),
        "short": good[: max(1, good.size // 2)],
    }[kind]


def act_kwargs():
    return A.to_dict()


def th_kwargs():
    return TH.to_dict()


# (name, callable(**kwargs), valid kwargs factory, {arg: kind})
CASES = [
    ("ActuatorParams", sd.ActuatorParams, act_kwargs,
     {**{k: "positive" for k in act_kwargs() if k not in ("coulomb_nm", "viscous_nm_s_per_rad", "gear_load_coulomb_fraction")},
      "gear_load_coulomb_fraction": "nonneg",
      "coulomb_nm": "nonneg", "viscous_nm_s_per_rad": "nonneg"}),
    ("ThermalParams", sd.ThermalParams, th_kwargs,
     {"r_wh_k_per_w": "positive", "r_ha_k_per_w": "positive", "c_wa_j_per_k": "positive", "c_ha_j_per_k": "positive",
      "copper_coefficient_per_k": "nonneg", "ambient_temperature_c": "finite"}),
    ("sinusoid", sd.LoadTrajectory.sinusoid, lambda: dict(frequency_hz=2.0),
     {"frequency_hz": "positive", "position_amplitude_rad": "finite", "torque_amplitude_nm": "finite",
      "sample_rate_hz": "positive", "cycles": "integer"}),
    ("from_samples", sd.LoadTrajectory.from_samples, lambda: dict(time_s=T, position_rad=Q, torque_nm=TAU),
     {"time_s": "array", "position_rad": "array", "torque_nm": "array", "closure_tolerance": "positive"}),
    ("LoadTrajectory", sd.LoadTrajectory, lambda: dict(
        time_s=TR.time_s, position_rad=TR.position_rad, velocity_rad_per_s=TR.velocity_rad_per_s,
        acceleration_rad_per_s2=TR.acceleration_rad_per_s2, torque_nm=TR.torque_nm,
        torque_rate_nm_per_s=TR.torque_rate_nm_per_s, torque_accel_nm_per_s2=TR.torque_accel_nm_per_s2),
     {k: "array" for k in ("time_s", "position_rad", "velocity_rad_per_s", "acceleration_rad_per_s2", "torque_nm",
                           "torque_rate_nm_per_s", "torque_accel_nm_per_s2")}),
    ("LinearSpring", sd.LinearSpring, lambda: dict(compliance_rad_per_nm=0.008), {"compliance_rad_per_nm": "nonneg"}),
    ("PiecewiseLinearSpring", sd.PiecewiseLinearSpring,
     lambda: dict(breakpoints_nm=np.array([-5.0, 0.0, 5.0]), compliances_rad_per_nm=np.array([0.01, 0.005])),
     {"breakpoints_nm": "array", "compliances_rad_per_nm": "array"}),
    ("viscous_from_no_load", sd.viscous_from_no_load,
     lambda: dict(torque_constant_nm_per_a=0.14, no_load_current_a=0.4, no_load_speed_rad_per_s=300.0),
     {"torque_constant_nm_per_a": "positive", "no_load_current_a": "positive", "no_load_speed_rad_per_s": "positive"}),
    ("winding_temperature", thermal.winding_temperature,
     lambda: dict(time_s=T, current_a=np.ones(T.size), actuator=A, thermal=TH),
     {"time_s": "array", "current_a": "array", "actuator": "object", "thermal": "object"}),
    ("winding_temperature_constant_current", thermal.winding_temperature_constant_current,
     lambda: dict(current_rms_a=1.0, duration_s=10.0, actuator=A, thermal=TH),
     {"current_rms_a": "nonneg", "duration_s": "positive", "n_points": "integer"}),
    ("steady_state_temperature", thermal.steady_state_temperature,
     lambda: dict(current_a=1.0, actuator=A, thermal=TH), {"current_a": "nonneg"}),
    ("identify_friction", friction.identify_friction,
     lambda: dict(sensor_torque_nm=TAU / 50, spring_torque_nm=TAU, motor_velocity_rad_per_s=20 * np.cos(2 * np.pi * T),
                  gear_ratio=50.0),
     {"sensor_torque_nm": "array", "spring_torque_nm": "array", "motor_velocity_rad_per_s": "array",
      "gear_ratio": "positive", "velocity_deadband_rad_per_s": "nonneg"}),
    ("electrical_energy_per_cycle", energy.electrical_energy_per_cycle,
     lambda: dict(time_s=T, current_a=np.ones(T.size), voltage_v=np.ones(T.size), frequency_hz=1.0),
     {"time_s": "array", "current_a": "array", "voltage_v": "array", "frequency_hz": "positive"}),
    ("energy_exact_curve", energy.energy_exact_curve,
     lambda: dict(traj=TR, actuator=A, compliances_rad_per_nm=np.array([0.004, 0.008])),
     {"compliances_rad_per_nm": "array1", "traj": "object", "actuator": "object"}),
    ("energy_convex", sd.energy_convex, lambda: dict(traj=TR, actuator=A, spring=0.008),
     {"traj": "object", "actuator": "object", "spring": "spring"}),
    ("design_spring", design_spring, lambda: dict(traj=TR, actuator=A),
     {"max_elongation_rad": "positive", "max_velocity_rad_per_s": "positive", "max_voltage_v": "positive",
      "min_compliance_rad_per_nm": "nonneg", "compliance_tolerance": "nonneg", "segments": "integer",
      "traj": "object", "actuator": "object"}),
]

BAD = {"array1": [a for a in ARRAY if a != "short"], "positive": POSITIVE, "nonneg": NONNEG, "finite": FINITE, "integer": INTEGER, "array": ARRAY,
       "object": ["table_i", 3.0, None], "spring": ["soft", None, -0.001, math.nan]}

# Where a bad value is legitimately the 'off' switch of an optional argument.
ALLOWED_NONE = {("design_spring", "max_elongation_rad"), ("design_spring", "max_velocity_rad_per_s"),
                ("design_spring", "max_voltage_v"),
                ("design_spring", "min_compliance_rad_per_nm")}  # None: the documented default floor
ALLOWED = ALLOWED_NONE | {("design_spring", "max_velocity_rad_per_s", True)}

FLAT = [(name, arg, kind, bad) for name, fn, good, args in CASES for arg, kind in args.items()
        for bad in BAD[kind] if not (bad is None and (name, arg) in ALLOWED_NONE)]


def _call(name, arg, kind, bad):
    fn, good = next((f, g) for n, f, g, _ in CASES if n == name)
    kwargs = good()
    kwargs[arg] = bad_array(bad, kwargs[arg]) if kind in ("array", "array1") else bad
    return fn, kwargs


@pytest.mark.parametrize("name,arg,kind,bad", FLAT, ids=[f"{n}-{a}-{b!r}" for n, a, _, b in FLAT])
def test_malformed_input_names_the_argument(name, arg, kind, bad):
    fn, kwargs = _call(name, arg, kind, bad)
    with pytest.raises((ValueError, TypeError)) as err:
        fn(**kwargs)
    msg = str(err.value)
    names = [arg] + (["arrays must have the same length"] if bad == "short" else []) + (
        ["spring must be"] if kind == "spring" else []) + (["compliance_rad_per_nm"] if kind == "spring" else [])
    assert any(n in msg for n in names), f"{name}({arg}={bad!r}) raised {type(err.value).__name__}: {msg}"
    assert "Traceback" not in msg


@settings(max_examples=60, deadline=None)
@given(case=st.sampled_from([c for c in CASES if any(k in ("positive", "nonneg") for k in c[3].values())]),
       magnitude=st.floats(1e-12, 1e12), data_=st.data())
def test_random_negative_constants_are_refused(case, magnitude, data_):
    name, fn, good, args = case
    arg = data_.draw(st.sampled_from([a for a, k in args.items() if k in ("positive", "nonneg")]))
    kwargs = good()
    kwargs[arg] = -magnitude
    with pytest.raises(ValueError, match=arg):
        fn(**kwargs)


@settings(max_examples=40, deadline=None)
@given(index=st.integers(0, T.size - 1), value=st.sampled_from([math.nan, math.inf, -math.inf]),
       which=st.sampled_from(["time_s", "position_rad", "torque_nm"]))
def test_non_finite_sample_anywhere_is_refused(index, value, which):
    kwargs = dict(time_s=T.copy(), position_rad=Q.copy(), torque_nm=TAU.copy())
    kwargs[which][index] = value
    with pytest.raises(ValueError, match=f"{which} must be finite.*index {index}"):
        sd.LoadTrajectory.from_samples(**kwargs)


def test_no_silent_nan_from_models():
    for f in (sd.energy_exact, sd.energy_convex, sd.energy_frictionless):
        assert np.isfinite(f(TR, A, 0.0))
    with pytest.raises(ValueError, match="compliance_rad_per_nm must be non-negative"):
        sd.energy_exact(TR, A, -0.01)


# ---------------------------------------------------------------- issue 9: decisions of the fuzz pass
def test_repeated_key_names_file_key_and_line(tmp_path):
    from seadesign.parameters import DuplicateKeyError, read_mapping_file

    y = tmp_path / "dup.yaml"
    y.write_text("m: table_i\nn: table_i\nm: table_i\n")
    with pytest.raises(DuplicateKeyError, match=r"dup.yaml, line 3: .*'m'"):
        read_mapping_file(y)
    j = tmp_path / "dup.json"
    j.write_text('{"a": 1,\n "a": 2}')
    with pytest.raises(DuplicateKeyError, match=r"dup.json, line 2: .*'a'"):
        read_mapping_file(j)


def test_short_periodic_cycle_skips_the_slope_check():
    t = np.arange(8) / 8
    tr = sd.LoadTrajectory.from_samples(t, 0.05 * np.sin(2 * np.pi * t), 5 * np.sin(2 * np.pi * t + 0.3))
    assert tr.n_samples == 8


def test_memory_sized_requests_are_refused_by_name():
    from seadesign import trajectories

    with pytest.raises(ValueError, match="cycles.*MAX_SAMPLES"):
        sd.LoadTrajectory.sinusoid(2.0).repeated(10**9)
    assert trajectories.MAX_SAMPLES == 10**7


def test_initial_winding_temperature_is_checked(actuator):
    from seadesign import thermal

    th = sd.ThermalParams.table_i()
    t, i = np.linspace(0, 100, 11), np.ones(11)
    with pytest.raises(ValueError, match="initial_winding_c.*absolute zero"):
        thermal.winding_temperature(t, i, actuator, th, initial_winding_c=-300.0)
    with pytest.raises(ValueError, match="initial_winding_c.*runaway"):
        thermal.winding_temperature(t, i, actuator, th, initial_winding_c=1e300)


def test_motor_validates_its_fields():
    import dataclasses

    from seadesign import motors

    m = motors.motor("maxon_ec45flat_30w_36v")
    kw = {f.name: getattr(m, f.name) for f in dataclasses.fields(motors.Motor)}
    with pytest.raises(ValueError, match="torque_constant_nm_per_a"):
        motors.Motor(**{**kw, "torque_constant_nm_per_a": -0.07})
    with pytest.raises(ValueError, match="resistance_convention"):
        motors.Motor(**{**kw, "resistance_convention": "sideways"})
