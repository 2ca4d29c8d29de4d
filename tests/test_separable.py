"""The exact decomposition solver for nonlinear springs (design.separable) against CVXPY.

Every comparison goes through ``design_spring(..., segments=m)``: ``method="exact"`` against
``method="cvxpy"`` and, where those two differ by more than the tolerance, against an independent
CVXPY program written here from the per-sample arrays (elongation at every sample) and solved
with Clarabel at its tightest tolerances. The CVXPY path's direct QP is held to the plain CVXPY
program (1e-6 relative in the objective). Since an interior-point objective pins a compliance only
to about the square root of its accuracy, every exact design is also certified from the KKT
conditions themselves (:func:`_kkt`: multipliers by a small LP, the violation recomputed exactly),
which bounds each compliance's distance to the optimum where eq. 9 is strongly convex.
"""

import math
import warnings

import cvxpy as cp
import numpy as np
import pytest
from hypothesis import assume, example, HealthCheck, given, settings, strategies as st

import seadesign as sd
from seadesign.design import InfeasibleDesignError, constraint_values, design_spring, separable
from seadesign.energy import energy_coefficients, eq9_per_sample
from seadesign.model import motor_affine
from seadesign.springs import elongation_matrix, segment_matrix

from conftest import random_periodic

ACT = sd.ActuatorParams.table_i()
#: Clarabel at its tightest reliable tolerances (the defaults are 1e-8).
TIGHT = dict(tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12, tol_ktratio=1e-10)
#: Largest disagreements with CVXPY seen, and how often the compliance check ran (reported at the end).
WORST = {"objective": 0.0, "compliance": 0.0, "examples": 0, "compliance_checked": 0, "compliance_1e-7": 0,
         "qp": 0.0, "qp_examples": 0, "kkt": 0.0, "kkt_1e-7": 0, "segments": 0}
PEAK = "max_velocity_rad_per_s (peak)"


# ---------------------------------------------------------------------------- problem builders
def _breakpoints(rng, taus, m, zero):
    """Random increasing breakpoints over the torque range and zero; ``zero``: zero is one of them."""
    lo = min(min(t.min() for t in taus), 0.0)
    hi = max(max(t.max() for t in taus), 0.0)
    if zero:
        k = int(rng.integers(1, m))
        inner = np.concatenate([rng.uniform(lo, 0, k - 1), [0.0], rng.uniform(0, hi, m - k - 1)])
    else:
        inner = rng.uniform(lo, hi, m - 1)
        inner = inner[np.abs(inner) > 1e-6 * (hi - lo)]
    b = np.unique(np.concatenate([[lo], inner, [hi]]))
    return b if b.size == m + 1 else np.linspace(lo, hi, m + 1)


def _tasks(rng, n_tasks, n):
    trajs = []
    while len(trajs) < n_tasks:
        try:
            trajs.append(random_periodic(rng, n=n, harmonics=int(rng.integers(2, 6)), q_scale=0.1))
        except ValueError:  # a draw that does not close within the periodicity tolerance
            continue
    return trajs


def _rigid_peak(trajs, part):
    """Largest |quantity| of a rigid actuator (α = 0) over the tasks."""
    return max(float(np.max(np.abs(getattr(motor_affine(t, ACT), part).offset))) for t in trajs)


def _reference(trajs, weights, b, *, tol=0.0, frictionless=False, lower=0.0, upper=None, v_peak=None, v_rms=None,
               e_max=None, torque=None, voltage=None):
    """The design program written directly from the per-sample arrays; returns (status, value, compliances)."""
    weights = [w / sum(weights) for w in weights]  # design_spring's energies are a weighted mean per cycle
    m = b.size - 1
    x = cp.Variable(m)
    scales = [1.0] if tol == 0 else [1 - tol, 1 + tol]
    obj, cons = 0, [x >= lower] + ([x <= upper] if upper is not None else [])
    for tr, wt in zip(trajs, weights):
        c = energy_coefficients(tr, ACT)
        parts = motor_affine(tr, ACT)
        S = segment_matrix(tr.torque_nm, b)
        for s in scales:
            a = s * (S @ x)
            xm = c.load_velocity - cp.multiply(c.torque_rate, a)
            e = (cp.sum_squares(cp.multiply(c.gamma1, a) + c.gamma2) / c.km2 + c.viscous_weight * cp.sum_squares(xm)
                 + c.gamma1.size * (0.0 if frictionless else c.coulomb_heat_w) - np.sum(c.load_power_w))
            if not frictionless:
                e = e + c.abs_weight * cp.norm1(xm)
            obj = obj + wt / len(scales) * c.dt_s * e
            for bound, part in ((v_peak, parts.velocity), (torque, parts.torque), (voltage, parts.voltage)):
                if bound is not None:
                    cons.append(cp.abs(part.offset + cp.multiply(part.slope, a)) <= bound)
            if v_rms is not None:
                v = parts.velocity
                cons.append(cp.norm(v.offset + cp.multiply(v.slope, a), 2) / math.sqrt(v.offset.size) <= v_rms)
            if e_max is not None:
                cons.append(cp.abs(s * elongation_matrix(tr.torque_nm, b) @ x) <= e_max)
    prob = cp.Problem(cp.Minimize(obj), cons)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            prob.solve(solver="CLARABEL", **TIGHT)
        except cp.error.SolverError:
            prob.solve(solver="CLARABEL")
        if prob.status not in (cp.OPTIMAL, cp.INFEASIBLE):  # degenerate boundary cases: the default tolerances
            prob.solve(solver="CLARABEL")
    return prob.status, prob.value, None if x.value is None else np.asarray(x.value)


