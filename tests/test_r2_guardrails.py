"""A nonlinear design's refusals: each conflicting limit named with its value, and the spring's guard-rails."""

from __future__ import annotations

import numpy as np
import pytest

import seadesign as sd
from seadesign import data, energy
from seadesign.affine import motor_affine
from seadesign.design import InfeasibleDesignError, design_spring

ACT = sd.ActuatorParams.table_i()
SINE = sd.LoadTrajectory.sinusoid(2.0)
# the same load at a slower pace: two tasks take the general problem (separable.solve), not the one-pass path
SLOW = sd.LoadTrajectory.sinusoid(1.0)


def _conflict(traj, **kw):
    with pytest.raises(InfeasibleDesignError) as exc:
        design_spring(traj, ACT, segments=4, **kw)
    return exc.value


def _rigid_peak_velocity(trajs):
    """Peak motor velocity of the rigid actuator (eq. 7 at α = 0), written out: r·max|q̇_l|."""
    return max(ACT.gear_ratio * float(np.max(np.abs(t.velocity_rad_per_s))) for t in trajs)


@pytest.mark.parametrize("traj, method", [(SINE, "exact"), ([SINE, SLOW], "exact"), (SINE, "cvxpy"),
                                          ([SINE, SLOW], "cvxpy")])
def test_elongation_against_velocity_names_both_with_their_values(traj, method):
    trajs = traj if isinstance(traj, list) else [traj]
    # half the rigid peak velocity needs compliance (eq. 7: the rigid motor is the fastest at this load, A_q/A_τ
    # rests it), and an elongation of 20 µrad forbids any compliance that helps (it allows the default smallest
    # compliance of a nonlinear spring, 1e-6 rad/(N·m) at these few N·m, so the conflict is the two limits')
    v = 0.5 * _rigid_peak_velocity(trajs)
    assert v == pytest.approx(0.5 * float(np.max(np.abs(motor_affine(SINE, ACT).velocity.offset))), rel=1e-12)
    assert 1e-6 * float(np.max(np.abs(SINE.torque_nm))) < 2e-5
    err = _conflict(traj, method=method, max_velocity_rad_per_s=v, max_elongation_rad=2e-5)
    assert set(err.conflicts) == {"max_velocity_rad_per_s (peak)", "max_elongation_rad"}
    msg = str(err)
    assert f"max_velocity_rad_per_s={v:g} (peak)" in msg, msg
    assert "max_elongation_rad=2e-05" in msg, msg


@pytest.mark.parametrize("traj", [SINE, [SINE, SLOW]])
def test_elongation_against_the_lower_compliance_names_both_with_their_values(traj):
    err = _conflict(traj, min_compliance_rad_per_nm=0.01, max_elongation_rad=1e-4)
    assert set(err.conflicts) == {"max_elongation_rad", "min_compliance_rad_per_nm"}
    assert "max_elongation_rad=0.0001" in str(err) and "min_compliance_rad_per_nm=0.01" in str(err), str(err)


def test_an_empty_box_names_both_ends_with_their_values():
    v = 0.5 * _rigid_peak_velocity([SINE])
    err = _conflict(SINE, max_velocity_rad_per_s=v, max_compliance_rad_per_nm=1e-6)
    assert set(err.conflicts) == {"max_velocity_rad_per_s (peak)", "max_compliance_rad_per_nm"}
    msg = str(err)
    assert f"max_velocity_rad_per_s={v:g} (peak)" in msg and "max_compliance_rad_per_nm=1e-06" in msg, msg
    assert "allows at most 1e-06" in msg, msg  # the segment's box, end by end


def test_rms_against_elongation_names_both_with_their_values():
    v = 0.5 * _rigid_peak_velocity([SINE]) / np.sqrt(2)  # half the rigid RMS of a sinusoid (peak/√2)
    err = _conflict([SINE, SLOW], max_velocity_rad_per_s=v, velocity_norm="rms", max_elongation_rad=2e-5)
    assert {"max_velocity_rad_per_s (rms)", "max_elongation_rad"} <= set(err.conflicts)
    assert f"max_velocity_rad_per_s={v:g} (rms)" in str(err) and "max_elongation_rad=2e-05" in str(err), str(err)


# ---------------------------------------------------------------------------- guard-rails of a nonlinear spring
WALK_KNEE = data.gait("walk_Winter", "knee", 70.0)
ACT20 = ACT.replace(gear_ratio=20.0)


def _empty_by_histogram(taus, m):
    """Empty equal-width segments over the torque range and zero, counted by numpy's histogram (not the package)."""
    tau = np.concatenate(taus)
    edges = np.linspace(min(tau.min(), 0.0), max(tau.max(), 0.0), m + 1)
    return int(np.sum(np.histogram(tau, bins=edges)[0] == 0))


