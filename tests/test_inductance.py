"""The inductive voltage L di/dt: a derivative cut at the trajectory's bandwidth, held to central differences."""

import warnings

import numpy as np
import pytest

import seadesign as sd
from seadesign.design import constraint_values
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
