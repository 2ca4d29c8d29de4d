r"""Eq. 10's nonlinear spring against the true model (``design_spring(segments=m, model="true")``) and brute force.

The reference is written again from the paper's equations (eqs. 7, 1, 5, 8, with each sample at
the compliance of the torque segment that holds it; the solver's objective is eq. 8 less the net
inertial work :math:`\Delta t\sum J_m\ddot q_m\dot q_m`, which eq. 10's neglected breakpoint impulses
would return) in plain numpy — no code shared with
:mod:`seadesign.design.true_segments` or :mod:`seadesign.model` — and minimised over a dense grid of
the segments' compliances, refined locally. What must hold whatever the solver's status:

* the returned spring meets every limit with friction kept, by the reference;
* its reported energy is the reference's eq. 8 at it;
* the certificate's lower bound is a lower bound: nothing on the grid that meets the limits costs less;
* a design reported as the certified optimum costs no more than the grid's best (and any design no more than
  it within 1e-5).
"""

import math

import numpy as np
import pytest
from test_true_model import spring_like

import seadesign as sd
import seadesign.data
from seadesign.design import FEASIBILITY_RTOL, InfeasibleDesignError, SolverError, design_spring


def reference(traj, act, breakpoints, alpha):
    """Eq. 8 and the friction-kept peaks for segment compliances ``alpha`` of shape (m, G): G springs at once."""
    alpha = np.asarray(alpha, dtype=float)
    b = np.asarray(breakpoints, dtype=float)
    tau1 = traj.torque_nm
    seg = np.clip(np.searchsorted(b, tau1, side="right") - 1, 0, b.size - 2)  # outer segments extend
    a = alpha[seg]  # (n, G): each sample at its segment's compliance
    r = act.gear_ratio
    qd, qdd = traj.velocity_rad_per_s[:, None], traj.acceleration_rad_per_s2[:, None]
    tau, td, tdd = tau1[:, None], traj.torque_rate_nm_per_s[:, None], traj.torque_accel_nm_per_s2[:, None]
    dq = r * (qd - td * a)  # eq. 7 with the sample's own compliance
    ddq = r * (qdd - tdd * a)
    threshold = 1e-9 * r * (np.max(np.abs(traj.velocity_rad_per_s)) + 1e-300)
    sign = np.where(np.abs(dq) <= threshold, 0.0, np.sign(dq))
    mu = act.coulomb_nm + act.gear_load_coulomb_fraction * np.abs(tau) / r
    tau_m = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + mu * sign - tau / (r * act.gear_efficiency)
    kt, rm = act.torque_constant_nm_per_a, act.resistance_ohm
    current = tau_m / kt
    volt = rm * current + kt * dq
    # the elongation at the extreme torques: the lengths of [0, τ] in each segment times its compliance
    def elong(t_end):
        lo, hi = np.minimum(0.0, t_end), np.maximum(0.0, t_end)
        lengths = np.clip(np.minimum(b[1:], hi) - np.maximum(b[:-1], lo), 0.0, None)
        lengths[0] += max(0.0, min(b[0], hi) - lo)  # below the first breakpoint: the first segment extends
        lengths[-1] += max(0.0, hi - max(b[-1], lo))
        return np.abs(lengths @ alpha)
    energy = traj.dt_s * (current * volt).sum(axis=0)
    residue = traj.dt_s * (act.inertia_kg_m2 * ddq * dq).sum(axis=0)  # the net inertial work (zero if periodic)
    return {
        "energy": energy - residue,  # what the solver minimises: eq. 8, kinetic energy closed over the cycle
        "eq8": energy,  # eq. 8 per sample, as the kernels compute it
        "residue": residue,
        "max_velocity_rad_per_s": np.abs(dq).max(axis=0),
        "max_torque_nm": np.abs(tau_m).max(axis=0),
        "max_current_a": np.abs(current).max(axis=0),
        "max_rms_current_a": np.sqrt(np.mean(current * current, axis=0)),
        "max_voltage_v": np.abs(volt).max(axis=0),
        "max_elongation_rad": np.maximum(elong(float(tau1.max())), elong(float(tau1.min()))),
    }


def brute_force(traj, act, breakpoints, limits, lo, hi, points):
    """The best feasible grid point of [lo, hi]^m (``points`` per axis), refined three times around the best."""
    m = len(breakpoints) - 1

    def best_of(axes):
        mesh = np.array(np.meshgrid(*axes, indexing="ij")).reshape(m, -1)
        ref = reference(traj, act, breakpoints, mesh)
        ok = np.ones(mesh.shape[1], dtype=bool)
        for key, bound in limits.items():
            ok &= ref[key] <= bound
        e = np.where(ok, ref["energy"], np.inf)
        j = int(np.argmin(e))
        return (mesh[:, j], float(e[j])) if np.isfinite(e[j]) else None

    axes = [np.linspace(lo, hi, points)] * m
    best = best_of(axes)
    if best is None:
        return None
    step = (hi - lo) / (points - 1)
    for _ in range(3):
        axes = [np.linspace(max(lo, c - step), min(hi, c + step), points) for c in best[0]]
        found = best_of(axes)
        if found is not None and found[1] < best[1]:
            best = found
        step = 2 * step / (points - 1)
    return best