def _design_kwargs(lim):
    """``design_spring`` keywords from the limits of ``_reference``."""
    names = dict(v_peak="max_velocity_rad_per_s", e_max="max_elongation_rad", torque="max_torque_nm",
                 voltage="max_voltage_v", lower="min_compliance_rad_per_nm", upper="max_compliance_rad_per_nm",
                 tol="compliance_tolerance")
    kw = {names[k]: v for k, v in lim.items() if k in names and v is not None}
    kw.setdefault("min_compliance_rad_per_nm", 0.0)  # the reference's floor (design_spring's nonlinear default is 1e-6)
    if lim.get("v_rms") is not None:
        kw.update(max_velocity_rad_per_s=lim["v_rms"], velocity_norm="rms")
    if lim.get("frictionless"):
        kw["objective"] = "energy_frictionless"
    return kw


def _curvature(trajs, weights, b, tol):
    """Per-segment quadratic coefficient a2 of the weighted eq. 9 (> 0 everywhere: the optimum is unique)."""
    m = b.size - 1
    a2 = np.zeros(m)
    for tr, wt in zip(trajs, weights):
        c = energy_coefficients(tr, ACT)
        seg = segment_matrix(tr.torque_nm, b).argmax(1)
        q2 = c.gamma1**2 / c.km2 + c.viscous_weight * c.torque_rate**2
        a2 += wt * c.dt_s * np.bincount(seg, q2, m) * np.mean(np.square([1 - tol, 1 + tol]))
    return a2


def _energy(trajs, weights, b, lim, alpha):
    """The weighted eq. 9 [J] at compliances ``alpha``, from the model's per-sample kernel."""
    tol = lim.get("tol", 0.0)
    scales = [1.0] if tol == 0 else [1 - tol, 1 + tol]
    total = 0.0
    for tr, wt in zip(trajs, weights):
        c = energy_coefficients(tr, ACT)
        a = segment_matrix(tr.torque_nm, b) @ alpha
        for s in scales:
            total += wt / len(scales) * c.dt_s * float(np.sum(eq9_per_sample(c, s * a, coulomb=not lim.get("frictionless"))))
    return total


