"""The fast paths of the true-model design held to the general ones they replace.

* the 1-D kernel (:func:`~seadesign.design.intervals.minimize_pieces`, its one-interval path and
  :func:`~seadesign.design.intervals.minimize_rows`) against the sort-every-end algorithm it
  replaced, written out again below;
* eq. 8's pieces from the cached prefix sums (:mod:`seadesign.design.true_pieces`) against the
  per-event changes written out from the per-sample channels;
* the vectorised gear-ratio sweep against ``design_spring(model="true")`` ratio by ratio, with
  binding and infeasible limits, a direction-dependent gear and several tasks.
"""

import math

import numpy as np
import pytest

import seadesign as sd
from seadesign.design import InfeasibleDesignError, design_spring
from seadesign.design.batch import design_gear_ratios
from seadesign.design.intervals import feasible_set, in_set, minimize_pieces, minimize_rows, quadratic_sublevel


def _old_minimize(breaks, state_of_point, a2, a1, a0, set_lo, set_hi, sublevels=()):
    """The kernel as it was: every elementary end sorted with np.unique, each elementary interval tested by its mid."""
    if set_lo.size == 0:
        return None
    lower, upper = float(set_lo[0]), float(set_hi[-1])
    inner = breaks[(breaks >= lower) & (breaks <= upper)]
    ends = np.unique(np.concatenate((inner, set_lo, set_hi[np.isfinite(set_hi)])))
    pts = ends[in_set(ends, set_lo, set_hi)]
    j = np.searchsorted(breaks, pts)
    at_break = (j < breaks.size) & (breaks[np.minimum(j, breaks.size - 1)] == pts) if breaks.size else np.zeros(
        pts.size, dtype=bool)
    pts_at_break, pts = pts[at_break], pts[~at_break]

    def meets(k, x):
        ok = np.ones(x.shape, dtype=bool)
        for c2, c1, c0, level in sublevels:
            ok &= c2 * x * x + c1[k] * x + c0[k] <= level
        return ok

    pk = state_of_point(pts)
    ok = meets(pk, pts)
    pts, pk = pts[ok], pk[ok]
    left = ends
    right = np.concatenate((ends[1:], [np.inf])) if not math.isfinite(upper) else ends[1:]
    left = left[: right.size]
    mid = np.where(np.isfinite(right), 0.5 * (left + right), left + np.maximum(1.0, abs(left)))
    seg_ok = (right > left) & in_set(mid, set_lo, set_hi)
    left, right, mid = left[seg_ok], right[seg_ok], mid[seg_ok]
    k = np.searchsorted(breaks, mid, side="left")
    lo, hi = left.copy(), right.copy()
    for c2, c1, c0, level in sublevels:
        slo, shi = quadratic_sublevel(c2, c1[k], c0[k], level)
        lo, hi = np.maximum(lo, slo), np.minimum(hi, shi)
    live = lo <= hi
    lo, hi, k, left, right = lo[live], hi[live], k[live], left[live], right[live]
    if a2 > 0:
        seg_x, seg_k = np.clip(-a1[k] / (2.0 * a2), lo, hi), k
    else:
        seg_x, seg_k = np.concatenate((lo, hi)), np.concatenate((k, k))
        left, right = np.concatenate((left, left)), np.concatenate((right, right))
        grows = np.isinf(seg_x) & (a2 == 0) & (a1[seg_k] * np.sign(seg_x) >= 0)
        seg_x, seg_k, left, right = seg_x[~grows], seg_k[~grows], left[~grows], right[~grows]
    step = np.minimum(0.25 * (right - left), 1e-12 * np.maximum(np.abs(seg_x), 1e-300))
    seg_x = np.where(seg_x <= left, left + step, np.where(seg_x >= right, right - step, seg_x))
    if seg_x.size == 0 and pts.size == 0 and pts_at_break.size:
        pts = pts_at_break
        pk = state_of_point(pts)
        ok = meets(pk, pts)
        pts, pk = pts[ok], pk[ok]
    cand_x, cand_k = np.concatenate((pts, seg_x)), np.concatenate((pk, seg_k))
    if cand_x.size == 0:
        return None
    value = a2 * cand_x * cand_x + a1[cand_k] * cand_x + a0[cand_k]
    best = float(np.min(value))
    tie = value <= best + 1e-12 * max(abs(best), 1e-300) + 1e-300
    j = int(np.flatnonzero(tie)[np.argmin(cand_x[tie])])
    return float(cand_x[j]), float(value[j]), int(cand_k[j])


