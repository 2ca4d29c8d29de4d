"""The exact true-model design (eq. 8, limits with friction kept) against brute force.

The reference below is written again from the paper's equations (eqs. 7, 1, 5, 8) in plain
numpy — it shares no code with :mod:`seadesign.design.true_model` or :mod:`seadesign.model` —
and is minimised by a dense compliance grid refined locally around its best points.
"""

import math

import numpy as np
import pytest
from conftest import random_periodic
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import seadesign as sd
from seadesign.design import FEASIBILITY_RTOL, InfeasibleDesignError, constraint_values, design_spring


def reference(traj, act, alpha):
    """Eq. 8 and the friction-kept peaks at compliances ``alpha`` (1-D array), from the paper's equations."""
    a = np.asarray(alpha, dtype=float)[None, :]
    r = act.gear_ratio
    qd, qdd = traj.velocity_rad_per_s[:, None], traj.acceleration_rad_per_s2[:, None]
    tau, td, tdd = traj.torque_nm[:, None], traj.torque_rate_nm_per_s[:, None], traj.torque_accel_nm_per_s2[:, None]
    dq = r * (qd - td * a)  # eq. 7
    ddq = r * (qdd - tdd * a)
    threshold = 1e-9 * r * (np.max(np.abs(traj.velocity_rad_per_s)) + 1e-300)  # the package's sign(0) band
    sign = np.where(np.abs(dq) <= threshold, 0.0, np.sign(dq))
    mu = act.coulomb_nm + act.gear_load_coulomb_fraction * np.abs(tau) / r
    tau_m = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + mu * sign - tau / (r * act.gear_efficiency)
    kt, rm = act.torque_constant_nm_per_a, act.resistance_ohm
    current = tau_m / kt
    volt = rm * current + kt * dq  # eq. 5
    power = current * volt  # i v = τ²/k_m² + τ q̇
    return {
        "energy": traj.dt_s * power.sum(axis=0),
        "max_velocity_rad_per_s (peak)": np.abs(dq).max(axis=0),
        "max_velocity_rad_per_s (rms)": np.sqrt(np.mean(dq * dq, axis=0)),
        "max_torque_nm": np.abs(tau_m).max(axis=0),
        "max_current_a": np.abs(current).max(axis=0),
        "max_rms_current_a": np.sqrt(np.mean(current * current, axis=0)),
        "max_voltage_v": np.abs(volt).max(axis=0),
        "max_elongation_rad": np.abs(a[0]) * np.max(np.abs(traj.torque_nm)),
    }


def brute_force(traj, act, limits, hi):
    """Best feasible compliance of a dense grid on [0, hi], refined around its best points."""
    names = {"max_velocity_rad_per_s": "max_velocity_rad_per_s (peak)"}

    def best_of(grid):
        ref = reference(traj, act, grid)
        ok = np.ones(grid.size, dtype=bool)
        for key, bound in limits.items():
            ok &= ref[names.get(key, key)] <= bound
        if not ok.any():
            return None
        e = np.where(ok, ref["energy"], np.inf)
        return grid, e

    grid = np.linspace(0.0, hi, 4001)
    found = best_of(grid)
    if found is None:
        return None
    g, e = found
    for _ in range(3):  # refine around the five best grid points
        step = g[1] - g[0] if g.size > 1 else hi / 4000
        centres = g[np.argsort(e)[:5]]
        fine = np.unique(np.concatenate([np.linspace(max(0.0, c - step), min(hi, c + step), 401) for c in centres]))
        f = best_of(fine)
        if f is None:
            break
        g2, e2 = f
        g, e = np.concatenate((g, g2)), np.concatenate((e, e2))
        order = np.argsort(g)
        g, e = g[order], e[order]
    j = int(np.argmin(e))
    return float(g[j]), float(e[j])