def _check(trajs, weights, b, **lim):
    """``method="exact"`` against CVXPY: objective, compliances where unique, every constraint met."""
    m = b.size - 1
    kw = _design_kwargs(lim)
    ex = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, weights=weights, method="exact", **kw)
    assert ex.method == "exact" and ex.solver == "separable"
    assert all(v <= bound * (1 + 1e-12) for v, bound in ex.constraints.values()), ex.constraints
    ours = ex.objective_value
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an inaccurate CVXPY solve is checked against the tight program below
        cv = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, weights=weights, method="cvxpy",
                           solver="CLARABEL", **kw)  # the plain CVXPY program
        if "velocity_norm" not in kw:  # the direct QP states it too (no RMS bound)
            qp = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, weights=weights, method="cvxpy", **kw)
            assert qp.solver == "CLARABEL (direct QP)"
            gap = abs(qp.objective_value - cv.objective_value) / max(abs(cv.objective_value), 1e-300)
            WORST["qp"] = max(WORST["qp"], gap)
            WORST["qp_examples"] += 1
            assert abs(qp.objective_value - cv.objective_value) <= 1e-6 * abs(cv.objective_value) + 1e-12
    ref, ref_alpha = cv.objective_value, cv.spring.compliances_rad_per_nm
    tolerance = lambda r: 1e-9 * abs(r) + (1e-12 if abs(r) < 1e-3 else 0.0)  # noqa: E731
    if abs(ours - ref) > tolerance(ref):  # the default-tolerance CVXPY solve may be off: the tight program
        status, ref, ref_alpha = _reference(trajs, weights, b, **lim)
        if status == cp.OPTIMAL_INACCURATE:  # CVXPY's own accuracy is unknown: ours must not be worse
            assert ours <= ref + 1e-6 * abs(ref) + 1e-12
            return ex
        assert status == cp.OPTIMAL, status
    WORST["objective"] = max(WORST["objective"], abs(ours - ref) / max(abs(ref), 1e-300))
    WORST["examples"] += 1
    assert ours <= ref + tolerance(ref)  # never worse than CVXPY
    assert abs(ours - ref) <= tolerance(ref), (ours, ref)
    alpha = ex.spring.compliances_rad_per_nm
    t, dist = _kkt(trajs, weights, b, lim, alpha)  # optimality certified from the KKT conditions themselves
    WORST["kkt"] = max(WORST["kkt"], t)
    assert t <= 1e-9, t
    sure = dist <= 1e-7 * np.abs(alpha)
    WORST["kkt_1e-7"] += int(np.count_nonzero(sure))
    WORST["segments"] += alpha.size
    assert np.all(alpha >= (lim.get("lower") or 0.0))
    if lim.get("upper") is not None:
        assert np.all(alpha <= lim["upper"])
    a2 = _curvature(trajs, weights, b, lim.get("tol", 0.0))
    if np.all(a2 > 0):  # strictly convex: the optimum is unique, and strong convexity bounds the distance to it
        # f(y) - f(α*) >= Σ_s a2_s (y_s - α*_s)² for a feasible y: CVXPY's point is as close as its objective allows
        # CVXPY's point can sit a round-off below its lower bound (-4e-15 seen): project it onto the box first,
        # which only brings it nearer the feasible set and leaves the bound below valid
        ref_alpha = np.clip(ref_alpha, lim.get("lower") or 0.0, lim.get("upper") if lim.get("upper") is not None else np.inf)
        d = alpha - ref_alpha
        # (CVXPY's point meets its constraints only to ~1e-9 relative; a point outside the feasible set by that much
        # can lie below the constrained optimum by its multiplier times the violation: allowed for by 1e-9·|f|)
        slack = max(_energy(trajs, weights, b, lim, ref_alpha) - ours, 0.0) + 1e-9 * abs(ours) + 1e-15
        WORST["compliance_checked"] += 1
        assert float(a2 @ (d * d)) <= slack, (alpha, ref_alpha)
        # where that pins a compliance to 1e-7 relative, it must agree to 1e-7 (rare: an interior-point
        # objective accurate to 1e-12 pins a compliance only to about sqrt(1e-12 E / a2))
        sure = np.sqrt(slack / a2) <= 1e-7 * np.abs(alpha)
        WORST["compliance_1e-7"] += int(np.count_nonzero(sure))
        if np.any(sure):
            WORST["compliance"] = max(WORST["compliance"], float(np.max(np.abs(d[sure]) / np.abs(alpha[sure]))))
    return ex


