"""The model and energy against a second implementation written here from the paper's formulas.

Nothing below calls the package's kernels to compute an expected value: eqs. 1, 5, 7, 8 and 9 are
written out with numpy from Sec. II of Bolívar-Nieto et al. (IROS 2021), with the gear efficiency
:math:`\\eta` (the motor sees :math:`-\\tau_l/(r\\eta)`) and the load-dependent Coulomb level
:math:`\\mu_i = \\mu_t + c_l|\\tau_{l,i}|/r` of a direction-dependent efficiency. Each test is also the
unit test that kills one of the planted mutants named in its docstring.

Tolerances: the reference and the package evaluate the same sums in a different order, so they agree
to a few ulps of the largest term; ``rel=1e-9`` leaves six orders of margin above that and is eight
orders below the smallest planted error (a 20 % efficiency factor, a sign flip).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

import seadesign as sd
from seadesign import energy, model, parallel, tasks, thermal
from seadesign.friction import identify_friction
from seadesign.thermal import ThermalRunawayError
from seadesign.trajectories import LoadTrajectory

ACT = sd.ActuatorParams.table_i()
THERM = sd.ThermalParams.table_i()
REL = 1e-9


# ----------------------------------------------------------------------- the reference, from the paper
def _harmonic_traj(n=200, seed=0):
    """A periodic load with three harmonics and analytic derivatives (not a pure sinusoid)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / n  # one 1 s cycle
    q = dq = ddq = tau = dtau = ddtau = 0.0
    for k in (1, 2, 3):
        w = 2 * np.pi * k
        a, b, p, c = rng.uniform(0.05, 0.3), rng.uniform(1, 10), rng.uniform(0, 2 * np.pi), rng.uniform(0, 2 * np.pi)
        q = q + a * np.sin(w * t + p)
        dq = dq + a * w * np.cos(w * t + p)
        ddq = ddq - a * w**2 * np.sin(w * t + p)
        tau = tau + b * np.sin(w * t + c)
        dtau = dtau + b * w * np.cos(w * t + c)
        ddtau = ddtau - b * w**2 * np.sin(w * t + c)
    return LoadTrajectory(t, q, dq, ddq, tau, dtau, ddtau, periodic=True, label="3 harmonics")


def ref_motor_velocity(tr, act, alpha):
    """Eq. 7 (linear spring): q̇_m = r (q̇_l − α τ̇_l)."""
    return act.gear_ratio * (tr.velocity_rad_per_s - alpha * tr.torque_rate_nm_per_s)


def ref_motor_acceleration(tr, act, alpha):
    return act.gear_ratio * (tr.acceleration_rad_per_s2 - alpha * tr.torque_accel_nm_per_s2)


def ref_coulomb(tr, act):
    return act.coulomb_nm + act.gear_load_coulomb_fraction * np.abs(tr.torque_nm) / act.gear_ratio


def ref_torque(tr, act, alpha):
    """Eq. 1: τ_m = I_m q̈_m + b_m q̇_m + μ sign(q̇_m) − τ_l/(r η)."""
    dq, ddq = ref_motor_velocity(tr, act, alpha), ref_motor_acceleration(tr, act, alpha)
    return (act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + ref_coulomb(tr, act) * np.sign(dq)
            - tr.torque_nm / (act.gear_ratio * act.gear_efficiency))


def ref_voltage(tr, act, alpha):
    """Eq. 5: v = R_m τ_m / k_t + k_t q̇_m."""
    kt, rm = act.torque_constant_nm_per_a, act.resistance_ohm
    return rm * ref_torque(tr, act, alpha) / kt + kt * ref_motor_velocity(tr, act, alpha)


def ref_energy_exact(tr, act, alpha):
    """Eq. 8: E = Δt Σ (τ_m²/k_m² + τ_m q̇_m), k_m² = k_t²/R_m."""
    km2 = act.torque_constant_nm_per_a**2 / act.resistance_ohm
    tau_m, dq = ref_torque(tr, act, alpha), ref_motor_velocity(tr, act, alpha)
    return tr.dt_s * float(np.sum(tau_m**2 / km2 + tau_m * dq))


