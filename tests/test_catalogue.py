"""The shipped catalogues (MGDB): checksums, counts, every convention, and errors on malformed or inconsistent records."""

import csv
import shutil

import numpy as np
import pytest

from seadesign.catalogue import (Catalogue, CatalogueError, FILE_CONVENTIONS, catalogues_dir, load_catalogue,
                                 load_gearbox_csv, load_motor_csv, verify_manifest)
from seadesign.compatibility import load_compatibility_csv
from seadesign.motors import motor

MGDB = catalogues_dir() / "mgdb"
MOTOR_HEADER = ("key,manufacturer,ID,type,V,k_t,R,L,mass,inertia,omega_nl,I_nl,I_nom,max_int_torque,max_int_speed,"
                "max_cont_speed,max_cont_power,coulomb_friction,viscous_friction,Rth1,Rth2")
# a consistent record: omega_nl = (V - R I_nl)/k_t = (24 - 0.5*0.1)/0.05 = 479 rad/s
GOOD_MOTOR = "CU_M1,Custom,M1,BLDC,24,0.05,0.5,1e-4,0.3,1e-5,479,0.1,3,inf,1000,inf,inf,,,1.5,4.0"
GEARBOX_HEADER = "key,manufacturer,ID,type,stages,ratio,mass,inertia,efficiency,direction,max_int_torque,max_cont_torque"
GOOD_GEARBOX = "CU_G_R10,Custom,G_R10,planetary,2,10,0.2,1e-7,0.8,1,20,10"
CONV = dict(resistance_convention="phase_to_phase", inertia_convention="datasheet", record_level="motor")


@pytest.fixture(scope="module")
def cat():
    return load_catalogue(["Maxon", "Faulhaber", "Allied_Motion", "Tmotor", "Custom"])


def _write(tmp_path, name, *lines):
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return p


# ----------------------------------------------------------------------------- provenance and counts
def test_every_shipped_file_matches_the_manifest():
    assert verify_manifest() == 16  # the 14 files SOURCE.md lists, SOURCE.md itself and OTHER-SOURCES.md
    names = {p.relative_to(catalogues_dir()).as_posix() for p in catalogues_dir().rglob("*") if p.is_file()}
    assert names - {"manifest.json", "README.md"} == set(__import__("json").loads(
        (catalogues_dir() / "manifest.json").read_text())["files"])


def test_a_modified_file_is_refused(tmp_path):
    dst = tmp_path / "catalogues"
    shutil.copytree(catalogues_dir(), dst)
    f = dst / "mgdb" / "Maxon" / "maxon_motors.csv"
    f.write_bytes(f.read_bytes().replace(b"0.136", b"0.137", 1))
    with pytest.raises(CatalogueError, match="maxon_motors.csv: SHA-256"):
        verify_manifest(dst)


def test_source_md_checksums_agree_with_the_manifest():
    man = __import__("json").loads((catalogues_dir() / "manifest.json").read_text())["files"]
    listed = [line.split() for line in (MGDB / "SOURCE.md").read_text().splitlines()
              if len(line.split()) == 2 and len(line.split()[0]) == 64]
    assert len(listed) == 14
    for sha, rel in listed:
        assert man["mgdb/" + rel]["sha256"] == sha


def test_raw_counts_of_the_files():
    """Counted from the CSVs with the csv module alone (not the loader)."""
    def rows(rel):
        with open(MGDB / rel, newline="") as fh:
            return list(csv.reader(fh))
    assert len(rows("Maxon/maxon_motors.csv")) - 1 == 640
    assert len(rows("Maxon/maxon_gearboxes.csv")) - 1 == 1897
    assert sum(len([e for e in r[1:] if e]) for r in rows("Maxon/maxon_compatibility.csv")) == 60143
    assert len(rows("Faulhaber/faulhaber_motors.csv")) - 1 == 237
    assert len(rows("Faulhaber/faulhaber_gearboxes.csv")) - 1 == 644
    assert sum(len([e for e in r[1:] if e]) for r in rows("Faulhaber/faulhaber_compatibility.csv")) == 1573
    assert len(rows("Allied_Motion/allied_motion_motors.csv")) - 1 == 148


