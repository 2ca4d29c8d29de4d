"""Unit tests that kill the mutants of ``seadesign/energy.py`` (eqs. 8 and 9) left by ``make mutation``.

Expected values never come from the code under test: eqs. 1, 7, 8 and 9 are the plain-numpy reference of
:mod:`test_r2_reference` (written from the paper) or are written out here (eq. 9 with the α' term of a
continuous spring, the terms eq. 9 drops from eq. 8, the inductive power of a band-limited current by its
analytic derivative, cycle energies of a hand-made log). Actuators are fresh records (values no other test
uses), so no cache warmed before mutmut's fork holds their rows.

Tolerances: the reference evaluates the same sums in another order, a few ulps of the largest term; rel 1e-9
is six orders above that and orders below any mutant's error (a factor, a sign, a dropped term).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import seadesign as sd
from seadesign import energy
from seadesign.energy import EnergyCoefficients
from seadesign.springs_continuous import ContinuousSpring
from seadesign.trajectories import LoadTrajectory

from test_r2_reference import (_harmonic_traj, ref_coulomb, ref_energy_convex, ref_energy_exact,
                               ref_motor_acceleration, ref_motor_velocity)

REL = 1e-9
TR = _harmonic_traj(n=180, seed=11)


def _fresh(**kw):
    """Table I with values no other test uses, friction, an efficiency and a load-dependent Coulomb part."""
    base = dict(gear_ratio=37.0, inertia_kg_m2=2.9e-5, viscous_nm_s_per_rad=2.3e-3, coulomb_nm=0.047,
                gear_efficiency=0.81, gear_load_coulomb_fraction=0.013)
    base.update(kw)
    return sd.ActuatorParams.table_i().replace(**base)


def _km2(act):
    return act.torque_constant_nm_per_a**2 / act.resistance_ohm


def _ref_eq9_per_sample(tr, act, alpha, alpha_slope=0.0):
    """Eq. 9's summand [W], with q̈_m = r(q̈_l - α τ̈_l - α' τ̇_l²) (α' = 0 for a linear spring)."""
    r, im, bm, eta = act.gear_ratio, act.inertia_kg_m2, act.viscous_nm_s_per_rad, act.gear_efficiency
    km2, mu = _km2(act), ref_coulomb(tr, act)
    x = tr.velocity_rad_per_s - alpha * tr.torque_rate_nm_per_s
    ddq = r * (tr.acceleration_rad_per_s2 - alpha * tr.torque_accel_nm_per_s2 - alpha_slope * tr.torque_rate_nm_per_s**2)
    free = im * ddq + bm * r * x - tr.torque_nm / (r * eta)
    return (free**2 / km2 + mu**2 / km2 - tr.torque_nm * tr.velocity_rad_per_s / eta
            + (mu * r + 2 * bm * mu * r / km2) * np.abs(x) + bm * r**2 * x**2)


# ------------------------------------------------------------------------------------------- eq9_per_sample
def test_eq9_per_sample_designs_and_without_coulomb():
    """eq9_per_sample: (n, k) compliances column by column, and ``coulomb=False`` (kills ``or True`` and
    ``else 1.0`` of the Coulomb switch, 7 and 15) against the reference with μ_t = c_l = 0."""
    act = _fresh()
    coef = energy.energy_coefficients(TR, act)
    alphas = np.array([0.0, 0.004, 0.013])
    got = energy.eq9_per_sample(coef, np.tile(alphas, (TR.n_samples, 1)))
    assert got.shape == (TR.n_samples, 3)
    for k, a in enumerate(alphas):
        np.testing.assert_allclose(got[:, k], _ref_eq9_per_sample(TR, act, a), rtol=REL,
                                   atol=REL * np.max(np.abs(_ref_eq9_per_sample(TR, act, a))))
    free = act.replace(coulomb_nm=0.0, gear_load_coulomb_fraction=0.0)
    want = _ref_eq9_per_sample(TR, free, 0.004)
    np.testing.assert_allclose(energy.eq9_per_sample(coef, 0.004, coulomb=False), want, rtol=REL,
                               atol=REL * np.max(np.abs(want)))


def test_eq9_per_sample_accepts_round_off_below_zero_exactly_at_the_limit():
    """eq9_per_sample: kills ``<=`` (27) and ``1e-15 - 1e-12·max|α|`` (29): the most negative compliance
    accepted is -(1e-15 + 1e-12 max|α|); with max|α| = 1e-3 that is about -2e-15 rad/(N·m)."""
    coef = energy.energy_coefficients(TR, _fresh())
    alpha = np.full(TR.n_samples, 1e-3)
    alpha[0] = -(1e-15 + 1e-12 * 1e-3)  # the limit itself, computed as the documented bound is
    assert energy.eq9_per_sample(coef, alpha).shape == (TR.n_samples,)


@pytest.mark.parametrize("alpha, message", [
    (-1e-3, r"^alpha must be non-negative \(a compliance \[rad/\(N·m\)\]\), got min -0\.001$"),
    ("per-sample", r"^alpha must be non-negative \(a compliance \[rad/\(N·m\)\]\), got min -1e-06$"),
    ("x", r"^alpha must be a real number or array, got str"),
    (np.zeros(5), r"^alpha must be a compliance, one per sample \(180\), or \(samples, designs\); got shape \(5,\)$"),
    (np.zeros((0,)), r"^alpha must be a compliance, one per sample \(180\), or \(samples, designs\); got shape \(0,\)$"),
    (np.zeros((5, 2)), r"^alpha must be a compliance, one per sample \(180\), or \(samples, designs\); got shape "
                       r"\(5, 2\)$"),
])
def test_eq9_per_sample_refuses_bad_compliances(alpha, message):
    """eq9_per_sample: kills the compliance checks' mutants (names 17, 21, 22; the bound's constants 30, 32;
    ``np.size(None)`` 24; the messages 36-38, 48, 49; the length check's ``np.ndim(None)``, ``> 1``, ``>= 2``,
    41-43). "per-sample": 1e-3 everywhere but -1e-6 at one sample (well below the round-off bound ~2e-15)."""
    coef = energy.energy_coefficients(TR, _fresh())
    if isinstance(alpha, str) and alpha == "per-sample":
        alpha = np.full(TR.n_samples, 1e-3)
        alpha[7] = -1e-6
    with pytest.raises((TypeError, ValueError), match=message):
        energy.eq9_per_sample(coef, alpha)


def test_eq9_per_sample_refuses_other_arguments_by_name():
    """eq9_per_sample: kills the coef message (3, 4) and the coulomb name (9, 13, 14)."""
    coef = energy.energy_coefficients(TR, _fresh())
    with pytest.raises(TypeError, match=r"^coef must be an EnergyCoefficients, got str$"):
        energy.eq9_per_sample("x", 0.0)
    with pytest.raises(TypeError, match=r"^coulomb must be True or False, got str"):
        energy.eq9_per_sample(coef, 0.0, coulomb="yes")


# --------------------------------------------------------------------------------------- eq9_quadratic_sums
def test_eq9_quadratic_sums_is_the_direct_sum():
    """eq9_quadratic_sums: a₂α² + a₁α + a₀ equals Δt Σ[(γ₁α + γ₂)²/k_m² - P + w(q̇ - τ̇α)²] summed directly at
    three compliances (a quadratic through three points is that quadratic); kills 4, 16, 17, 19, 25, 26, 33-35.
    k_m² and w differ from 1 and from each other so that × and / and the factors 2 and 3 are told apart."""
    g1, g2 = np.array([0.3, -1.2, 2.0, 0.7]), np.array([1.5, 0.4, -0.9, 2.2])
    qd, td = np.array([0.8, -0.3, 1.1, -2.0]), np.array([-5.0, 3.0, 7.0, 1.0])
    p_sum, dt, km2, w = 0.37, 0.01, 0.25, 3.0
    a2, a1, a0 = energy.eq9_quadratic_sums(np.dot, g1, g2, qd, td, p_sum, dt, km2, w)
    for a in (0.0, 0.5, -1.5):
        direct = dt * (np.sum((g1 * a + g2) ** 2) / km2 - p_sum + w * np.sum((qd - td * a) ** 2))
        assert a2 * a**2 + a1 * a + a0 == pytest.approx(direct, rel=1e-12)


# --------------------------------------------------------------------------------- energy_convex with α'
def test_energy_convex_of_a_continuous_spring_keeps_the_slope_term():
    """energy_convex → energy_convex_slope (kills energy_convex 11, 15-22; energy_convex_slope 1-48, 51-60,
    63-69; _shifted 1-6): a two-knot continuous spring whose knots enclose every torque has
    α(τ) = c₀ + (c₁ - c₀)(τ - t₀)/(t₁ - t₀) and α' = (c₁ - c₀)/(t₁ - t₀), written out here."""
    act = _fresh(gear_ratio=41.0)
    t0, t1, c0, c1 = -40.0, 40.0, 0.002, 0.012
    assert t0 < TR.torque_nm.min() and TR.torque_nm.max() < t1  # inside the linear part (asserted, not assumed)
    sp = ContinuousSpring(np.array([t0, t1]), np.array([c0, c1]))
    alpha = c0 + (c1 - c0) * (TR.torque_nm - t0) / (t1 - t0)
    slope = (c1 - c0) / (t1 - t0)
    want = TR.dt_s * float(np.sum(_ref_eq9_per_sample(TR, act, alpha, slope)))
    without = TR.dt_s * float(np.sum(_ref_eq9_per_sample(TR, act, alpha, 0.0)))
    assert abs(want - without) > 1e-4 * abs(want)  # the α' term matters here
    assert energy.energy_convex(TR, act, sp) == pytest.approx(want, rel=REL)
    assert energy.energy_convex_slope(TR, act, sp) == pytest.approx(want, rel=REL)
    # a linear spring has α' = 0 (kills ``if slope is None``, 25)
    assert energy.energy_convex_slope(TR, act, 0.006) == pytest.approx(ref_energy_convex(TR, act, 0.006), rel=REL)


# ---------------------------------------------------------------------------------------- EnergyCoefficients
def _fields(n=4, **kw):
    f = dict(dt_s=0.01, gamma1=np.linspace(-1, 1, n), gamma2=np.linspace(0.5, 2, n), load_velocity=np.ones(n),
             torque_rate=np.full(n, -2.0), load_power_w=np.zeros(n), km2=0.07, abs_weight=0.5, viscous_weight=0.0,
             coulomb_heat_w=0.0)
    f.update(kw)
    return f


@pytest.mark.parametrize("kw", [
    {},  # viscous_weight = 0 and coulomb_heat_w = 0 are allowed (kills ``<= 0`` and ``< 1``, 20, 21, 46, 47)
    {"abs_weight": np.array([0.0, 0.5, 0.25, 0.1]), "coulomb_heat_w": np.array([0.1, 0.2, 0.3, 0.4])},
    {"abs_weight": 2, "viscous_weight": 0.3, "n": 1},
])
def test_energy_coefficients_accepts_valid_fields(kw):
    """EnergyCoefficients: valid scalars and per-sample weights are accepted and kept (kills the mutants that
    refuse them: names and arguments 1-19 and 23-33, 37-40, 49, 50, 52, 54-69, 72-77, 80-82)."""
    c = EnergyCoefficients(**_fields(**kw))
    for k, v in _fields(**kw).items():
        if k != "n":
            assert np.array_equal(getattr(c, k), v)


@pytest.mark.parametrize("kw, error, message", [
    ({"dt_s": 0.0}, ValueError, r"^dt_s must be positive"),
    ({"km2": -1.0}, ValueError, r"^km2 must be positive"),
    ({"viscous_weight": "x"}, TypeError, r"^viscous_weight must be a real number"),
    ({"viscous_weight": -0.5}, ValueError, r"^viscous_weight must be non-negative, got -0\.5$"),
    ({"abs_weight": -0.5}, ValueError, r"^abs_weight must be a non-negative number or per-sample array, got -0\.5$"),
    ({"abs_weight": math.nan}, ValueError, r"^abs_weight must be a non-negative number or per-sample array"),
    ({"abs_weight": np.ones((4, 1))}, ValueError, r"^abs_weight must be a non-negative number or per-sample array"),
    ({"abs_weight": "x"}, ValueError, r"^abs_weight must be a non-negative number or per-sample array"),
    ({"coulomb_heat_w": -1.0}, ValueError, r"^coulomb_heat_w must be a non-negative number or per-sample array"),
    ({"abs_weight": np.ones(3)}, ValueError, r"^abs_weight has 3 values, the trajectory 4 samples$"),
    ({"coulomb_heat_w": np.ones(5)}, ValueError, r"^coulomb_heat_w has 5 values, the trajectory 4 samples$"),
    ({"gamma1": [1.0, 2.0, 3.0, 4.0]}, TypeError, r"^gamma1 must be a 1-D float array, got list$"),
    ({"gamma2": np.ones((4, 1))}, TypeError, r"^gamma2 must be a 1-D float array, got ndarray$"),
    ({"load_velocity": np.arange(4)}, TypeError, r"^load_velocity must be a 1-D float array, got ndarray$"),
    ({"torque_rate": np.ones(3)}, ValueError, r"^torque_rate has 3 samples, the others 4$"),
    ({"load_power_w": np.ones(5)}, ValueError, r"^load_power_w has 5 samples, the others 4$"),
    ({"gamma2": np.array([1.0, math.nan, 1.0, 1.0])}, ValueError, r"^gamma2 must be finite$"),
])
def test_energy_coefficients_refuses_bad_fields(kw, error, message):
    """EnergyCoefficients: each check raises with its own name and message (kills the name, condition and
    message mutants of __post_init__: 1-12 and 14-19 by name, 22, 34-36, 41-45, 48, 51, 53, 70, 71, 78, 79,
    83-88)."""
    with pytest.raises(error, match=message):
        EnergyCoefficients(**_fields(**kw))


# ---------------------------------------------------------------------------------------- approximation_gap
def test_approximation_gap_where_the_motor_rests():
    """approximation_gap: at α = A_q/A_τ the 2 Hz sinusoid's motor rests (sign 0 everywhere), so the cross and
    inertia terms are 0 and sign² - 1 = -1 gives -Δt Σ μ_i²/k_m². Kills ``/ sg`` (48, 72: 0/0), the sign_squared
    key (50, 51) and its ``dt * km2``, ``mu * 2`` and ``mu ** 3`` (54, 57, 58)."""
    tr = LoadTrajectory.sinusoid(2.0)
    act = _fresh(gear_ratio=50.0)
    alpha = 0.04 / 5.0  # the sinusoid's A_q / A_τ
    dq = ref_motor_velocity(tr, act, alpha)
    assert np.max(np.abs(dq)) <= 1e-9 * act.gear_ratio * np.max(np.abs(tr.velocity_rad_per_s))  # at rest: asserted
    gap = energy.approximation_gap(tr, act, alpha)
    mu = ref_coulomb(tr, act)
    assert gap["sign_squared"] == pytest.approx(-tr.dt_s * float(np.sum(mu**2)) / _km2(act), rel=REL)
    assert gap["coulomb_load_cross"] == 0.0
    assert gap["coulomb_inertia"] == 0.0


def test_approximation_gap_where_the_motor_moves():
    """approximation_gap: the cross term -2/(r η k_m²) Δt Σ μ τ_l sign(q̇_m) (kills ``r / η``, 46) and the inertia
    term 2 I_m/k_m² Δt Σ μ q̈_m sign(q̇_m) (kills its keys, 63, 64), with η = 0.81 and a motor that moves at every
    sample (asserted), so sign² = 1."""
    act = _fresh()
    alpha = 0.003
    dq, ddq = ref_motor_velocity(TR, act, alpha), ref_motor_acceleration(TR, act, alpha)
    assert np.min(np.abs(dq)) > 1e-6 * np.max(np.abs(dq))
    mu, sg, km2 = ref_coulomb(TR, act), np.sign(dq), _km2(act)
    gap = energy.approximation_gap(TR, act, alpha)
    cross = -2 / (act.gear_ratio * act.gear_efficiency * km2) * TR.dt_s * float(np.sum(mu * TR.torque_nm * sg))
    inertia = 2 * act.inertia_kg_m2 / km2 * TR.dt_s * float(np.sum(mu * ddq * sg))
    assert gap["coulomb_load_cross"] == pytest.approx(cross, rel=REL)
    assert gap["coulomb_inertia"] == pytest.approx(inertia, rel=REL)
    assert gap["sign_squared"] == 0.0
    total = ref_energy_exact(TR, act, alpha) - ref_energy_convex(TR, act, alpha)
    assert gap["total"] == pytest.approx(total, rel=1e-7)  # a difference of two ~1 J sums: 1e-9 of each


# ------------------------------------------------------------------------------------------- curves, limits
def test_energy_exact_curve_gives_a_resting_motor_no_coulomb_heat():
    """energy_exact_curve: kills the standstill threshold dropped (36). At α = A_q/A_τ eq. 7 is zero up to
    round-off, so eq. 8 is Δt Σ τ_m²/k_m² with τ_m = I_m q̈_m + b_m·0 - τ_l/(r η) (no Coulomb term, sign(0) = 0)."""
    tr = LoadTrajectory.sinusoid(2.0)
    act = _fresh(gear_ratio=50.0, gear_load_coulomb_fraction=0.0)
    alpha = 0.04 / 5.0
    dq = act.gear_ratio * (tr.velocity_rad_per_s - alpha * tr.torque_rate_nm_per_s)
    assert np.count_nonzero(dq) > 0  # round-off: a zero threshold would give these a Coulomb sign
    tau = act.inertia_kg_m2 * ref_motor_acceleration(tr, act, alpha) - tr.torque_nm / (act.gear_ratio *
                                                                                       act.gear_efficiency)
    want = tr.dt_s * float(np.sum(tau**2)) / _km2(act)
    assert energy.energy_exact_curve(tr, act, [alpha])[0] == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize("values, message", [
    ([1e150], r"^compliances_rad_per_nm has a value of magnitude above 1e\+100"),
    ([0.01, -0.002], r"^compliances_rad_per_nm must be non-negative, got min (np\.float64\()?-0\.002\b"),
    (["x"], r"^compliances_rad_per_nm must be an array of real numbers"),
])
def test_the_compliance_grid_is_checked(values, message):
    """_compliance_grid (energy_convex_curve, energy_exact_curve): kills max_abs None or dropped (4, 7), the name
    (8), ``np.any(None)`` (11) and the message (14)."""
    with pytest.raises((TypeError, ValueError), match=message):
        energy.energy_convex_curve(TR, _fresh(), values)


def test_an_open_trajectory_warns_by_name():
    """_warn_if_open / energy_convex: kills the message mutants (energy_convex 6, 9, 10; _warn_if_open 8-10)."""
    open_tr = LoadTrajectory(TR.time_s, TR.position_rad, TR.velocity_rad_per_s, TR.acceleration_rad_per_s2,
                             TR.torque_nm, TR.torque_rate_nm_per_s, TR.torque_accel_nm_per_s2, periodic=False)
    msg = ("energy_convex: the trajectory is not marked periodic; eq. 9 assumes equal initial and final "
           "kinematics and kinetics (Sec. II-B.2)")
    with pytest.warns(UserWarning, match=f"^{re.escape(msg)}$"):
        energy.energy_convex(open_tr, _fresh(), 0.004)


# ---------------------------------------------------------------------------------------- inductive power
def _band_limited_with_a_stray_harmonic(eps):
    """A 1 s cycle whose position and torque are one harmonic (bandwidth K = 1) but whose torque acceleration
    carries eps·sin(5ωt) more (a channel with content beyond the bandwidth, as a noisy log's)."""
    n, w = 240, 2 * np.pi
    t = np.arange(n) / n
    A, B, c = 0.05, 6.0, 0.4
    tr = LoadTrajectory(t, A * np.sin(w * t), A * w * np.cos(w * t), -A * w**2 * np.sin(w * t),
                        B * np.sin(w * t + c), B * w * np.cos(w * t + c),
                        -B * w**2 * np.sin(w * t + c) + eps * np.sin(5 * w * t), periodic=True)
    jerk = -A * w**3 * np.cos(w * t)  # q⃛_l
    tau3 = -B * w**3 * np.cos(w * t + c)  # τ⃛_l of the one-harmonic torque
    return tr, jerk, tau3


def test_inductive_power_differentiates_to_the_bandwidth():
    """inductive_power_w: L i_m di_m/dt with di_m/dt the analytic derivative of the current's in-band part
    (kills the cut-off None or dropped, 36, 39). Frictionless eq. 1: i = [I_m r(q̈ - α τ̈) + b_m r(q̇ - α τ̇)
    - τ/(rη)]/k_t, so di/dt = [I_m r(q⃛ - α τ⃛) + b_m r(q̈ - α τ̈) - τ̇/(rη)]/k_t with τ̈, τ⃛ of the one-harmonic
    torque (the stray harmonic is above the bandwidth and is cut)."""
    eps = 400.0
    tr, jerk, tau3 = _band_limited_with_a_stray_harmonic(eps)
    act = _fresh(gear_ratio=45.0)
    alpha, L = 0.004, 2.0e-4
    r, im, bm, eta, kt = (act.gear_ratio, act.inertia_kg_m2, act.viscous_nm_s_per_rad, act.gear_efficiency,
                          act.torque_constant_nm_per_a)
    ddtau1 = tr.torque_accel_nm_per_s2 - eps * np.sin(5 * 2 * np.pi * tr.time_s)
    i = (im * r * (tr.acceleration_rad_per_s2 - alpha * tr.torque_accel_nm_per_s2)
         + bm * r * (tr.velocity_rad_per_s - alpha * tr.torque_rate_nm_per_s) - tr.torque_nm / (r * eta)) / kt
    di = (im * r * (jerk - alpha * tau3) + bm * r * (tr.acceleration_rad_per_s2 - alpha * ddtau1)
          - tr.torque_rate_nm_per_s / (r * eta)) / kt
    want = L * i * di
    got = energy.inductive_power_w(tr, act, alpha, L)
    # an FFT derivative of one exact harmonic: round-off of order 1e-13 of the largest value
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-10 * np.max(np.abs(want)))
    np.testing.assert_array_equal(energy.inductive_power_w(tr, act, alpha, 0.0), 0.0)  # L = 0 allowed (kills 14)