def _random_kernel_case(rng):
    nb = int(rng.integers(0, 14))
    breaks = np.sort(np.round(rng.uniform(-5, 5, nb), int(rng.integers(0, 3))))  # repeats and shared ends
    enters = np.sort(breaks[rng.random(nb) < 0.5])

    def state_of_point(x):
        x = np.asarray(x)
        at = np.searchsorted(enters, x, side="right") - np.searchsorted(enters, x, side="left")
        return np.searchsorted(breaks, x, side="left") + at

    a2 = float(rng.choice([1.0, 0.0, -0.5, 2.0], p=[0.6, 0.15, 0.1, 0.15]))
    a1, a0 = rng.normal(size=nb + 1) * 3, rng.normal(size=nb + 1)
    if rng.random() < 0.3:  # exact ties between pieces
        a1, a0 = np.round(a1), np.round(a0)
    nf = int(rng.integers(0, 8))
    fl = np.round(rng.uniform(-6, 6, nf), 1)
    fh = fl + np.round(rng.exponential(1.5, nf), 1)
    if nf and rng.random() < 0.5:
        fl[0] = -np.inf
    if nf > 1 and rng.random() < 0.5:
        fh[1] = np.inf
    lower = float(np.round(rng.uniform(-4, 0), 1))
    upper = float(rng.choice([np.inf, np.round(rng.uniform(0, 5), 1)]))
    if a2 <= 0 and upper == np.inf:
        upper = 4.0
    sub = ((0.5, rng.normal(size=nb + 1), rng.normal(size=nb + 1), 2.0),) if rng.random() < 0.3 else ()
    return breaks, state_of_point, a2, a1, a0, fl, fh, lower, upper, sub


def test_feasible_set_against_point_membership():
    rng = np.random.default_rng(4)
    for _ in range(3000):
        *_, fl, fh, lower, upper, _ = _random_kernel_case(rng)
        lo, hi = feasible_set(fl, fh, lower, upper)
        assert np.all(lo <= hi) and np.all(hi[:-1] < lo[1:])
        probe = np.unique(np.concatenate((fl, fh, [lower, upper], rng.uniform(-7, 7, 200))))
        probe = np.concatenate((probe, np.nextafter(probe, -np.inf), np.nextafter(probe, np.inf)))
        probe = probe[np.isfinite(probe)]
        allowed = (probe >= lower) & (probe <= upper)
        for a, b in zip(fl, fh):
            allowed &= ~((probe > a) & (probe < b))
        assert np.array_equal(in_set(probe, lo, hi), allowed)


def test_minimize_pieces_matches_the_algorithm_it_replaced():
    """Same minimiser, value and state on 20 000 random cases (repeats, ties, sublevels, isolated points)."""
    rng = np.random.default_rng(0)
    differ = 0
    for _ in range(20000):
        breaks, sop, a2, a1, a0, fl, fh, lower, upper, sub = _random_kernel_case(rng)
        set_lo, set_hi = feasible_set(fl, fh, lower, upper)
        try:
            old = _old_minimize(breaks, sop, a2, a1, a0, set_lo, set_hi, sub)
        except ValueError:
            old = "unbounded"
        try:
            new = minimize_pieces(breaks, sop, a2, a1, a0, set_lo, set_hi, sub)
        except ValueError:
            new = "unbounded"
        if new == old:
            continue
        # the old mid test could take an elementary interval one ulp outside the set: the new point is in it
        differ += 1
        assert isinstance(new, tuple) and isinstance(old, tuple)
        assert new[1] == pytest.approx(old[1], rel=1e-12, abs=1e-12)
        assert new[0] == pytest.approx(old[0], rel=1e-12, abs=1e-15)
        assert in_set(np.array([new[0]]), set_lo, set_hi)[0]
    assert differ <= 3


