"""Convex spring design: exact solver vs CVXPY, constraints, infeasibility, nonlinear springs, baselines."""


import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import seadesign as sd
from seadesign.design import InfeasibleDesignError, design_spring
from seadesign.design.problem import NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM
from seadesign.baselines import grid_search, natural_dynamics_compliance, nonlinear_optimization
from seadesign.energy import energy_exact_curve

from conftest import random_periodic


def test_paper_sinusoids_optimum_matches_grid_search(actuator, paper_sinusoid):
    best = design_spring(paper_sinusoid, actuator)
    assert best.compliance_rad_per_nm == pytest.approx(0.008, rel=1e-9)
    grid = grid_search(paper_sinusoid, actuator, np.linspace(0.004, 0.012, 801))
    assert grid.compliance_rad_per_nm == pytest.approx(best.compliance_rad_per_nm, abs=1e-5 + 1e-12)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10**6), mu=st.floats(0.0, 0.1), objective=st.sampled_from(["energy", "energy_frictionless"]))
def test_exact_solver_agrees_with_cvxpy(seed, mu, objective):
    rng = np.random.default_rng(seed)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=mu)
    tr = random_periodic(rng, n=128, harmonics=4)
    ex = design_spring(tr, act, objective)
    cv = design_spring(tr, act, objective, method="cvxpy")
    assert ex.objective_value <= cv.objective_value + 1e-6 * abs(cv.objective_value) + 1e-9
    assert cv.objective_value == pytest.approx(ex.objective_value, rel=1e-6, abs=1e-9)
    # the objective is flat near its minimum, so the interior-point tolerance (~1e-8 on the
    # objective) leaves the arg-min uncertain at the ~1e-7 rad/(N·m) level
    assert cv.compliance_rad_per_nm == pytest.approx(ex.compliance_rad_per_nm, rel=1e-3, abs=1e-6)


def test_exact_solver_agrees_with_cvxpy_under_constraints(actuator):
    rng = np.random.default_rng(7)
    tr = random_periodic(rng)
    free = design_spring(tr, actuator)
    kw = dict(max_elongation_rad=0.9 * free.peak_elongation_rad, max_velocity_rad_per_s=2 * free.peak_velocity_rad_per_s,
              max_voltage_v=2 * free.peak_voltage_v)
    ex = design_spring(tr, actuator, **kw)
    cv = design_spring(tr, actuator, method="cvxpy", **kw)
    assert cv.objective_value == pytest.approx(ex.objective_value, rel=1e-6)