@pytest.mark.parametrize("m", [100, 1000, 10_000])
def test_default_segments_without_samples_are_refused_with_a_count_that_has_none(m):
    empty = _empty_by_histogram([WALK_KNEE.torque_nm], m)
    assert empty > 0  # 300 samples cannot fill these
    with pytest.raises(ValueError, match=rf"segments={m}: {empty} of the {m} equal-width torque segments hold no "
                                         r"sample") as exc:
        design_spring(WALK_KNEE, ACT20, segments=m)
    suggest = int(str(exc.value).split("; segments=")[1].split(" ")[0])
    assert 1 < suggest < m
    assert _empty_by_histogram([WALK_KNEE.torque_nm], suggest) == 0  # the suggestion has none empty
    # and it is the largest such count below m (checked up to the sample count: more segments cannot all be filled)
    assert all(_empty_by_histogram([WALK_KNEE.torque_nm], k) > 0 for k in range(suggest + 1, min(m, 301)))
    design_spring(WALK_KNEE, ACT20, segments=suggest)  # accepted


def test_several_tasks_count_their_samples_together():
    """A segment empty for one task but held by another is not empty: the union of the tasks' samples counts."""
    stairs = data.gait("stairAscent_Riener", "knee", 70.0)
    for m in (60, 80, 100):
        both = _empty_by_histogram([WALK_KNEE.torque_nm, stairs.torque_nm], m)
        if both:
            with pytest.raises(ValueError, match=rf"{both} of the {m} equal-width"):
                design_spring([WALK_KNEE, stairs], ACT20, segments=m)
        else:
            design_spring([WALK_KNEE, stairs], ACT20, segments=m)
    assert any(_empty_by_histogram([WALK_KNEE.torque_nm, stairs.torque_nm], m) for m in (60, 80, 100))


_BOOK_TASKS = [("walk_Winter", "knee"), ("walk_Winter", "ankle"), ("run_Novacheck", "knee"),
               ("stairAscent_Riener", "ankle"), ("stairDescent_Riener", "knee"), ("stairDescent_Riener", "ankle"),
               ("sitToStand_Roebroeck", "ankle")]


@pytest.mark.parametrize("name, joint, m", [(n, j, m) for n, j in _BOOK_TASKS for m in (8, 12)]
                         + [("walk_Winter", "knee", 20)])
def test_the_books_default_segment_counts_are_not_refused(name, joint, m):
    """Chapters 4, 6 and 7 and the atlas use 8 and 12 segments on these files, the benchmarks 20 on the walking knee."""
    tr = data.gait(name, joint, 70.0)
    assert _empty_by_histogram([tr.torque_nm], m) == 0
    design_spring(tr, ACT20, segments=m)


def test_given_breakpoints_with_an_empty_segment_are_reported_not_refused():
    lo, hi = WALK_KNEE.torque_nm.min(), WALK_KNEE.torque_nm.max()
    b = np.sort(np.concatenate([np.linspace(lo, hi, 4), [lo + (hi - lo) / 3 + 1e-9]]))  # a 1e-9 N·m segment
    assert np.histogram(WALK_KNEE.torque_nm, bins=b)[0][1] == 0
    d = design_spring(WALK_KNEE, ACT20, segments=4, breakpoints_nm=b)
    assert d.empty_segments == (1,)
    assert "1 holding no sample (1)" in d.summary()
    assert d.spec().data["spring"]["empty_segments"] == [1]


def test_the_default_smallest_compliance_of_a_nonlinear_spring():
    from seadesign.design.problem import NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM, compliance_bounds

    assert NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM > 0  # every segment invertible
    assert compliance_bounds(None, None, 12) == (NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM, None)
    assert compliance_bounds(None, None, 1) == (0.0, None)  # a linear spring may be rigid (the baseline)
    assert compliance_bounds(0.0, None, 12) == (0.0, None)  # an explicit 0 is kept
    with pytest.raises(ValueError, match="min_compliance_rad_per_nm"):
        compliance_bounds(-1.0, None, 12)