def spring_like(rng, n=120, harmonics=4):
    """A random periodic load whose torque is partly elastic (so a spring helps) plus random harmonics."""
    t = np.arange(n) / n
    q, noise = np.zeros(n), np.zeros(n)
    for k in range(1, harmonics + 1):
        q += rng.normal() * 0.3 / k * np.sin(2 * np.pi * k * t + rng.uniform(0, 2 * np.pi))
        noise += rng.normal() * 10.0 / k * np.sin(2 * np.pi * k * t + rng.uniform(0, 2 * np.pi))
    stiffness = rng.uniform(50.0, 300.0)  # N·m/rad
    tau = stiffness * q + rng.uniform(0.1, 1.0) * noise  # the sign at which a spring of 1/stiffness absorbs q
    return sd.LoadTrajectory.from_samples(t, q, tau, periodic=True)


def _actuator(draw_eta, coulomb, ratio, direction_dependent):
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=coulomb, gear_ratio=ratio)
    return act.with_gear_efficiency(draw_eta, direction_dependent=direction_dependent) if draw_eta < 1 else act


def _random_case(seed, eta, direction_dependent, coulomb, ratio, which, factor):
    """A random trajectory, actuator and limits at a factor of the peaks at a probe compliance."""
    rng = np.random.default_rng(seed)
    traj = spring_like(rng, n=120)
    act = _actuator(eta, coulomb, ratio, direction_dependent)
    td = traj.torque_rate_nm_per_s
    z = np.abs(traj.velocity_rad_per_s[td != 0] / td[td != 0])
    hi = 2.0 * float(np.percentile(z, 90)) + 1e-6  # a design range the grid resolves (4001 points, refined)
    # limits at a factor of the peaks at a probe compliance away from the unconstrained optimum: with a factor
    # of 1 or more the probe is feasible and the limits pull the optimum towards it (often binding)
    free = brute_force(traj, act, {}, hi)
    at = reference(traj, act, np.array([free[0], min(hi, free[0] * rng.uniform(0.2, 1.8) + rng.uniform(0, 0.1) * hi)]))
    limits = {}
    for k in which:  # below the unconstrained optimum's value: binding, or infeasible
        v_free, v_probe = (float(v) for v in at[_NAMES.get(k, k)])
        limits[k] = factor * (0.5 * (v_free + v_probe) if v_probe < v_free else 0.97 * v_free) + 1e-9
    return traj, act, hi, limits


_NAMES = {"max_velocity_rad_per_s": "max_velocity_rad_per_s (peak)"}


def _check_case(traj, act, hi, limits):
    """Solver against brute force; returns 'infeasible', 'compared' or 'grid-missed' (a narrow feasible set)."""
    expected = brute_force(traj, act, limits, hi)
    try:
        d = design_spring(traj, act, model="true", max_compliance_rad_per_nm=hi, **limits)
    except InfeasibleDesignError:
        assert expected is None, f"the solver found no design, the grid found {expected}"
        return "infeasible"
    x = d.compliance_rad_per_nm
    ref = reference(traj, act, np.array([x]))
    for key, bound in limits.items():  # every limit holds with friction kept, by the independent reference
        assert ref[_NAMES.get(key, key)][0] <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, key
    # the reported energy is eq. 8 at the returned spring (tolerance: rounding of a sum of n terms)
    assert d.objective_value == pytest.approx(float(ref["energy"][0]), rel=1e-9, abs=1e-12)
    if expected is None:  # the grid missed a feasible interval narrower than its step: nothing to compare
        return "grid-missed"
    # nothing on the refined grid beats the exact optimum (slack: rounding, 1e-9 of the energy)
    assert d.objective_value <= expected[1] + 1e-9 * (abs(expected[1]) + 1e-9)
    return "active" if d.active_constraints else "compared"


