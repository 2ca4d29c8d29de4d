"""Kill tests for ``seadesign/design/intervals.py`` (mutmut 3.8.1, issue 21): hand-computed intervals and grids.

Every expected answer is worked out in the comments or by a brute-force numpy grid written here; no
expected value calls the kernels under test.
"""

from __future__ import annotations

import numpy as np
import pytest

from seadesign.design.intervals import (abs_affine_interval, feasible_set, in_set, minimize_pieces, minimize_rows,
                                        points_inside, quadratic_sublevel)

INF = np.inf


# ---------------------------------------------------------------- abs_affine_interval


def test_abs_affine_interval_by_hand():
    # |1 + 2a| <= 3 -> a in [-2, 1]; |-1 - 4a| <= 3 -> a in [-1, 0.5] (negative slope: ends swapped);
    # s = 0: |0.5| <= 3 -> the whole line; |3| <= 3 (at the bound, closed) -> whole line; |4| > 3 -> empty (inf, -inf)
    lo, hi = abs_affine_interval([1, -1, 0.5, 3, 4], [2, -4, 0, 0, 0], 3)
    np.testing.assert_array_equal(lo, [-2.0, -1.0, -INF, -INF, INF])
    np.testing.assert_array_equal(hi, [1.0, 0.5, INF, INF, -INF])
    # the same with a negative offset at the bound and s = 0: |-3| <= 3
    lo, hi = abs_affine_interval(np.array([-3.0, -3.5]), np.array([0.0, 0.0]), 3.0)
    np.testing.assert_array_equal(lo, [-INF, INF])
    np.testing.assert_array_equal(hi, [INF, -INF])


# ---------------------------------------------------------------- feasible_set and in_set


def test_feasible_set_by_hand():
    # forbidden: (-inf, 0.5), (1, 2), (1.5, 3), (5, 6), (8, inf); ignored: (4, 4) and (7, 6.5) (empty),
    # (-3, -2) (below the bounds' end) and (11, 12) (above the upper bound). On [0, 10]:
    # [0.5, 1], [3, 5], [6, 8]
    fl = np.array([-INF, 1.0, 1.5, 5.0, 8.0, 4.0, 7.0, -3.0, 11.0])
    fh = np.array([0.5, 2.0, 3.0, 6.0, INF, 4.0, 6.5, -2.0, 12.0])
    lo, hi = feasible_set(fl, fh, 0.0, 10.0)
    np.testing.assert_array_equal(lo, [0.5, 3.0, 6.0])
    np.testing.assert_array_equal(hi, [1.0, 5.0, 8.0])


