"""Unit tests that kill the mutants of ``seadesign/friction.py`` (eqs. 12 and 13) left by ``make mutation``.

The expected answers are independent of the code under test: small designs whose least-squares solution is
worked out by hand in the comments (the normal equations XᵀX c = Xᵀy for two columns), data built from a known
friction plus a residual chosen orthogonal to both columns (so the fit returns the friction exactly and the
residual's RMS and the standard errors are known in closed form), and ``numpy.linalg.lstsq`` on a design matrix
built here. Tolerances: the data are a few float operations away from exact, so a relative 1e-12 (about 5 000
ulps) covers round-off; every mutant killed here is off by a factor or an additive term of order one.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import seadesign as sd
from seadesign.friction import identify_friction, motor_side_torque_nm, spring_side_torque_nm

R = 40.0  # gear ratio of the synthetic data
MU, B = 0.05, 2.0e-3  # the known transmission friction [N·m], [N·m·s/rad]

# Six samples, three speeds each way. Columns of eq. 13's design: s = -sign(v), w = -v.
# sᵀs = 6, sᵀw = 12, wᵀw = 28: XᵀX = [[6, 12], [12, 28]], det 24, (XᵀX)⁻¹ = [[28, -12], [-12, 6]] / 24.
V6 = np.array([1.0, 2.0, 3.0, -1.0, -2.0, -3.0])
E6 = np.array([1.0, -2.0, 1.0, 1.0, -2.0, 1.0])  # sᵀe = 0 and wᵀe = 0: orthogonal to both columns


def _eq13_data(v, e, c, mu=MU, b=B, sensor=None):
    """Sensor and spring torques with y_sensor - τ_s/r = -μ sign(v) - b v + c e exactly (up to round-off)."""
    sensor = np.linspace(-0.3, 0.4, v.size) if sensor is None else sensor
    tau_s = R * (sensor + mu * np.sign(v) + b * v - c * e)
    return sensor, tau_s


def _word(name):
    """``name`` as a whole word: a mutant's ``XXnameXX`` or ``NAME`` does not match."""
    return rf"(?<![A-Za-z_]){name}(?![A-Za-z_])"


# ------------------------------------------------------------------------------------------- identify_friction
def test_the_fit_and_its_standard_errors_in_closed_form():
    """identify_friction: kills the dof mutants n + 2 and n - 3 (136, 137) and checks μ, b, n_samples and the RMS.

    With e ⊥ columns the fit is μ, b exactly; RSS = c²·eᵀe = 12 c², dof = 6 - 2 = 4, σ̂² = 3 c², so
    std(μ) = sqrt(28/24 · 3) c = sqrt(3.5) c and std(b) = sqrt(6/24 · 3) c = sqrt(0.75) c; RMS of eq. 13 is
    sqrt(12 c² / 6) = sqrt(2) c. (dof 8 or 3 would give factors sqrt(1/2) and sqrt(4/3) on the standard errors.)"""
    c = 0.01
    y, tau_s = _eq13_data(V6, E6, c)
    fit = identify_friction(y, tau_s, V6, R, min_samples_per_direction=3)
    assert fit.coulomb_nm == pytest.approx(MU, rel=1e-12)
    assert fit.viscous_nm_s_per_rad == pytest.approx(B, rel=1e-12)
    assert fit.coulomb_std_nm == pytest.approx(math.sqrt(3.5) * c, rel=1e-12)
    assert fit.viscous_std_nm_s_per_rad == pytest.approx(math.sqrt(0.75) * c, rel=1e-12)
    assert fit.rms_eq13_nm == pytest.approx(math.sqrt(2.0) * c, rel=1e-12)
    assert fit.n_samples == 6
    assert fit.rms_eq12_nm is None  # kills rms12 = "" (161): no eq. 12 inputs, no eq. 12 residual


def test_three_samples_use_one_degree_of_freedom():
    """identify_friction: kills ``dof = max(2, n - 2)`` (135) and ``minimum=2`` of min_samples_per_direction (82).

    v = (1, 2, -1): s = (-1, -1, 1), w = (-1, -2, 1), XᵀX = [[3, 4], [4, 6]], det 2, (XᵀX)⁻¹ = [[3, -2], [-2, 1.5]];
    s × w = (1, 0, 1) is orthogonal to both, RSS = 2 c², dof = 1, σ̂² = 2 c²: std(μ) = sqrt(6) c, std(b) = sqrt(3) c."""
    v = np.array([1.0, 2.0, -1.0])
    e = np.array([1.0, 0.0, 1.0])
    c = 0.02
    y, tau_s = _eq13_data(v, e, c)
    fit = identify_friction(y, tau_s, v, R, min_samples_per_direction=1)
    assert fit.coulomb_nm == pytest.approx(MU, rel=1e-12)
    assert fit.viscous_nm_s_per_rad == pytest.approx(B, rel=1e-12)
    assert fit.coulomb_std_nm == pytest.approx(math.sqrt(6.0) * c, rel=1e-12)
    assert fit.viscous_std_nm_s_per_rad == pytest.approx(math.sqrt(3.0) * c, rel=1e-12)


