"""The batch pair solver's parts, each against a second computation: the two-weight kink argmin against a dense
grid, the pilot-sample peak limits against every sample, and the direction-dependent efficiency against
design_spring and against eq. 9 written out per sample."""

import math
import warnings

import numpy as np
import pytest

from seadesign import _pair_kernels, pairs
from seadesign.catalogue import load_catalogue
from seadesign.data import gait
from seadesign.design import InfeasibleDesignError, design_spring
from seadesign.design.exact import argmin_sorted_batch
from seadesign.design.problem import Task
from seadesign._pair_kernels import argmin_two_weights
from seadesign.pairs import pair_arrays, solve_pairs
from seadesign.plausibility import PlausibilityWarning
from seadesign.selection import drive_actuator, drive_limits

BODY_KG, BELT = 20.0, 5.44
TASKS = [Task(gait("walk_Winter", "ankle", BODY_KG), 0.7, name="walk"),
         Task(gait("stairAscent_Riener", "ankle", BODY_KG), 0.3, name="stairs")]
STAGE = dict(output_ratio=BELT, output_efficiency=0.95)
ELONG = 0.3
PEAK_ONLY = ("velocity", "voltage", "torque", "elongation")


@pytest.fixture(scope="module")
def cat():
    return load_catalogue()


@pytest.fixture(scope="module")
def arrays(cat):
    return pair_arrays(cat, coulomb_friction_nm=0.002, **STAGE)


def _objective(a2, a1, z, w1, w2, s1, s2, x):
    """The two-weight objective on a grid ``x`` (rows: problems), written directly."""
    x = np.asarray(x)
    kinks = np.abs(x[..., None] - z) @ w1, np.abs(x[..., None] - z) @ w2
    return a2[:, None] * x * x + a1[:, None] * x + s1[:, None] * kinks[0] + s2[:, None] * kinks[1]


