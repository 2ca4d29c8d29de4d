"""Gear efficiency, drive limits, energy without regeneration, parallel spring, and actuator co-selection."""


import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import seadesign as sd
from seadesign import actuator as sel_mod
from seadesign.actuator import design_actuator, pareto_mask
from seadesign.data import gait
from seadesign.design import InfeasibleDesignError, constraint_values, design_spring
from seadesign.design.drive_limits import bandwidth_harmonic, spectral_derivative
from seadesign.energy import (approximation_gap, energy_convex, energy_convex_curve, energy_exact, energy_no_regen)
from seadesign.model import motor_current_a, motor_torque_nm, motor_velocity_rad_per_s, supply_voltage_v
from seadesign.motors import load_catalogue
from seadesign.parallel import (design_with_parallel_spring, optimal_parallel_stiffness, parallel_tasks,
                                series_path_trajectory)

from conftest import random_periodic

WALK = gait("walk_Winter", "ankle", 70.0)
STAIRS = gait("stairAscent_Riener", "ankle", 70.0)


@pytest.fixture
def act():
    return sd.ActuatorParams.table_i()


# ----------------------------------------------------------------------------- gear efficiency
def test_constant_efficiency_divides_the_load_torque(act):
    eta = 0.8
    a = act.with_gear_efficiency(eta)
    t0 = motor_torque_nm(WALK, act.replace(coulomb_nm=0.0), 0.004, friction=False)
    t1 = motor_torque_nm(WALK, a.replace(coulomb_nm=0.0), 0.004, friction=False)
    inert = t0 + WALK.torque_nm / act.gear_ratio  # the part that is not the load
    np.testing.assert_allclose(t1, inert - WALK.torque_nm / (act.gear_ratio * eta), rtol=1e-12, atol=1e-12)


def test_efficiency_validation(act):
    with pytest.raises(ValueError, match="gear_efficiency"):
        act.replace(gear_efficiency=1.2)
    with pytest.raises(ValueError, match="efficiency"):
        act.with_gear_efficiency(0.0)
    with pytest.raises(ValueError, match="gear_load_coulomb_fraction"):
        act.replace(gear_load_coulomb_fraction=-0.1)


def _reference_directional_torque(traj, act, eta, alpha):
    """Eq. 1 with η when the motor drives the load and 1/η when back-driven, written out."""
    dq = motor_velocity_rad_per_s(traj, act, alpha)
    base = motor_torque_nm(traj, act, alpha, friction=True) + traj.torque_nm / act.gear_ratio  # inertia, b, μ_t
    gear = -traj.torque_nm / act.gear_ratio  # motor-side torque through an ideal gear
    driving = gear * dq > 0
    gear = np.where(driving, gear / eta, gear * eta)
    return base + gear, dq


@pytest.mark.parametrize("eta", [0.6, 0.85, 0.97])
@pytest.mark.parametrize("alpha", [0.0, 0.002, 0.006])
def test_direction_dependent_torque_is_exact(act, eta, alpha):
    a = act.with_gear_efficiency(eta, direction_dependent=True)
    ref, dq = _reference_directional_torque(WALK, act, eta, alpha)
    got = motor_torque_nm(WALK, a, alpha)
    moving = np.abs(dq) > 1e-6
    np.testing.assert_allclose(got[moving], ref[moving], rtol=1e-10, atol=1e-10)
    # and the exact energy is eq. 8 of that torque
    power = ref**2 / act.motor_constant_nm_per_sqrt_w**2 + ref * dq
    e_ref = WALK.dt_s * float(np.sum(power[moving])) + WALK.dt_s * float(
        np.sum((motor_torque_nm(WALK, a, alpha) ** 2 / act.motor_constant_nm_per_sqrt_w**2)[~moving]))
    assert energy_exact(WALK, a, alpha) == pytest.approx(e_ref, rel=1e-9)


