r"""Motor and gearbox catalogues (the Motor-Gearbox Database and a user's own), read with their conventions checked.

The data are ``data/catalogues/mgdb/`` (Krimsky's MGDB, copied unchanged; ``SOURCE.md`` and
``data/catalogues/README.md`` give the provenance and ``manifest.json`` the SHA-256 of each
file). MGDB stores every manufacturer in one column layout, but the numbers do not all mean the
same thing. Each record therefore carries its *convention* as a field, set from the file it
comes from (:data:`FILE_CONVENTIONS`, or a user's ``conventions``), and the loader checks it:

``resistance_convention``
    ``"phase_to_phase"`` (maxon, Faulhaber, Allied Motion: the terminal resistance with a
    DC-equivalent torque constant, :math:`k_t k_v\approx 1`; used as is, as
    :func:`seadesign.motor_records.model_resistance_ohm` explains) or ``"per_phase_q_axis"`` (the
    U8 record of Lee, Pan and Rouse: 0.186 Ω per phase with the q-axis :math:`k_t` = 0.14 N·m/A;
    with the amplitude-invariant q-axis current the copper loss is :math:`\tfrac32 i_q^2 R_{ph}`,
    so the model resistance is :math:`1.5 R_{ph}` = 0.279 Ω, the paper's Table I value).
``inertia_convention``
    ``"datasheet"`` or ``"estimated"`` (the T-motor AK records: ``Tmotor_Notes.txt`` says the
    rotor inertias are estimated and the gearboxes made up).
``record_level``
    ``"motor"`` or ``"integrated_actuator"`` (AK: a motor with its built-in gearbox).
``thermal_convention``
    ``"two_resistances"`` (Rth1 winding–housing, Rth2 housing–ambient), ``"lumped"`` (Rth1 only,
    as MGDB's README allows), or ``"none"``.

Checks (each error names the file, the line and the field): a missing column, a value that
is not a number, a required value that is missing, non-positive or non-finite, a duplicate key,
a compatibility entry naming a motor or gearbox that does not exist, a partial key that matches
no gearbox, an unknown convention; and the consistency of each record with its convention: the
no-load speed against :math:`(V - R I_{nl})/k_t` (within :data:`NO_LOAD_TOLERANCE`; a
q-axis torque constant or a speed limit stored as no-load speed fails it), a gearbox whose
intermittent torque is below its continuous torque, an efficiency outside (0, 1].
An inconsistent record is refused (``on_inconsistent="raise"``) or set aside with its reason in the
``rejected`` list of the :class:`Catalogue` (``"exclude"``, the default for the shipped data, so the counts say
what was left out).
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path


__all__ = ["CatalogueError", "CatalogueMotor", "Gearbox", "Catalogue", "catalogues_dir", "load_catalogue",
           "load_motor_csv", "load_gearbox_csv", "FILE_CONVENTIONS", "NO_LOAD_TOLERANCE", "verify_manifest",
           "U8_Q_AXIS_FACTOR"]

#: Allowed relative gap between the no-load speed and :math:`(V - R I_{nl})/k_t` [-]. The shipped
#: maxon, Faulhaber, Allied Motion and AK records agree within 9.7 %; a torque constant in another
#: convention (a q-axis one is 1.5 × or √3/… off) or a speed limit typed as no-load speed does not.
NO_LOAD_TOLERANCE = 0.12
#: Model resistance over the per-phase resistance for a q-axis (amplitude-invariant) torque constant [-].
U8_Q_AXIS_FACTOR = 1.5

RESISTANCE_CONVENTIONS = {"phase_to_phase": 1.0, "per_phase_q_axis": U8_Q_AXIS_FACTOR}
INERTIA_CONVENTIONS = ("datasheet", "estimated")
RECORD_LEVELS = ("motor", "integrated_actuator")

#: Conventions of each shipped MGDB file (path relative to ``data/catalogues/mgdb``).
FILE_CONVENTIONS = {
    "Maxon/maxon_motors.csv": dict(resistance_convention="phase_to_phase", inertia_convention="datasheet",
                                   record_level="motor"),
    "Faulhaber/faulhaber_motors.csv": dict(resistance_convention="phase_to_phase", inertia_convention="datasheet",
                                           record_level="motor"),
    "Allied_Motion/allied_motion_motors.csv": dict(resistance_convention="phase_to_phase",
                                                   inertia_convention="datasheet", record_level="motor"),
    "Tmotor/Tmotor_G_motors.csv": dict(resistance_convention="phase_to_phase", inertia_convention="datasheet",
                                       record_level="motor"),
    "Tmotor/Tmotor_AK_motors.csv": dict(resistance_convention="phase_to_phase", inertia_convention="estimated",
                                        record_level="integrated_actuator"),
    "Custom/TMotor_U8_Lee2019_motors.csv": dict(resistance_convention="per_phase_q_axis",
                                                inertia_convention="datasheet", record_level="motor"),
}
_GEARBOX_FILES = ("Maxon/maxon_gearboxes.csv", "Faulhaber/faulhaber_gearboxes.csv", "Tmotor/Tmotor_AK_gearboxes.csv")
_COMPAT_FILES = ("Maxon/maxon_compatibility.csv", "Faulhaber/faulhaber_compatibility.csv",
                 "Tmotor/Tmotor_AK_compatibility.csv")
#: Manufacturer of each compatibility file (the pairs :func:`load_catalogue` groups by).
_MANUFACTURER_OF = {"Maxon": "Maxon", "Faulhaber": "Faulhaber", "Tmotor": "Tmotor"}

_MOTOR_COLUMNS = ("key", "manufacturer", "ID", "type", "V", "k_t", "R", "L", "mass", "inertia", "omega_nl", "I_nl",
                  "I_nom", "max_int_torque", "max_int_speed", "max_cont_speed", "max_cont_power", "coulomb_friction",
                  "viscous_friction", "Rth1", "Rth2")
_GEARBOX_COLUMNS = ("key", "manufacturer", "ID", "type", "stages", "ratio", "mass", "inertia", "efficiency",
                    "direction", "max_int_torque", "max_cont_torque")


class CatalogueError(ValueError):
    """A catalogue file or record is malformed or inconsistent; the message names the file, line and field."""


@dataclass(frozen=True)
class CatalogueMotor:
    """One motor record of a catalogue, in SI units, with its conventions.

    Attributes
    ----------
    key, manufacturer, part_id, motor_type : str
        MGDB key, manufacturer, product code, ``"DC"`` or ``"BLDC"``.
    nominal_voltage_v, torque_constant_nm_per_a : float
        [V], [N·m/A].
    resistance_ohm : float
        As published [Ω], in ``resistance_convention``.
    model_resistance_ohm : float
        The package model's :math:`R_m` (heat :math:`i^2R_m` with this :math:`k_t`) [Ω].
    rotor_inertia_kg_m2, mass_kg : float
        [kg·m²], [kg] (NaN when not published).
    no_load_speed_rad_per_s, no_load_current_a, continuous_current_a : float
        [rad/s], [A], RMS current rating [A] (NaN when not published).
    max_torque_nm, max_speed_rad_per_s : float
        Intermittent torque [N·m] and speed [rad/s] (inf when not published).
    coulomb_friction_nm, viscous_nm_s_per_rad : float
        Motor friction, NaN when not published.
    rth_winding_housing_k_per_w, rth_housing_ambient_k_per_w : float
        Thermal resistances [K/W] (NaN when not published).
    resistance_convention, inertia_convention, record_level, thermal_convention : str
        See the module docstring.
    source : str
        ``file:line`` of the record.
    """

    key: str
    manufacturer: str
    part_id: str
    motor_type: str
    nominal_voltage_v: float
    torque_constant_nm_per_a: float
    resistance_ohm: float
    model_resistance_ohm: float
    inductance_h: float
    rotor_inertia_kg_m2: float
    mass_kg: float
    no_load_speed_rad_per_s: float
    no_load_current_a: float
    continuous_current_a: float
    max_torque_nm: float
    max_speed_rad_per_s: float
    coulomb_friction_nm: float
    viscous_nm_s_per_rad: float
    rth_winding_housing_k_per_w: float
    rth_housing_ambient_k_per_w: float
    resistance_convention: str
    inertia_convention: str
    record_level: str
    thermal_convention: str
    source: str

    @property
    def thermal_resistance_k_per_w(self) -> float:
        """Winding-to-ambient steady resistance Rth1 + Rth2 (Rth1 when lumped) [K/W]; NaN without one."""
        if self.thermal_convention == "two_resistances":
            return self.rth_winding_housing_k_per_w + self.rth_housing_ambient_k_per_w
        return self.rth_winding_housing_k_per_w if self.thermal_convention == "lumped" else math.nan

    @property
    def viscous_friction_nm_s_per_rad(self) -> float:
        r"""Published viscous friction, else :math:`k_t I_{nl}/\omega_{nl}` from the no-load point, else 0 [N·m·s/rad]."""
        if math.isfinite(self.viscous_nm_s_per_rad):
            return self.viscous_nm_s_per_rad
        if math.isfinite(self.no_load_current_a) and math.isfinite(self.no_load_speed_rad_per_s):
            return self.torque_constant_nm_per_a * self.no_load_current_a / self.no_load_speed_rad_per_s
        return 0.0

    @property
    def speed_limit_rad_per_s(self) -> float:
        """Maximum speed, else the no-load speed at nominal voltage, else inf (none published) [rad/s]."""
        if math.isfinite(self.max_speed_rad_per_s):
            return self.max_speed_rad_per_s
        return self.no_load_speed_rad_per_s if math.isfinite(self.no_load_speed_rad_per_s) else math.inf


@dataclass(frozen=True)
class Gearbox:
    """One gearbox record, in SI units.

    Attributes
    ----------
    key, manufacturer, part_id, gear_type : str
    stages : int or None
        Number of stages (None where MGDB has NaN).
    ratio : float
        Input to output speed ratio [-].
    mass_kg : float
        [kg] (0 for AK's made-up gearboxes, whose mass is in the motor's).
    input_inertia_kg_m2 : float
        At the input [kg·m²]; ``inertia_published`` is False where MGDB stores 0 (not published).
    efficiency : float
        Rated maximum efficiency, a constant [-]; NaN when not published.
    max_continuous_torque_nm, max_intermittent_torque_nm : float
        Output torque ratings [N·m] (inf when not published).
    source : str
        ``file:line``.
    """

    key: str
    manufacturer: str
    part_id: str
    gear_type: str
    stages: int | None
    ratio: float
    mass_kg: float
    input_inertia_kg_m2: float
    inertia_published: bool
    efficiency: float
    max_continuous_torque_nm: float
    max_intermittent_torque_nm: float
    source: str


@dataclass(frozen=True)
class Catalogue:
    """Motors, gearboxes and their compatible pairs.

    Attributes
    ----------
    motors : dict
        ``key -> CatalogueMotor``.
    gearboxes : dict
        ``key -> Gearbox``.
    pairs : list of tuple
        ``(motor key, gearbox key)``, each compatible pair once (partial keys expanded), in file order.
    rejected : list of str
        Records set aside as inconsistent (``file:line field: reason``), and pairs dropped with them.
    pairs_listed : dict
        ``compatibility file -> number of pairs it lists`` before any record was set aside.
    """

    motors: dict
    gearboxes: dict
    pairs: list
    rejected: list = field(default_factory=list)
    pairs_listed: dict = field(default_factory=dict)

    def counts(self) -> dict:
        """Counts of motors, gearboxes and pairs, with mass and with thermal data."""
        ms = list(self.motors.values())
        return {"motors": len(ms), "motors_with_mass": sum(math.isfinite(m.mass_kg) for m in ms),
                "motors_with_thermal": sum(m.thermal_convention != "none" for m in ms),
                "motors_with_two_thermal_resistances": sum(m.thermal_convention == "two_resistances" for m in ms),
                "gearboxes": len(self.gearboxes),
                "gearboxes_with_mass": sum(math.isfinite(g.mass_kg) for g in self.gearboxes.values()),
                "pairs": len(self.pairs), "rejected_records": len(self.rejected)}


def catalogues_dir() -> Path:
    """The shipped catalogues, ``data/catalogues`` (:func:`seadesign.data.data_path`, as the gait data)."""
    from .data import data_path

    return data_path("catalogues")


def verify_manifest(folder=None) -> int:
    """Check every file's SHA-256 against ``manifest.json``; the number of files checked.

    Parameters
    ----------
    folder : path, optional
        Default :func:`catalogues_dir`.

    Raises
    ------
    CatalogueError
        A listed file is missing or differs from its checksum.
    """
    folder = catalogues_dir() if folder is None else Path(folder)
    man = json.loads((folder / "manifest.json").read_text())
    for rel, entry in man["files"].items():
        p = folder / rel
        if not p.is_file():
            raise CatalogueError(f"{p}: missing (listed in manifest.json)")
        got = hashlib.sha256(p.read_bytes()).hexdigest()
        if got != entry["sha256"]:
            raise CatalogueError(f"{rel}: SHA-256 {got} differs from manifest.json's {entry['sha256']}")
    return len(man["files"])


def _rows(path: Path, required):
    """``(line number, dict)`` per data row of a CSV with a header; checks the columns."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise CatalogueError(f"{path}: cannot be read ({exc})") from None
    reader = csv.reader(text.splitlines())
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise CatalogueError(f"{path.name}:1: empty file (no header)") from None
    missing = [c for c in required if c not in header]
    if missing:
        raise CatalogueError(f"{path.name}:1: missing column(s) {missing}")
    out = []
    for line, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise CatalogueError(f"{path.name}:{line}: {len(row)} fields, the header has {len(header)}")
        out.append((line, dict(zip(header, (c.strip() for c in row)))))
    return out


