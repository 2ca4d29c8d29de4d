"""Kill tests for ``seadesign/design/true_limits.py`` (mutmut 3.8.1, issue 21).

``conflicts`` is held to feasibility oracles written here (a set of index sets that cannot hold together),
with the exact calls and text; ``active_limits`` and ``also_active`` to the forbidden-interval ends worked out
by hand: the elongation limit forbids |α|·s·max|τ| > B, the peak velocity limit r|q̇_l − sα τ̇_l| > B (eq. 7).
"""

from __future__ import annotations

import numpy as np
import pytest

import seadesign as sd
from seadesign.design.constraints import ElongationLimit, VelocityLimit
from seadesign.design.drive_limits import RmsCurrentLimit
from seadesign.design.problem import DesignProblem, as_tasks, normalised
from seadesign.design.true_limits import active_limits, also_active, conflicts

NAMES = ["a", "b", "c"]


def _oracle(bad):
    """``indices -> bool``: feasible unless the indices contain one of the ``bad`` sets; records its calls."""
    calls = []

    def feasible(idx):
        calls.append(tuple(idx))
        return not any(set(s) <= set(idx) for s in bad)

    return feasible, calls


def test_conflicts_empty_bounds():
    feasible, calls = _oracle([set()])  # even no limit at all is infeasible: the bounds are empty
    names, text = conflicts(feasible, NAMES, 0.0, 0.0123456789)
    assert names == ["min_compliance_rad_per_nm", "max_compliance_rad_per_nm"]
    assert text == "the compliance bounds [0, 0.0123457] rad/(N·m) are empty"
    assert calls == [()]


def test_conflicts_one_alone():
    feasible, calls = _oracle([{1}])
    names, text = conflicts(feasible, NAMES, 1e-4, 2.5)
    assert names == ["b"]
    assert text == "b alone excludes every compliance in the compliance bounds [0.0001, 2.5] rad/(N·m)"
    assert calls == [(), (0,), (1,), (2,)]


def test_conflicts_several_alone():
    feasible, calls = _oracle([{0}, {2}])
    names, text = conflicts(feasible, NAMES, 0.0, 1.0)
    assert names == ["a", "c"]
    assert text == "a, c each alone exclude every compliance in the compliance bounds [0, 1] rad/(N·m)"


def test_conflicts_pairs():
    feasible, calls = _oracle([{0, 2}, {1, 2}])
    names, text = conflicts(feasible, NAMES, 0.0, 1.0)
    assert names == ["a", "c", "b"]  # each name once, in the order the pairs name them
    assert text == "no compliance meets both of a and c; b and c"
    assert calls == [(), (0,), (1,), (2,), (0, 1), (0, 2), (1, 2)]  # every pair once, i < j


def test_conflicts_one_pair_of_two_limits():
    feasible, calls = _oracle([{0, 1}])
    names, text = conflicts(feasible, ["x", "y"], 0.0, 1.0)
    assert names == ["x", "y"] and text == "no compliance meets both of x and y"
    assert calls == [(), (0,), (1,), (0, 1)]


def test_conflicts_only_all_together():
    feasible, calls = _oracle([{0, 1, 2}])
    names, text = conflicts(feasible, NAMES, 0.0, 1.0)
    assert names == ["a", "b", "c"] and isinstance(names, list)
    assert text == "each limit and each pair of limits can be met, but not a, b, c together"


# ---------------------------------------------------------------- active_limits, also_active

SINE = sd.LoadTrajectory.sinusoid(2.0)
ACT = sd.ActuatorParams.table_i()


def _problem(scales):
    return DesignProblem(normalised(as_tasks(SINE, None)), ACT, 1, None, list(scales), "sum")


PEAK = float(np.max(np.abs(SINE.torque_nm)))