def test_loader_counts(cat):
    mf = load_catalogue()
    assert mf.pairs_listed == {"maxon_compatibility.csv": 60143, "faulhaber_compatibility.csv": 24646}
    c = mf.counts()
    assert c == {"motors": 873, "motors_with_mass": 873, "motors_with_thermal": 864,
                 "motors_with_two_thermal_resistances": 864, "gearboxes": 2529, "gearboxes_with_mass": 2529,
                 "pairs": 83530, "rejected_records": 16}
    assert len(set(mf.pairs)) == len(mf.pairs)
    assert cat.counts()["motors"] == 640 + 237 + 148 + 9 + 2 + 1 - 6 and cat.counts()["rejected_records"] == 18


def test_the_records_set_aside_on_the_shipped_data():
    mf = load_catalogue()
    motors = [r for r in mf.rejected if r.startswith("maxon_motors.csv")]
    assert [r.split(" ")[0] for r in motors] == ["maxon_motors.csv:76", "maxon_motors.csv:80", "maxon_motors.csv:81",
                                                "maxon_motors.csv:82"]
    assert all("field 'omega_nl'" in r for r in motors)
    gears = [r for r in mf.rejected if r.startswith("maxon_gearboxes.csv")]
    assert len(gears) == 12 and all("field 'max_int_torque'" in r for r in gears)
    with pytest.raises(CatalogueError, match=r"maxon_motors.csv:76 field 'omega_nl'"):
        load_catalogue(["Maxon"], on_inconsistent="raise")


def test_pairs_expand_partial_keys_against_a_direct_count():
    """Faulhaber's 1 573 entries, expanded by a plain prefix scan, give 24 646 pairs."""
    with open(MGDB / "Faulhaber/faulhaber_gearboxes.csv", newline="") as fh:
        keys = [r[0] for r in list(csv.reader(fh))[1:]]
    with open(MGDB / "Faulhaber/faulhaber_compatibility.csv", newline="") as fh:
        n = sum(sum(k.startswith(e[:-1]) for k in keys) if e.endswith("*") else 1
                for r in csv.reader(fh) for e in r[1:] if e)
    assert n == 24646


# ----------------------------------------------------------------------------- conventions
def test_maxon_resistance_is_phase_to_phase_and_used_as_is(cat):
    m = cat.motors["MM_597974"]  # line 2 of maxon_motors.csv: 30 V, k_t 0.136, R 0.28
    assert (m.resistance_convention, m.resistance_ohm, m.model_resistance_ohm) == ("phase_to_phase", 0.28, 0.28)
    assert m.source == "maxon_motors.csv:2"
    assert (m.rth_winding_housing_k_per_w, m.rth_housing_ambient_k_per_w) == (0.848, 0.867)
    assert m.thermal_resistance_k_per_w == pytest.approx(0.848 + 0.867, rel=1e-15)


def test_u8_is_per_phase_q_axis_and_becomes_table_i(cat):
    u8 = cat.motors["TM_U8_KV100"]
    assert u8.resistance_convention == "per_phase_q_axis"
    assert u8.resistance_ohm == 0.186
    assert u8.model_resistance_ohm == pytest.approx(0.279, rel=1e-12)
    assert u8.model_resistance_ohm == pytest.approx(motor("tmotor_u8_kv100_table_i").terminal_resistance_ohm, rel=1e-12)
    assert u8.torque_constant_nm_per_a == motor("tmotor_u8_kv100_table_i").torque_constant_nm_per_a


def test_ak_records_are_integrated_actuators_with_estimated_inertias(cat):
    for k in ("TM_AK_60_6", "TM_AK_80_6"):
        m = cat.motors[k]
        assert (m.inertia_convention, m.record_level) == ("estimated", "integrated_actuator")
    assert ("TM_AK_60_6", "TM_AK_60_6_GB") in cat.pairs


def test_thermal_conventions(cat):
    assert cat.motors["AM_MF0076008_48V"].thermal_convention == "lumped"
    assert cat.motors["AM_MF0076008_48V"].thermal_resistance_k_per_w == 2.8
    assert cat.motors["TM_G35_KV100"].thermal_convention == "none"
    assert np.isnan(cat.motors["TM_G35_KV100"].thermal_resistance_k_per_w)


