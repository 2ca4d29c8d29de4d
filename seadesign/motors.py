"""A catalogue of real brushless motors, read from ``data/motors/*.yaml``, and their SEA parameters.

Each YAML file holds one motor. Every value carries the number as the source prints it
(``published``, with its unit), its SI value (``value``), and the key of its source;
the loader checks that the two agree, so a unit slip is caught where it was typed.
Every field of a record (:class:`~seadesign.motor_records.Motor`) that it does not give must be
listed under ``not_published`` with the reason, so a missing value is always stated, never silent.

**Resistance convention.** The package's model (Sec. II-A.1) is a DC-equivalent motor:
:math:`\\tau_m = k_t i_m`, :math:`v = R_m i_m + k_t \\dot q_m`, heat :math:`i_m^2 R_m`. Its torque constant and
resistance must form a *power-consistent* pair. The conversion is done once, in
:func:`~seadesign.motor_records.model_resistance_ohm`:

* ``phase_to_phase`` (maxon and most catalogues): :math:`R_m = R_{pp}`. Catalogue torque
  constants are DC-equivalent (:math:`k_t k_n \\approx 1` in SI), and with them the
  resistance that gives the copper loss :math:`i^2 R` is the terminal (phase-to-phase)
  resistance. For a sinusoidal wye winding this pair has the same motor constant as
  field-oriented control: with flux linkage :math:`\\lambda` and :math:`p` pole pairs,
  :math:`k_t = \\sqrt 3\\, p\\lambda` and :math:`R_{pp} = 2R_{ph}` give
  :math:`k_m^2 = \\tfrac32 (p\\lambda)^2 / R_{ph}`, as does the amplitude-invariant q-axis
  model, whose torque :math:`\\tfrac32 p\\lambda i_q` and loss :math:`\\tfrac32 i_q^2 R_{ph}`.
* ``per_phase`` (wye): :math:`R_m = 2 R_{ph}`, the same model.
* ``q_axis`` (the paper's Table I): used as given, with the q-axis torque constant of the same source.

Note that :math:`R_q = R_{ph} = R_{pp}/2` is the q-axis resistance of the amplitude-invariant
voltage equation, but with it the loss is :math:`\\tfrac32 i_q^2 R_q`, not :math:`i_q^2 R_q`;
pairing a catalogue :math:`k_t` with :math:`R_{pp}/2` would halve the predicted heat.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Optional

from ._checks import MAX_MAGNITUDE, as_float, as_nonnegative, as_positive
from .motor_records import (_FIELD_DIMENSION, _REQUIRED, _SIGNED, _UNITS, KT_KV_TOLERANCE, NO_LOAD_SPEED_TOLERANCE,
                            PUBLISHED_TOLERANCE, RESISTANCE_CONVENTIONS, TIME_CONSTANT_TOLERANCE, Motor,
                            MotorCatalogueError, model_resistance_ohm)
from .parameters import ActuatorParams, DuplicateKeyError, ThermalParams, _yaml_loader

__all__ = [
    "Motor",
    "MissingThermalDataError",
    "MissingMotorDataError",
    "MotorCatalogueError",
    "catalogue_dir",
    "load_catalogue",
    "load_motor_file",
    "motor",
    "model_resistance_ohm",
    "actuator_from_motor",
    "thermal_from_motor",
    "KT_KV_TOLERANCE",
    "NO_LOAD_SPEED_TOLERANCE",
    "TIME_CONSTANT_TOLERANCE",
    "PUBLISHED_TOLERANCE",
]


class MissingThermalDataError(ValueError):
    """A motor record lacks the fields of a thermal model (:func:`thermal_from_motor`).

    A subclass of :class:`ValueError` of its own, so that a caller reporting "no thermal
    data" as NaN catches only this, never a malformed argument such as a NaN ambient.
    """


class MissingMotorDataError(ValueError):
    """A motor record lacks a field the actuator model needs (:func:`actuator_from_motor`).

    Its own subclass of :class:`ValueError`, so that a sweep over a catalogue reports such a motor
    as not modelled (with this message) while a malformed argument still raises.
    """


# --------------------------------------------------------------------------- loading

_NUMBER_UNIT = re.compile(r"^\s*([-+]?\d+(?:[ ,]?\d{3})*(?:\.\d+)?(?:[eE][-+]?\d+)?)\s*(\S.*?)\s*$")


def _parse_published(text: str) -> tuple[float, str]:
    m = _NUMBER_UNIT.match(str(text))
    if not m:
        raise ValueError(f"published value {text!r} is not '<number> <unit>'")
    return float(m.group(1).replace(" ", "").replace(",", "")), m.group(2)


def _line_index(path: Path, text: str) -> dict:
    """Line numbers (1-based) of each motor's keys, from the YAML node tree."""
    import yaml

    lines: dict = {}
    root = yaml.compose(text, Loader=yaml.SafeLoader)
    if not isinstance(root, yaml.MappingNode):
        return lines
    for key, val in root.value:
        lines[(key.value,)] = key.start_mark.line + 1
        if key.value == "values" and isinstance(val, yaml.MappingNode):
            for k2, _ in val.value:
                lines[("values", k2.value)] = k2.start_mark.line + 1
    return lines


