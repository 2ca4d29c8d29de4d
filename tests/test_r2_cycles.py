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
    ref = data.gait("walk_Winter", joint, 70.0, derivatives="published")
    np.testing.assert_array_equal(pub.torque_rate_nm_per_s, ref.torque_rate_nm_per_s)
    assert not np.allclose(pub.torque_rate_nm_per_s, tr.torque_rate_nm_per_s)  # the readings differ


def test_a_transfer_reports_its_boundary_terms_and_a_cycle_has_none():
    act = sd.ActuatorParams.table_i().replace(gear_ratio=20.0)
    sit = cycles.transfer_energies(cycles.task("sitToStand_Roebroeck", "knee"), act, 0.005)
    assert abs(sit["boundary_terms_j"]) > 1e-6  # it does not return to its start
    sine = cycles.transfer_energies(sd.LoadTrajectory.sinusoid(2.0), act, 0.005)
    assert abs(sine["boundary_terms_j"]) <= 1e-9 * abs(sine["energy_exact_j"])  # over a period they vanish


def test_data_gait_reads_each_activity_as_what_it_is_by_default():
    import warnings

    for name, kind in KINDS.items():
        for joint in ("knee", "ankle"):
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # the fit closes a cycle on purpose: no OpenCycleWarning
                got = data.gait(name, joint, 70.0)
            pub = data.gait(name, joint, 70.0, derivatives="published")
            if kind == "cycle":  # the 10-harmonic fit, closed: nothing above harmonic 10 in position or torque
                for x in (got.position_rad, got.torque_nm):
                    c = np.fft.rfft(x)
                    assert np.max(np.abs(c[11:])) <= 1e-9 * np.max(np.abs(c)), (name, joint)
                assert not np.allclose(got.torque_rate_nm_per_s, pub.torque_rate_nm_per_s), (name, joint)
                per = data.gait(name, joint, 70.0, derivatives="periodic")
                np.testing.assert_array_equal(got.torque_rate_nm_per_s, per.torque_rate_nm_per_s)
            else:  # a transfer keeps its published derivatives
                np.testing.assert_array_equal(got.torque_rate_nm_per_s, pub.torque_rate_nm_per_s)
                np.testing.assert_array_equal(got.velocity_rad_per_s, pub.velocity_rad_per_s)
    with pytest.raises(ValueError, match="is a transfer"):
        data.gait("sitToStand_Roebroeck", "knee", derivatives="periodic")
    with pytest.raises(ValueError, match="max_harmonic=12.*transfer"):
        data.gait("sitToStand_Roebroeck", "knee", max_harmonic=12)
    with pytest.raises(ValueError, match="derivatives must be .*got 'fourier'"):
        data.gait("walk_Winter", "knee", derivatives="fourier")
    # a harmonic count of the caller's replaces the 10 of the periodic reading
    six = data.gait("walk_Winter", "knee", max_harmonic=6)
    c = np.fft.rfft(six.torque_nm)
    assert np.max(np.abs(c[7:])) <= 1e-9 * np.max(np.abs(c)) < np.max(np.abs(c[6]))


def test_a_users_file_read_periodically_is_the_packaged_cycles_reading(tmp_path):
    import shutil
    import warnings

    path = data.gait_dir() / "walk_Winter.csv"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no OpenCycleWarning from the periodic reading
        own = data.gait_trajectory(path, "knee", 70.0, derivatives="periodic")
    np.testing.assert_array_equal(own.torque_rate_nm_per_s, data.gait("walk_Winter", "knee", 70.0).torque_rate_nm_per_s)
    # a file of unknown activity keeps its own columns unless asked
    raw = data.gait_trajectory(path, "knee", 70.0)
    np.testing.assert_array_equal(raw.torque_rate_nm_per_s,
                                  data.gait("walk_Winter", "knee", 70.0, derivatives="published").torque_rate_nm_per_s)
    with pytest.raises(ValueError, match="max_harmonic=4 needs derivatives='spectral' or 'periodic'"):
        data.gait_trajectory(path, "knee", 70.0, max_harmonic=4)
    with pytest.raises(ValueError, match="derivatives must be 'published', 'periodic' or 'spectral', got 'x'"):
        data.gait_trajectory(path, "knee", 70.0, derivatives="x")
    # and the atlas's extra_csv reads it the same way
    from seadesign import atlas

    mine = shutil.copy(path, tmp_path / "my_walk.csv")
    loads = atlas.load_tasks(["run_Novacheck"], ["knee"], 70.0, extra_csv=mine)
    np.testing.assert_array_equal(loads[("my_walk", "knee")].torque_rate_nm_per_s, own.torque_rate_nm_per_s)