def _case(seed, m, which, factor):
    rng = np.random.default_rng(seed)
    traj = spring_like(rng, n=60, harmonics=3)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=float(rng.choice([0.0, 0.036, 0.2])),
                                              gear_ratio=float(rng.choice([10.0, 50.0])))
    if rng.uniform() < 0.5:
        act = act.with_gear_efficiency(0.8, direction_dependent=True)
    td = traj.torque_rate_nm_per_s
    z = np.abs(traj.velocity_rad_per_s[td != 0] / td[td != 0])
    hi = 2.0 * float(np.percentile(z, 80)) + 1e-6
    b = np.linspace(min(traj.torque_nm.min(), 0.0), max(traj.torque_nm.max(), 0.0), m + 1)
    # the couplings (elongation, RMS current) at a factor of their value at the grid's free optimum: below 1 they
    # bind; a peak limit between its value there and at a random probe spring that peaks lower (feasible, binding)
    free = brute_force(traj, act, b, {}, 1e-6, hi, 121 if m == 2 else 41)[0]
    at = reference(traj, act, b, np.column_stack((free, rng.uniform(0.0, hi, size=m))))
    limits = {}
    for k in which:
        v_free, v_probe = (float(v) for v in at[k])
        if k in ("max_elongation_rad", "max_rms_current_a"):
            limits[k] = factor * v_free + 1e-9
        else:
            limits[k] = (0.5 * (v_free + v_probe) if v_probe < v_free else 0.97 * v_free) + 1e-9
    return traj, act, b, hi, limits


CASES = [(seed, m, which, factor) for seed, m, which, factor in [
    (1, 2, (), 1.0), (2, 2, ("max_elongation_rad",), 0.8), (3, 2, ("max_velocity_rad_per_s",), 1.0),
    (4, 2, ("max_rms_current_a",), 0.99), (5, 2, ("max_elongation_rad", "max_rms_current_a"), 0.95),
    (6, 2, ("max_voltage_v", "max_elongation_rad"), 0.9), (7, 2, ("max_torque_nm",), 1.0),
    (8, 3, ("max_elongation_rad",), 0.7), (9, 3, ("max_current_a", "max_elongation_rad"), 0.9),
    (10, 3, ("max_rms_current_a", "max_elongation_rad"), 0.97), (11, 2, ("max_elongation_rad",), 0.5),
    (12, 3, (), 1.0), (13, 3, ("max_elongation_rad",), 0.5), (14, 3, ("max_elongation_rad",), 0.8),
    (15, 2, ("max_elongation_rad",), 0.6), (16, 3, ("max_velocity_rad_per_s", "max_elongation_rad"), 0.8)]]


@pytest.mark.parametrize("seed, m, which, factor", CASES)
def test_segments_true_design_against_brute_force(seed, m, which, factor):
    traj, act, b, hi, limits = _case(seed, m, which, factor)
    lo = 1e-6  # the nonlinear spring's default smallest compliance
    points = 121 if m == 2 else 41
    expected = brute_force(traj, act, b, limits, lo, hi, points)
    try:
        d = design_spring(traj, act, model="true", segments=len(b) - 1, breakpoints_nm=b, max_compliance_rad_per_nm=hi,
                          **limits)
    except InfeasibleDesignError:
        assert expected is None, f"the solver proved infeasibility, the grid found {expected}"
        return
    except SolverError as exc:  # no feasible point found, infeasibility not proven: only if the grid has none
        assert expected is None, f"{exc}; the grid found {expected}"
        return
    alpha = d.spring.compliances_rad_per_nm
    ref = reference(traj, act, b, alpha[:, None])
    for key, bound in limits.items():
        assert ref[key][0] <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, key
    # the reported energies at the returned spring: eq. 8 per sample, and less the net inertial work (rounding)
    assert d.energy_exact_j == pytest.approx(float(ref["eq8"][0]), rel=1e-9, abs=1e-12)
    assert d.objective_value == pytest.approx(float(ref["energy"][0]), rel=1e-9, abs=1e-12)
    assert d.certificate.kinetic_residue_j == pytest.approx(float(ref["residue"][0]), rel=1e-9, abs=1e-12)
    cert = d.certificate
    assert cert.gap_j >= -1e-9 * abs(cert.energy_j)
    assert d.status == ("optimal" if cert.certified_optimal else "bounded")
    if expected is None:  # a feasible set narrower than the grid's step: nothing to compare
        return
    slack = 1e-9 * (abs(expected[1]) + 1e-9)
    assert cert.lower_bound_j <= expected[1] + slack, "the dual bound is above a feasible grid point"
    if cert.certified_optimal:
        assert d.objective_value <= expected[1] + slack
    else:  # a bounded design is still no worse than the grid's best (1e-5: the pair moves are sampled, 65 × 3)
        assert d.objective_value <= expected[1] * (1 + 1e-5) + slack