_CASE = dict(seed=st.integers(0, 2**31 - 1), eta=st.sampled_from([1.0, 0.9, 0.7]),
             direction_dependent=st.booleans(), coulomb=st.sampled_from([0.0, 0.036, 0.2]),
             ratio=st.sampled_from([10.0, 50.0, 120.0]),
             which=st.lists(st.sampled_from(["max_velocity_rad_per_s", "max_torque_nm", "max_voltage_v",
                                             "max_current_a", "max_rms_current_a", "max_elongation_rad"]),
                            max_size=3, unique=True),
             factor=st.floats(0.9, 1.1))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**_CASE)
def test_linear_true_design_matches_brute_force(seed, eta, direction_dependent, coulomb, ratio, which, factor):
    _check_case(*_random_case(seed, eta, direction_dependent, coulomb, ratio, which, factor))


def test_brute_force_cases_exercise_active_limits():
    """The random cases above are not vacuous: on fixed seeds most are compared and many have a binding limit."""
    rng = np.random.default_rng(2026)
    keys = ["max_velocity_rad_per_s", "max_torque_nm", "max_voltage_v", "max_current_a", "max_rms_current_a",
            "max_elongation_rad"]
    outcomes = []
    for k in range(30):
        which = [str(w) for w in rng.choice(keys, size=1 + k % 2, replace=False)]
        case = _random_case(int(rng.integers(2**31)), (1.0, 0.9, 0.7)[k % 3], bool(k % 2), (0.0, 0.036, 0.2)[k % 3],
                            (10.0, 50.0, 120.0)[(k // 3) % 3], which, float(rng.uniform(1.0, 1.05)))
        outcomes.append(_check_case(*case))
    assert outcomes.count("active") >= 8, outcomes
    assert outcomes.count("active") + outcomes.count("compared") >= 15, outcomes


def test_sinusoid_both_models_at_the_resting_compliance():
    """The paper's 2 Hz sinusoid: eq. 9 and eq. 8 optima are both A_q/A_τ = 8.00 mrad/(N·m) (the motor rests)."""
    traj, act = sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i()
    convex = design_spring(traj, act, max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15))
    true = design_spring(traj, act, max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15), model="true")
    assert convex.compliance_rad_per_nm == pytest.approx(0.008, rel=1e-6)
    assert true.compliance_rad_per_nm == pytest.approx(0.008, rel=1e-6)
    # eq. 9 counts Coulomb heat the resting motor does not pay: 26 % above eq. 8 there
    assert true.energy_convex_j / true.energy_exact_j == pytest.approx(1.259, abs=0.005)


def test_direction_dependent_gear_changes_the_optimum_and_true_beats_convex():
    rng = np.random.default_rng(7)
    traj = random_periodic(rng, n=200, harmonics=4, tau_scale=40.0)
    act = sd.ActuatorParams.table_i().with_gear_efficiency(0.7, direction_dependent=True)
    convex = design_spring(traj, act)
    true = design_spring(traj, act, model="true")
    assert true.energy_exact_j <= convex.energy_exact_j  # the true optimum pays no more by eq. 8
    ref = reference(traj, act, np.array([true.compliance_rad_per_nm, convex.compliance_rad_per_nm]))["energy"]
    assert true.energy_exact_j == pytest.approx(ref[0], rel=1e-9)
    assert convex.energy_exact_j == pytest.approx(ref[1], rel=1e-9)


@pytest.mark.parametrize("key, seed", [("max_voltage_v", 10), ("max_torque_nm", 3), ("max_current_a", 3)])
def test_convex_design_reports_a_limit_it_breaks_with_friction(key, seed):
    """A stand-in design at a limit with friction neglected breaks it with friction kept; the true design does not."""
    rng = np.random.default_rng(seed)
    traj = spring_like(rng, n=200)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=0.1)
    free = design_spring(traj, act)
    a_free = free.compliance_rad_per_nm
    # the friction-neglected peak at compliances off the optimum: the lower one is a feasible, binding limit
    factors = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0)
    values = {f: constraint_values(f * a_free, traj, act, **{key: 1e9})[key][0] for f in factors}
    f = min(factors, key=values.get)
    assert values[f] < values[1.0]
    bound = values[f] + 0.9 * (values[1.0] - values[f])
    convex = design_spring(traj, act, **{key: bound})
    value, b = convex.limits_with_friction[key]
    assert convex.constraints[key][0] <= b * (1 + FEASIBILITY_RTOL)
    ref = reference(traj, act, np.array([convex.compliance_rad_per_nm]))[key][0]
    assert value == pytest.approx(ref, rel=1e-12)
    assert value > b  # the friction the stand-in neglects pushes the peak over its limit here
    assert not convex.feasible_with_friction and "BREAKS with friction kept" in convex.summary()
    true = design_spring(traj, act, model="true", **{key: bound})
    assert true.feasible_with_friction
    got = reference(traj, act, np.array([true.compliance_rad_per_nm]))[key][0]
    assert bound * (1 - 1e-6) <= got <= bound * (1 + 1e-9)  # at the limit with friction kept: it binds