def ref_energy_convex(tr, act, alpha):
    """Eq. 9: eq. 8 without the terms that vanish on a cycle, sign² = 1.

    Δt Σ [(I_m q̈_m + b_m q̇_m − τ_l/(rη))²/k_m² + μ²/k_m² − τ_l q̇_l/η
          + (μ r + 2 b_m μ r/k_m²)|x| + b_m r² x²],  x = q̇_l − α τ̇_l.
    """
    r, im, bm, eta = act.gear_ratio, act.inertia_kg_m2, act.viscous_nm_s_per_rad, act.gear_efficiency
    km2 = act.torque_constant_nm_per_a**2 / act.resistance_ohm
    mu = ref_coulomb(tr, act)
    x = tr.velocity_rad_per_s - alpha * tr.torque_rate_nm_per_s
    free = im * ref_motor_acceleration(tr, act, alpha) + bm * r * x - tr.torque_nm / (r * eta)
    per = (free**2 / km2 + mu**2 / km2 - tr.torque_nm * tr.velocity_rad_per_s / eta
           + (mu * r + 2 * bm * mu * r / km2) * np.abs(x) + bm * r**2 * x**2)
    return tr.dt_s * float(np.sum(per))


ACTUATORS = {
    "table I": ACT,
    "eta 0.8": ACT.with_gear_efficiency(0.8),
    "eta 0.7 direction-dependent": ACT.with_gear_efficiency(0.7, direction_dependent=True),
    "r 20, no Coulomb": ACT.replace(gear_ratio=20.0, coulomb_nm=0.0),
}
TRAJS = {"sinusoid 2 Hz": LoadTrajectory.sinusoid(2.0), "3 harmonics": _harmonic_traj()}
ALPHAS = [0.0, 0.003, 0.011]


def _moving(tr, act, alpha):
    """The reference uses np.sign: the motor must be clearly off zero at every sample (asserted, not assumed)."""
    dq = ref_motor_velocity(tr, act, alpha)
    assert np.min(np.abs(dq)) > 1e-6 * np.max(np.abs(dq)), "a sample at rest: pick another compliance"


# ----------------------------------------------------------------------- eqs. 1, 5, 7, 8, 9
@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("tname", TRAJS)
@pytest.mark.parametrize("aname", ACTUATORS)
def test_eq9_against_the_reference(aname, tname, alpha):
    """Kills: 1/η dropped from eq. 9's load-power term (energy.py)."""
    tr, act = TRAJS[tname], ACTUATORS[aname]
    assert energy.energy_convex(tr, act, alpha) == pytest.approx(ref_energy_convex(tr, act, alpha), rel=REL)
    grid = energy.energy_convex_curve(tr, act, [alpha])[0]
    assert grid == pytest.approx(ref_energy_convex(tr, act, alpha), rel=REL)


@pytest.mark.parametrize("alpha", [0.003, 0.011])
@pytest.mark.parametrize("tname", TRAJS)
@pytest.mark.parametrize("aname", ACTUATORS)
def test_eqs_1_5_7_8_against_the_reference(aname, tname, alpha):
    tr, act = TRAJS[tname], ACTUATORS[aname]
    _moving(tr, act, alpha)
    np.testing.assert_allclose(model.motor_velocity_rad_per_s(tr, act, alpha), ref_motor_velocity(tr, act, alpha),
                               rtol=REL, atol=1e-12)
    np.testing.assert_allclose(model.motor_torque_nm(tr, act, alpha), ref_torque(tr, act, alpha), rtol=REL,
                               atol=1e-12)
    np.testing.assert_allclose(model.supply_voltage_v(tr, act, alpha), ref_voltage(tr, act, alpha), rtol=REL,
                               atol=1e-9)
    assert energy.energy_exact(tr, act, alpha) == pytest.approx(ref_energy_exact(tr, act, alpha), rel=REL)
    assert energy.energy_exact_curve(tr, act, [alpha])[0] == pytest.approx(ref_energy_exact(tr, act, alpha), rel=REL)


