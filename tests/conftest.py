import os
from pathlib import Path

import numpy as np
import pytest

import seadesign as sd

ROOT = Path(__file__).resolve().parents[1]
GAIT_DIR = Path(os.environ.get("SEADESIGN_GAIT_DIR", ROOT.parent / "shared" / "data" / "gait"))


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
    if not GAIT_DIR.is_dir():
        pytest.skip(f"public gait data not found at {GAIT_DIR} (set SEADESIGN_GAIT_DIR)")
    return GAIT_DIR


# Property tests explore new examples locally; in CI they replay a fixed sequence so that a
# red run can be reproduced exactly (the examples still cover the whole strategy space).
from hypothesis import settings as _settings  # noqa: E402

_settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    _settings.load_profile("ci")