def test_cases_exercise_binding_couplings_and_certificates():
    """The table above is not vacuous: certified optima with a binding coupling, and designs with a duality gap."""
    certified = bounded = 0
    gaps = []
    for seed, m, which, factor in CASES:
        traj, act, b, hi, limits = _case(seed, m, which, factor)
        try:
            d = design_spring(traj, act, model="true", segments=len(b) - 1, breakpoints_nm=b, max_compliance_rad_per_nm=hi,
                          **limits)
        except (InfeasibleDesignError, SolverError):
            continue
        binding = any(np.array(list(d.certificate.multipliers.values())) > 0)
        certified += d.certificate.certified_optimal and binding
        bounded += not d.certificate.certified_optimal
        gaps.append((d.certificate.gap_rel, (seed, m, which)))
    print(f"\n{len(gaps)} designs, {certified} certified with a binding coupling, {bounded} bounded; largest gap "
          f"{100 * max(gaps)[0]:.4g} % at {max(gaps)[1]}")  # the closing note's "largest certified gap"
    assert certified >= 2 and bounded >= 2


def test_the_true_design_beats_the_standin_by_eq8():
    """Stair-descent ankle, Table I, 8 segments, 5° and the velocity limit: the certified optimum, below the stand-in.

    Both compared by the solver's objective, eq. 8 less the net inertial work, from the reference here.
    """
    traj = sd.data.gait("stairDescent_Riener", "ankle", 70.0)
    act = sd.ActuatorParams.table_i()
    kw = dict(segments=8, max_velocity_rad_per_s=True, max_elongation_rad=math.radians(5))
    standin = design_spring(traj, act, **kw)
    true = design_spring(traj, act, model="true", **kw)
    b = standin.spring.breakpoints_nm
    assert np.allclose(true.spring.breakpoints_nm, b)
    e_standin = float(reference(traj, act, b, standin.spring.compliances_rad_per_nm[:, None])["energy"][0])
    e_true = float(reference(traj, act, b, true.spring.compliances_rad_per_nm[:, None])["energy"][0])
    assert true.certificate.certified_optimal
    assert e_true < e_standin
    assert true.objective_value == pytest.approx(e_true, rel=1e-9)
    assert true.certificate.lower_bound_j <= e_true * (1 + 1e-9)
    assert "max_elongation_rad" in true.active_constraints


def test_the_per_sample_eq8_would_reward_the_neglected_impulses():
    """Walking ankle, EC-4pole 30 at r = 300, 0.7 each way, 12 segments, 0.5 rad: the per-sample eq. 8 of the
    design stays near the linear optimum's instead of the -78 J an optimiser of the per-sample sum reaches."""
    from seadesign import motors

    cat = motors.load_catalogue()
    name = [k for k in cat if "ec4pole30" in k][0]
    act = motors.actuator_from_motor(cat[name], 300.0, coulomb_friction_nm=0.0).with_gear_efficiency(
        0.7, direction_dependent=True)
    traj = sd.data.gait("walk_Winter", "ankle", 80.0)
    d = design_spring(traj, act, segments=12, model="true", max_elongation_rad=0.5)
    lin = design_spring(traj, act, model="true", max_elongation_rad=0.5)
    ref = reference(traj, act, d.spring.breakpoints_nm, d.spring.compliances_rad_per_nm[:, None])
    assert d.objective_value <= lin.energy_exact_j * (1 + 1e-9)  # every linear spring is one of these
    assert ref["eq8"][0] > 0.5 * lin.energy_exact_j  # no perpetual motion: the walking ankle does net work
    assert d.energy_exact_j == pytest.approx(float(ref["eq8"][0]), rel=1e-9)


def test_segments_true_refuses_what_it_does_not_cover():
    traj = sd.LoadTrajectory.sinusoid(2.0)
    with pytest.raises(ValueError, match="does not cover max_power_w"):
        design_spring(traj, sd.ActuatorParams.table_i(), model="true", segments=4, max_power_w=10.0)
    with pytest.raises(ValueError, match="objective='energy'"):
        design_spring(traj, sd.ActuatorParams.table_i(), model="true", segments=4, objective="rms_velocity")


def test_inertial_work_is_zero_for_a_linear_spring_and_the_reference_for_eq10():
    from seadesign.model import inertial_work_j

    traj = sd.data.gait("walk_Winter", "ankle", 70.0)  # read periodically: q̈ is the derivative of q̇
    act = sd.ActuatorParams.table_i()
    e = sd.energy_exact(traj, act, 0.004)
    assert abs(inertial_work_j(traj, act, 0.004)) <= 1e-9 * abs(e)
    b = np.linspace(traj.torque_nm.min(), traj.torque_nm.max(), 5)
    alpha = np.array([0.002, 0.006, 0.001, 0.004])
    want = float(reference(traj, act, b, alpha[:, None])["residue"][0])
    assert abs(want) > 1e-3 * abs(e)  # the jumps' work is not negligible here, so the comparison means something
    assert inertial_work_j(traj, act, sd.PiecewiseLinearSpring(b, alpha)) == pytest.approx(want, rel=1e-9)
