"""A cycle read as a cycle, a transfer as a transfer (seadesign.cycles)."""

from __future__ import annotations

import numpy as np
import pytest

import seadesign as sd
from seadesign import cycles, data

KINDS = {"walk_Winter": "cycle", "run_Novacheck": "cycle", "stairAscent_Riener": "cycle",
         "stairDescent_Riener": "cycle", "sitToStand_Roebroeck": "transfer"}


def test_every_packaged_activity_has_its_kind():
    assert {n: cycles.activity_kind(n) for n in data.gait_names()} == KINDS
    with pytest.raises(ValueError, match="unknown gait trajectory 'nope'"):
        cycles.activity_kind("nope")


def test_default_reading_is_periodic_for_cycles_and_published_for_transfers():
    for name, kind in KINDS.items():
        opts = cycles.reading_options(name)
        assert opts == ({"derivatives": "spectral", "max_harmonic": 10} if kind == "cycle"
                        else {"derivatives": "published"}), name
        assert cycles.reading_options(name, "published") == {"derivatives": "published"}
    with pytest.raises(ValueError, match="is a transfer"):
        cycles.reading_options("sitToStand_Roebroeck", "periodic")
    with pytest.raises(ValueError, match="reading must be"):
        cycles.reading_options("walk_Winter", "fourier")


@pytest.mark.parametrize("joint", ["knee", "ankle"])
def test_the_periodic_reading_is_a_ten_harmonic_closed_cycle(joint):
    tr = cycles.task("walk_Winter", joint, 70.0)
    n = tr.torque_nm.size
    for x in (tr.position_rad, tr.torque_nm):
        c = np.fft.rfft(x)
        assert np.max(np.abs(c[11:])) <= 1e-9 * np.max(np.abs(c))  # nothing above harmonic 10
    # its derivatives are those of the fit, by numpy's FFT here: d/dt of harmonic k is i·2πk/T
    T = n * tr.dt_s
    k = np.arange(n // 2 + 1)
    d = np.fft.irfft(1j * 2 * np.pi * k / T * np.fft.rfft(tr.torque_nm), n)
    np.testing.assert_allclose(tr.torque_rate_nm_per_s, d, rtol=0, atol=1e-9 * np.max(np.abs(d)))
    # and one argument away, the published derivatives as data.gait gives them
    pub = cycles.task("walk_Winter", joint, 70.0, reading="published")
    ref = data.gait("walk_Winter", joint, 70.0)
    np.testing.assert_array_equal(pub.torque_rate_nm_per_s, ref.torque_rate_nm_per_s)
    assert not np.allclose(pub.torque_rate_nm_per_s, tr.torque_rate_nm_per_s)  # the readings differ


def test_a_transfer_reports_its_boundary_terms_and_a_cycle_has_none():
    act = sd.ActuatorParams.table_i().replace(gear_ratio=20.0)
    sit = cycles.transfer_energies(cycles.task("sitToStand_Roebroeck", "knee"), act, 0.005)
    assert abs(sit["boundary_terms_j"]) > 1e-6  # it does not return to its start
    sine = cycles.transfer_energies(sd.LoadTrajectory.sinusoid(2.0), act, 0.005)
    assert abs(sine["boundary_terms_j"]) <= 1e-9 * abs(sine["energy_exact_j"])  # over a period they vanish
