"""Parameter records of the SEA: actuator (motor, transmission, limits) and thermal.

Both records are frozen dataclasses validated on construction; the paper's
Table I is available as a named preset (:meth:`ActuatorParams.table_i`,
:meth:`ThermalParams.table_i`).

References
----------
.. [1] E. Bolívar-Nieto, G. C. Thomas, E. Rouse, R. D. Gregg, "Convex
   optimization for spring design in series elastic actuators: from theory
   to practice", IROS 2021 (the paper this project reproduces), Table I.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ._checks import MAX_MAGNITUDE, as_float, as_positive

__all__ = ["ActuatorParams", "ThermalParams", "viscous_from_no_load", "load_actuators", "read_mapping_file",
           "load_json_file", "load_yaml_text", "DuplicateKeyError", "RPM_TO_RAD_PER_S"]

#: One revolution per minute in rad/s.
RPM_TO_RAD_PER_S = 2.0 * math.pi / 60.0


class _Record:
    """Shared behaviour of the frozen parameter records.

    Every field is checked on construction: positive and finite, except the
    fields a subclass lists in ``_NONNEGATIVE`` (finite, >= 0) or ``_LOWER``
    (finite, above a lower bound); at most ``seadesign._checks.MAX_MAGNITUDE``
    in magnitude, and a positive field at least its reciprocal (the model
    divides by them).
    """

    _NONNEGATIVE: tuple = ()
    _LOWER: dict = {}

    def __post_init__(self):
        for field in dataclasses.fields(self):
            name, value = field.name, getattr(self, field.name)
            if name in self._NONNEGATIVE:
                checked = as_float(name, value)
                if checked < 0:
                    raise ValueError(f"{name} must be non-negative, got {checked!r}")
            elif name in self._LOWER:
                checked = as_float(name, value)
                if checked < self._LOWER[name]:
                    raise ValueError(f"{name} must be at least {self._LOWER[name]}, got {checked!r}")
            else:
                checked = as_positive(name, value)
                if checked < 1.0 / MAX_MAGNITUDE:
                    raise ValueError(f"{name} must be at least {1.0 / MAX_MAGNITUDE:g} (the model divides by it), "
                                     f"got {checked!r}")
            if abs(checked) > MAX_MAGNITUDE:
                raise ValueError(f"{name} must be at most {MAX_MAGNITUDE:g} in magnitude, got {checked!r}")
            object.__setattr__(self, name, checked)

    def replace(self, **changes):
        """Return a copy with some fields changed (validated again)."""
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise TypeError(f"unknown {type(self).__name__} field(s): {sorted(unknown)}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """The fields as a plain dictionary (for manifests and notebooks)."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class ActuatorParams(_Record):
    """Electromechanical parameters of an SEA's motor and transmission.

    Parameters
    ----------
    torque_constant_nm_per_a : float
        Motor torque constant :math:`k_t` (q-axis) [N·m/A].
    resistance_ohm : float
        Winding (terminal) resistance :math:`R_m` at ambient temperature [Ω].
    inertia_kg_m2 : float
        Rotor plus transmission inertia :math:`I_m`, motor side [kg·m²].
    viscous_nm_s_per_rad : float
        Lumped motor and transmission viscous friction :math:`b_m`, motor side [N·m·s/rad].
    coulomb_nm : float
        Coulomb friction of the transmission :math:`\\mu_t`, motor side [N·m]. Zero
        is allowed (a frictionless transmission).
    gear_ratio : float
        Reduction ratio :math:`r` of the transmission [-].
    max_velocity_rad_per_s : float
        Maximum motor velocity :math:`\\dot q_{max}` [rad/s].
    continuous_torque_nm : float
        Continuous motor torque rating [N·m].
    voltage_v : float
        Supply voltage [V].
    gear_efficiency : float, default 1
        Constant efficiency :math:`\\eta` of the transmission, in (0, 1] [-]: the motor
        sees the load torque as :math:`\\tau_l/(r\\eta)` in eq. 1 (in either direction of the
        power flow). Affine in the compliance, so the convex program is unchanged.
    gear_load_coulomb_fraction : float, default 0
        Load-dependent Coulomb friction of the transmission :math:`c_l` [-], a fraction of
        the transmitted torque: eq. 1's Coulomb term becomes
        :math:`(\\mu_t + c_l|\\tau_l|/r)\\,\\mathrm{sign}(\\dot q_m)`. With
        :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency` ``(eta, direction_dependent=True)`` it makes the
        direction-dependent efficiency exact (see there).

    Notes
    -----
    The motor constant is :math:`k_m = k_t R_m^{-1/2}` (Sec. II-A.1); it sets
    the heat dissipated for a given torque, :math:`P = \\tau_m^2 / k_m^2`.
    """

    torque_constant_nm_per_a: float
    resistance_ohm: float
    inertia_kg_m2: float
    viscous_nm_s_per_rad: float
    coulomb_nm: float
    gear_ratio: float
    max_velocity_rad_per_s: float
    continuous_torque_nm: float
    voltage_v: float
    gear_efficiency: float = 1.0
    gear_load_coulomb_fraction: float = 0.0

    _NONNEGATIVE = ("coulomb_nm", "viscous_nm_s_per_rad", "gear_load_coulomb_fraction")

    def __post_init__(self):
        super().__post_init__()
        if self.gear_efficiency > 1.0:
            raise ValueError(f"gear_efficiency must be in (0, 1], got {self.gear_efficiency!r}")
        from .plausibility import check_actuator

        check_actuator(self, stacklevel=4)  # fields that look like unit mistakes ("k_t = 140: mN·m/A?") warn

    def with_gear_efficiency(self, efficiency: float, direction_dependent: bool = False) -> "ActuatorParams":
        r"""A copy with a transmission efficiency :math:`\eta` [-], constant or direction-dependent.

        Parameters
        ----------
        efficiency : float
            :math:`\eta` in (0, 1].
        direction_dependent : bool, default False
            ``False``: the constant model, ``gear_efficiency = η`` (the motor sees
            :math:`\tau_l/(r\eta)` always). ``True``: :math:`\eta` when the motor drives
            the load (power through the gear :math:`-\tau_l\dot q_m/r > 0`) and :math:`1/\eta`
            when the load back-drives it, i.e. the gear torque on the motor side is
            :math:`-\tau_l/(r\eta)` driving and :math:`-\eta\tau_l/r` back-driven.

        Notes
        -----
        The direction-dependent gear torque is, exactly wherever :math:`\dot q_m \ne 0`,

        .. math:: -\frac{\tau_l}{r}\eta^{-s} = -\frac{\tau_l}{r\bar\eta}
                  + c_l\frac{|\tau_l|}{r}\mathrm{sign}(\dot q_m),\qquad
                  \frac1{\bar\eta} = \frac12\Big(\eta + \frac1\eta\Big),\quad
                  c_l = \frac12\Big(\frac1\eta - \eta\Big),

        with :math:`s = \mathrm{sign}(-\tau_l\dot q_m)` (+1 driving, -1 back-driven): a constant
        efficiency :math:`\bar\eta` plus a Coulomb friction proportional to the transmitted
        torque. So it is returned as ``gear_efficiency = η̄`` and
        ``gear_load_coulomb_fraction = c_l``; eq. 1 (:func:`seadesign.model.eq1_torque_nm`) then
        gives the exact torque, eq. 8 the exact energy, and eq. 9 its convex approximation with a
        per-sample Coulomb friction :math:`\mu_i = \mu_t + c_l|\tau_{l,i}|/r`. At
        :math:`\dot q_m = 0` the sign is 0 and the gear torque is :math:`-\tau_l/(r\bar\eta)`,
        between the two directions (the paper's :math:`\mathrm{sign}(0) = 0`).
        """
        from ._checks import as_bool

        eta = as_positive("efficiency", efficiency)
        if eta > 1.0:
            raise ValueError(f"efficiency must be in (0, 1], got {eta!r}")
        if not as_bool("direction_dependent", direction_dependent):
            return self.replace(gear_efficiency=eta, gear_load_coulomb_fraction=0.0)
        return self.replace(gear_efficiency=min(1.0, 2.0 * eta / (1.0 + eta * eta)),
                            gear_load_coulomb_fraction=0.5 * (1.0 / eta - eta))

    @property
    def motor_constant_nm_per_sqrt_w(self) -> float:
        """Motor constant :math:`k_m = k_t/\\sqrt{R_m}` [N·m/√W]."""
        return self.torque_constant_nm_per_a / math.sqrt(self.resistance_ohm)

    @classmethod
    def table_i(cls) -> "ActuatorParams":
        """The SEA of the paper's Table I (U8-KV100 motor, 50:1 planetary gear).

        Inertia 1.2 kg·cm² = 1.2e-4 kg·m², viscous friction 3.61 mN·m·s/rad,
        Coulomb friction 0.036 N·m, maximum velocity 2455 rpm, 36 V supply.
        """
        return cls(
            torque_constant_nm_per_a=0.14,
            resistance_ohm=0.279,
            inertia_kg_m2=1.2e-4,
            viscous_nm_s_per_rad=3.61e-3,
            coulomb_nm=0.036,
            gear_ratio=50.0,
            max_velocity_rad_per_s=2455.0 * RPM_TO_RAD_PER_S,
            continuous_torque_nm=1.1,
            voltage_v=36.0,
        )

    @classmethod
    def preset(cls, name: str) -> "ActuatorParams":
        """A named preset; ``"table_i"`` is the paper's SEA.

        Parameters
        ----------
        name : str
            Preset name; ``"table_i"`` (Table I of the paper) is the only one.
        """
        presets = {"table_i": cls.table_i}
        if name not in presets:
            raise ValueError(f"actuator preset must be one of {sorted(presets)}, got {name!r}")
        return presets[name]()