def test_elongation_active_at_either_scale_end():
    bound = 0.2
    prob = _problem([0.9, 1.1])
    elong = ElongationLimit(bound)
    # forbidden: |s α| max|τ| > B, the ends ±B/(s·peak) per scale
    for s in (0.9, 1.1):
        end = bound / (s * PEAK)
        assert active_limits(prob, [elong], end) == ("max_elongation_rad",)
        assert active_limits(prob, [elong], -end) == ("max_elongation_rad",)  # the other end, negative
        # within the 1e-9 relative tolerance: active; 3e-9 away: not
        assert active_limits(prob, [elong], end * (1 + 0.5e-9)) == ("max_elongation_rad",)
        assert active_limits(prob, [elong], end * (1 - 0.5e-9)) == ("max_elongation_rad",)
        assert active_limits(prob, [elong], end * (1 + 3e-9)) == ()
        assert active_limits(prob, [elong], end * (1 - 3e-9)) == ()
    assert active_limits(prob, [elong], 0.5 * bound / PEAK) == ()  # between the ends
    assert active_limits(prob, [elong], 0.0) == ()


def _velocity_ends(bound, scale=1.0):
    """Where r|q̇_l − sα τ̇_l| = B (eq. 7), the ends of each sample's allowed interval, sorted, finite."""
    r, qd, td = ACT.gear_ratio, SINE.velocity_rad_per_s, SINE.torque_rate_nm_per_s
    m = td != 0
    e = np.concatenate(((r * qd[m] - bound) / (r * scale * td[m]), (r * qd[m] + bound) / (r * scale * td[m])))
    return np.sort(e)


