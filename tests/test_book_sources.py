"""The notebooks' sources as a reader meets them: code shown to teach fits the page's code column."""

from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb")) + sorted((ROOT / "book").glob("*.ipynb"))
#: Characters a code block shows without scrolling in the theme's content column at 1280 px (the
#: width the teaching cells of chapters 1, 2, 4, 5 were wrapped to; a longer line gets a scrollbar).
CODE_COLUMN = 76


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_teaching_cells_fit_the_code_column(path):
    nb = nbformat.read(path, as_version=4)
    long = [(i, n, len(line)) for i, c in enumerate(nb.cells) if c.cell_type == "code"
            and "teaching" in c.metadata.get("tags", []) for n, line in enumerate(c.source.splitlines(), 1)
            if len(line) > CODE_COLUMN]
    assert not long, f"{path.name}: teaching-cell lines over {CODE_COLUMN} characters (cell, line, length): {long}"


def test_there_are_teaching_cells_to_check():
    count = sum("teaching" in c.metadata.get("tags", []) for p in NOTEBOOKS
                for c in nbformat.read(p, as_version=4).cells)
    assert count >= 5, count
