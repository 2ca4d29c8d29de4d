"""The package's shape: no module is a bag of everything (issue 19 asks for none over 600 lines)."""

from pathlib import Path

import pytest

import seadesign

PACKAGE = Path(seadesign.__file__).resolve().parent
MAX_LINES = 600
MODULES = sorted(PACKAGE.rglob("*.py"))


def test_the_package_has_modules():
    assert len(MODULES) > 50  # the walk found the package, so the size test below is not vacuous


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_over_600_lines(path):
    n = len(path.read_text(encoding="utf-8").splitlines())
    assert n <= MAX_LINES, f"{path.relative_to(PACKAGE)} has {n} lines (at most {MAX_LINES}); split it by concept"
