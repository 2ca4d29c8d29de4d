"""Quantities with units as arguments (pint), and the plausibility warnings for the issue's unit mistakes."""

import math
import warnings

import numpy as np
import pint
import pytest

import seadesign as sd
from seadesign import data as sdata
from seadesign.design import design_spring
from seadesign.plausibility import (PlausibilityWarning, check_actuator, check_body_mass, check_gait_columns,
                                    check_limits)
from seadesign.units import UnitError, quantity, to_si, unit_of

Q = pint.UnitRegistry().Quantity


@pytest.mark.parametrize("name, value, expected", [
    ("max_elongation_rad", Q(15, "deg"), math.radians(15)),
    ("max_velocity_rad_per_s", Q(2455, "rpm"), 2455 * 2 * math.pi / 60),
    ("torque_constant_nm_per_a", Q(140, "mN*m/A"), 0.14),
    ("inertia_kg_m2", Q(1.2, "kg*cm**2"), 1.2e-4),
    ("viscous_nm_s_per_rad", Q(3.61, "mN*m*s/rad"), 3.61e-3),
    ("body_mass_kg", Q(95000, "g"), 95.0),
    ("winding_inductance_h", Q(0.5, "mH"), 5e-4),
    ("resistance_ohm", Q(279, "mohm"), 0.279),
    ("frequency_hz", Q(120, "1/min"), 2.0),
    ("dt_s", Q(5, "ms"), 0.005),
    ("max_power_w", Q(0.1, "kW"), 100.0),
    ("compliances_rad_per_nm", Q(8, "mrad/(N*m)"), 0.008),
    ("ambient_temperature_c", Q(300, "K"), 26.85),
    ("ambient_temperature_c", Q(77, "degF"), 25.0),
    ("starts[0]", Q(0.5, "dimensionless"), 0.5),
])
def test_quantities_are_converted_to_the_unit_of_the_name(name, value, expected):
    assert to_si(name, value) == pytest.approx(expected, rel=1e-12)


def test_plain_numbers_and_arrays_pass_unchanged():
    x = np.arange(3.0)
    assert to_si("position_rad", x) is x and to_si("max_elongation_rad", 15) == 15


def test_array_quantities_and_lists_of_quantities():
    np.testing.assert_allclose(to_si("position_rad", Q(np.array([0.0, 90.0]), "deg")), [0, math.pi / 2])
    np.testing.assert_allclose(to_si("position_rad", [Q(180, "deg"), Q(1, "rad")]), [math.pi, 1.0])


@pytest.mark.parametrize("name, value", [
    ("max_elongation_rad", Q(15, "N*m")),
    ("torque_constant_nm_per_a", Q(0.14, "N*m")),
    ("max_velocity_rad_per_s", Q(3, "rad")),
    ("ambient_temperature_c", Q(5, "delta_degC")),
])
def test_wrong_dimension_refused_naming_the_argument(name, value):
    with pytest.raises(UnitError, match=f"^{name}"):
        to_si(name, value)


def test_name_without_unit_refuses_a_dimensioned_quantity():
    with pytest.raises(UnitError, match="starts\\[0\\] carries no unit"):
        to_si("starts[0]", Q(1, "mrad/(N*m)"))


def test_unit_of_suffixes():
    assert unit_of("max_velocity_rad_per_s") == "rad/s"
    assert unit_of("torque_accel_nm_per_s2") == "N*m/s**2"
    assert unit_of("thermal.r_wh_k_per_w") == "K/W"
    assert unit_of("initial_winding_c") == "degC"
    assert unit_of("gear_ratio") is None and unit_of("power_bound_beta") is None


def test_quantities_through_the_public_api(actuator):
    act = sd.ActuatorParams.table_i().replace(torque_constant_nm_per_a=Q(140, "mN*m/A"))
    assert act.torque_constant_nm_per_a == pytest.approx(0.14)
    traj = sd.LoadTrajectory.sinusoid(Q(2, "Hz"), position_amplitude_rad=Q(0.04, "rad"))
    a = design_spring(traj, actuator, max_velocity_rad_per_s=Q(2455, "rpm"), max_elongation_rad=Q(15, "deg"))
    b = design_spring(traj, actuator, max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15))
    assert a.compliance_rad_per_nm == pytest.approx(b.compliance_rad_per_nm, rel=1e-12)
    with pytest.raises(UnitError, match="^max_elongation_rad must be in rad"):
        design_spring(traj, actuator, max_elongation_rad=Q(15, "N*m"))


def test_quantity_from_text():
    assert to_si("max_elongation_rad", quantity("15 deg")) == pytest.approx(math.radians(15))
    with pytest.raises(UnitError, match="not a number with a known unit"):
        quantity("15 furlongs per fortnight squared per bogon")


# ---------------------------------------------------------------- the unit mistakes, one warning each

def _one(fn, match, *args, **kwargs):
    with pytest.warns(PlausibilityWarning, match=match) as rec:
        out = fn(*args, **kwargs)
    assert len(rec) == 1 and len(out) == 1
    return out[0]


