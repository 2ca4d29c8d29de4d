"""The spring with continuous compliance (hat functions on torque knots), against independent computations.

The references below are quadrature (scipy.integrate.quad), finite differences and the time
derivative of the motor velocity on a fine smooth trajectory; none uses the spring's own matrices.
"""

import numpy as np
import pytest
from conftest import random_periodic
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import seadesign as sd
from seadesign.model import motor_acceleration_rad_per_s2, motor_torque_nm, motor_velocity_rad_per_s
from seadesign.springs import as_spring
from seadesign.springs_continuous import ContinuousSpring, hat_matrix, hat_slope_matrix, knot_elongation_matrix

knots_st = st.lists(st.floats(-50, 50, allow_nan=False), min_size=2, max_size=6, unique=True).map(sorted).filter(
    lambda k: np.min(np.diff(k)) > 0.5)


def _spring(knots, rng):
    return ContinuousSpring(np.array(knots), rng.uniform(0.001, 0.02, len(knots)))


@settings(max_examples=25, deadline=None)
@given(knots=knots_st, seed=st.integers(0, 10_000))
def test_compliance_elongation_and_slope_against_quadrature_and_differences(knots, seed):
    rng = np.random.default_rng(seed)
    sp = _spring(knots, rng)
    tau = rng.uniform(knots[0] - 20, knots[-1] + 20, 15)
    # compliance: the linear interpolant of the knot values, constant beyond the ends (written again here)
    c, t = sp.compliances_rad_per_nm, sp.knots_nm
    ref = np.array([c[0] if x <= t[0] else c[-1] if x >= t[-1] else
                    c[np.searchsorted(t, x) - 1] + (c[np.searchsorted(t, x)] - c[np.searchsorted(t, x) - 1])
                    * (x - t[np.searchsorted(t, x) - 1]) / (t[np.searchsorted(t, x)] - t[np.searchsorted(t, x) - 1])
                    for x in tau])
    np.testing.assert_allclose(sp.compliance_at(tau), ref, rtol=1e-12)
    np.testing.assert_allclose(hat_matrix(tau, t) @ c, ref, rtol=1e-12)
    np.testing.assert_allclose(hat_matrix(tau, t).sum(axis=1), 1.0, rtol=1e-14)
    # elongation: the integral of the compliance from zero, by adaptive quadrature through the knots
    for x in tau:
        q = quad(lambda s: float(np.interp(s, t, c)), 0.0, x, points=[k for k in t if min(0, x) < k < max(0, x)],
                 epsabs=1e-14, epsrel=1e-12)[0]
        assert float(sp.elongation_rad(x)[0]) == pytest.approx(q, rel=1e-9, abs=1e-13)
    np.testing.assert_allclose(knot_elongation_matrix(tau, t) @ c, sp.elongation_rad(tau), rtol=1e-12, atol=1e-15)
    # slope: central differences of the compliance away from the knots
    away = tau[np.min(np.abs(tau[:, None] - t[None, :]), axis=1) > 1e-3]
    h = 1e-5
    fd = (sp.compliance_at(away + h) - sp.compliance_at(away - h)) / (2 * h)
    np.testing.assert_allclose(sp.compliance_slope_at(away), fd, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(hat_slope_matrix(away, t) @ c, fd, rtol=1e-6, atol=1e-12)
    # stiffness, inverse map, stored energy
    np.testing.assert_allclose(sp.stiffness_at(tau), 1.0 / sp.compliance_at(tau), rtol=1e-14)
    np.testing.assert_allclose(sp.torque_nm(sp.elongation_rad(tau)), tau, rtol=1e-9, atol=1e-9)
    for x in tau[:3]:  # the trapezoidal rule on a fine grid of the elongation
        grid = np.linspace(0.0, x, 200_001)
        e = np.trapezoid(sp.elongation_rad(grid), grid)
        assert float(sp.energy_j(x)[0]) == pytest.approx(abs(e), rel=1e-8, abs=1e-14)


def test_equal_knots_are_the_linear_spring(actuator):
    rng = np.random.default_rng(3)
    traj = random_periodic(rng, n=200)
    lin = sd.LinearSpring(0.006)
    cs = ContinuousSpring(np.array([-30.0, -2.0, 10.0, 25.0]), np.full(4, 0.006))
    for f in (motor_velocity_rad_per_s, motor_acceleration_rad_per_s2):
        np.testing.assert_allclose(f(traj, actuator, cs), f(traj, actuator, lin), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(motor_torque_nm(traj, actuator, cs), motor_torque_nm(traj, actuator, lin), rtol=1e-12)
    assert sd.energy_exact(traj, actuator, cs) == pytest.approx(sd.energy_exact(traj, actuator, lin), rel=1e-12)
    np.testing.assert_allclose(cs.elongation_rad(traj.torque_nm), lin.elongation_rad(traj.torque_nm), rtol=1e-12,
                               atol=1e-15)


def test_motor_acceleration_keeps_the_slope_term():
    """q̈_m is the time derivative of q̇_m = r(q̇_l − α(τ)τ̇): checked by central differences on a fine cycle."""
    n = 20_000
    t = np.arange(n) / n
    q = 0.3 * np.sin(2 * np.pi * t) + 0.05 * np.sin(4 * np.pi * t + 1.0)
    tau = 40.0 * np.sin(2 * np.pi * t + 0.4) + 8.0 * np.cos(6 * np.pi * t)
    traj = sd.LoadTrajectory.from_samples(t, q, tau, periodic=True)
    act = sd.ActuatorParams.table_i()
    sp = ContinuousSpring(np.array([-40.0, -10.0, 5.0, 30.0]), np.array([0.002, 0.012, 0.004, 0.010]))
    dq = motor_velocity_rad_per_s(traj, act, sp)
    fd = (np.roll(dq, -1) - np.roll(dq, 1)) / (2 * traj.dt_s)
    ddq = motor_acceleration_rad_per_s2(traj, act, sp)
    # away from the knots (where α' jumps and the central difference straddles the jump)
    far = np.min(np.abs(traj.torque_nm[:, None] - sp.knots_nm[None, :]), axis=1) > 0.5
    scale = np.max(np.abs(ddq))
    assert np.max(np.abs(ddq - fd)[far]) < 1e-4 * scale
    # and the term matters here: without it the difference is large
    without = act.gear_ratio * (traj.acceleration_rad_per_s2 - sp.compliance_at(traj.torque_nm)
                                * traj.torque_accel_nm_per_s2)
    assert np.max(np.abs(without - fd)[far]) > 1e-2 * scale


def test_as_spring_and_refusals():
    sp = ContinuousSpring.uniform(-10.0, 10.0, [0.01, 0.02, 0.01])
    assert as_spring(sp) is sp and sp.n_knots == 3 and sp.n_segments == 2
    np.testing.assert_allclose(sp.knots_nm, [-10.0, 0.0, 10.0])
    with pytest.raises(ValueError, match="knots_nm must be strictly increasing"):
        ContinuousSpring([0.0, 0.0], [0.01, 0.01])
    with pytest.raises(ValueError, match="compliances_rad_per_nm needs one value per knot"):
        ContinuousSpring([0.0, 1.0], [0.01])
    with pytest.raises(ValueError, match="compliances_rad_per_nm must be non-negative"):
        ContinuousSpring([0.0, 1.0], [0.01, -0.01])
    with pytest.raises(ValueError, match="torque_nm"):
        sp.compliance_at(np.nan)
    with pytest.raises(ValueError, match="not invertible"):
        ContinuousSpring([0.0, 1.0], [0.0, 0.01]).torque_nm(0.001)
    with pytest.raises(ValueError, match="torque_max_nm must exceed"):
        ContinuousSpring.uniform(1.0, 1.0, [0.01, 0.01])