@pytest.mark.parametrize("eta", [1.0, 0.8])
def test_several_tasks_weights_and_tolerance_against_brute_force(eta):
    rng = np.random.default_rng(11)
    a, b = random_periodic(rng, n=100, harmonics=3), random_periodic(rng, n=150, harmonics=4)
    act = sd.ActuatorParams.table_i()
    if eta < 1:  # a direction-dependent gear: a load-dependent Coulomb level with the motor's sign
        act = act.with_gear_efficiency(eta, direction_dependent=True)
    tol, w = 0.1, (0.7, 0.3)
    d = design_spring([a, b], act, weights=list(w), model="true", compliance_tolerance=tol, max_torque_nm=1.8,
                      max_compliance_rad_per_nm=0.05)
    grid = np.linspace(0, 0.05, 20001)
    total = np.zeros(grid.size)
    ok = np.ones(grid.size, dtype=bool)
    for traj, wt in zip((a, b), w):
        for s in (1 - tol, 1 + tol):
            ref = reference(traj, act, s * grid)
            total += wt / 2 * ref["energy"]  # a task's weight shared between its two tolerance scales
            ok &= ref["max_torque_nm"] <= 1.8
    best = float(np.min(np.where(ok, total, np.inf)))
    assert np.isfinite(best)
    assert d.objective_value <= best + 1e-9 * abs(best)
    assert d.objective_value >= best - 1e-3 * abs(best)  # the grid's resolution: it is near, not far above


def test_zero_torque_gives_the_rigid_design():
    t = np.linspace(0, 1, 100, endpoint=False)
    traj = sd.LoadTrajectory.from_samples(t, 0.2 * np.sin(2 * np.pi * t), np.zeros(100), periodic=True)
    d = design_spring(traj, sd.ActuatorParams.table_i(), model="true")
    assert d.compliance_rad_per_nm == 0.0  # flat objective: the smallest compliance
    assert d.energy_exact_j == pytest.approx(float(reference(traj, sd.ActuatorParams.table_i(),
                                                             np.array([0.0]))["energy"][0]), rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    (dict(model="exact"), "model must be 'convex'"),
    (dict(model="true", segments=4, max_power_w=10.0), "does not cover max_power_w"),
    (dict(model="true", objective="rms_velocity"), "objective='energy'"),
    (dict(model="true", max_power_w=10.0), "does not cover max_power_w"),
    (dict(model="true", method="cvxpy"), "not a convex program"),
    (dict(model="true", aggregate="max"), "aggregate='sum'"),
])
def test_true_model_refuses_what_it_does_not_cover(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), **kwargs)


def test_infeasible_true_model_names_the_limits():
    with pytest.raises(InfeasibleDesignError, match="max_velocity_rad_per_s"):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), model="true",
                      max_velocity_rad_per_s=1e-6, max_elongation_rad=1e-6)