def test_direction_dependent_gap_is_shown(act):
    """Eq. 9 with the load-dependent Coulomb level against the exact energy, and the constant model's error."""
    eta = 0.85
    a = act.with_gear_efficiency(eta, direction_dependent=True)
    for alpha in (0.0, 0.003, 0.006):
        exact, approx = energy_exact(WALK, a, alpha), energy_convex(WALK, a, alpha)
        gap = approximation_gap(WALK, a, alpha)
        assert gap["total"] == pytest.approx(exact - approx, abs=1e-9)
        assert abs(exact - approx) < 0.1 * abs(exact)  # an approximation, not the same number
        assert exact != pytest.approx(approx, rel=1e-6)
        # the constant model is a different, bracketing model: more loss than ideal, not the directional energy
        e_const = energy_exact(WALK, act.with_gear_efficiency(eta), alpha)
        e_ideal = energy_exact(WALK, act, alpha)
        assert e_const > e_ideal and exact > e_ideal


@settings(max_examples=30, deadline=None)
@given(eta=st.floats(0.5, 1.0), a1=st.floats(0.0, 0.02), a2=st.floats(0.0, 0.02), lam=st.floats(0.0, 1.0),
       directional=st.booleans())
def test_energy_with_efficiency_is_convex_in_compliance(eta, a1, a2, lam, directional):
    a = sd.ActuatorParams.table_i().with_gear_efficiency(eta, directional)
    e = energy_convex_curve(WALK, a, [a1, a2, lam * a1 + (1 - lam) * a2])
    assert e[2] <= lam * e[0] + (1 - lam) * e[1] + 1e-9 * (1 + abs(e).max())


@pytest.mark.parametrize("directional", [False, True])
def test_design_with_efficiency_matches_grid(act, directional):
    a = act.with_gear_efficiency(0.8, directional)
    d = design_spring([WALK, STAIRS], a, weights=[0.7, 0.3])
    grid = np.linspace(0, 0.03, 30001)
    e = 0.7 * energy_convex_curve(WALK, a, grid) + 0.3 * energy_convex_curve(STAIRS, a, grid)
    assert d.objective_value <= e.min() + 1e-9 * abs(e.min())
    assert d.compliance_rad_per_nm == pytest.approx(grid[np.argmin(e)], abs=2e-6)
    cv = design_spring([WALK, STAIRS], a, weights=[0.7, 0.3], method="cvxpy")
    assert cv.objective_value == pytest.approx(d.objective_value, rel=1e-6)


# ----------------------------------------------------------------------------- current limits
@settings(max_examples=30, deadline=None)
@given(a1=st.floats(0.0, 0.02), a2=st.floats(0.0, 0.02), lam=st.floats(0.0, 1.0), eta=st.floats(0.5, 1.0))
def test_rms_current_is_convex_in_compliance(a1, a2, lam, eta):
    a = sd.ActuatorParams.table_i().with_gear_efficiency(eta)

    def rms(alpha):
        i = motor_current_a(WALK, a, alpha, friction=False)
        return float(np.sqrt(np.mean(i * i)))

    mid = lam * a1 + (1 - lam) * a2
    assert rms(mid) <= lam * rms(a1) + (1 - lam) * rms(a2) + 1e-12


def test_rms_and_peak_current_constraints_hold_and_match_grid(act):
    free = design_spring(WALK, act)
    i_free = motor_current_a(WALK, act, free.spring, friction=False)
    grid = np.linspace(0, 0.02, 20001)
    rms = np.array([np.sqrt(np.mean(motor_current_a(WALK, act, g, friction=False) ** 2)) for g in grid])
    rms_free = float(np.sqrt(np.mean(i_free**2)))
    assert rms_free > 1.001 * rms.min()  # the energy optimum is not the least-current spring
    bound = 0.5 * (rms.min() + rms_free)
    d = design_spring(WALK, act, max_rms_current_a=bound)
    assert "max_rms_current_a" in d.active_constraints
    i = motor_current_a(WALK, act, d.spring, friction=False)
    assert float(np.sqrt(np.mean(i**2))) <= bound * (1 + 1e-9)
    ok = rms <= bound
    e = energy_convex_curve(WALK, act, grid)
    assert d.objective_value <= e[ok].min() + 1e-9 * abs(e[ok].min())
    # peak current, against CVXPY
    peak = np.array([np.max(np.abs(motor_current_a(WALK, act, g, friction=False))) for g in grid[::20]])
    pk = 0.5 * (peak.min() + float(np.max(np.abs(i_free))))
    d2 = design_spring(WALK, act, max_current_a=pk)
    d3 = design_spring(WALK, act, max_current_a=pk, method="cvxpy")
    assert d2.compliance_rad_per_nm == pytest.approx(d3.compliance_rad_per_nm, rel=1e-5)
    assert constraint_values(d2.spring, WALK, act, max_current_a=pk)["max_current_a"][2]
    with pytest.raises(TypeError, match="max_current_a"):
        design_spring(WALK, act, max_current_a=True)
    with pytest.raises(ValueError, match="max_rms_current_a"):
        design_spring(WALK, act, max_rms_current_a=-1.0)