def test_minimize_rows_matches_minimize_pieces_row_by_row():
    rng = np.random.default_rng(2)
    for _ in range(400):
        nb = int(rng.integers(0, 30))
        breaks = np.sort(np.round(rng.uniform(-5, 5, nb), int(rng.integers(0, 3))))
        enters = np.sort(breaks[rng.random(nb) < 0.5])

        def sop(x):
            x = np.asarray(x)
            at = np.searchsorted(enters, x, side="right") - np.searchsorted(enters, x, side="left")
            return np.searchsorted(breaks, x, side="left") + at

        K = int(rng.integers(1, 6))
        a2 = rng.uniform(0.1, 3.0, K)
        a1, a0 = rng.normal(size=(K, nb + 1)) * 3, rng.normal(size=(K, nb + 1))
        if rng.random() < 0.3:
            a1, a0 = np.round(a1), np.round(a0)
        lo = float(rng.choice(np.concatenate((breaks, [-1.0, 0.0])))) if rng.random() < 0.5 else float(
            np.round(rng.uniform(-4, 0), 1))
        hi = float(rng.choice([np.inf, lo, lo + float(np.round(rng.exponential(2.0), 1))]))
        x, v = minimize_rows(breaks, sop, a2, a1, a0, lo, hi)
        for j in range(K):
            ref = minimize_pieces(breaks, sop, float(a2[j]), a1[j], a0[j], np.array([lo]), np.array([hi]))
            assert (x[j], v[j]) == ref[:2]


def _old_pieces(blk):
    """Eq. 8's (a1, a0) in every state from each event's change, computed from the per-sample channels."""
    i, win = blk.win.moving, blk.win
    mu, T0, T1, u, v = (np.concatenate((a[i], a[i])) for a in (blk.mu, blk.T0, blk.T1, blk.u, blk.v))
    s_from = np.concatenate((win.below, np.zeros(i.size)))
    s_to = np.concatenate((np.zeros(i.size), -win.below))
    ds, c_from, c_to = s_to - s_from, T0 + mu * s_from, T0 + mu * s_to
    d1 = (blk.w * mu * ds * (2.0 * T1 / blk.km2 + v))[win.order]
    d0 = (blk.w * ((c_to * c_to - c_from * c_from) / blk.km2 + mu * ds * u))[win.order]
    c = blk.T0 + blk.mu * blk.s0
    a1 = blk.w * float(np.sum(2.0 * blk.T1 * c / blk.km2 + blk.T1 * blk.u + c * blk.v))
    a0 = blk.w * float(np.sum(c * c / blk.km2 + c * blk.u))
    a2 = blk.w * float(np.sum(blk.T1 * blk.T1 / blk.km2 + blk.T1 * blk.v))
    return a2, np.concatenate(([a1], a1 + np.cumsum(d1))), np.concatenate(([a0], a0 + np.cumsum(d0)))


@pytest.mark.parametrize("seed", range(6))
def test_prefix_sum_pieces_match_the_per_event_changes(seed):
    from seadesign.design import true_model
    from seadesign.design.problem import DesignProblem, as_tasks, normalised

    rng = np.random.default_rng(seed)
    traj = _spring_like(rng, n=int(rng.integers(50, 400)))
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=float(rng.uniform(0.0, 0.2)),
                                              gear_ratio=float(rng.uniform(5, 200)))
    if seed % 2:
        act = act.with_gear_efficiency(float(rng.uniform(0.6, 0.95)), direction_dependent=True)
    scales = [1.0] if seed < 3 else [0.9, 1.0, 1.1]
    problem = DesignProblem(normalised(as_tasks(traj, None)), act, 1, None, scales, "sum")
    for sc in problem.scenarios:
        blk = true_model._Block(sc)
        a2, a1, a0 = _old_pieces(blk)
        b1, b0 = blk.energy_pieces()
        size = blk.w * float(np.sum(np.abs(blk.T0) * (np.abs(blk.T0) / blk.km2 + np.abs(blk.u)))) + 1e-300
        assert blk.a2 == pytest.approx(a2, rel=1e-10)
        assert np.max(np.abs(b1 - a1)) <= 1e-10 * (np.max(np.abs(a1)) + 1e-300)
        assert np.max(np.abs(b0 - a0)) <= 1e-10 * (np.max(np.abs(a0)) + size)
        d1, d0 = blk.energy_deltas()  # the several-scenario path: the same changes, event by event
        assert np.max(np.abs(np.cumsum(d1) - (a1[1:] - a1[0]))) <= 1e-10 * (np.max(np.abs(a1)) + 1e-300)