def test_inductive_power_refuses_by_name():
    """inductive_power_w: kills the name (10) and the open-trajectory message (21)."""
    act = _fresh()
    with pytest.raises(TypeError, match=r"^winding_inductance_h must be a real number"):
        energy.inductive_power_w(TR, act, 0.004, "x")
    open_tr = LoadTrajectory(TR.time_s, TR.position_rad, TR.velocity_rad_per_s, TR.acceleration_rad_per_s2,
                             TR.torque_nm, TR.torque_rate_nm_per_s, TR.torque_accel_nm_per_s2, periodic=False)
    with pytest.raises(ValueError, match=r"^winding_inductance_h needs a periodic trajectory \(di/dt is a spectral "
                                         r"derivative over one cycle\)$"):
        energy.inductive_power_w(open_tr, act, 0.004, 1e-4)


# ------------------------------------------------------------------------------ electrical_energy_per_cycle
T0, DT = 5.0, 0.25  # a start away from 0 and a step exact in binary (the uniformity test sees 0 deviation)


def test_cycle_energies_by_hand():
    """electrical_energy_per_cycle: 10 samples at 4 per cycle (f = 1 Hz) from t₀ = 5 s: two whole cycles,
    E_k = Δt Σ i v over samples 4k … 4k+3; with i = 0 … 9 A and v = 2 V, E₀ = 0.25·2·6 = 3 J and
    E₁ = 0.25·2·22 = 11 J. Kills t + t₀ in dt, the cycle index and the cycle count (63, 86, 101) and ``>=`` in the
    uniformity test (72)."""
    t = T0 + DT * np.arange(10)
    np.testing.assert_allclose(energy.electrical_energy_per_cycle(t, np.arange(10.0), np.full(10, 2.0), 1.0),
                               [3.0, 11.0], rtol=1e-12)


