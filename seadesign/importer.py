"""Importing a designer's own gait table: any column names, units per column, several cycles.

:func:`import_gait` reads the tables designers have — a 101-point table in percent of the cycle,
degrees and N·m for one user; a semicolon-separated export with a decimal comma; a log of several
strides in seconds — into a :class:`~seadesign.trajectories.LoadTrajectory`:

* columns by a mapping (``columns={"time": "Gait cycle (%)", "position": "Knee angle",
  "torque": "Knee moment"}``) or found by name (``time``/``percent``, ``position``/``angle``,
  ``torque``/``moment``, with the joint's name when several match);
* units per column: ``position_unit`` (``"deg"``, ``"rad"``), ``torque_unit`` (``"N*m"``, or
  ``"N*m/kg"`` with ``body_mass_kg``), ``time_unit`` (``"s"``, ``"ms"``, or ``"%"`` of the cycle
  with ``stride_time_s`` or ``cadence_steps_per_min``); any :mod:`pint` unit of the right dimension;
* the delimiter sniffed and a decimal comma recognised by pandas;
* a duplicated end point (a 100 % row that repeats 0 %) dropped;
* several cycles detected (time that restarts, a percent column over 200 %, or a signal that
  repeats itself) and either refused with their count (the default) or averaged
  (``cycles="average"``: the mean cycle is the trajectory, the spread is kept in
  the ``spread`` of the :class:`ImportedGait` and every cycle in its ``cycles``, usable as separate
  tasks with :meth:`ImportedGait.tasks`);
* a sign-convention check against the joint's known pattern (knee flexion positive, the knee's
  load torque mostly positive, the ankle's mostly negative: the packaged data's conventions);
* the file checks of :func:`seadesign.plausibility.check_gait_columns` (velocity against the
  derivative of position, torque per kg beyond the human range, more than one cycle).

Position and torque suffice: the derivatives come from the periodic spectral fit
(:meth:`~seadesign.trajectories.LoadTrajectory.from_samples`, as
``seadesign.data.gait(..., derivatives="spectral")``), an open cycle closed by removing a linear
drift (with an :class:`~seadesign.trajectories.OpenCycleWarning`) unless ``allow_open=False``.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ._checks import MAX_MAGNITUDE, as_bool, as_positive
from .data import SchemaError
from .plausibility import PlausibilityWarning, check_body_mass, check_gait_columns, count_cycles
from .trajectories import MIN_SAMPLES, LoadTrajectory

__all__ = ["import_gait", "ImportedGait", "SignConventionWarning", "ROLES", "PERCENT_UNITS"]

#: The columns a gait table may have; ``position`` and ``torque`` are required.
ROLES = ("time", "position", "torque", "velocity")
#: Time units meaning a share of the cycle (need a stride time or a cadence).
PERCENT_UNITS = {"%": 100.0, "percent": 100.0, "pct": 100.0, "fraction": 1.0, "cycle": 1.0}
_KEYWORDS = {
    "time": ("time", "percent", "%", "cycle", "phase", "stride"),
    "position": ("position", "angle", "ang", "flexion", "theta", "q"),
    "torque": ("torque", "moment", "mom", "tau"),
    "velocity": ("velocity", "vel", "omega", "speed"),
}
_NOT = {"position": ("velocity", "acceleration", "vel", "acc"),
        "torque": ("derivative", "rate", "power"),
        "time": ("position", "angle", "torque", "moment", "velocity"),
        "velocity": ("acceleration", "derivative")}


class SignConventionWarning(PlausibilityWarning):
    """The imported joint's sign looks opposite to the package's convention (knee flexion positive, ...)."""


@dataclass(frozen=True, eq=False)
class ImportedGait:
    """The result of :func:`import_gait`.

    Attributes
    ----------
    trajectory : LoadTrajectory
        The (mean) cycle, SI units, derivatives from the periodic spectral fit.
    cycles : tuple of LoadTrajectory
        Every cycle of the table (one for a one-cycle table).
    spread : pandas.DataFrame or None
        With several cycles: ``phase_percent``, ``position_std_rad``, ``torque_std_nm`` across them.
    columns : dict
        ``role -> column name`` used.
    dropped_end_point : bool
        A duplicated end point (the start of the next cycle) was dropped.
    source : str
        The file (or ``"DataFrame"``).
    findings : tuple of str
        The plausibility and sign-convention messages (also emitted as warnings).
    """

    trajectory: LoadTrajectory
    cycles: tuple
    spread: object
    columns: dict
    dropped_end_point: bool
    source: str
    findings: tuple = field(default=())

    @property
    def n_cycles(self) -> int:
        """Number of cycles the table held."""
        return len(self.cycles)

    def tasks(self, weights=None) -> list:
        """Every cycle as a :class:`~seadesign.design.Task` (equal weights by default, summing to 1).

        Parameters
        ----------
        weights : sequence of float, optional
            One weight per cycle.
        """
        from .design import Task

        w = [1.0 / self.n_cycles] * self.n_cycles if weights is None else list(weights)
        if len(w) != self.n_cycles:
            raise ValueError(f"weights must have one value per cycle ({self.n_cycles}), got {len(w)}")
        return [Task(c, weight=x, name=f"{c.label} cycle {k + 1}") for k, (c, x) in enumerate(zip(self.cycles, w))]


def _factor(name: str, unit, target: str) -> float:
    """SI factor of ``unit`` (a pint unit string) for ``target``; an error names ``name``."""
    from .units import UnitError, quantity

    if not isinstance(unit, str) or not unit.strip():
        raise TypeError(f"{name} must be a unit such as 'deg' or 'N*m/kg', got {unit!r}")
    try:
        return float(quantity(1.0, unit.strip()).to(target).magnitude)
    except UnitError:
        raise
    except Exception as exc:  # noqa: BLE001 - pint raises many kinds
        raise ValueError(f"{name}={unit!r} is not a unit of {target} ({type(exc).__name__}: {exc})") from None


def _torque_factor(torque_unit, body_mass_kg):
    """(factor to N·m, per_kg) of ``torque_unit``; per-kg units need ``body_mass_kg``."""
    from .units import quantity

    try:
        dim = quantity(1.0, torque_unit.strip()).to_base_units()
    except Exception as exc:  # noqa: BLE001
        raise ValueError(f"torque_unit={torque_unit!r} is not a unit ({type(exc).__name__}: {exc})") from None
    per_kg = dict(dim.dimensionality) == {"[length]": 2, "[time]": -2}
    if per_kg:
        if body_mass_kg is None:
            raise TypeError(f"torque_unit={torque_unit!r} is per kg of body mass: body_mass_kg is required")
        return _factor("torque_unit", torque_unit, "N*m/kg") * body_mass_kg, True
    return _factor("torque_unit", torque_unit, "N*m"), False


def _read(source, sep, decimal, read_csv_kwargs):
    """The table as a DataFrame, and its name for messages."""
    if isinstance(source, pd.DataFrame):
        return source.copy(), "DataFrame"
    if not isinstance(source, (str, Path)) and not hasattr(source, "__fspath__"):
        raise TypeError(f"source must be a path or a pandas DataFrame, got {type(source).__name__}")
    path = Path(source)
    if not path.is_file():
        raise FileNotFoundError(f"source {str(path)!r} does not exist or is not a file")
    kw = dict(read_csv_kwargs)
    kw.setdefault("sep", sep)
    if kw["sep"] is None:
        kw.setdefault("engine", "python")  # sniffs the delimiter (comma, semicolon, tab)
    try:
        df = pd.read_csv(path, decimal="." if decimal == "auto" else decimal, **kw)
        if decimal == "auto" and _decimal_comma(df):
            df = pd.read_csv(path, decimal=",", **kw)
    except Exception as exc:  # noqa: BLE001 - pandas raises many kinds; its message names the line
        raise SchemaError(f"{path}: not a readable table ({type(exc).__name__}: {exc})") from None
    return df, path.name


def _decimal_comma(df) -> bool:
    """Whether text columns hold numbers written with a decimal comma (``"1,25"``)."""
    for c in df.columns:
        if not pd.api.types.is_numeric_dtype(df[c]):
            s = df[c].dropna().astype(str).head(20)
            if len(s) and s.str.fullmatch(r"\s*[-+]?\d+,\d*(?:[eE][-+]?\d+)?\s*").all():
                return True
    return False


def _find_columns(df, joint, columns, where):
    """``role -> column`` from the mapping, or found by keyword; errors list the columns found."""
    found = [str(c) for c in df.columns]
    hint = ""
    if len(found) == 1 and re.search(r"[;,\t]", found[0]):
        hint = " (one column only: the delimiter was not recognised; pass sep=)"
    if columns is not None:
        if not isinstance(columns, dict):
            raise TypeError(f"columns must be a mapping of {ROLES} to column names, got {columns!r}")
        bad = sorted(set(columns) - set(ROLES))
        if bad:
            raise ValueError(f"columns: unknown role(s) {bad}; roles: {list(ROLES)}")
        missing = {r: c for r, c in columns.items() if c not in df.columns}
        if missing:
            raise SchemaError(f"{where}: columns {missing} not in the table; its columns are {found}{hint}")
        out = dict(columns)
    else:
        out = {}
        for role in ROLES:
            hits = [c for c in found if _matches(c, role)]
            if joint and len(hits) > 1:
                hits = [c for c in hits if joint.lower() in c.lower()] or hits
            if len(hits) > 1:
                exact = [c for c in hits if c.lower().rsplit("_", 1)[-1] == role]
                hits = exact if len(exact) == 1 else hits
            if len(hits) == 1:
                out[role] = hits[0]
            elif len(hits) > 1 and role in ("position", "torque"):
                raise SchemaError(f"{where}: several {role} columns {hits}; give columns={{'{role}': ...}} "
                                  f"(or joint=); the table's columns are {found}")
    for role in ("position", "torque"):
        if role not in out:
            raise SchemaError(f"{where}: no {role} column found; the table's columns are {found}{hint}; give "
                              f"columns={{'time': ..., 'position': ..., 'torque': ...}}")
    return out


def _matches(col: str, role: str) -> bool:
    low = col.lower()
    words = re.split(r"[^a-z%]+", low)
    hit = any(k in words or (len(k) > 3 and k in low) or (k == "%" and "%" in low) for k in _KEYWORDS[role])
    return hit and not any(n in low for n in _NOT[role])


def _numeric(df, col, where):
    v = pd.to_numeric(df[col], errors="coerce").to_numpy(dtype=float)
    bad = ~(np.abs(v) <= MAX_MAGNITUDE)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        comma = " (a decimal comma? pass decimal=',')" if "," in str(df[col].iloc[i]) else ""
        raise SchemaError(f"{where}: column {col!r} has {int(bad.sum())} empty, non-numeric, non-finite or huge "
                          f"value(s), first at data row {i} (line {i + 2}): {df[col].iloc[i]!r}{comma}")
    return v


def _split(t, n):
    """Bounds of the monotonic stretches of the time column (a restart begins a new cycle)."""
    if t is None:
        return [0, n]
    resets = np.flatnonzero(np.diff(t) <= 0) + 1
    return [0, *resets.tolist(), n]


def import_gait(source, joint: str | None = None, *, columns: dict | None = None, time_unit: str = "s",
                position_unit: str = "rad", torque_unit: str = "N*m/kg", velocity_unit: str | None = None,
                body_mass_kg: float | None = None, stride_time_s: float | None = None,
                cadence_steps_per_min: float | None = None, sep: str | None = None, decimal: str = "auto",
                cycles: str = "refuse", periodic: bool = True, max_harmonic: int | None = None,
                allow_open: bool = True, check_sign: bool = True, label: str | None = None,
                **read_csv_kwargs) -> ImportedGait:
    """Import a gait table in its own columns and units (see the module's description).

    Parameters
    ----------
    source : path or pandas.DataFrame
        A CSV-like file (any delimiter) or a frame.
    joint : {"knee", "ankle"}, optional
        Selects the joint's columns when several match, and enables the sign-convention check.
    columns : dict, optional
        ``{"time": ..., "position": ..., "torque": ..., "velocity": ...}`` column names (time and
        velocity optional: without time, ``stride_time_s`` or ``cadence_steps_per_min`` gives the
        uniform sampling).
    time_unit : str, default "s"
        ``"s"``, ``"ms"`` (any pint time unit), ``"%"`` (percent of the cycle) or ``"fraction"``.
    position_unit : str, default "rad"
        ``"rad"`` or ``"deg"`` (any pint angle unit).
    torque_unit : str, default "N*m/kg"
        ``"N*m"`` (absolute) or a per-kg unit such as ``"N*m/kg"`` (then ``body_mass_kg`` is required).
    velocity_unit : str, optional
        Of the velocity column; default ``position_unit`` per second.
    body_mass_kg : float, optional
        Scales a per-kg torque [kg]; with an absolute torque it is used for the human-range check.
    stride_time_s : float, optional
        Duration of one cycle [s], for a time column in percent or without a time column.
    cadence_steps_per_min : float, optional
        Steps per minute instead of ``stride_time_s`` (a stride is two steps: 120 / cadence s).
    sep : str, optional
        Delimiter (sniffed by default).
    decimal : str, default "auto"
        ``"."``, ``","``, or ``"auto"`` (a decimal comma is recognised).
    cycles : {"refuse", "average"}, default "refuse"
        What to do with several cycles: refuse naming their count, or average them.
    periodic : bool, default True
        Differentiate spectrally over the cycle (eq. 9's periodicity); ``False`` for a transfer
        (Savitzky–Golay, as :meth:`~seadesign.trajectories.LoadTrajectory.from_samples`).
    max_harmonic : int, optional
        Keep harmonics up to this order (a Fourier fit, e.g. 10 as the authors' toolbox).
    allow_open : bool, default True
        Close an open cycle by removing a linear drift (warn) rather than refuse.
    check_sign : bool, default True
        Warn (:class:`SignConventionWarning`) when the joint's sign looks opposite to the convention.
    label : str, optional
        Name of the trajectory (default: file, joint and mass).
    **read_csv_kwargs
        More arguments of :func:`pandas.read_csv` (``skiprows``, ``encoding`` ...).

    Returns
    -------
    ImportedGait

    Raises
    ------
    SchemaError
        The table cannot be read, a column is missing (the message lists the columns found), a
        value is not a finite number (naming the column and the line), the time is not uniform,
        or it holds several cycles and ``cycles="refuse"``.
    TypeError, ValueError
        A bad argument (named), e.g. a unit of the wrong dimension, a percent time without a
        stride time.
    """
    if joint is not None and joint not in ("knee", "ankle"):
        raise ValueError(f"joint must be 'knee', 'ankle' or None, got {joint!r}")
    if cycles not in ("refuse", "average"):
        raise ValueError(f"cycles must be 'refuse' or 'average', got {cycles!r}")
    if decimal not in ("auto", ".", ","):
        raise ValueError(f"decimal must be 'auto', '.' or ',', got {decimal!r}")
    periodic, allow_open, check_sign = (as_bool("periodic", periodic), as_bool("allow_open", allow_open),
                                        as_bool("check_sign", check_sign))
    if label is not None and not isinstance(label, str):
        raise TypeError(f"label must be a str, got {label!r}")
    mass = None if body_mass_kg is None else as_positive("body_mass_kg", body_mass_kg)
    findings = [] if mass is None else check_body_mass(mass, stacklevel=2)
    stride = _stride(stride_time_s, cadence_steps_per_min)
    tu = time_unit.strip().lower() if isinstance(time_unit, str) else time_unit
    share = PERCENT_UNITS.get(tu)
    if share is not None and stride is None:
        raise TypeError(f"time_unit={time_unit!r} is a share of the cycle: stride_time_s or cadence_steps_per_min "
                        "is required")
    t_factor = None if share is not None else _factor("time_unit", time_unit, "s")
    q_factor = _factor("position_unit", position_unit, "rad")
    tau_factor, per_kg = _torque_factor(torque_unit, mass)
    df, where = _read(source, sep, decimal, read_csv_kwargs)
    cols = _find_columns(df, joint, columns, where)
    if len(df) < MIN_SAMPLES:
        raise SchemaError(f"{where}: only {len(df)} data rows (at least {MIN_SAMPLES})")
    where_cols = f"{where} (columns {', '.join(repr(c) for c in cols.values())})"
    raw = {role: _numeric(df, c, where) for role, c in cols.items()}
    q_all, tau_all = raw["position"] * q_factor, raw["torque"] * tau_factor
    t_raw = raw.get("time")
    if t_raw is None and stride is None:
        raise TypeError(f"{where}: no time column (found {list(df.columns)}): give columns={{'time': ...}}, or "
                        "stride_time_s or cadence_steps_per_min for uniformly sampled rows")
    bounds = _split(t_raw, len(df))
    pieces, dropped = [], False
    for a, b in zip(bounds[:-1], bounds[1:]):
        t_piece = None if t_raw is None else t_raw[a:b]
        for s, e, dup in _cycles_of(t_piece, q_all[a:b], tau_all[a:b], share, where):
            pieces.append((a + s, a + e))
            dropped |= dup
    if len(pieces) == 1:  # one continuous log: does it repeat itself?
        s, e = pieces[0]
        k = count_cycles(q_all[s:e]) if t_raw is None or share is None else 1
        if k > 1 and count_cycles(tau_all[s:e], k) == k and (e - s) % k == 0:
            step = (e - s) // k
            pieces = [(s + j * step, s + (j + 1) * step) for j in range(k)]
    if len(pieces) > 1 and cycles == "refuse":
        raise SchemaError(f"{where_cols}: the table holds {len(pieces)} cycles, not one (each energy per cycle would "
                          f"be {len(pieces)} × too large); keep one, or pass cycles='average' to average them (the "
                          "spread and each cycle are kept)")
    dt = _time_step(t_raw, pieces, share, stride, t_factor, where)
    n = min(e - s for s, e in pieces)
    if n < MIN_SAMPLES:
        raise SchemaError(f"{where}: a cycle has only {n} samples (at least {MIN_SAMPLES})")
    qs = np.array([_resample(q_all[s:e], n) for s, e in pieces])
    taus = np.array([_resample(tau_all[s:e], n) for s, e in pieces])
    t = dt * np.arange(n)
    s0, e0 = pieces[0]
    vel = None
    if "velocity" in raw and len(pieces) == 1:
        v_unit = velocity_unit or f"({position_unit})/s"
        vel = raw["velocity"][s0:e0] * _factor("velocity_unit", v_unit, "rad/s")
    per_kg_tau = taus[0] / mass if per_kg else taus[0]  # checked in the unit the user declared
    findings += check_gait_columns(t, qs[0], per_kg_tau, velocity_rad_per_s=vel, per_kg=per_kg,
                                   body_mass_kg=mass, where=where_cols, stacklevel=2)
    if check_sign and joint is not None:
        findings += _sign_findings(joint, qs.mean(axis=0), taus.mean(axis=0), where_cols)
    stem = Path(where).stem if where != "DataFrame" else "table"
    name = label or f"{stem} {joint or 'joint'}" + (f" ({mass:g} kg)" if mass else "")

    def build(q, tau, lab):
        return LoadTrajectory.from_samples(t, q, tau, periodic=periodic, max_harmonic=max_harmonic,
                                           allow_open=allow_open, label=lab)

    try:
        mean = build(qs.mean(axis=0), taus.mean(axis=0), name)
        each = (mean,) if len(pieces) == 1 else tuple(build(q, tau, f"{name} cycle {k + 1}")
                                                      for k, (q, tau) in enumerate(zip(qs, taus)))
    except (TypeError, ValueError) as exc:
        raise SchemaError(f"{where_cols}: {exc}") from None
    spread = None
    if len(pieces) > 1:
        spread = pd.DataFrame({"phase_percent": 100.0 * np.arange(n) / n, "position_std_rad": qs.std(axis=0, ddof=1),
                               "torque_std_nm": taus.std(axis=0, ddof=1)})
    return ImportedGait(mean, each, spread, cols, dropped, where, tuple(findings))


def _stride(stride_time_s, cadence_steps_per_min):
    if stride_time_s is not None and cadence_steps_per_min is not None:
        raise TypeError("give stride_time_s or cadence_steps_per_min, not both")
    if stride_time_s is not None:
        return as_positive("stride_time_s", stride_time_s)
    if cadence_steps_per_min is not None:
        return 120.0 / as_positive("cadence_steps_per_min", cadence_steps_per_min)
    return None


def _cycles_of(t, q, tau, share, where):
    """``(start, end, dropped_duplicate)`` of each cycle of one monotonic stretch of the table."""
    n = q.size
    if t is None or share is None:
        span_ok = t is None
        if not span_ok:
            steps = np.diff(t)
            _check_uniform(steps, where)
        if n > MIN_SAMPLES and _same_row(q, tau, 0, n - 1):
            return [(0, n - 1, True)]
        return [(0, n, False)]
    steps = np.diff(t)
    _check_uniform(steps, where)
    step = float(steps.mean())
    span = float(t[-1] - t[0])
    k = span / share
    if abs(k - round(k)) * share < 0.5 * step and round(k) >= 1:  # the end point is the next cycle's start
        k, dup = int(round(k)), True
        n_eff = n - 1
    else:
        k, dup, n_eff = int(round((span + step) / share)), False, n
    if k < 1 or abs(n_eff * step - k * share) > 1.01 * step:
        raise SchemaError(f"{where}: the time column covers {span + step:.4g} (in its unit) of a cycle of {share:g}: "
                          "not whole cycles")
    per = n_eff // k
    if per * k != n_eff:
        raise SchemaError(f"{where}: {n_eff} samples over {k} cycles is not a whole number per cycle")
    return [(j * per, (j + 1) * per, dup and j == k - 1) for j in range(k)]


def _check_uniform(steps, where):
    if steps.size and (np.any(steps <= 0) or np.max(np.abs(steps - steps.mean())) > 1e-3 * steps.mean()):
        raise SchemaError(f"{where}: the time column must be uniform and increasing within a cycle (steps from "
                          f"{steps.min():.6g} to {steps.max():.6g}); resample the table first")


def _same_row(q, tau, i, j) -> bool:
    """Whether rows ``i`` and ``j`` hold the same position and torque (a repeated end point)."""
    return bool(abs(q[i] - q[j]) <= 1e-9 * max(np.ptp(q), 1e-300) and
                abs(tau[i] - tau[j]) <= 1e-9 * max(np.ptp(tau), 1e-300))


def _time_step(t_raw, pieces, share, stride, t_factor, where) -> float:
    """The sample period [s] of the cycles."""
    s, e = pieces[0]
    n = e - s
    if t_raw is None:
        return stride / n
    steps = np.diff(t_raw[s:e]) if n > 1 else np.array([1.0])
    if share is not None:
        return float(steps.mean()) / share * stride
    dt = float(steps.mean()) * t_factor
    if stride is not None and abs(dt * n / stride - 1) > 0.01:
        raise ValueError(f"stride_time_s={stride:g} s disagrees with the time column of {where} ({dt * n:.4g} s "
                         "per cycle); give one of them")
    return dt


def _resample(x, n):
    """``x`` (one cycle) at ``n`` samples over the same period (periodic linear interpolation)."""
    if x.size == n:
        return x
    phase = np.arange(x.size) / x.size
    return np.interp(np.arange(n) / n, phase, x, period=1.0)


def _sign_findings(joint, q, tau, where) -> list:
    """Warnings when a joint's position or torque looks sign-flipped against the packaged convention."""
    out = []
    med = float(np.median(q))
    up, down = float(np.max(q)) - med, med - float(np.min(q))
    if joint == "knee" and down > 1.5 * up and math.degrees(np.ptp(q)) > 20:
        out.append(f"{where}: the knee position's largest excursion is negative ({-down:.3g} rad from its median): "
                   "the convention is flexion positive; flip its sign?")
    tmax, tmin = float(np.max(tau)), -float(np.min(tau))
    expect = {"knee": 1, "ankle": -1}[joint]
    if expect * (tmax - tmin) < 0 and max(tmax, tmin) > 1.5 * min(tmax, tmin):
        side = "negative" if tmin > tmax else "positive"
        want = "positive" if joint == "knee" else "negative"
        out.append(f"{where}: the {joint} torque is mostly {side}; the packaged data's load torque is mostly {want}: "
                   "flip its sign (a joint moment instead of the load torque)?")
    for m in out:
        warnings.warn(m, SignConventionWarning, stacklevel=3)
    return out