def test_feasible_set_unsorted_nested_and_touching():
    # (3, 4) given before (1, 2); (1.2, 1.4) nested in (1, 2); (2, 3) touches both: the points 2 and 3 stay
    # feasible (open intervals). On [0, 6]: [0, 1], [2, 2], [3, 3], [4, 6]
    lo, hi = feasible_set(np.array([3.0, 1.0, 1.2, 2.0]), np.array([4.0, 2.0, 1.4, 3.0]), 0.0, 6.0)
    np.testing.assert_array_equal(lo, [0.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(hi, [1.0, 2.0, 3.0, 6.0])


def test_feasible_set_half_lines_only_and_unbounded_upper():
    # half-lines (-inf, 1), (-inf, 2) and (7, inf), (9, inf): [2, 7] on [0, 10]; the largest left end and the
    # smallest right start bind
    lo, hi = feasible_set(np.array([-INF, -INF, 7.0, 9.0]), np.array([1.0, 2.0, INF, INF]), 0.0, 10.0)
    np.testing.assert_array_equal(lo, [2.0])
    np.testing.assert_array_equal(hi, [7.0])
    # an infinite upper bound with one bounded hole (1, 2): [0, 1] and [2, inf)
    lo, hi = feasible_set(np.array([1.0]), np.array([2.0]), 0.0, INF)
    np.testing.assert_array_equal(lo, [0.0, 2.0])
    np.testing.assert_array_equal(hi, [1.0, INF])
    # nothing forbidden: the bounds themselves; the whole line is one interval, but a set that is only the point
    # +inf or -inf is empty
    lo, hi = feasible_set(np.empty(0), np.empty(0), 0.5, 0.75)
    np.testing.assert_array_equal(lo, [0.5])
    np.testing.assert_array_equal(hi, [0.75])
    lo, hi = feasible_set(np.empty(0), np.empty(0), -INF, INF)
    np.testing.assert_array_equal(lo, [-INF])
    np.testing.assert_array_equal(hi, [INF])
    for end in (INF, -INF):
        lo, hi = feasible_set(np.empty(0), np.empty(0), end, end)
        assert lo.size == 0 and hi.size == 0


def test_feasible_set_empty_cases():
    # the whole line forbidden
    lo, hi = feasible_set(np.array([-INF]), np.array([INF]), 0.0, 1.0)
    assert lo.size == 0 and hi.size == 0
    # the half-lines cross: (-inf, 3) and (2, inf) leave nothing
    lo, hi = feasible_set(np.array([-INF, 2.0]), np.array([3.0, INF]), 0.0, 10.0)
    assert lo.size == 0 and hi.size == 0
    # touching half-lines (-inf, 2) and (2, inf): the point 2
    lo, hi = feasible_set(np.array([-INF, 2.0]), np.array([2.0, INF]), 0.0, 10.0)
    np.testing.assert_array_equal(lo, [2.0])
    np.testing.assert_array_equal(hi, [2.0])
    # bounded holes that cover [0, 4] between them: (-1, 2) and (1.5, 5)
    lo, hi = feasible_set(np.array([-1.0, 1.5]), np.array([2.0, 5.0]), 0.0, 4.0)
    assert lo.size == 0 and hi.size == 0
    # empty bounds
    lo, hi = feasible_set(np.empty(0), np.empty(0), 2.0, 1.0)
    assert lo.size == 0 and hi.size == 0


def test_feasible_set_accepts_two_dimensional_arrays():
    # one row per sample: (1, 2) and (3, 4) on [0, 5] -> [0, 1], [2, 3], [4, 5]
    lo, hi = feasible_set(np.array([[1.0], [3.0]]), np.array([[2.0], [4.0]]), 0.0, 5.0)
    np.testing.assert_array_equal(lo, [0.0, 2.0, 4.0])
    np.testing.assert_array_equal(hi, [1.0, 3.0, 5.0])


@pytest.mark.parametrize("seed", range(6))
def test_feasible_set_against_a_point_grid(seed):
    """Random forbidden intervals with ends on multiples of 1/4, grid points on multiples of 1/8 (ends exact)."""
    rng = np.random.default_rng(100 + seed)
    m = int(rng.integers(1, 9))
    a = rng.integers(-8, 48, m) / 4.0
    b = a + rng.integers(-1, 12, m) / 4.0  # some empty or degenerate
    a[rng.random(m) < 0.15] = -INF
    b[rng.random(m) < 0.15] = INF
    lower, upper = float(rng.integers(0, 8)) / 4.0, float(rng.integers(20, 44)) / 4.0
    lo, hi = feasible_set(a, b, lower, upper)
    x = np.arange(-16, 400) / 8.0
    inside = (x >= lower) & (x <= upper) & ~np.any((a[:, None] < x) & (x < b[:, None]), axis=0)
    # the intervals returned: sorted, disjoint, and their union is exactly the grid's feasible points
    assert np.all(lo <= hi) and np.all(hi[:-1] < lo[1:])
    mine = np.any((lo[:, None] <= x) & (x <= hi[:, None]), axis=0)
    np.testing.assert_array_equal(mine, inside)
    # every end is itself a feasible point of the grid (ends are multiples of 1/4 or the bounds)
    for e in np.concatenate((lo, hi)):
        assert inside[np.flatnonzero(x == e)].all() and (x == e).any()


def test_in_set_by_hand():
    lo, hi = np.array([0.0, 2.0, 3.0]), np.array([1.0, 2.0, 5.0])
    x = np.array([-1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 5.0, 6.0])
    np.testing.assert_array_equal(in_set(x, lo, hi), [False, True, True, True, False, True, False, True, True, False])
    # an empty set: all False, with x's shape
    out = in_set(np.zeros((2, 3)), np.empty(0), np.empty(0))
    assert out.shape == (2, 3) and out.dtype == bool and not out.any()
    # a point below the first interval is not taken as inside the first (index -1 wraps in numpy)
    assert not in_set(np.array([-5.0]), np.array([0.0]), np.array([INF]))[0]
    assert in_set(np.array([7.0]), np.array([0.0]), np.array([INF]))[0]


# ---------------------------------------------------------------- quadratic_sublevel


def test_quadratic_sublevel_by_hand():
    # rows: x² - 3x + 2 <= 0 -> [1, 2]; x² + 3x + 2 <= 0 -> [-2, -1]; x² - 4 <= 0 -> [-2, 2];
    # x² - 2x + 1 <= 0 -> [1, 1]; x² + 1 <= 0 -> empty; x² <= 0 -> [0, 0]; 2x² - 8x <= 0 -> [0, 4]
    c2 = [1, 1, 1, 1, 1, 1, 2]
    c1 = [-3, 3, 0, -2, 0, 0, -8]
    c0 = [2, 2, -4, 1, 1, 0, 0]
    lo, hi = quadratic_sublevel(c2, c1, c0, 0.0)
    np.testing.assert_allclose(lo, [1, -2, -2, 1, INF, 0, 0], rtol=1e-15, atol=0)  # exact in binary, 1 ulp slack
    np.testing.assert_allclose(hi, [2, -1, 2, 1, -INF, 0, 4], rtol=1e-15, atol=0)


def test_quadratic_sublevel_level_is_subtracted():
    # x² <= 4 -> [-2, 2]; x² + 5x <= 6 -> (x + 6)(x - 1) <= 0 -> [-6, 1]; per-entry levels
    lo, hi = quadratic_sublevel(np.array([1.0, 1.0]), np.array([0.0, 5.0]), np.array([0.0, 0.0]), np.array([4.0, 6.0]))
    np.testing.assert_allclose(lo, [-2.0, -6.0], rtol=1e-15)
    np.testing.assert_allclose(hi, [2.0, 1.0], rtol=1e-15)


def test_quadratic_sublevel_linear_rows():
    # c2 = 0: 2x - 4 <= 0 -> (-inf, 2]; -2x + 4 <= 0 -> [2, inf); 0x + 1 <= 0 -> empty; 0x - 1 <= 0 -> all;
    # 0x + 0 <= 0 -> all (c0 = 0 is not > 0)
    lo, hi = quadratic_sublevel(np.zeros(5), np.array([2.0, -2.0, 0.0, 0.0, 0.0]), np.array([-4.0, 4.0, 1.0, -1.0, 0.0]),
                                0.0)
    np.testing.assert_array_equal(lo, [-INF, 2.0, INF, -INF, -INF])
    np.testing.assert_array_equal(hi, [2.0, INF, -INF, INF, INF])


def test_quadratic_sublevel_small_root_without_cancellation():
    # x² - 1e8 x + 1 <= 0: roots r = 1e8 (1 ± sqrt(1 - 4e-16)) / 2; the small one is 1/r_big, and
    # r_big = 1e8 - 1e-8 (to 1e-32): small = 1e-8 + 1e-24 (second order 2e-40). The textbook formula loses
    # every digit of the small root (1e8 - sqrt(1e16 - 4) cancels); rel 1e-14 is a few ulp.
    lo, hi = quadratic_sublevel(np.array([1.0, 1.0]), np.array([-1e8, 1e8]), np.array([1.0, 1.0]), 0.0)
    assert lo[0] == pytest.approx(1e-8 + 1e-24, rel=1e-14)
    assert hi[0] == pytest.approx(1e8, rel=1e-14)
    assert lo[1] == pytest.approx(-1e8, rel=1e-14)
    assert hi[1] == pytest.approx(-1e-8 - 1e-24, rel=1e-14)


# ---------------------------------------------------------------- points_inside


def test_points_inside_by_hand():
    # pieces: (-inf, 1), (1, 2), (2, 2) empty, (2, 4), (4, inf); the step in is min(w/4, 1e-12 |end|)
    in_left, in_right, empty, left, right = points_inside(np.array([1.0, 2.0, 2.0, 4.0]))
    np.testing.assert_array_equal(left, [-INF, 1.0, 2.0, 2.0, 4.0])
    np.testing.assert_array_equal(right, [1.0, 2.0, 2.0, 4.0, INF])
    np.testing.assert_array_equal(empty, [False, False, True, False, False])
    np.testing.assert_array_equal(in_left[1:], [1.0 + 1e-12, 2.0, 2.0 + 2e-12, 4.0 + 4e-12])
    np.testing.assert_array_equal(in_right[:4], [1.0 - 1e-12, 2.0 - 2e-12, 2.0, 4.0 - 4e-12])
    # a narrow piece: the quarter width is the step, (0, 4e-13) -> 1e-13 in from either end; 0's step is the floor
    in_left, in_right, *_ = points_inside(np.array([0.0, 4e-13]))
    assert in_left[1] == 1e-312 and in_right[1] == pytest.approx(4e-13 - 4e-25, rel=1e-15)
    assert in_right[0] == -1e-312


# ---------------------------------------------------------------- minimize_pieces

# f on breakpoints (1, 2, 4): x² + a1[k] x + a0[k] on the open pieces k = 0..3, and at the breakpoints 1, 2, 4
# the states 4, 5, 6 (their own values, here far below the pieces': a solver that evaluated an end at a
# breakpoint as a candidate would pick them).
BREAKS = np.array([1.0, 2.0, 4.0])
A1 = np.array([-2.0, -6.0, -3.0, 0.0, 0.0, 0.0, 0.0])
A0 = np.array([0.0, 5.0, 0.0, 0.0, -100.0, -100.0, -100.0])


def _state(x):
    """Piece k of x (the number of breakpoints below it), or 4 + j at breakpoint j."""
    x = np.asarray(x, dtype=float)
    k = np.sum(BREAKS[None, :] < x[:, None], axis=1)
    at = BREAKS[None, :] == x[:, None]
    return np.where(at.any(axis=1), 4 + np.argmax(at, axis=1), k)


def _f(x):
    k = _state(x)
    return x * x + A1[k] * x + A0[k]


def _grid_min(set_lo, set_hi, sublevel=None, a2=1.0, a1=A1, a0=A0):
    """Brute force: f on 100 001 points of each set interval, breakpoints excluded (their values are the
    artefact the solver ignores but at an isolated point)."""
    xs = np.concatenate([np.linspace(a, b, 100001) for a, b in zip(set_lo, set_hi)])
    xs = xs[~np.isin(xs, BREAKS)]
    k = _state(xs)
    v = a2 * xs * xs + a1[k] * xs + a0[k]
    if sublevel is not None:
        v = np.where(sublevel(xs), v, INF)
    return float(v.min())


@pytest.mark.parametrize("use_inside", [False, True])
def test_minimize_pieces_one_interval_infimum_at_an_open_end(use_inside):
    # on [0, 5]: piece 0 x² - 2x -> inf -1 at 1⁻; piece 1 x² - 6x + 5, vertex 3 beyond 2 -> inf -3 at 2⁻;
    # piece 2 x² - 3x -> -2 at 2⁺; piece 3 x² -> 16 at 4⁺; ends 0 (0) and 5 (25). The infimum -3 is approached
    # from 2⁻: the point 2 - 2e-12 (the step min(w/4, 1e-12·2)), value -3 + 2·2e-12 (slope -2 there).
    inside = points_inside(BREAKS) if use_inside else None
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([5.0]), inside=inside)
    assert k == 1 and x == 2.0 - 2e-12
    assert v == pytest.approx(-3.0 + 4e-12, abs=1e-15)  # rounding of the O(1) terms: ~1e-15
    assert v == pytest.approx(_f(np.array([x]))[0], abs=0)
    assert _grid_min([0.0], [5.0]) >= v - 1e-9  # the grid never finds lower (grid points are points of the set, so never below the infimum)


def test_minimize_pieces_one_interval_end_that_is_not_a_breakpoint():
    # on [0, 1.5]: the end 1.5 in piece 1: 2.25 - 9 + 5 = -1.75 exactly; the piece's point just inside 1.5 is
    # 1.5e-12·3 = 4.5e-12 higher, above the tie tolerance 1.75e-12: the end itself wins
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([1.5]))
    assert (x, v, k) == (1.5, -1.75, 1)
    # on [2.5, 3.5] (inside piece 2, vertex 1.5 below): the lower end 2.5, 6.25 - 7.5 = -1.25
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([2.5]), np.array([3.5]))
    assert (x, v, k) == (2.5, -1.25, 2)
    # on [-3, -0.5] (piece 0, vertex 1 above): the upper end -0.5: 0.25 + 1 = 1.25
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([-3.0]), np.array([-0.5]))
    assert (x, v, k) == (-0.5, 1.25, 0)
    # a vertex strictly inside a piece: piece 1 with a1 = -3 has its vertex at 1.5, value 2.25 - 4.5 + 5 = 2.75;
    # the rest made large so it wins on [0, 5]
    a1 = np.array([0.0, -3.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    a0 = np.array([10.0, 5.0, 10.0, 10.0, 0.0, 0.0, 0.0])
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, a0, np.array([0.0]), np.array([5.0]))
    assert (x, v, k) == (1.5, 2.75, 1)


def test_minimize_pieces_isolated_breakpoint_uses_its_own_state():
    # the set is the single point 2, a breakpoint: its own state 5, value 4 - 100 = -96
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([2.0]), np.array([2.0]))
    assert (x, v, k) == (2.0, -96.0, 5)
    # two isolated points (general path): 2 -> -96, 4 -> 16 - 100 = -84
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([2.0, 4.0]), np.array([2.0, 4.0]))
    assert (x, v, k) == (2.0, -96.0, 5)
    # an isolated point that is not a breakpoint: 3 in piece 2, 9 - 9 = 0
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([3.0]), np.array([3.0]))
    assert (x, v, k) == (3.0, 0.0, 2)


