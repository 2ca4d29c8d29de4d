import os
from pathlib import Path

import numpy as np
import pytest

import seadesign as sd

ROOT = Path(__file__).resolve().parents[1]


def limits_around(free, fv=None, fu=None, ft=None, fe=None) -> dict:
    """Peak limits at factors of an unconstrained design's own peaks (None: no limit), so that they are often
    active and sometimes infeasible: velocity ``fv``, voltage ``fu``, torque ``ft``, elongation ``fe``."""
    lim = {}
    for key, f, peak in (("max_velocity_rad_per_s", fv, free.peak_velocity_rad_per_s),
                         ("max_voltage_v", fu, free.peak_voltage_v), ("max_torque_nm", ft, free.peak_torque_nm),
                         ("max_elongation_rad", fe, free.peak_elongation_rad)):
        if f is not None:
            lim[key] = f * max(peak, 1e-3)
    return lim


@pytest.fixture
def actuator():
    return sd.ActuatorParams.table_i()


@pytest.fixture
def thermal():
    return sd.ThermalParams.table_i()


@pytest.fixture(params=[1.0, 2.0, 4.0], ids=lambda f: f"{f:g}Hz")
def paper_sinusoid(request):
    return sd.LoadTrajectory.sinusoid(request.param)


def random_periodic(rng, n=256, harmonics=5, period_s=1.0, q_scale=0.3, tau_scale=20.0):
    """A random band-limited periodic load trajectory with spectral derivatives."""
    t = np.arange(n) * period_s / n
    q = np.zeros(n)
    tau = np.zeros(n)
    for k in range(1, harmonics + 1):
        w = 2 * np.pi * k / period_s
        q += rng.normal() * q_scale / k * np.sin(w * t + rng.uniform(0, 2 * np.pi))
        tau += rng.normal() * tau_scale / k * np.sin(w * t + rng.uniform(0, 2 * np.pi))
    return sd.LoadTrajectory.from_samples(t, q, tau, periodic=True)


@pytest.fixture
def gait_dir():
    """The committed public gait data (data/gait); part of every clone, so never skipped."""
    from seadesign.data import gait_dir as _gait_dir

    return _gait_dir()


#: Fourier coefficients of a synthetic knee-like cycle (harmonic, cos, sin): angle [rad] and
#: mass-normalised torque [N·m/kg]. A test fixture only (not measured): its optimum at r = 50 sits
#: on the 15° elongation limit, which the multi-task tests rely on.
SYNTHETIC_KNEE = {
    "angle_mean_rad": 0.36,
    "angle": [(1, -0.20, -0.26), (2, -0.08, 0.06), (3, 0.02, 0.03)],
    "torque_mean_nm_per_kg": 0.02,
    "torque": [(1, -0.10, -0.16), (2, -0.06, 0.05), (3, -0.03, 0.04)],
}


def synthetic_knee_cycle(body_mass_kg=75.0, period_s=1.1, n=300):
    """A periodic, band-limited knee-like cycle with analytic derivatives (test fixture, not data)."""
    t = np.arange(n) * period_s / n
    w = 2 * np.pi / period_s

    def series(mean, coeffs, scale=1.0):
        x, dx, ddx = np.full(n, mean, dtype=float), np.zeros(n), np.zeros(n)
        for k, a, b in coeffs:
            c, s = np.cos(k * w * t), np.sin(k * w * t)
            x += a * c + b * s
            dx += k * w * (-a * s + b * c)
            ddx += -((k * w) ** 2) * (a * c + b * s)
        return scale * x, scale * dx, scale * ddx

    q, dq, ddq = series(SYNTHETIC_KNEE["angle_mean_rad"], SYNTHETIC_KNEE["angle"])
    tau, dtau, ddtau = series(SYNTHETIC_KNEE["torque_mean_nm_per_kg"], SYNTHETIC_KNEE["torque"], body_mass_kg)
    return sd.LoadTrajectory(t, q, dq, ddq, tau, dtau, ddtau, periodic=True, label="synthetic knee cycle (test fixture)")


# Property tests explore new examples locally; in CI they replay a fixed sequence so that a
# red run can be reproduced exactly (the examples still cover the whole strategy space).
from hypothesis import settings as _settings  # noqa: E402

_settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    _settings.load_profile("ci")