def test_rigid_segments_are_reported_and_a_floored_spring_inverts():
    from seadesign.design.problem import NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM as FLOOR

    # a tight elongation limit drives some of the 12 segments of the walking knee to their lower bound
    kw = dict(segments=12, max_velocity_rad_per_s=True, max_elongation_rad=0.02)
    rigid0 = design_spring(WALK_KNEE, ACT20, min_compliance_rad_per_nm=0.0, **kw)  # rigid segments allowed
    at_zero = np.flatnonzero(rigid0.spring.compliances_rad_per_nm == 0)
    assert at_zero.size  # the input does what the test needs
    with pytest.raises(ValueError, match="zero"):
        rigid0.spring.torque_nm(0.01)  # not invertible
    floored = design_spring(WALK_KNEE, ACT20, min_compliance_rad_per_nm=FLOOR, **kw)
    c = floored.spring.compliances_rad_per_nm
    assert c.min() >= FLOOR * (1 - 1e-9)
    assert set(floored.rigid_segments) == set(np.flatnonzero(c <= FLOOR * (1 + 1e-9)).tolist())
    assert set(at_zero.tolist()) <= set(floored.rigid_segments)
    assert f"{len(floored.rigid_segments)} rigid (" in floored.summary()
    assert floored.spec().data["spring"]["rigid_segments"] == len(floored.rigid_segments)
    # invertible: the deflection of a torque maps back to that torque (eq. 10 and its inverse)
    tau = np.linspace(WALK_KNEE.torque_nm.min(), WALK_KNEE.torque_nm.max(), 7)
    np.testing.assert_allclose(floored.spring.torque_nm(floored.spring.elongation_rad(tau)), tau, rtol=1e-9,
                               atol=1e-9)
    # and the floor costs next to nothing: the energy within 1e-4 of the rigid-segment design's
    assert floored.energy_convex_j == pytest.approx(rigid0.energy_convex_j, rel=1e-4)


def test_summary_opens_with_the_spec_headline():
    d = design_spring(WALK_KNEE, ACT20, max_velocity_rad_per_s=True, max_elongation_rad=0.26)
    first = d.summary().split("\n")[0]
    assert first == d.spec().headline
    # the headline's numbers, independently: eq. 8 of the rigid actuator and the saving
    rigid = energy.energy_exact(WALK_KNEE, ACT20, 0.0)
    assert f"against {rigid:.4g} J rigid" in first
    assert f"saving {100 * (rigid - d.energy_exact_j) / rigid:.3g} %" in first


# ---------------------------------------------------------------------------- the neighbour stiffness-ratio bound
def _with_ratio(traj, act, rho, segments, objective="energy", **limits):
    """design_spring's path with a StiffnessRatioLimit added to the request (the keyword is the lead's to wire)."""
    from seadesign.design import build_constraints
    from seadesign.design.constraints import StiffnessRatioLimit
    from seadesign.design.objectives import parse_objective
    from seadesign.design.problem import as_tasks, compliance_bounds, normalised, resolve_breakpoints
    from seadesign.design.solvers import Request, dispatch

    tasks = normalised(as_tasks(traj))
    cons = build_constraints(act, **limits) + [StiffnessRatioLimit(rho)]
    lower, upper = compliance_bounds(None, None, segments)
    return dispatch(Request(tasks, act, parse_objective(objective), cons, segments,
                            resolve_breakpoints(tasks, segments), [1.0], "sum", lower, upper, "auto", None, "convex"))


def _neighbour_ratio(c):
    return float(np.max(np.maximum(c[1:] / c[:-1], c[:-1] / c[1:])))


LIMITS = dict(max_velocity_rad_per_s=True, max_elongation_rad=0.26)
ANKLE = data.gait("walk_Winter", "ankle", 70.0)
ACT50 = ACT.replace(gear_ratio=50.0)


def test_a_ratio_of_one_is_the_linear_spring():
    """ρ = 1 forces equal compliances: the optimum is the linear spring's, found by the exact linear solver."""
    d = _with_ratio(ANKLE, ACT50, 1.0, 12, **LIMITS)
    assert d.method == "cvxpy"  # the decomposition solvers decline a coupling of neighbours
    lin = design_spring(ANKLE, ACT50, **LIMITS)
    np.testing.assert_allclose(d.spring.compliances_rad_per_nm, lin.compliance_rad_per_nm, rtol=1e-6)
    assert d.energy_convex_j == pytest.approx(lin.energy_convex_j, rel=1e-8)


def test_the_ratio_bound_binds_and_is_met():
    free = design_spring(ANKLE, ACT50, segments=12, min_compliance_rad_per_nm=1e-6, **LIMITS)
    c0 = free.spring.compliances_rad_per_nm
    assert _neighbour_ratio(c0) > 1.5  # stiffness jumps the bound removes
    d = _with_ratio(ANKLE, ACT50, 1.5, 12, **LIMITS)
    c = d.spring.compliances_rad_per_nm
    assert _neighbour_ratio(c) <= 1.5 * (1 + 1e-9)
    assert d.constraints["max_stiffness_ratio"][0] == pytest.approx(_neighbour_ratio(c), rel=1e-12)
    lin = design_spring(ANKLE, ACT50, **LIMITS)
    assert free.energy_convex_j <= d.energy_convex_j <= lin.energy_convex_j * (1 + 1e-9)  # between the two


