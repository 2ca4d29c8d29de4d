"""The one-pass linear design (seadesign.design.linear) against the general problem path it short-cuts."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import seadesign as sd
from seadesign.design import InfeasibleDesignError, build_constraints, design_spring
from seadesign.design import exact, linear
from seadesign.design.objectives import parse_objective
from seadesign.design.problem import DesignProblem, as_tasks

from conftest import limits_around, random_periodic


def general_path(tr, act, objective, cons, lower, upper):
    """The answer of the general path: DesignProblem, feasible interval, exact 1-D solve."""
    problem = DesignProblem(as_tasks(tr), act, 1, None, [1.0], "sum")
    lo, hi = exact.feasible_interval(problem, cons, lower, upper)
    obj = parse_objective(objective)
    x, _ = exact.solve_linear(problem, obj, lo, hi)
    table = {c.name: (c.value(problem.scenarios[0], np.array([x])), c.bound) for c in cons}
    return x, table, problem.objective_at_optimum


limit_factor = st.one_of(st.none(), st.floats(0.5, 1.5))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), mu=st.sampled_from([0.0, 0.036, 0.1, 2.2250738585072014e-308]),
       objective=st.sampled_from(["energy", "energy_frictionless", {"energy": 2.0, "energy_frictionless": 0.5}]),
       fv=limit_factor, fu=limit_factor, ft=limit_factor, fe=limit_factor,
       lower=st.sampled_from([0.0, 1e-3]), upper=st.sampled_from([None, 4e-3, 0.05]))
def test_one_pass_equals_general_path(seed, mu, objective, fv, fu, ft, fe, lower, upper):
    rng = np.random.default_rng(seed)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=mu)
    tr = random_periodic(rng, n=int(rng.choice([128, 200, 256, 300])), harmonics=4, q_scale=0.05, tau_scale=5.0)
    free = design_spring(tr, act, objective)
    cons = build_constraints(act, **limits_around(free, fv, fu, ft, fe))  # often active, sometimes infeasible
    obj = parse_objective(objective)
    try:
        ref = general_path(tr, act, objective, cons, lower, upper)
    except InfeasibleDesignError as exc:
        with pytest.raises(InfeasibleDesignError) as got:
            linear.solve(tr, act, obj, cons, lower, upper)
        assert sorted(got.value.conflicts) == sorted(exc.conflicts)
        return
    x, table, value, _ = linear.solve(tr, act, obj, cons, lower, upper)
    assert x == pytest.approx(ref[0], rel=1e-9, abs=1e-15)
    assert value == pytest.approx(ref[2], rel=1e-9, abs=1e-12)
    for name, (v, b) in ref[1].items():
        assert table[name][1] == b
        assert table[name][0] == pytest.approx(v, rel=1e-9, abs=1e-12)


def test_design_spring_takes_the_one_pass_path_and_reports_the_same(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    kw = dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15), max_voltage_v=True)
    one = design_spring(tr, actuator, **kw)
    general = design_spring([tr, tr], actuator, weights=[1.0, 0.0], **kw)  # two tasks: the general path
    assert one.compliance_rad_per_nm == pytest.approx(general.compliance_rad_per_nm, rel=1e-12)
    assert one.objective_value == pytest.approx(general.objective_value, rel=1e-12)
    assert one.active_constraints == general.active_constraints
    assert one.optimum_unique is general.optimum_unique is True


def test_one_pass_declines_what_it_does_not_cover(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0)
    obj = parse_objective("energy")
    rms = build_constraints(actuator, max_velocity_rad_per_s=100.0, velocity_norm="rms")
    assert linear.solve(tr, actuator, obj, rms, 0.0, None) is None
    assert linear.solve(tr, actuator, parse_objective("rms_velocity"), [], 0.0, None) is None
    geared = actuator.with_gear_efficiency(0.8, direction_dependent=True)
    assert linear.solve(tr, geared, obj, [], 0.0, None) is None


def test_one_pass_flat_objective_returns_the_smallest_compliance(actuator):
    t = np.linspace(0, 1, 64, endpoint=False)
    zero = np.zeros_like(t)
    tr = sd.LoadTrajectory(t, zero, zero, zero, zero, zero, zero)
    d = design_spring(tr, actuator, min_compliance_rad_per_nm=2e-3)
    assert d.compliance_rad_per_nm == 2e-3
    assert d.optimum_unique is False