def test_winding_temperature_limit_is_a_temperature_with_friction_kept():
    """The steady winding temperature (eq. 6 with R(T)) as a limit: the design's temperature meets it, by eq. 6."""
    from seadesign.thermal import steady_state_temperature

    rng = np.random.default_rng(5)
    traj = spring_like(rng, n=200)
    act, th = sd.ActuatorParams.table_i().replace(coulomb_nm=0.1), sd.ThermalParams.table_i()
    free = design_spring(traj, act, model="true")
    i_free = float(reference(traj, act, np.array([free.compliance_rad_per_nm]))["max_rms_current_a"][0])
    i_min = float(np.min(reference(traj, act, np.linspace(0, 0.05, 50001))["max_rms_current_a"]))  # coolest spring
    assert i_min < i_free
    # between the coolest spring's temperature and the free design's: feasible, and binding
    t_max = steady_state_temperature(0.5 * (i_min + i_free), act, th)[0]
    d = design_spring(traj, act, model="true", max_winding_temperature_c=t_max, thermal=th)
    value, bound = d.constraints["max_winding_temperature_c"]
    assert bound == t_max
    i_rms = reference(traj, act, np.array([d.compliance_rad_per_nm]))["max_rms_current_a"][0]
    assert value == pytest.approx(steady_state_temperature(float(i_rms), act, th)[0], rel=1e-12)
    assert value == pytest.approx(t_max, rel=1e-9)  # it binds: the free design was hotter
    # the stand-in (friction neglected) misses this: the coolest spring by its RMS current is too hot by eq. 6
    with pytest.raises(InfeasibleDesignError, match="max_winding_temperature_c"):
        design_spring(traj, act, max_winding_temperature_c=t_max, thermal=th)


def test_winding_temperature_limit_roundtrip_and_errors():
    from seadesign.design.drive_limits import winding_temperature_limit
    from seadesign.thermal import steady_state_temperature

    act, th = sd.ActuatorParams.table_i(), sd.ThermalParams.table_i()
    lim = winding_temperature_limit(100.0, act, th)
    assert steady_state_temperature(lim.bound, act, th)[0] == pytest.approx(100.0, rel=1e-12)
    with pytest.raises(TypeError, match="thermal must be a ThermalParams"):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), act, max_winding_temperature_c=100.0)
    with pytest.raises(ValueError, match="above the ambient"):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), act, max_winding_temperature_c=20.0, thermal=th)


@pytest.mark.parametrize("kwargs, match", [
    (dict(velocity_norm="bogus"), "velocity_norm must be"),
    (dict(winding_inductance_h=float("nan")), "winding_inductance_h must be finite"),
    (dict(winding_inductance_h=-1.0), "winding_inductance_h must be non-negative"),
    (dict(winding_inductance_h="1e-3"), "winding_inductance_h must be a real number"),
    (dict(power_bound_beta=0.0), "power_bound_beta must be positive"),
    (dict(thermal="table_i"), "thermal must be a ThermalParams"),
])
def test_modifiers_are_checked_without_their_limit(kwargs, match):
    """A modifier's bad value is refused even when its limit is not set (never silently unused)."""
    with pytest.raises((TypeError, ValueError), match=match):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), **kwargs)


