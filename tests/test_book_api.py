"""Every public module of the package is on the API pages, once (one automodule or py:module each)."""

import re
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _public_modules():
    pkg = ROOT / "seadesign"
    out = set()
    for f in pkg.rglob("*.py"):
        rel = f.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if any(p.startswith("_") for p in parts):  # private modules and __main__
            continue
        out.add(".".join(parts))
    return out


def _documented():
    pages = [ROOT / "book" / "api.md", *sorted((ROOT / "book" / "api").glob("*.md"))]
    names = []
    for p in pages:
        names += re.findall(r"^\.\. (?:automodule|py:module):: (\S+)", p.read_text(), flags=re.M)
    return Counter(names)


def test_every_public_module_is_documented_once():
    documented = _documented()
    assert sorted(_public_modules() - set(documented)) == []
    assert {m: n for m, n in documented.items() if n > 1} == {}
    assert sorted(set(documented) - _public_modules()) == []  # no page documents a module that is gone