def test_two_weight_argmin_against_a_dense_grid():
    rng = np.random.default_rng(3)
    K, k = 200, 40
    z = np.sort(rng.normal(0.0, 1.0, k))
    w1, w2 = rng.uniform(0, 1, k), rng.uniform(0, 1, k) * (rng.uniform(size=k) < 0.7)
    a2 = rng.uniform(0, 2, K) * (rng.uniform(size=K) < 0.9)  # some problems piecewise linear (a2 = 0)
    a1 = rng.normal(0, 20, K)
    s1, s2 = rng.uniform(0, 1, K), rng.uniform(0, 3, K)
    s1[:10] = s2[:10] = 0.0  # weightless kinks
    lo, hi = rng.uniform(-3, 0, K), rng.uniform(0, 3, K)
    cums = (np.concatenate(([0.0], np.cumsum(w1))), np.concatenate(([0.0], np.cumsum(w2))))
    x = argmin_two_weights(a2, a1, z, cums, (s1, s2), lo, hi)
    assert np.all((x >= lo) & (x <= hi))
    grid = lo[:, None] + (hi - lo)[:, None] * np.linspace(0, 1, 20001)
    best = _objective(a2, a1, z, w1, w2, s1, s2, grid).min(axis=1)
    at_x = _objective(a2, a1, z, w1, w2, s1, s2, x[:, None])[:, 0]
    assert np.all(at_x <= best + 1e-9 * (1 + np.abs(best)))  # no grid point is better
    # with the second set weightless it is the package's one-weight batch argmin
    x1 = argmin_two_weights(a2, a1, z, cums, (s1, np.zeros(K)), lo, hi)
    assert np.allclose(x1, argmin_sorted_batch(a2, a1, z, cums[0], s1, lo, hi), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("limits", [PEAK_ONLY, pairs.PAIR_LIMITS])
def test_pilot_samples_give_the_every_sample_answer(arrays, monkeypatch, limits):
    """Peak limits on the pilot's samples, then checked, against the intervals on every sample throughout."""
    fast = solve_pairs(arrays, TASKS, limits=limits, max_elongation_rad=ELONG, progress=False)
    monkeypatch.setattr(_pair_kernels._PeakLimits, "pick_samples", lambda self, pilot: None)  # keep every sample
    ref = solve_pairs(arrays, TASKS, limits=limits, max_elongation_rad=ELONG, progress=False)
    assert ref["counts"]["solved_on_every_sample"] == 0
    assert np.array_equal(fast["feasible"], ref["feasible"]) and fast["counts"]["feasible"] > 100
    assert list(fast["binding"]) == list(ref["binding"])
    f = fast["feasible"]
    for k in ("compliance_rad_per_nm", "energy_j", "peak_voltage_v", "peak_torque_nm"):
        assert np.allclose(fast[k][f], ref[k][f], rtol=1e-12, atol=0), k
    # a reason found on the pilot's samples may name another conflict than every sample's, but a true one
    differ = np.flatnonzero(fast["reason"] != ref["reason"])
    assert differ.size < 0.2 * (~f).sum()
    for k in np.random.default_rng(2).choice(differ, min(8, differ.size), replace=False):
        names = fast["reason"][k].split(", ")
        alphas = np.concatenate(([0.0], np.geomspace(1e-7, 1.0, 6000)))
        assert not _named_limits_met(arrays, k, names, alphas).any(), (k, fast["reason"][k], ref["reason"][k])


def _named_limits_met(p, k, names, alphas):
    """Where the named limits all hold, per compliance, from pair ``k``'s constants and eqs. 7, 1 and 5 per sample."""
    a = np.asarray(alphas)[:, None]
    r, J, b, eta = p["gear_ratio"][k], p["inertia_kg_m2"][k], p["viscous_nm_s_per_rad"][k], p["efficiency"][k]
    kt, R = p["torque_constant_nm_per_a"][k], p["resistance_ohm"][k]
    ok = np.ones(a.shape[0], dtype=bool)
    for t in TASKS:
        tr = t.trajectory
        vm = r * (tr.velocity_rad_per_s - a * tr.torque_rate_nm_per_s)
        t0 = J * r * (tr.acceleration_rad_per_s2 - a * tr.torque_accel_nm_per_s2) + b * vm - tr.torque_nm / (r * eta)
        checks = {"velocity": np.abs(vm).max(axis=1) <= p["max_speed_rad_per_s"][k] * (1 + 1e-9),
                  "voltage": np.abs(R * t0 / kt + kt * vm).max(axis=1) <= p["voltage_v"][k] * (1 + 1e-9),
                  "torque": np.abs(t0).max(axis=1) <= p["max_torque_nm"][k] * (1 + 1e-9),
                  "elongation": a[:, 0] * np.abs(tr.torque_nm).max() <= ELONG * (1 + 1e-9),
                  "min_compliance": a[:, 0] >= 0}
        for n in names:
            ok &= checks[n]
    return ok


def _dd_reference(cat, motor, gearbox, alphas):
    """Eq. 9 with a direction-dependent efficiency, per sample, and the limits, from the records directly.

    η̄ = 2η/(1 + η²) in eq. 1 and the load power; per-sample Coulomb level μ_i = μ + c_l|τ_l,i|/r with
    c_l = (1/η - η)/2 in eq. 9's μ_i²/k_m² and μ_i(1 + 2b/k_m²)|q̇_m| (seadesign.parameters, with_gear_efficiency).
    """
    m, g = cat.motors[motor], cat.gearboxes[gearbox]
    eta = g.efficiency * 0.95
    eb, cl = 2 * eta / (1 + eta * eta), 0.5 * (1 / eta - eta)
    r, J = g.ratio * BELT, m.rotor_inertia_kg_m2 + g.input_inertia_kg_m2
    b = m.viscous_nm_s_per_rad if math.isfinite(m.viscous_nm_s_per_rad) else \
        m.torque_constant_nm_per_a * m.no_load_current_a / m.no_load_speed_rad_per_s
    mu = (m.coulomb_friction_nm if math.isfinite(m.coulomb_friction_nm) else 0.0) + 0.002
    kt, R = m.torque_constant_nm_per_a, m.model_resistance_ohm
    speed = m.max_speed_rad_per_s if math.isfinite(m.max_speed_rad_per_s) else m.no_load_speed_rad_per_s
    km2 = kt * kt / R
    a = np.asarray(alphas)[:, None]
    energy, ok = np.zeros(a.shape[0]), np.ones(a.shape[0], dtype=bool)
    for t in TASKS:
        tr = t.trajectory
        tau = tr.torque_nm
        vm = r * (tr.velocity_rad_per_s - a * tr.torque_rate_nm_per_s)
        am = r * (tr.acceleration_rad_per_s2 - a * tr.torque_accel_nm_per_s2)
        t0 = J * am + b * vm - tau / (r * eb)
        mui = mu + cl * np.abs(tau) / r
        e = t0 ** 2 / km2 + mui ** 2 / km2 + mui * (1 + 2 * b / km2) * np.abs(vm) + b * vm ** 2 \
            - tau * tr.velocity_rad_per_s / eb
        energy += t.weight * tr.dt_s * e.sum(axis=1)
        ok &= np.abs(vm).max(axis=1) <= speed * (1 + 1e-9)
        ok &= np.abs(R * t0 / kt + kt * vm).max(axis=1) <= m.nominal_voltage_v * (1 + 1e-9)
        if math.isfinite(m.max_torque_nm):
            ok &= np.abs(t0).max(axis=1) <= m.max_torque_nm * (1 + 1e-9)
        ok &= np.abs(a[:, 0]) * np.abs(tau).max() <= ELONG * (1 + 1e-9)
    return energy / sum(t.weight for t in TASKS), ok


@pytest.fixture(scope="module")
def dd(arrays):
    return solve_pairs(arrays, TASKS, limits=PEAK_ONLY, max_elongation_rad=ELONG, direction_dependent=True,
                       progress=False)


def test_direction_dependent_batch_is_design_springs_program(cat, arrays, dd):
    """A few pairs designed one by one by design_spring with the direction-dependent actuator: the same optimum."""
    const = solve_pairs(arrays, TASKS, limits=PEAK_ONLY, max_elongation_rad=ELONG, progress=False)
    f = np.flatnonzero(dd["feasible"])
    rng = np.random.default_rng(5)
    pick = list(f[np.argsort(dd["energy_j"][f])[:2]]) + list(rng.choice(f, 4, replace=False))
    wsum = sum(t.weight for t in TASKS)
    for k in pick:
        m, g = arrays["motor"][k], arrays["gearbox"][k]
        act = drive_actuator(cat, m, g, coulomb_friction_nm=0.002, direction_dependent=True, **STAGE)
        assert act.gear_load_coulomb_fraction > 0
        d = design_spring(TASKS, act, **drive_limits(cat, m, g, limits=PEAK_ONLY, max_elongation_rad=ELONG))
        assert d.spring.compliance_rad_per_nm == pytest.approx(dd["compliance_rad_per_nm"][k], rel=1e-8, abs=1e-15)
        assert d.energy_convex_j / wsum == pytest.approx(dd["energy_j"][k], rel=1e-9)
        if const["feasible"][k]:  # the batch did not use the constant efficiency: that program's optimum differs
            assert abs(const["energy_j"][k] - dd["energy_j"][k]) > 1e-6 * abs(dd["energy_j"][k])


def test_direction_dependent_optima_against_eq9_per_sample(cat, arrays, dd):
    f = np.flatnonzero(dd["feasible"])
    rng = np.random.default_rng(6)
    for k in rng.choice(f, 4, replace=False):
        m, g, x = arrays["motor"][k], arrays["gearbox"][k], dd["compliance_rad_per_nm"][k]
        e_x, ok_x = _dd_reference(cat, m, g, [x])
        assert ok_x[0] and e_x[0] == pytest.approx(dd["energy_j"][k], rel=1e-9)
        grid = np.concatenate((np.linspace(0.0, 3.0 * x, 8001), x * (1.0 + np.linspace(-1e-3, 1e-3, 2001))))
        e, ok = _dd_reference(cat, m, g, grid)
        assert dd["energy_j"][k] <= e[ok].min() * (1 + 1e-9) + 1e-12


def test_direction_dependent_refusals_against_eq9_per_sample(cat, arrays, dd):
    """Pairs the direction-dependent batch finds infeasible (by a bound or the peak limits): no feasible grid point,
    and design_spring refuses them too."""
    bad = np.flatnonzero(~dd["feasible"] & np.isfinite(arrays["efficiency"]))
    rng = np.random.default_rng(7)
    for k in rng.choice(bad, 6, replace=False):
        m, g = arrays["motor"][k], arrays["gearbox"][k]
        _, ok = _dd_reference(cat, m, g, np.concatenate(([0.0], np.geomspace(1e-6, ELONG / 5.0, 3000))))
        assert not ok.any(), (m, g, dd["reason"][k])
        with warnings.catch_warnings(), pytest.raises(InfeasibleDesignError):
            warnings.simplefilter("ignore", PlausibilityWarning)  # a 6 V motor's speed limit above its no-load speed
            act = drive_actuator(cat, m, g, coulomb_friction_nm=0.002, direction_dependent=True, **STAGE)
            design_spring(TASKS, act, **drive_limits(cat, m, g, limits=PEAK_ONLY, max_elongation_rad=ELONG))