def test_coulomb_sign_convention_where_the_motor_moves():
    """Eq. 1 adds μ sign(q̇_m) to the torque the motor must make (the package's sign convention).

    Run where the motor moves (α = 0.003 on the 2 Hz sinusoid; at the optimum 0.008 it is at rest and
    either sign passes). A flipped sign changes every torque sample by 2μ and eq. 8 far above REL.
    """
    tr, act, alpha = TRAJS["sinusoid 2 Hz"], ACT, 0.003
    _moving(tr, act, alpha)
    tau = model.motor_torque_nm(tr, act, alpha)
    tau_nf = model.motor_torque_nm(tr, act, alpha, friction=False)
    np.testing.assert_allclose(tau - tau_nf, act.coulomb_nm * np.sign(ref_motor_velocity(tr, act, alpha)), rtol=1e-12,
                               atol=1e-12)
    mc = tasks.monte_carlo(alpha, tr, act, draws=3)
    np.testing.assert_allclose(mc.energy_j, ref_energy_exact(tr, act, alpha), rtol=REL)


# ----------------------------------------------------------------------- Monte Carlo: cadence scaling
def test_monte_carlo_energy_scales_with_the_cycle_time():
    """Kills: the cycle-time scale dropped from dt in the Monte Carlo energy (tasks.py).

    A draw that stretches the cycle by s divides velocities by s, accelerations and torque
    accelerations by s², torque rates by s, and lasts s times longer. s is read back from the draw's peak
    motor velocity (nominal peak / s), so the check does not depend on the order of the draws.
    """
    tr, act, alpha = TRAJS["3 harmonics"], ACT, 0.004
    mc = tasks.monte_carlo(alpha, tr, act, draws=12, seed=3, speed_tolerance=0.3)
    v0 = np.max(np.abs(ref_motor_velocity(tr, act, alpha)))
    s_draw = v0 / mc.peak_velocity_rad_per_s
    assert np.ptp(s_draw) > 0.1  # the draws do stretch the cycle
    for s, e in zip(s_draw, mc.energy_j):
        st = LoadTrajectory(tr.time_s * s, tr.position_rad, tr.velocity_rad_per_s / s, tr.acceleration_rad_per_s2 / s**2,
                            tr.torque_nm, tr.torque_rate_nm_per_s / s, tr.torque_accel_nm_per_s2 / s**2, periodic=True)
        assert e == pytest.approx(ref_energy_exact(st, act, alpha), rel=1e-8)  # s itself is read back to ~1e-15