def test_constraint_becomes_active_and_holds(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    free = design_spring(tr, actuator)
    bound = 0.8 * free.peak_elongation_rad
    tight = design_spring(tr, actuator, max_elongation_rad=bound)
    assert "max_elongation_rad" in tight.active_constraints
    assert tight.peak_elongation_rad <= bound * (1 + 1e-9)
    assert tight.energy_convex_j > free.energy_convex_j
    vbound = 0.9 * tight.peak_velocity_rad_per_s
    with pytest.raises(InfeasibleDesignError):
        design_spring(tr, actuator, max_elongation_rad=bound, max_velocity_rad_per_s=vbound)
    tv = design_spring(tr, actuator, max_elongation_rad=1.1 * bound, max_velocity_rad_per_s=vbound)
    assert tv.peak_velocity_rad_per_s <= vbound * (1 + 1e-9)


def test_torque_and_voltage_constraints_hold(actuator):
    tr = sd.LoadTrajectory.sinusoid(4.0)
    free = design_spring(tr, actuator)
    from seadesign.model import motor_torque_nm, supply_voltage_v

    tmax = 0.95 * np.max(np.abs(motor_torque_nm(tr, actuator, free.spring, friction=False)))
    d = design_spring(tr, actuator, max_torque_nm=tmax)
    assert np.max(np.abs(motor_torque_nm(tr, actuator, d.spring, friction=False))) <= tmax * (1 + 1e-9)
    assert "max_torque_nm" in d.active_constraints
    # the frictionless optimum (8.17 mrad/(N·m)) needs ~0.25 V; the voltage minimum is at 8.0
    free_nf = design_spring(tr, actuator, "energy_frictionless")
    vmax = 0.22
    assert np.max(np.abs(supply_voltage_v(tr, actuator, free_nf.spring, friction=False))) > vmax
    d = design_spring(tr, actuator, "energy_frictionless", max_voltage_v=vmax)
    assert np.max(np.abs(supply_voltage_v(tr, actuator, d.spring, friction=False))) <= vmax * (1 + 1e-9)
    assert "max_voltage_v" in d.active_constraints
    dc = design_spring(tr, actuator, "energy_frictionless", max_voltage_v=vmax, method="cvxpy")
    assert dc.compliance_rad_per_nm == pytest.approx(d.compliance_rad_per_nm, rel=1e-5)


def test_infeasible_names_the_conflict(actuator):
    tr = sd.LoadTrajectory.sinusoid(1.0)
    with pytest.raises(InfeasibleDesignError) as err:
        design_spring(tr, actuator, max_elongation_rad=0.01, min_compliance_rad_per_nm=0.005)
    assert set(err.value.conflicts) == {"max_elongation_rad", "min_compliance_rad_per_nm"}
    assert "max_elongation_rad" in str(err.value)
    with pytest.raises(InfeasibleDesignError) as err:
        design_spring(tr, actuator, segments=4, max_elongation_rad=0.01, min_compliance_rad_per_nm=0.005)
    assert "max_elongation_rad" in err.value.conflicts
    with pytest.raises(InfeasibleDesignError, match="max_velocity_rad_per_s"):
        design_spring(sd.LoadTrajectory.sinusoid(4.0, position_amplitude_rad=2.0), actuator,
                      max_velocity_rad_per_s=1.0, max_elongation_rad=0.01)


def test_nonlinear_never_worse_than_linear(actuator):
    rng = np.random.default_rng(5)
    for _ in range(3):
        tr = random_periodic(rng)
        lin = design_spring(tr, actuator)
        for m in (2, 5, 12):
            # the law needs the same bounds: a nonlinear spring's default floor (NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM)
            # keeps it invertible, so against the linear optimum (floor 0) it is compared with the floor 0 too
            nl = design_spring(tr, actuator, segments=m, min_compliance_rad_per_nm=0.0)
            assert nl.objective_value <= lin.objective_value + 1e-6 * abs(lin.objective_value) + 1e-9
            assert np.all(nl.spring.compliances_rad_per_nm >= -1e-12)
            floor = design_spring(tr, actuator, segments=m)  # the default floor holds
            assert np.all(floor.spring.compliances_rad_per_nm >= NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM)


def test_nonlinear_constraints_and_user_breakpoints(actuator):
    rng = np.random.default_rng(6)
    tr = random_periodic(rng, q_scale=0.01)  # a draw whose energy optimum is compliant (not rigid)
    lo, hi = tr.torque_nm.min(), tr.torque_nm.max()
    bps = np.array([min(lo, 0) - 1, 0.0, max(hi, 0) + 1])
    free = design_spring(tr, actuator, segments=2, breakpoints_nm=bps)
    emax, vmax = 0.9 * free.peak_elongation_rad, 2 * free.peak_velocity_rad_per_s
    nl = design_spring(tr, actuator, segments=2, breakpoints_nm=bps, max_elongation_rad=emax, max_velocity_rad_per_s=vmax)
    np.testing.assert_array_equal(nl.spring.breakpoints_nm, bps)
    assert nl.peak_elongation_rad <= emax * (1 + 1e-6)
    assert nl.peak_velocity_rad_per_s <= vmax * (1 + 1e-6)
    with pytest.raises(ValueError, match="segments"):
        design_spring(tr, actuator, segments=3, breakpoints_nm=bps)


def test_velocity_objectives_known_answers(actuator, paper_sinusoid):
    for obj in ("rms_velocity", "peak_velocity", ("velocity_norm", 4)):
        d = design_spring(paper_sinusoid, actuator, obj)
        assert d.compliance_rad_per_nm == pytest.approx(0.008, rel=1e-6)
    # rms: closed form Σ q̇ τ̇ / Σ τ̇² on a random trajectory, cross-checked with CVXPY
    rng = np.random.default_rng(9)
    tr = random_periodic(rng)
    d = design_spring(tr, actuator, "rms_velocity")
    expected = np.sum(tr.velocity_rad_per_s * tr.torque_rate_nm_per_s) / np.sum(tr.torque_rate_nm_per_s**2)
    assert d.compliance_rad_per_nm == pytest.approx(max(expected, 0.0), rel=1e-9, abs=1e-12)
    p = design_spring(tr, actuator, "peak_velocity")
    pc = design_spring(tr, actuator, "peak_velocity", method="cvxpy")
    assert p.objective_value == pytest.approx(pc.objective_value, rel=1e-5)


def test_weighted_objective(actuator):
    tr = random_periodic(np.random.default_rng(3))
    e = design_spring(tr, actuator, "energy")
    v = design_spring(tr, actuator, "rms_velocity")
    mix = design_spring(tr, actuator, {"energy": 1.0, "rms_velocity": 1e-3})
    lo, hi = sorted([e.compliance_rad_per_nm, v.compliance_rad_per_nm])
    assert lo - 1e-9 <= mix.compliance_rad_per_nm <= hi + 1e-9
    mc = design_spring(tr, actuator, {"energy": 1.0, "rms_velocity": 1e-3}, method="cvxpy")
    assert mc.objective_value == pytest.approx(mix.objective_value, rel=1e-6)


def test_bad_arguments(actuator, paper_sinusoid):
    with pytest.raises(ValueError, match="objective must be one of"):
        design_spring(paper_sinusoid, actuator, "power")
    with pytest.raises(ValueError, match="method"):
        design_spring(paper_sinusoid, actuator, method="magic")
    with pytest.raises(TypeError, match="unexpected keyword"):
        design_spring(paper_sinusoid, actuator, max_speed=3)
    with pytest.raises(ValueError, match="max_elongation_rad must be positive"):
        design_spring(paper_sinusoid, actuator, max_elongation_rad=-1)
    with pytest.raises(TypeError, match="actuator"):
        design_spring(paper_sinusoid, "table_i")


def test_baselines(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    assert natural_dynamics_compliance(tr) == pytest.approx(0.008)
    rng = np.random.default_rng(12)
    tr = random_periodic(rng)
    best = design_spring(tr, actuator)
    res = nonlinear_optimization(tr, actuator, starts=[0.0005, 0.01, 0.05])
    # scipy on the exact energy never beats the grid; the convex optimum is within the grid's resolution
    grid = grid_search(tr, actuator, np.linspace(0, 0.05, 2001))
    assert res.best_energy_j >= grid.energy_j - 1e-3 * abs(grid.energy_j) - 1e-9
    assert energy_exact_curve(tr, actuator, [best.compliance_rad_per_nm])[0] <= grid.energy_j + 0.02 * abs(grid.energy_j)
    assert len(res.starts) == 3


def test_multi_task_and_tolerance(actuator):
    a = sd.LoadTrajectory.sinusoid(1.0)
    b = sd.LoadTrajectory.sinusoid(2.0, position_amplitude_rad=0.02)
    both = design_spring([a, b], actuator, weights=[0.5, 0.5])
    ea, eb = design_spring(a, actuator), design_spring(b, actuator)
    lo, hi = sorted([ea.compliance_rad_per_nm, eb.compliance_rad_per_nm])
    assert lo - 1e-12 <= both.compliance_rad_per_nm <= hi + 1e-12
    assert len(both.per_task) == 2
    cv = design_spring([a, b], actuator, weights=[0.5, 0.5], method="cvxpy")
    assert cv.objective_value == pytest.approx(both.objective_value, rel=1e-6)
    robust = design_spring(a, actuator, max_elongation_rad=0.03, compliance_tolerance=0.1)
    assert robust.compliance_rad_per_nm * 1.1 * 5 <= 0.03 * (1 + 1e-9)


def test_solver_failure_is_reported_with_status(actuator):
    from seadesign.design import SolverError

    with pytest.raises(ValueError, match="solver must be one of the installed CVXPY solvers.*NOT_A_SOLVER"):
        design_spring(sd.LoadTrajectory.sinusoid(1.0), actuator, segments=3, solver="NOT_A_SOLVER")
    # SCIPY solves LPs only: the quadratic program of eq. 9 makes it fail, which is reported with its status
    with pytest.raises(SolverError) as err:
        design_spring(sd.LoadTrajectory.sinusoid(1.0), actuator, segments=3, method="cvxpy", solver="SCIPY")
    assert err.value.status == "solver_error" and "SCIPY" in str(err.value)