def test_elongation_in_degrees(actuator):
    msg = _one(check_limits, r"max_elongation_rad=15 is 859°.*degrees\? \(15° = 0.2618 rad\)", actuator,
               max_elongation_rad=15)
    assert "859°" in msg


def test_velocity_in_rpm(actuator):
    _one(check_limits, r"max_velocity_rad_per_s=2455 is 9.55 × the motor's no-load speed.*rpm\? \(2455 rpm = "
         r"257.1 rad/s\)", actuator, max_velocity_rad_per_s=2455)


def test_velocity_in_rpm_in_the_actuator():
    with pytest.warns(PlausibilityWarning, match="rpm?"):  # the record itself warns when it is made
        act = sd.ActuatorParams.table_i().replace(max_velocity_rad_per_s=2455.0)
    _one(check_actuator, "rpm?", act)


def test_torque_constant_in_mnm_per_a():
    with pytest.warns(PlausibilityWarning, match="mN·m/A"):  # the record itself warns when it is made
        act = sd.ActuatorParams.table_i().replace(torque_constant_nm_per_a=140.0)
    _one(check_actuator, r"torque_constant_nm_per_a=140 N·m/A .* mN·m/A\? \(140 mN·m/A = 0.14 N·m/A\)", act)


def test_body_mass_in_grams():
    _one(check_body_mass, r"body_mass_kg=95000 is 95 t.*grams\? \(95000 g = 95 kg\)", 95000)


def test_body_mass_in_grams_through_gait():
    with pytest.warns(PlausibilityWarning, match="body_mass_kg=95000"):
        sdata.gait("walk_Winter", "knee", 95000)


def _walk(joint="knee"):
    return sdata.gait("walk_Winter", joint, 70.0)


def test_torque_already_in_nm_given_per_kg():
    tr = _walk()
    _one(check_gait_columns, "already in N·m", tr.time_s, tr.position_rad, tr.torque_nm)  # N·m read as N·m/kg


def test_time_in_percent():
    tr = _walk()
    t = 100 * tr.time_s / tr.duration_s
    _one(check_gait_columns, "percent of the cycle", t, tr.position_rad, tr.torque_nm / 70)


def test_position_in_degrees_with_velocity_in_rad_per_s():
    tr = _walk()
    msgs = check_gait_columns(tr.time_s, np.degrees(tr.position_rad), tr.torque_nm / 70,
                              velocity_rad_per_s=tr.velocity_rad_per_s, warn=False)
    assert any("degrees?" in m for m in msgs)
    assert any("position is in degrees and the velocity in rad/s" in m for m in msgs)


def test_two_cycles():
    tr = _walk().repeated(2)
    _one(check_gait_columns, "hold 2 cycles", tr.time_s, tr.position_rad, tr.torque_nm / 70)


def test_table_i_and_packaged_data_are_plausible(actuator):
    with warnings.catch_warnings():
        warnings.simplefilter("error", PlausibilityWarning)
        assert check_actuator(actuator) == []
        assert check_limits(actuator, max_elongation_rad=math.radians(15), max_velocity_rad_per_s=True) == []
        assert check_body_mass(70) == []
        tr = _walk()
        assert check_gait_columns(tr.time_s, tr.position_rad, tr.torque_nm / 70,
                                  velocity_rad_per_s=tr.velocity_rad_per_s) == []


# ---------------------------------------------------------------- the same mistakes in a gait file (gait_trajectory)

def _rewritten(tmp_path, change):
    import pandas as pd

    df = pd.read_csv(sdata.gait_dir() / "walk_Winter.csv")
    path = tmp_path / "mine.csv"
    change(df).to_csv(path, index=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sdata.gait_trajectory(path, "knee", 70.0)
    return [str(w.message) for w in caught if issubclass(w.category, PlausibilityWarning)]


def _period(df):
    return 300 * df["knee_time"].iloc[1]


@pytest.mark.parametrize("change, expected", [
    (lambda d: d.assign(knee_position=np.degrees(d["knee_position"])), "degrees?"),
    (lambda d: d.assign(knee_torque=70 * d["knee_torque"]), "already in N·m"),
    (lambda d: d.assign(knee_time=100 * d["knee_time"] / _period(d)), "percent of the cycle"),
    (lambda d: __import__("pandas").concat([d, d.assign(knee_time=d["knee_time"] + _period(d))], ignore_index=True),
     "hold 2 cycles"),
], ids=["degrees", "torque in N·m", "time in percent", "two cycles"])
def test_gait_file_mistakes_warn(tmp_path, change, expected):
    msgs = _rewritten(tmp_path, change)
    assert any(expected in m for m in msgs), msgs


def test_gait_file_other_columns_lists_them(tmp_path):
    import pandas as pd

    df = pd.read_csv(sdata.gait_dir() / "walk_Winter.csv").rename(columns={"knee_position": "Knee angle"})
    path = tmp_path / "mine.csv"
    df.to_csv(path, index=False)
    with pytest.raises(sdata.SchemaError, match=r"found \[.*'Knee angle'.*import_gait"):
        sdata.gait_trajectory(path, "knee", 70.0)
