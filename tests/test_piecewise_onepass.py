"""The one-pass nonlinear design (seadesign.design.piecewise) against the general problem path it short-cuts."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import seadesign as sd
from seadesign.design import InfeasibleDesignError, build_constraints, design_spring
from seadesign.design import piecewise, separable
from seadesign.design.objectives import parse_objective
from seadesign.design.problem import DesignProblem, as_tasks, resolve_breakpoints
from seadesign.design.report import constraint_table

from conftest import limits_around, random_periodic


def general_path(tr, act, objective, cons, lower, upper, b):
    """The answer of the general path: DesignProblem, the separable solver, the constraint table."""
    problem = DesignProblem(as_tasks(tr), act, b.size - 1, b, [1.0], "sum")
    alpha, _ = separable.solve(problem, parse_objective(objective), cons, lower, upper)
    return alpha, constraint_table(problem, cons, alpha), problem.objective_at_optimum


limit_factor = st.one_of(st.none(), st.floats(0.3, 1.5))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), mu=st.sampled_from([0.0, 0.036, 0.1]), m=st.sampled_from([2, 3, 7, 20]),
       zero=st.booleans(),
       objective=st.sampled_from(["energy", "energy_frictionless", {"energy": 2.0, "energy_frictionless": 0.5}]),
       fv=limit_factor, fu=limit_factor, ft=limit_factor, fe=limit_factor,
       lower=st.sampled_from([0.0, 1e-3]), upper=st.sampled_from([None, 4e-3, 0.05]))
def test_one_pass_equals_general_path(seed, mu, m, zero, objective, fv, fu, ft, fe, lower, upper):
    rng = np.random.default_rng(seed)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=mu)
    tr = random_periodic(rng, n=int(rng.choice([128, 200, 300])), harmonics=4, q_scale=0.05, tau_scale=5.0)
    tau = tr.torque_nm
    if zero:  # the default breakpoints: zero is one of them only by chance
        b = resolve_breakpoints(as_tasks(tr), m)
    else:  # a segment straddles zero
        b = np.linspace(float(tau.min()) - 0.3, float(tau.max()) + 0.1, m + 1)
    free = design_spring(tr, act, objective, segments=m, breakpoints_nm=b)
    cons = build_constraints(act, **limits_around(free, fv, fu, ft, fe))  # often active, sometimes infeasible
    obj = parse_objective(objective)
    try:
        ref = general_path(tr, act, objective, cons, lower, upper, b)
    except InfeasibleDesignError as exc:
        with pytest.raises(InfeasibleDesignError) as got:
            piecewise.solve(tr, act, obj, cons, lower, upper, b)
        assert sorted(got.value.conflicts) == sorted(exc.conflicts)
        return
    alpha, table, value, _ = piecewise.solve(tr, act, obj, cons, lower, upper, b)
    scale = max(float(np.max(ref[0])), 1e-12)
    np.testing.assert_allclose(alpha, ref[0], rtol=1e-9, atol=1e-9 * scale)
    assert value == pytest.approx(ref[2], rel=1e-9, abs=1e-12)
    assert list(table) == list(ref[1])
    for name, (v, bound) in ref[1].items():
        assert table[name][1] == bound
        assert table[name][0] == pytest.approx(v, rel=1e-9, abs=1e-12)


def test_design_spring_takes_the_one_pass_path_and_reports_the_same(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    free = design_spring(tr, actuator, segments=8)
    kw = dict(segments=8, max_velocity_rad_per_s=True, max_elongation_rad=0.5 * free.peak_elongation_rad,
              max_voltage_v=True)
    one = design_spring(tr, actuator, **kw)
    general = design_spring([tr, tr], actuator, weights=[1.0, 0.0], **kw)  # two tasks: the general path
    assert one.method == general.method == "exact" and one.solver == general.solver == "separable"
    np.testing.assert_allclose(one.spring.compliances_rad_per_nm, general.spring.compliances_rad_per_nm,
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(one.spring.breakpoints_nm, general.spring.breakpoints_nm)
    assert one.objective_value == pytest.approx(general.objective_value, rel=1e-12)
    assert one.active_constraints == general.active_constraints == ("max_elongation_rad",)
    assert one.optimum_unique is general.optimum_unique is None
    for name, (v, bound) in general.constraints.items():
        assert one.constraints[name] == (pytest.approx(v, rel=1e-12), bound)


def test_one_pass_declines_what_it_does_not_cover(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    b = resolve_breakpoints(as_tasks(tr), 4)
    obj = parse_objective("energy")
    rms = build_constraints(actuator, max_velocity_rad_per_s=100.0, velocity_norm="rms")
    assert piecewise.solve(tr, actuator, obj, rms, 0.0, None, b) is None
    current = build_constraints(actuator, max_current_a=5.0)
    assert piecewise.solve(tr, actuator, obj, current, 0.0, None, b) is None
    assert piecewise.solve(tr, actuator, parse_objective("rms_velocity"), [], 0.0, None, b) is None
    geared = actuator.with_gear_efficiency(0.8, direction_dependent=True)
    assert piecewise.solve(tr, geared, obj, [], 0.0, None, b) is None


def test_one_pass_flat_objective_and_empty_segments(actuator):
    t = np.linspace(0, 1, 64, endpoint=False)
    zero = np.zeros_like(t)
    flat = sd.LoadTrajectory(t, zero, zero, zero, zero, zero, zero)
    d = design_spring(flat, actuator, segments=3, breakpoints_nm=[-1.0, 0.0, 1.0, 2.0], min_compliance_rad_per_nm=2e-3)
    np.testing.assert_array_equal(d.spring.compliances_rad_per_nm, [2e-3, 2e-3, 2e-3])
    assert d.optimum_unique is False
    # segments beyond the torque range hold no sample: their compliance is free, the smallest is returned
    tr = sd.LoadTrajectory.sinusoid(2.0)
    b = [-200.0, -100.0, -50.0, 0.0, 50.0, 100.0, 200.0]  # the sinusoid's torque stays inside ±50 N·m
    d = design_spring(tr, actuator, segments=6, breakpoints_nm=b, min_compliance_rad_per_nm=1e-4,
                      max_velocity_rad_per_s=True)
    a = d.spring.compliances_rad_per_nm
    assert a[0] == a[-1] == 1e-4
    ref = design_spring([tr, tr], actuator, weights=[1.0, 0.0], segments=6, breakpoints_nm=b,
                        min_compliance_rad_per_nm=1e-4, max_velocity_rad_per_s=True)
    np.testing.assert_allclose(a, ref.spring.compliances_rad_per_nm, rtol=1e-12)


def test_one_pass_conflicts_name_the_limits(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    for kw, expected in [(dict(max_velocity_rad_per_s=1.0, max_compliance_rad_per_nm=1e-4),
                          {"max_velocity_rad_per_s (peak)", "max_compliance_rad_per_nm"}),
                         (dict(max_elongation_rad=1e-4, min_compliance_rad_per_nm=5e-3),
                          {"max_elongation_rad", "min_compliance_rad_per_nm"})]:
        with pytest.raises(InfeasibleDesignError) as one:
            design_spring(tr, actuator, segments=5, **kw)
        with pytest.raises(InfeasibleDesignError) as general:
            design_spring([tr, tr], actuator, weights=[1.0, 0.0], segments=5, **kw)
        assert set(one.value.conflicts) == set(general.value.conflicts) == expected