def test_minimize_pieces_nothing_feasible():
    assert minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.empty(0), np.empty(0)) is None
    # a sublevel no point meets: x² + 0 x + 50 <= 0 on every piece
    sub = (0.0, np.zeros(7), np.full(7, 50.0), 0.0)
    assert minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([5.0]), sublevels=[sub]) is None


def test_minimize_pieces_two_intervals_against_the_grid():
    # set [0, 1.5] ∪ [3, 5]: the best is the end 1.5 (-1.75, above); [3, 5] gives at most 9 - 9 = 0 at 3
    set_lo, set_hi = np.array([0.0, 3.0]), np.array([1.5, 5.0])
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, set_lo, set_hi)
    assert (x, v, k) == (1.5, -1.75, 1)
    # set [0, 2] ∪ [3, 5]: the end 2 is a breakpoint (value -96 ignored): the infimum from 2⁻, -3 + 4e-12
    set_lo, set_hi = np.array([0.0, 3.0]), np.array([2.0, 5.0])
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, set_lo, set_hi)
    assert k == 1 and x == 2.0 - 2e-12 and v == pytest.approx(-3.0 + 4e-12, abs=1e-15)
    assert _grid_min(set_lo, set_hi) >= v - 1e-9
    # set [-1, 0.5] ∪ [2, 5]: piece 2's infimum at 2⁺ (x = 2 + 2e-12, value -2 + 2e-12·1) beats 0.5's -0.75
    set_lo, set_hi = np.array([-1.0, 2.0]), np.array([0.5, 5.0])
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, set_lo, set_hi)
    assert k == 2 and x == 2.0 + 2e-12 and v == pytest.approx(-2.0 + 2e-12, abs=1e-15)
    assert _grid_min(set_lo, set_hi) >= v - 1e-9