def test_the_ratio_bound_against_an_independent_minimiser():
    """Frictionless eq. 9 (a smooth convex quadratic) with only the ratio bound: scipy's SLSQP on the model's own
    eq. 9 (seadesign.energy.energy_convex of the spring), from the linear optimum, finds the same optimum."""
    from scipy.optimize import minimize

    from seadesign.springs import PiecewiseLinearSpring

    act = ACT50.replace(coulomb_nm=0.0)
    m, rho = 6, 1.3
    d = _with_ratio(ANKLE, act, rho, m)
    b = d.spring.breakpoints_nm
    scale = 1e3  # in mrad/(N·m)

    def f(x):
        return energy.energy_convex(ANKLE, act, PiecewiseLinearSpring(b, x / scale))

    cons = [{"type": "ineq", "fun": lambda x, k=k: rho * x[k] - x[k + 1]} for k in range(m - 1)]
    cons += [{"type": "ineq", "fun": lambda x, k=k: rho * x[k + 1] - x[k]} for k in range(m - 1)]
    x0 = np.full(m, scale * design_spring(ANKLE, act).compliance_rad_per_nm)
    ref = minimize(f, x0, constraints=cons, bounds=[(1e-3, None)] * m, method="SLSQP",
                   options={"ftol": 1e-14, "maxiter": 500})
    assert ref.success, ref.message
    assert d.energy_convex_j <= ref.fun * (1 + 1e-7)  # never worse than the reference
    assert d.energy_convex_j == pytest.approx(ref.fun, rel=1e-6)
    np.testing.assert_allclose(scale * d.spring.compliances_rad_per_nm, ref.x, rtol=1e-3)


def test_the_ratio_bound_is_refused_by_the_exact_methods():
    from seadesign.design.constraints import StiffnessRatioLimit

    with pytest.raises(ValueError, match="separable nonlinear: an energy objective"):
        from seadesign.design import build_constraints
        from seadesign.design.objectives import parse_objective
        from seadesign.design.problem import as_tasks, resolve_breakpoints
        from seadesign.design.solvers import Request, dispatch

        tasks = as_tasks(ANKLE)
        dispatch(Request(tasks, ACT50, parse_objective("energy"), build_constraints(ACT50) + [StiffnessRatioLimit(2.0)],
                         12, resolve_breakpoints(tasks, 12), [1.0], "sum", 1e-6, None, "exact", None, "convex"))
    assert StiffnessRatioLimit(2.0).value(None, np.array([1e-3])) == 1.0  # a linear spring has no neighbours
    assert StiffnessRatioLimit(2.0).value(None, np.array([1e-3, 0.0])) == np.inf
    assert StiffnessRatioLimit(1.5).tightened(0.5).bound == pytest.approx(1.25)
    for bad in (0.5, float("nan"), "2", None):
        with pytest.raises((TypeError, ValueError), match="max_stiffness_ratio"):
            StiffnessRatioLimit(bad)


def test_max_stiffness_ratio_keyword_of_design_spring():
    """design_spring(max_stiffness_ratio=ρ): ρ = 1 is the linear optimum, ρ = 1.3 holds every neighbour ratio and
    costs between the linear and the free nonlinear optimum; a linear spring meets any ρ; ρ < 1 is refused by name."""
    import math

    import numpy as np

    import seadesign as sd
    from seadesign import data
    from seadesign.design import design_spring

    tr, act = data.gait("walk_Winter", "ankle", 70.0), sd.ActuatorParams.table_i()
    lim = dict(max_elongation_rad=math.radians(15), max_velocity_rad_per_s=True)
    lin = design_spring(tr, act, **lim)
    free = design_spring(tr, act, segments=6, **lim)
    one = design_spring(tr, act, segments=6, max_stiffness_ratio=1.0, **lim)
    mid = design_spring(tr, act, segments=6, max_stiffness_ratio=1.3, **lim)
    c = free.spring.compliances_rad_per_nm
    assert np.max(np.maximum(c[1:] / c[:-1], c[:-1] / c[1:])) > 1.3  # the free spring breaks the bound: it binds
    c = mid.spring.compliances_rad_per_nm
    assert np.max(np.maximum(c[1:] / c[:-1], c[:-1] / c[1:])) <= 1.3 * (1 + 1e-6)
    assert one.objective_value == pytest.approx(lin.objective_value, rel=1e-7)
    assert free.objective_value - 1e-9 <= mid.objective_value <= lin.objective_value + 1e-9
    assert design_spring(tr, act, max_stiffness_ratio=2.0).objective_value == design_spring(tr, act).objective_value
    with pytest.raises(ValueError, match="max_stiffness_ratio"):
        design_spring(tr, act, segments=6, max_stiffness_ratio=0.5)
    with pytest.raises(ValueError, match="max_stiffness_ratio"):
        design_spring(tr, act, max_stiffness_ratio=float("nan"))