def _num(where: str, name: str, text: str, *, required: bool = False, positive: bool = False,
         missing: float = math.nan) -> float:
    """A numeric field: '' / NaN → ``missing`` (refused if required), Inf allowed unless required."""
    if text == "" or text.lower() == "nan":
        if required:
            raise CatalogueError(f"{where} field {name!r}: required, got {text!r}")
        return missing
    try:
        v = float(text)
    except ValueError:
        raise CatalogueError(f"{where} field {name!r}: not a number: {text!r}") from None
    if math.isnan(v):
        return missing
    if required and not math.isfinite(v):
        raise CatalogueError(f"{where} field {name!r}: must be finite, got {text!r}")
    if v < 0 or (positive and v == 0):
        raise CatalogueError(f"{where} field {name!r}: must be {'positive' if positive else 'non-negative'}, got {text!r}")
    return v


def _text(where: str, name: str, text: str) -> str:
    if not text:
        raise CatalogueError(f"{where} field {name!r}: required, got an empty value")
    return text


def _convention(where, name, value, allowed):
    if value not in allowed:
        raise CatalogueError(f"{where} field {name!r}: unknown convention {value!r}; expected one of {sorted(allowed)}")
    return value


def load_motor_csv(path, conventions: dict | None = None, on_inconsistent: str = "raise", rejected=None) -> dict:
    """Read one MGDB-layout motor CSV into ``{key: CatalogueMotor}``.

    Parameters
    ----------
    path : path
        The CSV (columns of MGDB's ``*_motors.csv``).
    conventions : dict, optional
        ``resistance_convention``, ``inertia_convention``, ``record_level`` for every record of the file;
        otherwise the file must have these columns (a user's own file), or be a shipped one
        (:data:`FILE_CONVENTIONS`).
    on_inconsistent : {"raise", "exclude"}
        What to do with a record that fails a consistency check.
    rejected : list, optional
        Receives ``"file:line field: reason"`` of excluded records.

    Raises
    ------
    CatalogueError
        Naming the file, line and field.
    """
    if on_inconsistent not in ("raise", "exclude"):
        raise ValueError(f"on_inconsistent must be 'raise' or 'exclude', got {on_inconsistent!r}")
    path = Path(path)
    rel = _relative(path)
    conv = conventions if conventions is not None else FILE_CONVENTIONS.get(rel)
    if conv is not None and not isinstance(conv, dict):
        raise TypeError(f"conventions must be a dict, got {type(conv).__name__}")
    required = list(_MOTOR_COLUMNS) + ([] if conv is not None else ["resistance_convention", "inertia_convention",
                                                                     "record_level"])
    out: dict = {}
    for line, row in _rows(path, required):
        if row["key"] in out:  # structural: always refused
            raise CatalogueError(f"{path.name}:{line} field 'key': duplicate key {row['key']!r} "
                                 f"(first at {out[row['key']].source})")
        try:
            m = _motor_record(f"{path.name}:{line}", row, conv, out)
        except CatalogueError as exc:
            if on_inconsistent == "raise":
                raise
            if rejected is not None:
                rejected.append(str(exc))
            continue
        out[m.key] = m
    return out