def test_the_eq12_residual_in_closed_form():
    """identify_friction: kills the eq. 12 branch (164, 165, 166; the arguments of its motor_side_torque_nm call,
    167-179; rms12's formula, 182-188; rms_eq12_nm=None, 194; the ``<= 3`` and ``< 4`` of the guard, 48, 49).

    The sensor reading is eq. 12's right-hand side I_m a + b_m v - i k_t (written out here) plus ±d alternating,
    so the RMS of eq. 12 is d exactly; the spring torque is built so that eq. 13's fit is μ, b exactly."""
    act = sd.ActuatorParams.table_i().replace(inertia_kg_m2=2.5e-5, viscous_nm_s_per_rad=1.5e-3,
                                               torque_constant_nm_per_a=0.07)
    i = np.array([0.5, -1.0, 2.0, 1.5, -0.5, 3.0])
    a = np.array([100.0, -250.0, 40.0, 0.0, 300.0, -80.0])
    d = 0.004
    alternating = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
    for bm in (None, 4.0e-3):  # the actuator's b_m by default, else the given motor-side coefficient
        b_used = act.viscous_nm_s_per_rad if bm is None else bm
        sensor = act.inertia_kg_m2 * a + b_used * V6 - i * act.torque_constant_nm_per_a + d * alternating
        y, tau_s = _eq13_data(V6, E6, 0.01, sensor=sensor)
        fit = identify_friction(y, tau_s, V6, R, current_a=i, motor_acceleration_rad_per_s2=a, actuator=act,
                                motor_viscous_nm_s_per_rad=bm, min_samples_per_direction=3)
        assert fit.rms_eq12_nm is not None
        assert fit.rms_eq12_nm == pytest.approx(d, rel=1e-9)  # the sensor's terms are ~0.2 N·m: round-off 1e-16/1e-3
        assert fit.coulomb_nm == pytest.approx(MU, rel=1e-12)


def test_default_min_samples_accepts_ten_each_way_and_refuses_nine():
    """identify_friction: kills the default ``min_samples_per_direction=11`` (2) and ``<=`` in its check (99)."""
    speeds = np.linspace(0.5, 5.0, 10)
    v = np.concatenate([speeds, -speeds])
    y = -MU * np.sign(v) - B * v  # y_sensor with a zero spring torque: the exact friction
    fit = identify_friction(y, np.zeros(v.size), v, R)
    assert fit.n_samples == 20
    assert fit.coulomb_nm == pytest.approx(MU, rel=1e-12)
    with pytest.raises(ValueError, match=r"9 below .*\(need 10 each\); Coulomb and viscous friction are not "
                                         r"identifiable from motion in one direction$"):
        identify_friction(y[:19], np.zeros(19), v[:19], R)  # kills the message mutants 101, 102


def test_the_deadband_leaves_out_samples_at_its_edge():
    """identify_friction: kills ``np.abs(v) >= band`` (85). Samples at |v| = band and below carry a 1 N·m outlier;
    the fit must be that of the others, by numpy's lstsq on the design matrix [-sign v, -v] built here."""
    band = 1.0
    v_in = np.array([1.5, 2.0, 3.5, 4.0, -1.25, -2.0, -3.0, -5.0])
    v_out = np.array([1.0, -1.0, 0.5, -0.25, 0.0])
    v = np.concatenate([v_in, v_out])
    rng = np.random.default_rng(7)
    y_in = -MU * np.sign(v_in) - B * v_in + rng.normal(0.0, 0.003, v_in.size)
    y = np.concatenate([y_in, np.full(v_out.size, 1.0)])
    fit = identify_friction(y, np.zeros(v.size), v, R, velocity_deadband_rad_per_s=band,
                            min_samples_per_direction=4)
    want, *_ = np.linalg.lstsq(np.column_stack([-np.sign(v_in), -v_in]), y_in, rcond=None)
    assert fit.n_samples == v_in.size
    # lstsq here and the QR/SVD inside the code: a few ulps of coefficients of order 0.05 and 0.002
    np.testing.assert_allclose([fit.coulomb_nm, fit.viscous_nm_s_per_rad], want, rtol=1e-10)


