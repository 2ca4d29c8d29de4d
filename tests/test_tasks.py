"""Beyond the paper: gait loads, multi-task, robustness, Monte Carlo, gear-ratio co-design, peak power."""

import math

import numpy as np
import pytest

import seadesign as sd
from seadesign import data, tasks
from seadesign.design import design_spring
from seadesign.energy import approximation_gap
from seadesign.model import electrical_power_w

from conftest import synthetic_knee_cycle

LIMITS = dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15))


@pytest.fixture
def knee():
    return synthetic_knee_cycle()


def test_synthetic_knee_fixture_is_periodic_and_consistent(knee):
    sp = sd.LoadTrajectory.from_samples(knee.time_s, knee.position_rad, knee.torque_nm)
    np.testing.assert_allclose(sp.velocity_rad_per_s, knee.velocity_rad_per_s, atol=1e-9)
    np.testing.assert_allclose(sp.torque_accel_nm_per_s2, knee.torque_accel_nm_per_s2, atol=1e-6)
    assert 0.05 < knee.position_rad.min() < knee.position_rad.max() < 1.2


def test_knee_design_beats_rigid_and_is_feasible(knee, actuator):
    d = design_spring(knee, actuator, **LIMITS)
    rigid = design_spring(knee, actuator, max_compliance_rad_per_nm=1e-12)
    assert d.energy_convex_j < rigid.energy_convex_j
    assert d.peak_velocity_rad_per_s <= actuator.max_velocity_rad_per_s * (1 + 1e-9)
    assert d.peak_elongation_rad <= math.radians(15) * (1 + 1e-9)
    nl = design_spring(knee, actuator, segments=12, **LIMITS)
    assert nl.energy_convex_j <= d.energy_convex_j + 1e-6 * abs(d.energy_convex_j)


@pytest.mark.parametrize("name", ["walk_Winter", "run_Novacheck", "stairAscent_Riener", "stairDescent_Riener",
                                  "sitToStand_Roebroeck"])
@pytest.mark.parametrize("joint", ["knee", "ankle"])
def test_design_on_real_gait_files(actuator, name, joint):
    tr = data.gait(name, joint, body_mass_kg=75)
    act = actuator.replace(gear_ratio=20.0)
    d = design_spring(tr, act, **LIMITS)  # every committed task is feasible at r = 20 (was behind a try: never taken)
    assert np.isfinite(d.energy_convex_j) and np.isfinite(d.energy_exact_j)
    assert 0 <= d.compliance_rad_per_nm < 0.1
    assert d.peak_velocity_rad_per_s <= act.max_velocity_rad_per_s * (1 + 1e-9)
    # eq. 9 drops integrals that vanish on a closed cycle; the published cycles do not close exactly, so
    # their residue is part of the gap. What is left are the three Coulomb terms eq. 9 drops, each bounded
    # independently here from the trajectory: |2 mu tau_l sign/(r eta km^2)| <= 2 mu|tau_l|/(r eta km^2),
    # |mu^2 (sign^2 - 1)/km^2| <= mu^2/km^2, |2 I_m mu qdd_m sign/km^2| <= 2 I_m mu |qdd_m|/km^2.
    residue = approximation_gap(tr, act, d.spring)["periodic_terms"]
    km2 = act.torque_constant_nm_per_a**2 / act.resistance_ohm
    mu, r = act.coulomb_nm, act.gear_ratio
    qdd_m = r * (tr.acceleration_rad_per_s2 - d.compliance_rad_per_nm * tr.torque_accel_nm_per_s2)
    bound = tr.dt_s * np.sum(2 * mu * np.abs(tr.torque_nm) / (r * act.gear_efficiency * km2) + mu**2 / km2
                             + 2 * act.inertia_kg_m2 * mu * np.abs(qdd_m) / km2)
    assert abs(d.energy_convex_j - (d.energy_exact_j - residue)) <= bound * (1 + 1e-9)


def test_multi_task_tradeoff(actuator):
    loads = {k: data.gait(f, "knee", 75) for k, f in (("walk", "walk_Winter"), ("stairs", "stairAscent_Riener"))}
    act = actuator.replace(gear_ratio=20.0)
    table = tasks.cross_task_costs(loads, act, weights={"walk": 0.8, "stairs": 0.2})
    t = table.set_index("design")
    assert t.loc["weighted", "feasible on every task"]
    singles = t.drop("weighted")
    assert singles["feasible on every task"].all()  # no constraints here
    assert t.loc["weighted", "weighted [J]"] <= singles["weighted [J]"].min() + 1e-9


def test_multi_task_constraints_of_every_task(knee, actuator):
    loads = {"walk": knee, "stairs": knee.scaled(torque_scale=1.4, time_scale=1.5)}
    table = tasks.cross_task_costs(loads, actuator, {"walk": 0.7, "stairs": 0.3}, **LIMITS).set_index("design")
    # walking's optimum sits on the elongation limit, so the 1.4x stairs torque overstretches it
    assert not table.loc["walk only", "feasible on every task"]
    assert table.loc["weighted", "feasible on every task"]
    assert table.loc["weighted", "compliance_mrad_per_nm"] <= table.loc["stairs only", "compliance_mrad_per_nm"] + 1e-9
    assert table.loc["walk only", "walk [J]"] <= table.loc["weighted", "walk [J]"] + 1e-9