def _motor_record(where: str, row: dict, conv, out: dict) -> CatalogueMotor:
    """One motor row, checked (raises :class:`CatalogueError` naming ``where`` and the field)."""
    c = {k: (conv or row).get(k, "") for k in ("resistance_convention", "inertia_convention", "record_level")}
    rc = _convention(where, "resistance_convention", c["resistance_convention"], RESISTANCE_CONVENTIONS)
    ic = _convention(where, "inertia_convention", c["inertia_convention"], INERTIA_CONVENTIONS)
    lv = _convention(where, "record_level", c["record_level"], RECORD_LEVELS)
    key = _text(where, "key", row["key"])
    kt = _num(where, "k_t", row["k_t"], required=True, positive=True)
    R = _num(where, "R", row["R"], required=True, positive=True)
    rth1, rth2 = _num(where, "Rth1", row["Rth1"]), _num(where, "Rth2", row["Rth2"])
    for nm, v in (("Rth1", rth1), ("Rth2", rth2)):
        if v == 0 or v == math.inf:
            raise CatalogueError(f"{where} field {nm!r}: a thermal resistance must be positive and finite, got {v!r}")
    thermal = ("two_resistances" if math.isfinite(rth1) and math.isfinite(rth2) else
               "lumped" if math.isfinite(rth1) else "none")
    if thermal == "none" and math.isfinite(rth2):
        raise CatalogueError(f"{where} field 'Rth1': missing while Rth2 = {rth2!r} is given")
    mtype = _text(where, "type", row["type"])
    if mtype not in ("DC", "BLDC"):
        raise CatalogueError(f"{where} field 'type': expected 'DC' or 'BLDC', got {mtype!r}")
    m = CatalogueMotor(
        key=key, manufacturer=_text(where, "manufacturer", row["manufacturer"]), part_id=_text(where, "ID", row["ID"]),
        motor_type=mtype, nominal_voltage_v=_num(where, "V", row["V"], required=True, positive=True),
        torque_constant_nm_per_a=kt, resistance_ohm=R, model_resistance_ohm=R * RESISTANCE_CONVENTIONS[rc],
        inductance_h=_num(where, "L", row["L"]),
        rotor_inertia_kg_m2=_num(where, "inertia", row["inertia"], required=True, positive=True),
        mass_kg=_num(where, "mass", row["mass"], positive=True),
        no_load_speed_rad_per_s=_num(where, "omega_nl", row["omega_nl"], positive=True),
        no_load_current_a=_num(where, "I_nl", row["I_nl"]),
        continuous_current_a=_num(where, "I_nom", row["I_nom"], positive=True),
        max_torque_nm=_num(where, "max_int_torque", row["max_int_torque"], positive=True, missing=math.inf),
        max_speed_rad_per_s=_num(where, "max_int_speed", row["max_int_speed"], positive=True, missing=math.inf),
        coulomb_friction_nm=_num(where, "coulomb_friction", row["coulomb_friction"]),
        viscous_nm_s_per_rad=_num(where, "viscous_friction", row["viscous_friction"]),
        rth_winding_housing_k_per_w=rth1, rth_housing_ambient_k_per_w=rth2, resistance_convention=rc,
        inertia_convention=ic, record_level=lv, thermal_convention=thermal, source=where)
    problem = _motor_inconsistency(m)
    if problem is not None:
        raise CatalogueError(f"{where} field {problem[0]!r}: {problem[1]}")
    return m