def test_gear_sweep_on_the_true_model_matches_design_spring_per_ratio():
    from seadesign.design.batch import design_gear_ratios

    rng = np.random.default_rng(9)
    traj = spring_like(rng, n=150)
    act = sd.ActuatorParams.table_i().with_gear_efficiency(0.8, direction_dependent=True)
    ratios = np.array([10.0, 30.0, 60.0, 120.0])
    limits = dict(max_velocity_rad_per_s=True, max_voltage_v=24.0)
    sweep = design_gear_ratios(traj, act, ratios, model="true", **limits)
    assert sweep.feasible.sum() >= 2  # the check below compares designs, not only refusals
    for k, g in enumerate(ratios):
        a = act.replace(gear_ratio=float(g))
        try:
            d = design_spring(traj, a, model="true", **limits)
        except InfeasibleDesignError:
            assert not sweep.feasible[k]
            continue
        assert sweep.feasible[k]
        assert sweep.compliance_rad_per_nm[k] == d.compliance_rad_per_nm
        assert sweep.energy_exact_j[k] == pytest.approx(float(reference(traj, a, np.array([d.compliance_rad_per_nm]))
                                                            ["energy"][0]), rel=1e-9)


def test_nonlinear_design_reports_its_limits_with_friction():
    """A nonlinear (stand-in) design's friction-kept limits, against eqs. 7, 1 and 5 written out per sample."""
    rng = np.random.default_rng(21)
    traj = spring_like(rng, n=200)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=0.1)
    d = design_spring(traj, act, segments=6, max_velocity_rad_per_s=True, max_voltage_v=30.0, max_torque_nm=5.0)
    a = d.spring.compliance_at(traj.torque_nm)  # each sample's segment compliance
    r = act.gear_ratio
    dq = r * (traj.velocity_rad_per_s - traj.torque_rate_nm_per_s * a)
    ddq = r * (traj.acceleration_rad_per_s2 - traj.torque_accel_nm_per_s2 * a)
    band = 1e-9 * r * np.max(np.abs(traj.velocity_rad_per_s))
    tau = (act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + act.coulomb_nm * np.where(np.abs(dq) <= band, 0,
           np.sign(dq)) - traj.torque_nm / r)
    volt = act.resistance_ohm * tau / act.torque_constant_nm_per_a + act.torque_constant_nm_per_a * dq
    got = d.limits_with_friction
    assert got["max_velocity_rad_per_s (peak)"][0] == pytest.approx(np.abs(dq).max(), rel=1e-12)
    assert got["max_torque_nm"][0] == pytest.approx(np.abs(tau).max(), rel=1e-12)
    assert got["max_voltage_v"][0] == pytest.approx(np.abs(volt).max(), rel=1e-12)
    assert d.feasible_with_friction == all(v <= b * (1 + FEASIBILITY_RTOL) for v, b in got.values())


def test_stand_in_gear_sweep_says_which_designs_break_with_friction():
    """The stand-in's sweep: ``feasible_with_friction`` per ratio, held to the independent friction-kept reference."""
    from seadesign.design.batch import design_gear_ratios
    from seadesign.tasks import gear_ratio_sweep

    rng = np.random.default_rng(21)
    traj = spring_like(rng, n=200)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=0.08)  # a large Coulomb level: it decides some ratios
    ratios = np.linspace(8.0, 150.0, 40)
    free = design_gear_ratios(traj, act, ratios)
    peak_u = []
    for k, g in enumerate(ratios):  # the friction-kept voltage of the unconstrained stand-in, independently
        peak_u.append(float(reference(traj, act.replace(gear_ratio=float(g)),
                                      np.array([free.compliance_rad_per_nm[k]]))["max_voltage_v"][0]))
    bound = float(np.median(peak_u))  # some stand-in designs meet it only with friction neglected
    limits = dict(max_voltage_v=bound)
    sweep = design_gear_ratios(traj, act, ratios, **limits)
    table = gear_ratio_sweep(traj, act, ratios, **limits)
    seen_break = False
    for k, g in enumerate(ratios):
        if not sweep.feasible[k]:
            assert not sweep.feasible_with_friction[k] and not table.feasible_with_friction[k]
            continue
        a = act.replace(gear_ratio=float(g))
        ref = reference(traj, a, np.array([sweep.compliance_rad_per_nm[k]]))
        ok = bool(ref["max_voltage_v"][0] <= bound * (1 + FEASIBILITY_RTOL))
        assert bool(sweep.feasible_with_friction[k]) == ok == bool(table.feasible_with_friction[k]), g
        seen_break |= not ok
    assert seen_break  # the inputs do produce a stand-in design that breaks its supply with friction kept
    true = gear_ratio_sweep(traj, act, ratios, model="true", **limits)
    assert (true.feasible == true.feasible_with_friction).all()