@dataclass(frozen=True)
class ThermalParams(_Record):
    """Two-node thermal network of the motor winding (eq. 6, Fig. 2).

    Parameters
    ----------
    r_wh_k_per_w : float
        Thermal resistance winding to housing :math:`R_{wh}` [K/W].
    r_ha_k_per_w : float
        Thermal resistance housing to ambient :math:`R_{ha}` [K/W].
    c_wa_j_per_k : float
        Thermal capacitance winding to ambient :math:`C_{wa}` [J/K] (= W·s/K).
    c_ha_j_per_k : float
        Thermal capacitance housing to ambient :math:`C_{ha}` [J/K].
    copper_coefficient_per_k : float, default 0.00393
        Temperature coefficient of resistance of copper :math:`\\alpha_{Cu}` [1/K].
    ambient_temperature_c : float, default 25.0
        Ambient temperature :math:`T_a` [°C]. The paper does not state it.
    """

    r_wh_k_per_w: float
    r_ha_k_per_w: float
    c_wa_j_per_k: float
    c_ha_j_per_k: float
    copper_coefficient_per_k: float = 0.00393
    ambient_temperature_c: float = 25.0

    _NONNEGATIVE = ("copper_coefficient_per_k",)
    _LOWER = {"ambient_temperature_c": -273.15}

    @classmethod
    def table_i(cls) -> "ThermalParams":
        """Thermal parameters of Table I: 1.1 K/W, 3.5 K/W, 36 J/K, 104 J/K."""
        return cls(r_wh_k_per_w=1.1, r_ha_k_per_w=3.5, c_wa_j_per_k=36.0, c_ha_j_per_k=104.0)


