"""Physical quantities as arguments: conversion to the SI unit an argument's name carries.

Every public argument of :mod:`seadesign` names its unit in its suffix (``max_elongation_rad``,
``torque_constant_nm_per_a``, ``ambient_temperature_c`` ...). Plain numbers are SI already and
pass through unchanged; a quantity (a :mod:`pint` quantity, or any object with ``magnitude`` and
``to``) is converted to the unit the suffix names, or refused with :class:`UnitError` naming the
argument when its dimension is wrong (a length for an angle, a torque for a torque constant ...)::

    >>> import pint, math
    >>> ureg = pint.UnitRegistry()
    >>> round(to_si("max_elongation_rad", ureg.Quantity(15, "deg")), 4)
    0.2618
    >>> round(to_si("max_velocity_rad_per_s", ureg.Quantity(2455, "rpm")), 1)
    257.1
    >>> to_si("torque_constant_nm_per_a", ureg.Quantity(140, "mN*m/A"))
    0.14

:mod:`pint` is imported only when a quantity is met (the core does not pay for it otherwise).
Temperatures (``_c``) are an offset unit: ``Quantity(300, "K")`` is 26.85 °C; a temperature
*difference* (``delta_degC``) is refused for an absolute temperature.
"""

from __future__ import annotations

import re

__all__ = ["to_si", "unit_of", "quantity", "UnitError", "SUFFIX_UNITS"]

#: The unit of each argument-name suffix (pint syntax), longest suffixes first when matching.
SUFFIX_UNITS = {
    "_rad_per_s2": "rad/s**2",
    "_rad_per_s": "rad/s",
    "_rad_per_nm": "rad/(N*m)",
    "_mrad_per_nm": "mrad/(N*m)",
    "_nm_per_rad": "N*m/rad",
    "_nm_s_per_rad": "N*m*s/rad",
    "_nm_per_sqrt_w": "N*m/W**0.5",
    "_nm_per_a": "N*m/A",
    "_nm_per_kg": "N*m/kg",
    "_nm_per_s2": "N*m/s**2",
    "_nm_per_s": "N*m/s",
    "_nm": "N*m",
    "_rad": "rad",
    "_mrad": "mrad",
    "_deg": "deg",
    "_rpm": "rpm",
    "_v_per_rad_per_s": "V/(rad/s)",
    "_k_per_w": "K/W",
    "_j_per_k": "J/K",
    "_per_k": "1/K",
    "_kg_m2": "kg*m**2",
    "_kg": "kg",
    "_ohm": "ohm",
    "_a2": "A**2",
    "_a": "A",
    "_v": "V",
    "_h": "H",
    "_hz": "Hz",
    "_ms": "ms",
    "_s": "s",
    "_w": "W",
    "_j": "J",
    "_k": "K",
    "_c": "degC",
    "_m": "m",
}
_ORDERED = sorted(SUFFIX_UNITS, key=len, reverse=True)
_NAME = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[[^\]]*\]\s*)*$")


class UnitError(ValueError):
    """A quantity whose dimension does not fit the argument it was given for (the message names both)."""


def unit_of(name: str) -> str | None:
    """The unit (pint syntax) that argument ``name`` carries in its suffix, or None.

    ``name`` may be indexed (``"starts[0]"``) or prefixed (``"thermal.r_wh_k_per_w"``): its last
    identifier counts.

    Parameters
    ----------
    name : str
        An argument name.
    """
    m = _NAME.search(str(name))
    ident = m.group(1).lower() if m else str(name).lower()
    ident = ident.rsplit(".", 1)[-1]
    for suffix in _ORDERED:
        if ident.endswith(suffix) and len(ident) > len(suffix):
            return SUFFIX_UNITS[suffix]
    return None


def _is_quantity(value) -> bool:
    return hasattr(value, "magnitude") and hasattr(value, "to") and hasattr(value, "units")


def to_si(name: str, value):
    """``value`` in the SI unit of argument ``name`` (plain numbers and arrays pass through).

    Parameters
    ----------
    name : str
        The argument's name; its suffix names the unit (:data:`SUFFIX_UNITS`).
    value : object
        A number, an array, a quantity (scalar or array), or a list or tuple of quantities.

    Returns
    -------
    object
        ``value`` unchanged when it is not a quantity; otherwise its magnitude in the argument's
        unit (a float or an ndarray).

    Raises
    ------
    UnitError
        The quantity's dimension does not fit the argument's unit, or the argument's name carries
        no unit and the quantity is not dimensionless.
    """
    if not _is_quantity(value):
        if isinstance(value, (list, tuple)) and value and all(_is_quantity(v) for v in value):
            return [to_si(f"{name}[{k}]", v) for k, v in enumerate(value)]
        return value
    unit = unit_of(name)
    target = unit or "dimensionless"
    try:
        out = value.to(target).magnitude
    except Exception as exc:  # pint's DimensionalityError, OffsetUnitCalculusError, UndefinedUnitError ...
        kind = type(exc).__name__
        if unit is None:
            raise UnitError(f"{name} carries no unit in its name (a plain number is expected), got the quantity "
                            f"{value!r} ({kind})") from None
        have = _dimensionality(value)
        raise UnitError(f"{name} must be in {unit} (or a unit of the same dimension), got {value!r} of dimension "
                        f"{have} ({kind}: {exc})") from None
    if unit == "degC" and "delta" in str(getattr(value, "units", "")):
        raise UnitError(f"{name} is an absolute temperature [°C], got the temperature difference {value!r}")
    if hasattr(out, "shape") and getattr(out, "shape", ()) == ():
        out = out.item() if hasattr(out, "item") else out
    if isinstance(out, int) and not isinstance(out, bool):
        out = float(out)
    return out


def _dimensionality(value) -> str:
    try:
        return str(value.dimensionality)
    except Exception:  # noqa: BLE001 - a foreign quantity type
        return "unknown"


_REGISTRY = None


def quantity(text, unit: str | None = None):
    """A :mod:`pint` quantity from text (``"15 deg"``) or a number and a unit, in pint's application registry.

    Parameters
    ----------
    text : str or float
        ``"15 deg"``, ``"140 mN*m/A"``, or a number (with ``unit``).
    unit : str, optional
        The unit of a number.

    Raises
    ------
    UnitError
        The text is not a number with a known unit.
    """
    import pint

    ureg = pint.get_application_registry()
    try:
        if unit is not None:
            return ureg.Quantity(text, unit)
        if not isinstance(text, str):
            raise TypeError(f"expected text such as '15 deg', got {type(text).__name__}")
        q = ureg.Quantity(text)
    except Exception as exc:  # noqa: BLE001 - pint raises many kinds
        raise UnitError(f"{text!r} is not a number with a known unit ({type(exc).__name__}: {exc})") from None
    return q