def _kkt(trajs, weights, b, lim, alpha):
    """KKT certificate of ``alpha``: the smallest relative violation of the optimality conditions over multipliers.

    With per-segment subdifferentials of eq. 9 at ``alpha`` (kinks within 1e-12 relative count as
    "at"), the box and the couplings (elongation sides and RMS bounds, a multiplier each where tight),
    a linear program finds multipliers >= 0 that minimise the largest violation ``t`` (relative to each
    segment's gradient scale), recomputed exactly at the multipliers found. ``t`` at rounding level
    certifies a global optimum; with strong convexity (a2 > 0) it bounds each compliance's distance to
    the optimum (see the end). Returns ``(t, distance bound per segment)``.
    """
    from scipy.optimize import linprog

    from seadesign.design import build_constraints
    from seadesign.design.objectives import parse_objective
    from seadesign.design.problem import DesignProblem, as_tasks

    kw = _design_kwargs(lim)
    objective = kw.pop("objective", "energy")
    lower, upper = kw.pop("min_compliance_rad_per_nm", 0.0), kw.pop("max_compliance_rad_per_nm", None)
    tol = kw.pop("compliance_tolerance", 0.0)
    cons = build_constraints(ACT, **kw)
    m = b.size - 1
    problem = DesignProblem(as_tasks(trajs, weights), ACT, m, b, [1.0] if tol == 0 else [1 - tol, 1 + tol], "sum")
    obj = parse_objective(objective)
    a2, a1, z, w, seg, _ = separable._energy_terms(problem, obj)
    lo, hi, _, _ = separable._box(problem, cons, lower, upper)
    couplings = []  # (gradient per segment at alpha, tight)
    for c in cons:
        if isinstance(c, sd.design.constraints.ElongationLimit):
            el = separable._elongation(problem, c)
            for g in (el.g_plus, el.g_minus):
                couplings.append((g, g @ alpha >= el.bound * (1 - 1e-9), max(el.bound - g @ alpha, 0.0)))
        elif separable._rms(c):
            for q in separable._rms_bounds(problem, c):
                couplings.append((2 * q.p2 * alpha + q.p1, q.value(alpha) >= q.c * (1 - 1e-9),
                                  max(q.c - q.value(alpha), 0.0)))
    d_lo, d_hi, scale = np.zeros(m), np.zeros(m), np.zeros(m)
    for s in range(m):
        k = seg == s
        zk, wk, x = z[k], w[k], alpha[s]
        near = np.abs(zk - x) <= 1e-12 * np.maximum(np.abs(x), np.abs(zk))
        smooth = 2 * a2[s] * x + a1[s]
        base = smooth + wk[(zk < x) & ~near].sum() - wk[(zk > x) & ~near].sum()
        d_lo[s], d_hi[s] = base - wk[near].sum(), base + wk[near].sum()
        scale[s] = abs(2 * a2[s] * x) + abs(a1[s]) + wk.sum() + 1e-300
    nv = len(couplings)
    G = np.array([g for g, _, _ in couplings]).reshape(nv, m)
    rows, rhs = [], []
    for s in range(m):
        at_lo, at_hi = alpha[s] <= lo[s] * (1 + 1e-12) + 1e-300, alpha[s] >= hi[s] * (1 - 1e-12)
        if at_lo and at_hi:
            continue  # a fixed compliance
        if not at_lo:  # d_lo + c <= t·scale
            rows.append(np.concatenate([G[:, s], [-scale[s]]])), rhs.append(-d_lo[s])
        if not at_hi:  # -(d_hi + c) <= t·scale
            rows.append(np.concatenate([-G[:, s], [-scale[s]]])), rhs.append(d_hi[s])
    if not rows:
        return 0.0, np.zeros(m)
    bounds = [(0, None) if tight else (0, 0) for _, tight, _ in couplings] + [(0, None)]
    res = linprog(np.r_[np.zeros(nv), 1.0], A_ub=np.array(rows), b_ub=np.array(rhs), bounds=bounds, method="highs")
    assert res.status == 0, res.message
    # the violation recomputed at the multipliers found (the LP solver's own tolerance is ~1e-7), per row
    A = np.array(rows)
    lam = np.maximum(res.x[:nv], 0.0)
    t = float(max(np.max((A[:, :nv] @ lam - np.array(rhs)) / -A[:, nv]), 0.0))
    # distance to the optimum α*: with f(y) >= f(α) + g·(y - α) + Σ a2_s (y_s - α_s)² and α* feasible,
    # Σ a2 d² <= Σ ε_s|d_s| + Σ λ_i δ_i (ε = t·scale, δ the slack of a coupling counted tight), so
    # X = sqrt(Σ a2 d²) <= (B + sqrt(B² + 4E))/2 with B = sqrt(Σ ε²/a2), E = Σ λ δ, and |d_s| <= X/sqrt(a2_s)
    eps = t * scale
    if np.any((a2 <= 0) & (eps > 0)):
        return t, np.full(m, np.inf)
    pos = a2 > 0
    B = math.sqrt(float(np.sum(eps[pos] ** 2 / a2[pos])))
    E = float(sum(lam_i * d for lam_i, (_, _, d) in zip(lam, couplings)))
    X = 0.5 * (B + math.sqrt(B * B + 4 * E))
    dist = np.full(m, np.inf)
    dist[pos] = X / np.sqrt(a2[pos])
    return t, dist


# ---------------------------------------------------------------------------- against CVXPY
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(2, 12), n_tasks=st.integers(1, 3), zero=st.booleans(),
       frictionless=st.booleans(), tol=st.sampled_from([0.0, 0.0, 0.1]),
       e_frac=st.one_of(st.none(), st.floats(0.2, 1.2)), v_frac=st.one_of(st.none(), st.floats(1.0, 2.0)),
       t_frac=st.one_of(st.none(), st.floats(1.0, 2.0)), upper=st.one_of(st.none(), st.floats(0.01, 0.05)))
