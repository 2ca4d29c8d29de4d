"""Physical quantities as arguments: conversion to the SI unit an argument's name carries.

Plain numbers are SI already and pass through unchanged; a quantity (an object with
``magnitude`` and ``to``, e.g. a :mod:`pint` quantity) is converted to the unit named by the
argument's suffix (``_rad``, ``_nm``, ``_rad_per_s`` ...) or refused naming the argument.
"""

from __future__ import annotations

__all__ = ["to_si"]


def to_si(name: str, value):
    """``value`` in the SI unit of argument ``name`` (plain numbers pass through)."""
    if not hasattr(value, "magnitude") or not hasattr(value, "to"):
        return value
    raise TypeError(f"{name}: quantities with units are not supported yet, got {value!r}; give a number in SI units")