# ----------------------------------------------------------------------- the parallel spring
@pytest.mark.parametrize("k", [0.0, 40.0, 172.374, -15.0])
def test_parallel_series_path_against_the_reference(k):
    """Kills: the series path's torque rate τ̇_l − k q̇_l written τ̇_l + k q̇_l (parallel.py)."""
    tr = TRAJS["3 harmonics"]
    sp = parallel.series_path_trajectory(tr, k)
    np.testing.assert_allclose(sp.torque_nm, tr.torque_nm - k * tr.position_rad, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(sp.torque_rate_nm_per_s, tr.torque_rate_nm_per_s - k * tr.velocity_rad_per_s,
                               rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(sp.torque_accel_nm_per_s2, tr.torque_accel_nm_per_s2 - k * tr.acceleration_rad_per_s2,
                               rtol=1e-14, atol=1e-10)
    # and the energy a user sees: eq. 9 of the series path, by the reference
    ref = LoadTrajectory(tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2,
                         tr.torque_nm - k * tr.position_rad, tr.torque_rate_nm_per_s - k * tr.velocity_rad_per_s,
                         tr.torque_accel_nm_per_s2 - k * tr.acceleration_rad_per_s2, periodic=True)
    assert energy.energy_convex(sp, ACT, 0.004) == pytest.approx(ref_energy_convex(ref, ACT, 0.004), rel=REL)


# ----------------------------------------------------------------------- the thermal network
def _ref_thermal(t, i, act, th):
    """Eq. 6 by the matrix exponential of the augmented 3x3 system, one held current per interval."""
    xw = xh = 0.0
    out = [(xw, xh)]
    for k in range(len(t) - 1):
        u, h = i[k] ** 2, t[k + 1] - t[k]
        a = np.array([[(u * act.resistance_ohm * th.copper_coefficient_per_k - 1 / th.r_wh_k_per_w) / th.c_wa_j_per_k,
                       1 / (th.r_wh_k_per_w * th.c_wa_j_per_k), u * act.resistance_ohm / th.c_wa_j_per_k],
                      [1 / (th.r_wh_k_per_w * th.c_ha_j_per_k),
                       -(1 / th.r_wh_k_per_w + 1 / th.r_ha_k_per_w) / th.c_ha_j_per_k, 0.0],
                      [0.0, 0.0, 0.0]])
        xw, xh, _ = expm(a * h) @ np.array([xw, xh, 1.0])
        out.append((xw, xh))
    return np.array(out)


def test_thermal_against_the_matrix_exponential():
    """Kills: ThermalResult.resistance_ohm computed from the housing rise (thermal.py)."""
    t = np.array([0.0, 5.0, 30.0, 200.0, 900.0, 3600.0])
    i = np.array([6.0, 2.0, 8.0, 0.0, 5.0, 5.0])
    res = thermal.winding_temperature(t, i, ACT, THERM)
    ref = _ref_thermal(t, i, ACT, THERM)
    ta = THERM.ambient_temperature_c
    np.testing.assert_allclose(res.winding_c - ta, ref[:, 0], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(res.housing_c - ta, ref[:, 1], rtol=1e-9, atol=1e-9)
    # R_m(T_w) = R_m@a (1 + α_Cu (T_w − T_a)): the *winding's* rise, which is well above the housing's here
    assert np.max(ref[:, 0] - ref[:, 1]) > 5.0
    np.testing.assert_allclose(res.resistance_ohm,
                               ACT.resistance_ohm * (1 + THERM.copper_coefficient_per_k * ref[:, 0]), rtol=1e-9)


def test_steady_state_against_the_closed_form():
    i = 3.0
    g = i**2 * ACT.resistance_ohm * (THERM.r_wh_k_per_w + THERM.r_ha_k_per_w)
    rise = g / (1 - THERM.copper_coefficient_per_k * g)
    tw, _ = thermal.steady_state_temperature(i, ACT, THERM)
    assert tw - THERM.ambient_temperature_c == pytest.approx(rise, rel=1e-12)
    long = thermal.winding_temperature_constant_current(i, 1e7, ACT, THERM, n_points=3)
    assert long.winding_c[-1] - THERM.ambient_temperature_c == pytest.approx(rise, rel=1e-9)


# ----------------------------------------------------------------------- friction identification
def test_friction_fit_standard_errors_match_the_noise():
    """Kills: the covariance without its division by the degrees of freedom (friction.py).

    With white noise of known σ the standard error of a least-squares coefficient is
    σ sqrt((XᵀX)⁻¹)_jj. The fit estimates σ from the residuals (n − 2 degrees of freedom), which for
    n = 3000 is within 4/sqrt(2n) = 5 % of the true σ at four standard deviations; without the division
    the standard errors are sqrt(n − 2) = 55 times too large.
    """
    rng = np.random.default_rng(1)
    t = np.arange(3000) / 300
    v = 20 * np.sin(2 * np.pi * t)
    tau_s = 5 * np.sin(2 * np.pi * t + 0.3)
    sigma = 0.004
    y = tau_s / 50 - 0.036 * np.sign(v) - 3.4e-3 * v + rng.normal(0, sigma, t.size)
    fit = identify_friction(y, tau_s, v, 50)
    x = np.column_stack([-np.sign(v), -v])
    want = sigma * np.sqrt(np.diag(np.linalg.inv(x.T @ x)))
    assert fit.coulomb_std_nm == pytest.approx(want[0], rel=0.05)
    assert fit.viscous_std_nm_s_per_rad == pytest.approx(want[1], rel=0.05)
    assert math.isclose(fit.coulomb_nm, 0.036, abs_tol=4 * want[0])


# ----------------------------------------------------------------------- thermal: survivors of `make mutation`
def test_runaway_current_closed_form():
    """i_run = 1/sqrt(alpha_Cu R_m@a (R_wh + R_ha)); infinite without a copper coefficient."""
    g = THERM.copper_coefficient_per_k * ACT.resistance_ohm * (THERM.r_wh_k_per_w + THERM.r_ha_k_per_w)
    assert thermal.runaway_current_a(ACT, THERM) == pytest.approx(1 / math.sqrt(g), rel=1e-14)
    assert thermal.runaway_current_a(ACT, THERM.replace(copper_coefficient_per_k=0.0)) == math.inf


def test_thermal_initial_temperatures_against_the_reference():
    """Initial temperatures enter as the initial rise; the first sample is the initial state itself."""
    t = np.array([0.0, 10.0, 100.0, 1000.0])
    i = np.array([4.0, 4.0, 1.0, 1.0])
    ta = THERM.ambient_temperature_c
    res = thermal.winding_temperature(t, i, ACT, THERM, initial_winding_c=80.0, initial_housing_c=50.0)
    assert (res.winding_c[0], res.housing_c[0]) == (80.0, 50.0)
    x = np.array([80.0 - ta, 50.0 - ta])
    for k in range(3):  # the augmented matrix exponential from the initial rise
        u, h = i[k] ** 2, t[k + 1] - t[k]
        a = np.array([[(u * ACT.resistance_ohm * THERM.copper_coefficient_per_k - 1 / THERM.r_wh_k_per_w)
                       / THERM.c_wa_j_per_k, 1 / (THERM.r_wh_k_per_w * THERM.c_wa_j_per_k),
                       u * ACT.resistance_ohm / THERM.c_wa_j_per_k],
                      [1 / (THERM.r_wh_k_per_w * THERM.c_ha_j_per_k),
                       -(1 / THERM.r_wh_k_per_w + 1 / THERM.r_ha_k_per_w) / THERM.c_ha_j_per_k, 0.0], [0, 0, 0]])
        x = (expm(a * h) @ np.r_[x, 1.0])[:2]
        assert res.winding_c[k + 1] - ta == pytest.approx(x[0], rel=1e-9)
        assert res.housing_c[k + 1] - ta == pytest.approx(x[1], rel=1e-9)


def test_thermal_tiny_steps_against_the_reference():
    """Steps with |lambda h| < 1e-8 take the series branch of (e^{lambda h} - 1)/lambda: still exact."""
    t = np.arange(6) * 1e-7
    i = np.full(6, 8.0)
    res = thermal.winding_temperature(t, i, ACT, THERM)
    ref = _ref_thermal(t, i, ACT, THERM)
    assert ref[-1, 0] > 0  # the winding does heat over the steps
    # 1e-7: the eigenvector form V e^{Λh} V^{-1} loses ~cond(V) eps (1e-8 relative measured) on a rise of 5e-8 K;
    # a wrong series term (2 + λh/2 for 1 + λh/2) is a factor 2, the λh/2 term itself is 1e-8 of the rise
    np.testing.assert_allclose(res.winding_c - THERM.ambient_temperature_c, ref[:, 0], rtol=1e-7, atol=1e-18)


def test_thermal_ceiling_is_the_winding_temperature():
    """Runaway is declared when the *winding* passes MODEL_CEILING_C (absolute, not a rise), not before."""
    i = 1.2 * thermal.runaway_current_a(ACT, THERM)
    t = np.linspace(0.0, 20000.0, 2001)
    with pytest.raises(ThermalRunawayError):
        thermal.winding_temperature(t, np.full(t.size, i), ACT, THERM)
    # just below the ceiling: accepted, and the housing (cooler) never triggers it
    hot = thermal.winding_temperature(t[:2], [0.0, 0.0], ACT, THERM, initial_winding_c=thermal.MODEL_CEILING_C - 1,
                                      initial_housing_c=thermal.MODEL_CEILING_C - 1)
    assert hot.winding_c[-1] < thermal.MODEL_CEILING_C
    for bad in (thermal.ABSOLUTE_ZERO_C - 1, thermal.MODEL_CEILING_C + 1):
        with pytest.raises(ValueError, match="initial_winding_c"):
            thermal.winding_temperature([0.0, 1.0], [0.0, 0.0], ACT, THERM, initial_winding_c=bad)
    with pytest.raises(ValueError, match="time_s"):
        thermal.winding_temperature([0.0, 1.0, 1.0], [0.0, 0.0, 0.0], ACT, THERM)
    one = thermal.winding_temperature([0.0], [3.0], ACT, THERM)  # one sample: the initial state
    assert one.winding_c.tolist() == [THERM.ambient_temperature_c]


def test_constant_current_trace_starts_at_zero_and_matches_the_reference():
    res = thermal.winding_temperature_constant_current(5.0, 600.0, ACT, THERM, n_points=4)
    np.testing.assert_allclose(res.time_s, [0.0, 200.0, 400.0, 600.0], rtol=0, atol=0)
    ref = _ref_thermal(res.time_s, np.full(4, 5.0), ACT, THERM)
    np.testing.assert_allclose(res.winding_c - THERM.ambient_temperature_c, ref[:, 0], rtol=1e-9)


def test_steady_state_above_the_ceiling_is_runaway_by_name():
    """A steady state that exists (denominator > 0) but lies above MODEL_CEILING_C is runaway too."""
    th = THERM.replace(copper_coefficient_per_k=1e-6)  # almost no runaway current limit
    i = 40.0
    g = i**2 * ACT.resistance_ohm * (th.r_wh_k_per_w + th.r_ha_k_per_w)
    assert 1 - th.copper_coefficient_per_k * g > 0 and th.ambient_temperature_c + g > thermal.MODEL_CEILING_C
    with pytest.raises(ThermalRunawayError, match="current_a=40.0"):
        thermal.steady_state_temperature(i, ACT, th)
    with pytest.raises(ValueError, match="current_a"):
        thermal.steady_state_temperature(-1.0, ACT, th)


def test_parallel_series_path_keeps_the_trajectory_metadata_and_a_still_joint():
    """Survivors of `make mutation` on parallel.py: the series path keeps periodic and label; a joint at rest
    (every k_p gives the same energy) returns the lower bound of the search."""
    tr = _harmonic_traj()
    open_tr = LoadTrajectory(tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2,
                             tr.torque_nm, tr.torque_rate_nm_per_s, tr.torque_accel_nm_per_s2, periodic=False,
                             label="open log")
    sp = parallel.series_path_trajectory(open_tr, 30.0)
    assert sp.periodic is False and sp.label == "open log"
    n = 64
    z = np.zeros(n)
    still = LoadTrajectory(np.arange(n) / n, z, z, z, 3 * np.sin(2 * np.pi * np.arange(n) / n), z, z, periodic=True)
    assert parallel.optimal_parallel_stiffness(still, ACT, 0.0) == 0.0
    assert parallel.optimal_parallel_stiffness(still, ACT, 0.0, bounds_nm_per_rad=(5.0, None)) == 5.0