def test_a_single_speed_each_way_is_refused_by_name():
    """identify_friction: kills the rank message's mutants (115, 118): ±2 rad/s only, sign(v) ∝ v."""
    v = np.array([2.0, -2.0] * 12)
    with pytest.raises(ValueError, match=r"^motor_velocity_rad_per_s takes a single speed in each direction "
                                         r"\(sign\(v\) and v are proportional\): Coulomb and viscous friction are "
                                         r"not identifiable"):
        identify_friction(np.zeros(v.size), np.zeros(v.size), v, R)


@pytest.mark.parametrize("given, missing", [
    ({"current_a"}, "['actuator', 'motor_acceleration_rad_per_s2']"),
    ({"motor_acceleration_rad_per_s2"}, "['actuator', 'current_a']"),
    ({"actuator"}, "['current_a', 'motor_acceleration_rad_per_s2']"),
    ({"current_a", "motor_acceleration_rad_per_s2"}, "['actuator']"),
    ({"current_a", "actuator"}, "['motor_acceleration_rad_per_s2']"),
    ({"motor_acceleration_rad_per_s2", "actuator"}, "['current_a']"),
    ({"motor_viscous_nm_s_per_rad"}, "['actuator', 'current_a', 'motor_acceleration_rad_per_s2']"),
])
def test_the_eq12_inputs_come_together(given, missing):
    """identify_friction: kills the guard's mutants (keys 37-42, given 43 and 45, ``and`` 46, ``given`` 52, the
    missing list 53-57, the message 58): any partial set of eq. 12's inputs is refused, naming what is missing."""
    values = {"current_a": np.ones(20), "motor_acceleration_rad_per_s2": np.ones(20),
              "actuator": sd.ActuatorParams.table_i(), "motor_viscous_nm_s_per_rad": 1e-3}
    speeds = np.linspace(0.5, 5.0, 10)
    v = np.concatenate([speeds, -speeds])
    with pytest.raises(ValueError, match=r"^the eq\. 12 residual needs current_a, motor_acceleration_rad_per_s2 "
                                         r"and actuator together \(motor_viscous_nm_s_per_rad only with them\); "
                                         rf"missing {re.escape(missing)}$"):
        identify_friction(np.zeros(20), np.zeros(20), v, R, **{k: values[k] for k in given})


@pytest.mark.parametrize("kwargs, name, kind", [
    ({"sensor_torque_nm": np.full(20, 1e150)}, "sensor_torque_nm", "magnitude"),
    ({"spring_torque_nm": np.full(20, 1e150)}, "spring_torque_nm", "magnitude"),
    ({"motor_velocity_rad_per_s": np.r_[np.full(10, 1e150), -np.linspace(1, 2, 10)]}, "motor_velocity_rad_per_s",
     "magnitude"),
    ({"gear_ratio": 0.0}, "gear_ratio", "positive"),
    ({"velocity_deadband_rad_per_s": -1.0}, "velocity_deadband_rad_per_s", "non-negative"),
    ({"min_samples_per_direction": 0}, "min_samples_per_direction", ">= 1"),
])
def test_identify_friction_refuses_bad_arguments_by_name(kwargs, name, kind):
    """identify_friction: kills max_abs=None or dropped (6, 9, 15, 18, 24, 27), the names in the checks (10, 19,
    28, 64, 71, 74, 80, 81) and ``minimum`` None or dropped (76, 79)."""
    speeds = np.linspace(0.5, 5.0, 10)
    args = {"sensor_torque_nm": np.zeros(20), "spring_torque_nm": np.zeros(20),
            "motor_velocity_rad_per_s": np.concatenate([speeds, -speeds]), "gear_ratio": R}
    args.update(kwargs)
    extra = {k: args.pop(k) for k in ("velocity_deadband_rad_per_s", "min_samples_per_direction") if k in args}
    with pytest.raises(ValueError, match=rf"^{_word(name)}.*{kind}"):
        identify_friction(args["sensor_torque_nm"], args["spring_torque_nm"], args["motor_velocity_rad_per_s"],
                          args["gear_ratio"], **extra)


