"""Unit and property tests of the SEA models (parameters, trajectories, springs, model, energy)."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

import seadesign as sd
from seadesign import energy, model
from seadesign.energy import approximation_gap, energy_convex_curve, energy_exact_curve
from seadesign.springs import elongation_matrix

from conftest import random_periodic


def test_table_i_preset_values():
    a = sd.ActuatorParams.table_i()
    assert a.torque_constant_nm_per_a == 0.14
    assert a.resistance_ohm == pytest.approx(0.279)
    assert a.inertia_kg_m2 == pytest.approx(1.2e-4)
    assert a.max_velocity_rad_per_s == pytest.approx(2455 * 2 * math.pi / 60)
    # k_m² is torque² per watt of Joule heat: at 2 A, τ = k_t·i and P = i²·R
    i = 2.0
    assert a.motor_constant_nm_per_sqrt_w ** 2 == pytest.approx((a.torque_constant_nm_per_a * i) ** 2
                                                                / (i**2 * a.resistance_ohm))
    th = sd.ThermalParams.table_i()
    assert (th.r_wh_k_per_w, th.r_ha_k_per_w, th.c_wa_j_per_k, th.c_ha_j_per_k) == (1.1, 3.5, 36.0, 104.0)
    assert th.copper_coefficient_per_k == 0.00393


def test_viscous_from_no_load():
    b = sd.viscous_from_no_load(0.14, 0.5, 200.0)
    # at the no-load point the motor torque of the no-load current is all spent on viscous friction
    assert b * 200.0 == pytest.approx(0.14 * 0.5) and b > 0
    with pytest.raises(ValueError, match="no_load_speed_rad_per_s"):
        sd.viscous_from_no_load(0.14, 0.5, 0.0)


def test_replace_rejects_unknown_field():
    with pytest.raises(TypeError, match="unknown ActuatorParams field"):
        sd.ActuatorParams.table_i().replace(inertia=1.0)


def test_motor_holds_still_at_amplitude_ratio(actuator, paper_sinusoid):
    # eq. 7 with eq. 11: q̇m = r ω cos(ωt)(0.04 - 5 α) vanishes at α = 0.04/5.
    v = model.motor_velocity_rad_per_s(paper_sinusoid, actuator, 0.04 / 5)
    assert np.max(np.abs(v)) < 1e-9
    # And then the motor torque is only the reflected load torque.
    tau = model.motor_torque_nm(paper_sinusoid, actuator, 0.04 / 5)
    np.testing.assert_allclose(tau, -paper_sinusoid.torque_nm / actuator.gear_ratio, atol=1e-9)


def test_motor_velocity_is_affine_in_compliance(actuator, paper_sinusoid):
    v0 = model.motor_velocity_rad_per_s(paper_sinusoid, actuator, 0.0)
    v1 = model.motor_velocity_rad_per_s(paper_sinusoid, actuator, 0.01)
    v2 = model.motor_velocity_rad_per_s(paper_sinusoid, actuator, 0.02)
    np.testing.assert_allclose(v2 - v1, v1 - v0, atol=1e-9)


def test_power_balance_equals_eq5(actuator, paper_sinusoid):
    # i v = τ²/km² + τ q̇m (Joule heat plus mechanical power), eq. 8 first line
    tau = model.motor_torque_nm(paper_sinusoid, actuator, 0.006)
    dq = model.motor_velocity_rad_per_s(paper_sinusoid, actuator, 0.006)
    p = model.electrical_power_w(paper_sinusoid, actuator, 0.006)
    np.testing.assert_allclose(p, tau**2 / actuator.motor_constant_nm_per_sqrt_w**2 + tau * dq, rtol=1e-12, atol=1e-12)


def test_energy_exact_equals_convex_without_coulomb(actuator):
    rng = np.random.default_rng(1)
    act = actuator.replace(coulomb_nm=0.0)
    for _ in range(5):
        tr = random_periodic(rng)
        for alpha in (0.0, 0.003, 0.02):
            ex, cv = sd.energy_exact(tr, act, alpha), sd.energy_convex(tr, act, alpha)
            assert ex == pytest.approx(cv, rel=1e-9, abs=1e-12)


def test_frictionless_reduces_to_convex_quadratic(actuator, paper_sinusoid):
    alphas = np.linspace(0, 0.02, 7)
    e = [sd.energy_frictionless(paper_sinusoid, actuator, a) for a in alphas]
    coeffs = np.polyfit(alphas, e, 2)
    np.testing.assert_allclose(np.polyval(coeffs, alphas), e, rtol=1e-9)
    assert coeffs[0] > 0


def test_gap_decomposition_is_exact(actuator):
    rng = np.random.default_rng(2)
    tr = random_periodic(rng)
    gap = approximation_gap(tr, actuator, 0.004)
    assert gap["total"] == pytest.approx(sd.energy_exact(tr, actuator, 0.004) - sd.energy_convex(tr, actuator, 0.004))
    # On a periodic spectral trajectory the terms that vanish over a period are numerically zero,
    # and the dropped Coulomb cross term dominates what is left (Sec. II-B.2).
    assert abs(gap["periodic_terms"]) < 1e-9 * (1 + abs(gap["total"]))


def test_gap_vanishes_with_coulomb_friction(actuator):
    rng = np.random.default_rng(3)
    tr = random_periodic(rng)
    gaps = [abs(approximation_gap(tr, actuator.replace(coulomb_nm=mu), 0.004)["total"]) for mu in (0.036, 0.0036, 0.00036)]
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < 0.02 * gaps[0]


def test_gap_small_when_load_torque_small(actuator):
    rng = np.random.default_rng(4)
    tr = random_periodic(rng, tau_scale=20.0)
    small = tr.scaled(torque_scale=0.01)
    rel = lambda t: abs(approximation_gap(t, actuator, 0.004)["coulomb_load_cross"])  # noqa: E731
    assert rel(small) < 0.05 * rel(tr)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), mu=st.floats(0, 0.2), im=st.floats(1e-6, 1e-3), bm=st.floats(0, 0.01),
       r=st.floats(5, 200))
def test_energy_convex_is_convex_in_compliance(seed, mu, im, bm, r):
    rng = np.random.default_rng(seed)
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=mu, inertia_kg_m2=im, viscous_nm_s_per_rad=bm, gear_ratio=r)
    tr = random_periodic(rng, n=128, harmonics=3)
    a = np.sort(rng.uniform(0, 0.05, 3))
    lam = rng.uniform()
    mid = lam * a[0] + (1 - lam) * a[2]
    f = lambda x: sd.energy_convex(tr, act, x)  # noqa: E731
    assert f(mid) <= lam * f(a[0]) + (1 - lam) * f(a[2]) + 1e-9 * (abs(f(a[0])) + abs(f(a[2])) + 1)
    # and the curve helpers agree with the scalar functions
    np.testing.assert_allclose(energy_convex_curve(tr, act, a), [f(x) for x in a], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(energy_exact_curve(tr, act, a), [sd.energy_exact(tr, act, x) for x in a],
                               rtol=1e-10, atol=1e-12)


def test_exact_energy_is_not_convex_near_motor_standstill(actuator):
    # With Coulomb friction the exact energy has a non-convex dip where the motor stops (sign(0) = 0).
    tr = sd.LoadTrajectory.sinusoid(1.0)
    a = np.array([0.0079, 0.008, 0.0081])
    e = energy_exact_curve(tr, actuator, a)
    assert e[1] < 0.5 * (e[0] + e[2]) - 1e-3


def test_sinusoid_derivatives_match_spectral():
    tr = sd.LoadTrajectory.sinusoid(2.0, cycles=2)
    sp = sd.LoadTrajectory.from_samples(tr.time_s, tr.position_rad, tr.torque_nm)
    np.testing.assert_allclose(sp.velocity_rad_per_s, tr.velocity_rad_per_s, atol=1e-10)
    np.testing.assert_allclose(sp.torque_accel_nm_per_s2, tr.torque_accel_nm_per_s2, atol=1e-7)


def test_open_cycle_refused_or_closed():
    t = np.arange(100) / 100
    q = np.sin(2 * np.pi * t) + 0.3 * t
    tau = np.cos(2 * np.pi * t)
    with pytest.raises(ValueError, match="position_rad misses its start"):
        sd.LoadTrajectory.from_samples(t, q, tau)
    with pytest.warns(sd.OpenCycleWarning):
        tr = sd.LoadTrajectory.from_samples(t, q, tau, allow_open=True)
    assert tr.position_rad[0] == pytest.approx(q[0])


def test_non_periodic_smoothing_differentiator():
    t = np.arange(200) / 200
    q = t**2
    tr = sd.LoadTrajectory.from_samples(t, q, np.sin(t), periodic=False)
    np.testing.assert_allclose(tr.velocity_rad_per_s[10:-10], 2 * t[10:-10], atol=1e-8)
    with pytest.warns(UserWarning, match="not marked periodic"):
        sd.energy_convex(tr, sd.ActuatorParams.table_i(), 0.01)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.floats(-50, 50), min_size=2, max_size=9, unique=True),
       st.lists(st.floats(0, 0.05), min_size=9, max_size=9),  # one per segment: up to 9 values and zero
       st.lists(st.floats(-80, 80), min_size=1, max_size=30), st.booleans())
@example(b=[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 0.5, 0.25], a=[0.0] * 9, tau=[0.0], zero=True)  # 10 breakpoints
def test_piecewise_spring_evaluation_agrees_with_its_matrices(b, a, tau, zero):
    """elongation_rad (O(1) per torque, from the breakpoints' elongations) = elongation_matrix @ α, and
    compliance_at = segment_matrix @ α, at any torque (breakpoints, zero and beyond the outer ones included)."""
    b = sorted(set(b) | ({0.0} if zero else set()))
    if len(b) < 2 or np.min(np.diff(b)) < 1e-6:
        return
    sp = sd.PiecewiseLinearSpring(b, a[:len(b) - 1])
    tau = np.array(tau + b + [0.0])
    ref = elongation_matrix(tau, sp.breakpoints_nm) @ sp.compliances_rad_per_nm
    np.testing.assert_allclose(sp.elongation_rad(tau), ref, rtol=1e-12, atol=1e-13 * (1 + np.abs(ref).max()))
    assert sp.elongation_rad(np.array([0.0]))[0] == 0.0
    np.testing.assert_array_equal(sp.compliance_at(tau), sd.springs.segment_matrix(tau, b) @ sp.compliances_rad_per_nm)


def test_piecewise_spring_elongation_and_inverse():
    sp = sd.PiecewiseLinearSpring([-4.0, -1.0, 2.0, 5.0], [0.01, 0.02, 0.005])
    tau = np.array([-6.0, -2.0, -0.5, 0.0, 1.0, 3.0, 6.0])
    d = sp.elongation_rad(tau)
    expected = [-0.02 - 0.01 * 5, -0.02 - 0.01, -0.01, 0, 0.02, 0.04 + 0.005, 0.04 + 0.02]
    np.testing.assert_allclose(d, expected, atol=1e-15)
    np.testing.assert_allclose(sp.torque_nm(d), tau, atol=1e-12)
    np.testing.assert_allclose(elongation_matrix(tau, sp.breakpoints_nm) @ sp.compliances_rad_per_nm, d)
    # a one-value-everywhere piecewise spring is a linear spring
    lin = sd.PiecewiseLinearSpring([-5, 0.3, 5], [0.007, 0.007])
    np.testing.assert_allclose(lin.elongation_rad(tau), 0.007 * tau, atol=1e-15)
    np.testing.assert_allclose(sp.energy_j([3.0]), [np.trapezoid(sp.elongation_rad(np.linspace(0, 3, 3001)),
                                                                 np.linspace(0, 3, 3001))], rtol=1e-6)


def test_nonlinear_model_equals_linear_when_slopes_equal(actuator, paper_sinusoid):
    sp = sd.PiecewiseLinearSpring.uniform(-5, 5, [0.006] * 4)
    for f in (model.motor_velocity_rad_per_s, model.motor_torque_nm, model.supply_voltage_v):
        np.testing.assert_allclose(f(paper_sinusoid, actuator, sp), f(paper_sinusoid, actuator, 0.006), atol=1e-12)
    assert sd.energy_convex(paper_sinusoid, actuator, sp) == pytest.approx(sd.energy_convex(paper_sinusoid, actuator, 0.006))


def test_per_cycle_energy_sums_to_total(actuator):
    tr = sd.LoadTrajectory.sinusoid(2.0, cycles=3)
    i = model.motor_current_a(tr, actuator, 0.006)
    v = model.supply_voltage_v(tr, actuator, 0.006)
    per = energy.electrical_energy_per_cycle(tr.time_s, i, v, 2.0)
    assert per.size == 3
    assert per.sum() == pytest.approx(sd.energy_exact(tr, actuator, 0.006))
    np.testing.assert_allclose(per, per[0], rtol=1e-9)