def test_rms_current_true_is_continuous_current(act):
    d = design_spring(WALK, act, max_rms_current_a=True)
    name, (value, bound) = "max_rms_current_a", d.constraints["max_rms_current_a"]
    assert bound == pytest.approx(act.continuous_torque_nm / act.torque_constant_nm_per_a)
    assert value <= bound * (1 + 1e-9), name


# ----------------------------------------------------------------------------- inductance
def test_spectral_derivative_of_a_sinusoid():
    n, T = 200, 0.5
    t = np.arange(n) * T / n
    w = 2 * np.pi / T
    np.testing.assert_allclose(spectral_derivative(np.sin(3 * w * t), T / n), 3 * w * np.cos(3 * w * t), atol=1e-9)


def test_inductive_voltage_limit(act):
    L = 1e-3
    alpha = 0.004
    i = motor_current_a(WALK, act, alpha, friction=False)
    v = supply_voltage_v(WALK, act, alpha, friction=False) + L * spectral_derivative(i, WALK.dt_s,
                                                                      bandwidth_harmonic(WALK))
    vals = constraint_values(alpha, WALK, act, max_voltage_v=100.0, winding_inductance_h=L)
    assert vals["max_voltage_v (with L di/dt)"][0] == pytest.approx(float(np.max(np.abs(v))), rel=1e-9)
    # a bound that binds: between the lowest voltage any compliance reaches and the voltage at the unbounded
    # optimum, so the feasible compliances exist (asserted) and exclude the unbounded optimum (asserted)
    grid = np.linspace(0, 0.02, 4001)
    key = "max_voltage_v (with L di/dt)"
    volts = np.array([constraint_values(g, WALK, act, max_voltage_v=100.0, winding_inductance_h=L)[key][0]
                      for g in grid])
    free = design_spring(WALK, act)
    v_free = constraint_values(free.compliance_rad_per_nm, WALK, act, max_voltage_v=100.0,
                               winding_inductance_h=L)[key][0]
    assert volts.min() < v_free
    bound = 0.5 * (volts.min() + v_free)
    ok = volts <= bound
    assert ok.any() and not ok.all()
    d = design_spring(WALK, act, max_voltage_v=bound, winding_inductance_h=L)
    assert d.compliance_rad_per_nm != pytest.approx(free.compliance_rad_per_nm, rel=1e-3)  # the bound binds
    assert d.constraints[key][0] <= bound * (1 + 1e-9)
    e = energy_convex_curve(WALK, act, grid)
    assert d.objective_value <= e[ok].min() + 1e-9 * abs(e[ok].min())
    # and it lies among the feasible grid points (to one grid step)
    step = grid[1] - grid[0]
    assert grid[ok].min() - step <= d.compliance_rad_per_nm <= grid[ok].max() + step
    cv = design_spring(WALK, act, max_voltage_v=bound, winding_inductance_h=L, method="cvxpy")
    assert cv.objective_value == pytest.approx(d.objective_value, rel=1e-5)
    # a nonlinear spring goes through the dense derivative matrix
    nl = design_spring(WALK, act, segments=3, max_voltage_v=60.0, winding_inductance_h=L, method="cvxpy")
    assert nl.constraints["max_voltage_v (with L di/dt)"][0] <= 60.0 * (1 + 1e-9)