def test_minimize_pieces_with_a_sublevel():
    # the sublevel x <= 1.8 in every state (c2 = 0, c1 = 1, c0 = 0, level 1.8): piece 1's vertex 3 clipped to
    # 1.8, an end of the sublevel, not of a piece: exactly 1.8, 3.24 - 10.8 + 5 = -2.56
    sub = (0.0, np.ones(7), np.zeros(7), 1.8)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([5.0]), sublevels=[sub])
    assert k == 1 and x == 1.8 and v == pytest.approx(-2.56, rel=1e-15)
    assert _grid_min([0.0], [5.0], sublevel=lambda s: s <= 1.8) >= v - 1e-9
    # a sublevel that removes a set end: x >= 0.5 (c1 = -1, level -0.5) on [0, 0.75]: piece 0 x² - 2x is
    # decreasing there, the end 0.75 wins: 0.5625 - 1.5 = -0.9375; the end 0 (value 0) breaks the sublevel
    sub = (0.0, -np.ones(7), np.zeros(7), -0.5)
    a0 = A0.copy()
    a0[0] = -0.95  # shifts piece 0 only: the answer is -0.9375 - 0.95 (the end 0, at -0.95, breaks the sublevel)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, a0, np.array([0.0]), np.array([0.75]), sublevels=[sub])
    # (the end 0.75 ties with the piece's point 0.75 - 7.5e-13 within the 1e-12 relative tolerance: slope -0.5
    # there, 3.75e-13 apart; the smaller compliance is returned)
    assert k == 0 and x == 0.75 - 7.5e-13 and v == pytest.approx(0.5625 - 1.5 - 0.95, rel=1e-12)
    # a per-state sublevel: state 1 forbids everything (c0 = 100), so on [0, 5] piece 1's -3 is gone; piece 2's
    # infimum -2 at 2⁺ is next
    c0 = np.zeros(7)
    c0[1] = 100.0
    sub = (0.0, np.zeros(7), c0, 0.0)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([5.0]), sublevels=[sub])
    assert k == 2 and x == 2.0 + 2e-12 and v == pytest.approx(-2.0 + 2e-12, abs=1e-15)
    # a quadratic sublevel (c2 > 0): x² <= 2.25 -> [-1.5, 1.5]; the end 1.5 in piece 1: -1.75
    sub = (1.0, np.zeros(7), np.zeros(7), 2.25)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([5.0]), sublevels=[sub])
    assert k == 1 and x == 1.5 and v == pytest.approx(-1.75, rel=1e-15)


def test_minimize_pieces_only_isolated_breakpoints_with_a_sublevel():
    # the set is {1} ∪ {4} (breakpoints only) and a sublevel x >= 2 (c1 = -1, level -2): only 4, state 6:
    # 16 - 100 = -84 (1 would be 1 - 2 - 100 = -101 but breaks the sublevel)
    sub = (0.0, -np.ones(7), np.zeros(7), -2.0)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([1.0, 4.0]), np.array([1.0, 4.0]),
                              sublevels=[sub])
    assert (x, v, k) == (4.0, -84.0, 6)


def test_minimize_pieces_linear_pieces():
    # a2 = 0, breaks (1, 2): x on (-inf, 1), -x on (1, 2), +x on (2, inf) (grows to +inf: no candidate);
    # set [0, inf): the end 0 gives 0, piece 1's infimum -2 at 2⁻ -> x = 2 - 2e-12, value -2 + 2e-12
    b = np.array([1.0, 2.0])
    a1 = np.array([1.0, -1.0, 1.0, 0.0, 0.0])
    a0 = np.zeros(5)

    def state(x):
        x = np.asarray(x, dtype=float)
        return np.sum(b[None, :] < x[:, None], axis=1) + 2 * np.any(b[None, :] == x[:, None], axis=1)

    x, v, k = minimize_pieces(b, state, 0.0, a1, a0, np.array([0.0]), np.array([INF]))
    assert k == 1 and x == 2.0 - 2e-12 and v == pytest.approx(-2.0 + 2e-12, abs=1e-15)
    # on (-inf, 5] piece 0 (value x) decreases without bound as x -> -inf: refused
    with pytest.raises(ValueError, match="^the energy decreases without bound as the compliance grows: give max_compliance_rad_per_nm$"):
        minimize_pieces(b, state, 0.0, a1, a0, np.array([-INF]), np.array([5.0]))
    # the last piece decreasing to +inf: refused
    with pytest.raises(ValueError, match="decreases without bound"):
        minimize_pieces(b, state, 0.0, np.array([1.0, -1.0, -1.0, 0.0, 0.0]), a0, np.array([0.0]), np.array([INF]))
    # a constant last piece on [3, inf): slope 0, no decrease; the end 3 (value 3·0 + 7) is the answer
    x, v, k = minimize_pieces(b, state, 0.0, np.array([1.0, -1.0, 0.0, 0.0, 0.0]), np.array([0, 0, 7.0, 0, 0]),
                              np.array([3.0]), np.array([INF]))
    assert (x, v, k) == (3.0, 7.0, 2)