# found by this test in a fresh clone: Clarabel's default gaps left the direct QP 8.5e-6 above the optimum of an
# energy that nearly cancels (0.018 J); the QP's tolerances were tightened
@example(seed=3044258, m=3, n_tasks=2, zero=False, frictionless=False, tol=0.0, e_frac=1.0, v_frac=None, t_frac=None,
         upper=None)
def test_against_cvxpy(seed, m, n_tasks, zero, frictionless, tol, e_frac, v_frac, t_frac, upper):
    rng = np.random.default_rng(seed)
    trajs = _tasks(rng, n_tasks, int(rng.integers(60, 300)))
    weights = list(rng.uniform(0.1, 1.0, n_tasks))
    b = _breakpoints(rng, [t.torque_nm for t in trajs], m, zero)
    lim = dict(tol=tol, frictionless=frictionless, upper=upper)
    if v_frac is not None:  # α = 0 meets every per-sample bound that is above its rigid value
        lim["v_peak"] = v_frac * _rigid_peak(trajs, "velocity")
    if t_frac is not None:
        lim["torque"] = t_frac * _rigid_peak(trajs, "torque")
    if e_frac is not None:  # a fraction of the unconstrained optimum's peak elongation
        free = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, weights=weights,
                             **_design_kwargs({**lim, "e_max": None}))
        lim["e_max"] = max(e_frac * free.peak_elongation_rad, 1e-4)
    _check(trajs, weights, b, **lim)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(2, 8), e_frac=st.floats(0.1, 0.9), zero=st.booleans(),
       lower=st.sampled_from([0.0, 1e-4]))
# found by this test: the shared segment's optimum sat at a jump of the subgradient whose computed position
# carried rounding, and the one-sided values evaluated at it were both the right one (1.4e-6 worse than CVXPY)
@example(seed=1147638, m=3, e_frac=0.6875, zero=False, lower=0.0)
# found by this test: a side's multiplier from the polyline 4 ulps short of the vertex where the last segment
# reaches its lower bound 0 left that segment at 2.4e-19 (interior), which the KKT certificate rejected
@example(seed=4867, m=7, e_frac=0.138671875, zero=False, lower=0.0)
def test_both_elongation_sides_active(seed, m, e_frac, zero, lower):
    """Tight elongation bounds on both sides, which share the straddling segment unless zero is a breakpoint."""
    rng = np.random.default_rng(seed)
    trajs = _tasks(rng, 1, 200)
    b = _breakpoints(rng, [trajs[0].torque_nm], m, zero)
    free = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, min_compliance_rad_per_nm=lower)
    el = free.spring.elongation_rad(np.array([trajs[0].torque_nm.min(), trajs[0].torque_nm.max()]))
    e = max(e_frac * float(np.min(np.abs(el))), 2 * lower * float(np.ptp(b)), 1e-5)  # below both sides' free value
    # only draws where the bound cuts into the free optimum test what the name says (the floors above can lift
    # e over a side's free value when the lower compliance bound is set): the others are discarded, not passed
    assume(e < float(np.min(np.abs(el))))
    ex = _check(trajs, [1.0], b, e_max=e, lower=lower)
    both = ex.spring.elongation_rad(np.array([trajs[0].torque_nm.min(), trajs[0].torque_nm.max()]))
    assert np.max(np.abs(both)) == pytest.approx(e, rel=1e-9)  # the bound is tight


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(2, 6), rms_frac=st.floats(0.1, 0.9),
       e=st.one_of(st.none(), st.floats(0.02, 0.1)), n_tasks=st.integers(1, 2))
def test_rms_velocity_bound(seed, m, rms_frac, e, n_tasks):
    """RMS velocity bounds (one coupling per task) between the lowest reachable and the free optimum's."""
    rng = np.random.default_rng(seed)
    trajs = _tasks(rng, n_tasks, 150)
    b = _breakpoints(rng, [t.torque_nm for t in trajs], m, False)
    free = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, max_elongation_rad=e).rms_velocity_rad_per_s
    lowest = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, max_elongation_rad=e, objective="rms_velocity",
                           aggregate="max").objective_value
    _check(trajs, [1.0] * n_tasks, b, v_rms=lowest + rms_frac * (free - lowest), e_max=e)