def _fft_derivative(x, dt, k_max):
    """Periodic derivative by numpy's FFT, harmonics 0..k_max (independent of seadesign's)."""
    n = x.size
    c = np.fft.rfft(x)
    k = np.arange(c.size)
    c = np.where(k <= k_max, c, 0.0) * (2j * np.pi * k / (n * dt))
    if n % 2 == 0:
        c[-1] = 0.0  # the Nyquist term has no derivative
    return np.fft.irfft(c, n)


@pytest.mark.parametrize("seed", [3, 11, 17])
def test_true_model_voltage_with_inductance_against_brute_force(seed):
    """|R i + L di/dt + k_t q̇m| <= V with the Coulomb step in R i (di/dt of the friction-free current), on a grid."""
    from seadesign.design.drive_limits import bandwidth_harmonic

    rng = np.random.default_rng(seed)
    traj = spring_like(rng, n=160)
    act = sd.ActuatorParams.table_i().replace(gear_ratio=float(rng.uniform(30, 90)))
    k_max = bandwidth_harmonic(traj)
    L = 0.0  # set below so that L di/dt moves the voltage by a third of its size
    td = traj.torque_rate_nm_per_s
    hi = 2.0 * float(np.percentile(np.abs(traj.velocity_rad_per_s[td != 0] / td[td != 0]), 90)) + 1e-6
    grid = np.linspace(0.0, hi, 6001)

    def volt_l(alphas, L):
        out = []
        for a in alphas:
            ref = reference(traj, act, np.array([a]))
            r = act.gear_ratio
            dq = r * (traj.velocity_rad_per_s - traj.torque_rate_nm_per_s * a)
            ddq = r * (traj.acceleration_rad_per_s2 - traj.torque_accel_nm_per_s2 * a)
            tau0 = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq - traj.torque_nm / r  # no friction
            i0 = tau0 / act.torque_constant_nm_per_a
            mu_sign = np.where(np.abs(dq) <= 1e-9 * r * np.max(np.abs(traj.velocity_rad_per_s)), 0.0, np.sign(dq))
            tau = tau0 + act.coulomb_nm * mu_sign
            v = act.resistance_ohm * tau / act.torque_constant_nm_per_a + act.torque_constant_nm_per_a * dq
            out.append((float(np.max(np.abs(v + L * _fft_derivative(i0, traj.dt_s, k_max)))), float(ref["energy"][0])))
        return np.array(out)

    mid = np.array([0.5 * hi])
    r = act.gear_ratio
    i0 = (act.inertia_kg_m2 * r * (traj.acceleration_rad_per_s2 - traj.torque_accel_nm_per_s2 * mid[0])
          + act.viscous_nm_s_per_rad * r * (traj.velocity_rad_per_s - traj.torque_rate_nm_per_s * mid[0])
          - traj.torque_nm / r) / act.torque_constant_nm_per_a
    L = float(rng.uniform(0.3, 0.6)) * volt_l(mid, 0.0)[0, 0] / float(np.max(np.abs(_fft_derivative(i0, traj.dt_s,
                                                                                                       k_max))))
    vals = volt_l(grid, L)
    free = design_spring(traj, act, model="true", max_compliance_rad_per_nm=hi).compliance_rad_per_nm
    bound = 0.95 * volt_l([free], L)[0, 0]  # the unconstrained optimum is refused: the limit binds
    ok = vals[:, 0] <= bound
    assert ok.any() and not ok.all()
    plain = volt_l(grid, 0.0)[:, 0] <= bound
    assert (plain != ok).sum() > 0.01 * grid.size  # the inductance changes which compliances are allowed
    d = design_spring(traj, act, model="true", max_voltage_v=bound, winding_inductance_h=L,
                      max_compliance_rad_per_nm=hi)
    x = d.compliance_rad_per_nm
    v_x, e_x = volt_l([x], L)[0]
    assert v_x <= bound * (1 + FEASIBILITY_RTOL) + 1e-12  # the independent voltage meets the limit
    assert d.objective_value == pytest.approx(e_x, rel=1e-9)
    assert d.objective_value <= float(np.min(vals[ok, 1])) + 1e-9 * abs(float(np.min(vals[ok, 1])))
    assert d.feasible_with_friction