def test_the_shortest_logs_and_cycles_are_accepted():
    """electrical_energy_per_cycle: two samples make one cycle at 1/f = 2Δt (kills min_length 3, 10, 20, 30;
    ``<=`` and ``3 * dt`` in the cycle-length test, 91, 93; ``n_full <= 1`` and ``< 2``, 106, 107)."""
    e = energy.electrical_energy_per_cycle([T0, T0 + DT], [1.0, 3.0], [2.0, 2.0], 1.0 / (2 * DT))
    np.testing.assert_allclose(e, [DT * (2.0 + 6.0)], rtol=1e-12)


@pytest.mark.parametrize("args, message", [
    (([T0], [1.0], [1.0], 1.0), r"^time_s needs at least 2 samples, got 1$"),
    (([T0, T0 + DT], [1.0], [1.0, 1.0], 1.0), r"^current_a needs at least 2 samples, got 1$"),
    (([T0, T0 + DT], [1.0, 1.0], [1.0], 1.0), r"^voltage_v needs at least 2 samples, got 1$"),
    (([T0, T0 + DT], [1.0, 1.0], [1.0, 1.0], 0.0), r"^frequency_hz must be positive"),
    (([0.0, 0.1, 0.2, 0.2, 0.3], [1.0] * 5, [1.0] * 5, 1.0),
     r"^time_s must be strictly increasing; time_s\[2\]=(np\.float64\()?0\.2\)?, time_s\[3\]=(np\.float64\()?0\.2\)?$"),
    (([0.0, 0.1, 0.2, 0.15, 0.3], [1.0] * 5, [1.0] * 5, 1.0),
     r"^time_s must be strictly increasing; time_s\[2\]=(np\.float64\()?0\.2\)?, time_s\[3\]=(np\.float64\()?0\.15\)?$"),
    ((T0 + DT * np.array([0, 1, 2, 3 - 2e-4, 4, 5, 6, 7]), [1.0] * 8, [1.0] * 8, 1.0),
     r"^time_s must be uniformly sampled; step [23] is"),
    ((T0 + DT * np.arange(8), [1.0] * 8, [1.0] * 8, 3.0), r"^frequency_hz=3\.0 gives cycles shorter than two samples"),
    ((T0 + DT * np.arange(3), [1.0] * 3, [1.0] * 3, 1.0), r"^the log \(0\.75 s\) holds no whole cycle at frequency_hz=1\.0$"),
])
def test_cycle_energies_refuse_bad_logs(args, message):
    """electrical_energy_per_cycle: each refusal names its argument and sample (kills min_length dropped 7, 17, 27;
    the names 8, 18, 28, 42; the ordering test 46, 47, 49-59; the uniformity bound 73, 74; the cycle-length test
    89, 90, 94; the no-cycle message 108-113). The uniformity case moves one sample by 2e-4 of a step, twice the
    1e-4 allowed (steps 2 and 3 deviate most, by ±2e-4·Δt less the mean's shift)."""
    with pytest.raises((TypeError, ValueError), match=message):
        energy.electrical_energy_per_cycle(*args)