# ------------------------------------------------------------------------------------- spring_side_torque_nm
def test_spring_side_torque_by_hand():
    """spring_side_torque_nm (eq. 13's right-hand side τ_s/r - μ sign(v) - b v): every sign and operator, with a
    sample at rest (sign 0: kills μ / sign(v)) and speeds other than ±1 (kills b / v)."""
    tau_s = np.array([4.0, -8.0, 0.0, 12.0])
    v = np.array([2.0, -4.0, 0.0, 0.5])
    got = spring_side_torque_nm(tau_s, v, 40.0, 0.05, 0.002)
    # 4/40 - 0.05 - 0.004; -8/40 + 0.05 + 0.008; 0; 12/40 - 0.05 - 0.001
    want = np.array([0.046, -0.142, 0.0, 0.249])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("args, name, kind", [
    (("x", [1.0], 40.0, 0.05, 0.002), "spring_torque_nm", "array of numbers"),
    (([1.0], "x", 40.0, 0.05, 0.002), "motor_velocity_rad_per_s", "array of numbers"),
    (([1.0], [1.0], 0.0, 0.05, 0.002), "gear_ratio", "positive"),
    (([1.0], [1.0], 40.0, -0.05, 0.002), "coulomb_nm", "non-negative"),
    (([1.0], [1.0], 40.0, 0.05, -0.002), "viscous_nm_s_per_rad", "non-negative"),
])
def test_spring_side_torque_refuses_bad_arguments_by_name(args, name, kind):
    """spring_side_torque_nm: kills the name mutants (None, XX…XX, upper case) of its five checks."""
    with pytest.raises((TypeError, ValueError), match=rf"^{_word(name)} .*{kind}"):
        spring_side_torque_nm(*args)


def test_spring_side_torque_refuses_different_lengths():
    """spring_side_torque_nm: kills the same_length mutants (an argument dropped or None)."""
    with pytest.raises(ValueError, match=r"same length, got spring_torque_nm=3, motor_velocity_rad_per_s=2$"):
        spring_side_torque_nm([1.0, 2.0, 3.0], [1.0, 2.0], 40.0, 0.05, 0.002)


# -------------------------------------------------------------------------------------- motor_side_torque_nm
def _eq12_actuator():
    return sd.ActuatorParams.table_i().replace(inertia_kg_m2=2.0e-5, viscous_nm_s_per_rad=1.0e-3,
                                               torque_constant_nm_per_a=0.1)


def test_motor_side_torque_by_hand():
    """motor_side_torque_nm (eq. 12's right-hand side I_m a + b_m v - i k_t): every sign and operator, with the
    actuator's b_m by default and a given motor-side coefficient (kills the ``is None`` mutants of its choice)."""
    act = _eq12_actuator()
    i = np.array([2.0, -1.0, 0.5])
    v = np.array([10.0, -20.0, 4.0])
    a = np.array([500.0, 1000.0, -250.0])
    # 2e-5·500 + 1e-3·10 - 0.2 = -0.18; 2e-5·1000 - 1e-3·20 + 0.1 = 0.1; -2e-5·250 + 1e-3·4 - 0.05 = -0.051
    np.testing.assert_allclose(motor_side_torque_nm(i, v, a, act), [-0.18, 0.1, -0.051], rtol=1e-12)
    # b_m = 5e-3: -0.18 + 4e-3·10 = -0.14; 0.1 - 4e-3·20 = 0.02; -0.051 + 4e-3·4 = -0.035
    np.testing.assert_allclose(motor_side_torque_nm(i, v, a, act, 5.0e-3), [-0.14, 0.02, -0.035], rtol=1e-12)


@pytest.mark.parametrize("args, name, kind", [
    (("x", [1.0], [1.0]), "current_a", "array of numbers"),
    (([1.0], "x", [1.0]), "motor_velocity_rad_per_s", "array of numbers"),
    (([1.0], [1.0], "x"), "motor_acceleration_rad_per_s2", "array of numbers"),
    (([1.0], [1.0], [1.0], -1.0), "motor_viscous_nm_s_per_rad", "non-negative"),
])
def test_motor_side_torque_refuses_bad_arguments_by_name(args, name, kind):
    """motor_side_torque_nm: kills the name mutants of its four checks."""
    i, v, a, *rest = args
    with pytest.raises((TypeError, ValueError), match=rf"^{_word(name)} .*{kind}"):
        motor_side_torque_nm(i, v, a, _eq12_actuator(), *rest)


@pytest.mark.parametrize("lengths", [(2, 3, 3), (3, 2, 3), (3, 3, 2)])
def test_motor_side_torque_refuses_different_lengths(lengths):
    """motor_side_torque_nm: kills the same_length mutants (each argument dropped or None)."""
    ni, nv, na = lengths
    with pytest.raises(ValueError, match=rf"same length, got current_a={ni}, motor_velocity_rad_per_s={nv}, "
                                         rf"motor_acceleration_rad_per_s2={na}$"):
        motor_side_torque_nm(np.ones(ni), np.ones(nv), np.ones(na), _eq12_actuator())


def test_motor_side_torque_needs_an_actuator():
    """motor_side_torque_nm: kills the inverted isinstance and the message mutants."""
    with pytest.raises(TypeError, match=r"^actuator must be an ActuatorParams, got str$"):
        motor_side_torque_nm([1.0], [1.0], [1.0], "x")