def test_minimize_pieces_concave_takes_an_end():
    # a2 = -1, no breakpoints: -x² on [-1, 3] is least at 3 (-9), not at -1 (-1) nor inside
    def zero(x):
        return np.zeros(np.shape(x), dtype=int)

    x, v, k = minimize_pieces(np.empty(0), zero, -1.0, np.zeros(1), np.zeros(1), np.array([-1.0]), np.array([3.0]))
    assert (x, v, k) == (3.0, -9.0, 0)
    # with one breakpoint 1 inside: -x² + 0 on both pieces and a2 < 0: the infimum at 3, not at 1⁻ or 1⁺
    b = np.array([1.0])
    x, v, k = minimize_pieces(b, lambda p: (np.asarray(p) > 1).astype(int), -1.0, np.zeros(2), np.zeros(2),
                              np.array([-1.0]), np.array([3.0]))
    assert (x, v, k) == (3.0, -9.0, 1)


def test_minimize_pieces_ties_take_the_smallest_compliance():
    # x² on the isolated points -1 and 1 (no breakpoints): both 1; the smaller compliance -1 is returned
    def zero(x):
        return np.zeros(np.shape(x), dtype=int)

    x, v, k = minimize_pieces(np.empty(0), zero, 1.0, np.zeros(1), np.zeros(1), np.array([-1.0, 1.0]),
                              np.array([-1.0, 1.0]))
    assert (x, v) == (-1.0, 1.0)
    # on [0, 4] with breakpoint 2: piece 0 x² - 2x + 1 (vertex 1, value 0),
    # piece 1 x² - 6x + 9 (vertex 3, value 0): a tie, the smaller 1 wins (fast path and general path)
    b = np.array([2.0])

    def st(x):
        x = np.asarray(x, dtype=float)
        return np.where(x == 2.0, 2, (x > 2.0).astype(int))

    a1, a0 = np.array([-2.0, -6.0, 0.0]), np.array([1.0, 9.0, 0.0])
    assert minimize_pieces(b, st, 1.0, a1, a0, np.array([0.0]), np.array([4.0])) == (1.0, 0.0, 0)
    assert minimize_pieces(b, st, 1.0, a1, a0, np.array([0.0, 2.5]), np.array([1.5, 4.0])) == (1.0, 0.0, 0)
    # and the tie the other way round in value: piece 1 lower by 1e-6 (far above the 1e-12 tie tolerance)
    a0 = np.array([1.0, 9.0 - 1e-6, 0.0])
    x, v, k = minimize_pieces(b, st, 1.0, a1, a0, np.array([0.0]), np.array([4.0]))
    assert (x, k) == (3.0, 1) and v == pytest.approx(-1e-6, rel=1e-9)
    x, v, k = minimize_pieces(b, st, 1.0, a1, a0, np.array([0.0, 2.5]), np.array([1.5, 4.0]))
    assert (x, k) == (3.0, 1) and v == pytest.approx(-1e-6, rel=1e-9)


def test_minimize_pieces_fast_path_first_and_last_pieces_on_the_interval():
    # the interval [1.5, 3] starts inside piece 1 and ends inside piece 2: piece 1 on (1.5, 2), vertex 3 -> 2⁻:
    # -3 + 4e-12; piece 2 on (2, 3) vertex 1.5 -> 2⁺: -2; the end 1.5 (-1.75) and 3 (0)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([1.5]), np.array([3.0]))
    assert k == 1 and x == 2.0 - 2e-12 and v == pytest.approx(-3.0 + 4e-12, abs=1e-15)
    # the interval [1.2, 1.8] inside piece 1: vertex 3 clipped to the end 1.8, which is the set's end: exactly
    # 1.8 from the end candidate (3.24 - 10.8 + 5 = -2.56)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([1.2]), np.array([1.8]))
    assert (x, k) == (1.8, 1) and v == pytest.approx(-2.56, rel=1e-15)
    # a2 = 2, [1.0, 1.3] from a breakpoint: piece 1 2x² - 6x + 5, vertex 1.5 -> end 1.3:
    # 3.38 - 7.8 + 5 = 0.58; the end 1 is a breakpoint (state 4, -100: ignored)
    x, v, k = minimize_pieces(BREAKS, _state, 2.0, A1, A0, np.array([1.0]), np.array([1.3]))
    assert (x, k) == (1.3, 1) and v == pytest.approx(0.58, rel=1e-14)
    # the vertex inside the last piece of the interval: a1 = -7 on piece 2 -> vertex 3.5 in (2, 4) on [0, 3.7]:
    # 12.25 - 24.5 = -12.25
    a1 = A1.copy()
    a1[2] = -7.0
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, A0, np.array([0.0]), np.array([3.7]))
    assert (x, k) == (3.5, 2) and v == pytest.approx(-12.25, rel=1e-15)
    # the vertex inside the first piece of the interval: [1.2, 3.7] starts inside piece 1, a1[1] = -3.2 ->
    # vertex 1.6: 2.56 - 5.12 + 5 = 2.44 (piece 2 made x², at least 4)
    a1 = A1.copy()
    a1[1], a1[2] = -3.2, 0.0
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, A0, np.array([1.2]), np.array([3.7]))
    assert (x, k) == (1.6, 1) and v == pytest.approx(2.44, rel=1e-14)


def test_minimize_pieces_fast_path_interval_in_one_piece_with_vertex_at_the_start():
    # [2.5, 3.5] in piece 2 (x² - 3x), with a1 = -5.2 -> vertex 2.6 inside: 6.76 - 13.52 = -6.76; the middle
    # of a single piece (first and last piece are the same one)
    a1 = A1.copy()
    a1[2] = -5.2
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, A0, np.array([2.5]), np.array([3.5]))
    assert (x, k) == (2.6, 2) and v == pytest.approx(-6.76, rel=1e-14)
    # vertex below the start: a1 = -4.6 -> 2.3 < 2.5: the end 2.5, 6.25 - 11.5 = -5.25
    a1[2] = -4.6
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, A0, np.array([2.5]), np.array([3.5]))
    assert (x, k) == (2.5, 2) and v == pytest.approx(-5.25, rel=1e-14)


