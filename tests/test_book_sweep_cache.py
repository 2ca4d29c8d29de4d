"""The virtual-spring sweep is simulated once and read back bit for bit; other inputs or other code simulate again."""

import numpy as np
import pandas as pd
import pytest

from seadesign import testbed
from seadesign.book import reproduction
from seadesign.book.pages import BookSetup
from seadesign.parameters import ActuatorParams

SWEEP = (4.0, 6.0, 9.0, 2)  # frequency [Hz], ends [mrad/(N·m)], points: two short virtual trials


@pytest.fixture
def setup(monkeypatch):
    # other files of the package may change while the test runs (a shared tree): the digest is pinned here
    # and tested on its own below
    monkeypatch.setattr(reproduction, "_code_digest", lambda: "pinned")
    config = testbed.BenchConfig(cycles=2, sim_rate_hz=6000.0)  # short, cheap trials
    return BookSetup(manifest={"config": config.to_dict()}, synthetic=True)


@pytest.fixture
def calls(monkeypatch):
    """Counts the simulations (bench_compliance_sweep runs) behind virtual_sweep."""
    n = [0]
    real = reproduction.bench_compliance_sweep

    def counted(*a, **k):
        n[0] += 1
        return real(*a, **k)

    monkeypatch.setattr(reproduction, "bench_compliance_sweep", counted)
    return n


def test_sweep_is_simulated_once_and_read_back_exactly(setup, calls, tmp_path, monkeypatch):
    monkeypatch.setenv("SEADESIGN_CACHE_DIR", str(tmp_path))
    act = ActuatorParams.table_i()
    first = reproduction.virtual_sweep(setup, act, *SWEEP)
    again = reproduction.virtual_sweep(setup, act, *SWEEP)
    assert calls[0] == 1
    assert len(list(tmp_path.glob("virtual_sweep-*.json"))) == 1
    pd.testing.assert_frame_equal(again, first, check_exact=True)
    # an independent run of the simulator, without the cache
    direct = reproduction.bench_compliance_sweep(setup.bench_config(), act, SWEEP[0], 1e-3 * np.linspace(6.0, 9.0, 2))
    pd.testing.assert_frame_equal(first.drop(columns="frequency_hz"), direct, check_exact=True)
    assert (first.frequency_hz == SWEEP[0]).all()


def test_other_inputs_or_code_simulate_again(setup, calls, tmp_path, monkeypatch):
    monkeypatch.setenv("SEADESIGN_CACHE_DIR", str(tmp_path))
    act = ActuatorParams.table_i()
    base = reproduction.virtual_sweep(setup, act, *SWEEP)
    other = reproduction.virtual_sweep(setup, act.replace(coulomb_nm=0.0), *SWEEP)
    assert calls[0] == 2
    assert not other.equals(base)
    reproduction.virtual_sweep(setup, act, 4.0, 6.0, 8.0, 2)  # other ends
    assert calls[0] == 3
    monkeypatch.setattr(reproduction, "_code_digest", lambda: "changed code")
    reproduction.virtual_sweep(setup, act, *SWEEP)
    assert calls[0] == 4


def test_a_damaged_file_is_simulated_again_and_the_cache_can_be_off(setup, calls, tmp_path, monkeypatch):
    monkeypatch.setenv("SEADESIGN_CACHE_DIR", str(tmp_path))
    act = ActuatorParams.table_i()
    base = reproduction.virtual_sweep(setup, act, *SWEEP)
    (f,) = tmp_path.glob("virtual_sweep-*.json")
    f.write_text('{"key": "trunc')
    pd.testing.assert_frame_equal(reproduction.virtual_sweep(setup, act, *SWEEP), base, check_exact=True)
    assert calls[0] == 2
    monkeypatch.setenv("SEADESIGN_CACHE_DIR", "")
    assert reproduction.sweep_cache_dir() is None
    reproduction.virtual_sweep(setup, act, *SWEEP)
    reproduction.virtual_sweep(setup, act, *SWEEP)
    assert calls[0] == 4


def test_checkout_cache_lives_under_the_build(monkeypatch):
    monkeypatch.delenv("SEADESIGN_CACHE_DIR", raising=False)
    d = reproduction.sweep_cache_dir()
    assert d is not None and d.parts[-2:] == ("_build", ".cache")
    assert (d.parents[1] / "_config.yml").is_file()


def test_the_code_digest_follows_every_source_file(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    before = reproduction._code_digest(pkg)
    assert reproduction._code_digest(pkg) == before
    (pkg / "sub" / "b.py").write_text("y = 3\n")
    assert reproduction._code_digest(pkg) != before
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    assert reproduction._code_digest(pkg) == before
    (pkg / "c.py").write_text("")
    assert reproduction._code_digest(pkg) != before


def test_an_unwritable_cache_folder_still_returns_the_sweep(setup, calls, tmp_path, monkeypatch):
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("")
    monkeypatch.setenv("SEADESIGN_CACHE_DIR", str(blocker / "cache"))  # mkdir under a file fails
    act = ActuatorParams.table_i()
    out = reproduction.virtual_sweep(setup, act, *SWEEP)
    assert calls[0] == 1 and len(out) == SWEEP[3]