def load_motor_file(path) -> Motor:
    """Read and check one motor file.

    Parameters
    ----------
    path : path
        A YAML file with ``name``, ``manufacturer``, ``model``, ``resistance_convention``,
        ``sources``, ``values`` and ``not_published`` (see ``data/motors/README.md``).

    Returns
    -------
    Motor

    Raises
    ------
    MotorCatalogueError
        Naming the file (and line), the motor and the field: malformed YAML, a missing,
        unknown, non-positive, non-finite or wrongly-united value, a value without a
        source, an optional field neither given nor listed as not published, or a failed
        consistency check (:math:`k_t k_v \\approx 1`, no-load speed :math:`\\approx V k_v`,
        mechanical time constant :math:`\\approx J R / k_t^2`).
    """
    import yaml

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"motor file {str(p)!r} does not exist or is not a file")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise MotorCatalogueError(f"{p.name}: not UTF-8 text ({exc})") from None
    try:
        raw = yaml.load(text, Loader=_yaml_loader())
        lines = _line_index(p, text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{p.name}, line {mark.line + 1}" if mark is not None else p.name
        raise MotorCatalogueError(f"{where}: malformed YAML: {getattr(exc, 'problem', exc)}") from None
    except DuplicateKeyError as exc:
        raise MotorCatalogueError(f"{p.name}, line {exc.line}: malformed YAML: the key {exc.key!r} is repeated") \
            from None
    name = raw.get("name", p.stem) if isinstance(raw, dict) else p.stem

    def fail(msg, field_name=None):
        # the field's own line; for a value field that is absent, the line of ``values``
        line = lines.get(("values", field_name)) or lines.get((field_name,))
        if line is None and field_name in _FIELD_DIMENSION:
            line = lines.get(("values",))
        where = f"{p.name}, line {line}" if line else p.name
        what = f"motor {name!r}" + (f", field {field_name!r}" if field_name else "")
        raise MotorCatalogueError(f"{where}: {what}: {msg}")

    if not isinstance(raw, dict):
        fail("the file must hold a mapping")
    for key in ("name", "manufacturer", "model", "resistance_convention", "sources", "values"):
        if key not in raw:
            fail("is missing", key)
    unknown = set(raw) - {"name", "manufacturer", "model", "part_number", "part_number_note",
                          "resistance_convention", "sources", "values", "not_published"}
    if unknown:
        fail(f"unknown key(s) {sorted(unknown)}")
    for key in ("name", "manufacturer", "model", "part_number"):
        # text fields are checked, never coerced: ``name: null`` would become 'None', a list its repr
        if key == "part_number" and raw.get(key) is None:
            continue
        if not isinstance(raw[key], str) or not raw[key].strip():
            fail(f"must be a non-empty text, got {type(raw[key]).__name__} {raw[key]!r:.60}", key)
    if not isinstance(raw["resistance_convention"], str) or raw["resistance_convention"] not in RESISTANCE_CONVENTIONS:
        fail(f"must be one of {RESISTANCE_CONVENTIONS}, got {raw['resistance_convention']!r}",
             "resistance_convention")
    sources = raw["sources"]
    if not isinstance(sources, dict) or not sources:
        fail("must be a non-empty mapping of source keys to citations", "sources")
    citations = {}
    for skey, cite in sources.items():
        if isinstance(cite, dict):
            if not cite.get("title") or not cite.get("url"):
                fail(f"source {skey!r} needs a title and a url", "sources")
            citations[str(skey)] = f"{' '.join(str(cite['title']).split())} <{cite['url']}>"
        elif isinstance(cite, str) and cite.strip():
            citations[str(skey)] = cite
        else:
            fail(f"source {skey!r} must be a citation", "sources")

    values = raw["values"]
    if not isinstance(values, dict):
        fail("must be a mapping of field names to values", "values")
    not_published = raw.get("not_published") or {}
    if not isinstance(not_published, dict):
        fail("must be a mapping of field names to reasons", "not_published")

    kwargs: dict = {}
    value_sources: dict = {}
    for fname, spec in values.items():
        if fname not in _FIELD_DIMENSION:
            fail(f"unknown field; known fields are {sorted(_FIELD_DIMENSION)}", fname)
        if not isinstance(spec, dict) or "value" not in spec:
            fail("must be a mapping with 'value', 'published' and 'source'", fname)
        for k in ("published", "source"):
            if k not in spec:
                fail(f"has no {k!r}", fname)
        if str(spec["source"]) not in citations:
            fail(f"source {spec['source']!r} is not among the record's sources {sorted(citations)}", fname)
        try:
            v = as_float(fname, spec["value"]) if fname in _SIGNED else as_positive(fname, spec["value"])
        except (TypeError, ValueError) as exc:
            fail(str(exc).removeprefix(f"{fname} "), fname)
        if abs(v) > MAX_MAGNITUDE:
            fail(f"value {v!r} is above {MAX_MAGNITUDE:g} in magnitude (its products in the model would overflow)",
                 fname)
        try:
            number, unit = _parse_published(spec["published"])
        except ValueError as exc:
            fail(str(exc), fname)
        dim = _FIELD_DIMENSION[fname]
        if unit not in _UNITS[dim]:
            fail(f"published unit {unit!r} is not a {dim} unit (accepted: {sorted(_UNITS[dim])})", fname)
        si = number * _UNITS[dim][unit]
        if not math.isclose(v, si, rel_tol=PUBLISHED_TOLERANCE, abs_tol=0.0):
            fail(f"value {v!r} (SI) does not match published {spec['published']!r} = {si!r} (SI)", fname)
        kwargs[fname] = v
        value_sources[fname] = str(spec["source"])

    for fname in _REQUIRED:
        if fname not in kwargs:
            fail("is required and missing", fname)
    for fname in _FIELD_DIMENSION:
        if fname in kwargs and fname in not_published:
            fail("is both given and listed as not published", fname)
        if fname not in kwargs and fname not in not_published:
            fail("is neither given nor listed under not_published (say why it is absent)", fname)
    for fname in not_published:
        if fname not in _FIELD_DIMENSION:
            fail("unknown field listed under not_published", fname)

    for fname, reason in not_published.items():
        if not isinstance(reason, str) or not reason.strip():
            fail(f"the reason it is not published must be a non-empty text, got {reason!r:.60}", fname)
    try:
        m = Motor(
            name=raw["name"], manufacturer=raw["manufacturer"], model=raw["model"],
            part_number=raw.get("part_number"),
            resistance_convention=raw["resistance_convention"], sources=citations,
            value_sources=value_sources, not_published=dict(not_published),
            path=str(p), **kwargs,
        )
    except (TypeError, ValueError) as exc:  # a backstop: every field was checked above, with its line
        fail(str(exc))
    _check_consistency(m, fail)
    return m


def _check_consistency(m: Motor, fail) -> None:
    kt, kv = m.torque_constant_nm_per_a, m.speed_constant_rad_per_s_per_v
    if kv is not None:
        prod = kt * kv
        if abs(prod - 1.0) > KT_KV_TOLERANCE:
            fail(f"torque constant x speed constant = {prod:.4f}, not 1 within {KT_KV_TOLERANCE:.0%} "
                 f"(kt = {kt} N·m/A, kv = {kv} rad/(s·V))", "speed_constant_rad_per_s_per_v")
        if m.no_load_speed_rad_per_s is not None:
            ideal = m.nominal_voltage_v * kv
            gap = m.no_load_speed_rad_per_s / ideal - 1.0
            if abs(gap) > NO_LOAD_SPEED_TOLERANCE:
                fail(f"no-load speed {m.no_load_speed_rad_per_s:.1f} rad/s differs from voltage x speed "
                     f"constant = {ideal:.1f} rad/s by {gap:+.1%} (limit {NO_LOAD_SPEED_TOLERANCE:.0%})",
                     "no_load_speed_rad_per_s")
    if m.mechanical_time_constant_s is not None:
        tau = m.rotor_inertia_kg_m2 * m.model_resistance_ohm / kt**2
        gap = tau / m.mechanical_time_constant_s - 1.0
        if abs(gap) > TIME_CONSTANT_TOLERANCE:
            fail(f"J R / kt^2 = {tau * 1e3:.3f} ms differs from the published mechanical time constant "
                 f"{m.mechanical_time_constant_s * 1e3:.3f} ms by {gap:+.1%}", "mechanical_time_constant_s")


def catalogue_dir() -> Path:
    """The folder of the shipped catalogue, ``data/motors/`` (in the checkout or the installed package data)."""
    from .data import data_path

    return Path(data_path("motors"))


def load_catalogue(path=None) -> dict[str, Motor]:
    """Read every motor of a folder (or one file) into ``{name: Motor}``.

    Parameters
    ----------
    path : path, optional
        A folder of ``*.yaml`` files or one file; default :func:`catalogue_dir`.

    Raises
    ------
    MotorCatalogueError
        On the first bad record (see :func:`load_motor_file`) or a name used twice.
    FileNotFoundError
        When the path does not exist or holds no YAML file.
    """
    p = catalogue_dir() if path is None else Path(path)
    if not p.exists():
        raise FileNotFoundError(f"motor catalogue {str(p)!r} does not exist")
    files = [p] if p.is_file() else sorted(p.glob("*.yaml"))
    if not files:
        raise FileNotFoundError(f"motor catalogue {str(p)!r} holds no .yaml file")
    out: dict[str, Motor] = {}
    for f in files:
        m = load_motor_file(f)
        if m.name in out:
            raise MotorCatalogueError(f"{f.name}: motor {m.name!r} is already defined in {Path(out[m.name].path).name}")
        out[m.name] = m
    return out


def motor(name: str) -> Motor:
    """One motor of the shipped catalogue.

    Parameters
    ----------
    name : str
        The motor's catalogue key, e.g. ``"tmotor_u8_kv100_table_i"``.

    Raises
    ------
    ValueError
        Listing the catalogue's names when ``name`` is not one of them.
    """
    cat = load_catalogue()
    if name not in cat:
        raise ValueError(f"unknown motor {name!r}; the catalogue has {sorted(cat)}")
    return cat[name]


# --------------------------------------------------------------------------- conversions

def _check_motor(m) -> None:
    """Raise ``TypeError`` naming ``m`` when it is not a :class:`Motor`."""
    if not isinstance(m, Motor):
        raise TypeError(f"m must be a Motor (seadesign.motors.motor(name)), got {type(m).__name__} {m!r:.80}")


def actuator_from_motor(m: Motor, gear_ratio: float, *, coulomb_friction_nm: float,
                        transmission_inertia_kg_m2: float = 0.0,
                        transmission_viscous_nm_s_per_rad: float = 0.0,
                        max_velocity_rad_per_s=None, voltage_v: Optional[float] = None) -> ActuatorParams:
    """Build :class:`~seadesign.parameters.ActuatorParams` from a catalogue motor and a transmission.

    Parameters
    ----------
    m : Motor
        The motor.
    gear_ratio : float
        Reduction ratio :math:`r` [-].
    coulomb_friction_nm : float
        Transmission Coulomb friction :math:`\\mu_t`, motor side [N·m] (no default: it is the
        transmission's, not the motor's).
    transmission_inertia_kg_m2 : float, default 0
        Transmission inertia reflected to the motor [kg·m²], added to the rotor's.
    transmission_viscous_nm_s_per_rad : float, default 0
        Transmission viscous friction, motor side [N·m·s/rad], added to the motor's.
    max_velocity_rad_per_s : float or "no_load", optional
        Velocity limit [rad/s]; default the motor's maximum speed. ``"no_load"`` uses the
        no-load speed at nominal voltage instead.
    voltage_v : float, optional
        Supply voltage [V]; default the motor's nominal voltage.

    Returns
    -------
    ActuatorParams
        With :math:`k_t`, :math:`R_m` = :attr:`~seadesign.motor_records.Motor.model_resistance_ohm`, :math:`I_m` = rotor +
        transmission, :math:`b_m` = the motor's (given, or :math:`k_t i_{nl}/\\dot q_{nl}`) +
        transmission's, and the motor's continuous torque.

    Raises
    ------
    ValueError
        Naming the motor and the missing field when viscous friction, the velocity limit
        or the continuous torque cannot be had from the record.
    """
    _check_motor(m)
    r = as_positive("gear_ratio", gear_ratio)
    mu = as_nonnegative("coulomb_friction_nm", coulomb_friction_nm)
    j_t = as_nonnegative("transmission_inertia_kg_m2", transmission_inertia_kg_m2)
    b_t = as_nonnegative("transmission_viscous_nm_s_per_rad", transmission_viscous_nm_s_per_rad)
    b_m = m.viscous_friction_nm_s_per_rad
    if b_m is None:
        raise MissingMotorDataError(f"motor {m.name!r}: no viscous friction: needs viscous_nm_s_per_rad, or "
                         f"no_load_current_a and no_load_speed_rad_per_s")
    if max_velocity_rad_per_s is None:
        if m.max_speed_rad_per_s is None:
            raise MissingMotorDataError(f"motor {m.name!r}: max_speed_rad_per_s is not published "
                             f"({m.not_published.get('max_speed_rad_per_s', '')}); pass "
                             f"max_velocity_rad_per_s (a number, or 'no_load')")
        w_max = m.max_speed_rad_per_s
    elif isinstance(max_velocity_rad_per_s, str):
        if max_velocity_rad_per_s != "no_load":
            raise ValueError(f"max_velocity_rad_per_s must be a number or 'no_load', got {max_velocity_rad_per_s!r}")
        if m.no_load_speed_rad_per_s is None:
            raise MissingMotorDataError(f"motor {m.name!r}: no_load_speed_rad_per_s is not published")
        w_max = m.no_load_speed_rad_per_s
    else:
        w_max = as_positive("max_velocity_rad_per_s", max_velocity_rad_per_s)
    if m.continuous_torque_nm is None:
        raise ValueError(f"motor {m.name!r}: continuous_torque_nm is not published")
    return ActuatorParams(
        torque_constant_nm_per_a=m.torque_constant_nm_per_a,
        resistance_ohm=m.model_resistance_ohm,
        inertia_kg_m2=m.rotor_inertia_kg_m2 + j_t,
        viscous_nm_s_per_rad=b_m + b_t,
        coulomb_nm=mu,
        gear_ratio=r,
        max_velocity_rad_per_s=w_max,
        continuous_torque_nm=m.continuous_torque_nm,
        voltage_v=m.nominal_voltage_v if voltage_v is None else as_positive("voltage_v", voltage_v),
    )


def thermal_from_motor(m: Motor, *, ambient_temperature_c: float = 25.0,
                       copper_coefficient_per_k: float = 0.00393) -> ThermalParams:
    """Build the two-node :class:`~seadesign.parameters.ThermalParams` (eq. 6) from a motor.

    Thermal resistances are taken as published. Capacitances are taken as published when
    the source gives them (Table I); otherwise they are **derived** from the time
    constants, :math:`C_w = \\tau_w / R_{wh}` and :math:`C_h = \\tau_m / R_{ha}` (the usual
    reading of maxon's "thermal time constant winding" and "motor", which neglects the
    coupling of the two nodes).

    Parameters
    ----------
    m : Motor
    ambient_temperature_c : float, default 25
        Ambient temperature [°C].
    copper_coefficient_per_k : float, default 0.00393
        :math:`\\alpha_{Cu}` [1/K].

    Raises
    ------
    MissingThermalDataError
        (a ``ValueError``) Naming the motor and every missing field.
    ValueError
        Naming ``ambient_temperature_c`` (finite, not below absolute zero) or
        ``copper_coefficient_per_k`` (finite, non-negative).
    """
    _check_motor(m)
    ambient = as_float("ambient_temperature_c", ambient_temperature_c)
    alpha_cu = as_nonnegative("copper_coefficient_per_k", copper_coefficient_per_k)
    r_wh = m.thermal_resistance_winding_housing_k_per_w
    r_ha = m.thermal_resistance_housing_ambient_k_per_w
    missing = [n for n, v in (("thermal_resistance_winding_housing_k_per_w", r_wh),
                              ("thermal_resistance_housing_ambient_k_per_w", r_ha)) if v is None]
    c_w = m.thermal_capacitance_winding_j_per_k
    if c_w is None:
        if m.thermal_time_constant_winding_s is None:
            missing.append("thermal_capacitance_winding_j_per_k or thermal_time_constant_winding_s")
        elif r_wh is not None:
            c_w = m.thermal_time_constant_winding_s / r_wh
    c_h = m.thermal_capacitance_housing_j_per_k
    if c_h is None:
        if m.thermal_time_constant_motor_s is None:
            missing.append("thermal_capacitance_housing_j_per_k or thermal_time_constant_motor_s")
        elif r_ha is not None:
            c_h = m.thermal_time_constant_motor_s / r_ha
    if missing:
        raise MissingThermalDataError(f"motor {m.name!r}: no thermal model: missing {', '.join(missing)}")
    return ThermalParams(r_wh_k_per_w=r_wh, r_ha_k_per_w=r_ha, c_wa_j_per_k=c_w, c_ha_j_per_k=c_h,
                         copper_coefficient_per_k=alpha_cu, ambient_temperature_c=ambient)