def _motor_inconsistency(m: CatalogueMotor):
    r"""``(field, reason)`` when the record contradicts its convention, else None.

    The no-load point: :math:`\omega_{nl} k_e = V - R I_{nl}` with the record's back-EMF constant equal
    to its torque constant in the DC-equivalent (phase-to-phase) convention; for the q-axis (U8)
    convention the speed is not published and nothing is checked.
    """
    if m.resistance_convention != "phase_to_phase" or not math.isfinite(m.no_load_speed_rad_per_s):
        return None
    inl = m.no_load_current_a if math.isfinite(m.no_load_current_a) else 0.0
    ideal = (m.nominal_voltage_v - m.resistance_ohm * inl) / m.torque_constant_nm_per_a
    gap = m.no_load_speed_rad_per_s / ideal - 1.0
    if abs(gap) > NO_LOAD_TOLERANCE:
        return ("omega_nl", f"no-load speed {m.no_load_speed_rad_per_s:.1f} rad/s differs from (V - R I_nl)/k_t = "
                            f"{ideal:.1f} rad/s by {gap:+.1%} (limit {NO_LOAD_TOLERANCE:.0%}): the torque constant "
                            f"is not in the phase-to-phase convention or the speed is not a no-load speed")
    return None


def load_gearbox_csv(path, on_inconsistent: str = "raise", rejected=None) -> dict:
    """Read one MGDB-layout gearbox CSV into ``{key: Gearbox}``.

    Parameters
    ----------
    path : path
        The CSV (columns of MGDB's ``*_gearboxes.csv``).
    on_inconsistent : {"raise", "exclude"}
        As :func:`load_motor_csv`.
    rejected : list, optional
        Receives the reasons of excluded records.

    Raises
    ------
    CatalogueError
        Naming the file, line and field.
    """
    if on_inconsistent not in ("raise", "exclude"):
        raise ValueError(f"on_inconsistent must be 'raise' or 'exclude', got {on_inconsistent!r}")
    path = Path(path)
    out: dict = {}
    for line, row in _rows(path, _GEARBOX_COLUMNS):
        where = f"{path.name}:{line}"
        key = _text(where, "key", row["key"])
        if key in out:
            raise CatalogueError(f"{where} field 'key': duplicate key {key!r} (first at {out[key].source})")
        eff = _num(where, "efficiency", row["efficiency"])
        stages = _num(where, "stages", row["stages"], positive=True)
        if math.isfinite(stages) and stages != round(stages):
            raise CatalogueError(f"{where} field 'stages': not a whole number: {row['stages']!r}")
        inertia = _num(where, "inertia", row["inertia"], required=True)
        g = Gearbox(key=key, manufacturer=_text(where, "manufacturer", row["manufacturer"]),
                    part_id=_text(where, "ID", row["ID"]), gear_type=_text(where, "type", row["type"]),
                    stages=int(stages) if math.isfinite(stages) else None, ratio=_num(where, "ratio", row["ratio"], required=True, positive=True),
                    mass_kg=_num(where, "mass", row["mass"]), input_inertia_kg_m2=inertia,
                    inertia_published=inertia > 0, efficiency=eff,
                    max_continuous_torque_nm=_num(where, "max_cont_torque", row["max_cont_torque"], positive=True,
                                                  missing=math.inf),
                    max_intermittent_torque_nm=_num(where, "max_int_torque", row["max_int_torque"], positive=True,
                                                    missing=math.inf),
                    source=where)
        problem = None
        if not (eff > 0 and eff <= 1) and not math.isnan(eff):
            problem = ("efficiency", f"must be in (0, 1], got {eff!r}")
        elif g.max_intermittent_torque_nm < g.max_continuous_torque_nm:
            problem = ("max_int_torque", f"intermittent output torque {g.max_intermittent_torque_nm!r} N·m is below "
                                         f"the continuous {g.max_continuous_torque_nm!r} N·m")
        if problem is not None:
            if on_inconsistent == "raise":
                raise CatalogueError(f"{where} field {problem[0]!r}: {problem[1]}")
            if rejected is not None:
                rejected.append(f"{where} field {problem[0]!r}: {problem[1]}")
            continue
        out[key] = g
    return out


