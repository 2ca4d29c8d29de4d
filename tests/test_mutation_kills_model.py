"""Unit tests that kill the mutants of ``seadesign/model.py`` (eqs. 1, 3, 5, 7, 8) left by ``make mutation``.

Expected values are hand numbers worked out in the comments, the plain-numpy reference of
:mod:`test_r2_reference` (eqs. 1, 5, 7 from the paper), or a continuous spring whose compliance and elongation
are written out here; never the kernels under test. Actuators are fresh records (values no other test uses).
Tolerances: hand numbers are a few float operations from exact (rel 1e-12); against the reference, which sums
in another order, rel 1e-9 as in :mod:`test_r2_reference`.
"""

from __future__ import annotations

import numpy as np
import pytest

import seadesign as sd
from seadesign import model
from seadesign.springs_continuous import ContinuousSpring
from seadesign.trajectories import LoadTrajectory

from test_r2_reference import _harmonic_traj, ref_motor_velocity, ref_torque, ref_voltage

TR = _harmonic_traj(n=170, seed=23)
REL = 1e-9


def _fresh(**kw):
    base = dict(gear_ratio=20.0, inertia_kg_m2=1.0e-4, viscous_nm_s_per_rad=2.0e-3, coulomb_nm=0.05,
                gear_efficiency=0.8, gear_load_coulomb_fraction=0.0, torque_constant_nm_per_a=0.1,
                resistance_ohm=0.5)
    base.update(kw)
    return sd.ActuatorParams.table_i().replace(**base)


def _word(name):
    return rf"(?<![A-Za-z_]){name}(?![A-Za-z_])"


# ---------------------------------------------------------------------------------------------- kernels
def test_eq7_and_its_derivative_by_hand():
    """eq7_motor_velocity, motor_acceleration: r(x - y α), broadcasting a trailing axis of designs."""
    x, y = np.array([[1.0], [-2.0]]), np.array([[10.0], [4.0]])
    a = np.array([[0.0, 0.05]])
    want = np.array([[20.0, 10.0], [-40.0, -44.0]])  # 20·(1 - 10α), 20·(-2 - 4α) at α = 0 and 0.05
    np.testing.assert_allclose(model.eq7_motor_velocity(x, y, a, 20.0), want, rtol=1e-12)
    np.testing.assert_allclose(model.motor_acceleration(x, y, a, 20.0), want, rtol=1e-12)
    assert model.eq7_motor_velocity([1, 2], [0, 0], 0, 3).dtype == float  # integers are real numbers too


@pytest.mark.parametrize("fn", [model.eq7_motor_velocity, model.motor_acceleration])
@pytest.mark.parametrize("pos, name, value, kind", [
    (0, None, "x", "a real number or array, got str 'x'"),
    (1, None, None, "a real number or array, got NoneType None"),
    (2, "compliance_rad_per_nm", [1j], "real numbers, got a complex128 array"),
    (3, "gear_ratio", 0.0, "positive, got 0.0"),
    (3, "gear_ratio", [2.0, -1.0], r"positive, got \[2\.0, -1\.0\]"),
])
def test_eq7_kernels_refuse_by_name(fn, pos, name, value, kind):
    """eq7_motor_velocity, motor_acceleration: each argument's check names it (kills the name mutants)."""
    names = {model.eq7_motor_velocity: ("load_velocity_rad_per_s", "torque_rate_nm_per_s"),
             model.motor_acceleration: ("load_acceleration_rad_per_s2", "torque_accel_nm_per_s2")}[fn]
    name = name or names[pos]
    args = [1.0, 1.0, 0.01, 10.0]
    args[pos] = value
    with pytest.raises((TypeError, ValueError), match=rf"^{_word(name)} must be {kind}$"):
        fn(*args)


