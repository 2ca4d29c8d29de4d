"""Motor–gearbox compatibility tables (MGDB's ``*_compatibility.csv``), partial keys expanded and checked."""

from __future__ import annotations

import bisect
import csv
from pathlib import Path

from .catalogue import CatalogueError

__all__ = ["load_compatibility_csv"]


def load_compatibility_csv(path, motor_keys, gearbox_keys, known_motors=None, known_gearboxes=None) -> tuple:
    """Compatible pairs of one MGDB compatibility file: ``(pairs kept, pairs listed)``.

    The first entry of a row is a motor key, the others gearbox keys or partial keys ending in ``*``
    (every gearbox whose key starts with the rest). Entries naming a record that was set aside as
    inconsistent (in ``known_*`` but not in ``*_keys``) are dropped; entries naming nothing are errors.

    Parameters
    ----------
    path : path
    motor_keys, gearbox_keys : collection of str
        The loaded (kept) records.
    known_motors, known_gearboxes : collection of str, optional
        Every record of the files, kept or set aside (default: the kept ones).
    """
    path = Path(path)
    known_motors = set(motor_keys) if known_motors is None else set(known_motors)
    known_gearboxes = sorted(gearbox_keys if known_gearboxes is None else known_gearboxes)
    kept_g = set(gearbox_keys)
    known_set = set(known_gearboxes)
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()
    except OSError as exc:
        raise CatalogueError(f"{path}: cannot be read ({exc})") from None
    pairs, seen, listed = [], set(), 0
    for line, row in enumerate(csv.reader(lines), start=1):
        row = [c.strip() for c in row]
        if not row or not row[0]:
            continue
        mk = row[0]
        if mk not in known_motors:
            raise CatalogueError(f"{path.name}:{line} field 'motor': unknown motor key {mk!r}")
        for col, entry in enumerate(row[1:], start=2):
            if not entry:
                continue
            if entry.endswith("*"):
                prefix = entry[:-1]
                lo = bisect.bisect_left(known_gearboxes, prefix)
                hits = []
                while lo < len(known_gearboxes) and known_gearboxes[lo].startswith(prefix):
                    hits.append(known_gearboxes[lo])
                    lo += 1
                if not hits:
                    raise CatalogueError(f"{path.name}:{line} field 'gearbox {col}': partial key {entry!r} "
                                         "matches no gearbox")
            else:
                if entry not in known_set:
                    raise CatalogueError(f"{path.name}:{line} field 'gearbox {col}': unknown gearbox key {entry!r}")
                hits = [entry]
            for gk in hits:
                if (mk, gk) in seen:
                    continue
                seen.add((mk, gk))
                listed += 1
                if mk in motor_keys and gk in kept_g:
                    pairs.append((mk, gk))
    return pairs, listed
