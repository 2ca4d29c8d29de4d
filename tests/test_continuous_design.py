"""The continuous-compliance spring's designs (``design_spring(..., knots=...)``) against brute force.

The reference below is written again from the paper's equations (eqs. 7, 1, 5, 8, 9) with the
α'(τ)τ̇² term of the motor acceleration, in plain numpy: its own hat functions (``numpy.interp`` of
unit vectors), its own slopes, its own elongation (the trapezoidal rule on the knots, exact for a
piecewise-linear compliance). It shares no code with :mod:`seadesign.design.continuous` or
:mod:`seadesign.model`. The stand-in (a convex QP) is held to a dense grid refined locally and to
scipy's bounded minimiser from many starts; the true-model step (a local improvement) is held to
meeting every limit with friction kept and to never being worse than its starts.
"""

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import seadesign as sd
from seadesign import data
from seadesign.design import FEASIBILITY_RTOL, InfeasibleDesignError, design_spring
from seadesign.design.continuous import energy_convex_slope
from seadesign.springs_continuous import ContinuousSpring


def basis(traj, knots):
    """Hat functions and their slopes at the samples' torques, written again: ``(Phi (n, K), D (n, K))``."""
    tau = traj.torque_nm
    K = len(knots)
    phi = np.column_stack([np.interp(tau, knots, np.eye(K)[k]) for k in range(K)])
    j = np.clip(np.searchsorted(knots, tau, side="right") - 1, 0, K - 2)
    inside = (tau >= knots[0]) & (tau < knots[-1])
    D = np.zeros((tau.size, K))
    h = np.diff(knots)
    D[inside, j[inside]] = -1.0 / h[j[inside]]
    D[inside, j[inside] + 1] = 1.0 / h[j[inside]]
    return phi, D


def elongation_extremes(traj, knots, C):
    """δ(τ) = ∫_0^τ α at the smallest and largest torque, for designs ``C`` (K, m): exact trapezoids on the knots."""
    out = []
    for x in (float(traj.torque_nm.min()), float(traj.torque_nm.max())):
        pts = np.unique(np.concatenate(([0.0, x], [k for k in knots if min(0, x) < k < max(0, x)])))
        K = len(knots)
        vals = np.column_stack([np.interp(pts, knots, np.eye(K)[k]) for k in range(K)]) @ C
        e = np.trapezoid(vals, pts, axis=0)
        out.append(e if x >= 0 else -e)
    return np.abs(np.array(out)).max(axis=0)


def reference(traj, act, knots, C, pre=None):
    """Eq. 9 (α' kept), eq. 8 and every limit, friction neglected and kept, at designs ``C`` (K, m).

    ``pre``: the :func:`basis` of ``traj`` and ``knots``, computed once by the caller (then the
    elongation, which only the limits need, is left out).
    """
    C = np.atleast_2d(np.asarray(C, dtype=float).T).T if np.ndim(C) == 1 else np.asarray(C, dtype=float)
    phi, D = basis(traj, knots) if pre is None else pre
    a, da = phi @ C, D @ C
    r, im, bm = act.gear_ratio, act.inertia_kg_m2, act.viscous_nm_s_per_rad
    eta, kt, rm = act.gear_efficiency, act.torque_constant_nm_per_a, act.resistance_ohm
    km2 = kt * kt / rm
    qd, qdd = traj.velocity_rad_per_s[:, None], traj.acceleration_rad_per_s2[:, None]
    tau, td, tdd = traj.torque_nm[:, None], traj.torque_rate_nm_per_s[:, None], traj.torque_accel_nm_per_s2[:, None]
    dq = r * (qd - td * a)
    ddq = r * (qdd - tdd * a - td * td * da)
    mu = act.coulomb_nm + act.gear_load_coulomb_fraction * np.abs(tau) / r
    free = im * ddq + bm * dq - tau / (r * eta)
    x = qd - td * a
    eq9 = traj.dt_s * np.sum(free ** 2 / km2 + mu ** 2 / km2 - tau * qd / eta + (mu * r + 2 * bm * mu * r / km2)
                             * np.abs(x) + bm * r * r * x * x, axis=0)
    threshold = 1e-9 * r * (np.max(np.abs(traj.velocity_rad_per_s)) + 1e-300)
    sign = np.where(np.abs(dq) <= threshold, 0.0, np.sign(dq))
    tm = free + mu * sign
    eq8 = traj.dt_s * np.sum(tm * tm / km2 + tm * dq, axis=0)
    el = elongation_extremes(traj, knots, C) if pre is None else np.full(C.shape[1], np.nan)
    neglected = {"max_velocity_rad_per_s": np.abs(dq).max(0), "max_torque_nm": np.abs(free).max(0),
                 "max_current_a": np.abs(free).max(0) / kt, "max_voltage_v": np.abs(rm * free / kt + kt * dq).max(0),
                 "max_elongation_rad": el}
    kept = {"max_velocity_rad_per_s": np.abs(dq).max(0), "max_torque_nm": np.abs(tm).max(0),
            "max_current_a": np.abs(tm).max(0) / kt, "max_voltage_v": np.abs(rm * tm / kt + kt * dq).max(0),
            "max_elongation_rad": el}
    return eq9, eq8, neglected, kept