def test_minimize_pieces_wide_piece_interior_breakpoints_are_not_candidates():
    # breakpoint 2 inside [1.5, 2.5]; its own value (-96) must not be returned; the pieces give -3 + 4e-12
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([1.5]), np.array([2.5]))
    assert k == 1 and x == 2.0 - 2e-12
    # the same with the general path (a far second interval)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([1.5, 10.0]), np.array([2.5, 11.0]))
    assert k == 1 and x == 2.0 - 2e-12


# ---------------------------------------------------------------- minimize_rows

# rows over BREAKS: row 0 is f above (a2 = 1); row 1 has a2 = 2 and a1 = -8 everywhere, a0 = 0 -> vertex 2, a
# breakpoint: on (1, 2) inf at 2⁻, on (2, 4) inf at 2⁺ (both -8 + tiny); states 4..6 at the breakpoints
ROWS_A2 = np.array([1.0, 2.0])
ROWS_A1 = np.vstack((A1, np.full(7, -8.0)))
ROWS_A0 = np.vstack((A0, np.array([0.0, 0.0, 0.0, 0.0, -100.0, -100.0, -100.0])))


def test_minimize_rows_by_hand():
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, 0.0, 5.0)
    # row 0: 2⁻ as above; row 1: 2x² - 8x near 2: 2⁻ at 2 - 2e-12 gives -8 + 2·(2e-12)² (tie with 2⁺ at
    # the 1e-12 tolerance); the smaller compliance 2 - 2e-12
    assert x[0] == 2.0 - 2e-12 and v[0] == pytest.approx(-3.0 + 4e-12, abs=1e-15)
    assert x[1] == 2.0 - 2e-12 and v[1] == pytest.approx(-8.0, abs=1e-14)
    # on [0, 1.5]: row 0 the end 1.5 exactly (-1.75); row 1 2x² - 8x decreasing: 4.5 - 12 = -7.5 at 1.5
    # (row 1's slope at 1.5 is -2: the piece's point 1.5 - 1.5e-12 is 3e-12 higher, a tie at 1e-12·7.5, and
    # the smaller compliance wins; row 0's slope -3 puts its point 4.5e-12 higher, above 1.75e-12)
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, 0.0, 1.5)
    np.testing.assert_array_equal(x, [1.5, 1.5 - 1.5e-12])
    np.testing.assert_allclose(v, [-1.75, -7.5], rtol=1e-12)
    # on [2.5, 3.5]: row 0 the end 2.5 (-1.25); row 1 increasing from 2.5: 12.5 - 20 = -7.5
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, 2.5, 3.5)
    np.testing.assert_array_equal(x, [2.5, 2.5])
    np.testing.assert_allclose(v, [-1.25, -7.5], rtol=1e-15)
    # on [-3, -0.5]: both decreasing to -0.5: 0.25 + 1 = 1.25 and 0.5 + 4 = 4.5
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, -3.0, -0.5)
    np.testing.assert_array_equal(x, [-0.5, -0.5])
    np.testing.assert_allclose(v, [1.25, 4.5], rtol=1e-15)


def test_minimize_rows_vertex_inside_and_breakpoint_ends():
    # row 0 with a1 = -3 on piece 1: vertex 1.5 inside (1, 2), 2.25 - 4.5 + 5 = 2.75 on [1, 2] (both ends
    # breakpoints, their -100 values ignored); row 1: 2x² - 8x on (1, 2) decreasing: 2⁻, -8
    a1 = ROWS_A1.copy()
    a1[0, 1] = -3.0
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, a1, ROWS_A0, 1.0, 2.0)
    assert x[0] == 1.5 and v[0] == pytest.approx(2.75, rel=1e-15)
    assert x[1] == 2.0 - 2e-12 and v[1] == pytest.approx(-8.0, abs=1e-14)
    # row 1 increasing from 2⁺ on [2, 4] with a1 = -4: 2x² - 4x, vertex 1 < 2: 2⁺ = 2 + 2e-12, value 0 + 4·2e-12
    a1[1, :] = -4.0
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, a1, ROWS_A0, 2.0, 4.0)
    assert x[1] == 2.0 + 2e-12 and v[1] == pytest.approx(8e-12, abs=1e-15)


def test_minimize_rows_isolated_point_and_nothing():
    # the single point 2 (a breakpoint): its own state 5; row 0: 4 + 0·2 - 100 = -96; row 1: 8 - 16 - 100 = -108
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, 2.0, 2.0)
    np.testing.assert_array_equal(x, [2.0, 2.0])
    np.testing.assert_array_equal(v, [-96.0, -108.0])
    # the single point 3 (not a breakpoint, piece 2): 9 - 9 = 0 and 18 - 24 = -6
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, 3.0, 3.0)
    np.testing.assert_array_equal(x, [3.0, 3.0])
    np.testing.assert_array_equal(v, [0.0, -6.0])
    # an interval at infinity has no finite candidate: NaN
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, INF, INF)
    assert np.isnan(x).all() and np.isnan(v).all() and x.shape == (2,)


def test_minimize_rows_unbounded_above_and_ties():
    # [0, inf): row 0 as on [0, 5]; row 1 as well (the piece (4, inf) has its vertex 2 below: 4⁺ value 0)
    x, v = minimize_rows(BREAKS, _state, ROWS_A2, ROWS_A1, ROWS_A0, 0.0, INF)
    assert x[0] == 2.0 - 2e-12 and x[1] == 2.0 - 2e-12
    # breaks (2,): a tie between the vertex 1 of piece 0 ((x - 1)²) and the vertex 3 of piece 1 ((x - 3)²):
    # the smaller, 1; with piece 1 lower by 1e-6 (far above the 1e-12 tolerance), 3
    b = np.array([2.0])

    def st(x):
        x = np.asarray(x, dtype=float)
        return np.where(x == 2.0, 2, (x > 2.0).astype(int))

    a1 = np.array([[-2.0, -6.0, 0.0]])
    a0 = np.array([[1.0, 9.0, 0.0]])
    x, v = minimize_rows(b, st, np.array([1.0]), a1, a0, 0.0, 4.0)
    assert x[0] == 1.0 and v[0] == 0.0
    a0 = np.array([[1.0, 9.0 - 1e-6, 0.0]])
    x, v = minimize_rows(b, st, np.array([1.0]), a1, a0, 0.0, 4.0)
    assert x[0] == 3.0 and v[0] == pytest.approx(-1e-6, rel=1e-9)