def viscous_from_no_load(torque_constant_nm_per_a, no_load_current_a, no_load_speed_rad_per_s) -> float:
    """Viscous friction coefficient from the no-load point (Sec. II-A.1).

    Parameters
    ----------
    torque_constant_nm_per_a : float
        Torque constant :math:`k_t` [N·m/A].
    no_load_current_a : float
        No-load current :math:`i_{m,nl}` [A].
    no_load_speed_rad_per_s : float
        No-load speed :math:`\\dot q_{m,nl}` [rad/s].

    Returns
    -------
    float
        :math:`b_m = k_t i_{m,nl} / \\dot q_{m,nl}` [N·m·s/rad].
    """
    kt = as_positive("torque_constant_nm_per_a", torque_constant_nm_per_a)
    i_nl = as_positive("no_load_current_a", no_load_current_a)
    w_nl = as_positive("no_load_speed_rad_per_s", no_load_speed_rad_per_s)
    b = kt * i_nl / w_nl  # Python floats: an overflow gives inf, refused below
    if not 0.0 < b <= MAX_MAGNITUDE:
        raise ValueError(f"torque_constant_nm_per_a={kt!r} × no_load_current_a={i_nl!r} / "
                         f"no_load_speed_rad_per_s={w_nl!r} is {b!r}, outside (0, {MAX_MAGNITUDE:g}]")
    return b


class DuplicateKeyError(ValueError):
    """A YAML or JSON mapping names the same key twice (the second would silently replace the first).

    Attributes
    ----------
    key : object
        The repeated key.
    line : int or None
        1-based line of its second occurrence (None when it cannot be located).
    """

    def __init__(self, key, line, message: str | None = None):
        self.key, self.line = key, line
        super().__init__(message or f"duplicate key {key!r}" + (f" at line {line}" if line else ""))


def _yaml_loader():
    """A safe YAML loader that reads ``1e-4`` (no dot) as a float, as YAML 1.2 does, and refuses duplicate keys."""
    import re

    import yaml

    from collections.abc import Hashable

    class Loader(yaml.SafeLoader):
        def construct_mapping(self, node, deep=False):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                if not isinstance(key, Hashable):
                    continue  # an unhashable key: the base constructor below refuses it with its own message
                if key in seen:
                    raise DuplicateKeyError(key, key_node.start_mark.line + 1)
                seen.add(key)
            return super().construct_mapping(node, deep=deep)

    Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"),
    )
    return Loader