def spring_like(rng, n=100, harmonics=3):
    """A random periodic load with a stiffening elastic part (a nonlinear spring helps) plus random harmonics."""
    t = np.arange(n) / n
    q, noise = np.zeros(n), np.zeros(n)
    for k in range(1, harmonics + 1):
        q += rng.normal() * 0.3 / k * np.sin(2 * np.pi * k * t + rng.uniform(0, 2 * np.pi))
        noise += rng.normal() * 5.0 / k * np.sin(2 * np.pi * k * t + rng.uniform(0, 2 * np.pi))
    k1, k3 = rng.uniform(40.0, 200.0), rng.uniform(0.0, 400.0)
    tau = k1 * q + k3 * q ** 3 + rng.uniform(0.1, 1.0) * noise
    return sd.LoadTrajectory.from_samples(t, q, tau, periodic=True)


def _actuator(eta, coulomb, ratio):
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=coulomb, gear_ratio=ratio)
    return act.with_gear_efficiency(eta, direction_dependent=True) if eta < 1 else act


def grid_best(traj, act, knots, limits, hi, which="neglected", n=61, refine=4):
    """Best feasible knot values of a dense grid on [0, hi]^K, refined around its best point: ``(c, value)``."""
    K = len(knots)
    lo_b, hi_b = np.zeros(K), np.full(K, hi)
    best = None
    for _ in range(refine + 1):
        axes = [np.linspace(lo_b[k], hi_b[k], n if K == 2 else 17) for k in range(K)]
        C = np.array(list(itertools.product(*axes))).T
        for s in range(0, C.shape[1], 4000):
            part = C[:, s:s + 4000]
            eq9, eq8, neg, kept = reference(traj, act, knots, part)
            val = eq9 if which == "neglected" else eq8
            lim = neg if which == "neglected" else kept
            ok = np.ones(part.shape[1], dtype=bool)
            for key, bound in limits.items():
                ok &= lim[key] <= bound
            if ok.any():
                i = int(np.argmin(np.where(ok, val, np.inf)))
                if best is None or val[i] < best[1]:
                    best = (part[:, i].copy(), float(val[i]))
        if best is None:
            return None
        step = (hi_b - lo_b) / ((n if K == 2 else 17) - 1)
        lo_b, hi_b = np.maximum(best[0] - 2 * step, 0.0), np.minimum(best[0] + 2 * step, hi)
    return best


def _case(seed, eta, coulomb, ratio, which, factor, K):
    rng = np.random.default_rng(seed)
    traj = spring_like(rng)
    act = _actuator(eta, coulomb, ratio)
    td = traj.torque_rate_nm_per_s
    z = np.abs(traj.velocity_rad_per_s[td != 0] / td[td != 0])
    hi = 2.0 * float(np.percentile(z, 90)) + 1e-6
    knots = np.linspace(traj.torque_nm.min(), traj.torque_nm.max(), K)
    # limits at a factor of the values at a random probe design: often binding, sometimes infeasible
    probe = rng.uniform(0.1, 0.9, K) * hi
    _, _, neg, _ = reference(traj, act, knots, probe)
    limits = {k: factor * float(neg[k][0]) + 1e-9 for k in which}
    return traj, act, knots, hi, limits