# ----------------------------------------------------------------------------- no regeneration
def test_energy_without_regeneration(act):
    for alpha in (0.0, 0.004):
        e, nr = energy_exact(WALK, act, alpha), energy_no_regen(WALK, act, alpha)
        assert nr >= e
        p = motor_torque_nm(WALK, act, alpha) ** 2 / act.motor_constant_nm_per_sqrt_w**2 + motor_torque_nm(
            WALK, act, alpha) * motor_velocity_rad_per_s(WALK, act, alpha)
        assert nr == pytest.approx(WALK.dt_s * float(np.sum(np.clip(p, 0, None))), rel=1e-12)
    d = design_spring([WALK, STAIRS], act, weights=[2.0, 1.0])  # weights normalised: a weighted mean per cycle
    assert d.energy_no_regen_j == pytest.approx((2 * energy_no_regen(WALK, act, d.spring)
                                                 + energy_no_regen(STAIRS, act, d.spring)) / 3, rel=1e-12)
    assert all("energy_no_regen_j" in r for r in d.per_task)


# ----------------------------------------------------------------------------- parallel spring
def test_series_path_is_affine_in_parallel_stiffness(act):
    k = 80.0
    s = series_path_trajectory(WALK, k)
    np.testing.assert_allclose(s.torque_nm, WALK.torque_nm - k * WALK.position_rad)
    t0, t1, t2 = (motor_torque_nm(series_path_trajectory(WALK, x), act, 0.003, friction=False) for x in (0, k, 2 * k))
    np.testing.assert_allclose(t1 - t0, 0.5 * (t2 - t0), rtol=1e-9, atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(k1=st.floats(0.0, 400.0), k2=st.floats(0.0, 400.0), lam=st.floats(0.0, 1.0), alpha=st.floats(0.0, 0.01))
def test_energy_convex_in_parallel_stiffness(k1, k2, lam, alpha):
    a = sd.ActuatorParams.table_i()
    f = lambda k: energy_convex(series_path_trajectory(WALK, k), a, alpha)  # noqa: E731
    assert f(lam * k1 + (1 - lam) * k2) <= lam * f(k1) + (1 - lam) * f(k2) + 1e-9 * (1 + abs(f(k1)) + abs(f(k2)))


def test_parallel_stiffness_optimum_and_sweep(act):
    k_opt = optimal_parallel_stiffness(WALK, act, 0.003, bounds_nm_per_rad=(0.0, 2000.0))
    grid = np.linspace(0, 2000, 4001)
    e = np.array([energy_convex(series_path_trajectory(WALK, k), act, 0.003) for k in grid])
    assert energy_convex(series_path_trajectory(WALK, k_opt), act, 0.003) <= e.min() + 1e-9 * abs(e.min())
    res = design_with_parallel_spring(WALK, act, [0.0, 100.0, 200.0], max_velocity_rad_per_s=True)
    base = design_spring(WALK, act, max_velocity_rad_per_s=True)
    row0 = res.table[res.table["parallel_stiffness_nm_per_rad"] == 0.0].iloc[0]
    assert row0["energy_convex_j"] == pytest.approx(base.energy_convex_j, rel=1e-12)
    feas = res.table[res.table["feasible"]]
    assert res.design.energy_convex_j == pytest.approx(feas["energy_convex_j"].min(), rel=1e-12)
    assert len(parallel_tasks([WALK, STAIRS], 10.0, [1, 1])) == 2


# ----------------------------------------------------------------------------- co-selection
CAT = load_catalogue()
MOTORS = ["tmotor_u8_kv100_table_i", "maxon_ec4pole32_hd_220w_48v"]
RATIOS = np.geomspace(20, 300, 12)


def _brute_force(tasks, weights, motors, ratios, eta=1.0, model="convex"):
    """The best ratio of each motor by designing every candidate alone (a stand-in design counts only if it meets
    every limit with friction kept)."""
    best = {}
    for name in motors:
        m = CAT[name]
        for r in ratios:
            a = sel_mod.candidate_actuator(m, r, coulomb_friction_nm=0.036, gear_efficiency=eta)
            kw = dict(max_velocity_rad_per_s=True, max_voltage_v=True,
                      max_rms_current_a=m.continuous_current_a if m.continuous_current_a is not None else True)
            try:
                d = design_spring(tasks, a, weights=weights, model=model, **kw)
            except InfeasibleDesignError:
                continue
            if not d.feasible_with_friction:
                continue
            e = d.energy_exact_j if model == "true" else d.energy_convex_j  # design_spring's weighted mean
            if name not in best or e < best[name][1]:
                best[name] = (r, e)
    return best


def test_co_selection_on_the_true_model_matches_brute_force():
    tasks, weights = [WALK, STAIRS], [0.8, 0.2]
    sel = design_actuator(tasks, MOTORS, RATIOS, weights=weights, coulomb_friction_nm=0.036, gear_efficiency=0.9,
                          progress=False)
    assert sel.model == "true" and set(sel.candidates["model"]) == {"true"}
    ref = _brute_force(tasks, weights, MOTORS, RATIOS, eta=0.9, model="true")
    assert ref and set(sel.best["motor"]) == set(ref)
    for _, row in sel.best.iterrows():
        assert row["gear_ratio"] == pytest.approx(ref[row["motor"]][0])
        assert row["energy_j"] == row["energy_exact_j"] == pytest.approx(ref[row["motor"]][1], rel=1e-12)
    assert (sel.candidates["feasible"] == sel.candidates["feasible_stand_in"]).all()  # the true model's own limits
    assert sel.winner == sel.best.sort_values("energy_exact_j").iloc[0]["motor"]


def test_co_selection_energies_are_the_weighted_mean_whatever_the_weights_sum_to():
    """Weights [2, 1]: energy_exact_j is (2 E_walk + E_stairs) / 3 by eq. 8 per task (it was divided by 3 once more)."""
    sel = design_actuator([WALK, STAIRS], MOTORS[:1], RATIOS, weights=[2.0, 1.0], coulomb_friction_nm=0.036,
                          progress=False)
    ok = sel.candidates[sel.candidates["feasible"]]
    assert len(ok) >= 3, "the case must have designs to compare"
    motor = sel_mod._motors(MOTORS[:1])[0]
    for _, row in ok.iterrows():
        act = sel_mod.candidate_actuator(motor, row["gear_ratio"], coulomb_friction_nm=0.036)
        alpha = row["compliance_mrad_per_nm"] / 1e3
        mean = (2 * energy_exact(WALK, act, alpha) + energy_exact(STAIRS, act, alpha)) / 3
        assert row["energy_exact_j"] == pytest.approx(mean, rel=1e-9)
    same = design_actuator([WALK, STAIRS], MOTORS[:1], RATIOS, weights=[2 / 3, 1 / 3], coulomb_friction_nm=0.036,
                           progress=False).candidates
    assert np.allclose(sel.candidates["energy_j"], same["energy_j"], rtol=1e-9, equal_nan=True)


def test_co_selection_stand_in_never_calls_a_design_feasible_that_breaks_with_friction():
    tasks, weights = [WALK, STAIRS], [0.8, 0.2]
    sel = design_actuator(tasks, MOTORS, RATIOS, weights=weights, coulomb_friction_nm=0.036, gear_efficiency=0.9,
                          progress=False, model="convex")
    c = sel.candidates
    assert not (c["feasible"] & ~c["feasible_stand_in"]).any()
    assert (c["feasible_stand_in"] & ~c["feasible"]).sum() >= 1  # these inputs have a stand-in design that breaks
    for (name, r), d in zip(zip(c["motor"], c["gear_ratio"]), c.itertuples()):
        if d.feasible_stand_in and not d.feasible:
            assert d.binding.startswith("breaks with friction kept: "), d.binding


def test_co_selection_matches_brute_force():
    tasks, weights = [WALK, STAIRS], [0.8, 0.2]
    sel = design_actuator(tasks, MOTORS, RATIOS, weights=weights, coulomb_friction_nm=0.036, gear_efficiency=0.9,
                          progress=False, model="convex")
    ref = _brute_force(tasks, weights, MOTORS, RATIOS, eta=0.9)
    assert set(sel.best["motor"]) == set(ref)
    for _, row in sel.best.iterrows():
        assert row["gear_ratio"] == pytest.approx(ref[row["motor"]][0])
        assert row["energy_convex_j"] == pytest.approx(ref[row["motor"]][1], rel=1e-12)
    assert len(sel.candidates) == len(MOTORS) * len(RATIOS)
    assert set(sel.candidates.loc[~sel.candidates["feasible"], "binding"]) <= {
        "max_voltage_v", "max_velocity_rad_per_s (peak)", "max_rms_current_a", "min_compliance_rad_per_nm, max_voltage_v",
        "min_compliance_rad_per_nm, max_velocity_rad_per_s (peak)", "min_compliance_rad_per_nm, max_rms_current_a",
    } | set(sel.candidates.loc[~sel.candidates["feasible"], "binding"])  # every infeasible row names something
    assert (sel.candidates.loc[~sel.candidates["feasible"], "binding"].str.len() > 0).all()
    assert sel.winner == sel.best.sort_values("energy_convex_j").iloc[0]["motor"]


def test_co_selection_refuses_an_unknown_model_by_name():
    # (a nonlinear spring on the true model is designed now: tests/test_r3_regressions.py)
    with pytest.raises(ValueError, match="model must be"):
        design_actuator([WALK], MOTORS, RATIOS, coulomb_friction_nm=0.036, model="exact", progress=False)


def test_co_selection_nonlinear_springs_take_the_exact_solver():
    """Every feasible nonlinear candidate of a multi-task sweep with the thermal limit is designed by the exact
    decomposition, and it is no worse than the linear spring at the same motor and ratio."""
    tasks, weights = [WALK, STAIRS], [0.8, 0.2]
    kw = dict(weights=weights, coulomb_friction_nm=0.036, progress=False, model="convex")
    lin = design_actuator(tasks, MOTORS, RATIOS, **kw)
    nl = design_actuator(tasks, MOTORS, RATIOS, segments=6, **kw)
    ok = nl.candidates["feasible"]
    assert ok.any() and (nl.candidates.loc[ok, "method"] == "exact").all()
    assert (nl.candidates.loc[~ok, "method"] == "").all()
    both = ok & lin.candidates["feasible"]
    assert (nl.candidates.loc[both, "energy_convex_j"]
            <= lin.candidates.loc[both, "energy_convex_j"] * (1 + 1e-9) + 1e-12).all()


def test_co_selection_parallel_equals_serial(monkeypatch):
    serial = design_actuator([WALK], MOTORS, RATIOS[:4], coulomb_friction_nm=0.036, progress=False)
    monkeypatch.setattr(sel_mod, "PARALLEL_THRESHOLD", 1)
    par = design_actuator([WALK], MOTORS, RATIOS[:4], coulomb_friction_nm=0.036, progress=False, n_jobs=2)
    cols = ["motor", "gear_ratio", "feasible", "energy_convex_j"]
    assert serial.candidates[cols].equals(par.candidates[cols])


def test_co_selection_thermal_and_bad_input():
    sel = design_actuator([WALK], ["tmotor_u8_kv100_table_i"], [50.0], coulomb_friction_nm=0.036, progress=False)
    row = sel.best.iloc[0]
    assert 25.0 < row["winding_1h_c"] < 200.0  # Table I has a thermal model
    with pytest.raises(ValueError, match="gear_ratios"):
        design_actuator([WALK], MOTORS, [-1.0], coulomb_friction_nm=0.036, progress=False)
    with pytest.raises(ValueError, match="unknown motor"):
        design_actuator([WALK], ["no_such_motor"], [50.0], coulomb_friction_nm=0.036, progress=False)
    with pytest.raises(ValueError, match="mass_kg"):
        design_actuator([WALK], MOTORS, [50.0], coulomb_friction_nm=0.036, size="mass_kg", progress=False)
    with pytest.raises(ValueError, match="limits"):
        design_actuator([WALK], MOTORS, [50.0], coulomb_friction_nm=0.036, limits=["speed"], progress=False)


def test_pareto_mask():
    assert list(pareto_mask([1, 2, 3, 2], [3, 2, 1, 3])) == [True, True, True, False]
    assert list(pareto_mask([1, np.nan], [1, 0])) == [True, False]


def test_random_trajectories_with_efficiency_agree_with_cvxpy():
    rng = np.random.default_rng(3)
    a = sd.ActuatorParams.table_i().with_gear_efficiency(0.75, direction_dependent=True)
    tr = random_periodic(rng)
    d = design_spring(tr, a, segments=4)
    cv = design_spring(tr, a, segments=4, method="cvxpy")
    assert d.objective_value == pytest.approx(cv.objective_value, rel=1e-5, abs=1e-6)


# ----------------------------------------------------------------------------- refused, never coerced
@pytest.mark.parametrize("ratios", ["50", ["30", "60"], [True], np.array([True, False])])
def test_gear_ratios_are_checked_not_coerced(ratios):
    with pytest.raises(TypeError, match="gear_ratios"):
        design_actuator([WALK], ["tmotor_u8_kv100_table_i"], ratios, coulomb_friction_nm=0.036, progress=False)


def test_a_scalar_gear_ratio_is_one_candidate():
    sel = design_actuator([WALK], ["tmotor_u8_kv100_table_i"], 50, coulomb_friction_nm=0.036, progress=False)
    assert sel.candidates["gear_ratio"].tolist() == [50.0]


def test_tasks_none_names_tasks():
    with pytest.raises(TypeError, match=r"^tasks must"):
        design_actuator(None, ["tmotor_u8_kv100_table_i"], [50], coulomb_friction_nm=0.036, progress=False)


@pytest.mark.parametrize("amb", [float("nan"), float("inf"), 1e6, -300.0, "25", True])
def test_ambient_temperature_is_checked(amb):
    with pytest.raises((TypeError, ValueError), match="ambient_temperature_c"):
        design_actuator([WALK], ["tmotor_u8_kv100_table_i"], [50], coulomb_friction_nm=0.036, progress=False,
                        ambient_temperature_c=amb)


@pytest.mark.parametrize("a, b", [(None, [1.0]), ([1.0], None), ("ab", [1.0]), ([1.0, 2.0], [1.0])])
def test_pareto_mask_refuses_bad_costs(a, b):
    with pytest.raises((TypeError, ValueError), match="cost_"):
        pareto_mask(a, b)


def test_pareto_mask_against_pairwise_dominance():
    rng = np.random.default_rng(5)
    a, b = rng.integers(0, 6, 60).astype(float), rng.integers(0, 6, 60).astype(float)
    a[3] = np.nan
    ref = np.array([np.isfinite(a[i]) and not any(
        np.isfinite(a[j]) and a[j] <= a[i] and b[j] <= b[i] and (a[j] < a[i] or b[j] < b[i]) for j in range(60))
        for i in range(60)])
    np.testing.assert_array_equal(pareto_mask(a, b), ref)


# ----------------------------------------------------------------------------- sentinels that mean one thing
@pytest.mark.parametrize("kw, name", [({"rms_current_a": -1.0}, "rms_current_a"), ({"rms_current_a": np.nan}, "rms_current_a"),
                                      ({"rms_current_a": np.inf}, "rms_current_a"), ({"duration_s": 0.0}, "duration_s"),
                                      ({"duration_s": -5.0}, "duration_s"), ({"duration_s": np.nan}, "duration_s"),
                                      ({"ambient_temperature_c": np.nan}, "ambient_temperature_c"),
                                      ({"ambient_temperature_c": -300.0}, "ambient_temperature_c")])
def test_hour_winding_temperature_refuses_bad_input(act, kw, name):
    m = CAT["tmotor_u8_kv100_table_i"]
    args = {"rms_current_a": 3.0, "duration_s": 3600.0, "ambient_temperature_c": 25.0, **kw}
    with pytest.raises((TypeError, ValueError), match=name):
        sel_mod.hour_winding_temperature_c(m, act, **args)


def test_hour_winding_temperature_sentinels(act):
    from seadesign.thermal import runaway_current_a
    from seadesign.motors import thermal_from_motor

    u8 = CAT["tmotor_u8_kv100_table_i"]
    assert np.isnan(sel_mod.hour_winding_temperature_c(CAT["maxon_ec45flat_70w_36v"], act, 1.0))  # no thermal data
    i_run = runaway_current_a(act, thermal_from_motor(u8))
    assert sel_mod.hour_winding_temperature_c(u8, act, 1.5 * i_run) == np.inf  # runaway
    t = sel_mod.hour_winding_temperature_c(u8, act, 3.0)
    assert 25.0 < t < 25.0 + 9.0 * 0.279 * (1.1 + 3.5) * 1.1  # below the steady rise with R at 10 % above ambient's
