"""A catalogue motor's record (:class:`Motor`), its fields, units and checks, and the resistance convention.

The loader and the conversions to the package's parameters are in :mod:`seadesign.motors`,
which re-exports everything here.

Resistance convention
---------------------
See :mod:`seadesign.motors`: :func:`model_resistance_ohm` is the one conversion of a
published winding resistance to the model's :math:`R_m`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Optional

from ._checks import MAX_MAGNITUDE, as_float, as_positive
from .parameters import RPM_TO_RAD_PER_S

__all__ = ["Motor", "MotorCatalogueError", "model_resistance_ohm", "KT_KV_TOLERANCE", "NO_LOAD_SPEED_TOLERANCE",
           "TIME_CONSTANT_TOLERANCE", "PUBLISHED_TOLERANCE", "RESISTANCE_CONVENTIONS"]

#: Allowed relative gap between :math:`k_t k_v` and 1 (both SI) [-].
KT_KV_TOLERANCE = 0.05
#: Allowed relative gap between the no-load speed and :math:`V k_v` [-] (friction lowers it).
NO_LOAD_SPEED_TOLERANCE = 0.10
#: Allowed relative gap between a published mechanical time constant and :math:`J R / k_t^2` [-].
TIME_CONSTANT_TOLERANCE = 0.05
#: Allowed relative gap between ``value`` and the SI conversion of ``published`` [-].
PUBLISHED_TOLERANCE = 0.005

RESISTANCE_CONVENTIONS = ("phase_to_phase", "per_phase", "q_axis")


class MotorCatalogueError(ValueError):
    """A motor record is malformed or inconsistent; the message names the file, motor and field."""


# SI factor of each accepted published unit, grouped by the field's dimension.
_UNITS: dict[str, dict[str, float]] = {
    "voltage": {"V": 1.0},
    "current": {"A": 1.0, "mA": 1e-3},
    "torque": {"N·m": 1.0, "Nm": 1.0, "mNm": 1e-3, "mN·m": 1e-3},
    "torque_constant": {"N·m/A": 1.0, "Nm/A": 1.0, "mNm/A": 1e-3, "mN·m/A": 1e-3},
    "speed_constant": {"rad/s/V": 1.0, "rpm/V": RPM_TO_RAD_PER_S},
    "speed": {"rad/s": 1.0, "rpm": RPM_TO_RAD_PER_S},
    "resistance": {"Ω": 1.0, "mΩ": 1e-3, "ohm": 1.0},
    "inductance": {"H": 1.0, "mH": 1e-3, "µH": 1e-6},
    "inertia": {"kg·m2": 1.0, "kg·cm2": 1e-4, "gcm2": 1e-7, "g·cm2": 1e-7},
    "viscous": {"N·m·s/rad": 1.0, "mN·m·s/rad": 1e-3},
    "time": {"s": 1.0, "ms": 1e-3},
    "thermal_resistance": {"K/W": 1.0},
    "thermal_capacitance": {"J/K": 1.0, "W·s/K": 1.0},
    "temperature": {"°C": 1.0},
    "mass": {"kg": 1.0, "g": 1e-3},
}

# Numeric fields of a record and their dimension; required ones must be given.
_FIELD_DIMENSION = {
    "nominal_voltage_v": "voltage",
    "torque_constant_nm_per_a": "torque_constant",
    "terminal_resistance_ohm": "resistance",
    "rotor_inertia_kg_m2": "inertia",
    "speed_constant_rad_per_s_per_v": "speed_constant",
    "inductance_h": "inductance",
    "no_load_speed_rad_per_s": "speed",
    "no_load_current_a": "current",
    "viscous_nm_s_per_rad": "viscous",
    "continuous_current_a": "current",
    "continuous_torque_nm": "torque",
    "peak_current_a": "current",
    "stall_current_a": "current",
    "max_speed_rad_per_s": "speed",
    "mechanical_time_constant_s": "time",
    "thermal_resistance_winding_housing_k_per_w": "thermal_resistance",
    "thermal_resistance_housing_ambient_k_per_w": "thermal_resistance",
    "thermal_time_constant_winding_s": "time",
    "thermal_time_constant_motor_s": "time",
    "thermal_capacitance_winding_j_per_k": "thermal_capacitance",
    "thermal_capacitance_housing_j_per_k": "thermal_capacitance",
    "max_winding_temperature_c": "temperature",
    "mass_kg": "mass",
}
_REQUIRED = ("nominal_voltage_v", "torque_constant_nm_per_a", "terminal_resistance_ohm", "rotor_inertia_kg_m2")
_SIGNED = ("max_winding_temperature_c",)  # a temperature in °C, finite but not necessarily positive


@dataclass(frozen=True)
class Motor:
    """One catalogue motor, every value in SI units with its source.

    Parameters
    ----------
    name : str
        Catalogue key (the file's ``name``).
    manufacturer, model : str
        As the source names them.
    part_number : str or None
        Manufacturer part number, when the source makes it unambiguous.
    resistance_convention : {"phase_to_phase", "per_phase", "q_axis"}
        How ``terminal_resistance_ohm`` is measured (see the module notes).
    nominal_voltage_v : float
        Nominal (or, for Table I, supply) voltage [V].
    torque_constant_nm_per_a : float
        Torque constant :math:`k_t` [N·m/A].
    terminal_resistance_ohm : float
        Winding resistance as published, in ``resistance_convention`` [Ω].
    rotor_inertia_kg_m2 : float
        Rotor inertia [kg·m²].
    speed_constant_rad_per_s_per_v : float, optional
        Speed constant :math:`k_v` [rad/(s·V)].
    inductance_h : float, optional
        Winding inductance, same convention as the resistance [H].
    no_load_speed_rad_per_s, no_load_current_a : float, optional
        No-load point at nominal voltage [rad/s], [A].
    viscous_nm_s_per_rad : float, optional
        Viscous friction when a source gives it directly [N·m·s/rad].
    continuous_current_a, continuous_torque_nm : float, optional
        Maximum continuous current [A] and torque [N·m].
    peak_current_a : float, optional
        Permissible peak current [A].
    stall_current_a : float, optional
        Stall (starting) current at nominal voltage, :math:`V/R` [A]; a characteristic, not a limit.
    max_speed_rad_per_s : float, optional
        Maximum permissible speed [rad/s].
    mechanical_time_constant_s : float, optional
        Published mechanical time constant [s].
    thermal_resistance_winding_housing_k_per_w, thermal_resistance_housing_ambient_k_per_w : float, optional
        Thermal resistances [K/W].
    thermal_time_constant_winding_s, thermal_time_constant_motor_s : float, optional
        Thermal time constants [s].
    thermal_capacitance_winding_j_per_k, thermal_capacitance_housing_j_per_k : float, optional
        Thermal capacitances when a source gives them directly [J/K].
    max_winding_temperature_c : float, optional
        Maximum winding temperature [°C].
    mass_kg : float, optional
        Motor mass [kg].
    sources : mapping
        Source key to citation (title and URL).
    value_sources : mapping
        Field name to source key, for every value given.
    not_published : mapping
        Field name to the reason it is absent, for every optional field not given.
    path : str
        File the record was read from.

    Raises
    ------
    TypeError, ValueError
        On construction, naming the field: a text field that is not a
        non-empty str, an unknown ``resistance_convention``, a numeric field
        that is not a finite positive number (a finite number for
        ``max_winding_temperature_c``; None allowed for the optional ones) or
        above ``seadesign._checks.MAX_MAGNITUDE``, a mapping field that
        is not a mapping.
    """

    name: str
    manufacturer: str
    model: str
    part_number: Optional[str]
    resistance_convention: str
    nominal_voltage_v: float
    torque_constant_nm_per_a: float
    terminal_resistance_ohm: float
    rotor_inertia_kg_m2: float
    speed_constant_rad_per_s_per_v: Optional[float] = None
    inductance_h: Optional[float] = None
    no_load_speed_rad_per_s: Optional[float] = None
    no_load_current_a: Optional[float] = None
    viscous_nm_s_per_rad: Optional[float] = None
    continuous_current_a: Optional[float] = None
    continuous_torque_nm: Optional[float] = None
    peak_current_a: Optional[float] = None
    stall_current_a: Optional[float] = None
    max_speed_rad_per_s: Optional[float] = None
    mechanical_time_constant_s: Optional[float] = None
    thermal_resistance_winding_housing_k_per_w: Optional[float] = None
    thermal_resistance_housing_ambient_k_per_w: Optional[float] = None
    thermal_time_constant_winding_s: Optional[float] = None
    thermal_time_constant_motor_s: Optional[float] = None
    thermal_capacitance_winding_j_per_k: Optional[float] = None
    thermal_capacitance_housing_j_per_k: Optional[float] = None
    max_winding_temperature_c: Optional[float] = None
    mass_kg: Optional[float] = None
    sources: Mapping[str, str] = field(default_factory=dict)
    value_sources: Mapping[str, str] = field(default_factory=dict)
    not_published: Mapping[str, str] = field(default_factory=dict)
    path: str = ""

    def __post_init__(self):
        for fname in ("name", "manufacturer", "model"):
            value = getattr(self, fname)
            if not isinstance(value, str) or not value.strip():
                raise TypeError(f"{fname} must be a non-empty str, got {value!r}")
        if self.part_number is not None and not isinstance(self.part_number, str):
            raise TypeError(f"part_number must be a str or None, got {self.part_number!r}")
        if self.resistance_convention not in RESISTANCE_CONVENTIONS:
            raise ValueError(f"resistance_convention must be one of {RESISTANCE_CONVENTIONS}, "
                             f"got {self.resistance_convention!r}")
        for fname in _FIELD_DIMENSION:
            value = getattr(self, fname)
            if value is None and fname not in _REQUIRED:
                continue
            v = as_float(fname, value) if fname in _SIGNED else as_positive(fname, value)
            if abs(v) > MAX_MAGNITUDE:
                raise ValueError(f"{fname} must be at most {MAX_MAGNITUDE:g} in magnitude, got {v!r}")
            object.__setattr__(self, fname, v)
        for fname in ("sources", "value_sources", "not_published"):
            if not isinstance(getattr(self, fname), Mapping):
                raise TypeError(f"{fname} must be a mapping, got {getattr(self, fname)!r}")
        if not isinstance(self.path, str):
            raise TypeError(f"path must be a str, got {self.path!r}")

    @property
    def model_resistance_ohm(self) -> float:
        """Resistance :math:`R_m` of the package's model, paired with ``torque_constant_nm_per_a`` [Ω]."""
        return model_resistance_ohm(self.terminal_resistance_ohm, self.resistance_convention)

    @property
    def motor_constant_nm_per_sqrt_w(self) -> float:
        """Motor constant :math:`k_m = k_t / \\sqrt{R_m}` [N·m/√W]."""
        return self.torque_constant_nm_per_a / math.sqrt(self.model_resistance_ohm)

    @property
    def viscous_friction_nm_s_per_rad(self) -> Optional[float]:
        """Viscous friction :math:`b_m` [N·m·s/rad]: as given, else derived from the no-load point.

        Derived by Sec. II-A.1, :math:`b_m = k_t i_{nl} / \\dot q_{nl}`; ``None`` when
        neither is available.
        """
        if self.viscous_nm_s_per_rad is not None:
            return self.viscous_nm_s_per_rad
        if self.no_load_current_a is not None and self.no_load_speed_rad_per_s is not None:
            return self.torque_constant_nm_per_a * self.no_load_current_a / self.no_load_speed_rad_per_s
        return None

    def source_of(self, field_name: str) -> str:
        """The citation of one field's value.

        Parameters
        ----------
        field_name : str
            A field given in the record (a key of ``value_sources``).

        Raises
        ------
        MotorCatalogueError
            Naming ``field_name`` and the fields that have a source.
        """
        if not isinstance(field_name, str) or field_name not in self.value_sources:
            raise MotorCatalogueError(f"motor {self.name!r}: field_name {field_name!r} has no value and no source; "
                                      f"fields with a source: {sorted(self.value_sources)}")
        return self.sources[self.value_sources[field_name]]


def model_resistance_ohm(resistance_ohm: float, convention: str) -> float:
    """Convert a published winding resistance to the model's :math:`R_m` (the one conversion).

    Parameters
    ----------
    resistance_ohm : float
        Resistance as published [Ω].
    convention : {"phase_to_phase", "per_phase", "q_axis"}
        ``phase_to_phase`` is used as is (DC-equivalent model with a catalogue torque
        constant), ``per_phase`` is doubled (wye winding, :math:`R_{pp} = 2R_{ph}`),
        ``q_axis`` is used as is with the q-axis torque constant of the same source.

    Returns
    -------
    float
        :math:`R_m` [Ω].
    """
    r = as_positive("resistance_ohm", resistance_ohm)
    if convention == "phase_to_phase" or convention == "q_axis":
        return r
    if convention == "per_phase":
        return 2.0 * r
    raise ValueError(f"resistance_convention must be one of {RESISTANCE_CONVENTIONS}, got {convention!r}")