#: Shrinking a failure of these slow properties takes minutes; the failing example is reported as drawn.
_NO_SHRINK = (Phase.explicit, Phase.reuse, Phase.generate)

_CASE = dict(seed=st.integers(0, 2**31 - 1), eta=st.sampled_from([1.0, 0.9, 0.7]),
             coulomb=st.sampled_from([0.0, 0.036, 0.2]), ratio=st.sampled_from([10.0, 50.0]),
             which=st.lists(st.sampled_from(["max_velocity_rad_per_s", "max_torque_nm", "max_voltage_v",
                                             "max_current_a", "max_elongation_rad"]), max_size=2, unique=True),
             factor=st.floats(0.8, 1.2), K=st.sampled_from([2, 3]))


@pytest.mark.filterwarnings("ignore::seadesign.plausibility.PlausibilityWarning")  # random limits, some huge
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow], phases=_NO_SHRINK)
@given(**_CASE)
def test_standin_is_the_optimum_of_a_dense_grid(seed, eta, coulomb, ratio, which, factor, K):
    traj, act, knots, hi, limits = _case(seed, eta, coulomb, ratio, which, factor, K)
    expected = grid_best(traj, act, knots, limits, hi)
    try:
        d = design_spring(traj, act, knots=knots, max_compliance_rad_per_nm=hi, **limits)
    except InfeasibleDesignError:
        assert expected is None, f"the solver found no design, the grid found {expected}"
        return
    c = d.spring.compliances_rad_per_nm
    eq9, eq8, neg, kept = reference(traj, act, knots, c)
    for key, bound in limits.items():  # the stand-in's limits (friction neglected) hold, by the reference
        assert neg[key][0] <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, key
    assert d.objective_value == pytest.approx(float(eq9[0]), rel=1e-9, abs=1e-12)
    assert d.energy_convex_j == pytest.approx(float(eq9[0]), rel=1e-9, abs=1e-12)
    assert d.energy_exact_j == pytest.approx(float(eq8[0]), rel=1e-9, abs=1e-12)
    for key, (value, _) in d.limits_with_friction.items():  # what the hardware sees, by the reference
        assert value == pytest.approx(float(kept[key.split(" (")[0]][0]), rel=1e-9, abs=1e-12), key
    if expected is not None:  # nothing on the refined grid beats the QP's optimum (its tolerance: 1e-8)
        assert d.objective_value <= expected[1] + 1e-8 * (abs(expected[1]) + 1e-9)


def test_standin_matches_scipy_from_many_starts():
    """Three and five knots on a gait-like load: the QP against scipy's bounded minimiser of the reference."""
    from scipy.optimize import minimize

    rng = np.random.default_rng(11)
    traj = spring_like(rng, n=100)
    act = _actuator(0.9, 0.036, 50.0)
    for K in (3, 5):
        knots = np.linspace(traj.torque_nm.min(), traj.torque_nm.max(), K)
        d = design_spring(traj, act, knots=knots)
        c = d.spring.compliances_rad_per_nm
        scale = float(np.max(c)) + 1e-6
        pre = basis(traj, knots)

        def f(x):
            return float(reference(traj, act, knots, np.maximum(x, 0.0) * scale, pre)[0][0])

        best = min(minimize(f, x0, method="Powell", bounds=[(0, 10)] * K,
                            options={"xtol": 1e-9, "ftol": 1e-13, "maxfev": 3000}).fun
                   for x0 in rng.uniform(0, 2, (3, K)))
        assert d.objective_value <= best + 1e-9 * abs(best)
        assert d.objective_value == pytest.approx(f(c / scale), rel=1e-12)