def test_the_uniformity_message_names_the_worst_step():
    """electrical_energy_per_cycle: kills the index mutants of the uniformity message (75-80): one short step
    (index 3) among equal ones; ``argmax(steps + dt)`` would name step 0. (The message shows numpy's repr,
    ``np.float64(...)``, so the pattern allows it.)"""
    t = T0 + np.concatenate([DT * np.arange(4), DT * np.arange(4, 9) - 0.01])
    with pytest.raises(ValueError, match=r"^time_s must be uniformly sampled; step 3 is (np\.float64\()?0\.24000\d*\)? s, the mean step is "):
        energy.electrical_energy_per_cycle(t, np.ones(9), np.ones(9), 1.0)


def test_a_step_off_by_exactly_the_uniformity_bound_is_accepted():
    """electrical_energy_per_cycle: kills ``>=`` in the uniformity test (72). With Δt = 10 000/2¹⁴ s the bound
    1e-4·Δt rounds to exactly 2⁻¹⁴ s, and steps of 10 001, 9 999 and 10 000 (/2¹⁴ s, all exact in binary)
    deviate by exactly 2⁻¹⁴ s from the mean: at the bound, accepted. One cycle (f = 1/(4Δt)) holds the four
    samples: E = Δt Σ i v = 4Δt. (A tiny f would make ``/ f`` in the cycle count, mutant 99, loop for ever.)"""
    dt = 10000.0 / 2**14
    t = np.array([0.0, 10001.0, 20000.0, 30000.0]) / 2**14
    assert 1e-4 * dt == 2.0**-14  # the bound is exact (asserted, not assumed)
    np.testing.assert_allclose(energy.electrical_energy_per_cycle(t, np.ones(4), np.ones(4), 1 / (4 * dt)),
                               [4 * dt], rtol=1e-12)