def _spring_like(rng, n=120, harmonics=4):
    t = np.arange(n) / n
    q, noise = np.zeros(n), np.zeros(n)
    for k in range(1, harmonics + 1):
        q += rng.normal() * 0.3 / k * np.sin(2 * np.pi * k * t + rng.uniform(0, 2 * np.pi))
        noise += rng.normal() * 10.0 / k * np.sin(2 * np.pi * k * t + rng.uniform(0, 2 * np.pi))
    tau = rng.uniform(50.0, 300.0) * q + rng.uniform(0.1, 1.0) * noise
    return sd.LoadTrajectory.from_samples(t, q, tau, periodic=True)


def _sweep_against_design_spring(traj, act, ratios, limits, weights=None):
    sweep = design_gear_ratios(traj, act, ratios, model="true", weights=weights, **limits)
    counts = {"feasible": 0, "infeasible": 0, "active": 0}
    for k, g in enumerate(ratios):
        a = act.replace(gear_ratio=float(g))
        try:
            d = design_spring(traj, a, model="true", weights=weights, **limits)
        except InfeasibleDesignError as exc:
            assert not sweep.feasible[k]
            assert sweep.conflicts[k] == tuple(exc.conflicts)
            counts["infeasible"] += 1
            continue
        assert sweep.feasible[k] and sweep.feasible_with_friction[k]
        counts["feasible"] += 1
        counts["active"] += bool(sweep.active[k])
        assert sweep.active[k] == tuple(d.active_constraints)
        assert sweep.compliance_rad_per_nm[k] == pytest.approx(d.compliance_rad_per_nm, rel=1e-9, abs=1e-15)
        assert sweep.energy_exact_j[k] == pytest.approx(d.energy_exact_j, rel=1e-9, abs=1e-12)
        assert sweep.energy_convex_j[k] == pytest.approx(d.energy_convex_j, rel=1e-9, abs=1e-12)
        assert sweep.peak_velocity_rad_per_s[k] == pytest.approx(d.peak_velocity_rad_per_s, rel=1e-9)
    return counts


@pytest.mark.parametrize("seed", range(5))
def test_vectorised_true_sweep_matches_design_spring_at_random_ratios(seed):
    rng = np.random.default_rng(100 + seed)
    traj = _spring_like(rng, n=int(rng.integers(80, 250)))
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=float(rng.uniform(0.0, 0.1)))
    if seed % 2:
        act = act.with_gear_efficiency(float(rng.uniform(0.7, 0.95)), direction_dependent=True)
    ratios = np.sort(rng.uniform(3.0, 250.0, 25))
    probe = design_gear_ratios(traj, act, ratios, model="true")  # the free optimum's peaks set binding limits
    ok = probe.feasible
    limits = dict(max_voltage_v=float(np.nanpercentile(probe.peak_voltage_v[ok], 50)),
                  max_velocity_rad_per_s=float(np.nanpercentile(probe.peak_velocity_rad_per_s[ok], 80)))
    if seed % 3 == 0:
        limits["max_torque_nm"] = float(np.nanpercentile(probe.peak_torque_nm[ok], 70))
    if seed == 4:
        limits["max_elongation_rad"] = 0.05
    counts = _sweep_against_design_spring(traj, act, ratios, limits)
    assert counts["feasible"] >= 2 and counts["active"] >= 1


def test_vectorised_true_sweep_exercises_binding_limits_and_several_tasks():
    from seadesign.book.benchmark import periodic_task

    rng = np.random.default_rng(7)
    traj = periodic_task(300)
    act = sd.ActuatorParams.table_i()
    ratios = np.sort(rng.uniform(5.0, 200.0, 30))
    counts = _sweep_against_design_spring(traj, act, ratios, dict(max_velocity_rad_per_s=60.0, max_voltage_v=5.0,
                                                                   max_elongation_rad=0.05))
    assert counts["active"] >= 1 and counts["infeasible"] >= 1 and counts["feasible"] >= 3
    tasks = [traj, _spring_like(rng, n=150)]
    both = _sweep_against_design_spring(tasks, act.with_gear_efficiency(0.85, direction_dependent=True), ratios[::3],
                                        dict(max_velocity_rad_per_s=True, max_voltage_v=24.0), weights=[0.7, 0.3])
    assert both["feasible"] >= 3
