"""Input validation shared by every public function of :mod:`seadesign`.

Every check raises :class:`TypeError` or :class:`ValueError` whose message
starts with the argument's name and shows the offending value, so that a
designer's script fails at the line that passed the bad value, never later
with a bare numpy traceback or a silent NaN.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .units import to_si

__all__ = [
    "as_float",
    "as_bounded",
    "as_positive",
    "as_nonnegative",
    "as_array",
    "as_int",
    "same_length",
    "as_bool",
    "MAX_MAGNITUDE",
]

#: Largest magnitude accepted for physical samples and parameters: squares and
#: products of such values in eqs. 1–9 stay far from float overflow (1e308).
MAX_MAGNITUDE = 1e100


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def as_float(name: str, value) -> float:
    """Return ``value`` as a finite float or raise naming ``name``."""
    if type(value) is float and math.isfinite(value):  # the common case, without the ABC checks below
        return value
    value = to_si(name, value)
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        if isinstance(value, np.ndarray) and value.ndim == 0 and np.issubdtype(value.dtype, np.number):
            value = value.item()
        else:
            raise TypeError(f"{name} must be a real number, got {type(value).__name__} {_show(value)}")
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def as_bounded(name: str, value, max_abs: float = MAX_MAGNITUDE) -> float:
    """:func:`as_float` with ``|value| <= max_abs``."""
    value = as_float(name, value)
    if abs(value) > max_abs:
        raise ValueError(f"{name} must be at most {max_abs:g} in magnitude (its products in the model would "
                         f"overflow), got {value!r}")
    return value


def as_positive(name: str, value) -> float:
    """Return ``value`` as a finite float > 0 or raise naming ``name``."""
    value = as_float(name, value)
    if value <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return value


def as_nonnegative(name: str, value) -> float:
    """Return ``value`` as a finite float >= 0 or raise naming ``name``."""
    value = as_float(name, value)
    if value < 0.0:
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return value


def as_int(name: str, value, minimum: int | None = None) -> int:
    """Return ``value`` as an int (no bools, no fractional floats)."""
    if type(value) is int and (minimum is None or value >= minimum):
        return value
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__} {_show(value)}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return value


def as_bool(name: str, value) -> bool:
    """Return ``value`` as a bool; only ``True``/``False`` (or numpy bools) are accepted, never strings."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise TypeError(f"{name} must be True or False, got {type(value).__name__} {_show(value)}")


def as_array(name: str, value, *, ndim: int = 1, min_length: int = 1, finite: bool = True,
             max_abs: float | None = None) -> np.ndarray:
    """Return ``value`` as a read-only float array, checked for shape and finiteness.

    Complex, boolean, string and object values are refused (never silently
    converted); ``max_abs`` bounds the magnitude (e.g. ``MAX_MAGNITUDE``).
    """
    value = to_si(name, value)
    if isinstance(value, (str, bytes)) or value is None:
        raise TypeError(f"{name} must be an array of numbers, got {type(value).__name__} {_show(value)}")
    try:
        probe = np.asarray(value) if not isinstance(value, np.ndarray) else value
    except ValueError as exc:  # a ragged nesting: numpy's "inhomogeneous shape" would not name the argument
        raise ValueError(f"{name} must be a rectangular array of numbers (every row the same length), got "
                         f"{_show(value)} ({exc})") from None
    if probe.dtype.kind in "cbUSO" and not (probe.dtype.kind == "O" and _all_real(probe)):
        kind = {"c": "complex", "b": "boolean", "U": "string", "S": "bytes", "O": "object"}[probe.dtype.kind]
        raise TypeError(f"{name} must be an array of real numbers, got a {kind} array {_show(value)}")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an array of numbers, got {_show(value)} ({exc})") from None
    if arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if arr.shape[0] < min_length:
        raise ValueError(f"{name} needs at least {min_length} samples, got {arr.shape[0]}")
    if finite and not np.all(np.isfinite(arr)):
        bad = np.flatnonzero(~np.isfinite(arr.ravel()))
        raise ValueError(
            f"{name} must be finite; {bad.size} non-finite value(s), first at index {int(bad[0])}: "
            f"{arr.ravel()[bad[0]]!r}"
        )
    if max_abs is not None and arr.size and np.max(np.abs(arr)) > max_abs:
        i = int(np.argmax(np.abs(arr.ravel())))
        raise ValueError(f"{name} has a value of magnitude above {max_abs:g} at index {i}: {arr.ravel()[i]!r} "
                         "(its products in the model would overflow)")
    arr.setflags(write=False)
    return arr


def _all_real(arr: np.ndarray) -> bool:
    return all(isinstance(v, (numbers.Real, np.floating, np.integer)) and not isinstance(v, (bool, np.bool_))
               for v in arr.ravel())


def same_length(**arrays: np.ndarray) -> int:
    """Check that every named array has the same length; return it."""
    lengths = {name: len(a) for name, a in arrays.items()}
    if len(set(lengths.values())) > 1:
        shown = ", ".join(f"{k}={v}" for k, v in lengths.items())
        raise ValueError(f"arrays must have the same length, got {shown}")
    return next(iter(lengths.values()))
