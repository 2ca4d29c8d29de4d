"""Kill tests for the survivors of ``make mutation`` on ``seadesign/_checks.py`` (see mutation/RESULTS.md).

Every expected value and message is written out here by hand from the module's contract (the argument's name
first, the offending value shown, ``repr`` cut to 80 characters); nothing is computed by ``_checks.py``.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from seadesign import _checks as c


def _exact(text):
    return "^" + re.escape(text) + "$"


# --------------------------------------------------------------------------- as_float
@pytest.mark.parametrize("value, want", [(1.5, 1.5), (-0.0, 0.0), (3, 3.0), (np.float32(0.25), 0.25),
                                         (np.int64(-7), -7.0), (np.array(2.5), 2.5), (np.array(4), 4.0)])
def test_as_float_accepts(value, want):
    out = c.as_float("x", value)
    assert type(out) is float and out == want


@pytest.mark.parametrize("value, kind, shown", [
    (True, "bool", "True"), ("1.0", "str", "'1.0'"), (None, "NoneType", "None"), (1j, "complex", "1j"),
    (np.array([1.0]), "ndarray", "array([1.])"), (np.array(True), "ndarray", "array(True)"),
    (np.array("a"), "ndarray", "array('a', dtype='<U1')"),
])
def test_as_float_refuses_a_non_real(value, kind, shown):
    with pytest.raises(TypeError, match=_exact(f"gain must be a real number, got {kind} {shown}")):
        c.as_float("gain", value)


@pytest.mark.parametrize("value, shown", [(float("nan"), "nan"), (float("inf"), "inf"), (-np.inf, "-inf"),
                                          (np.float64("nan"), "nan"), (np.array(np.inf), "inf")])
def test_as_float_refuses_a_non_finite(value, shown):
    with pytest.raises(ValueError, match=_exact(f"gain must be finite, got {shown}")):
        c.as_float("gain", value)


def test_show_cuts_at_80_characters():
    s = "a" * 78  # repr has 80 characters: shown whole
    with pytest.raises(TypeError, match=_exact(f"g must be a real number, got str '{s}'")):
        c.as_float("g", s)
    s = "a" * 79  # repr has 81: the first 77 and "..."
    with pytest.raises(TypeError, match=_exact("g must be a real number, got str '" + "a" * 76 + "...")):
        c.as_float("g", s)


# --------------------------------------------------------------------------- as_bounded, as_positive, as_nonnegative
def test_as_bounded():
    assert c.as_bounded("b", 1e100) == 1e100 and c.as_bounded("b", -1e100) == -1e100
    assert c.MAX_MAGNITUDE == 1e100
    above = float(np.nextafter(-1e100, -np.inf))  # one ulp beyond the bound
    with pytest.raises(ValueError, match=_exact("b must be at most 1e+100 in magnitude (its products in the model "
                                                f"would overflow), got {above!r}")):
        c.as_bounded("b", above)
    assert c.as_bounded("b", 2.0, max_abs=2.0) == 2.0
    with pytest.raises(ValueError, match=_exact("b must be at most 2 in magnitude (its products in the model "
                                                "would overflow), got 2.5")):
        c.as_bounded("b", 2.5, max_abs=2.0)
    with pytest.raises(ValueError, match=_exact("b must be finite, got nan")):
        c.as_bounded("b", float("nan"))


def test_as_positive_and_as_nonnegative():
    assert c.as_positive("p", 5e-324) == 5e-324
    for v in (0.0, -0.0, -1.0):
        with pytest.raises(ValueError, match=_exact(f"p must be positive, got {float(v)!r}")):
            c.as_positive("p", v)
    assert c.as_nonnegative("n", 0.0) == 0.0 and c.as_nonnegative("n", -0.0) == 0.0
    with pytest.raises(ValueError, match=_exact("n must be non-negative, got -5e-324")):
        c.as_nonnegative("n", -5e-324)
    with pytest.raises(TypeError, match=_exact("p must be a real number, got str 'x'")):
        c.as_positive("p", "x")
    with pytest.raises(TypeError, match=_exact("n must be a real number, got str 'x'")):
        c.as_nonnegative("n", "x")


# --------------------------------------------------------------------------- as_int, as_bool
def test_as_int():
    assert c.as_int("i", 3) == 3 and type(c.as_int("i", np.int64(4))) is int and c.as_int("i", np.int64(4)) == 4
    assert c.as_int("i", 2, minimum=2) == 2 and c.as_int("i", np.int32(2), minimum=2) == 2
    assert c.as_int("i", -9) == -9
    with pytest.raises(ValueError, match=_exact("i must be >= 2, got 1")):
        c.as_int("i", 1, minimum=2)
    with pytest.raises(ValueError, match=_exact("i must be >= 0, got -1")):
        c.as_int("i", np.int8(-1), minimum=0)
    for v, shown in ((True, "bool True"), (2.0, "float 2.0"), ("3", "str '3'"), (None, "NoneType None")):
        with pytest.raises(TypeError, match=_exact(f"i must be an integer, got {shown}")):
            c.as_int("i", v)


def test_as_bool():
    assert c.as_bool("f", True) is True and c.as_bool("f", False) is False
    assert c.as_bool("f", np.bool_(True)) is True and c.as_bool("f", np.bool_(False)) is False
    for v, shown in ((1, "int 1"), ("True", "str 'True'"), (None, "NoneType None")):
        with pytest.raises(TypeError, match=_exact(f"f must be True or False, got {shown}")):
            c.as_bool("f", v)


# --------------------------------------------------------------------------- as_array
def test_as_array_accepts_and_freezes():
    src = [1, 2.5, -3]
    arr = c.as_array("a", src)
    assert arr.dtype == np.float64 and arr.tolist() == [1.0, 2.5, -3.0] and not arr.flags.writeable
    orig = np.array([1.0, 2.0])
    arr = c.as_array("a", orig)
    assert orig.flags.writeable  # the caller's array is copied, not frozen
    orig[0] = 9.0
    assert arr.tolist() == [1.0, 2.0]
    two = c.as_array("m", [[1, 2], [3, 4]], ndim=2, min_length=2)
    assert two.shape == (2, 2)
    obj = c.as_array("o", np.array([1, 2.0, np.float32(3)], dtype=object))
    assert obj.tolist() == [1.0, 2.0, 3.0]
    assert c.as_array("e", [], min_length=0).shape == (0,)
    assert c.as_array("n", [np.nan, 1.0], finite=False)[1] == 1.0
    assert c.as_array("x", [1e100, -1e100], max_abs=1e100).tolist() == [1e100, -1e100]
    assert c.as_array("x", [], min_length=0, max_abs=1.0).size == 0


@pytest.mark.parametrize("value, text", [
    ("12", "a must be an array of numbers, got str '12'"),
    (b"12", "a must be an array of numbers, got bytes b'12'"),
    (None, "a must be an array of numbers, got NoneType None"),
    ([1 + 2j], "a must be an array of real numbers, got a complex array [(1+2j)]"),
    ([True, False], "a must be an array of real numbers, got a boolean array [True, False]"),
    (np.array(["x"]), "a must be an array of real numbers, got a string array array(['x'], dtype='<U1')"),
    (np.array([b"x"]), "a must be an array of real numbers, got a bytes array array([b'x'], dtype='|S1')"),
    (np.array([1.0, "x"], dtype=object), "a must be an array of real numbers, got a object array "
                                         "array([1.0, 'x'], dtype=object)"),
    (np.array([1.0, True], dtype=object), "a must be an array of real numbers, got a object array "
                                          "array([1.0, True], dtype=object)"),
    (np.array([1.0, np.bool_(True)], dtype=object), "a must be an array of real numbers, got a object array "
                                                    "array([1.0, np.True_], dtype=object)"),
])
def test_as_array_refuses_non_numbers(value, text):
    with pytest.raises(TypeError, match=_exact(text)):
        c.as_array("a", value)


def test_as_array_ragged_and_unconvertible():
    with pytest.raises(ValueError, match=r"^a must be a rectangular array of numbers \(every row the same length\), "
                                         r"got \[\[1, 2\], \[3\]\] \(.*inhomogeneous.*\)$"):
        c.as_array("a", [[1, 2], [3]], ndim=2)
    with pytest.raises(TypeError, match=_exact("a must be an array of real numbers, got a object array {1: 2}")):
        c.as_array("a", {1: 2})


def test_as_array_shape_length_finite_and_magnitude():
    with pytest.raises(ValueError, match=_exact("a must be 1-dimensional, got shape ()")):
        c.as_array("a", 3.0)
    with pytest.raises(ValueError, match=_exact("a must be 2-dimensional, got shape (3,)")):
        c.as_array("a", [1, 2, 3], ndim=2)
    with pytest.raises(ValueError, match=_exact("a needs at least 1 samples, got 0")):
        c.as_array("a", [])
    with pytest.raises(ValueError, match=_exact("a needs at least 3 samples, got 2")):
        c.as_array("a", [[1, 2, 3], [4, 5, 6]], ndim=2, min_length=3)
    assert c.as_array("a", [1, 2, 3], min_length=3).size == 3
    with pytest.raises(ValueError, match=r"^a must be finite; 2 non-finite value\(s\), first at index 1: (np\.float64\()?inf\)?$"):
        c.as_array("a", [0.0, np.inf, 2.0, np.nan])
    with pytest.raises(ValueError, match=r"^a must be finite; 1 non-finite value\(s\), first at index 3: (np\.float64\()?nan\)?$"):
        c.as_array("a", [[0.0, 1.0], [2.0, np.nan]], ndim=2)
    with pytest.raises(ValueError, match=r"^a has a value of magnitude above 2 at index 2: (np\.float64\()?-3\.0\)? "
                                         r"\(its products in the model would overflow\)$"):
        c.as_array("a", [[1.0, 2.5], [-3.0, 0.0]], ndim=2, max_abs=2.0)
    with pytest.raises(ValueError, match=r"^a has a value of magnitude above 1e\+100 at index 0: (np\.float64\()?2e\+100\)? "
                                         r"\(its products in the model would overflow\)$"):
        c.as_array("a", [2e100], max_abs=c.MAX_MAGNITUDE)


# --------------------------------------------------------------------------- same_length
def test_same_length():
    assert c.same_length(a=np.zeros(3), b=[1, 2, 3]) == 3
    assert c.same_length(a=np.zeros(4)) == 4
    with pytest.raises(ValueError, match=_exact("arrays must have the same length, got a=3, b=2, d=3")):
        c.same_length(a=np.zeros(3), b=np.zeros(2), d=np.zeros(3))