def test_robust_design_holds_in_every_scenario(knee, actuator):
    bound = math.radians(10)
    nominal = design_spring(knee, actuator, max_elongation_rad=bound)
    robust = tasks.robust_design(knee, actuator, "worst", spring_tolerance=0.1, torque_scale_tolerance=0.1,
                                 max_elongation_rad=bound)
    assert robust.compliance_rad_per_nm < nominal.compliance_rad_per_nm
    for sc in tasks.uncertainty_scenarios(knee, actuator, torque_scale_tolerance=0.1):
        for s in (0.9, 1.1):
            d = np.max(np.abs(sc.trajectory.torque_nm)) * robust.compliance_rad_per_nm * s
            assert d <= bound * (1 + 1e-9)
    cv = tasks.robust_design(knee, actuator, "worst", spring_tolerance=0.1, torque_scale_tolerance=0.1,
                             max_elongation_rad=bound, method="cvxpy")
    assert cv.objective_value == pytest.approx(robust.objective_value, rel=1e-5)
    ex = tasks.robust_design(knee, actuator, "expected", torque_scale_tolerance=0.1, motor_tolerance=0.05)
    exc = tasks.robust_design(knee, actuator, "expected", torque_scale_tolerance=0.1, motor_tolerance=0.05, method="cvxpy")
    assert exc.objective_value == pytest.approx(ex.objective_value, rel=1e-6)


def test_monte_carlo_agrees_with_deterministic_and_counts_violations(knee, actuator):
    d = design_spring(knee, actuator, **LIMITS)
    mc0 = tasks.monte_carlo(d.spring, knee, actuator, draws=50)
    np.testing.assert_allclose(mc0.energy_j, sd.energy_exact(knee, actuator, d.spring), rtol=1e-9)
    mc = tasks.monte_carlo(d.spring, knee, actuator, draws=4000, spring_tolerance=0.1, torque_scale_tolerance=0.1,
                           max_elongation_rad=math.radians(15))
    assert 0.2 < mc.violations["elongation"].mean() < 0.95  # nominal design sits on the elongation limit
    robust = tasks.robust_design(knee, actuator, "worst", spring_tolerance=0.1, torque_scale_tolerance=0.1, **LIMITS)
    mcr = tasks.monte_carlo(robust.spring, knee, actuator, draws=4000, spring_tolerance=0.1, torque_scale_tolerance=0.1,
                            max_elongation_rad=math.radians(15))
    assert mcr.violations["elongation"].mean() == 0.0


def test_gear_ratio_sweep(knee, actuator):
    sweep = tasks.gear_ratio_sweep(knee, actuator, np.linspace(10, 120, 23), **LIMITS)
    assert len(sweep) == 23 and sweep.feasible.any()
    best = sweep.loc[sweep[sweep.feasible].energy_convex_j.idxmin()]
    one = design_spring(knee, actuator.replace(gear_ratio=best.gear_ratio), **LIMITS)
    assert one.energy_convex_j == pytest.approx(best.energy_convex_j)
    with pytest.raises(ValueError, match="gear_ratios"):
        tasks.gear_ratio_sweep(knee, actuator, [0, 10])


def test_peak_power_bound_is_conservative(knee, actuator):
    name = "max_power_w (convex bound)"
    free = design_spring(knee, actuator, max_power_w=1e9, max_velocity_rad_per_s=True)
    bound_value = free.constraints[name][0]
    assert bound_value >= np.max(electrical_power_w(knee, actuator, free.spring, friction=False))  # it is an upper bound
    pmax = 0.97 * bound_value
    d = design_spring(knee, actuator, max_power_w=pmax, max_velocity_rad_per_s=True)
    assert name in d.active_constraints
    assert np.max(electrical_power_w(knee, actuator, d.spring, friction=False)) <= pmax * (1 + 1e-9)
    dc = design_spring(knee, actuator, max_power_w=pmax, method="cvxpy", max_velocity_rad_per_s=True)
    assert dc.compliance_rad_per_nm == pytest.approx(d.compliance_rad_per_nm, rel=1e-4)


def test_motor_file_and_multi_motor_sweep(tmp_path, knee, actuator):
    from seadesign.parameters import load_actuators

    f = tmp_path / "motors.yml"
    f.write_text("table_i: table_i\nstrong: {preset: table_i, torque_constant_nm_per_a: 0.2, resistance_ohm: 0.3}\n")
    motors = load_actuators(f)
    assert motors["strong"].torque_constant_nm_per_a == 0.2 and motors["table_i"] == actuator
    sweep = tasks.gear_ratio_sweep(knee, actuator, [20.0, 40.0], motors=motors, **LIMITS)
    assert set(sweep.motor) == {"table_i", "strong"} and len(sweep) == 4
    bad = tmp_path / "bad.yml"
    bad.write_text("m1: {preset: table_i, resistance_ohm: -1}\n")
    with pytest.raises(ValueError, match="motor 'm1'.*resistance_ohm"):
        load_actuators(bad)


def test_scipy_baseline_flags_worse_starts(actuator):
    from seadesign.baselines import nonlinear_optimization

    tr = sd.LoadTrajectory.sinusoid(2.0)
    best = design_spring(tr, actuator)
    res = nonlinear_optimization(tr, actuator, starts=[0.001, 0.02], reference=best.spring)
    assert len(res.worse_than_reference) == 2
    # at 8 mrad/(N·m) the motor is at rest: no scipy run can end below it on eq. 8
    e_best = sd.energy_exact(tr, actuator, best.spring)
    assert all(e >= e_best * (1 - 1e-9) for e in res.energies_j)
    assert res.worse_than_reference == [e > e_best * (1 + 1e-9) + 1e-12 for e in res.energies_j]
