"""The motor catalogue: sources, units, consistency, named errors, and Table I."""

import dataclasses
import math
import re
import shutil

import inspect

import pytest
import yaml

import seadesign.motors as motors_module

from seadesign.motors import (
    KT_KV_TOLERANCE,
    Motor,
    MotorCatalogueError,
    _FIELD_DIMENSION,
    actuator_from_motor,
    catalogue_dir,
    load_catalogue,
    load_motor_file,
    model_resistance_ohm,
    motor,
    thermal_from_motor,
)
from seadesign.parameters import ActuatorParams, ThermalParams

TABLE_I = "tmotor_u8_kv100_table_i"
GOOD = "maxon_ec45flat_30w_36v"


@pytest.fixture(scope="module")
def catalogue():
    return load_catalogue()


def test_catalogue_loads(catalogue):
    assert len(catalogue) >= 5
    assert TABLE_I in catalogue
    assert all(isinstance(m, Motor) for m in catalogue.values())


def test_every_value_has_a_source_and_every_absence_a_reason(catalogue):
    for name, m in catalogue.items():
        for f in _FIELD_DIMENSION:
            given = getattr(m, f) is not None
            if given:
                cite = m.source_of(f)
                assert "<" in cite and cite.endswith(">"), (name, f, cite)  # title <url>
            else:
                assert m.not_published.get(f), (name, f)


def test_consistency_of_shipped_records(catalogue):
    checked = {"k_v": 0, "tau_m": 0, "stall": 0}
    for name, m in catalogue.items():
        if m.speed_constant_rad_per_s_per_v is not None:
            assert abs(m.torque_constant_nm_per_a * m.speed_constant_rad_per_s_per_v - 1) <= KT_KV_TOLERANCE, name
            checked["k_v"] += 1
        if m.mechanical_time_constant_s is not None:
            tau = m.rotor_inertia_kg_m2 * m.model_resistance_ohm / m.torque_constant_nm_per_a**2
            assert tau == pytest.approx(m.mechanical_time_constant_s, rel=0.05), name
            checked["tau_m"] += 1
        if m.stall_current_a is not None:  # V / R_pp, a further check of the decoded columns
            assert m.nominal_voltage_v / m.model_resistance_ohm == pytest.approx(m.stall_current_a, rel=0.03), name
            checked["stall"] += 1
    assert all(checked.values()), checked  # every check above ran on at least one shipped record


def test_motor_lookup():
    assert motor(TABLE_I).name == TABLE_I
    with pytest.raises(ValueError, match="unknown motor 'nope'.*tmotor_u8"):
        motor("nope")


def test_catalogue_dir_is_data_motors():
    assert catalogue_dir().name == "motors" and catalogue_dir().parent.name == "data"


# ---------------------------------------------------------------- Table I

def test_table_i_motor_gives_table_i_actuator(catalogue):
    a = actuator_from_motor(catalogue[TABLE_I], 50.0, coulomb_friction_nm=0.036)
    ref = ActuatorParams.table_i()
    for f in dataclasses.fields(ActuatorParams):
        assert getattr(a, f.name) == pytest.approx(getattr(ref, f.name), rel=1e-9), f.name


def test_table_i_motor_gives_table_i_thermal(catalogue):
    assert thermal_from_motor(catalogue[TABLE_I]) == ThermalParams.table_i()


# ---------------------------------------------------------------- conversions

def test_resistance_conventions():
    assert model_resistance_ohm(2.0, "phase_to_phase") == 2.0
    assert model_resistance_ohm(1.0, "per_phase") == 2.0
    assert model_resistance_ohm(0.279, "q_axis") == 0.279
    with pytest.raises(ValueError, match="resistance_convention"):
        model_resistance_ohm(1.0, "delta")


def test_dc_equivalent_pair_has_the_foc_motor_constant():
    # Sinusoidal wye winding: flux linkage lam, p pole pairs, phase resistance R.
    lam, p, r_ph = 0.004, 7, 0.3
    kt_dc, r_pp = math.sqrt(3) * p * lam, 2 * r_ph            # DC-equivalent (catalogue) pair
    kt_q = 1.5 * p * lam                                       # amplitude-invariant q-axis torque
    heat_per_torque2_foc = 1.5 * r_ph / kt_q**2                # loss 3/2 i_q^2 R_ph per torque^2
    assert r_pp / kt_dc**2 == pytest.approx(heat_per_torque2_foc)
    assert model_resistance_ohm(r_pp, "phase_to_phase") / kt_dc**2 == pytest.approx(heat_per_torque2_foc)


def test_viscous_friction_from_no_load(catalogue):
    m = catalogue[GOOD]
    assert m.viscous_friction_nm_s_per_rad == pytest.approx(0.0706 * 0.0554 / (4760 * 2 * math.pi / 60))
    a = actuator_from_motor(m, 20.0, coulomb_friction_nm=0.01, transmission_inertia_kg_m2=1e-6,
                            transmission_viscous_nm_s_per_rad=1e-5, max_velocity_rad_per_s="no_load")
    assert a.inertia_kg_m2 == pytest.approx(9.25e-6 + 1e-6)
    assert a.viscous_nm_s_per_rad == pytest.approx(m.viscous_friction_nm_s_per_rad + 1e-5)
    assert a.max_velocity_rad_per_s == m.no_load_speed_rad_per_s
    assert a.resistance_ohm == 6.69 and a.voltage_v == 36.0


