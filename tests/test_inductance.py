"""The inductive voltage L di/dt: a derivative cut at the trajectory's bandwidth, held to central differences."""

import warnings

import numpy as np
import pytest

import seadesign as sd
from seadesign.design import constraint_values, design_spring
from seadesign.design.drive_limits import bandwidth_harmonic, spectral_derivative
from seadesign.model import motor_current_a, supply_voltage_v


def central_voltage(traj, act, alpha, inductance_h):
    """Peak |v + L di/dt| with di/dt by periodic central differences in time (friction neglected)."""
    i = motor_current_a(traj, act, alpha, friction=False)
    di = (np.roll(i, -1) - np.roll(i, 1)) / (2.0 * traj.dt_s)
    return float(np.max(np.abs(supply_voltage_v(traj, act, alpha, friction=False) + inductance_h * di)))


def test_sinusoid_is_band_limited_and_matches_central_differences():
    traj, act = sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i()
    assert bandwidth_harmonic(traj) == 1
    v = constraint_values(0.004, traj, act, max_voltage_v=1e3, winding_inductance_h=5e-3)["max_voltage_v (with L di/dt)"][0]
    # central differences err by (ωΔt)²/6 on a sinusoid: far below 1e-3 at the sinusoid's sampling
    assert v == pytest.approx(central_voltage(traj, act, 0.004, 5e-3), rel=1e-3)


def test_gait_log_derivative_cut_at_its_bandwidth_agrees_with_central_differences():
    from seadesign import data

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        traj = data.gait("walk_Winter", joint="ankle", body_mass_kg=80, derivatives="spectral")
    act = sd.ActuatorParams.table_i().replace(gear_ratio=300)
    k = bandwidth_harmonic(traj)
    assert 10 <= k < traj.n_samples // 2  # a cut inside the spectrum, above the gait's main harmonics
    L, a = 4.29e-3, 2.5e-3
    cut = constraint_values(a, traj, act, max_voltage_v=1e3, winding_inductance_h=L)["max_voltage_v (with L di/dt)"][0]
    central = central_voltage(traj, act, a, L)
    assert cut == pytest.approx(central, rel=0.01)
    # the derivative over every harmonic to Nyquist amplifies the log's noise floor: it is off by more
    i = motor_current_a(traj, act, a, friction=False)
    full = float(np.max(np.abs(supply_voltage_v(traj, act, a, friction=False)
                               + L * spectral_derivative(i, traj.dt_s))))
    assert abs(full - central) > 0.01 * central


# ---------------------------------------------------------------- the energy without regeneration, with L i di/dt
def central_no_regen(traj, act, alpha, inductance_h):
    """dt·Σ max(i v_s + L i di/dt, 0), di/dt by periodic central differences, from numpy alone."""
    i0 = motor_current_a(traj, act, alpha, friction=False)
    di = (np.roll(i0, -1) - np.roll(i0, 1)) / (2.0 * traj.dt_s)
    i = motor_current_a(traj, act, alpha, friction=True)
    v_s = supply_voltage_v(traj, act, alpha, friction=True)
    return traj.dt_s * float(np.sum(np.maximum(i * v_s + inductance_h * i0 * di, 0.0)))


@pytest.mark.parametrize("alpha", [0.0, 0.002, 0.006])
def test_energy_no_regen_with_inductance_matches_central_differences(alpha):
    from seadesign.energy import energy_no_regen

    traj, act = sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i()
    L = 20e-3  # large, so that the inductive term moves the no-regeneration energy visibly
    with_l, without = energy_no_regen(traj, act, alpha, winding_inductance_h=L), energy_no_regen(traj, act, alpha)
    assert with_l == pytest.approx(central_no_regen(traj, act, alpha, L), rel=1e-3)
    assert without == pytest.approx(central_no_regen(traj, act, alpha, 0.0), rel=1e-9)
    assert abs(with_l - without) > 1e-3 * without  # the term is not negligible here: the comparison can fail


def test_inductive_power_returns_over_a_cycle_and_leaves_eq8_alone():
    from seadesign.energy import energy_exact, inductive_power_w

    traj, act = sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i()
    p = inductive_power_w(traj, act, 0.004, 20e-3)
    assert np.max(np.abs(p)) > 1e-3  # not identically zero
    assert abs(traj.dt_s * p.sum()) <= 1e-12 * traj.dt_s * np.abs(p).sum()  # the inductance stores and returns
    d = design_spring(traj, act, max_voltage_v=1e3, winding_inductance_h=20e-3)
    from seadesign.energy import energy_no_regen

    a = d.spring.compliance_rad_per_nm
    assert d.energy_exact_j == pytest.approx(energy_exact(traj, act, a), rel=1e-12)
    assert d.energy_no_regen_j == pytest.approx(energy_no_regen(traj, act, a, winding_inductance_h=20e-3), rel=1e-12)
    plain = design_spring(traj, act, max_voltage_v=1e3)
    assert plain.energy_no_regen_j == pytest.approx(energy_no_regen(traj, act, plain.spring.compliance_rad_per_nm),
                                                    rel=1e-12)


@pytest.mark.parametrize("bad", [-1e-3, float("nan"), float("inf")])
def test_inductive_power_refuses_a_bad_inductance_by_name(bad):
    from seadesign.energy import energy_no_regen

    with pytest.raises(ValueError, match="winding_inductance_h"):
        energy_no_regen(sd.LoadTrajectory.sinusoid(2.0), sd.ActuatorParams.table_i(), 0.004, winding_inductance_h=bad)


def test_inductive_power_refuses_an_open_trajectory():
    from seadesign.energy import inductive_power_w

    tr = sd.LoadTrajectory.sinusoid(2.0)
    open_ = sd.LoadTrajectory(tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2,
                              tr.torque_nm, tr.torque_rate_nm_per_s, tr.torque_accel_nm_per_s2, periodic=False)
    with pytest.raises(ValueError, match="periodic"):
        inductive_power_w(open_, sd.ActuatorParams.table_i(), 0.004, 1e-3)