@pytest.mark.parametrize("fn, names", [
    (model.eq7_motor_velocity, ("load_velocity_rad_per_s", "torque_rate_nm_per_s", "compliance_rad_per_nm",
                                "gear_ratio")),
    (model.motor_acceleration, ("load_acceleration_rad_per_s2", "torque_accel_nm_per_s2", "compliance_rad_per_nm",
                                "gear_ratio")),
])
def test_eq7_kernels_name_shapes_that_do_not_broadcast(fn, names):
    """_broadcast via the eq. 7 kernels: the message lists every argument and its shape, whichever argument
    is the odd one (kills an argument left out of the check: numpy's own broadcast error names none)."""
    for odd in range(4):
        args = [np.ones(2), np.ones(2), np.full(2, 0.01), np.full(2, 10.0)]
        args[odd] = np.full(3, args[odd][0])
        shown = ", ".join(rf"{n} \({3 if k == odd else 2},\)" for k, n in enumerate(names))
        with pytest.raises(ValueError, match=rf"^array shapes do not broadcast: {shown}$"):
            fn(*args)


@pytest.mark.parametrize("value, error, message", [
    (np.nan, ValueError, r"^load_velocity_rad_per_s must be finite, got nan$"),
    ([1.0, np.inf], ValueError, r"^load_velocity_rad_per_s must be finite$"),
    ([1.0, 2e100], ValueError, r"^load_velocity_rad_per_s must be at most 1e\+100 in magnitude$"),
    (np.array([True]), TypeError, r"^load_velocity_rad_per_s must be real numbers, got a bool array$"),
    (b"1", TypeError, r"^load_velocity_rad_per_s must be a real number or array, got bytes"),
])
def test_the_kernels_real_check(value, error, message):
    """_real: finiteness (one value shown, an array not), the magnitude bound, booleans and bytes refused."""
    with pytest.raises(error, match=message):
        model.eq7_motor_velocity(value, 0.0, 0.0, 1.0)


def test_the_magnitude_bound_itself_is_accepted():
    """_real: |x| = 1e100 is allowed (kills ``>=``); the result is r·x."""
    assert float(model.eq7_motor_velocity(1e100, 0.0, 0.0, 1.0)) == 1e100