def test_faulhaber_gearbox_without_inertia_is_flagged(cat):
    g = [x for x in cat.gearboxes.values() if x.manufacturer == "Faulhaber" and not x.inertia_published]
    assert len(g) == 549 and all(x.input_inertia_kg_m2 == 0 for x in g)


def test_every_shipped_motor_file_has_declared_conventions():
    assert {p.relative_to(MGDB).as_posix() for p in MGDB.rglob("*_motors.csv")} == set(FILE_CONVENTIONS)


def test_viscous_friction_from_the_no_load_point(cat):
    m = cat.motors["MM_597974"]  # no viscous friction published: k_t I_nl / omega_nl
    assert m.viscous_friction_nm_s_per_rad == pytest.approx(0.136 * 0.493 / 217.817090648892, rel=1e-12)


# ----------------------------------------------------------------------------- malformed and inconsistent records
@pytest.mark.parametrize("row, field", [
    (GOOD_MOTOR.replace(",0.05,", ",abc,", 1), "k_t"),
    (GOOD_MOTOR.replace(",0.05,", ",-0.05,", 1), "k_t"),
    (GOOD_MOTOR.replace(",0.5,", ",,", 1), "R"),
    (GOOD_MOTOR.replace(",0.5,", ",inf,", 1), "R"),
    (GOOD_MOTOR.replace(",BLDC,", ",AC,", 1), "type"),
    (GOOD_MOTOR.replace(",1e-5,", ",0,", 1), "inertia"),
    (GOOD_MOTOR.replace(",1.5,4.0", ",,4.0"), "Rth1"),
    (GOOD_MOTOR.replace(",1.5,4.0", ",0,4.0"), "Rth1"),
    (GOOD_MOTOR.replace(",479,", ",700,", 1), "omega_nl"),
])
def test_a_bad_motor_record_names_file_line_and_field(tmp_path, row, field):
    p = _write(tmp_path, "mine_motors.csv", MOTOR_HEADER, GOOD_MOTOR.replace("CU_M1", "CU_M0"), row)
    with pytest.raises(CatalogueError, match=rf"^mine_motors.csv:3 field '{field}'"):
        load_motor_csv(p, conventions=CONV)
    rejected = []
    got = load_motor_csv(p, conventions=CONV, on_inconsistent="exclude", rejected=rejected)
    assert list(got) == ["CU_M0"] and rejected[0].startswith(f"mine_motors.csv:3 field '{field}'")


def test_structural_errors_are_always_refused(tmp_path):
    p = _write(tmp_path, "a_motors.csv", MOTOR_HEADER, GOOD_MOTOR, GOOD_MOTOR)
    with pytest.raises(CatalogueError, match=r"a_motors.csv:3 field 'key': duplicate key 'CU_M1'"):
        load_motor_csv(p, conventions=CONV, on_inconsistent="exclude")
    p = _write(tmp_path, "b_motors.csv", MOTOR_HEADER.replace(",k_t", ""), GOOD_MOTOR)
    with pytest.raises(CatalogueError, match=r"b_motors.csv:1: missing column\(s\) \['k_t'\]"):
        load_motor_csv(p, conventions=CONV)
    p = _write(tmp_path, "c_motors.csv", MOTOR_HEADER, GOOD_MOTOR + ",extra")
    with pytest.raises(CatalogueError, match=r"c_motors.csv:2: 22 fields, the header has 21"):
        load_motor_csv(p, conventions=CONV)


def test_a_user_file_must_state_its_conventions(tmp_path):
    p = _write(tmp_path, "user_motors.csv", MOTOR_HEADER, GOOD_MOTOR)
    with pytest.raises(CatalogueError, match="missing column.*resistance_convention"):
        load_motor_csv(p)
    p = _write(tmp_path, "user2_motors.csv", MOTOR_HEADER + ",resistance_convention,inertia_convention,record_level",
               GOOD_MOTOR + ",per_phase,datasheet,motor")
    with pytest.raises(CatalogueError, match=r"user2_motors.csv:2 field 'resistance_convention': unknown convention"):
        load_motor_csv(p)
    p = _write(tmp_path, "user3_motors.csv", MOTOR_HEADER + ",resistance_convention,inertia_convention,record_level",
               GOOD_MOTOR + ",per_phase_q_axis,estimated,motor")
    m = load_motor_csv(p)["CU_M1"]
    assert m.model_resistance_ohm == pytest.approx(0.75, rel=1e-12) and m.inertia_convention == "estimated"