def test_peak_velocity_active_at_a_sample_end_and_not_between():
    bound = 0.6 * ACT.gear_ratio * float(np.max(np.abs(SINE.velocity_rad_per_s)))
    prob = _problem([1.0])
    vel = VelocityLimit(bound)
    ends = _velocity_ends(bound)
    for e in ends[[0, ends.size // 3, -1]]:
        assert active_limits(prob, [vel], float(e)) == ("max_velocity_rad_per_s (peak)",)
    gaps = np.diff(ends) / np.abs(ends[1:])
    j = int(np.argmax(gaps))
    assert gaps[j] > 1e-6  # a gap far wider than the tolerance
    assert active_limits(prob, [vel], float(0.5 * (ends[j] + ends[j + 1]))) == ()


def test_quadratic_limits_are_skipped_and_the_order_is_the_constraints():
    bound = 0.2
    prob = _problem([1.0])
    end = bound / PEAK
    rms = RmsCurrentLimit(1e-9)  # skipped: a quadratic per piece, never "active" by an interval end
    rms_v = VelocityLimit(1e-9, p=2.0)
    vbound = 0.6 * ACT.gear_ratio * float(np.max(np.abs(SINE.velocity_rad_per_s)))
    vel = VelocityLimit(vbound)
    e = float(_velocity_ends(vbound)[0])
    assert active_limits(prob, [rms, rms_v, ElongationLimit(bound)], end) == ("max_elongation_rad",)
    # both active at once: the elongation whose end is the velocity's end (bound chosen to match)
    both = ElongationLimit(abs(e) * PEAK)
    assert active_limits(prob, [vel, rms, both], e) == ("max_velocity_rad_per_s (peak)", "max_elongation_rad")
    assert active_limits(prob, [both, vel], e) == ("max_elongation_rad", "max_velocity_rad_per_s (peak)")
    # a limit is named once, however many scenarios rest against it
    prob2 = _problem([1.0, 1.0])
    assert active_limits(prob2, [ElongationLimit(bound)], end) == ("max_elongation_rad",)


def test_also_active():
    bound = 0.2
    prob = _problem([1.0])
    cons = [ElongationLimit(bound)]
    end = bound / PEAK
    # no limit moved the optimum: none reported, even one at an interval end
    assert also_active(prob, cons, end, ()) == ()
    assert also_active(prob, cons, end, []) == ()
    # a limit moved it: that one, then those resting against an end
    out = also_active(prob, cons, end, ["max_voltage_v"])
    assert out == ("max_voltage_v", "max_elongation_rad") and isinstance(out, tuple)
    assert also_active(prob, cons, 0.5 * end, ("max_voltage_v",)) == ("max_voltage_v",)


@pytest.mark.parametrize("alpha", [1e-3, 3e-3])
def test_active_limits_tolerance_is_relative(alpha):
    # an elongation end at alpha (bound = alpha·peak): 0.5e-9·alpha away is active at either magnitude of alpha,
    # 3e-9·alpha away is not (the tolerance scales with |alpha|)
    prob = _problem([1.0])
    elong = ElongationLimit(alpha * PEAK)
    end = elong.bound / PEAK
    assert active_limits(prob, [elong], end + 0.5e-9 * end) == ("max_elongation_rad",)
    assert active_limits(prob, [elong], end + 3e-9 * end) == ()


def test_the_absolute_floor_of_the_tolerance_at_zero_compliance():
    # at α = 0 the tolerance is its floor 1e-300 (0·1e-9 + 1e-300): an end exactly 1e-300 away is active (the
    # comparison is <=), on either side. The bound below is the one whose B/peak rounds to 1e-300 exactly
    # (found once by stepping B in ulps; asserted here so that the test cannot pass vacuously).
    bound = 4.998903417374228e-300
    assert bound / PEAK == 1e-300
    prob = _problem([1.0])
    assert active_limits(prob, [ElongationLimit(bound)], 0.0) == ("max_elongation_rad",)
    # and a bound of 0 (a rigid spring): the ends ±0 are at α = 0 itself
    assert active_limits(prob, [ElongationLimit(0.0)], 0.0) == ("max_elongation_rad",)
    # 3e-300 away is outside the floor
    assert active_limits(prob, [ElongationLimit(3.0 * bound)], 0.0) == ()


def test_a_loose_friction_kept_limit_is_not_active_at_a_standstill_window():
    """A sinusoid's motor rests at one compliance for every sample: α = q̇_l/τ̇_l (eq. 7, q̇_m = 0).

    With Coulomb friction kept, the torque and current limits are split at those windows; a bound of 1e9 forbids
    nothing, so nothing is active there (the split leaves empty pieces at the window's ends, which must not count).
    """
    act = ACT.replace(coulomb_nm=0.05)
    prob = DesignProblem(normalised(as_tasks(SINE, None)), act, 1, None, [1.0], "sum")
    m = SINE.torque_rate_nm_per_s != 0
    rest = SINE.velocity_rad_per_s[m] / SINE.torque_rate_nm_per_s[m]
    assert np.ptp(rest) <= 1e-12 * np.abs(rest).max()  # one compliance for every sample (a pure sinusoid)
    alpha = float(np.median(rest))
    from seadesign.design.constraints import TorqueLimit
    from seadesign.design.drive_limits import CurrentLimit
    for con in (TorqueLimit(1e9), CurrentLimit(1e9)):
        assert active_limits(prob, [con], alpha) == ()
        assert active_limits(prob, [con], float(np.nextafter(alpha, np.inf))) == ()


def _bound_for_end(end):
    """The elongation bound B whose end B/peak rounds to ``end`` exactly (stepping B by ulps from end·peak)."""
    b = end * PEAK
    for _ in range(64):
        if b / PEAK == end:
            return b
        b = np.nextafter(b, np.inf) if b / PEAK < end else np.nextafter(b, -np.inf)
    raise AssertionError("no bound found")  # pragma: no cover


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_an_end_exactly_at_the_tolerance_is_active(sign):
    # α = ±2^-1000: tol = 1e-9·2^-1000 + 1e-300, and α + tol is exact (α is a multiple of the ulp 2^-1049 of
    # numbers near 1e-300), so the end α + tol is exactly tol away: active (<=). With sign +1 the end is the
    # lower end of the forbidden (B/peak, inf); with -1 the upper end of (-inf, -B/peak); the mirror end is
    # 2|α| away, outside.
    a = 2.0 ** -1000
    tol = 1e-9 * a + 1e-300
    end = a + tol
    assert end - a == tol
    bound = _bound_for_end(end)
    prob = _problem([1.0])
    assert active_limits(prob, [ElongationLimit(bound)], sign * a) == ("max_elongation_rad",)
    assert active_limits(prob, [ElongationLimit(float(np.nextafter(bound, np.inf)) * (1 + 1e-15))], sign * a) == ()
