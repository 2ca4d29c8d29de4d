"""The one-dimensional kernels of the exact designs, against answers worked out by hand."""

import numpy as np
import pytest

from seadesign.design.intervals import abs_affine_interval, feasible_set, in_set, minimize_pieces, quadratic_sublevel

INF = np.inf


def test_abs_affine_interval_by_hand():
    lo, hi = abs_affine_interval(np.array([1.0, 0.0, 3.0, 0.5]), np.array([2.0, -1.0, 0.0, 0.0]), 2.0)
    # |1 + 2a| <= 2: a in [-1.5, 0.5]; |−a| <= 2: [-2, 2]; |3| > 2: empty; |0.5| <= 2: everything
    np.testing.assert_allclose(lo, [-1.5, -2.0, INF, -INF])
    np.testing.assert_allclose(hi, [0.5, 2.0, -INF, INF])


def test_feasible_set_keeps_isolated_points_and_clips_to_bounds():
    lo, hi = feasible_set(np.array([-INF, 1.0, 3.0]), np.array([1.0, INF, 4.0]), 0.0, 10.0)
    np.testing.assert_array_equal(lo, [1.0])  # the open intervals leave the single point 1 between them
    np.testing.assert_array_equal(hi, [1.0])
    lo, hi = feasible_set(np.array([2.0, 2.5]), np.array([3.0, 5.0]), 0.0, 10.0)
    np.testing.assert_array_equal(lo, [0.0, 5.0])
    np.testing.assert_array_equal(hi, [2.0, 10.0])
    lo, hi = feasible_set(np.array([-INF]), np.array([INF]), 0.0, 10.0)
    assert lo.size == 0 and hi.size == 0
    assert list(in_set(np.array([0.0, 2.0, 2.1, 7.0]), np.array([0.0, 5.0]), np.array([2.0, 10.0]))) == [
        True, True, False, True]


def test_quadratic_sublevel_by_hand():
    # (a - 1)(a - 3) = a² - 4a + 3 <= 0 on [1, 3]; a² + 1 <= 0 nowhere; 2a - 4 <= 0 for a <= 2; 0 <= -1 nowhere
    lo, hi = quadratic_sublevel(np.array([1.0, 1.0, 0.0, 0.0]), np.array([-4.0, 0.0, 2.0, 0.0]),
                                np.array([3.0, 1.0, -4.0, 1.0]), 0.0)
    np.testing.assert_allclose(lo, [1.0, INF, -INF, INF])
    np.testing.assert_allclose(hi, [3.0, -INF, 2.0, -INF])


def test_minimize_pieces_takes_a_point_state_only_where_it_is_isolated():
    # one breakpoint at 1: state 0 below (a² - 4a), state 1 above (a² - 4a + 0.5), at the point state 2 (a² - 4a - 5)
    breaks = np.array([1.0])
    a1, a0 = np.array([-4.0, -4.0, -4.0]), np.array([0.0, 0.5, -5.0])

    def state_of_point(x):
        return np.where(x == 1.0, 2, np.searchsorted(breaks, x, side="left"))

    # on [0, 10] the vertex a = 2 lies in state 1 (value -3.5; state 0 reaches only -3 as a -> 1); the point
    # state at 1 (value -8) is a rounding artefact of a breakpoint and is not taken while an interval is feasible
    x, v, k = minimize_pieces(breaks, state_of_point, 1.0, a1, a0, np.array([0.0]), np.array([10.0]))
    assert (x, v, k) == (2.0, -3.5, 1)
    # only the isolated point 1 is feasible: then its own state counts
    x, v, k = minimize_pieces(breaks, state_of_point, 1.0, a1, a0, np.array([1.0]), np.array([1.0]))
    assert (x, v, k) == (1.0, -8.0, 2)
    # a sublevel limit a <= 1.5 in every state: the optimum moves to its end
    sub = [(0.0, np.ones(3), np.full(3, -1.5), 0.0)]
    x, v, k = minimize_pieces(breaks, state_of_point, 1.0, a1, a0, np.array([0.0]), np.array([10.0]), sub)
    assert x == pytest.approx(1.5) and v == pytest.approx(1.5 ** 2 - 6.0 + 0.5)  # -3.25 < -3, state 0's infimum
    # where state 0 is cheaper (a larger state-1 offset) its infimum at the open end 1 is approached from below
    a0_high = np.array([0.0, 2.0, -5.0])
    x, v, k = minimize_pieces(breaks, state_of_point, 1.0, a1, a0_high, np.array([0.0]), np.array([10.0]))
    assert k == 0 and 1.0 - 1e-9 < x < 1.0 and v == pytest.approx(-3.0)


def test_convex_scalar_min_brackets_a_minimiser_beyond_the_first_doubling():
    """The open-ended search: where f(2h) >= f(h) the convex minimiser can lie in (h, 2h), not only below h."""
    from seadesign.design.exact import convex_scalar_min

    # the first bracket end is 10 x kink_scale = 1; the minimiser 1.5 lies between it and its double
    assert convex_scalar_min(lambda a: (a - 1.5) ** 2, 0.0, INF, 0.1) == pytest.approx(1.5, rel=1e-9)
    assert convex_scalar_min(lambda a: (a - 0.5) ** 2, 0.0, INF, 0.1) == pytest.approx(0.5, rel=1e-9)