def _json_no_duplicates(text: str):
    """``json.loads`` that raises :class:`DuplicateKeyError` (with the line) for a key repeated in one object."""
    import json
    import re

    def pairs(items):
        out = {}
        for k, v in items:
            if k in out:
                hits = [m.start() for m in re.finditer(re.escape(json.dumps(k)) + r"\s*:", text)]
                line = text.count("\n", 0, hits[1]) + 1 if len(hits) > 1 else None
                raise DuplicateKeyError(k, line)
            out[k] = v
        return out

    return json.loads(text, object_pairs_hook=pairs)


def _read_text(p, what: str) -> str:
    """A file's UTF-8 text (a BOM is dropped), or an error naming the file."""
    if not p.is_file():
        raise FileNotFoundError(f"{what} {str(p)!r} does not exist or is not a file")
    try:
        return p.read_text(encoding="utf-8-sig")
    except (UnicodeDecodeError, OSError) as exc:
        raise ValueError(f"{p}: the {what} cannot be read as UTF-8 text ({exc})") from None


def load_json_file(path, what: str = "JSON file"):
    """Parse a JSON file; every error names the file (and the line).

    Parameters
    ----------
    path : path
        The file.
    what : str
        How the file is named in error messages.

    Returns
    -------
    object
        The parsed document.

    Raises
    ------
    FileNotFoundError
        The file does not exist (or is not a file).
    ValueError
        The file is not UTF-8, not valid JSON, or repeats a key of one object
        (:class:`DuplicateKeyError`); the message names the file and the line.
    """
    import json
    from pathlib import Path

    p = Path(path)
    text = _read_text(p, what)
    try:
        return _json_no_duplicates(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{p}, line {exc.lineno}: the {what} is not valid JSON ({exc.msg})") from None
    except DuplicateKeyError as exc:
        where = f", line {exc.line}" if exc.line else ""
        raise DuplicateKeyError(exc.key, exc.line, f"{p}{where}: the {what} repeats the key {exc.key!r}") from None


def load_yaml_text(text: str, path, what: str = "YAML file"):
    """Parse YAML text read from ``path``; every error names the file and the line.

    The loader is safe, reads ``1e-4`` as a float (YAML 1.2) and refuses a key
    repeated in one mapping.

    Parameters
    ----------
    text : str
        The file's text.
    path : path
        The file, for messages.
    what : str
        How the file is named in error messages.

    Raises
    ------
    ValueError
        Not valid YAML, or a repeated key (:class:`DuplicateKeyError`).
    """
    import yaml

    try:
        return yaml.load(text, Loader=_yaml_loader())
    except DuplicateKeyError as exc:
        where = f", line {exc.line}" if exc.line else ""
        raise DuplicateKeyError(exc.key, exc.line, f"{path}{where}: the {what} repeats the key {exc.key!r}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        where = f", line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ValueError(f"{path}{where}: the {what} is not valid YAML ({problem})") from None


def read_mapping_file(path, what: str = "parameter file"):
    """Read a YAML or JSON file that must hold a mapping; return ``(Path, dict)``.

    Parameters
    ----------
    path : path
        ``.json`` is read as JSON, anything else as YAML.
    what : str
        How the file is named in error messages.
    """
    from pathlib import Path

    p = Path(path)
    if p.suffix.lower() == ".json":
        data = load_json_file(p, what)
    else:
        data = load_yaml_text(_read_text(p, what), p, what)
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise ValueError(f"{p}: the {what} must hold a mapping of names to values, got {type(data).__name__}")
    return p, data


def load_actuators(path) -> dict:
    """Read several motors from a YAML or JSON file into ``{name: ActuatorParams}``.

    Parameters
    ----------
    path : path
        A mapping of motor names to either the name of a preset (``"table_i"``)
        or a mapping of :class:`ActuatorParams` fields; a mapping may start from a
        preset with ``preset: table_i`` and override some fields::

            table_i: table_i
            bigger_motor: {preset: table_i, torque_constant_nm_per_a: 0.2, resistance_ohm: 0.4}

    Raises
    ------
    ValueError
        Naming the motor and the field when a value is missing, unknown or invalid.
    """
    p, raw = read_mapping_file(path, what="motor file")
    out = {}
    for name, spec in raw.items():
        try:
            if isinstance(spec, str):
                out[str(name)] = ActuatorParams.preset(spec)
                continue
            if not isinstance(spec, dict):
                raise ValueError(f"expected a preset name or a mapping, got {spec!r}")
            spec = dict(spec)
            base = spec.pop("preset", None)
            if base is not None:
                out[str(name)] = ActuatorParams.preset(base).replace(**spec)
            else:
                out[str(name)] = ActuatorParams(**spec)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{p.name}: motor {name!r}: {exc}") from None
    return out