def test_margins_with_friction_from_the_independent_reference():
    """A stand-in design that breaks its supply with friction kept has a negative margin there, of the right size."""
    rng = np.random.default_rng(21)
    traj = spring_like(rng, n=200)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=0.08, gear_ratio=60.0)
    free = design_spring(traj, act)
    v_free = float(reference(traj, act, np.array([free.compliance_rad_per_nm]))["max_voltage_v"][0])
    d = None
    for f in np.linspace(0.90, 1.0, 41):  # a bound the stand-in meets without friction and breaks with it
        cand = design_spring(traj, act, max_voltage_v=f * v_free)
        if not cand.feasible_with_friction:
            d, bound = cand, f * v_free
            break
    assert d is not None  # the inputs do give such a design
    v = float(reference(traj, act, np.array([d.compliance_rad_per_nm]))["max_voltage_v"][0])
    margin = d.margins_with_friction["max_voltage_v"]
    assert margin < 0 and margin == pytest.approx(1.0 - v / bound, rel=1e-9)
    t = design_spring(traj, act, model="true", max_voltage_v=bound)
    assert all(m >= -FEASIBILITY_RTOL for m in t.margins_with_friction.values())


def test_frictionless_objective_gear_sweep_is_vectorised_and_matches_design_spring():
    from seadesign.design.batch import design_gear_ratios
    from seadesign.tasks import gear_ratio_sweep

    rng = np.random.default_rng(33)
    traj = spring_like(rng, n=180)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=0.08)
    ratios = np.linspace(8.0, 150.0, 25)
    limits = dict(max_velocity_rad_per_s=True, max_voltage_v=30.0, max_torque_nm=2.0)
    sweep = design_gear_ratios(traj, act, ratios, objective="energy_frictionless", **limits)
    plain = design_gear_ratios(traj, act, ratios, **limits)
    assert sweep.feasible.sum() >= 5
    moved = 0
    for k, g in enumerate(ratios):
        a = act.replace(gear_ratio=float(g))
        try:
            d = design_spring(traj, a, objective="energy_frictionless", **limits)
        except InfeasibleDesignError:
            assert not sweep.feasible[k]
            continue
        assert sweep.feasible[k]
        assert sweep.compliance_rad_per_nm[k] == pytest.approx(d.compliance_rad_per_nm, rel=1e-9, abs=1e-15)
        assert sweep.energy_convex_j[k] == pytest.approx(d.energy_convex_j, rel=1e-9)  # the actuator's own eq. 9
        assert sweep.energy_exact_j[k] == pytest.approx(d.energy_exact_j, rel=1e-9)
        moved += abs(sweep.compliance_rad_per_nm[k] - plain.compliance_rad_per_nm[k]) > 1e-9 * plain.compliance_rad_per_nm[k]
    assert moved >= 3  # the objective differs from eq. 9's: the comparison can fail
    table = gear_ratio_sweep(traj, act, ratios, objective="energy_frictionless", **limits)
    np.testing.assert_allclose(table.compliance_mrad_per_nm.to_numpy()[sweep.feasible],
                               1e3 * sweep.compliance_rad_per_nm[sweep.feasible], rtol=1e-12)