def test_actuator_needs_a_velocity_limit_when_none_is_published(catalogue):
    with pytest.raises(ValueError, match=f"motor '{GOOD}': max_speed_rad_per_s is not published"):
        actuator_from_motor(catalogue[GOOD], 20.0, coulomb_friction_nm=0.0)


def test_thermal_from_time_constants_is_derived(catalogue):
    th = thermal_from_motor(catalogue[GOOD])
    assert th.r_wh_k_per_w == 3.96 and th.r_ha_k_per_w == 5.7
    assert th.c_wa_j_per_k == pytest.approx(11.5 / 3.96)
    assert th.c_ha_j_per_k == pytest.approx(251 / 5.7)


def test_thermal_missing_fields_are_named(catalogue):
    with pytest.raises(ValueError, match="maxon_ec4pole32_hd_220w_48v.*thermal_resistance_winding_housing_k_per_w"):
        thermal_from_motor(catalogue["maxon_ec4pole32_hd_220w_48v"])


# ---------------------------------------------------------------- bad records

def _write(tmp_path, edit):
    """A copy of the good record with ``edit(raw)`` applied."""
    raw = yaml.safe_load((catalogue_dir() / f"{GOOD}.yaml").read_text(encoding="utf-8"))
    edit(raw)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(raw, allow_unicode=True, sort_keys=False), encoding="utf-8")
    return p


def _set(field, **kw):
    def edit(raw):
        raw["values"][field].update(kw)
    return edit


@pytest.mark.parametrize("edit, pattern", [
    (_set("terminal_resistance_ohm", value=-6.69), "field 'terminal_resistance_ohm': must be positive"),
    (_set("rotor_inertia_kg_m2", value=float("nan")), "field 'rotor_inertia_kg_m2': must be finite"),
    (_set("rotor_inertia_kg_m2", value="big"), "field 'rotor_inertia_kg_m2': must be a real number"),
    (lambda raw: raw["values"].pop("torque_constant_nm_per_a"), "field 'torque_constant_nm_per_a': is required"),
    (lambda raw: raw["values"].pop("inductance_h"), "field 'inductance_h': is neither given nor listed"),
    (lambda raw: raw.pop("resistance_convention"), "field 'resistance_convention': is missing"),
    (_set("speed_constant_rad_per_s_per_v", value=20.94395, published="200 rpm/V"),
     "field 'speed_constant_rad_per_s_per_v': torque constant x speed constant = 1.47"),
    (_set("no_load_speed_rad_per_s", value=314.1593, published="3000 rpm"),
     "field 'no_load_speed_rad_per_s': no-load speed .* differs from voltage x speed constant"),
    (_set("torque_constant_nm_per_a", value=70.6), "field 'torque_constant_nm_per_a': value 70.6 .* does not match"),
    (_set("inductance_h", published="4.29 mNm"), "field 'inductance_h': published unit 'mNm' is not a inductance unit"),
    (_set("inductance_h", source="nowhere"), "field 'inductance_h': source 'nowhere' is not among"),
    (_set("rotor_inertia_kg_m2", value=2e-5, published="200 gcm2"),
     "field 'mechanical_time_constant_s': J R / kt\\^2"),
    (lambda raw: raw["values"].update(colour={"value": 1, "published": "1 V", "source": "maxon_2012"}),
     "field 'colour': unknown field"),
])
def test_bad_record_names_motor_and_field(tmp_path, edit, pattern):
    p = _write(tmp_path, edit)
    # a missing top-level key has no line of its own; everything else is located
    line = "" if "resistance_convention" in pattern else r", line \d+"
    with pytest.raises(MotorCatalogueError, match=rf"bad.yaml{line}: motor '{GOOD}', {pattern}"):
        load_motor_file(p)


def test_error_line_points_at_the_field(tmp_path):
    p = _write(tmp_path, _set("terminal_resistance_ohm", value=-6.69))
    lines = p.read_text(encoding="utf-8").splitlines()
    with pytest.raises(MotorCatalogueError) as info:
        load_motor_file(p)
    n = int(re.search(r"line (\d+)", str(info.value)).group(1))
    assert lines[n - 1].strip().startswith("terminal_resistance_ohm")


def test_malformed_yaml_names_file_and_line(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("name: x\nvalues:\n  torque_constant_nm_per_a: {value: 0.1, published: \"0.1 N·m/A\"\n"
                 "  rotor_inertia_kg_m2: 1\n", encoding="utf-8")
    with pytest.raises(MotorCatalogueError, match=r"broken.yaml, line [34]: malformed YAML"):
        load_motor_file(p)


def test_duplicate_names_are_refused(tmp_path):
    src = catalogue_dir() / f"{GOOD}.yaml"
    shutil.copy(src, tmp_path / "a.yaml")
    shutil.copy(src, tmp_path / "b.yaml")
    with pytest.raises(MotorCatalogueError, match="b.yaml: motor .* already defined in a.yaml"):
        load_catalogue(tmp_path)


def test_empty_folder_is_refused(tmp_path):
    with pytest.raises(FileNotFoundError, match="holds no .yaml file"):
        load_catalogue(tmp_path)


@pytest.mark.parametrize("name", [n for n in motors_module.__all__ if inspect.isfunction(getattr(motors_module, n))])
def test_every_argument_is_documented(name):
    fn = getattr(motors_module, name)
    doc = inspect.getdoc(fn) or ""
    assert "Parameters" in doc or not inspect.signature(fn).parameters, name
    missing = [p for p in inspect.signature(fn).parameters if p not in doc]
    assert not missing, f"{name}: undocumented argument(s) {missing}"