# ---------------------------------------------------------------- second round: the survivors of the first run


def test_quadratic_sublevel_non_unit_leading_coefficient_and_small_linear_term():
    # 2x² - 6x + 4 <= 0 is x² - 3x + 2 <= 0: [1, 2]; 3x² - 3 <= 0: [-1, 1]
    lo, hi = quadratic_sublevel(np.array([2.0, 3.0]), np.array([-6.0, 0.0]), np.array([4.0, -3.0]), 0.0)
    np.testing.assert_allclose(lo, [1.0, -1.0], rtol=1e-15)
    np.testing.assert_allclose(hi, [2.0, 1.0], rtol=1e-15)
    # x² + 0.5x + 1e-20 <= 0: roots -0.5 (to 1e-19 relative) and -2e-20 (c0 / the big root, to 1e-19 relative);
    # the sign of the added root must follow c1 for any c1 > 0 (here below 1), else -0.5 + 0.5 cancels to 0
    lo, hi = quadratic_sublevel(np.array([1.0]), np.array([0.5]), np.array([1e-20]), 0.0)
    assert lo[0] == pytest.approx(-0.5, rel=1e-15) and hi[0] == pytest.approx(-2e-20, rel=1e-14)


def test_quadratic_sublevel_integer_coefficients_do_not_overflow():
    # x² + 10^10 x <= 0 with Python/numpy integers: [-1e10, 0]; c1² = 1e20 overflows int64 (9.2e18) unless the
    # coefficients are made float first
    lo, hi = quadratic_sublevel(np.array([1]), np.array([10 ** 10]), np.array([0]), 0)
    assert lo[0] == -1e10 and hi[0] == 0.0


def test_quadratic_sublevel_infinite_level_raises_no_floating_point_error():
    # a linear row with level inf: c0 - inf = -inf and 4·c2·c0 = 0·inf is NaN (an invalid operation, masked
    # inside); the answer is the whole line, and no FloatingPointError escapes even when the caller raises
    with np.errstate(all="raise"):
        lo, hi = quadratic_sublevel(np.array([0.0]), np.array([1.0]), np.array([0.0]), np.inf)
    assert lo[0] == -INF and hi[0] == INF


def test_minimize_pieces_a_sublevel_that_leaves_one_point_inside_a_piece():
    # (x - 1.5)² <= 0 (c2 = 1, c1 = -3, c0 = 2.25) leaves only 1.5, inside piece 1: 2.25 - 9 + 5 = -1.75;
    # the set's ends 0 and 5 break it
    sub = (1.0, np.full(7, -3.0), np.full(7, 2.25), 0.0)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, A0, np.array([0.0]), np.array([5.0]), sublevels=[sub])
    assert (x, k) == (1.5, 1) and v == pytest.approx(-1.75, rel=1e-15)


def test_minimize_pieces_general_path_with_a2_not_one():
    # 2x² - 6x + 5 on piece 1 has its vertex at 1.5 (value 4.5 - 9 + 5 = 0.5); two set intervals take the
    # general path; the second interval [10, 11] (piece 3: 2x², at least 200) does not compete
    x, v, k = minimize_pieces(BREAKS, _state, 2.0, A1, A0, np.array([1.2, 10.0]), np.array([1.8, 11.0]))
    assert (x, k) == (1.5, 1) and v == pytest.approx(0.5, rel=1e-14)


def test_minimize_pieces_general_path_a_piece_starts_at_its_breakpoint():
    # set [0, 5] ∪ [10, 11] (general path); piece 1 is x² - x - 10 with its vertex 0.5 *below* its start 1:
    # on (1, 2) its infimum is at 1⁺: 1 - 1 - 10 = -10 (+1e-12); piece 0 (x² - 2x) is at least -1. A piece
    # taken to start at the set's end 0 instead of at 1 would return 0.5 (-10.25)
    a1, a0 = A1.copy(), A0.copy()
    a1[1], a0[1] = -1.0, -10.0
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, a0, np.array([0.0, 10.0]), np.array([5.0, 11.0]))
    assert k == 1 and x == 1.0 + 1e-12 and v == pytest.approx(-10.0 + 1e-12, abs=1e-14)


def test_minimize_pieces_general_path_no_candidate_from_the_empty_piece_at_a_set_end():
    # set [0, 2] ∪ [3, 5]; piece 2 (x² - 3x - 5) is -7 at 2 but 2 belongs to [0, 2] only as a breakpoint end:
    # piece 2 starts above 2, outside [0, 2]; on [3, 5] its least is at 3: 9 - 9 - 5 = -5; [0, 2) gives -3
    a0 = A0.copy()
    a0[2] = -5.0
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, a0, np.array([0.0, 3.0]), np.array([2.0, 5.0]))
    assert (x, v, k) == (3.0, -5.0, 2)


def test_minimize_pieces_every_sublevel_applies_to_the_set_ends():
    # x² + 2x on [0, 0.75] (piece 0) is least at 0, but x >= 0.5 (first sublevel) refuses it; x <= 10 (second)
    # holds everywhere. The answer is the sublevel's end 0.5, exactly: 0.25 + 1 = 1.25
    a1 = A1.copy()
    a1[0] = 2.0
    subs = [(0.0, -np.ones(7), np.zeros(7), -0.5), (0.0, np.ones(7), np.zeros(7), 10.0)]
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, A0, np.array([0.0]), np.array([0.75]), sublevels=subs)
    assert (x, v, k) == (0.5, 1.25, 0)


