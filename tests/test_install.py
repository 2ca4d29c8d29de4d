"""``pip install .`` into a fresh virtual environment outside the checkout: the README's example and the data run."""

import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _readme_python() -> str:
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"), flags=re.S)
    assert blocks, "README.md has no ```python example"
    return blocks[0]


@pytest.mark.slow
def test_pip_install_in_a_fresh_venv_runs_the_readme_and_loads_the_data(tmp_path):
    if shutil.which("git") is None:
        pytest.fail("git is needed to copy the committed tree (the test clones it, as a user would)")
    copy = tmp_path / "seadesign-copy"
    subprocess.run(["git", "clone", "--quiet", "--depth", "1", f"file://{ROOT}", str(copy)], check=True,
                   capture_output=True, timeout=120)
    env_dir = tmp_path / "venv"
    base = getattr(sys, "_base_executable", sys.executable)
    subprocess.run([base, "-m", "venv", str(env_dir)], check=True, timeout=120)  # a plain venv: no system packages
    py = env_dir / "bin" / "python"
    # the pins of the book's environment keep pip on wheels already in its cache
    pins = [line for line in (ROOT / "environment-requirements.txt").read_text().splitlines()
            if line and not line.startswith(("#", "-e"))]
    constraints = tmp_path / "constraints.txt"
    constraints.write_text("\n".join(pins) + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    r = subprocess.run([str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--no-compile", "-c",
                        str(constraints), str(copy)], capture_output=True, text=True, timeout=900, env=env)
    assert r.returncode == 0, r.stderr[-3000:]
    shutil.rmtree(copy)  # the installed package must not need the tree it came from
    work = tmp_path / "elsewhere"
    work.mkdir()
    check = textwrap.dedent("""
        import importlib.resources
        import seadesign, seadesign.data as data
        assert "site-packages" in seadesign.__file__, seadesign.__file__
        root = importlib.resources.files("seadesign._data")
        assert "site-packages" in str(root), root
        assert (root / "gait" / "manifest.json").is_file() and (root / "motors").is_dir()
        assert "site-packages" in str(data.data_root()) and (data.data_root() / "gait").is_dir()
        tr = data.gait("walk_Winter", "knee", body_mass_kg=70)
        print("gait", tr.n_samples, round(tr.duration_s, 4))
        print("bench", len(list(data.bench_dir().glob("*.csv.gz"))))
    """)
    for code in (_readme_python(), check):
        r = subprocess.run([str(py), "-c", code], cwd=work, capture_output=True, text=True, timeout=300, env=env)
        assert r.returncode == 0, r.stderr[-3000:]
    assert "gait 300 1.1455" in r.stdout and "bench 36" in r.stdout
