"""Regression tests for the defects of issue 9 (each numbered as in the issue)."""

import math
import warnings

import numpy as np
import pytest

import seadesign as sd
from seadesign import data, energy, model, tasks, thermal
from seadesign.design import FEASIBILITY_RTOL, InfeasibleDesignError, SolverError, constraint_values, design_spring
from seadesign.friction import identify_friction
from seadesign.springs import LinearSpring, PiecewiseLinearSpring


def test_1_piecewise_spring_energy_is_positive_for_negative_torque():
    sp = PiecewiseLinearSpring([-5, 0, 5], [0.01, 0.002])
    assert sp.energy_j([-5.0])[0] == pytest.approx(0.5 * 0.01 * 25)
    assert sp.energy_j([5.0])[0] == pytest.approx(0.5 * 0.002 * 25)
    # a symmetric piecewise spring equals the linear one on both sides
    lin, pw = LinearSpring(0.004), PiecewiseLinearSpring([-3, -1, 2, 3], [0.004] * 3)
    tau = np.linspace(-6, 6, 13)
    np.testing.assert_allclose(pw.energy_j(tau), lin.energy_j(tau), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("method", ["exact", "cvxpy"])
@pytest.mark.parametrize("kind", ["zero", "constant"])
def test_2_flat_objective_gives_the_smallest_feasible_compliance(actuator, method, kind):
    n = 64
    t = np.arange(n) / n
    tau = np.zeros(n) if kind == "zero" else np.full(n, 3.0)
    traj = sd.LoadTrajectory(t, np.zeros(n), np.zeros(n), np.zeros(n), tau, np.zeros(n), np.zeros(n))
    d = design_spring(traj, actuator, method=method, min_compliance_rad_per_nm=1e-3, max_elongation_rad=0.2)
    assert math.isfinite(d.objective_value) and math.isfinite(d.energy_exact_j)
    if method == "exact":
        assert d.compliance_rad_per_nm == 1e-3 and d.optimum_unique is False
        assert "not unique" in d.summary()
    other = design_spring(traj, actuator, method="cvxpy" if method == "exact" else "exact",
                          min_compliance_rad_per_nm=1e-3, max_elongation_rad=0.2)
    assert d.objective_value == pytest.approx(other.objective_value, rel=1e-9, abs=1e-12)


def test_3_monte_carlo_uses_eq1_with_the_package_sign_convention(actuator):
    traj = sd.LoadTrajectory.sinusoid(2.0)
    # at the optimum (0.008) the motor is at rest and either Coulomb sign passes: test where it moves
    for alpha in (0.003, 0.012):
        dq = actuator.gear_ratio * (traj.velocity_rad_per_s - alpha * traj.torque_rate_nm_per_s)
        assert np.min(np.abs(dq)) > 1e-3  # moving at every sample (asserted, not assumed)
        mc = tasks.monte_carlo(alpha, traj, actuator, draws=5)
        np.testing.assert_allclose(mc.energy_j, energy.energy_exact(traj, actuator, alpha), rtol=1e-12)


def test_3_eq1_has_one_sign_convention():
    """Behaviour, not source: every route to the motor torque and energy agrees with eq. 1 written out here.

    Eq. 1: tau_m = I_m qdd_m + b_m qd_m + mu_t sign(qd_m) - tau_l/r; eq. 8: E = dt sum(tau_m^2/km^2 + tau_m qd_m).
    A second copy of eq. 1 with another sign or threshold (in energy, tasks or model) would disagree here.
    """
    traj, a = sd.LoadTrajectory.sinusoid(2.0), 0.003
    act = sd.ActuatorParams.table_i()
    r = act.gear_ratio
    dq = r * (traj.velocity_rad_per_s - a * traj.torque_rate_nm_per_s)
    ddq = r * (traj.acceleration_rad_per_s2 - a * traj.torque_accel_nm_per_s2)
    assert np.min(np.abs(dq)) > 1e-3
    tau = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + act.coulomb_nm * np.sign(dq) - traj.torque_nm / r
    km2 = act.torque_constant_nm_per_a**2 / act.resistance_ohm
    e = traj.dt_s * np.sum(tau**2 / km2 + tau * dq)
    np.testing.assert_allclose(model.motor_torque_nm(traj, act, a), tau, rtol=1e-12, atol=1e-12)
    assert energy.energy_exact(traj, act, a) == pytest.approx(e, rel=1e-12)
    assert energy.energy_exact_curve(traj, act, [a])[0] == pytest.approx(e, rel=1e-12)
    assert tasks.monte_carlo(a, traj, act, draws=2).energy_j[0] == pytest.approx(e, rel=1e-12)
    np.testing.assert_allclose(model.electrical_power_w(traj, act, a), tau**2 / km2 + tau * dq, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("chunk", [-1, 0, 1.5, "2"])
def test_4_monte_carlo_chunk_is_checked(actuator, chunk):
    traj = sd.LoadTrajectory.sinusoid(2.0)
    with pytest.raises((ValueError, TypeError), match="chunk"):
        tasks.monte_carlo(0.008, traj, actuator, draws=10, chunk=chunk)


def test_5_cvxpy_designs_meet_tight_bounds(actuator):
    traj = sd.LoadTrajectory.sinusoid(2.0)
    for segments in (1, 4):
        try:
            d = design_spring(traj, actuator, segments=segments, method="cvxpy", max_elongation_rad=1e-9,
                              min_compliance_rad_per_nm=0.0)  # (the nonlinear default floor would conflict)
        except SolverError as exc:  # refused, naming the constraint, is acceptable; a violation is not
            assert "max_elongation_rad" in str(exc)
            continue
        assert d.peak_elongation_rad <= 1e-9 * (1 + FEASIBILITY_RTOL)


def test_6_feasibility_of_nonlinear_springs_is_checked(actuator):
    traj = sd.LoadTrajectory.sinusoid(2.0)
    soft = PiecewiseLinearSpring([-5, 0, 5], [0.2, 0.2])  # 1 rad elongation at 5 N·m
    assert tasks._feasible_everywhere(soft, [traj], actuator, {"max_elongation_rad": 0.26}) is False
    stiff = PiecewiseLinearSpring([-5, 0, 5], [0.01, 0.01])
    assert tasks._feasible_everywhere(stiff, [traj], actuator, {"max_elongation_rad": 0.26}) is True
    vals = constraint_values(soft, traj, actuator, max_elongation_rad=0.26)
    assert vals["max_elongation_rad"][0] == pytest.approx(0.2 * np.max(np.abs(traj.torque_nm)), rel=1e-12)
    assert not vals["max_elongation_rad"][2]


def test_7_thermal_long_horizons_reach_the_steady_state(actuator, thermal):
    for current, horizon in ((3.0, 1e20), (4.0, 1e20), (4.0, 1e50)):
        res = thermal_winding(current, horizon, actuator, thermal)
        assert res == pytest.approx(sd.thermal.steady_state_temperature(current, actuator, thermal)[0], rel=1e-12)
    i_run = sd.thermal.runaway_current_a(actuator, thermal)
    for current, horizon in ((60.0, 3600.0), (1.01 * i_run, 1e20)):
        with pytest.raises(ValueError, match="thermal runaway"):
            thermal_winding(current, horizon, actuator, thermal)
        with pytest.raises(ValueError, match="thermal runaway"):
            sd.thermal.steady_state_temperature(current, actuator, thermal)


def thermal_winding(current, horizon, actuator, th):
    return thermal.winding_temperature([0.0, horizon], [current, current], actuator, th).winding_c[-1]


def test_8_half_a_sine_is_not_a_cycle():
    t = np.arange(100) / 100
    with pytest.raises(ValueError, match="slope of position_rad"):
        sd.LoadTrajectory.from_samples(t, np.sin(np.pi * t), np.sin(np.pi * t))
    with pytest.warns(sd.OpenCycleWarning, match="slope"):
        sd.LoadTrajectory.from_samples(t, np.sin(np.pi * t), np.sin(np.pi * t), allow_open=True)


def _write_bench_folder(tmp_path, cycles=None, stack=6):
    src = data.bench_dir() / "bench_f4hz_n6_t1.csv.gz"
    df = data.read_log(src)
    if cycles is not None:
        df = df.iloc[: int(round(cycles * 75))]
    df["stack_springs"] = stack
    out = tmp_path / "logs"
    out.mkdir()
    df.to_csv(out / "log.csv", index=False)
    return out


def test_8_bench_log_with_a_fractional_cycle_is_refused(tmp_path):
    folder = _write_bench_folder(tmp_path, cycles=2.5)
    with pytest.raises(data.SchemaError, match="2.5. load cycles at frequency_hz=4"):
        data.load_bench(folder, compliances={6: 0.006})


@pytest.mark.parametrize("bad", [{6: 0.0}, {6: float("nan")}, {6: -0.006}, {6.7: 0.006}, {"x": 0.006}])
def test_9_bench_compliances_are_checked(tmp_path, bad):
    folder = _write_bench_folder(tmp_path)
    with pytest.raises((ValueError, TypeError), match="compliances"):
        data.load_bench(folder, compliances=bad)


def test_9_fractional_stack_in_a_log_is_refused(tmp_path):
    folder = _write_bench_folder(tmp_path, stack=6.7)
    with pytest.raises(data.SchemaError, match="stack_springs"):
        data.load_bench(folder, compliances={6: 0.006})


def test_10_huge_inputs_are_refused_by_name(actuator):
    with pytest.raises(ValueError, match="torque_amplitude_nm"):
        sd.LoadTrajectory.sinusoid(2.0, torque_amplitude_nm=1e300)
    t = np.arange(64) / 64
    q = np.sin(2 * np.pi * t)
    q[3] = 3.7e151
    with pytest.raises(ValueError, match="position_rad"):
        sd.LoadTrajectory.from_samples(t, q, np.sin(2 * np.pi * t))
    with pytest.raises(ValueError, match="inertia_kg_m2"):
        actuator.replace(inertia_kg_m2=1e300)


def test_11_strings_are_not_booleans_and_complex_is_not_real(actuator):
    t = np.arange(64) / 64
    s = np.sin(2 * np.pi * t)
    for kw in ({"periodic": "False"}, {"allow_open": "no"}):
        with pytest.raises(TypeError, match=next(iter(kw))):
            sd.LoadTrajectory.from_samples(t, s, s, **kw)
    traj = sd.LoadTrajectory.sinusoid(2.0)
    with pytest.raises(TypeError, match="friction"):
        model.motor_torque_nm(traj, actuator, 0.008, friction="no")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(TypeError, match="position_rad.*complex"):
            sd.LoadTrajectory.from_samples(t, s + 1j * s, s)


def test_12_errors_name_the_argument(actuator):
    with pytest.raises(TypeError, match="traj"):
        sd.energy_convex(None, actuator, 0.008)
    with pytest.raises(ValueError, match="frequency_hz"):
        sd.LoadTrajectory.sinusoid(1e-300)
    with pytest.raises(ValueError, match="frequency_hz"):
        sd.LoadTrajectory.sinusoid(1e-310)
    v = np.tile([1.0, -1.0], 50)
    with pytest.raises(ValueError, match="motor_velocity_rad_per_s.*two distinct speeds"):
        identify_friction(np.zeros(100), np.zeros(100), v, 50.0)


# ---------------------------------------------------------------------------- found by an adversarial review
# (the one-pass linear path, the nonlinear gear sweep and the direct QP, against their reference paths)
def _flat_sinusoid():
    """The paper's sinusoid without torque: motor velocity does not depend on the compliance."""
    return sd.LoadTrajectory.sinusoid(1.0, torque_amplitude_nm=0.0)


def test_compliance_free_sample_exactly_at_the_bound_is_feasible(actuator):
    tr = _flat_sinusoid()
    v = design_spring(tr, actuator).peak_velocity_rad_per_s
    one = design_spring(tr, actuator, max_velocity_rad_per_s=v)  # the one-pass path
    general = design_spring([tr, tr], actuator, weights=[1.0, 0.0], max_velocity_rad_per_s=v)  # interval_affine
    assert one.compliance_rad_per_nm == general.compliance_rad_per_nm == 0.0


def test_compliance_free_samples_over_the_bound_name_the_limit(actuator):
    n = 9
    z = np.zeros(n)
    tr = sd.LoadTrajectory(np.arange(n) * 0.1, z, np.full(n, -2e-7), z, z, z, z, periodic=True)
    for traj, kw in ((tr, {}), ([tr, tr], {"weights": [1.0, 0.0]})):
        with pytest.raises(InfeasibleDesignError) as exc:
            design_spring(traj, actuator, max_velocity_rad_per_s=5e-6, **kw)
        assert exc.value.conflicts == ("max_velocity_rad_per_s (peak)",)
    flat = _flat_sinusoid()
    v = design_spring(flat, actuator).peak_velocity_rad_per_s
    for method in ("exact", "cvxpy"):  # a nonlinear spring too, on both paths
        with pytest.raises(InfeasibleDesignError) as exc:
            design_spring(flat, actuator, segments=2, breakpoints_nm=[-1, 0, 1], method=method,
                          max_velocity_rad_per_s=0.5 * v)
        assert exc.value.conflicts == ("max_velocity_rad_per_s (peak)",)


def test_denormal_coulomb_level_on_the_one_pass_path(actuator):
    ankle = data.gait("walk_Winter", joint="ankle")
    act = actuator.replace(coulomb_nm=1e-300)  # warnings are errors here: no overflow
    one = design_spring(ankle, act)
    general = design_spring([ankle, ankle], act, weights=[1.0, 0.0])
    assert one.compliance_rad_per_nm == pytest.approx(general.compliance_rad_per_nm, rel=1e-12)


def test_nonlinear_gear_sweep_with_infeasible_ratios_and_bounds(actuator):
    from seadesign.design.batch import design_gear_ratios

    tr = sd.LoadTrajectory.sinusoid(2.0, torque_amplitude_nm=0.0, sample_rate_hz=40.0)
    pk = design_spring(tr, actuator).peak_velocity_rad_per_s
    b = design_gear_ratios(tr, actuator, [50.0, 120.0], segments=2, breakpoints_nm=[-1, 0, 1],
                           max_velocity_rad_per_s=1.01 * pk, max_elongation_rad=1e-3)  # no warning
    assert b.feasible.tolist() == [True, False] and b.conflicts[1] == ("max_velocity_rad_per_s (peak)",)
    with pytest.raises(InfeasibleDesignError) as exc:
        design_gear_ratios(sd.LoadTrajectory.sinusoid(2.0), actuator, [50.0], segments=2,
                           min_compliance_rad_per_nm=0.01, max_compliance_rad_per_nm=0.005, max_torque_nm=0.05)
    assert set(exc.value.conflicts) == {"min_compliance_rad_per_nm", "max_compliance_rad_per_nm"}


def test_direct_qp_relative_accuracy_on_a_tiny_energy():
    n = 12
    t, z = np.arange(n) * 0.01, np.zeros(n)
    td = 1e-4 * np.array([0.72, -0.056, 0.96, -0.53, -2.08, 0.78, 0.079, 2.03, -0.36, 1.13, 0.60, 0.72])
    tdd = 1e-4 * np.array([0, -7.46, 1.13, 0, 0, 0, 3.50, 0, 0, -10.06, -0.52, 0])
    tr = sd.LoadTrajectory(t, z, z, np.full(n, -1.06e-5), np.full(n, 6.6e-6), td, tdd, periodic=True)
    act = sd.ActuatorParams.table_i().replace(gear_ratio=7.3)
    # the default equal-width segments of this constant torque, given explicitly: two hold no sample, which the
    # default segments now refuse (the case is about the QP's accuracy, not the segments)
    kw = dict(segments=3, breakpoints_nm=np.linspace(0.0, 6.6e-6, 4), max_velocity_rad_per_s=1.0,
              min_compliance_rad_per_nm=0.001)
    exact = design_spring(tr, act, **kw).objective_value
    qp = design_spring(tr, act, method="cvxpy", **kw)
    assert qp.solver == "CLARABEL (direct QP)"
    assert qp.objective_value == pytest.approx(exact, rel=1e-6)  # was 1.7e-5 before the QP was normalised