def test_minimize_pieces_a_set_end_exactly_at_a_sublevel_level():
    # x² - 2x + 0.75 on [0, 0.5] (piece 0) with x <= 0.5: the end 0.5 meets it with equality, value exactly 0
    # (0.25 - 1 + 0.75); the piece's point just inside, 0.5 - 5e-13, is 5e-13 higher, far above the tie
    # tolerance at 0 (1e-300): the end itself is returned
    a0 = A0.copy()
    a0[0] = 0.75
    sub = (0.0, np.ones(7), np.zeros(7), 0.5)
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, A1, a0, np.array([0.0, 3.0]), np.array([0.5, 3.0]),
                              sublevels=[sub])
    assert (x, v, k) == (0.5, 0.0, 0)


@pytest.mark.parametrize("general", [False, True])
def test_minimize_pieces_a_narrow_piece_is_entered_by_a_quarter_of_its_width(general):
    # breaks 1 and 1 + 2^-40: piece 1 is 2^-40 ≈ 9.1e-13 wide, narrower than the 1e-12·|x| step, so the point
    # just inside its right end is right - width/4 = 1 + 3·2^-42 (exact in binary). Piece 1 is x² - 10x - 100
    # (vertex 5, beyond its right end; value ≈ -109), far below the other pieces (x², x²).
    b = np.array([1.0, 1.0 + 2.0 ** -40])

    def st(x):
        x = np.asarray(x, dtype=float)
        return np.where(np.isin(x, b), 3, np.sum(b[None, :] < x[:, None], axis=1))

    a1, a0 = np.array([0.0, -10.0, 0.0, 0.0]), np.array([0.0, -100.0, 0.0, 0.0])
    set_lo, set_hi = (np.array([0.0, 10.0]), np.array([5.0, 11.0])) if general else (np.array([0.0]), np.array([5.0]))
    x, v, k = minimize_pieces(b, st, 1.0, a1, a0, set_lo, set_hi)
    assert k == 1 and x == 1.0 + 3 * 2.0 ** -42 and b[0] < x < b[1]
    assert v == pytest.approx(-109.0, rel=1e-11)  # 1 - 10 - 100 to within the 1e-12 width times the slope 8


def test_minimize_pieces_vertex_exactly_at_an_inner_piece_end_is_moved_inside():
    # fast path on [0, 5]; piece 1 (1, 2) is x² - 4x - 10, its vertex exactly at its right end 2 (an interior
    # piece, not the interval's first or last): the candidate is 2 - 2e-12 (value -14 + 4e-24), not the
    # breakpoint 2 itself
    a1, a0 = A1.copy(), A0.copy()
    a1[1], a0[1] = -4.0, -10.0
    x, v, k = minimize_pieces(BREAKS, _state, 1.0, a1, a0, np.array([0.0]), np.array([5.0]))
    assert (x, k) == (2.0 - 2e-12, 1) and v == pytest.approx(-14.0, rel=1e-15)


def test_minimize_pieces_fast_path_end_with_value_zero_beats_a_point_just_inside():
    # x² - 2x + 0.75 on [0, 0.5] (one interval, piece 0): the end 0.5 is exactly 0; the point just inside,
    # 0.5 - 5e-13, is 5e-13 higher, above the tie tolerance at 0 (1e-12·1e-300 + 1e-300): the end is returned
    a0 = A0.copy()
    a0[0] = 0.75
    assert minimize_pieces(BREAKS, _state, 1.0, A1, a0, np.array([0.0]), np.array([0.5])) == (0.5, 0.0, 0)


@pytest.mark.parametrize("general", [False, True])
def test_minimize_pieces_repeated_breakpoints_leave_an_empty_piece(general):
    # breaks 1, 2, 2, 4: the piece between the two 2s (state 2) is empty and its value (4 - 50) must not count;
    # f = x² elsewhere: the least is at the set's end 0, value 0
    b = np.array([1.0, 2.0, 2.0, 4.0])

    def st(x):
        x = np.asarray(x, dtype=float)
        return np.where(np.isin(x, b), 5, np.sum(b[None, :] < x[:, None], axis=1))

    a1, a0 = np.zeros(6), np.array([0.0, 0.0, -50.0, 0.0, 0.0, 0.0])
    set_lo, set_hi = (np.array([0.0, 10.0]), np.array([5.0, 11.0])) if general else (np.array([0.0]), np.array([5.0]))
    assert minimize_pieces(b, st, 1.0, a1, a0, set_lo, set_hi) == (0.0, 0.0, 0)


def test_minimize_pieces_fast_path_ties_are_relative_near_zero():
    # breaks (0,): piece 0 is x² + 4x + (3 + 5e-13) (decreasing towards -1: 5e-13 there), piece 1 is x² - 4x + 3
    # (decreasing towards 1: exactly 0 there). Both ends are candidates; 5e-13 is no tie with 0 (the tolerance
    # at 0 is 1e-12·1e-300 + 1e-300): the end 1 is returned, not the smaller compliance -1
    b = np.array([0.0])

    def st(x):
        x = np.asarray(x, dtype=float)
        return np.where(x == 0.0, 2, (x > 0.0).astype(int))

    a1, a0 = np.array([4.0, -4.0, 0.0]), np.array([3.0 + 5e-13, 3.0, 0.0])
    assert minimize_pieces(b, st, 1.0, a1, a0, np.array([-1.0]), np.array([1.0])) == (1.0, 0.0, 1)
    # the pieces' vertices: (x + 0.5)² + 5e-13 on piece 0 and (x - 0.5)² on piece 1, exactly 0 at 0.5; the
    # earlier piece is 5e-13 higher, no tie at 0: (0.5, 0, 1)
    a1, a0 = np.array([1.0, -1.0, 0.0]), np.array([0.25 + 5e-13, 0.25, 0.0])
    assert minimize_pieces(b, st, 1.0, a1, a0, np.array([-1.0]), np.array([1.0])) == (0.5, 0.0, 1)


def test_quadratic_sublevel_of_an_infinite_level_is_the_whole_line_for_a_convex_quadratic_too():
    # x² <= inf holds everywhere (before the fix: c0/q = -inf/-inf gave (nan, nan), and minimize_pieces would drop
    # every piece); the finite levels beside it are untouched: x² <= 4 is [-2, 2]
    lo, hi = quadratic_sublevel(np.array([1.0, 1.0]), np.array([0.0, 0.0]), np.array([0.0, 0.0]),
                                np.array([np.inf, 4.0]))
    assert list(lo) == [-INF, -2.0] and list(hi) == [INF, 2.0]