def test_voltage_and_tolerance_with_both_sides():
    rng = np.random.default_rng(3)
    trajs = _tasks(rng, 2, 240)
    b = _breakpoints(rng, [t.torque_nm for t in trajs], 7, False)
    ex = _check(trajs, [0.7, 0.3], b, voltage=1.2 * _rigid_peak(trajs, "voltage"), e_max=0.01, tol=0.05)
    assert "max_elongation_rad" in ex.active_constraints


# ---------------------------------------------------------------------------- degenerate cases
def test_empty_segments_take_the_lower_bound():
    rng = np.random.default_rng(5)
    (tr,) = _tasks(rng, 1, 200)
    t = tr.torque_nm
    b = np.array([t.min(), 0.5 * t.min(), 0.0, 0.5 * t.max(), t.max() + 1, t.max() + 2, t.max() + 3])
    segs = segment_matrix(t, b).argmax(1)
    assert 4 not in segs and 5 not in segs  # segments without samples
    ex = _check([tr], [1.0], b, lower=1e-4, e_max=0.05)
    assert ex.spring.compliances_rad_per_nm[4] == 1e-4 and ex.spring.compliances_rad_per_nm[5] == 1e-4


def test_segment_with_zero_torque_rate_everywhere():
    """A torque plateau: its segment's samples have zero torque rate, so the energy is flat in its compliance."""
    n = 400
    t = np.arange(n) / n
    w = 2 * np.pi
    hold = np.abs(20 * np.sin(w * t) - 10) < 4  # a constant-torque hold at 10 N·m
    tau = np.where(hold, 10.0, 20 * np.sin(w * t))
    dtau = np.where(hold, 0.0, 20 * w * np.cos(w * t))
    ddtau = np.where(hold, 0.0, -20 * w * w * np.sin(w * t))
    q, dq, ddq = 0.1 * np.sin(w * t + 0.3), 0.1 * w * np.cos(w * t + 0.3), -0.1 * w * w * np.sin(w * t + 0.3)
    tr = sd.LoadTrajectory(t, q, dq, ddq, tau, dtau, ddtau, periodic=True)
    b = np.array([-20.0, 0.0, 9.0, 11.0, 20.0])
    seg = segment_matrix(tr.torque_nm, b).argmax(1)
    assert np.all(tr.torque_rate_nm_per_s[seg == 2] == 0)
    for lim in ({}, {"e_max": 0.02}, {"v_peak": 1.5 * _rigid_peak([tr], "velocity")}):
        ex = _check([tr], [1.0], b, lower=2e-4, **lim)
        assert ex.spring.compliances_rad_per_nm[2] == 2e-4  # flat: the smallest feasible compliance


@pytest.mark.filterwarnings("ignore::seadesign.plausibility.PlausibilityWarning")  # limits of 1e4-1e6 rad/s: none
def test_all_constraints_inactive_is_the_unconstrained_optimum():
    rng = np.random.default_rng(7)
    trajs = _tasks(rng, 2, 150)
    b = _breakpoints(rng, [t.torque_nm for t in trajs], 6, False)
    free = _check(trajs, [1.0, 2.0], b)
    loose = _check(trajs, [1.0, 2.0], b, e_max=1e3, v_peak=1e6, torque=1e6, voltage=1e6, upper=10.0)
    np.testing.assert_array_equal(loose.spring.compliances_rad_per_nm, free.spring.compliances_rad_per_nm)
    assert loose.active_constraints == ()
    rms = design_spring(trajs, ACT, segments=6, breakpoints_nm=b, weights=[1.0, 2.0], max_velocity_rad_per_s=1e6,
                        velocity_norm="rms", min_compliance_rad_per_nm=0.0)
    np.testing.assert_array_equal(rms.spring.compliances_rad_per_nm, free.spring.compliances_rad_per_nm)