@pytest.mark.filterwarnings("ignore::seadesign.plausibility.PlausibilityWarning")
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow], phases=_NO_SHRINK)
@given(**_CASE)
def test_true_model_step_meets_every_limit_with_friction_and_improves_its_starts(seed, eta, coulomb, ratio, which,
                                                                                 factor, K):
    traj, act, knots, hi, limits = _case(seed, eta, coulomb, ratio, which, factor, K)
    try:
        d = design_spring(traj, act, knots=knots, model="true", max_compliance_rad_per_nm=hi, **limits)
    except InfeasibleDesignError:
        return
    assert d.model == "true" and d.status_detail == "local improvement from the stand-in"
    c = d.spring.compliances_rad_per_nm
    eq9, eq8, _, kept = reference(traj, act, knots, c)
    for key, bound in limits.items():  # every limit with friction kept, by the independent reference
        assert kept[key][0] <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, key
    assert d.objective_value == pytest.approx(float(eq8[0]), rel=1e-9, abs=1e-12)
    assert d.energy_exact_j == pytest.approx(float(eq8[0]), rel=1e-9, abs=1e-12)
    assert d.energy_convex_j == pytest.approx(float(eq9[0]), rel=1e-9, abs=1e-12)
    # never worse than its starts: the stand-in when it meets the limits with friction, the best linear spring
    s = d.standin
    if s.feasible_with_friction:
        assert d.energy_exact_j <= s.energy_exact_j + 1e-12 * abs(s.energy_exact_j)
    if d.linear_start_rad_per_nm is not None:
        lin = float(reference(traj, act, knots, np.full(len(knots), d.linear_start_rad_per_nm))[1][0])
        assert d.energy_exact_j <= lin + 1e-12 * abs(lin)


def test_true_model_step_against_a_dense_grid_reports_its_gap():
    """Two knots: the local result against the best of a dense grid of eq. 8 with friction-kept limits.

    No certificate is claimed; this states how far the local step is from the grid's best on fixed cases
    (and fails if it is ever worse than 5 % or than the grid by more than its own start's gap).
    """
    gaps = []
    for seed in range(4):
        rng = np.random.default_rng(100 + seed)
        traj = spring_like(rng)
        act = _actuator((1.0, 0.9, 0.7)[seed % 3], 0.2, 50.0)
        knots = np.linspace(traj.torque_nm.min(), traj.torque_nm.max(), 2)
        td = traj.torque_rate_nm_per_s
        hi = 2.0 * float(np.percentile(np.abs(traj.velocity_rad_per_s[td != 0] / td[td != 0]), 90))
        d = design_spring(traj, act, knots=knots, model="true", max_compliance_rad_per_nm=hi)
        grid = grid_best(traj, act, knots, {}, hi, which="kept", n=101, refine=2)
        gaps.append((d.energy_exact_j - grid[1]) / abs(grid[1]))
    print("relative gap of the local true-model step to a 101² grid refined twice:", np.round(gaps, 6).tolist())
    assert max(gaps) < 0.05, gaps


def test_equal_knots_give_eq9_as_printed_and_the_slope_term_matters():
    traj = spring_like(np.random.default_rng(5), n=200)
    act = _actuator(0.9, 0.036, 50.0)
    flat = ContinuousSpring(np.array([-20.0, 0.0, 20.0]), np.full(3, 0.004))
    assert energy_convex_slope(traj, act, flat) == pytest.approx(sd.energy_convex(traj, act, 0.004), rel=1e-12)
    sp = ContinuousSpring(np.array([traj.torque_nm.min(), 0.0, traj.torque_nm.max()]), np.array([0.002, 0.01, 0.003]))
    eq9, eq8, _, _ = reference(traj, act, sp.knots_nm, sp.compliances_rad_per_nm)
    assert energy_convex_slope(traj, act, sp) == pytest.approx(float(eq9[0]), rel=1e-12)
    assert sd.energy_exact(traj, act, sp) == pytest.approx(float(eq8[0]), rel=1e-12)
    # the public eq. 9 keeps the term for a continuous spring; eq. 9 as printed (the term dropped) differs
    assert sd.energy_convex(traj, act, sp) == pytest.approx(float(eq9[0]), rel=1e-12)
    from seadesign.energy import energy_coefficients, eq9_per_sample

    c = energy_coefficients(traj, act)
    printed = float(c.dt_s * np.sum(eq9_per_sample(c, sp.compliance_at(traj.torque_nm))))
    assert abs(printed - float(eq9[0])) > 1e-6 * abs(float(eq9[0]))


@pytest.mark.parametrize("kwargs, match", [
    ({"max_rms_current_a": 3.0}, "max_rms_current_a"),
    ({"max_velocity_rad_per_s": 100.0, "velocity_norm": "rms"}, "velocity_norm"),
    ({"max_power_w": 50.0}, "max_power_w"),
    ({"max_voltage_v": 40.0, "winding_inductance_h": 1e-3}, "winding_inductance_h"),
    ({"compliance_tolerance": 0.05}, "compliance_tolerance"),
    ({"aggregate": "max"}, "aggregate"),
    ({"objective": "rms_velocity"}, "objective"),
    ({"segments": 4}, "segments"),
])
def test_refusals_name_the_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), knots=4, **kwargs)