def test_coulomb_sign_at_the_threshold():
    """coulomb_sign (_sign, _threshold): |q̇| <= threshold is rest (0), above it the sign; a zero threshold is
    allowed, a negative one is refused by name."""
    v = np.array([-0.3, -0.2, 0.0, 0.2, 0.2000001, 5.0])
    np.testing.assert_array_equal(model.coulomb_sign(v, 0.2), [-1.0, 0.0, 0.0, 0.0, 1.0, 1.0])
    np.testing.assert_array_equal(model.coulomb_sign(v, 0.0), [-1.0, -1.0, 0.0, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"^threshold_rad_per_s must be non-negative, got -0\.1$"):
        model.coulomb_sign(v, -0.1)
    with pytest.raises(TypeError, match=r"^motor_velocity_rad_per_s must be a real number or array"):
        model.coulomb_sign("x", 0.1)
    with pytest.raises(TypeError, match=r"^threshold_rad_per_s must be a real number or array"):
        model.coulomb_sign(v, "x")


def test_eq1_by_hand():
    """eq1_torque_nm: τ_m = I q̈ + b q̇ + (μ + c_l|τ_l|/r) sign(q̇) - τ_l/(r η), every term and its sign.

    I = 1e-4, b = 2e-3, μ = 0.05, c_l = 0.1, r = 20, η = 0.8; q̈ = 500, q̇ = 10, τ_l = 8:
    0.05 + 0.02 + (0.05 + 0.04)·1 - 8/16 = -0.34; at q̇ = -10: 0.05 - 0.02 - 0.09 - 0.5 = -0.56;
    without friction 0.05 + 0.02 - 0.5 = -0.43; at r = 40 (the override): 0.07 + (0.05 + 0.02) - 0.25 = -0.11."""
    act = _fresh(gear_load_coulomb_fraction=0.1)
    np.testing.assert_allclose(model.eq1_torque_nm([500.0, 500.0], [10.0, -10.0], 8.0, act), [-0.34, -0.56],
                               rtol=1e-12)
    assert float(model.eq1_torque_nm(500.0, 10.0, 8.0, act, friction=False)) == pytest.approx(-0.43, rel=1e-12)
    assert float(model.eq1_torque_nm(500.0, 10.0, 8.0, act, gear_ratio=40.0)) == pytest.approx(-0.11, rel=1e-12)
    # at the threshold the motor rests: no Coulomb term (0.05 + 2e-3·10 - 0.5 = -0.43)
    assert float(model.eq1_torque_nm(500.0, 10.0, 8.0, act, threshold_rad_per_s=10.0)) == pytest.approx(-0.43,
                                                                                                       rel=1e-12)
    # the default threshold is 0: a slow motor (0.5 rad/s) still has its Coulomb term, 0.05 + 1e-3 + 0.09 - 0.5
    assert float(model.eq1_torque_nm(500.0, 0.5, 8.0, act)) == pytest.approx(-0.359, rel=1e-12)
    only_mu = _fresh()  # c_l = 0: μ alone, 0.05 + 0.02 + 0.05 - 0.5 = -0.38
    assert float(model.eq1_torque_nm(500.0, 10.0, 8.0, only_mu)) == pytest.approx(-0.38, rel=1e-12)
    load_only = _fresh(coulomb_nm=0.0, gear_load_coulomb_fraction=0.1)  # μ = 0 but c_l: 0.07 + 0.04 - 0.5 = -0.39
    assert float(model.eq1_torque_nm(500.0, 10.0, 8.0, load_only)) == pytest.approx(-0.39, rel=1e-12)


@pytest.mark.parametrize("kwargs, error, message", [
    ({"actuator": "x"}, TypeError, r"^actuator must be an ActuatorParams, got str$"),
    ({"friction": "no"}, TypeError, r"^friction must be True or False"),
    ({"motor_acceleration_rad_per_s2": "x"}, TypeError, r"^motor_acceleration_rad_per_s2 must be a real number"),
    ({"motor_velocity_rad_per_s": "x"}, TypeError, r"^motor_velocity_rad_per_s must be a real number"),
    ({"load_torque_nm": "x"}, TypeError, r"^load_torque_nm must be a real number"),
    ({"gear_ratio": -2.0}, ValueError, r"^gear_ratio must be positive, got -2\.0$"),
    ({"threshold_rad_per_s": -1.0}, ValueError, r"^threshold_rad_per_s must be non-negative"),
    ({"load_torque_nm": np.ones(3), "motor_velocity_rad_per_s": np.ones(2)}, ValueError,
     r"^array shapes do not broadcast: motor_acceleration_rad_per_s2 \(\), motor_velocity_rad_per_s \(2,\), "
     r"load_torque_nm \(3,\), gear_ratio \(\)$"),
    ({"motor_acceleration_rad_per_s2": np.ones(3), "motor_velocity_rad_per_s": np.ones(2)}, ValueError,
     r"^array shapes do not broadcast: motor_acceleration_rad_per_s2 \(3,\), motor_velocity_rad_per_s \(2,\), "
     r"load_torque_nm \(\), gear_ratio \(\)$"),
    ({"gear_ratio": np.full(3, 20.0), "motor_velocity_rad_per_s": np.ones(2)}, ValueError,
     r"^array shapes do not broadcast: motor_acceleration_rad_per_s2 \(\), motor_velocity_rad_per_s \(2,\), "
     r"load_torque_nm \(\), gear_ratio \(3,\)$"),
])
def test_eq1_refuses_by_name(kwargs, error, message):
    """eq1_torque_nm: each check names its argument."""
    args = dict(motor_acceleration_rad_per_s2=0.0, motor_velocity_rad_per_s=1.0, load_torque_nm=1.0,
                actuator=_fresh())
    args.update(kwargs)
    with pytest.raises(error, match=message):
        model.eq1_torque_nm(**args)


def test_coulomb_level_by_hand():
    """coulomb_level_nm: μ_t (a float) when c_l = 0, else μ_t + c_l|τ_l|/r per sample (0.05 + 0.1·|±8|/20)."""
    assert model.coulomb_level_nm([8.0, -4.0], _fresh()) == 0.05
    np.testing.assert_allclose(model.coulomb_level_nm([8.0, -4.0], _fresh(gear_load_coulomb_fraction=0.1)),
                               [0.09, 0.07], rtol=1e-12)
    with pytest.raises(TypeError, match=r"^actuator must be an ActuatorParams, got str$"):
        model.coulomb_level_nm([1.0], "x")
    with pytest.raises(TypeError, match=r"^load_torque_nm must be a real number"):
        model.coulomb_level_nm("x", _fresh())


def test_eq5_and_the_power_kernel_by_hand():
    """eq5_voltage_v: R τ/k_t + k_t q̇ = 0.5·0.2/0.1 + 0.1·30 = 4 V; electrical_power_w_kernel:
    τ²/k_m² + τ q̇ = 0.04/0.02 + 0.2·30 = 8 W (k_m² = k_t²/R = 0.02)."""
    assert float(model.eq5_voltage_v(0.2, 30.0, 0.1, 0.5)) == pytest.approx(4.0, rel=1e-12)
    np.testing.assert_allclose(model.eq5_voltage_v([0.2, -0.4], [30.0, 10.0], 0.1, 0.5), [4.0, -1.0], rtol=1e-12)
    assert float(model.electrical_power_w_kernel(0.2, 30.0, 0.02)) == pytest.approx(8.0, rel=1e-12)
    np.testing.assert_allclose(model.electrical_power_w_kernel([0.2, -0.1], [30.0, 10.0], 0.02), [8.0, -0.5],
                               rtol=1e-12)


@pytest.mark.parametrize("fn, args, pos, name", [
    (model.eq5_voltage_v, [0.2, 30.0, 0.1, 0.5], 0, "torque_nm"),
    (model.eq5_voltage_v, [0.2, 30.0, 0.1, 0.5], 1, "motor_velocity_rad_per_s"),
    (model.eq5_voltage_v, [0.2, 30.0, 0.1, 0.5], 2, "torque_constant_nm_per_a"),
    (model.eq5_voltage_v, [0.2, 30.0, 0.1, 0.5], 3, "resistance_ohm"),
    (model.electrical_power_w_kernel, [0.2, 30.0, 0.02], 0, "torque_nm"),
    (model.electrical_power_w_kernel, [0.2, 30.0, 0.02], 1, "motor_velocity_rad_per_s"),
    (model.electrical_power_w_kernel, [0.2, 30.0, 0.02], 2, "motor_constant_sq"),
])
def test_eq5_and_power_kernel_refuse_by_name(fn, args, pos, name):
    """eq5_voltage_v, electrical_power_w_kernel: a string, and for the constants zero, refused by name; shapes
    that do not broadcast are listed with every argument's name."""
    bad = list(args)
    bad[pos] = "x"
    with pytest.raises(TypeError, match=rf"^{_word(name)} must be a real number or array"):
        fn(*bad)
    if pos >= 2:
        bad[pos] = 0.0
        with pytest.raises(ValueError, match=rf"^{_word(name)} must be positive, got 0\.0$"):
            fn(*bad)
    bad = list(args)
    bad[pos] = np.ones(3)
    bad[(pos + 1) % len(args)] = np.ones(2)
    with pytest.raises(ValueError, match=rf"^array shapes do not broadcast: .*{_word(name)} \(3,\)"):
        fn(*bad)


# ------------------------------------------------------------------------------------- trajectory functions
def test_standstill_threshold_by_hand():
    """standstill_threshold_rad_per_s: 1e-9 r max|q̇_l| (+1e-300 so that a still load has a positive one)."""
    act = _fresh()
    assert model.standstill_threshold_rad_per_s(TR, act) == pytest.approx(
        1e-9 * 20.0 * float(np.max(np.abs(TR.velocity_rad_per_s))), rel=1e-12)
    n = 50
    still = LoadTrajectory(np.arange(n) / n, np.zeros(n), np.zeros(n), np.zeros(n), np.ones(n), np.zeros(n),
                           np.zeros(n), periodic=True)
    # exact: pytest.approx's absolute floor (1e-12) would let a negative 1e-307 through
    assert model.standstill_threshold_rad_per_s(still, act) == 1e-9 * 20.0 * (0.0 + 1e-300) > 0.0


@pytest.mark.parametrize("call", [
    lambda: model.standstill_threshold_rad_per_s("x", _fresh()),
    lambda: model.compliance_samples("x", 0.01),
    lambda: model.elongation_rad("x", 0.01),
    lambda: model.motor_position_rad("x", _fresh(), 0.01),
    lambda: model.motor_velocity_rad_per_s("x", _fresh(), 0.01),
    lambda: model.motor_acceleration_rad_per_s2("x", _fresh(), 0.01),
    lambda: model.motor_torque_nm("x", _fresh(), 0.01),
    lambda: model.velocity_sign(np.zeros(3), "x", _fresh()),
])
def test_the_trajectory_is_checked_by_name(call):
    """_check: ``traj must be a LoadTrajectory`` from every trajectory-level function."""
    with pytest.raises(TypeError, match=r"^traj must be a LoadTrajectory, got str$"):
        call()


@pytest.mark.parametrize("call, got", [
    (lambda: model.standstill_threshold_rad_per_s(TR, None), "NoneType"),
    (lambda: model.motor_position_rad(TR, "x", 0.01), "str"),
    (lambda: model.motor_velocity_rad_per_s(TR, "x", 0.01), "str"),
    (lambda: model.motor_acceleration_rad_per_s2(TR, "x", 0.01), "str"),
    (lambda: model.supply_voltage_v(TR, "x", 0.01), "str"),
    (lambda: model.velocity_sign(np.zeros(TR.n_samples), TR, "x"), "str"),
])
def test_the_actuator_is_checked_by_name(call, got):
    """_check: ``actuator must be an ActuatorParams`` with the type given (None too, where one is needed)."""
    with pytest.raises(TypeError, match=rf"^actuator must be an ActuatorParams, got {got}$"):
        call()


def _two_knot_spring():
    """α(τ) = c₀ + m(τ - t₀), m = (c₁ - c₀)/(t₁ - t₀), on knots that enclose every torque of TR."""
    t0, t1, c0, c1 = -50.0, 50.0, 0.003, 0.011
    assert t0 < TR.torque_nm.min() and TR.torque_nm.max() < t1
    m = (c1 - c0) / (t1 - t0)
    return ContinuousSpring(np.array([t0, t1]), np.array([c0, c1])), c0 + m * (TR.torque_nm - t0), m, c0 - m * t0


def test_compliance_elongation_and_motor_position_by_hand():
    """compliance_samples, elongation_rad (eq. 3), motor_position_rad: a linear spring's α and α τ_l, and the
    two-knot spring's α(τ) and δ(τ) = ∫₀^τ α = (c₀ - m t₀) τ + m τ²/2; q_m = r (q_l - δ)."""
    act = _fresh()
    np.testing.assert_allclose(model.compliance_samples(TR, 0.007), np.full(TR.n_samples, 0.007), rtol=0)
    np.testing.assert_allclose(model.elongation_rad(TR, 0.007), 0.007 * TR.torque_nm, rtol=1e-12)
    np.testing.assert_allclose(model.motor_position_rad(TR, act, 0.007), 20.0 * (TR.position_rad - 0.007 *
                                                                                  TR.torque_nm), rtol=1e-12,
                               atol=1e-12)
    sp, alpha, m, lin = _two_knot_spring()
    delta = lin * TR.torque_nm + m * TR.torque_nm**2 / 2
    np.testing.assert_allclose(model.compliance_samples(TR, sp), alpha, rtol=1e-12)
    np.testing.assert_allclose(model.elongation_rad(TR, sp), delta, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(model.motor_position_rad(TR, act, sp), 20.0 * (TR.position_rad - delta), rtol=1e-10,
                               atol=1e-11)


def test_motor_kinematics_of_a_continuous_spring():
    """motor_velocity_rad_per_s, motor_acceleration_rad_per_s2 (_acceleration): q̇_m = r(q̇_l - α(τ)τ̇_l) and
    q̈_m = r(q̈_l - α(τ)τ̈_l - α' τ̇_l²), with α and α' of the two-knot spring written out."""
    act = _fresh(gear_ratio=33.0)
    sp, alpha, m, _ = _two_knot_spring()
    r = 33.0
    dq = r * (TR.velocity_rad_per_s - alpha * TR.torque_rate_nm_per_s)
    ddq = r * (TR.acceleration_rad_per_s2 - alpha * TR.torque_accel_nm_per_s2 - m * TR.torque_rate_nm_per_s**2)
    np.testing.assert_allclose(model.motor_velocity_rad_per_s(TR, act, sp), dq, rtol=REL, atol=REL * np.abs(dq).max())
    np.testing.assert_allclose(model.motor_acceleration_rad_per_s2(TR, act, sp), ddq, rtol=REL,
                               atol=REL * np.abs(ddq).max())
    # the torque sees the same acceleration (eq. 1 through _motor_state), friction off: I q̈ + b q̇ - τ/(rη)
    tau = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq - TR.torque_nm / (r * act.gear_efficiency)
    np.testing.assert_allclose(model.motor_torque_nm(TR, act, sp, friction=False), tau, rtol=REL,
                               atol=REL * np.abs(tau).max())


@pytest.mark.parametrize("alpha", [0.002, 0.009])
def test_the_trajectory_level_model_against_the_reference(alpha):
    """motor_torque_nm, motor_current_a, supply_voltage_v, electrical_power_w: eqs. 1, 5 and 8's integrand from the
    reference, with friction kept and dropped, on a fresh actuator with η and c_l (motor moving: asserted)."""
    act = _fresh(gear_load_coulomb_fraction=0.02, gear_ratio=27.0)
    dq = ref_motor_velocity(TR, act, alpha)
    assert np.min(np.abs(dq)) > 1e-6 * np.max(np.abs(dq))
    free = act.replace(coulomb_nm=0.0, gear_load_coulomb_fraction=0.0)
    km2 = act.torque_constant_nm_per_a**2 / act.resistance_ohm
    for friction, a in ((True, act), (False, free)):
        tau = ref_torque(TR, a, alpha)
        scale = np.abs(tau).max()
        np.testing.assert_allclose(model.motor_torque_nm(TR, act, alpha, friction=friction), tau, rtol=REL,
                                   atol=REL * scale)
        np.testing.assert_allclose(model.motor_current_a(TR, act, alpha, friction=friction),
                                   tau / act.torque_constant_nm_per_a, rtol=REL, atol=REL * scale / 0.1)
        v = ref_voltage(TR, a, alpha)
        np.testing.assert_allclose(model.supply_voltage_v(TR, act, alpha, friction=friction), v, rtol=REL,
                                   atol=REL * np.abs(v).max())
        p = tau**2 / km2 + tau * dq
        np.testing.assert_allclose(model.electrical_power_w(TR, act, alpha, friction=friction), p, rtol=REL,
                                   atol=REL * np.abs(p).max())
    with pytest.raises(TypeError, match=r"^friction must be True or False"):
        model.motor_torque_nm(TR, act, alpha, friction="no")


def test_velocity_sign_length_and_threshold():
    """velocity_sign: one velocity per sample (a scalar or another length refused, naming dq and the count), and
    round-off (at most 1e-9 r max|q̇_l|) taken as rest."""
    act = _fresh()
    th = 1e-9 * 20.0 * float(np.max(np.abs(TR.velocity_rad_per_s)))
    dq = np.full(TR.n_samples, 3.0)
    dq[:3] = [th, -th, -2 * th]
    got = model.velocity_sign(dq, TR, act)
    np.testing.assert_array_equal(got[:4], [0.0, 0.0, -1.0, 1.0])
    assert model.velocity_sign(np.tile(dq[:, None], (1, 2)), TR, act).shape == (TR.n_samples, 2)
    for bad, shape in ((np.zeros(10), r"\(10,\)"), (0.5, r"\(\)")):
        with pytest.raises(ValueError, match=rf"^dq must hold one motor velocity per sample of traj "
                                             rf"\({TR.n_samples}\), got shape {shape}$"):
            model.velocity_sign(bad, TR, act)
    with pytest.raises(TypeError, match=r"^dq must be a real number or array"):
        model.velocity_sign("x", TR, act)