def test_infeasible_pairs_are_named():
    rng = np.random.default_rng(11)  # a draw where a spring lowers both the peak and the RMS velocity (asserted)
    (tr,) = _tasks(rng, 1, 150)
    b = _breakpoints(rng, [tr.torque_nm], 4, False)

    def conflicts(**kw):
        kw.setdefault("min_compliance_rad_per_nm", 0.0)  # the floor these conflicts are written for
        with pytest.raises(InfeasibleDesignError) as exc:
            design_spring(tr, ACT, segments=4, breakpoints_nm=b, method="exact", **kw)
        with pytest.raises(InfeasibleDesignError):  # CVXPY agrees that it is infeasible
            design_spring(tr, ACT, segments=4, breakpoints_nm=b, method="cvxpy", solver="CLARABEL", **kw)
        with pytest.raises(InfeasibleDesignError) as by_qp:  # the direct QP hands it to the CVXPY program to name
            design_spring(tr, ACT, segments=4, breakpoints_nm=b, method="cvxpy", **kw)
        assert by_qp.value.conflicts
        return set(exc.value.conflicts)

    assert conflicts(min_compliance_rad_per_nm=0.01, max_elongation_rad=1e-4) == {
        "max_elongation_rad", "min_compliance_rad_per_nm"}
    assert conflicts(max_velocity_rad_per_s=1e-3) == {PEAK}  # rigid too fast, and so is any spring
    v = _rigid_peak([tr], "velocity")
    # a peak velocity bound that needs compliance, against an upper compliance bound that forbids it
    free = design_spring(tr, ACT, segments=4, breakpoints_nm=b)
    need = 0.5 * (free.peak_velocity_rad_per_s + v)
    assert free.peak_velocity_rad_per_s < 0.95 * v  # so a bound between them needs compliance
    assert conflicts(max_velocity_rad_per_s=need, max_compliance_rad_per_nm=1e-6) == {
        PEAK, "max_compliance_rad_per_nm"}
    assert "max_velocity_rad_per_s (rms)" in conflicts(max_velocity_rad_per_s=1e-3, velocity_norm="rms")
    lowest_rms = design_spring(tr, ACT, segments=4, breakpoints_nm=b, objective="rms_velocity").objective_value
    rigid_rms = math.sqrt(np.mean(motor_affine(tr, ACT).velocity.offset ** 2))
    assert lowest_rms < 0.9 * rigid_rms  # an RMS bound that needs compliance, elongation that forbids it
    assert {"max_velocity_rad_per_s (rms)", "max_elongation_rad"} <= conflicts(
        max_velocity_rad_per_s=0.5 * (lowest_rms + rigid_rms), velocity_norm="rms", max_elongation_rad=1e-7)


def test_jump_of_the_coupling_is_filled_exactly():
    """Two linear (a2 = 0) segments of equal slope: the coupling value jumps at λ = 1; fill it to the bound."""
    el = separable.Elongation(np.array([1.0, 1.0]), np.zeros(2), 3.0)
    alpha = separable.solve_arrays([0.0, 0.0], [-1.0, -1.0], [], [], [], np.zeros(2), np.full(2, 10.0), el)
    assert alpha.sum() == pytest.approx(3.0, rel=1e-15)
    np.testing.assert_allclose(alpha, [1.5, 1.5], rtol=1e-15)
    # one kinked segment shared by both sides, the other sides flat: exact root of the outer subgradient
    el = separable.Elongation(np.array([2.0, 1.0, 0.0]), np.array([0.0, 1.0, 3.0]), 1.0)
    alpha = separable.solve_arrays([1.0, 1.0, 1.0], [-4.0, -4.0, -4.0], [0.5], [1.0], [1], np.zeros(3),
                                   np.full(3, np.inf), el)
    assert el.g_plus @ alpha <= 1 + 1e-15 and el.g_minus @ alpha <= 1 + 1e-15
    with pytest.raises(ValueError, match="unbounded"):
        separable.solve_arrays([0.0], [-1.0], [], [], [], [0.0], [np.inf])


@pytest.mark.filterwarnings("ignore::seadesign.plausibility.PlausibilityWarning")  # limits of 1e4-1e6 rad/s: none
def test_applies():
    rng = np.random.default_rng(2)
    (tr,) = _tasks(rng, 1, 100)
    assert design_spring(tr, ACT, segments=3).method == "exact"
    for kw in ({"aggregate": "max"}, {"objective": "rms_velocity"}, {"max_power_w": 1e5},
               {"max_velocity_rad_per_s": 1e4, "velocity_norm": 3}):
        assert design_spring(tr, ACT, segments=3, **kw).method == "cvxpy"
        with pytest.raises(ValueError, match="does not cover"):
            design_spring(tr, ACT, segments=3, method="exact", **kw)


def test_report_worst_disagreement(capsys):
    """Runs last in this module: the largest disagreements with CVXPY found above, and the check's coverage."""
    with capsys.disabled():
        print(f"\n[separable] largest |objective - CVXPY|/|CVXPY| = {WORST['objective']:.3g} over {WORST['examples']} "
              f"designs; strong-convexity distance certificate on {WORST['compliance_checked']}; "
              f"segments pinned to 1e-7 by it: {WORST['compliance_1e-7']}, largest disagreement there "
              f"{WORST['compliance']:.3g}; direct QP against the CVXPY program: largest relative objective gap "
              f"{WORST['qp']:.3g} over {WORST['qp_examples']} designs; KKT certificate: largest relative violation "
              f"{WORST['kkt']:.3g}, compliances certified to 1e-7 relative: {WORST['kkt_1e-7']} of {WORST['segments']}")
    if WORST["examples"] >= 20:  # the certificate runs on most designs
        assert WORST["compliance_checked"] >= WORST["examples"] // 2


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(2, 6), frac=st.floats(0.3, 0.95), kind=st.sampled_from(
    ["max_current_a", "max_rms_current_a", "both"]), e=st.one_of(st.none(), st.floats(0.02, 0.1)))