def _relative(path: Path) -> str:
    try:
        return path.resolve().relative_to((catalogues_dir() / "mgdb").resolve()).as_posix()
    except ValueError:
        return ""


def load_catalogue(manufacturers=("Maxon", "Faulhaber"), *, folder=None, user_folder=None,
                   on_inconsistent: str = "exclude", verify: bool = True) -> Catalogue:
    """The shipped MGDB catalogues of some manufacturers, plus a user's own folder, with every check run.

    Parameters
    ----------
    manufacturers : sequence of str, default ("Maxon", "Faulhaber")
        Folders of ``data/catalogues/mgdb`` (``"Maxon"``, ``"Faulhaber"``, ``"Allied_Motion"``,
        ``"Tmotor"``, ``"Custom"``). Motors without a compatibility file (Allied Motion, T-motor G,
        the U8) have no gearbox pairs.
    folder : path, optional
        Another MGDB-layout folder instead of the shipped one (its files must carry the convention
        columns, or be laid out as the shipped one).
    user_folder : path, optional
        A user's own ``*_motors.csv`` / ``*_gearboxes.csv`` / ``*_compatibility.csv`` files (MGDB
        layout plus the columns ``resistance_convention``, ``inertia_convention``, ``record_level``).
    on_inconsistent : {"exclude", "raise"}, default "exclude"
        Inconsistent records are set aside in the catalogue's ``rejected`` list, or refused.
    verify : bool, default True
        Check the shipped files against ``manifest.json`` first.

    Returns
    -------
    Catalogue
    """
    if isinstance(manufacturers, str):
        manufacturers = (manufacturers,)
    base = (catalogues_dir() / "mgdb") if folder is None else Path(folder)
    if verify and folder is None:
        verify_manifest()
    known = [d.name for d in base.iterdir() if d.is_dir()] if base.is_dir() else []
    bad = [m for m in manufacturers if m not in known]
    if bad or not manufacturers:
        raise ValueError(f"manufacturers: unknown {bad!r}; the catalogue has {sorted(known)}")
    dirs = [base / m for m in manufacturers] + ([Path(user_folder)] if user_folder is not None else [])
    if user_folder is not None and not Path(user_folder).is_dir():
        raise FileNotFoundError(f"user_folder {str(user_folder)!r} is not a folder")
    motors, gearboxes, rejected = {}, {}, []
    all_m, all_g = set(), set()
    for d in dirs:
        for f in sorted(d.glob("*_motors.csv")):
            all_m.update(_raw_keys(f))
            got = load_motor_csv(f, on_inconsistent=on_inconsistent, rejected=rejected)
            dup = set(got) & set(motors)
            if dup:
                raise CatalogueError(f"{f.name}: motor key(s) {sorted(dup)[:3]} already defined in another file")
            motors.update(got)
        for f in sorted(d.glob("*_gearboxes.csv")):
            all_g.update(_raw_keys(f))
            got = load_gearbox_csv(f, on_inconsistent=on_inconsistent, rejected=rejected)
            dup = set(got) & set(gearboxes)
            if dup:
                raise CatalogueError(f"{f.name}: gearbox key(s) {sorted(dup)[:3]} already defined in another file")
            gearboxes.update(got)
    from .compatibility import load_compatibility_csv

    pairs, listed = [], {}
    for d in dirs:
        for f in sorted(d.glob("*_compatibility.csv")):
            got, n = load_compatibility_csv(f, motors, gearboxes, all_m, all_g)
            pairs.extend(got)
            listed[f.name] = n
    return Catalogue(motors, gearboxes, pairs, rejected, listed)


def _raw_keys(path: Path) -> dict:
    """Every key of a CSV's first column (for compatibility entries naming records set aside)."""
    with open(path, encoding="utf-8-sig", newline="") as fh:
        rows = list(csv.reader(fh))
    return {r[0].strip(): None for r in rows[1:] if r and r[0].strip()}