@pytest.mark.parametrize("knots, error, match", [(1, ValueError, "at least 2"), (True, TypeError, "knots"),
                                                 ([0.0, 0.0, 1.0], ValueError, "strictly increasing")])
def test_bad_knots(knots, error, match):
    with pytest.raises(error, match=match):
        design_spring(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), knots=knots)


def test_sinusoid_rests_the_motor_and_several_tasks():
    """The paper's sinusoid: every knot at A_q/A_τ = 8 mrad/(N·m) rests the motor; two tasks are designed together."""
    act = sd.ActuatorParams.table_i()
    lim = dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15))
    d = design_spring(sd.LoadTrajectory.sinusoid(2.0), act, knots=5, **lim)
    np.testing.assert_allclose(d.spring.compliances_rad_per_nm, 0.008, rtol=1e-5)
    walk = data.gait("walk_Winter", joint="knee", body_mass_kg=70)
    stairs = data.gait("stairAscent_Riener", joint="knee", body_mass_kg=70)
    bound = math.radians(10)
    both = design_spring([walk, stairs], act, weights=[0.7, 0.3], knots=6, max_elongation_rad=bound)
    ref = [reference(t, act, both.spring.knots_nm, both.spring.compliances_rad_per_nm) for t in (walk, stairs)]
    assert both.objective_value == pytest.approx(0.7 * float(ref[0][0][0]) + 0.3 * float(ref[1][0][0]), rel=1e-9)
    peak = max(float(r[2]["max_elongation_rad"][0]) for r in ref)
    assert peak <= bound * (1 + FEASIBILITY_RTOL) and peak >= bound * (1 - 1e-6)  # binding


def test_certified_kkt_path_agrees_with_clarabel(monkeypatch):
    """The fast path (Huber-Newton, then the KKT conditions verified) against Clarabel on the whole QP, random cases.

    Not vacuous: most cases take the fast path; a case whose limits bind goes to Clarabel.
    """
    import seadesign.design.continuous as cont

    taken, rng = [], np.random.default_rng(7)
    for k in range(12):
        traj = spring_like(np.random.default_rng(int(rng.integers(2**31))), n=150)
        act = _actuator((1.0, 0.9, 0.7)[k % 3], (0.0, 0.036, 0.2)[k % 3], (10.0, 50.0)[k % 2])
        knots = np.linspace(traj.torque_nm.min(), traj.torque_nm.max(), 3 + k % 6)
        d = design_spring(traj, act, knots=knots)
        taken.append(d.solver.startswith("KKT"))
        with monkeypatch.context() as mp:
            mp.setattr(cont, "_kkt_optimum", lambda *a, **kw: None)
            ref = design_spring(traj, act, knots=knots)
        assert ref.solver == cont.SOLVER_QP
        assert d.objective_value <= ref.objective_value + 1e-8 * abs(ref.objective_value)
        assert d.objective_value == pytest.approx(ref.objective_value, rel=1e-7)
    assert sum(taken) >= 8, taken


def test_energy_convex_keeps_the_slope_term_for_a_continuous_spring():
    """The public eq. 9 of a continuous spring is the one its designs minimise (the α' term kept), not eq. 9 as printed."""
    from seadesign.energy import eq9_per_sample, energy_coefficients
    from seadesign.springs_continuous import ContinuousSpring

    traj, act = sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i()
    sp = ContinuousSpring(np.array([-12.0, 0.0, 12.0]), np.array([0.004, 0.009, 0.005]))
    kept = sd.energy_convex(traj, act, sp)
    assert kept == pytest.approx(energy_convex_slope(traj, act, sp), rel=1e-12)
    c = energy_coefficients(traj, act)
    printed = float(c.dt_s * np.sum(eq9_per_sample(c, sp.compliance_at(traj.torque_nm))))
    assert abs(kept - printed) > 1e-6 * abs(printed)  # the term is not negligible here: the check can fail