def test_current_limits_take_the_exact_path(seed, m, frac, kind, e):
    """The drive limits of the actuator co-selection (peak and RMS current, friction neglected) split too."""
    rng = np.random.default_rng(seed)
    trajs = _tasks(rng, 1, 150)
    b = _breakpoints(rng, [t.torque_nm for t in trajs], m, False)
    free = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, max_elongation_rad=e)
    vals = constraint_values(free.spring, trajs, ACT, max_current_a=1e9, max_rms_current_a=1e9)
    lim = {}
    if kind in ("max_current_a", "both"):
        lim["max_current_a"] = frac * vals["max_current_a"][0]
    if kind in ("max_rms_current_a", "both"):
        lim["max_rms_current_a"] = (0.5 + 0.5 * frac) * vals["max_rms_current_a"][0]
    try:
        ex = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, max_elongation_rad=e, **lim)
    except InfeasibleDesignError:
        with pytest.raises(InfeasibleDesignError):
            design_spring(trajs, ACT, segments=m, breakpoints_nm=b, max_elongation_rad=e, method="cvxpy",
                          solver="CLARABEL", **lim)
        return
    assert ex.solver == "separable"
    assert all(v <= bound * (1 + 1e-12) for v, bound in ex.constraints.values()), ex.constraints
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cv = design_spring(trajs, ACT, segments=m, breakpoints_nm=b, max_elongation_rad=e, method="cvxpy",
                           solver="CLARABEL", **lim)
    assert ex.objective_value <= cv.objective_value + 1e-7 * abs(cv.objective_value)
    assert ex.objective_value == pytest.approx(cv.objective_value, rel=1e-6)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(2, 10), zero=st.booleans(),
       e=st.sampled_from([None, 0.005, 0.01, 0.02, 0.05]), v=st.sampled_from([None, 150.0, 257.0]),
       u=st.sampled_from([None, 24.0, 36.0]), i=st.sampled_from([None, 20.0]), n_tasks=st.integers(1, 2))
def test_gear_ratio_batch_matches_design_spring(seed, m, zero, e, v, u, i, n_tasks):
    """The nonlinear gear-ratio sweep, column by column, equals design_spring at that ratio (exact path)."""
    from seadesign.design.batch import design_gear_ratios

    rng = np.random.default_rng(seed)
    trajs = _tasks(rng, n_tasks, 150)
    weights = list(rng.uniform(0.2, 1.0, n_tasks))
    b = _breakpoints(rng, [t.torque_nm for t in trajs], m, zero)
    ratios = np.array([5.0, 10.0, 17.0, 25.0, 36.0, 50.0, 80.0, 120.0])
    lim = {k: x for k, x in dict(max_elongation_rad=e, max_velocity_rad_per_s=v, max_voltage_v=u,
                                 max_current_a=i).items() if x}
    batch = design_gear_ratios(trajs, ACT, ratios, weights=weights, segments=m, breakpoints_nm=b, **lim)
    for k, r in enumerate(ratios):
        act = ACT.replace(gear_ratio=float(r))
        try:
            one = design_spring(trajs, act, segments=m, breakpoints_nm=b, weights=weights, **lim)
        except InfeasibleDesignError as exc:
            assert not batch.feasible[k]
            assert set(batch.conflicts[k]) == set(exc.conflicts)
            continue
        assert batch.feasible[k], batch.conflicts[k]
        assert batch.energy_convex_j[k] == pytest.approx(one.energy_convex_j, rel=1e-9, abs=1e-12)
        assert batch.energy_exact_j[k] == pytest.approx(one.energy_exact_j, rel=1e-9, abs=1e-12)
        assert batch.peak_velocity_rad_per_s[k] == pytest.approx(one.peak_velocity_rad_per_s, rel=1e-9)
        np.testing.assert_allclose(batch.compliances_rad_per_nm[k], one.spring.compliances_rad_per_nm, rtol=1e-7,
                                   atol=1e-12)
        assert set(batch.active[k]) == set(one.active_constraints)