@pytest.mark.parametrize("row, field", [
    (GOOD_GEARBOX.replace(",10,0.2,", ",x,0.2,"), "ratio"),
    (GOOD_GEARBOX.replace(",0.8,", ",1.2,"), "efficiency"),
    (GOOD_GEARBOX.replace(",20,10", ",5,10"), "max_int_torque"),
    (GOOD_GEARBOX.replace(",2,10,", ",2.5,10,"), "stages"),
])
def test_a_bad_gearbox_record_names_file_line_and_field(tmp_path, row, field):
    p = _write(tmp_path, "mine_gearboxes.csv", GEARBOX_HEADER, row)
    with pytest.raises(CatalogueError, match=rf"^mine_gearboxes.csv:2 field '{field}'"):
        load_gearbox_csv(p)


def test_compatibility_errors(tmp_path):
    m, g = {"CU_M1"}, {"CU_G_R10", "CU_G_R20"}
    p = _write(tmp_path, "x_compatibility.csv", "CU_M1,CU_G_R*", "CU_M1,CU_G_R10")
    pairs, listed = load_compatibility_csv(p, m, g)
    assert sorted(pairs) == [("CU_M1", "CU_G_R10"), ("CU_M1", "CU_G_R20")] and listed == 2  # duplicates once
    for body, msg in ((["CU_MX,CU_G_R10"], r"x_compatibility.csv:1 field 'motor': unknown motor key 'CU_MX'"),
                      (["CU_M1,CU_G_R10,CU_H*"], r":1 field 'gearbox 3': partial key 'CU_H\*' matches no gearbox"),
                      (["CU_M1", "CU_M1,CU_Q"], r":2 field 'gearbox 2': unknown gearbox key 'CU_Q'")):
        with pytest.raises(CatalogueError, match=msg):
            load_compatibility_csv(_write(tmp_path, "x_compatibility.csv", *body), m, g)


def test_a_user_folder_joins_the_catalogue(tmp_path):
    hdr = MOTOR_HEADER + ",resistance_convention,inertia_convention,record_level"
    _write(tmp_path, "mine_motors.csv", hdr, GOOD_MOTOR + ",phase_to_phase,datasheet,motor")
    _write(tmp_path, "mine_gearboxes.csv", GEARBOX_HEADER, GOOD_GEARBOX)
    _write(tmp_path, "mine_compatibility.csv", "CU_M1,CU_G_R*")
    c = load_catalogue(["Faulhaber"], user_folder=tmp_path)
    assert isinstance(c, Catalogue) and ("CU_M1", "CU_G_R10") in c.pairs and c.pairs_listed["mine_compatibility.csv"] == 1
    with pytest.raises(ValueError, match="manufacturers: unknown"):
        load_catalogue(["Nobody"])


@pytest.mark.parametrize("name, key", [("maxon_ec90flat_260w_48v", "MM_500267"), ("maxon_ec4pole22_90w_24v", "MM_323218"),
                                       ("maxon_ec4pole22_90w_48v", "MM_323220")])
def test_yaml_records_from_other_sources_agree_with_mgdb(cat, name, key):
    """Two independent transcriptions of the same maxon datasheet (the YAML record's source and MGDB)."""
    y, m = motor(name), cat.motors[key]
    assert y.torque_constant_nm_per_a == pytest.approx(m.torque_constant_nm_per_a, rel=0.01)
    assert y.terminal_resistance_ohm == pytest.approx(m.resistance_ohm, rel=0.01)
    assert y.rotor_inertia_kg_m2 == pytest.approx(m.rotor_inertia_kg_m2, rel=0.01)
    assert y.continuous_current_a == pytest.approx(m.continuous_current_a, rel=0.01)
    assert y.thermal_resistance_winding_housing_k_per_w == pytest.approx(m.rth_winding_housing_k_per_w, rel=0.01)
    assert y.thermal_resistance_housing_ambient_k_per_w == pytest.approx(m.rth_housing_ambient_k_per_w, rel=0.01)
