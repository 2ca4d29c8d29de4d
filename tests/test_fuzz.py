"""Fuzz suite (issue 9): malformed and degenerate calls across the whole public API.

Every call goes through :func:`classify`, which records one outcome per call:

``ok``
    returned, the result is finite and passed its independent check;
``named-error``
    ValueError/TypeError/FileNotFoundError/FileExistsError/SchemaError/
    InfeasibleDesignError/SolverError/MotorCatalogueError (or a CLI usage error:
    argparse's SystemExit, or exit status 2 with a message) whose message names the
    offending argument, or the file;
``unnamed-error``
    any other exception type, or a message that does not name the argument;
``silent-wrong``
    a non-finite result, a numpy RuntimeWarning, a result that contradicts an
    independent check, or a malformed input accepted (``check=REFUSE``);
``refused-valid``
    a valid degenerate input (``valid=True``) refused.

Warnings are errors inside the classifier (OpenCycleWarning is ignored where the
call asked for ``allow_open=True``; PlausibilityWarning, advice on a valid value, always).

Every case asserts on its own: a silent-wrong, unnamed-error or refused-valid outcome
raises :class:`FuzzCaseFailed` (an ``AssertionError``) at the call, so the table test or
hypothesis example that made it fails there (and hypothesis shrinks it), whatever the
order the tests run in. ``test_zz_summary`` only prints the module x outcome table of
the calls made in this session (``SEADESIGN_FUZZ_REPORT=path`` writes it to a file); it
is never the only place a wrong answer fails. The data/ and notebooks/ folders are
checked unchanged after the module by a fixture.
"""

from __future__ import annotations

import collections
import contextlib
import dataclasses
import functools
import gzip
import hashlib
import io
import json
import math
import os
import pickle
import resource
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import seadesign as sd
from seadesign import (atlas, baselines, data, design, energy, friction, model, motors, parallel, parameters, springs,
                       tasks, testbed, thermal, trajectories)
from seadesign.book import runner
from seadesign.design import batch
from seadesign.design import FEASIBILITY_RTOL, InfeasibleDesignError, SolverError, constraint_values, design_spring
from seadesign.plausibility import PlausibilityWarning
from seadesign.trajectories import LoadTrajectory, OpenCycleWarning

ROOT = Path(__file__).resolve().parents[1]
GAIT_DIR = Path(os.environ.get("SEADESIGN_GAIT_DIR", ROOT / "data" / "gait"))
WALK = GAIT_DIR / "walk_Winter.csv"
BENCH = ROOT / "data" / "bench"
PY = sys.executable


# ----------------------------------------------------------------------------------------------- bookkeeping
def _tree_hash(*folders: Path) -> str:
    h = hashlib.sha256()
    for folder in folders:
        for p in sorted(folder.rglob("*")):
            h.update(str(p.relative_to(ROOT)).encode())
            if p.is_file():
                h.update(p.read_bytes())
    return h.hexdigest()


def _top_level() -> set:
    # hidden folders (.hypothesis, .pytest_cache, .venv) and caches are made by the tools, not by the code under test
    return {p.name for p in ROOT.iterdir() if not p.name.startswith(".") and p.name != "__pycache__"}


HASH_BEFORE = _tree_hash(ROOT / "data", ROOT / "notebooks")
TOP_BEFORE = _top_level()

RESULTS: list[dict] = []
OUTCOMES = ("ok", "named-error", "unnamed-error", "silent-wrong", "refused-valid")


class Wrong(Exception):
    """Raised by checks and wrappers: the call's result contradicts an independent check."""


class FuzzCaseFailed(AssertionError):
    """A fuzz case whose outcome is silent-wrong, unnamed-error or refused-valid (raised by :func:`classify`)."""


FAILING_OUTCOMES = ("unnamed-error", "silent-wrong", "refused-valid")


class CLIRefused(Exception):
    """A CLI exited with a usage error (argparse SystemExit or status 2); the message is its stderr."""


class KernelStarted(Exception):
    """The runner got past validation (papermill is stubbed out in this suite)."""


NAMED = (ValueError, TypeError, FileNotFoundError, FileExistsError, data.SchemaError, InfeasibleDesignError,
         SolverError, motors.MotorCatalogueError, CLIRefused)


def REFUSE(result):
    raise Wrong(f"malformed input accepted, returned {_short(result)}")


def _short(x) -> str:
    text = repr(x)
    return text if len(text) < 160 else text[:157] + "..."


def _nonfinite(x, path="result", depth=0):
    """Path of the first non-finite number inside x (arrays, dataclasses, dicts, frames), or None."""
    if depth > 4 or x is None or isinstance(x, (str, bytes, bool, Path)):
        return None
    if isinstance(x, (float, int, np.number)):
        return None if np.isfinite(x) else path
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc" and not np.all(np.isfinite(x)):
            return path
        return None
    if isinstance(x, pd.DataFrame):
        num = x.select_dtypes("number")
        if num.size and not np.all(np.isfinite(num.to_numpy(dtype=float))):
            return path
        return None
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        for f in dataclasses.fields(x):
            bad = _nonfinite(getattr(x, f.name), f"{path}.{f.name}", depth + 1)
            if bad:
                return bad
        return None
    if isinstance(x, dict):
        for k, v in x.items():
            bad = _nonfinite(v, f"{path}[{k!r}]", depth + 1)
            if bad:
                return bad
        return None
    if isinstance(x, (list, tuple)):
        for i, v in enumerate(x[:50]):
            bad = _nonfinite(v, f"{path}[{i}]", depth + 1)
            if bad:
                return bad
    return None


@contextlib.contextmanager
def _memory_cap(extra_bytes=3 * 2**30):
    """Cap the address space during a call, so that a huge allocation is a MemoryError, not the OOM killer."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/statm") as fh:
        now = int(fh.read().split()[0]) * resource.getpagesize()
    cap = now + extra_bytes if hard == resource.RLIM_INFINITY else min(hard, now + extra_bytes)
    resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def _in_child(fn, *args, **kw):
    """``fn(*args, **kw)`` in a forked process (same warning filters and memory cap); its result or exception.

    For calls that may abort the interpreter (a native solver that cannot allocate
    aborts instead of raising MemoryError): an aborted child is a RuntimeError.
    """
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # child
        os.close(r)
        try:
            res = ("ok", fn(*args, **kw))
        except BaseException as exc:  # noqa: BLE001 - handed to the parent
            res = ("err", exc)
        try:
            payload = pickle.dumps(res)
        except Exception:  # noqa: BLE001
            payload = pickle.dumps(("err", RuntimeError(f"unpicklable outcome {_short(res)}")))
        with os.fdopen(w, "wb") as fh:
            fh.write(payload)
        os._exit(0)
    os.close(w)
    with os.fdopen(r, "rb") as fh:
        payload = fh.read()
    _, status = os.waitpid(pid, 0)
    if not payload:
        raise RuntimeError(f"the call aborted the interpreter (wait status {status})")
    kind, value = pickle.loads(payload)
    if kind == "err":
        raise value
    return value


def classify(module, label, fn, /, *args, check=None, valid=False, names=None, ignore_open=False, raw=False,
             isolate=False, **kw):
    """Call ``fn(*args, **kw)`` and record its outcome (see the module docstring).

    ``names``: strings of which one must appear in an error message (default: the
    keyword names passed). ``check(result)`` raises (AssertionError/Wrong) on a wrong result.
    ``isolate``: run the call in a forked process (:func:`_in_child`).
    """
    if names is None:
        names = tuple(kw)
    elif isinstance(names, str):
        names = (names,)
    outcome, detail, cause = "ok", "", None
    with warnings.catch_warnings(), _memory_cap():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", category=DeprecationWarning)
        warnings.filterwarnings("ignore", category=PendingDeprecationWarning)
        # advice on a valid value ("rpm?"), tested in its own module; not an error of the call
        warnings.filterwarnings("ignore", category=PlausibilityWarning)
        if ignore_open or kw.get("allow_open") is True:
            warnings.filterwarnings("ignore", category=OpenCycleWarning)
        try:
            result = _in_child(fn, *args, **kw) if isolate else fn(*args, **kw)
            bad = None if raw else _nonfinite(result)
            if bad:
                raise Wrong(f"non-finite value at {bad}: {_short(result)}")
            if check is not None:
                check(result)
        except (Wrong, AssertionError) as exc:  # recorded, then re-raised below: never swallowed
            outcome, detail, cause = "silent-wrong", str(exc) or "check failed", exc
        except RuntimeWarning as exc:
            outcome, detail = ("refused-valid" if valid else "silent-wrong"), f"RuntimeWarning: {exc}"
            cause = exc
        except Exception as exc:  # noqa: BLE001 - classifying every exception is the point
            msg, cause = str(exc), exc
            if valid:
                outcome, detail = "refused-valid", f"{type(exc).__name__}: {msg}"
            elif isinstance(exc, NAMED + (Warning,)) and (not names or any(n.lower() in msg.lower() for n in names)):
                outcome, detail = "named-error", f"{type(exc).__name__}: {msg}"
            else:
                outcome = "unnamed-error"
                detail = f"{type(exc).__name__}: {msg} (expected a name from {list(names)})"
    RESULTS.append(dict(module=module, label=label, outcome=outcome, detail=detail[:400]))
    if outcome in FAILING_OUTCOMES:
        raise FuzzCaseFailed(f"[{outcome}] {module}: {label} -> {detail}") from cause
    return outcome


# ----------------------------------------------------------------------------------------------- fixtures
ACT = sd.ActuatorParams.table_i()
THERM = sd.ThermalParams.table_i()
SIN1, SIN2, SIN4 = (LoadTrajectory.sinusoid(f) for f in (1.0, 2.0, 4.0))
LIN = springs.LinearSpring(0.008)
PWL = springs.PiecewiseLinearSpring([-5.0, 0.0, 5.0], [0.01, 0.002])
NAN, INF = float("nan"), float("inf")
BAD_SCALARS = [NAN, INF, -INF, 0.0, -1.0, 1e300, -1e300, 1e-320, "1.0", "False", "no", None, True, False, 1 + 2j,
               [1.0, 2.0], np.array([1.0, 2.0]), object()]
BAD_ARRAYS = [None, "abc", 3.0, [], np.zeros(0), np.zeros((3, 4)), np.array([1 + 1j] * 8), np.array([True] * 8),
              np.array(["a"] * 8), np.array([object()] * 8, dtype=object), [1.0, NAN, 2.0], [1.0, INF, 2.0],
              [1e300, -1e300, 1e300], np.ones(7)]


def _bad_label(v) -> str:
    if isinstance(v, np.ndarray):
        return f"ndarray{v.shape}{v.dtype}"
    return _short(v)[:40]


def _t(n=64, period=1.0):
    return np.arange(n) * period / n


def traj_from(q, tau, n=None, period=1.0, **kw):
    n = len(q) if n is None else n
    return LoadTrajectory.from_samples(_t(n, period), q, tau, **kw)


N = 64
TT = _t(N)
ZERO_TORQUE = traj_from(0.04 * np.sin(2 * np.pi * TT), np.zeros(N))
CONSTANT = traj_from(np.full(N, 0.3), np.full(N, 2.0))
ALL_ZERO = traj_from(np.zeros(N), np.zeros(N))


def linear_energy(traj, actuator, c):
    """Eq. 1 + eq. 5 written out independently of the package, for a linear spring [J]."""
    r = actuator.gear_ratio
    dq = r * (traj.velocity_rad_per_s - traj.torque_rate_nm_per_s * c)
    ddq = r * (traj.acceleration_rad_per_s2 - traj.torque_accel_nm_per_s2 * c)
    thr = 1e-9 * r * (np.max(np.abs(traj.velocity_rad_per_s)) + 1e-300)
    sgn = np.where(np.abs(dq) <= thr, 0.0, np.sign(dq))
    tau = actuator.inertia_kg_m2 * ddq + actuator.viscous_nm_s_per_rad * dq + actuator.coulomb_nm * sgn - \
        traj.torque_nm / r
    kt, rm = actuator.torque_constant_nm_per_a, actuator.resistance_ohm
    i = tau / kt
    v = rm * i + kt * dq
    return float(traj.dt_s * np.sum(i * v))


def close(a, b, rel=1e-6, abs_=1e-9):
    return abs(a - b) <= max(abs_, rel * max(abs(a), abs(b)))


def check_design(d, tasks_, actuator=ACT, *, max_elongation_rad=None, max_velocity_rad_per_s=None,
                 max_torque_nm=None, max_voltage_v=None, min_c=0.0, max_c=None):
    """Every constraint holds (constraint_values and independently with seadesign.model)."""
    if not isinstance(d, design.SpringDesign):
        raise Wrong(f"not a SpringDesign: {_short(d)}")
    if not math.isfinite(d.objective_value):
        raise Wrong(f"objective_value {d.objective_value!r}")
    pairs = []
    for t in (tasks_ if isinstance(tasks_, (list, tuple)) else [tasks_]):
        if isinstance(t, design.Task):
            pairs.append((t.trajectory, t.actuator or actuator))
        else:
            pairs.append((t, actuator))
    tol = 1 + FEASIBILITY_RTOL
    for traj, act in pairs:
        cv = constraint_values(d.spring, traj, act, max_velocity_rad_per_s=max_velocity_rad_per_s,
                               max_elongation_rad=max_elongation_rad, max_torque_nm=max_torque_nm,
                               max_voltage_v=max_voltage_v)
        broken = {k: v for k, v in cv.items() if not v[2]}
        if broken:
            raise Wrong(f"constraint_values reports violated constraints {broken}")
        if max_elongation_rad is not None:
            el = float(np.max(np.abs(model.elongation_rad(traj, d.spring))))
            if el > max_elongation_rad * tol:
                raise Wrong(f"peak |elongation| {el!r} > max_elongation_rad {max_elongation_rad!r}")
        if max_velocity_rad_per_s is not None and max_velocity_rad_per_s is not False:
            vb = act.max_velocity_rad_per_s if max_velocity_rad_per_s is True else max_velocity_rad_per_s
            pv = float(np.max(np.abs(model.motor_velocity_rad_per_s(traj, act, d.spring))))
            if pv > vb * tol:
                raise Wrong(f"peak |motor velocity| {pv!r} > max_velocity_rad_per_s {vb!r}")
        if max_torque_nm is not None:
            pt = float(np.max(np.abs(model.motor_torque_nm(traj, act, d.spring, friction=False))))
            if pt > max_torque_nm * tol:
                raise Wrong(f"peak |motor torque| {pt!r} > max_torque_nm {max_torque_nm!r}")
        if max_voltage_v is not None:
            pv = float(np.max(np.abs(model.supply_voltage_v(traj, act, d.spring, friction=False))))
            if pv > max_voltage_v * tol:
                raise Wrong(f"peak |voltage| {pv!r} > max_voltage_v {max_voltage_v!r}")
    if isinstance(d.spring, springs.LinearSpring):
        c = d.spring.compliance_rad_per_nm
        if c < min_c * (1 - FEASIBILITY_RTOL) - 1e-15 or (max_c is not None and c > max_c * tol + 1e-15):
            raise Wrong(f"compliance {c!r} outside [{min_c!r}, {max_c!r}]")
        if len(pairs) == 1:
            e = linear_energy(pairs[0][0], pairs[0][1], c)
            if not close(e, d.energy_exact_j, 1e-6, 1e-9):
                raise Wrong(f"energy_exact_j {d.energy_exact_j!r} but eq. 1/5 give {e!r}")
    else:
        cs = np.asarray(d.spring.compliances_rad_per_nm)
        if np.any(cs < min_c * (1 - FEASIBILITY_RTOL) - 1e-15):
            raise Wrong(f"segment compliances {cs} below min_compliance {min_c}")


def design_check(tasks_, **bounds):
    return lambda d: check_design(d, tasks_, **bounds)


# ----------------------------------------------------------------------------------------------- springs
def test_springs_table():
    m = "springs"
    for v in BAD_SCALARS:
        classify(m, f"LinearSpring({_bad_label(v)})", springs.LinearSpring, v, names="compliance",
                 check=None if (isinstance(v, float) and math.isfinite(v) and v >= 0) else REFUSE)
    classify(m, "LinearSpring(0).energy_j(5)", lambda: springs.LinearSpring(0.0).energy_j(5.0), valid=True,
             check=lambda e: _eq(e, 0.0))
    for tau in [-5.0, -1e-3, 0.0, 3.0, [-5.0, 5.0], np.linspace(-9, 9, 7)]:
        c = 0.01
        classify(m, f"LinearSpring(0.01).energy_j({_bad_label(tau)})", LIN.__class__(c).energy_j, tau, valid=True,
                 check=lambda e, tau=tau, c=c: _eq(e, 0.5 * c * np.square(tau)))
        classify(m, f"LinearSpring(0.01).elongation_rad({_bad_label(tau)})", LIN.__class__(c).elongation_rad, tau,
                 valid=True, check=lambda e, tau=tau, c=c: _eq(e, c * np.asarray(tau)))
    for v in BAD_ARRAYS + [NAN, INF, "3", None, 1e300]:
        for meth in ("energy_j", "elongation_rad", "compliance_at"):
            classify(m, f"LinearSpring.{meth}({_bad_label(v)})", getattr(LIN, meth), v, names="torque",
                     check=_valid_real(v))
            classify(m, f"PWL.{meth}({_bad_label(v)})", getattr(PWL, meth), v, names="torque", check=_valid_real(v))
        classify(m, f"LinearSpring.torque_nm({_bad_label(v)})", LIN.torque_nm, v, names="elongation",
                 check=_valid_real(v))
        classify(m, f"PWL.torque_nm({_bad_label(v)})", PWL.torque_nm, v, names="elongation", check=_valid_real(v))
    # Piecewise-linear constructor
    bad_bp = [([5.0, 0.0, -5.0], [0.01, 0.002]), ([0.0, 0.0, 5.0], [0.01, 0.002]), ([-5.0, NAN, 5.0], [0.01, 0.002]),
              ([-5.0, 0.0, INF], [0.01, 0.002]), ([-5.0, 0.0, 5.0], [0.01]), ([-5.0, 0.0, 5.0], [0.01, 0.002, 0.3]),
              ([-5.0, 0.0, 5.0], [0.01, -0.002]), ([-5.0, 0.0, 5.0], [0.01, NAN]), ([0.0], []), ([], []),
              ([[-5.0, 0.0, 5.0]], [[0.01, 0.002]]), ([-5.0, 0.0, 5.0], [0.01 + 1j, 0.002]),
              (["a", "b", "c"], [0.01, 0.002]), (None, [0.01]), ([-5.0, 0.0, 5.0], None),
              ([-5.0, 0.0, 5.0], [1e300, 0.002]), ([-1e300, 0.0, 1e300], [0.01, 0.002]),
              ([True, False, True], [0.01, 0.002]), ("-5,0,5", [0.01, 0.002])]
    for bp, cs in bad_bp:
        classify(m, f"PiecewiseLinearSpring({_bad_label(bp)}, {_bad_label(cs)})", springs.PiecewiseLinearSpring, bp, cs,
                 names=("breakpoint", "compliance"), check=REFUSE)
    # the regression of defect 1: energy positive for negative torque
    for tau in [-5.0, -2.5, -1e-6, 0.0, 1.0, 4.9]:
        classify(m, f"PWL.energy_j({tau})", PWL.energy_j, [tau], valid=True,
                 check=lambda e, tau=tau: _eq(e, [_pwl_energy_quad(PWL, tau)], rel=1e-3))
        classify(m, f"PWL.elongation_rad({tau})", PWL.elongation_rad, [tau], valid=True,
                 check=lambda e, tau=tau: _eq(e, [_pwl_elong_quad(PWL, tau)], rel=1e-4))
    classify(m, "PWL.torque_nm(elongation(3))", lambda: PWL.torque_nm(PWL.elongation_rad([3.0, -4.0])), valid=True,
             check=lambda x: _eq(x, [3.0, -4.0], rel=1e-9))
    # one-sample-per-segment spring: a breakpoint between each pair of samples
    tau = np.array([-4.0, -1.0, 0.5, 2.0, 3.5])
    bp = np.concatenate([[-5.0], (tau[1:] + tau[:-1]) / 2, [5.0]])
    cs = np.linspace(0.002, 0.01, len(tau))
    one = springs.PiecewiseLinearSpring(bp, cs)
    classify(m, "one-sample-per-segment compliance_at", one.compliance_at, tau, valid=True,
             check=lambda c: _eq(c, cs))
    classify(m, "one-sample-per-segment energy_j", one.energy_j, tau, valid=True,
             check=lambda e: _eq(e, [_pwl_energy_quad(one, x) for x in tau], rel=1e-3))
    classify(m, "PiecewiseLinearSpring.uniform(-5, 5, [..])", springs.PiecewiseLinearSpring.uniform, -5.0, 5.0,
             [0.01, 0.002], valid=True, check=lambda s: _eq(s.breakpoints_nm, [-5.0, 0.0, 5.0]))
    for a, b, c in [(5.0, -5.0, [0.01]), (0.0, 0.0, [0.01]), (NAN, 5.0, [0.01]), (-5.0, INF, [0.01]),
                    (-5.0, 5.0, []), (-5.0, 5.0, [-0.01]), ("a", 5.0, [0.01]), (-5.0, 5.0, None)]:
        classify(m, f"uniform({a}, {b}, {c})", springs.PiecewiseLinearSpring.uniform, a, b, c, check=REFUSE,
                 names=("torque_min", "torque_max", "compliance"))
    for torque, bps in [([1.0, 2.0], [0.0, 5.0]), (None, [0.0, 5.0]), ([1.0], [5.0, 0.0]), ([1.0], [0.0, 0.0]),
                        ([NAN], [0.0, 5.0]), ([1.0], [NAN, 5.0]), ([[1.0]], [0.0, 5.0]), ([1.0], []),
                        (np.zeros(0), [0.0, 5.0]), ([1 + 1j], [0.0, 5.0]), ("1", [0.0, 5.0])]:
        for fn in (springs.segment_matrix, springs.elongation_matrix):
            ok_input = isinstance(torque, list) and torque == [1.0, 2.0] and bps == [0.0, 5.0]
            classify(m, f"{fn.__name__}({_bad_label(torque)}, {bps})", fn, torque, bps, names=("torque", "breakpoint"),
                     check=(lambda x: None) if ok_input else REFUSE)
    for v in [LIN, PWL, 0.01, 0, -0.01, NAN, "0.01", None, [0.01], {"c": 1}, True]:
        ok_input = v is LIN or v is PWL or (type(v) in (int, float) and v in (0.01, 0))
        classify(m, f"as_spring({_bad_label(v)})", springs.as_spring, v, names=("spring", "compliance"),
                 check=None if ok_input else REFUSE)


def _valid_real(v):
    """None (any finite answer is fine) for a finite real scalar or 1-D array, else REFUSE."""
    if isinstance(v, (bool, str)) or v is None:
        return REFUSE
    try:
        a = np.asarray(v)
    except Exception:  # noqa: BLE001
        return REFUSE
    if a.dtype.kind not in "fiu" or a.ndim > 1 or a.size == 0 or not np.all(np.isfinite(a)) or \
            np.max(np.abs(a)) > 1e100:
        return REFUSE
    return None


def _eq(x, y, rel=1e-9, abs_=1e-12):
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape and x.size != y.size:
        raise Wrong(f"shape {x.shape} != {y.shape}")
    if not np.allclose(x.ravel(), y.ravel(), rtol=rel, atol=abs_):
        raise Wrong(f"{_short(x)} != expected {_short(y)}")


def _pwl_elong_quad(s, tau, n=20001):
    g = np.linspace(0.0, tau, n)
    return float(np.trapezoid(s.compliance_at(g), g)) if tau else 0.0


def _pwl_energy_quad(s, tau, n=20001):
    """Complementary energy int_0^tau delta(t) dt (the documented definition of energy_j), by quadrature."""
    g = np.linspace(0.0, tau, n)
    d = np.array([_pwl_elong_quad(s, x, 2001) for x in g[:: (n - 1) // 200]])
    gg = g[:: (n - 1) // 200]
    return float(np.trapezoid(d, gg)) if tau else 0.0


# ----------------------------------------------------------------------------------------------- parameters
ACT_FIELDS = [f.name for f in dataclasses.fields(sd.ActuatorParams)]
THERM_FIELDS = [f.name for f in dataclasses.fields(sd.ThermalParams)]


def test_parameters_table(tmp_path):
    m = "parameters"
    base = ACT.to_dict()
    for f in ACT_FIELDS:
        for v in BAD_SCALARS:
            okv = isinstance(v, float) and math.isfinite(v) and 0 < abs(v) <= 1e100 and v > 0
            outcome_check = None if okv else REFUSE
            if f == "coulomb_nm" and type(v) is float and v == 0.0:
                outcome_check = None  # frictionless transmission is valid
            if f in ("viscous_nm_s_per_rad", "gear_load_coulomb_fraction") and type(v) is float and v == 0.0:
                outcome_check = None  # no viscous friction / a constant gear efficiency: valid
            classify(m, f"ActuatorParams({f}={_bad_label(v)})", sd.ActuatorParams, **{**base, f: v}, names=f,
                     check=outcome_check)
    tb = THERM.__dict__ if not hasattr(THERM, "to_dict") else THERM.to_dict()
    tb = {k: getattr(THERM, k) for k in THERM_FIELDS}
    for f in THERM_FIELDS:
        for v in BAD_SCALARS:
            okv = isinstance(v, float) and math.isfinite(v) and 0 < v <= 1e100
            if f == "ambient_temperature_c":
                okv = isinstance(v, float) and math.isfinite(v) and -273.15 < v < 1e3
            if f == "copper_coefficient_per_k":
                okv = isinstance(v, float) and math.isfinite(v) and 0 <= v < 1
            classify(m, f"ThermalParams({f}={_bad_label(v)})", sd.ThermalParams, **{**tb, f: v}, names=f,
                     check=None if okv else REFUSE)
    for v in ["nope", "", None, 3, "TABLE_I "]:
        classify(m, f"ActuatorParams.preset({v!r})", sd.ActuatorParams.preset, v, names=("preset", "name", str(v)),
                 check=REFUSE)
    for k, v in [("gear_ratio", -1.0), ("bogus", 1.0), ("resistance_ohm", "0.1"), ("coulomb_nm", NAN)]:
        classify(m, f"ActuatorParams.replace({k}={v!r})", ACT.replace, **{k: v}, check=REFUSE)
    for args in [(0.1, 0.2, 100.0), (0.0, 0.2, 100.0), (0.1, -0.2, 100.0), (0.1, 0.2, 0.0), (NAN, 0.2, 100.0),
                 (0.1, 0.2, INF), ("0.1", 0.2, 100.0), (None, 0.2, 100.0), (1e300, 1e300, 1e-300)]:
        valid = args == (0.1, 0.2, 100.0)
        classify(m, f"viscous_from_no_load{args}", parameters.viscous_from_no_load, *args, valid=valid,
                 names=("torque_constant", "no_load_current", "no_load_speed"),
                 check=(lambda b: _eq(b, 0.1 * 0.2 / 100.0)) if valid else REFUSE)
    # files
    files = {
        "ok.yaml": "table_i: table_i\nbig: {preset: table_i, torque_constant_nm_per_a: 0.2}\n",
        "malformed.yaml": "a: [1, 2\nb: 3\n",
        "malformed.json": '{"a": {"preset": "table_i",}',
        "list.yaml": "- table_i\n- table_i\n",
        "scalar.yaml": "42\n",
        "unknown_preset.yaml": "m: nosuchmotor\n",
        "unknown_field.yaml": "m: {preset: table_i, torque_const: 0.2}\n",
        "string_value.yaml": "m: {preset: table_i, gear_ratio: twenty}\n",
        "negative.yaml": "m: {preset: table_i, resistance_ohm: -0.2}\n",
        "nan.yaml": "m: {preset: table_i, resistance_ohm: .nan}\n",
        "inf.yaml": "m: {preset: table_i, inertia_kg_m2: .inf}\n",
        "huge.yaml": "m: {preset: table_i, gear_ratio: 1e300}\n",
        "bool.yaml": "m: {preset: table_i, gear_ratio: yes}\n",
        "missing.yaml": "m: {torque_constant_nm_per_a: 0.1}\n",
        "nested_list.yaml": "m: [1, 2]\n",
        "tabs.yaml": "m:\n\t{preset: table_i}\n",
        "bom.yaml": "\ufeffm: table_i\n",
        "dup.yaml": "m: table_i\nm: table_i\n",
        "binary.yaml": "\x00\x01\x02garbage",
        "empty.yaml": "",
    }
    for name, text in files.items():
        p = tmp_path / name
        p.write_text(text, encoding="utf-8")
        if name == "ok.yaml":
            classify(m, f"load_actuators({name})", parameters.load_actuators, p, valid=True,
                     check=lambda d: _eq(d["big"].torque_constant_nm_per_a, 0.2))
        elif name in ("bom.yaml",):
            classify(m, f"load_actuators({name})", parameters.load_actuators, p, valid=True,
                     check=lambda d: _eq(d["m"].gear_ratio, ACT.gear_ratio))
        elif name == "empty.yaml":
            classify(m, f"load_actuators({name})", parameters.load_actuators, p, names=name,
                     check=lambda d: None if d == {} else REFUSE(d))
        else:
            classify(m, f"load_actuators({name})", parameters.load_actuators, p, names=name, check=REFUSE)
        classify(m, f"read_mapping_file({name})", parameters.read_mapping_file, p, names=name, raw=True,
                 check=None if name in ("ok.yaml", "bom.yaml", "empty.yaml", "unknown_preset.yaml",
                                        "unknown_field.yaml", "string_value.yaml", "negative.yaml", "nan.yaml",
                                        "inf.yaml", "huge.yaml", "bool.yaml", "missing.yaml", "nested_list.yaml")
                 else REFUSE)
    for p in [tmp_path / "nope.yaml", tmp_path, None, 3, tmp_path / "x.txt"]:
        if isinstance(p, Path) and p.suffix == ".txt":
            p.write_text("m: table_i\n")
        classify(m, f"load_actuators({_bad_label(p)})", parameters.load_actuators, p,
                 names=("path", "nope", "fuzz", "x.txt", "file", str(tmp_path.name)),
                 check=None if (isinstance(p, Path) and p.suffix == ".txt") else REFUSE)


# ----------------------------------------------------------------------------------------------- trajectories
def test_trajectories_table():
    m = "trajectories"
    kws = dict(frequency_hz=2.0, position_amplitude_rad=0.04, torque_amplitude_nm=5.0, sample_rate_hz=300.0,
               cycles=1, torque_phase_rad=0.0)
    for k in kws:
        for v in BAD_SCALARS + [1e-300, 1e-310, 7.0, 1e9]:
            def chk(tr, k=k, v=v):
                if not isinstance(tr, LoadTrajectory):
                    raise Wrong("not a trajectory")
                if k == "torque_phase_rad":
                    if isinstance(v, bool) or not isinstance(v, float):
                        raise Wrong(f"accepted {k}={v!r}")
                elif k in ("position_amplitude_rad", "torque_amplitude_nm"):
                    if isinstance(v, bool) or not isinstance(v, float) or abs(v) > 1e100:
                        raise Wrong(f"accepted {k}={v!r}")
                elif k == "cycles":
                    raise Wrong(f"accepted cycles={v!r}")
                elif not (isinstance(v, float) and 0 < v):
                    raise Wrong(f"accepted {k}={v!r}")
            classify(m, f"sinusoid({k}={_bad_label(v)})", LoadTrajectory.sinusoid, **{**kws, k: v}, check=chk)
    good = 0.04 * np.sin(2 * np.pi * TT)
    tq = 5 * np.sin(2 * np.pi * TT)
    cases = {
        "time decreasing": (TT[::-1], good, tq),
        "time non-uniform": (TT + np.r_[0, 1e-3, np.zeros(N - 2)], good, tq),
        "time duplicate": (np.r_[TT[:10], TT[9], TT[11:]], good, tq),
        "time constant": (np.zeros(N), good, tq),
        "length mismatch q": (TT, good[:-1], tq),
        "length mismatch tau": (TT, good, tq[:-3]),
        "2-D position": (TT, np.vstack([good, good]), tq),
        "empty": ([], [], []),
        "one sample": ([0.0], [0.0], [0.0]),
        "two samples": ([0.0, 0.1], [0.0, 0.1], [0.0, 1.0]),
        "NaN position": (TT, np.r_[NAN, good[1:]], tq),
        "inf torque": (TT, good, np.r_[tq[:-1], INF]),
        "huge position": (TT, np.r_[3.7e151, good[1:]], tq),
        "huge torque": (TT, good, 1e300 * np.sin(2 * np.pi * TT)),
        "complex position": (TT, good.astype(complex) + 1j, tq),
        "bool torque": (TT, good, tq > 0),
        "str position": (TT, np.array(["x"] * N), tq),
        "object position": (TT, np.array([object()] * N, dtype=object), tq),
        "None torque": (TT, good, None),
        "open cycle (ramp)": (TT, np.linspace(0, 1, N), tq),
        "half sine": (TT, np.sin(np.pi * TT), 5 * np.sin(np.pi * TT)),
    }
    for name, (t, q, tau) in cases.items():
        classify(m, f"from_samples[{name}]", LoadTrajectory.from_samples, t, q, tau,
                 names=("time_s", "position_rad", "torque_nm", "length", "open", "cycle", "closure", "slope",
                        "samples"), check=REFUSE)
    for name in ("open cycle (ramp)", "half sine"):
        t, q, tau = cases[name]
        classify(m, f"from_samples[{name}, allow_open=True]", LoadTrajectory.from_samples, t, q, tau,
                 allow_open=True, check=_traj_ok)
        classify(m, f"from_samples[{name}, periodic=False]", LoadTrajectory.from_samples, t, q, tau,
                 periodic=False, check=_traj_ok)
    for k, v in [("periodic", "False"), ("periodic", "no"), ("periodic", None), ("periodic", 0), ("allow_open", "no"),
                 ("allow_open", "True"), ("max_harmonic", -1), ("max_harmonic", 2.5), ("max_harmonic", "3"),
                 ("smoothing_window", 0), ("smoothing_window", -3), ("smoothing_window", 1e9),
                 ("closure_tolerance", -0.1), ("closure_tolerance", NAN), ("slope_tolerance", -1.0),
                 ("slope_tolerance", "x"), ("label", 3)]:
        classify(m, f"from_samples({k}={v!r})", LoadTrajectory.from_samples, TT, good, tq, **{k: v}, check=REFUSE)
    # valid degenerate: constant, all zero, zero torque
    for name, (q, tau) in {"constant": (np.full(N, 0.3), np.full(N, 2.0)), "all zero": (np.zeros(N), np.zeros(N)),
                           "zero torque": (good, np.zeros(N))}.items():
        classify(m, f"from_samples[{name}]", LoadTrajectory.from_samples, TT, q, tau, valid=True, check=_traj_ok)
    # constructor
    fields = dict(time_s=SIN2.time_s, position_rad=SIN2.position_rad, velocity_rad_per_s=SIN2.velocity_rad_per_s,
                  acceleration_rad_per_s2=SIN2.acceleration_rad_per_s2, torque_nm=SIN2.torque_nm,
                  torque_rate_nm_per_s=SIN2.torque_rate_nm_per_s, torque_accel_nm_per_s2=SIN2.torque_accel_nm_per_s2)
    for f in fields:
        for v in BAD_ARRAYS:
            classify(m, f"LoadTrajectory({f}={_bad_label(v)})", LoadTrajectory, **{**fields, f: v}, names=(f, "length"),
                     check=REFUSE)
    for v in ["False", "no", None, 1]:
        classify(m, f"LoadTrajectory(periodic={v!r})", LoadTrajectory, **fields, periodic=v, check=REFUSE)
    for k, v in [("position_scale", NAN), ("torque_scale", INF), ("time_scale", 0.0), ("time_scale", -1.0),
                 ("torque_scale", 1e300), ("position_scale", "2"), ("label", 5), ("torque_scale", None)]:
        classify(m, f"scaled({k}={v!r})", SIN2.scaled, **{k: v}, check=REFUSE)
    classify(m, "scaled(torque_scale=0)", SIN2.scaled, torque_scale=0.0, valid=True,
             check=lambda tr: _eq(tr.torque_nm, 0 * SIN2.torque_nm))
    classify(m, "scaled(time_scale=2)", SIN2.scaled, time_scale=2.0, valid=True,
             check=lambda tr: _eq(tr.duration_s, 2 * SIN2.duration_s))
    for v in [0, -1, 2.5, "2", None, True, 10**9]:
        classify(m, f"repeated({v!r})", SIN2.repeated, v, names="cycles", check=REFUSE)
    classify(m, "repeated(3)", SIN2.repeated, 3, valid=True, check=lambda tr: _eq(tr.n_samples, 3 * SIN2.n_samples))
    x = np.sin(2 * np.pi * TT)
    classify(m, "spectral_derivatives(sin)", trajectories.spectral_derivatives, x, TT[1], valid=True,
             check=lambda r: _eq(r[1] if isinstance(r, tuple) else r, 2 * np.pi * np.cos(2 * np.pi * TT), rel=1e-6,
                                 abs_=1e-6))
    for args, kw in [((x, 0.0), {}), ((x, -1.0), {}), ((x, NAN), {}), ((x, "0.1"), {}), ((None, 0.1), {}),
                     ((np.zeros(0), 0.1), {}), ((np.zeros((3, 3)), 0.1), {}), ((x + 1j, 0.1), {}),
                     ((x, 0.1), {"max_harmonic": -2}), ((x, 0.1), {"max_harmonic": 2.5}),
                     ((x, 0.1), {"max_harmonic": "4"}), ((np.r_[x[:-1], NAN], 0.1), {})]:
        classify(m, f"spectral_derivatives({_bad_label(args[0])}, {args[1]!r}, {kw})",
                 trajectories.spectral_derivatives, *args, **kw, names=("x", "dt_s", "max_harmonic"), check=REFUSE)
    classify(m, "cycle_gap(sin)", trajectories.cycle_gap, x, valid=True, check=lambda g: _assert(g < 0.1, g))
    classify(m, "slope_gap(half sine)", trajectories.slope_gap, np.sin(np.pi * TT), valid=True,
             check=lambda g: _assert(g > 0.25, f"half sine slope gap {g}"))
    for v in BAD_ARRAYS:
        classify(m, f"cycle_gap({_bad_label(v)})", trajectories.cycle_gap, v, names="x",
                 check=None if isinstance(v, np.ndarray) and v.shape == (7,) else REFUSE)
        classify(m, f"slope_gap({_bad_label(v)})", trajectories.slope_gap, v, names="x",
                 check=None if isinstance(v, np.ndarray) and v.shape == (7,) else REFUSE)
    for w in [0, -1, 2.5, "3", 10**6]:
        classify(m, f"slope_gap(window={w!r})", trajectories.slope_gap, x, window=w, check=REFUSE)


def _assert(cond, what):
    if not cond:
        raise Wrong(str(what))


def _traj_ok(tr):
    if not isinstance(tr, LoadTrajectory):
        raise Wrong(f"not a trajectory: {_short(tr)}")


# ----------------------------------------------------------------------------------------------- model / energy
BAD_TRAJ = [None, "sinusoid", 3.0, SIN2.position_rad, {"time_s": [0, 1]}]
BAD_ACT = [None, "table_i", ACT.to_dict(), 1.0, THERM]
BAD_SPRING = [None, "0.008", NAN, -0.008, INF, 1e300, [0.008, 0.01], {"c": 1}, True, 1 + 1j]


def test_model_energy_table():
    mods = {"model": model, "energy": energy}
    traj_fns = {"model": ["compliance_samples", "elongation_rad"]}
    full = {"model": ["motor_position_rad", "motor_velocity_rad_per_s", "motor_acceleration_rad_per_s2",
                      "motor_torque_nm", "motor_current_a", "supply_voltage_v", "electrical_power_w"],
            "energy": ["energy_exact", "energy_convex", "energy_frictionless", "approximation_gap"]}
    for mname, names in traj_fns.items():
        for n in names:
            fn = getattr(model, n)
            for t in BAD_TRAJ:
                classify(mname, f"{n}(traj={_bad_label(t)})", fn, t, LIN, names="traj", check=REFUSE)
            for s in BAD_SPRING:
                classify(mname, f"{n}(spring={_bad_label(s)})", fn, SIN2, s, names=("spring", "compliance"),
                         check=None if isinstance(s, float) and 0 <= s <= 1e6 else REFUSE)
    for mname, names in full.items():
        for n in names:
            fn = getattr(mods[mname], n)
            for t in BAD_TRAJ:
                classify(mname, f"{n}(traj={_bad_label(t)})", fn, t, ACT, LIN, names="traj", check=REFUSE)
            for a in BAD_ACT:
                classify(mname, f"{n}(actuator={_bad_label(a)})", fn, SIN2, a, LIN, names="actuator", check=REFUSE)
            for s in BAD_SPRING:
                classify(mname, f"{n}(spring={_bad_label(s)})", fn, SIN2, ACT, s, names=("spring", "compliance"), check=REFUSE)
            for tr, lab in [(ZERO_TORQUE, "zero torque"), (CONSTANT, "constant"), (ALL_ZERO, "all zero")]:
                classify(mname, f"{n}({lab})", fn, tr, ACT, LIN, valid=True)
        if mname == "model":
            for n in ("motor_torque_nm", "motor_current_a", "supply_voltage_v", "electrical_power_w"):
                for v in ["False", "no", None, 0, 1.0]:
                    classify(mname, f"{n}(friction={v!r})", getattr(model, n), SIN2, ACT, LIN, friction=v,
                             check=REFUSE)
    # independent checks of energy_exact
    for tr, lab in [(SIN1, "sin1"), (SIN2, "sin2"), (SIN4, "sin4"), (ZERO_TORQUE, "zero torque"),
                    (CONSTANT, "constant"), (ALL_ZERO, "all zero")]:
        for c in [0.0, 0.004, 0.008, 0.02]:
            classify("energy", f"energy_exact({lab}, {c})", energy.energy_exact, tr, ACT, c, valid=True,
                     check=lambda e, tr=tr, c=c: _assert(close(e, linear_energy(tr, ACT, c)),
                                                         f"{e} vs {linear_energy(tr, ACT, c)}"))
        cs = np.array([0.0, 0.004, 0.008, 0.02])
        classify("energy", f"energy_exact_curve({lab})", energy.energy_exact_curve, tr, ACT, cs, valid=True,
                 check=lambda e, tr=tr: _eq(e, [linear_energy(tr, ACT, c) for c in cs], rel=1e-6, abs_=1e-9))
        classify("energy", f"energy_convex_curve({lab})", energy.energy_convex_curve, tr, ACT, cs, valid=True,
                 check=lambda e, tr=tr: _eq(e, [energy.energy_convex(tr, ACT, c) for c in cs], rel=1e-6, abs_=1e-9))
    for v in BAD_ARRAYS + [[-0.01, 0.01], [1e300]]:
        for fn in (energy.energy_exact_curve, energy.energy_convex_curve):
            classify("energy", f"{fn.__name__}({_bad_label(v)})", fn, SIN2, ACT, v, names="compliance",
                     check=REFUSE if _valid_real(v) is REFUSE or np.any(np.asarray(v, dtype=float) < 0) else None)
    classify("energy", "energy_coefficients(sin2)", energy.energy_coefficients, SIN2, ACT, valid=True)
    for t, a in [(None, ACT), (SIN2, None), ("x", ACT), (SIN2, "table_i")]:
        classify("energy", f"energy_coefficients({_bad_label(t)}, {_bad_label(a)})", energy.energy_coefficients, t, a,
                 names=("traj", "actuator"), check=REFUSE)
    coef = energy.energy_coefficients(SIN2, ACT)
    classify("energy", "eq9_per_sample(0.008)", energy.eq9_per_sample, coef, 0.008, valid=True,
             check=lambda e: _assert(close(float(np.sum(e)) * coef.dt_s, energy.energy_convex(SIN2, ACT, 0.008)),
                                     "eq9 sum != energy_convex"))
    for alpha in [NAN, INF, "0.008", None, np.zeros((2, 2, 2)), 1 + 1j, np.ones(5)]:
        classify("energy", f"eq9_per_sample(alpha={_bad_label(alpha)})", energy.eq9_per_sample, coef, alpha,
                 names="alpha", check=REFUSE)
    for cv in ["no", "False", None]:
        classify("energy", f"eq9_per_sample(coulomb={cv!r})", energy.eq9_per_sample, coef, 0.008, coulomb=cv,
                 check=REFUSE)
    classify("energy", "eq9_per_sample(coef=None)", energy.eq9_per_sample, None, 0.008, names="coef", check=REFUSE)
    classify("energy", "EnergyCoefficients(nan dt)", energy.EnergyCoefficients, **{**coef.__dict__, "dt_s": NAN},
             names="dt_s", check=REFUSE)
    # electrical_energy_per_cycle
    t = np.arange(600) / 300.0
    i = np.ones(600)
    classify("energy", "electrical_energy_per_cycle(1 A, 2 V, 1 Hz)", energy.electrical_energy_per_cycle, t, i, 2 * i,
             1.0, valid=True, check=lambda e: _eq(e, [2.0, 2.0], rel=1e-2))
    for args in [(t[::-1], i, i, 1.0), (t, i[:-1], i, 1.0), (t, i, i, 0.0), (t, i, i, -1.0), (t, i, i, NAN),
                 (t, np.r_[NAN, i[1:]], i, 1.0), (t, i, i, 1000.0), (None, i, i, 1.0), (t, i, "v", 1.0),
                 (np.zeros(0), [], [], 1.0), (t, i + 1j, i, 1.0), (t, i, i, "1")]:
        classify("energy", f"electrical_energy_per_cycle({_bad_label(args[0])}, {_bad_label(args[1])}, "
                 f"{_bad_label(args[2])}, {args[3]!r})", energy.electrical_energy_per_cycle, *args,
                 names=("time_s", "current_a", "voltage_v", "frequency_hz", "length"), check=REFUSE)
    # eq1 / eq5 / signs
    dq = model.motor_velocity_rad_per_s(SIN2, ACT, LIN)
    ddq = model.motor_acceleration_rad_per_s2(SIN2, ACT, LIN)
    classify("model", "eq1_torque_nm(sin2)", model.eq1_torque_nm, ddq, dq, SIN2.torque_nm, ACT,
             model.standstill_threshold_rad_per_s(SIN2, ACT), valid=True,
             check=lambda tau: _eq(tau, model.motor_torque_nm(SIN2, ACT, LIN, friction=True), rel=1e-6, abs_=1e-6))
    for args, nm in [((ddq, dq, SIN2.torque_nm, None), "actuator"), ((ddq, dq, SIN2.torque_nm, ACT, NAN), "threshold"),
                     ((ddq, dq, SIN2.torque_nm, ACT, -1.0), "threshold"), ((ddq, dq[:-1], SIN2.torque_nm, ACT), "shape"),
                     ((None, dq, SIN2.torque_nm, ACT), "acceleration"), (("a", dq, SIN2.torque_nm, ACT), "acceleration"),
                     ((ddq, dq, SIN2.torque_nm + 1j, ACT), "torque"), ((ddq, np.r_[NAN, dq[1:]], SIN2.torque_nm, ACT),
                                                                        "velocity")]:
        classify("model", f"eq1_torque_nm({nm})", model.eq1_torque_nm, *args,
                 names=(nm, "motor_velocity", "motor_acceleration", "load_torque", "broadcast"), check=REFUSE)
    classify("model", "eq1_torque_nm(friction='no')", model.eq1_torque_nm, ddq, dq, SIN2.torque_nm, ACT,
             friction="no", check=REFUSE)
    classify("model", "eq5_voltage_v(1,2,0.1,0.2)", model.eq5_voltage_v, 1.0, 2.0, 0.1, 0.2, valid=True,
             check=lambda v: _eq(v, 0.2 * 1.0 / 0.1 + 0.1 * 2.0))
    for args in [(1.0, 2.0, 0.0, 0.2), (1.0, 2.0, -0.1, 0.2), (1.0, 2.0, NAN, 0.2), (1.0, 2.0, 0.1, -0.2),
                 ("1", 2.0, 0.1, 0.2), (1.0, None, 0.1, 0.2), (1e300, 2.0, 1e-300, 1e300), (1.0, 2.0, 0.1, INF)]:
        classify("model", f"eq5_voltage_v{args}", model.eq5_voltage_v, *args,
                 names=("torque", "motor_velocity", "torque_constant", "resistance"), check=REFUSE)
    classify("model", "coulomb_sign([-1,0,1e-12,2], 1e-9)", model.coulomb_sign, [-1.0, 0.0, 1e-12, 2.0], 1e-9,
             valid=True, check=lambda s: _eq(s, [-1, 0, 0, 1]))
    for args in [([1.0], NAN), ([1.0], -1.0), ([NAN], 0.0), (None, 0.0), (["a"], 0.0), ([1.0], "0"), ([1 + 1j], 0.0)]:
        classify("model", f"coulomb_sign{args}", model.coulomb_sign, *args,
                 names=("motor_velocity", "threshold"), check=REFUSE)
    classify("model", "velocity_sign(dq, sin2)", model.velocity_sign, dq, SIN2, ACT, valid=True,
             check=lambda s: _eq(s, np.sign(dq) * (np.abs(dq) > 1e-9 * ACT.gear_ratio *
                                                   np.max(np.abs(SIN2.velocity_rad_per_s)))))
    for args, nm in [((dq, None, ACT), "traj"), ((dq, SIN2, None), "actuator"), ((None, SIN2, ACT), "dq"),
                     ((np.r_[NAN, dq[1:]], SIN2, ACT), "dq")]:
        classify("model", f"velocity_sign({nm})", model.velocity_sign, *args, names=(nm, "velocity"), check=REFUSE)
    classify("model", "standstill_threshold(all zero)", model.standstill_threshold_rad_per_s, ALL_ZERO, ACT,
             valid=True, check=lambda v: _assert(v >= 0, v))
    for args, nm in [((None, ACT), "traj"), ((SIN2, None), "actuator")]:
        classify("model", f"standstill_threshold({nm}=None)", model.standstill_threshold_rad_per_s, *args, names=nm,
                 check=REFUSE)


# ----------------------------------------------------------------------------------------------- design
def test_design_table():
    m = "design"
    for t in BAD_TRAJ + [[], [None], [design.Task(SIN2)] + [3]]:
        classify(m, f"design_spring(traj={_bad_label(t)})", design_spring, t, ACT, names=("traj", "task"),
                 check=REFUSE)
    for a in BAD_ACT:
        classify(m, f"design_spring(actuator={_bad_label(a)})", design_spring, SIN2, a, names="actuator", check=REFUSE)
    bad_kw = [("objective", "power"), ("objective", None), ("objective", 3), ("segments", 0), ("segments", -3),
              ("segments", 2.5), ("segments", "4"), ("segments", True), ("segments", 10**7),
              ("weights", [1.0, 2.0]), ("weights", [-1.0]), ("weights", [NAN]), ("weights", [0.0]), ("weights", "1"),
              ("breakpoints_nm", [5.0, 0.0, -5.0]), ("breakpoints_nm", [0.0, 0.0, 5.0]), ("breakpoints_nm", [NAN, 0, 5]),
              ("breakpoints_nm", "x"), ("breakpoints_nm", [[-6.0, 6.0]]),
              ("max_velocity_rad_per_s", -1.0), ("max_velocity_rad_per_s", 0.0), ("max_velocity_rad_per_s", NAN),
              ("max_velocity_rad_per_s", "False"), ("max_velocity_rad_per_s", "no"), ("max_velocity_rad_per_s", INF),
              ("velocity_norm", "max"), ("velocity_norm", 0.5), ("velocity_norm", NAN), ("velocity_norm", None),
              ("max_elongation_rad", 0.0), ("max_elongation_rad", -0.1), ("max_elongation_rad", NAN),
              ("max_elongation_rad", "0.1"), ("max_elongation_rad", True), ("max_torque_nm", -1.0),
              ("max_torque_nm", "True"), ("max_torque_nm", NAN), ("max_voltage_v", 0.0), ("max_voltage_v", "yes"),
              ("max_power_w", -5.0), ("max_power_w", NAN), ("power_bound_beta", -1.0),
              ("min_compliance_rad_per_nm", -0.01), ("min_compliance_rad_per_nm", NAN),
              ("min_compliance_rad_per_nm", "0"), ("max_compliance_rad_per_nm", 0.0),
              ("max_compliance_rad_per_nm", -1.0), ("max_compliance_rad_per_nm", INF),
              ("compliance_tolerance", -0.1), ("compliance_tolerance", 1.5), ("compliance_tolerance", NAN),
              ("aggregate", "mean"), ("aggregate", None), ("method", "fast"), ("method", None), ("solver", "NOPE"),
              ("solver", 3)]
    for k, v in bad_kw:
        kw = {k: v}
        if k == "power_bound_beta":
            kw["max_power_w"] = 50.0
        if k == "velocity_norm":
            kw["max_velocity_rad_per_s"] = True
        classify(m, f"design_spring(sin2, {k}={v!r})", design_spring, SIN2, ACT, **kw,
                 names=(k, "weight") if k == "weights" else k, check=REFUSE, isolate=(k, v) == ("segments", 10**7))
    # contradictory constraints
    for kw in [dict(min_compliance_rad_per_nm=0.02, max_compliance_rad_per_nm=0.01),
               dict(max_elongation_rad=1e-6, max_velocity_rad_per_s=1e-3),
               dict(max_elongation_rad=1e-9, max_velocity_rad_per_s=1e-9, segments=4),
               dict(max_velocity_rad_per_s=1e-6), dict(max_torque_nm=1e-6), dict(max_voltage_v=1e-6),
               dict(min_compliance_rad_per_nm=0.5, max_elongation_rad=0.01)]:
        for method in ("auto", "cvxpy"):
            lab = ", ".join(f"{k}={v!r}" for k, v in kw.items())
            classify(m, f"design_spring(sin2, {lab}, method={method})", design_spring, SIN2, ACT, **kw, method=method,
                     names=tuple(kw) + ("compliance",), check=design_check(SIN2, **_bounds(kw)))
    # tight but feasible bounds must be met (defect 5)
    for seg in (1, 4):
        for method in ("auto", "cvxpy"):
            for me in (1e-9, 1e-6, 1e-3, 0.01):
                # a nonlinear spring's default floor (1e-6 rad/(N·m)) is lifted so that the rigid spring is allowed
                kw = dict(max_elongation_rad=me, segments=seg, method=method,
                          **({"min_compliance_rad_per_nm": 0.0} if seg > 1 else {}))
                # feasible (the rigid spring meets any elongation bound): a refusal is refused-valid, not a pass
                classify(m, f"design_spring(sin2, max_elongation_rad={me}, segments={seg}, method={method})",
                         design_spring, SIN2, ACT, **kw, valid=True,
                         check=design_check(SIN2, max_elongation_rad=me))
            if seg > 1:  # with the default floor, an elongation bound below the floor's elongation is a named conflict
                classify(m, f"design_spring(sin2, max_elongation_rad=1e-9, segments={seg}, method={method}, default floor)",
                         design_spring, SIN2, ACT, max_elongation_rad=1e-9, segments=seg, method=method,
                         names=("min_compliance_rad_per_nm", "max_elongation_rad"), check=REFUSE)
            kw = dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15), max_torque_nm=True,
                      max_voltage_v=True, segments=seg, method=method)
            classify(m, f"design_spring(sin4, all bounds, segments={seg}, method={method})", design_spring, SIN4, ACT,
                     **kw, valid=True, check=design_check(SIN4, **_bounds(kw)))
    # tasks with bad weights
    tks = [design.Task(SIN1, name="a"), design.Task(SIN2, name="b")]
    for w in ([1.0], [-1.0, 1.0], [NAN, 1.0], [0.0, 0.0], ["1", "2"], [1.0, INF]):
        classify(m, f"design_spring(2 tasks, weights={w!r})", design_spring, tks, ACT, weights=w, names="weight",
                 check=REFUSE)
    classify(m, "design_spring(2 tasks)", design_spring, tks, ACT, valid=True, check=design_check(tks))
    # a zero weight is valid: the task's constraints hold, its energy is not counted
    classify(m, "Task(weight=0.0)", design.Task, trajectory=SIN2, weight=0.0, valid=True,
             check=lambda t: _assert(t.weight == 0.0, t))
    # one segment with any breakpoints is a linear spring (the outer segments extend to ±inf)
    classify(m, "design_spring(sin2, segments=1, breakpoints_nm=[-1, 1])", design_spring, SIN2, ACT,
             breakpoints_nm=[-1.0, 1.0], valid=True,
             check=lambda d: _assert(d.compliance_rad_per_nm == design_spring(SIN2, ACT).compliance_rad_per_nm, d))
    for k, v in [("weight", -1.0), ("weight", NAN), ("weight", "1"), ("trajectory", None),
                 ("actuator", "table_i"), ("name", 3), ("trajectory", "sinusoid")]:
        kw = {"trajectory": SIN2, k: v}
        classify(m, f"Task({k}={v!r})", design.Task, **kw, names=k, check=REFUSE)
    for args in [(SIN2, 0), (SIN2, -1), (SIN2, 2.5), (None, 4), ("x", 4), (SIN2, "4"), (ALL_ZERO, 4)]:
        classify(m, f"default_breakpoints({_bad_label(args[0])}, {args[1]!r})", design.default_breakpoints, *args,
                 names=("segments", "tasks_or_traj", "traj", "torque"), check=REFUSE)
    classify(m, "default_breakpoints(sin2, 4)", design.default_breakpoints, SIN2, 4, valid=True,
             check=lambda b: _assert(len(b) == 5 and np.all(np.diff(b) > 0), b))
    for k, v in [("max_elongation_rad", -1.0), ("max_velocity_rad_per_s", "yes"), ("velocity_norm", "x"),
                 ("max_torque_nm", NAN), ("compliance_tolerance", -1.0)]:
        kw = {k: v}
        if k == "velocity_norm":
            kw["max_velocity_rad_per_s"] = True
        classify(m, f"constraint_values({k}={v!r})", constraint_values, LIN, SIN2, ACT, **kw, names=k, check=REFUSE)
    for s, t, a in [(None, SIN2, ACT), (LIN, None, ACT), (LIN, SIN2, None), ("x", SIN2, ACT)]:
        classify(m, f"constraint_values({_bad_label(s)}, {_bad_label(t)}, {_bad_label(a)})", constraint_values, s, t,
                 a, names=("spring", "traj", "actuator"), check=REFUSE)
    classify(m, "constraint_values(LIN, sin2, elong 0.1)", constraint_values, LIN, SIN2, ACT, max_elongation_rad=0.1,
             valid=True, check=lambda cv: _eq(cv["max_elongation_rad"][0], np.max(np.abs(0.008 * SIN2.torque_nm))))
    for k in ("InfeasibleDesignError", "SolverError"):
        cls = getattr(design, k)
        classify(m, f"{k}('msg', ['x'])", cls, "msg", ["x"], valid=True, check=lambda e: None)


def _bounds(kw):
    keys = ("max_elongation_rad", "max_velocity_rad_per_s", "max_torque_nm", "max_voltage_v")
    out = {k: kw[k] for k in keys if k in kw}
    if out.get("max_torque_nm") is True:
        out["max_torque_nm"] = ACT.continuous_torque_nm
    if out.get("max_voltage_v") is True:
        out["max_voltage_v"] = ACT.voltage_v
    if "min_compliance_rad_per_nm" in kw:
        out["min_c"] = kw["min_compliance_rad_per_nm"]
    if "max_compliance_rad_per_nm" in kw:
        out["max_c"] = kw["max_compliance_rad_per_nm"]
    return out


def _agree(tr, label, **kw):
    """Exact and CVXPY answer a valid degenerate problem with the same objective; both feasible."""
    res = {}

    def run(method):
        d = design_spring(tr, ACT, method=method, **kw)
        check_design(d, tr, **_bounds(kw))
        res[method] = d
        return d

    # method="exact" solves linear springs only (documented); for segments > 1 compare "auto" with "cvxpy"
    first = "exact" if kw.get("segments", 1) == 1 else "auto"
    for method in (first, "cvxpy"):
        classify("design", f"design_spring({label}, method={method})", run, method, valid=True)
    if len(res) == 2:
        a, b = res[first].objective_value, res["cvxpy"].objective_value
        classify("design", f"design_spring({label}): exact vs cvxpy objective",
                 lambda: _assert(close(a, b, 1e-6, 1e-9), f"exact {a!r} != cvxpy {b!r}"), valid=False)
    return res


def test_design_degenerate_valid():
    # zero torque and constant trajectories: flat objective -> smallest feasible compliance, not unique
    for tr, lab in [(ZERO_TORQUE, "zero torque"), (CONSTANT, "constant"), (ALL_ZERO, "all zero")]:
        for kw in ({}, {"min_compliance_rad_per_nm": 0.003}, {"max_elongation_rad": 0.05}):
            res = _agree(tr, f"{lab}, {kw}", **kw)
            d = res.get("exact")
            if d is not None:
                want = kw.get("min_compliance_rad_per_nm", 0.0)
                classify("design", f"design_spring({lab}, {kw}) tie-break", lambda d=d, want=want: (
                    _assert(d.optimum_unique is False, f"optimum_unique={d.optimum_unique!r}"),
                    _eq(d.spring.compliance_rad_per_nm, want)))
    # optimum at a bound (unconstrained optimum of sinusoid(2) is 0.008)
    for kw in ({"max_compliance_rad_per_nm": 0.004}, {"min_compliance_rad_per_nm": 0.012},
               {"max_elongation_rad": 0.02}, {"max_compliance_rad_per_nm": 0.008}):
        res = _agree(SIN2, f"sin2, {kw}", **kw)
        d = res.get("exact")
        if d is not None and "max_elongation_rad" not in kw:
            want = list(kw.values())[0]
            classify("design", f"design_spring(sin2, {kw}) at the bound",
                     lambda d=d, want=want: _eq(d.spring.compliance_rad_per_nm, want, rel=1e-6))
    # the motor never moves: sinusoid(f) at alpha = A_q/A_tau (optimum at 2 Hz)
    res = _agree(SIN2, "sin2 (motor at rest)")
    d = res.get("exact")
    if d is not None:
        classify("design", "sin2 optimum: motor at rest", lambda: _assert(
            np.max(np.abs(model.motor_velocity_rad_per_s(SIN2, ACT, d.spring))) < 1e-6, "motor moves"))
        classify("tasks", "monte_carlo(optimum of sin2, no tolerance) == energy_exact", tasks.monte_carlo, d.spring,
                 SIN2, ACT, draws=20, valid=True,
                 check=lambda r: _eq(r.energy_j, np.full(20, energy.energy_exact(SIN2, ACT, d.spring)), rel=1e-9))
    # one-sample-per-segment spring (8 distinct torques, 8 segments)
    n = 8
    t = _t(n)
    w = 2 * np.pi
    classify("trajectories", "from_samples(8-sample periodic sine)", LoadTrajectory.from_samples, t,
             0.05 * np.sin(w * t), 5 * np.sin(w * t + 0.3), valid=True, check=_traj_ok)
    n = 16
    t = _t(n)
    tr = LoadTrajectory(time_s=t, position_rad=0.05 * np.sin(w * t), velocity_rad_per_s=0.05 * w * np.cos(w * t),
                        acceleration_rad_per_s2=-0.05 * w**2 * np.sin(w * t), torque_nm=5 * np.sin(w * t + 0.3),
                        torque_rate_nm_per_s=5 * w * np.cos(w * t + 0.3),
                        torque_accel_nm_per_s2=-5 * w**2 * np.sin(w * t + 0.3), periodic=True, label="16 samples")
    srt = np.sort(tr.torque_nm)
    bp = np.concatenate([[srt[0] - 1.0], (srt[1:] + srt[:-1]) / 2, [srt[-1] + 1.0]])
    _agree(tr, "one sample per segment", segments=n, breakpoints_nm=bp)
    _agree(tr, "one sample per segment, elongation bound", segments=n, breakpoints_nm=bp, max_elongation_rad=0.01)


# ----------------------------------------------------------------------------------------------- thermal / friction
def test_thermal_friction_table():
    m = "thermal"
    ss = thermal.steady_state_temperature(3.0, ACT, THERM)
    classify(m, "winding_temperature([0, 1e20], 3 A) == steady state", thermal.winding_temperature,
             np.array([0.0, 1e20]), np.array([3.0, 3.0]), ACT, THERM, valid=True,
             check=lambda r: _eq(r.winding_c[-1], ss[0], rel=1e-6))
    for cur in (0.0, 1.0, 3.0):
        classify(m, f"winding_temperature_constant_current({cur}, 1e9 s)", thermal.winding_temperature_constant_current,
                 cur, 1e9, ACT, THERM, valid=True,
                 check=lambda r, cur=cur: _eq(r.winding_c[-1], thermal.steady_state_temperature(cur, ACT, THERM)[0],
                                              rel=1e-6))
    run = thermal.runaway_current_a(ACT, THERM)
    classify(m, "runaway_current_a(table_i)", thermal.runaway_current_a, ACT, THERM, valid=True,
             check=lambda i: _assert(i > 0, i))
    for cur in (0.999 * run, 1.001 * run, 60.0, 1e6, -3.0):
        classify(m, f"steady_state_temperature({cur:.6g})", thermal.steady_state_temperature, cur, ACT, THERM,
                 names=("current", "runaway"), check=None if abs(cur) < run else REFUSE)
        classify(m, f"winding_temperature_constant_current({cur:.6g}, 3600)",
                 thermal.winding_temperature_constant_current, cur, 3600.0, ACT, THERM, names=("current", "runaway"),
                 check=(lambda r: _assert(np.max(r.winding_c) < thermal.MODEL_CEILING_C, np.max(r.winding_c)))
                 if abs(cur) < run else REFUSE)
    for args, nm in [((NAN, 10.0), "current"), ((1.0, 0.0), "duration"), ((1.0, -1.0), "duration"),
                     ((1.0, INF), "duration"), (("1", 10.0), "current"), ((1.0, 10.0, ACT, THERM, 1), "n_points"),
                     ((1.0, 10.0, ACT, THERM, 2.5), "n_points"), ((1.0, 10.0, None, THERM), "actuator"),
                     ((1.0, 10.0, ACT, None), "thermal"), ((1.0, 1e300), "duration"), ((1e300, 10.0), "current")]:
        full = args if len(args) > 2 else args + (ACT, THERM)
        classify(m, f"winding_temperature_constant_current{nm}{args[:2]}", thermal.winding_temperature_constant_current,
                 *full, names=(nm, "runaway"), check=REFUSE)
    t = np.linspace(0, 100, 11)
    i = np.ones(11)
    for args, nm in [((t[::-1], i), "time_s"), ((t, i[:-1]), "length"), ((t, np.r_[NAN, i[1:]]), "current"),
                     ((np.r_[t[:5], t[4], t[6:]], i), "time_s"), ((None, i), "time_s"), ((t, None), "current"),
                     ((t, i + 1j), "current"), ((np.zeros(0), []), "time_s"), ((t, i * 1e300), "current"),
                     ((np.array([0.0, 1e50]), np.array([3.0, 3.0])), "runaway")]:
        classify(m, f"winding_temperature({nm}, {_bad_label(args[0])})", thermal.winding_temperature, *args, ACT,
                 THERM, names=(nm, "time_s", "current"),
                 check=REFUSE if nm != "runaway" else
                 (lambda r: _eq(r.winding_c[-1], ss[0], rel=1e-6)))
    for k, v in [("initial_winding_c", NAN), ("initial_winding_c", -300.0), ("initial_housing_c", "25"),
                 ("initial_housing_c", INF), ("initial_winding_c", 1e300)]:
        classify(m, f"winding_temperature({k}={v!r})", thermal.winding_temperature, t, i, ACT, THERM, **{k: v},
                 check=REFUSE)
    for a, th in [(None, THERM), (ACT, None), ("x", THERM), (ACT, ACT)]:
        classify(m, f"runaway_current_a({_bad_label(a)}, {_bad_label(th)})", thermal.runaway_current_a, a, th,
                 names=("actuator", "thermal"), check=REFUSE)
    # friction
    m = "friction"
    rng = np.random.default_rng(0)
    v = np.r_[np.linspace(-50, -1, 60), np.linspace(1, 50, 60)]
    true_c, true_b, r = 0.05, 0.002, ACT.gear_ratio
    spring_t = rng.normal(0, 1, v.size)
    sensor = friction.spring_side_torque_nm(spring_t, v, r, true_c, true_b)
    classify(m, "identify_friction(noise-free)", friction.identify_friction, sensor, spring_t, v, r, valid=True,
             check=lambda f: (_eq(f.coulomb_nm, true_c, rel=1e-6, abs_=1e-9),
                              _eq(f.viscous_nm_s_per_rad, true_b, rel=1e-6, abs_=1e-9)))
    two = np.r_[np.full(60, -5.0), np.full(60, 5.0)]
    bad_cases = [
        ("two opposite speeds", (friction.spring_side_torque_nm(spring_t, two, r, 0.05, 0.002), spring_t, two, r), {}),
        ("single speed", (sensor, spring_t, np.full(120, 3.0), r), {}),
        ("length mismatch", (sensor[:-1], spring_t, v, r), {}),
        ("NaN sensor", (np.r_[NAN, sensor[1:]], spring_t, v, r), {}),
        ("gear_ratio 0", (sensor, spring_t, v, 0.0), {}),
        ("gear_ratio -1", (sensor, spring_t, v, -1.0), {}),
        ("gear_ratio str", (sensor, spring_t, v, "20"), {}),
        ("deadband negative", (sensor, spring_t, v, r), {"velocity_deadband_rad_per_s": -1.0}),
        ("deadband huge", (sensor, spring_t, v, r), {"velocity_deadband_rad_per_s": 1e9}),
        ("min_samples 0", (sensor, spring_t, v, r), {"min_samples_per_direction": 0}),
        ("min_samples 2.5", (sensor, spring_t, v, r), {"min_samples_per_direction": 2.5}),
        ("current without actuator", (sensor, spring_t, v, r), {"current_a": np.ones(120)}),
        ("zero velocity", (sensor, spring_t, np.zeros(120), r), {}),
        ("empty", ([], [], [], r), {}),
        ("None", (None, spring_t, v, r), {}),
        ("complex", (sensor + 1j, spring_t, v, r), {}),
        ("2-D", (np.vstack([sensor, sensor]), spring_t, v, r), {}),
        ("huge", (sensor * 1e300, spring_t, v, r), {}),
    ]
    for lab, args, kw in bad_cases:
        classify(m, f"identify_friction[{lab}]", friction.identify_friction, *args, **kw,
                 names=("sensor_torque", "spring_torque", "motor_velocity", "gear_ratio", "velocity_deadband",
                        "min_samples", "current_a", "actuator", "speed", "velocit", "length", "direction"),
                 check=REFUSE)
    for args, nm in [((spring_t, v, 0.0, 0.05, 0.002), "gear_ratio"), ((spring_t, v, r, NAN, 0.002), "coulomb"),
                     ((spring_t, v[:-1], r, 0.05, 0.002), "length"), ((None, v, r, 0.05, 0.002), "spring_torque"),
                     ((spring_t, v, r, 0.05, "x"), "viscous")]:
        classify(m, f"spring_side_torque_nm({nm})", friction.spring_side_torque_nm, *args,
                 names=(nm, "spring_torque", "motor_velocity"), check=REFUSE)
    i_ = np.ones(120)
    classify(m, "motor_side_torque_nm(ok)", friction.motor_side_torque_nm, i_, v, np.zeros(120), ACT, valid=True)
    for args, nm in [((i_, v, np.zeros(120), None), "actuator"), ((i_[:-1], v, np.zeros(120), ACT), "length"),
                     ((i_, v, np.zeros(120), ACT, -1.0), "motor_viscous"), ((None, v, np.zeros(120), ACT), "current"),
                     ((np.r_[NAN, i_[1:]], v, np.zeros(120), ACT), "current")]:
        classify(m, f"motor_side_torque_nm({nm})", friction.motor_side_torque_nm, *args,
                 names=(nm, "current_a", "motor_velocity", "motor_acceleration"), check=REFUSE)


# ----------------------------------------------------------------------------------------------- baselines / tasks
def test_baselines_tasks_table():
    m = "baselines"
    classify(m, "natural_dynamics_compliance(sin2)", baselines.natural_dynamics_compliance, SIN2, valid=True,
             check=lambda c: _assert(c >= 0, c))
    for t in BAD_TRAJ + [ZERO_TORQUE, ALL_ZERO]:
        classify(m, f"natural_dynamics_compliance({_bad_label(t)})", baselines.natural_dynamics_compliance, t,
                 names=("traj", "torque"), check=REFUSE if not isinstance(t, LoadTrajectory) else None)
    cs = np.linspace(0.0, 0.02, 41)
    classify(m, "grid_search(sin2)", baselines.grid_search, SIN2, ACT, cs, valid=True,
             check=lambda g: _eq(g.energy_j, min(linear_energy(SIN2, ACT, c) for c in cs), rel=1e-6))
    for c in BAD_ARRAYS + [[-0.01, 0.01], [0.01]]:
        classify(m, f"grid_search(compliances={_bad_label(c)})", baselines.grid_search, SIN2, ACT, c,
                 names="compliance", check=None if (isinstance(c, np.ndarray) and c.shape == (7,)) or (isinstance(c, list) and c == [0.01])
                 else REFUSE)
    for t, a in [(None, ACT), (SIN2, None)]:
        classify(m, "grid_search(None)", baselines.grid_search, t, a, cs, names=("traj", "actuator"), check=REFUSE)
    classify(m, "nonlinear_optimization(sin2, [0.004])", baselines.nonlinear_optimization, SIN2, ACT, [[0.004]],
             valid=True, check=lambda r: _assert(r.best_energy_j <= linear_energy(SIN2, ACT, 0.004) + 1e-12, r))
    for kw in [dict(starts=[]), dict(starts=None), dict(starts=[[NAN]]), dict(starts=[["a"]]), dict(starts=[[0.01, 0.02]]),
               dict(starts=[[0.01]], segments=0), dict(starts=[[0.01]], method="nope"),
               dict(starts=[[0.01, 0.01]], segments=2, breakpoints_nm=[5.0, 0.0, -5.0]), dict(starts=[[-0.01]]),
               dict(starts=[[0.01]], segments="1")]:
        classify(m, f"nonlinear_optimization({kw})", baselines.nonlinear_optimization, SIN2, ACT, **kw,
                 names=tuple(kw) + ("start",), check=REFUSE if kw.get("starts") != [[-0.01]] else
                 (lambda r: _assert(np.all(np.asarray(r.best) >= 0), r.best)))
    # tasks
    m = "tasks"
    for kw in [dict(draws=0), dict(draws=-5), dict(draws=2.5), dict(chunk=0), dict(chunk=-1), dict(chunk="10"),
               dict(seed=-1), dict(seed="x"), dict(spring_tolerance=-0.1), dict(spring_tolerance=NAN),
               dict(spring_tolerance=1.5), dict(torque_scale_tolerance=INF), dict(speed_tolerance=-1.0),
               dict(motor_tolerance="0.1"), dict(max_velocity_rad_per_s=-1.0), dict(max_elongation_rad=0.0),
               dict(max_voltage_v=NAN), dict(draws=10**12)]:
        classify(m, f"monte_carlo({kw})", tasks.monte_carlo, LIN, SIN2, ACT, **{"draws": 20, **kw}, names=tuple(kw),
                 check=REFUSE)
    for s, t, a in [(None, SIN2, ACT), (LIN, None, ACT), (LIN, SIN2, None), ("0.008", SIN2, ACT)]:
        classify(m, f"monte_carlo({_bad_label(s)}, {_bad_label(t)}, {_bad_label(a)})", tasks.monte_carlo, s, t, a,
                 draws=10, names=("spring", "traj", "actuator"), check=REFUSE)
    classify(m, "monte_carlo(LIN, chunk=7, tolerances)", tasks.monte_carlo, LIN, SIN2, ACT, draws=30, chunk=7,
             spring_tolerance=0.05, torque_scale_tolerance=0.05, valid=True,
             check=lambda r: _assert(r.energy_j.shape == (30,), r.energy_j.shape))
    classify(m, "monte_carlo(PWL)", tasks.monte_carlo, PWL, SIN2, ACT, draws=10, valid=True,
             check=lambda r: _eq(r.energy_j, np.full(10, energy.energy_exact(SIN2, ACT, PWL)), rel=1e-9))
    for kw in [dict(torque_scale_tolerance=-0.1), dict(speed_tolerance=NAN), dict(motor_tolerance=2.0),
               dict(torque_scale_tolerance="0")]:
        classify(m, f"uncertainty_scenarios({kw})", tasks.uncertainty_scenarios, SIN2, ACT, **kw, names=tuple(kw),
                 check=REFUSE)
    classify(m, "uncertainty_scenarios(0.1,0.1,0.1)", tasks.uncertainty_scenarios, SIN2, ACT, 0.1, 0.1, 0.1,
             valid=True, check=lambda ts: _assert(len(ts) >= 1, ts))
    for kw in [dict(objective="best"), dict(spring_tolerance=-1.0), dict(spring_tolerance=NAN),
               dict(torque_scale_tolerance=1.5), dict(objective=None)]:
        classify(m, f"robust_design({kw})", tasks.robust_design, SIN2, ACT, **kw, names=tuple(kw), check=REFUSE)
    classify(m, "robust_design(expected, 0.05)", tasks.robust_design, SIN2, ACT, torque_scale_tolerance=0.05,
             valid=True)
    two = {"a": SIN1, "b": SIN2}
    for arg, kw in [({}, {}), (None, {}), ({"a": None}, {}), ({"a": "x"}, {}), (two, {"weights": {"a": -1.0, "b": 1.0}}),
                    (two, {"weights": {"a": NAN, "b": 1.0}}), (two, {"weights": {"a": 0.0, "b": 0.0}}),
                    (two, {"weights": {"z": 1.0}}), (two, {"weights": [1.0, 2.0]}), (two, {"segments": 0})]:
        classify(m, f"cross_task_costs({_bad_label(arg)}, {kw})", tasks.cross_task_costs, arg, ACT, **kw,
                 names=("tasks", "weight", "segments", "a", "z"), check=REFUSE)
    # defect 6: nonlinear designs checked for feasibility on every task
    classify(m, "cross_task_costs(two, segments=2, max_elongation 0.03)", tasks.cross_task_costs, two, ACT,
             segments=2, max_elongation_rad=0.03, valid=True, check=_cross_feasible(two, 0.03))
    for g in [[], [0.0], [-1.0], [NAN], ["20"], None, [[10.0, 20.0]], [1e300]]:
        classify(m, f"gear_ratio_sweep({_bad_label(g)})", tasks.gear_ratio_sweep, SIN2, ACT, g, names="gear_ratio",
                 check=REFUSE)
    classify(m, "gear_ratio_sweep([10, 20, 40])", tasks.gear_ratio_sweep, SIN2, ACT, [10.0, 20.0, 40.0], valid=True)


def _cross_feasible(two, me):
    """Each design's "feasible on every task" against an independent check: redesign it and measure its elongation."""
    def chk(df):
        t = df.set_index("design")
        col = "feasible on every task"
        _assert(col in t.columns and t[col].dtype == bool, f"no boolean {col!r} column: {df.dtypes.to_dict()}")
        designs = {f"{k} only": design_spring(v, ACT, segments=2, max_elongation_rad=me) for k, v in two.items()}
        designs["weighted"] = design_spring([design.Task(v, name=k) for k, v in two.items()], ACT, segments=2,
                                            max_elongation_rad=me)
        for name, d in designs.items():
            # FEASIBILITY_RTOL: the design's own tolerance on a bound it meets with equality
            want = all(np.max(np.abs(d.spring.elongation_rad(v.torque_nm))) <= me * (1 + FEASIBILITY_RTOL)
                       for v in two.values())
            _assert(bool(t.loc[name, col]) == want, f"{name}: {col}={t.loc[name, col]!r}, measured {want}")
    return chk


# ----------------------------------------------------------------------------------------------- data loaders
def _log_text() -> str:
    return gzip.decompress((BENCH / "bench_f1hz_n3_t1.csv.gz").read_bytes()).decode()


def _write(p: Path, text, gz=True):
    raw = text if isinstance(text, bytes) else text.encode("utf-8")
    p.write_bytes(gzip.compress(raw) if gz else raw)
    return p


def test_data_table(tmp_path):
    m = "data"
    text = _log_text()
    lines = text.splitlines()
    header, rows = lines[0], lines[1:]
    cols = header.split(",")
    df0 = pd.read_csv(io.StringIO(text))

    def variant(**change):
        df = df0.copy()
        for k, v in change.items():
            df[k] = v
        return df.to_csv(index=False)

    t = df0["time_s"].to_numpy()
    bad = {
        "truncated.csv.gz": gzip.compress(text.encode())[:2000],
        "empty.csv.gz": b"",
        "empty_gz.csv.gz": gzip.compress(b""),
        "header_only.csv.gz": gzip.compress((header + "\n").encode()),
        "missing_col.csv.gz": gzip.compress(df0.drop(columns=["motor_current_a"]).to_csv(index=False).encode()),
        "extra_col.csv.gz": gzip.compress(df0.assign(extra=1.0).to_csv(index=False).encode()),
        "text_cell.csv.gz": gzip.compress("\n".join([header, rows[0].replace(rows[0].split(",")[6], "abc", 1)] +
                                                    rows[1:]).encode()),
        "bom.csv.gz": gzip.compress(("\ufeff" + text).encode("utf-8")),
        "semicolon.csv.gz": gzip.compress(text.replace(",", ";").encode()),
        "nan_cell.csv.gz": gzip.compress(variant(motor_position_rad=np.r_[NAN, df0["motor_position_rad"][1:]]).encode()),
        "inf_cell.csv.gz": gzip.compress(variant(sensor_torque_nm=np.r_[INF, df0["sensor_torque_nm"][1:]]).encode()),
        "huge_cell.csv.gz": gzip.compress(variant(load_position_rad=np.r_[3.7e151, df0["load_position_rad"][1:]]).encode()),
        "time_decreasing.csv.gz": gzip.compress(variant(time_s=t[::-1]).encode()),
        "time_nonuniform.csv.gz": gzip.compress(variant(time_s=t + np.r_[0, 1e-3, np.zeros(len(t) - 2)]).encode()),
        "time_duplicate.csv.gz": gzip.compress(variant(time_s=np.r_[t[:5], t[4], t[6:]]).encode()),
        "freq_varies.csv.gz": gzip.compress(variant(frequency_hz=np.r_[1.0, np.full(len(t) - 1, 2.0)]).encode()),
        "freq_zero.csv.gz": gzip.compress(variant(frequency_hz=0.0).encode()),
        "stack_frac.csv.gz": gzip.compress(variant(stack_springs=6.7).encode()),
        "stack_zero.csv.gz": gzip.compress(variant(stack_springs=0).encode()),
        "stack_neg.csv.gz": gzip.compress(variant(stack_springs=-3).encode()),
        "two_and_half_cycles.csv.gz": gzip.compress(df0.iloc[: int(2.5 * 300)].to_csv(index=False).encode()),
        "plain_text_named_gz.csv.gz": text.encode(),
        "binary.csv.gz": bytes(range(256)) * 4,
        "one_row.csv.gz": gzip.compress((header + "\n" + rows[0] + "\n").encode()),
        "reordered.csv.gz": gzip.compress(df0[cols[::-1]].to_csv(index=False).encode()),
    }
    valid_ok = {"reordered.csv.gz", "bom.csv.gz"}
    for name, raw in bad.items():
        p = tmp_path / "logs" / name
        p.parent.mkdir(exist_ok=True)
        p.write_bytes(raw)
        classify(m, f"read_log({name})", data.read_log, p, names=name,
                 check=(lambda d: _eq(d["time_s"].to_numpy(), t)) if name in valid_ok else REFUSE)
    for p in [tmp_path / "nope.csv.gz", tmp_path, None, 3]:
        classify(m, f"read_log({_bad_label(p)})", data.read_log, p, names=("path", "nope", str(tmp_path.name)),
                 check=REFUSE)
    classify(m, "read_log(committed)", data.read_log, BENCH / "bench_f1hz_n3_t1.csv.gz", valid=True,
             check=lambda d: _eq(d["time_s"].to_numpy(), t))
    # load_bench on a small folder (two logs + manifest)
    man = json.loads((BENCH / "manifest.json").read_text())
    logs = ["bench_f1hz_n3_t1.csv.gz", "bench_f1hz_n6_t1.csv.gz"]

    def folder(name, manifest=man, extra=None, logs=logs):
        d = tmp_path / "bench" / name
        d.mkdir(parents=True)
        for lg in logs:
            shutil.copy(BENCH / lg, d / lg)
        if manifest is not None:
            (d / "manifest.json").write_text(manifest if isinstance(manifest, str) else json.dumps(manifest))
        for fname, raw in (extra or {}).items():
            (d / fname).write_bytes(raw)
        return d

    def man_with(stack, value):
        mm = json.loads(json.dumps(man))
        mm["stack_compliances_rad_per_nm"][str(stack)]["nominal_rad_per_nm"] = value
        return mm

    good = folder("good")
    ref = data.load_bench(good)
    classify(m, "load_bench(two good logs)", data.load_bench, good, valid=True,
             check=lambda d: _assert(len(d) == len(ref), len(d)))
    classify(m, "load_bench(derived=False)", data.load_bench, good, derived=False, valid=True)
    for lab, kw in [("compliances={6: 0.0}", dict(compliances={6: 0.0, 3: 0.01})),
                    ("compliances={6: nan}", dict(compliances={6: NAN, 3: 0.01})),
                    ("compliances={6: -0.01}", dict(compliances={6: -0.01, 3: 0.01})),
                    ("compliances={6: '0.01'}", dict(compliances={6: "0.01", 3: 0.01})),
                    ("compliances={6.7: 0.01}", dict(compliances={6.7: 0.01, 3: 0.01})),
                    ("compliances={'a': 0.01}", dict(compliances={"a": 0.01})),
                    ("compliances={3: 0.01} (6 missing)", dict(compliances={3: 0.01})),
                    ("compliances={}", dict(compliances={})), ("compliances=[0.01]", dict(compliances=[0.01])),
                    ("compliances={6: inf}", dict(compliances={6: INF, 3: 0.01})),
                    ("derived='False'", dict(derived="False")), ("derived='no'", dict(derived="no")),
                    ("actuator='table_i'", dict(actuator="table_i"))]:
        classify(m, f"load_bench({lab})", data.load_bench, good, **kw,
                 names=tuple(kw) + ("stack", "compliance", "6", "derived", "actuator"), check=REFUSE)
    for lab, mm in [("manifest compliance 0", man_with(6, 0.0)), ("manifest compliance NaN", man_with(6, NAN)),
                    ("manifest compliance -0.01", man_with(6, -0.01)), ("manifest compliance 'x'", man_with(6, "x")),
                    ("manifest truncated", json.dumps(man)[:200]), ("manifest list", "[1, 2]"),
                    ("manifest empty", ""), ("manifest no compliances", {k: v for k, v in man.items()
                                                                         if k != "stack_compliances_rad_per_nm"}),
                    ("no manifest", None)]:
        d = folder(lab.replace(" ", "_").replace("'", ""), manifest=mm)
        classify(m, f"load_bench({lab})", data.load_bench, d, names=("manifest", "compliance", "stack"), check=REFUSE)
    for lab, raw in [("truncated extra log", bad["truncated.csv.gz"]), ("2.5 cycles", bad["two_and_half_cycles.csv.gz"]),
                     ("stack 6.7", bad["stack_frac.csv.gz"]), ("semicolon", bad["semicolon.csv.gz"])]:
        d = folder(lab.replace(" ", "_").replace(".", "_"), extra={"bench_f1hz_n3_t9.csv.gz": raw})
        classify(m, f"load_bench(folder with {lab})", data.load_bench, d,
                 names=("bench_f1hz_n3_t9", "cycle", "stack"), check=REFUSE)
    empty = tmp_path / "bench" / "empty"
    empty.mkdir(parents=True)
    for p in [empty, tmp_path / "missing", BENCH / "bench_f1hz_n3_t1.csv.gz", 3]:
        classify(m, f"load_bench({_bad_label(p)})", data.load_bench, p, names=("folder", "empty", "missing", "bench",
                                                                                "logs"), check=REFUSE)
    classify(m, "load_manifest(committed)", data.load_manifest, valid=True, check=lambda mm: _assert("files" in mm, 1))
    for p in [empty, tmp_path / "missing", folder("badman", manifest="{not json")]:
        classify(m, f"load_manifest({p.name})", data.load_manifest, p, names=("manifest", p.name), check=REFUSE)
    classify(m, "bench_dir()", data.bench_dir, valid=True, check=lambda p: _assert(Path(p).is_dir(), p))
    # trial_trajectory / cycle_trajectories / add_derived_columns
    log = data.add_derived_columns(data.read_log(BENCH / "bench_f1hz_n3_t1.csv.gz"), 0.0305 / 3, ACT)
    classify(m, "trial_trajectory(log)", data.trial_trajectory, log, valid=True, check=_traj_ok)
    classify(m, "cycle_trajectories(log)", data.cycle_trajectories, log, valid=True,
             check=lambda ts: _assert(len(ts) >= 1, ts))
    for lab, lg in [("None", None), ("empty frame", log.iloc[:0]), ("missing column", log.drop(columns=["time_s"])),
                    ("2.5 cycles", log.iloc[: int(2.5 * 300)]), ("NaN cell", log.assign(load_position_rad=NAN)),
                    ("dict", {"time_s": [0, 1]})]:
        for fn in (data.trial_trajectory, data.cycle_trajectories):
            classify(m, f"{fn.__name__}({lab})", fn, lg, names=("log", "time_s", "column", "cycle", "load_position",
                                                                "row"), check=REFUSE)
    for kw in [dict(max_harmonic_per_cycle=0), dict(max_harmonic_per_cycle=-1), dict(max_harmonic_per_cycle=2.5),
               dict(label=3)]:
        classify(m, f"trial_trajectory({kw})", data.trial_trajectory, log, **kw, check=REFUSE)
    for args, nm in [((log, 0.0, ACT), "stack_compliance"), ((log, -0.01, ACT), "stack_compliance"),
                     ((log, NAN, ACT), "stack_compliance"), ((log, 0.01, None), "actuator"),
                     ((log, "0.01", ACT), "stack_compliance"), ((log, 0.01, ACT, 0), "max_harmonic"),
                     ((None, 0.01, ACT), "df")]:
        classify(m, f"add_derived_columns({nm}={_bad_label(args[1])})", data.add_derived_columns, *args,
                 names=(nm, "log", "frame"), check=REFUSE)
    classify(m, "add_derived_columns(log, 0.01)", data.add_derived_columns, log, 0.01, ACT, valid=True)


@pytest.mark.skipif(not WALK.is_file(), reason=f"public gait data not found at {GAIT_DIR}")
def test_gait_table(tmp_path):
    m = "data"
    text = WALK.read_text()
    df0 = pd.read_csv(WALK)
    header = text.splitlines()[0]
    n = len(df0)
    files = {
        "missing_col.csv": df0.drop(columns=["knee_torque"]).to_csv(index=False),
        "text_cell.csv": df0.assign(knee_position=["x"] + list(df0["knee_position"][1:])).to_csv(index=False),
        "nan_cell.csv": df0.assign(knee_torque=[NAN] + list(df0["knee_torque"][1:])).to_csv(index=False),
        "bom.csv": "\ufeff" + text,
        "semicolon.csv": text.replace(",", ";"),
        "header_only.csv": header + "\n",
        "empty.csv": "",
        "half_cycle.csv": df0.iloc[: n // 2].to_csv(index=False),
        "decreasing_time.csv": df0.assign(knee_time=df0["knee_time"][::-1].to_numpy()).to_csv(index=False),
        "huge.csv": df0.assign(knee_torque=df0["knee_torque"] * 1e300).to_csv(index=False),
        "extra_col.csv": df0.assign(extra=1.0).to_csv(index=False),
        "ragged.csv": text + "1,2,3\n",
        "binary.csv": "\x00\x01\x02\x03",
    }
    # half_cycle.csv with the default derivatives="published", allow_open=True: the file's own derivatives are
    # used as they are (documented: real cycles are slightly open, sit-to-stand is a transfer); allow_open=False
    # refuses it below
    ok_names = {"extra_col.csv", "bom.csv", "half_cycle.csv"}
    for name, body in files.items():
        p = tmp_path / name
        p.write_text(body, encoding="utf-8")
        classify(m, f"gait_trajectory({name})", data.gait_trajectory, p, names=name, ignore_open=True,
                 check=_traj_ok if name in ok_names else REFUSE)
    gz = tmp_path / "trunc.csv.gz"
    gz.write_bytes(gzip.compress(text.encode())[:500])
    classify(m, "gait_trajectory(trunc.csv.gz)", data.gait_trajectory, gz, names="trunc.csv.gz", ignore_open=True,
             check=REFUSE)
    classify(m, "gait_trajectory(walk, allow_open=True)", data.gait_trajectory, WALK, valid=True, allow_open=True,
             check=_traj_ok)
    classify(m, "gait_trajectory(walk, ankle, published)", data.gait_trajectory, WALK, joint="ankle",
             derivatives="published", valid=True, allow_open=True, check=_traj_ok)
    classify(m, "gait_trajectory(half cycle, allow_open=False)", data.gait_trajectory, tmp_path / "half_cycle.csv",
             allow_open=False, names=("half_cycle", "open", "cycle", "closure", "slope"), check=REFUSE)
    for k, v in [("joint", "hip"), ("joint", None), ("joint", "Knee"), ("body_mass_kg", 0.0), ("body_mass_kg", -70.0),
                 ("body_mass_kg", NAN), ("body_mass_kg", "70"), ("body_mass_kg", 1e300), ("derivatives", "fd"),
                 ("derivatives", None), ("allow_open", "no"), ("allow_open", "False"), ("label", 3)]:
        classify(m, f"gait_trajectory({k}={v!r})", data.gait_trajectory, WALK, **{k: v}, ignore_open=True, check=REFUSE)
    for p in [tmp_path / "nope.csv", tmp_path, None]:
        classify(m, f"gait_trajectory({_bad_label(p)})", data.gait_trajectory, p, ignore_open=True,
                 names=("path", "nope", str(tmp_path.name)), check=REFUSE)
    # data.gait: the committed trajectories by name (replaces tasks.illustrative_knee_gait)
    for name in data.gait_names():
        for joint in ("knee", "ankle"):
            classify(m, f"gait({name}, {joint})", data.gait, name, joint, valid=True, check=_traj_ok)
    classify(m, "gait(walk_Winter, spectral)", data.gait, "walk_Winter", derivatives="spectral", valid=True,
             ignore_open=True, check=_traj_ok)
    for args, kw in [(("nope",), {}), ((None,), {}), ((3,), {}), (("",), {}), (("walk_Winter", "hip"), {}),
                     (("walk_Winter", None), {}), (("walk_Winter",), {"body_mass_kg": 0.0}),
                     (("walk_Winter",), {"body_mass_kg": NAN}), (("walk_Winter",), {"body_mass_kg": -70.0}),
                     (("walk_Winter",), {"body_mass_kg": "75"}), (("walk_Winter",), {"body_mass_kg": 1e300}),
                     (("walk_Winter",), {"body_mass_kg": True}), (("walk_Winter",), {"derivatives": "fd"}),
                     (("walk_Winter",), {"allow_open": "no"}), (("walk_Winter",), {"verify": "False"})]:
        classify(m, f"gait({args}, {kw})", data.gait, *args, **kw, ignore_open=True,
                 names=tuple(kw) + ("name", "joint", "nope", "gait"), check=REFUSE)


# ----------------------------------------------------------------------------------------------- motors
def test_motors_table(tmp_path):
    m = "motors"
    cat = motors.load_catalogue()
    mot = cat["maxon_ec45flat_30w_36v"]
    src = (motors.catalogue_dir() / "maxon_ec45flat_30w_36v.yaml").read_text()
    variants = {
        "malformed.yaml": src + "\nvalues: [1, 2\n",
        "not_mapping.yaml": "- 1\n- 2\n",
        "empty.yaml": "",
        "missing_kt.yaml": "\n".join(ln for ln in src.splitlines() if "torque_constant_nm_per_a:" not in ln),
        "text_value.yaml": src.replace("{value: 6.69,", "{value: six,"),
        "nan_value.yaml": src.replace("{value: 6.69,", "{value: .nan,"),
        "negative.yaml": src.replace("{value: 6.69,", "{value: -6.69,"),
        "unknown_field.yaml": src + "\nbogus_field: 3\n",
        "bad_convention.yaml": src.replace("resistance_convention: phase_to_phase", "resistance_convention: sideways"),
        "bom.yaml": "\ufeff" + src,
        "tabs.yaml": src.replace("values:\n  ", "values:\n\t", 1),
        "binary.yaml": "\x00\x01\x02",
    }
    for name, body in variants.items():
        p = tmp_path / name
        p.write_text(body, encoding="utf-8")
        classify(m, f"load_motor_file({name})", motors.load_motor_file, p, names=(name, name.split(".")[0]),
                 check=(lambda mm: _eq(mm.terminal_resistance_ohm, mot.terminal_resistance_ohm))
                 if name == "bom.yaml" else REFUSE)
        d = tmp_path / f"cat_{name.split('.')[0]}"
        d.mkdir()
        shutil.copy(motors.catalogue_dir() / "maxon_ec45flat_50w_36v.yaml", d)
        shutil.copy(p, d / name)
        classify(m, f"load_catalogue(folder with {name})", motors.load_catalogue, d, names=(name,),
                 check=(lambda c: _assert(len(c) == 2, list(c))) if name == "bom.yaml" else REFUSE)
    empty = tmp_path / "empty_cat"
    empty.mkdir()
    for p in [empty, tmp_path / "missing", 3, tmp_path / "bom.yaml"]:
        classify(m, f"load_catalogue({_bad_label(p)})", motors.load_catalogue, p,
                 names=("path", "empty_cat", "missing", "catalogue", "bom.yaml", "folder"),
                 check=None if isinstance(p, Path) and p.suffix == ".yaml" else REFUSE)
    for p in [tmp_path / "missing.yaml", None, tmp_path]:
        classify(m, f"load_motor_file({_bad_label(p)})", motors.load_motor_file, p,
                 names=("path", "missing", str(tmp_path.name)), check=REFUSE)
    field0 = next(iter(mot.value_sources))
    classify(m, f"Motor.source_of({field0})", mot.source_of, field0, valid=True, check=lambda s: _assert(s, s))
    for v in ["bogus", None, 3]:
        classify(m, f"Motor.source_of({v!r})", mot.source_of, v, names=("field_name", str(v)), check=REFUSE)
    classify(m, "catalogue_dir()", motors.catalogue_dir, valid=True, check=lambda p: _assert(Path(p).is_dir(), p))
    for v in ["nope", "", None, 3, "MAXON_EC45FLAT_30W_36V"]:
        classify(m, f"motor({v!r})", motors.motor, v, names=("name", "motor", str(v)), check=REFUSE)
    classify(m, "motor(maxon_ec45flat_30w_36v)", motors.motor, "maxon_ec45flat_30w_36v", valid=True)
    for args in [(1.0, "sideways"), (-1.0, "phase_to_phase"), (NAN, "phase_to_phase"), ("1", "phase_to_phase"),
                 (1.0, None), (INF, "phase_to_phase"), (0.0, "phase_to_phase")]:
        classify(m, f"model_resistance_ohm{args}", motors.model_resistance_ohm, *args,
                 names=("resistance", "convention"), check=REFUSE)
    for k, v in [("gear_ratio", 0.0), ("gear_ratio", -20.0), ("gear_ratio", NAN), ("gear_ratio", "20"),
                 ("coulomb_friction_nm", -0.1), ("coulomb_friction_nm", NAN), ("transmission_inertia_kg_m2", -1.0),
                 ("transmission_viscous_nm_s_per_rad", INF), ("max_velocity_rad_per_s", -1.0),
                 ("voltage_v", 0.0), ("voltage_v", "48"), ("gear_ratio", 1e300)]:
        kw = {"gear_ratio": 20.0, "coulomb_friction_nm": 0.05, "max_velocity_rad_per_s": "no_load", k: v}
        classify(m, f"actuator_from_motor({k}={v!r})", motors.actuator_from_motor, mot, **kw, names=k, check=REFUSE)
    classify(m, "actuator_from_motor(None)", motors.actuator_from_motor, None, 20.0, coulomb_friction_nm=0.05,
             max_velocity_rad_per_s="no_load",
             names=("m", "motor"), check=REFUSE)
    classify(m, "actuator_from_motor(ok)", motors.actuator_from_motor, mot, 20.0, coulomb_friction_nm=0.05,
             max_velocity_rad_per_s="no_load", valid=True,
             check=lambda a: _eq(a.gear_ratio, 20.0))
    for k, v in [("ambient_temperature_c", NAN), ("ambient_temperature_c", "25"), ("copper_coefficient_per_k", -1.0),
                 ("ambient_temperature_c", -500.0)]:
        classify(m, f"thermal_from_motor({k}={v!r})", motors.thermal_from_motor, mot, **{k: v}, check=REFUSE)
    classify(m, "thermal_from_motor(ok)", motors.thermal_from_motor, mot, valid=True)
    for k, v in [("torque_constant_nm_per_a", -0.07), ("terminal_resistance_ohm", NAN), ("resistance_convention", "x"),
                 ("rotor_inertia_kg_m2", "1e-5"), ("nominal_voltage_v", 0.0), ("name", None),
                 ("mass_kg", -1.0), ("inductance_h", INF)]:
        kw = {f.name: getattr(mot, f.name) for f in dataclasses.fields(motors.Motor)}
        kw[k] = v
        classify(m, f"Motor({k}={v!r})", motors.Motor, **kw, names=(k, "motor"), check=REFUSE)


# ----------------------------------------------------------------------------------------------- testbed
def test_testbed_table(tmp_path):
    m = "testbed"
    for k, v in [("seed", -5), ("seed", 2.5), ("seed", "1"), ("trials", 0), ("trials", -1), ("cycles", 0),
                 ("cycles", 1.5), ("warmup_cycles", -1), ("frequencies_hz", ()), ("frequencies_hz", (7.0,)),
                 ("frequencies_hz", (NAN,)), ("frequencies_hz", (-1.0,)), ("frequencies_hz", "1,2"),
                 ("stacks", ()), ("stacks", (0,)), ("stacks", (7,)), ("stacks", (3.5,)), ("springs_available", 0),
                 ("position_amplitude_rad", NAN), ("torque_amplitude_nm", INF), ("sample_rate_hz", 0.0),
                 ("sample_rate_hz", 7.0), ("sim_rate_hz", -1.0), ("spring_tolerance", -0.1),
                 ("encoder_counts_per_rev", 0), ("current_noise_a", -1.0), ("truth", None),
                 ("single_spring_compliance_rad_per_nm", 0.0), ("torque_amplitude_nm", 1e300)]:
        classify(m, f"BenchConfig({k}={v!r})", testbed.BenchConfig, **{k: v}, names=k, check=REFUSE)
    for k, v in [("rotor_inertia_kg_m2", 0.0), ("coulomb_kinetic_nm", -0.1), ("coulomb_static_nm", NAN),
                 ("inductance_h", INF), ("current_limit_a", "20"), ("load_inertia_kg_m2", -1.0)]:
        classify(m, f"BenchTruth({k}={v!r})", testbed.BenchTruth, **{k: v}, names=k, check=REFUSE)
    cfg = testbed.BenchConfig(cycles=2, trials=1)
    for args, nm in [((3, 6, 1), "frequency"), ((4.0, 6, 1), "ok"), ((4.0, 3.5, 1), "stack"), ((4.0, 0, 1), "stack"),
                     ((4.0, 6, 0), "trial"), ((4.0, 6, -1), "trial"), ((NAN, 6, 1), "frequency")]:
        classify(m, f"trial_filename{args}", testbed.trial_filename, *args, names=(nm, "frequency_hz", "stack", "trial"),
                 check=(lambda s: _assert(s == "bench_f4hz_n6_t1.csv.gz", s)) if nm == "ok" else REFUSE)
    classify(m, "stack_compliances(cfg)", testbed.stack_compliances, cfg, valid=True,
             check=lambda d: _assert(all(v > 0 for v in (x if isinstance(x, (int, float)) else x.get(
                 "nominal_rad_per_nm", 1) for x in d.values())), d))
    for c in [None, {}, "cfg"]:
        classify(m, f"stack_compliances({_bad_label(c)})", testbed.stack_compliances, c, names="config", check=REFUSE)
    for runs, nm in [([], "runs"), ([(6, 0)], "trial"), ([(0, 1)], "stack"), (None, "runs"), ("x", "runs"),
                     ([(7, 1)], "stack")]:
        classify(m, f"simulate_trials(cfg, 4.0, {runs!r})", testbed.simulate_trials, cfg, 4.0, runs,
                 names=(nm, "runs", "stack", "trial"), check=REFUSE)
    for f in (7.0, 0.0, NAN, "4"):
        classify(m, f"simulate_trials(cfg, {f!r}, [(6,1)])", testbed.simulate_trials, cfg, f, [(6, 1)],
                 names="frequency", check=REFUSE)
    out = tmp_path / "gen"
    for only, nm in [([(7.0, 6, 1)], "frequency"), ([(4.0, 9, 1)], "stack"), ([(4.0, 6, 5)], "trial"),
                     ([(4.0, 6)], "only"), (["4:6:1"], "only"), ([(0.0, 6, 1)], "frequency")]:
        classify(m, f"generate_dataset(only={only!r})", testbed.generate_dataset, out, cfg, only=only,
                 show_progress=False, names=(nm, "only"),
                 check=REFUSE)
        classify(m, f"generate_dataset(only={only!r}) created nothing", lambda: _assert(not out.exists(), "created"))
    f = tmp_path / "afile"
    f.write_text("x")
    classify(m, "generate_dataset(out=existing file)", testbed.generate_dataset, f, cfg, only=[(4.0, 6, 1)],
             show_progress=False, names=("out_dir", "afile"), check=REFUSE)
    classify(m, "generate_dataset(config='x')", testbed.generate_dataset, out, "x", names="config", check=REFUSE)
    classify(m, "generate_dataset(overwrite='no')", testbed.generate_dataset, out, cfg, overwrite="no",
             only=[(4.0, 6, 1)], show_progress=False, names="overwrite", check=REFUSE)


def _cli(main, argv, out=None):
    """Run a CLI in-process; usage errors become CLIRefused(stderr); a refused call must create nothing."""
    err, so = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(so):
        try:
            rc = main(argv)
        except SystemExit as exc:
            rc = exc.code
        except KernelStarted:
            rc = "kernel"
    if rc == "kernel":
        return "validated; a kernel would start"
    if rc not in (0, None):
        if out is not None and Path(out).exists() and not getattr(_cli, "preexisting", False):
            raise Wrong(f"refused (status {rc}) but created {out}: {err.getvalue().strip()}")
        raise CLIRefused(err.getvalue().strip() or f"(status {rc}, no message)")
    return so.getvalue()


def test_cli_testbed(tmp_path):
    m = "testbed"
    cases = [(["--cycles", "0"], "cycles"), (["--trials", "-1"], "trials"), (["--seed", "-5"], "seed"),
             (["--only", "4:9:1"], "only"), (["--only", "0:6:1"], "only"), (["--only", "7:6:1"], "only"),
             (["--only", "4:6"], "only"), (["--only", "a:b:c"], "only"), (["--only", "4:6:1.5"], "only"),
             (["--cycles", "two"], "cycles"), (["--trials", "1e3"], "trials"), (["--bogus"], "bogus"), ([], "out"),
             (["--only", "4:6:9"], "only"), (["--seed", "nan"], "seed")]
    for i, (argv, nm) in enumerate(cases):
        out = tmp_path / f"tb{i}"
        full = argv if argv == [] else ["--out", str(out), "--quiet", *argv]
        classify(m, f"testbed.main({' '.join(argv) or '(no --out)'})", _cli, testbed.main, full, out, names=(nm,),
                 check=REFUSE)
    f = tmp_path / "afile"
    f.write_text("x")
    _cli.preexisting = True
    try:
        classify(m, "testbed.main(--out existing file)", _cli, testbed.main,
                 ["--out", str(f), "--quiet", "--only", "4:6:1", "--cycles", "2"], names=("afile", "out"), check=REFUSE)
    finally:
        _cli.preexisting = False
    classify(m, "testbed.main(--help)", _cli, testbed.main, ["--help"], valid=True)
    # one valid in-process run and a refusal to overwrite it
    out = tmp_path / "ok"
    classify(m, "testbed.main(--only 4:6:1 --cycles 2 --trials 1)", _cli, testbed.main,
             ["--out", str(out), "--quiet", "--only", "4:6:1", "--cycles", "2", "--trials", "1"], valid=True,
             check=lambda s: _assert(any(out.glob("*.csv.gz")), list(out.iterdir())))
    _cli.preexisting = True
    try:
        classify(m, "testbed.main(again, no --force)", _cli, testbed.main,
                 ["--out", str(out), "--quiet", "--only", "4:6:1", "--cycles", "2", "--trials", "1"],
                 names=("force", "exist", "overwrite"), check=REFUSE)
    finally:
        _cli.preexisting = False
    # one subprocess call
    out = tmp_path / "sub"
    proc = subprocess.run([PY, "-m", "seadesign.testbed", "--out", str(out), "--cycles", "0"], capture_output=True,
                          text=True, timeout=60, cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)})

    def sub():
        if proc.returncode == 0:
            return proc.stdout
        if "Traceback" in proc.stderr:
            raise RuntimeError(proc.stderr.strip().splitlines()[-1])
        if out.exists():
            raise Wrong("refused but created the output folder")
        raise CLIRefused(proc.stderr)

    classify(m, "subprocess: python -m seadesign.testbed --cycles 0", sub, names="cycles", check=REFUSE)


def _rerun(*a, **k):
    try:
        return runner.rerun(*a, **k)
    except KernelStarted:
        return "validated; a kernel would start"


@pytest.fixture
def stub_papermill():
    import papermill

    saved_exec, saved_params = papermill.execute_notebook, runner.notebook_parameters

    def boom(*a, **k):
        raise KernelStarted()

    papermill.execute_notebook = boom
    runner.notebook_parameters = functools.lru_cache(maxsize=None)(saved_params)
    try:
        yield
    finally:
        papermill.execute_notebook = saved_exec
        runner.notebook_parameters = saved_params


def test_cli_runner(tmp_path, stub_papermill):
    m = "runner"
    files = {
        "malformed.yml": ("frequencies_hz: [1.0, 2.0\nsegments: 4\n", ("malformed.yml", "line")),
        "malformed.json": ('{"segments": 4,}', ("malformed.json", "line")),
        "notebooks_list.yml": ("notebooks: [04_optimization]\n", ("notebooks",)),
        "notebooks_str.yml": ("notebooks: 04_optimization\n", ("notebooks",)),
        "notebook_entry_list.yml": ("notebooks:\n  04_optimization: [1, 2]\n", ("04_optimization",)),
        "unknown_name.yml": ("frequenzy_hz: 2.0\n", ("frequenzy_hz",)),
        "unknown_nb.yml": ("notebooks:\n  99_nothing: {segments: 3}\n", ("99_nothing",)),
        "unknown_nb_param.yml": ("notebooks:\n  04_optimization: {bogus: 3}\n", ("bogus",)),
        "freq_two.yml": ("frequency_hz: two\n", ("frequency_hz",)),
        "segments_neg.yml": ("segments: -3\n", ("segments",)),
        "segments_frac.yml": ("segments: 2.5\n", ("segments",)),
        "segments_str.yml": ("segments: '4'\n", ("segments",)),
        "segments_bool.yml": ("segments: true\n", ("segments",)),
        "elong_str.yml": ("max_elongation_deg: 1e-4x\n", ("max_elongation_deg",)),
        "freqs_readme.yml": ("frequencies_hz: [1.0, 3.0]\n", ("frequencies_hz", "3")),
        "freqs_empty.yml": ("frequencies_hz: []\n", ("frequencies_hz",)),
        "freqs_nan.yml": ("frequencies_hz: [.nan]\n", ("frequencies_hz",)),
        "freqs_neg.yml": ("frequencies_hz: [-1.0]\n", ("frequencies_hz",)),
        "preset_bad.yml": ("actuator_preset: nosuch\n", ("actuator_preset",)),
        "stack_7.yml": ("stack_springs: 7\n", ("stack_springs",)),
        "data_dir_missing.yml": ("data_dir: /nonexistent/fuzz\n", ("data_dir",)),
        "gait_missing.yml": ("gait_csv: /nonexistent/walk.csv\n", ("gait_csv",)),
        "joint_hip.yml": ("joint: hip\n", ("joint",)),
        "weights_neg.yml": ("task_weights: {walk: -1}\n", ("task_weights",)),
        "seed_neg.yml": ("seed: -1\n", ("seed",)),
        "draws_zero.yml": ("monte_carlo_draws: 0\n", ("monte_carlo_draws",)),
        "inf.yml": ("gear_ratio: .inf\n", ("gear_ratio",)),
        "list_top.yml": ("- 1\n- 2\n", ("list_top.yml",)),
        "bom.yml": ("\ufeffsegments: -3\n", ("segments",)),
        "binary.yml": ("\x00\x01", ("binary.yml",)),
        "output_dir_data.yml": (f"output_dir: {ROOT / 'data' / 'figs'}\n", ("output_dir", "data")),
        "data_dir_file.yml": (f"data_dir: {BENCH / 'manifest.json'}\n", ("data_dir",)),
    }
    for i, (name, (body, names)) in enumerate(files.items()):
        p = tmp_path / name
        p.write_text(body, encoding="utf-8")
        out = tmp_path / f"out{i}"
        classify(m, f"runner.main({name})", _cli, runner.main, [str(p), "--out", str(out)], out, names=names,
                 check=REFUSE)
    empty = tmp_path / "empty.yml"
    empty.write_text("{}\n")
    ok_out = tmp_path / "okrun"
    classify(m, "runner.main({} --out tmp)", _cli, runner.main, [str(empty), "--out", str(ok_out)], valid=True,
             check=lambda s: _assert(s.startswith("validated"), s))
    seg = tmp_path / "seg.yml"
    seg.write_text("notebooks:\n  04_optimization: {segments: 16}\n")
    classify(m, "runner.main(segments 16 --only 04_optimization)", _cli, runner.main,
             [str(seg), "--out", str(tmp_path / "seg"), "--only", "04_optimization"], valid=True,
             check=lambda s: _assert(s.startswith("validated"), s))
    # --out inside data/ or notebooks/ at any depth, or an existing file
    for rel in ["data", "data/bench", "data/bench/x", "data/a/b/c/d", "notebooks", "notebooks/run", "notebooks/a/b",
                "./data/../data/x"]:
        out = ROOT / rel
        existed = out.exists()
        _cli.preexisting = existed
        try:
            classify(m, f"runner.main(--out {rel})", _cli, runner.main, [str(empty), "--out", str(out)],
                     names=("data", "notebooks", "out"), check=REFUSE)
            classify(m, f"runner.main(--out {rel} --force)", _cli, runner.main,
                     [str(empty), "--out", str(out), "--force"], names=("data", "notebooks", "out"), check=REFUSE)
        finally:
            _cli.preexisting = False
        if not existed:
            classify(m, f"runner.main(--out {rel}) created nothing", lambda out=out: _assert(not out.exists(), out))
    afile = tmp_path / "afile"
    afile.write_text("x")
    _cli.preexisting = True
    try:
        classify(m, "runner.main(--out existing file)", _cli, runner.main, [str(empty), "--out", str(afile)],
                 names=("afile", "out"), check=REFUSE)
        nonempty = tmp_path / "nonempty"
        nonempty.mkdir()
        (nonempty / "x").write_text("x")
        classify(m, "runner.main(--out non-empty folder)", _cli, runner.main, [str(empty), "--out", str(nonempty)],
                 names=("force", "not empty", "nonempty"), check=REFUSE)
    finally:
        _cli.preexisting = False
    for argv, nm in [([str(tmp_path / "nope.yml"), "--out", str(tmp_path / "o1")], "nope.yml"),
                     ([str(empty)], "out"), ([], "params"), ([str(empty), "--out", str(tmp_path / "o2"), "--only",
                                                              "99_x"], "99_x"),
                     ([str(tmp_path), "--out", str(tmp_path / "o3")], str(tmp_path.name))]:
        classify(m, f"runner.main({' '.join(Path(a).name for a in argv)})", _cli, runner.main, argv, names=(nm,),
                 check=REFUSE)
    # validate_parameters / notebook_paths / notebook_parameters / rerun
    for k, v in [("segments", -3), ("frequency_hz", "two"), ("frequencies_hz", [1.0, 3.0]), ("bogus", 1),
                 ("output_dir", str(ROOT / "notebooks" / "x")), ("max_elongation_deg", "1e-4"), ("joint", "hip"),
                 ("seed", True)]:
        classify(m, f"validate_parameters({k}={v!r})", runner.validate_parameters, _create_dirs=False, **{k: v},
                 names=(k,), check=REFUSE)
    classify(m, "validate_parameters(segments=4)", runner.validate_parameters, _create_dirs=False, segments=4,
             valid=True, check=lambda ns: _eq(ns.segments, 4))
    classify(m, "notebook_paths()", runner.notebook_paths, valid=True, check=lambda ps: _assert(len(ps) > 3, ps))
    for p in [tmp_path / "nope.ipynb", None, tmp_path / "afile"]:
        classify(m, f"notebook_parameters({_bad_label(p)})", runner.notebook_parameters.__wrapped__, p,
                 names=("path", "nope", "afile", "notebook"), check=REFUSE)
    for params, kw, nm in [({"segments": -3}, {}, "segments"), ({"notebooks": [1]}, {}, "notebooks"), (None, {}, "?"),
                           ("segments: 3", {}, "params"), ({}, {"notebooks": ["99"]}, "99"),
                           ({}, {"force": "no"}, "force")]:
        out = tmp_path / f"rr_{nm.strip('?')}"
        classify(m, f"rerun({params!r}, {kw})", _rerun, params, out, **kw, names=(nm, "params", "notebook"),
                 valid=params is None and not kw, check=None if params is None and not kw else REFUSE)
    # one subprocess call: the README example, refused before any kernel starts
    readme = tmp_path / "params.yml"
    readme.write_text("frequencies_hz: [1.0, 3.0]\nnotebooks:\n  04_optimization: {segments: 16}\n")
    out = tmp_path / "sub"
    proc = subprocess.run([PY, "-m", "seadesign.book.runner", str(readme), "--out", str(out)], capture_output=True,
                          text=True, timeout=60, cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)})

    def sub():
        if proc.returncode == 0:
            return proc.stdout
        if "Traceback" in proc.stderr:
            raise RuntimeError(proc.stderr.strip().splitlines()[-1])
        if out.exists():
            raise Wrong("refused but created the output folder")
        raise CLIRefused(proc.stderr)

    classify(m, "subprocess: python -m seadesign.book.runner (frequencies 1, 3 Hz)", sub, names=("frequencies_hz", "3"),
             check=REFUSE)


# ----------------------------------------------------------------------------------------------- atlas / batch
WALK_KNEE = data.gait("walk_Winter", "knee", 70.0)
LIMITS = atlas.paper_limits()


def _per_kg(name, joint):
    """A trajectory per kg of body mass (torques in N·m/kg), as variation_study takes: the 1 kg is intended."""
    from seadesign.plausibility import PlausibilityWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)
        return data.gait(name, joint, 1.0)


def test_atlas_table(tmp_path):
    m = "atlas"
    classify(m, "paper_limits()", atlas.paper_limits, valid=True,
             check=lambda d: _eq(d["max_elongation_rad"], math.radians(15.0)))
    for v in [0.0, -15.0, NAN, INF, "15", None, True, 1e300]:
        classify(m, f"paper_limits({_bad_label(v)})", atlas.paper_limits, v, names="max_elongation_deg",
                 check=REFUSE)
    classify(m, "load_tasks(walk, knee)", atlas.load_tasks, ["walk_Winter"], ("knee",), valid=True,
             check=lambda d: _assert(list(d) == [("walk_Winter", "knee")], list(d)))
    for kw in [dict(names=["nope"]), dict(names="walk_Winter"), dict(names=[3]), dict(joints=("hip",)),
               dict(joints="knee"), dict(body_mass_kg=0.0), dict(body_mass_kg=NAN), dict(body_mass_kg="70"),
               dict(derivatives="fd"), dict(extra_csv=tmp_path / "nope.csv"),
               dict(names=["walk_Winter"], extra_csv=WALK)]:
        classify(m, f"load_tasks({kw})", lambda kw=kw: atlas.load_tasks(**kw),  # (load_tasks has its own names=)
                 names=tuple(kw) + ("nope", "hip", "walk_Winter"), check=REFUSE)
    classify(m, "activity_label(walk_Winter)", atlas.activity_label, "walk_Winter", valid=True,
             check=lambda s: _assert(s == "walking", s))
    for v in [None, 3, ["walk_Winter"]]:
        classify(m, f"activity_label({v!r})", atlas.activity_label, v, names="name", check=REFUSE)
    classify(m, "short_conflicts([max_elongation_rad])", atlas.short_conflicts, ["max_elongation_rad"], valid=True,
             check=lambda s: _assert(s == "elongation", s))
    for v in [None, 3, [3]]:
        classify(m, f"short_conflicts({v!r})", atlas.short_conflicts, v, names="conflicts", check=REFUSE)
    ss = thermal.steady_state_temperature(1.0, ACT, THERM)[0]
    classify(m, "hour_temperature_c(sin2, 1e9 s)", atlas.hour_temperature_c, SIN2, ACT, LIN, THERM, 1e9, valid=True,
             check=lambda tw: _assert(tw > THERM.ambient_temperature_c, tw))
    for args, nm in [((None, ACT, LIN, THERM), "traj"), ((SIN2, None, LIN, THERM), "actuator"),
                     ((SIN2, ACT, -0.01, THERM), "spring"), ((SIN2, ACT, LIN, None), "thermal"),
                     ((SIN2, ACT, LIN, THERM, 0.0), "duration_s"), ((SIN2, ACT, LIN, THERM, NAN), "duration_s"),
                     ((SIN2, ACT, LIN, THERM, "3600"), "duration_s")]:
        classify(m, f"hour_temperature_c({nm})", atlas.hour_temperature_c, *args,
                 names=(nm, "compliance", "thermal"), check=REFUSE)
    del ss

    def cell_ok(row):
        want = {"gear_ratio", "feasible", "conflicts", "energy_j", "rigid_j"}
        _assert(want <= set(row), sorted(row))
        if row["feasible"]:
            _assert(_nonfinite(row) is None, f"non-finite entry in a feasible cell {row}")
        else:
            _assert(row["conflicts"] != "" and math.isnan(row["energy_j"]), row)

    classify(m, "design_cell(walk knee, r=50)", atlas.design_cell, WALK_KNEE, ACT, LIMITS, THERM, raw=True,
             valid=True, check=cell_ok)
    classify(m, "design_cell(walk knee, r=20)", atlas.design_cell, WALK_KNEE, ACT.replace(gear_ratio=20.0), LIMITS,
             THERM, raw=True, valid=True, check=cell_ok)
    for args, nm in [((None, ACT, LIMITS, THERM), "traj"), ((WALK_KNEE, None, LIMITS, THERM), "actuator"),
                     ((WALK_KNEE, ACT, None, THERM), "limits"), ((WALK_KNEE, ACT, {"bogus": 1}, THERM), "bogus"),
                     ((WALK_KNEE, ACT, LIMITS, None), "thermal"), ((WALK_KNEE, ACT, LIMITS, THERM, -1.0), "duration_s")]:
        classify(m, f"design_cell({nm})", atlas.design_cell, *args, names=(nm,), raw=True, check=REFUSE)
    classify(m, "best_gear_ratio(walk knee, [10, 20, 40])", atlas.best_gear_ratio, WALK_KNEE, ACT, [10, 20, 40],
             LIMITS, raw=True, valid=True, check=lambda b: _assert(b["best_ratio"] in (10, 20, 40), b["best_ratio"]))
    for g in [[], [0.0], [-10.0], [NAN], ["20"], None, [[10.0, 20.0]]]:
        classify(m, f"best_gear_ratio({_bad_label(g)})", atlas.best_gear_ratio, WALK_KNEE, ACT, g, LIMITS,
                 names="gear_ratio", raw=True, check=REFUSE)
    classify(m, "best_gear_ratio(limits=None)", atlas.best_gear_ratio, WALK_KNEE, ACT, [20.0], None, names="limits",
             raw=True, check=REFUSE)
    loads = {("walk_Winter", "knee"): WALK_KNEE}
    classify(m, "design_atlas(walk knee, [10, 20])", atlas.design_atlas, loads, ACT, LIMITS, THERM, [10.0, 20.0],
             raw=True, valid=True, check=lambda df: _assert(len(df) == 2, len(df)))
    for ld, nm in [({}, "loads"), (None, "loads"), ({"walk": WALK_KNEE}, "loads"), ({("a", "knee"): None}, "traj"),
                   ([WALK_KNEE], "loads")]:
        classify(m, f"design_atlas({_bad_label(ld)})", atlas.design_atlas, ld, ACT, LIMITS, THERM, [20.0],
                 names=(nm, "loads"), raw=True, check=REFUSE)
    at = atlas.design_atlas(loads, ACT, LIMITS, THERM, [10.0, 20.0])
    classify(m, "atlas_table(atlas)", atlas.atlas_table, at, valid=True, check=lambda t: _assert(len(t) == 2, len(t)))
    for v in [None, pd.DataFrame(), "x", at.drop(columns=["feasible"])]:
        classify(m, f"atlas_table({_bad_label(v)})", atlas.atlas_table, v, names=("atlas", "feasible", "column"),
                 check=REFUSE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OpenCycleWarning)
        spec = {("walk_Winter", "knee"): data.gait("walk_Winter", "knee", 70.0, derivatives="spectral")}
    classify(m, "derivative_comparison(walk knee)", atlas.derivative_comparison, loads, spec, ACT, valid=True)
    for args, nm in [((loads, {}, ACT), "spectral"), ((None, spec, ACT), "published"), ((loads, spec, None), "actuator"),
                     ((loads, spec, ACT, -0.1), "closure_tolerance"), ((loads, spec, ACT, NAN), "closure_tolerance")]:
        classify(m, f"derivative_comparison({nm})", atlas.derivative_comparison, *args, names=(nm, "published"),
                 check=REFUSE)
    two = {"sin1": SIN1, "sin2": SIN2}
    classify(m, "activity_mix(sin1, sin2)", atlas.activity_mix, two, {"sin1": 1.0, "sin2": 1.0}, ACT, {}, raw=True,
             valid=True, check=lambda r: _assert(r["design"] is not None, r))
    for w, nm in [({"sin1": -1.0, "sin2": 1.0}, "weights"), ({"sin1": NAN, "sin2": 1.0}, "weights"),
                  ({"sin1": 0.0, "sin2": 0.0}, "weights"), ({"sin1": 1.0}, "weights"), (None, "weights"),
                  ({"sin1": "1", "sin2": 1.0}, "weights"), ([1.0, 1.0], "weights")]:
        classify(m, f"activity_mix(weights={w!r})", atlas.activity_mix, two, w, ACT, {}, names=(nm,), raw=True,
                 check=REFUSE)
    for ld in [{}, None, {"a": None}]:
        classify(m, f"activity_mix(loads={_bad_label(ld)})", atlas.activity_mix, ld, {"a": 1.0}, ACT, {},
                 names=("loads", "traj", "weights"), raw=True, check=REFUSE)
    per_kg = _per_kg("walk_Winter", "knee")
    classify(m, "variation_study(walk knee, 200 draws)", atlas.variation_study, per_kg, ACT.replace(gear_ratio=20.0),
             LIMITS, draws=200, raw=True, valid=True, check=lambda r: _assert(len(r["table"]) >= 1, r["table"]))
    for kw, nm in [(dict(body_mass_kg=0.0), "body_mass_kg"), (dict(body_mass_range_kg=(110.0, 50.0)), "body_mass_range"),
                   (dict(body_mass_range_kg=(NAN, 50.0)), "body_mass_range"), (dict(body_mass_range_kg=50.0),
                                                                               "body_mass_range"),
                   (dict(cadence_tolerance=-0.1), "tolerance"), (dict(cadence_tolerance=1.5), "tolerance"),
                   (dict(spring_tolerance=NAN), "spring_tolerance"), (dict(motor_tolerance="0.1"), "motor_tolerance"),
                   (dict(draws=0), "draws"), (dict(seed=-1), "seed"), (dict(draws=10**12), "draws")]:
        classify(m, f"variation_study({kw})", atlas.variation_study, per_kg, ACT.replace(gear_ratio=20.0), LIMITS,
                 **{"draws": 50, **kw}, names=(nm,) + tuple(kw), raw=True, check=REFUSE)
    classify(m, "nonlinear_gain(sin2, 3 segments)", atlas.nonlinear_gain, SIN2, ACT, {}, 3, valid=True,
             check=lambda r: _assert(r["saving_j"] >= -1e-6 * abs(r["linear"].energy_convex_j), r["saving_j"]))
    for seg in [0, -1, 2.5, "3", None]:
        classify(m, f"nonlinear_gain(segments={seg!r})", atlas.nonlinear_gain, SIN2, ACT, {}, seg, names="segments",
                 check=REFUSE)
    # seadesign.design.batch (the lead's module: cases listed here, reported to the lead)
    m = "design"

    def batch_ok(b, ratios):
        for k, r in enumerate(ratios):
            d = design_spring(SIN2, ACT.replace(gear_ratio=r), **LIMITS)
            _assert(close(float(np.asarray(b.compliance_rad_per_nm)[k]), d.spring.compliance_rad_per_nm, 1e-6, 1e-12),
                    f"ratio {r}: batch {np.asarray(b.compliance_rad_per_nm)[k]!r} != design_spring "
                    f"{d.spring.compliance_rad_per_nm!r}")

    classify(m, "design_gear_ratios(sin2, [20, 50])", batch.design_gear_ratios, SIN2, ACT, [20.0, 50.0], **LIMITS,
             raw=True, valid=True, check=lambda b: batch_ok(b, [20.0, 50.0]))
    for g in [[], [0.0], [-1.0], [NAN], ["20"], None, [[10.0, 20.0]], [1e300], "20"]:
        classify(m, f"design_gear_ratios({_bad_label(g)})", batch.design_gear_ratios, SIN2, ACT, g,
                 names="gear_ratio", raw=True, check=REFUSE)
    for kw in [dict(max_elongation_rad=-1.0), dict(max_velocity_rad_per_s="no"), dict(min_compliance_rad_per_nm=NAN),
               dict(max_compliance_rad_per_nm=0.0), dict(weights=[-1.0])]:
        classify(m, f"design_gear_ratios({kw})", batch.design_gear_ratios, SIN2, ACT, [20.0], **kw,
                 names=tuple(kw) + ("weight",), raw=True, check=REFUSE)
    for t, a in [(None, ACT), (SIN2, None), ("x", ACT)]:
        classify(m, f"design_gear_ratios({_bad_label(t)}, {_bad_label(a)})", batch.design_gear_ratios, t, a, [20.0],
                 names=("traj", "task", "actuator"), raw=True, check=REFUSE)


# ----------------------------------------------------------------------------------------------- hypothesis
bad_scalar = st.one_of(st.sampled_from([NAN, INF, -INF, 0.0, -0.0, 1e300, -1e300, 1e-300, 5e-324, "1", "False", None,
                                        True, 1 + 0j, [1.0], np.float64(NAN)]),
                       st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6))
pos_float = st.floats(1e-6, 1e3)


def _is_pos(v):
    return isinstance(v, (float, int, np.floating)) and not isinstance(v, bool) and math.isfinite(v) and 0 < v <= 1e100


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
@given(c=bad_scalar, tau=st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=5))
def test_h_linear_spring(c, tau):
    def run():
        s = springs.LinearSpring(c)
        return s, s.energy_j(tau), s.elongation_rad(tau)

    def chk(r):
        s, e, el = r
        if not (isinstance(c, (float, int)) and not isinstance(c, bool) and math.isfinite(c) and c >= 0):
            raise Wrong(f"LinearSpring accepted {c!r}")
        _eq(e, 0.5 * float(c) * np.square(tau), rel=1e-9, abs_=1e-300)
        _eq(el, float(c) * np.asarray(tau), rel=1e-9, abs_=1e-300)

    classify("springs", f"hyp LinearSpring({_bad_label(c)}).energy_j", run, names="compliance", check=chk)


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
@given(bp=st.lists(st.one_of(st.floats(-20, 20), st.sampled_from([NAN, INF, 0.0])), min_size=0, max_size=6),
       cs=st.lists(st.one_of(st.floats(-0.01, 0.05), st.sampled_from([NAN, 0.0])), min_size=0, max_size=6),
       tau=st.floats(-30, 30))
def test_h_piecewise_spring(bp, cs, tau):
    def run():
        s = springs.PiecewiseLinearSpring(bp, cs)
        return s, s.energy_j([tau]), s.elongation_rad([tau])

    def chk(r):
        s, e, el = r
        b = np.asarray(bp)
        if not (len(cs) == len(bp) - 1 and len(cs) >= 1 and np.all(np.isfinite(b)) and np.all(np.diff(b) > 0)
                and np.all(np.isfinite(cs)) and np.all(np.asarray(cs) >= 0)):
            raise Wrong(f"accepted breakpoints {bp} compliances {cs}")
        _eq(e, [_pwl_energy_quad(s, tau)], rel=2e-3, abs_=1e-6)
        _eq(el, [_pwl_elong_quad(s, tau)], rel=1e-3, abs_=1e-6)
        if e[0] < 0:
            raise Wrong(f"negative energy {e[0]} at torque {tau}")

    classify("springs", "hyp PiecewiseLinearSpring", run, names=("breakpoint", "compliance"), check=chk)


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
@given(field=st.sampled_from(ACT_FIELDS), v=bad_scalar)
def test_h_actuator(field, v):
    def chk(a):
        if not _is_pos(v) and not (field in ("coulomb_nm", "viscous_nm_s_per_rad", "gear_load_coulomb_fraction")
                                   and v == 0 and not isinstance(v, bool)):
            raise Wrong(f"accepted {field}={v!r}")
        if field == "gear_efficiency" and not v <= 1:
            raise Wrong(f"accepted {field}={v!r} above 1")
        if field in ("gear_efficiency", "gear_load_coulomb_fraction") and (a.gear_efficiency != 1
                                                                          or a.gear_load_coulomb_fraction):
            return  # the written-out reference below is the paper's eq. 1 (η = 1, c_l = 0)
        e = energy.energy_exact(SIN2, a, LIN)
        _assert(close(e, linear_energy(SIN2, a, 0.008), 1e-6, 1e-9), "energy")

    classify("parameters", f"hyp ActuatorParams({field}={_bad_label(v)})", lambda: sd.ActuatorParams(
        **{**ACT.to_dict(), field: v}), names=field, check=chk)


@settings(max_examples=120, deadline=None, suppress_health_check=list(HealthCheck))
@given(k=st.sampled_from(["frequency_hz", "position_amplitude_rad", "torque_amplitude_nm", "sample_rate_hz",
                          "torque_phase_rad"]), v=bad_scalar)
def test_h_sinusoid(k, v):
    kws = dict(frequency_hz=2.0, position_amplitude_rad=0.04, torque_amplitude_nm=5.0, sample_rate_hz=300.0)

    def run():
        tr = LoadTrajectory.sinusoid(**{**kws, k: v})
        return tr, energy.energy_exact(tr, ACT, LIN)

    def chk(r):
        tr, e = r
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)):
            raise Wrong(f"accepted {k}={v!r}")
        _assert(close(e, linear_energy(tr, ACT, 0.008), 1e-6, 1e-9), f"energy {e}")

    classify("trajectories", f"hyp sinusoid({k}={_bad_label(v)})", run, names=k, check=chk)


@settings(max_examples=120, deadline=None, suppress_health_check=list(HealthCheck))
@given(n=st.integers(0, 80), jitter=st.sampled_from([0.0, 0.05, -1.0]),
       q_kind=st.sampled_from(["sin", "const", "ramp", "half", "nan", "huge", "zero"]),
       tau_kind=st.sampled_from(["sin", "zero", "const", "inf", "huge", "short"]),
       allow_open=st.booleans())
def test_h_from_samples(n, jitter, q_kind, tau_kind, allow_open):
    t = _t(max(n, 1))[:n] if n else np.zeros(0)
    if jitter and n > 3:
        t = t.copy()
        t[2] += jitter * (t[1] if n > 1 else 1.0) if jitter > 0 else 0.0
        if jitter < 0:
            t = t[::-1]
    s = np.sin(2 * np.pi * t) if n else t
    q = {"sin": 0.05 * s, "const": np.full(n, 0.2), "ramp": np.linspace(0, 1, n), "half": np.sin(np.pi * t),
         "nan": np.r_[np.full(min(n, 1), NAN), 0.05 * s[1:]], "huge": 1e200 * s, "zero": np.zeros(n)}[q_kind]
    tau = {"sin": 5 * s, "zero": np.zeros(n), "const": np.full(n, 3.0), "inf": np.r_[5 * s[:-1], np.full(min(n, 1), INF)],
           "huge": 1e300 * s, "short": 5 * s[:-1]}[tau_kind]

    def run():
        tr = LoadTrajectory.from_samples(t, q, tau, allow_open=allow_open)
        return tr, energy.energy_exact(tr, ACT, LIN), energy.energy_convex(tr, ACT, LIN)

    def chk(r):
        tr, e, ec = r
        if q_kind in ("nan", "huge") or tau_kind in ("inf", "huge", "short") or jitter:
            raise Wrong(f"accepted q={q_kind} tau={tau_kind} jitter={jitter}")
        if q_kind in ("ramp", "half") and not allow_open:
            raise Wrong(f"open cycle {q_kind} accepted without allow_open")
        _assert(close(e, linear_energy(tr, ACT, 0.008), 1e-6, 1e-9), "energy")

    classify("trajectories", f"hyp from_samples(n={n}, q={q_kind}, tau={tau_kind}, jitter={jitter}, "
             f"allow_open={allow_open})", run,
             names=("time_s", "position_rad", "torque_nm", "samples", "length", "open", "cycle", "overflow"),
             check=chk) if not allow_open else classify(
        "trajectories", f"hyp from_samples(n={n}, q={q_kind}, tau={tau_kind}, jitter={jitter}, allow_open=True)",
        lambda: _open_ok(run), names=("time_s", "position_rad", "torque_nm", "samples", "length", "open", "cycle",
                                      "overflow"), check=chk)


def _open_ok(run):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OpenCycleWarning)
        return run()


@settings(max_examples=120, deadline=None, suppress_health_check=list(HealthCheck))
@given(me=st.one_of(st.none(), st.sampled_from([1e-9, 1e-6, 1e-3, 0.0, -1.0, NAN]), st.floats(1e-7, 1.0)),
       mv=st.one_of(st.none(), st.sampled_from([True, False, "False", 1e-9, 1e-3, 0.0]), st.floats(1e-3, 1e3)),
       mt=st.one_of(st.none(), st.sampled_from([True, 1e-6, -1.0]), st.floats(1e-3, 10.0)),
       seg=st.sampled_from([1, 1, 3, 0]), method=st.sampled_from(["auto", "cvxpy"]),
       freq=st.sampled_from([1.0, 2.0, 4.0]))
def test_h_design(me, mv, mt, seg, method, freq):
    tr = {1.0: SIN1, 2.0: SIN2, 4.0: SIN4}[freq]
    kw = dict(max_elongation_rad=me, max_velocity_rad_per_s=mv, max_torque_nm=mt, segments=seg, method=method)

    def chk(d):
        for name, v in (("max_elongation_rad", me), ("max_velocity_rad_per_s", mv), ("max_torque_nm", mt)):
            if v is not None and not (v is True or v is False or _is_pos(v)):
                raise Wrong(f"accepted {name}={v!r}")
        if seg < 1:
            raise Wrong("accepted segments=0")
        check_design(d, tr, **_bounds({k: v for k, v in kw.items() if v is not None and v is not False}))

    names = tuple(k for k, v in kw.items() if v is not None) + ("compliance", "constraint", "infeasible")
    classify("design", f"hyp design_spring(sin{freq:g}, {kw})", design_spring, tr, ACT, **kw, names=names, check=chk)


@settings(max_examples=100, deadline=None, suppress_health_check=list(HealthCheck))
@given(cur=st.one_of(st.floats(-100, 100), st.sampled_from([NAN, INF, 1e300, "3"])),
       dur=st.one_of(st.floats(1e-3, 1e12), st.sampled_from([0.0, -1.0, NAN, 1e50, 1e300])))
def test_h_thermal(cur, dur):
    run = thermal.runaway_current_a(ACT, THERM)

    def go():
        return thermal.winding_temperature_constant_current(cur, dur, ACT, THERM, n_points=51)

    def chk(r):
        if not (_is_pos(dur) and isinstance(cur, float) and math.isfinite(cur)):
            raise Wrong(f"accepted current={cur!r}, duration={dur!r}")
        if abs(cur) >= run:
            _assert(np.max(r.winding_c) <= thermal.MODEL_CEILING_C, f"winding {np.max(r.winding_c)} above the ceiling")
            return
        ss = thermal.steady_state_temperature(abs(cur), ACT, THERM)[0]
        w = r.winding_c
        if np.max(w) > ss * (1 + 1e-6) + 1e-9 or np.min(w) < THERM.ambient_temperature_c - 1e-9:
            raise Wrong(f"winding {np.min(w)}..{np.max(w)} outside [ambient, steady state {ss}]")
        if dur > 1e7:
            _eq(w[-1], ss, rel=1e-6)

    classify("thermal", f"hyp winding_temperature_constant_current({_bad_label(cur)}, {_bad_label(dur)})", go,
             names=("current", "duration", "runaway"), check=chk)


@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck))
@given(draws=st.sampled_from([1, 5, 17, 0, -1, 2.5]), chunk=st.sampled_from([1, 3, 2000, 0, -1, "4"]),
       tol=st.sampled_from([0.0, 0.05, -0.1, NAN, 1.2]), which=st.sampled_from(["spring", "torque", "speed", "motor"]))
def test_h_monte_carlo(draws, chunk, tol, which):
    kw = {f"{which}_tolerance" if which != "torque" else "torque_scale_tolerance": tol}

    def chk(r):
        if not (isinstance(draws, int) and draws >= 1) or not (isinstance(chunk, int) and chunk >= 1) or \
                not (0 <= tol < 1):
            raise Wrong(f"accepted draws={draws!r} chunk={chunk!r} {kw}")
        _assert(r.energy_j.shape == (draws,), r.energy_j.shape)
        if tol == 0.0:
            _eq(r.energy_j, np.full(draws, energy.energy_exact(SIN2, ACT, LIN)), rel=1e-9)

    classify("tasks", f"hyp monte_carlo(draws={draws!r}, chunk={chunk!r}, {kw})", tasks.monte_carlo, LIN, SIN2, ACT,
             draws=draws, chunk=chunk, **kw, names=("draws", "chunk") + tuple(kw), check=chk)


@settings(max_examples=100, deadline=None, suppress_health_check=list(HealthCheck))
@given(c=st.one_of(st.floats(0, 0.1), st.sampled_from([NAN, -0.001, INF, 1e300, "0.01", None])),
       traj=st.sampled_from(["sin1", "sin2", "sin4", "zero", "const", "allzero"]),
       fn=st.sampled_from(["energy_exact", "energy_convex", "energy_frictionless", "approximation_gap"]))
def test_h_energy(c, traj, fn):
    tr = {"sin1": SIN1, "sin2": SIN2, "sin4": SIN4, "zero": ZERO_TORQUE, "const": CONSTANT, "allzero": ALL_ZERO}[traj]

    def chk(e):
        if not (isinstance(c, float) and math.isfinite(c) and 0 <= c <= 1e6):
            raise Wrong(f"accepted spring={c!r}")
        if fn == "energy_exact":
            _assert(close(e, linear_energy(tr, ACT, c)), f"{e} vs {linear_energy(tr, ACT, c)}")
        if fn == "energy_convex":
            _assert(close(e, float(energy.energy_convex_curve(tr, ACT, [c])[0])), "convex curve")

    classify("energy", f"hyp {fn}({traj}, {_bad_label(c)})", getattr(energy, fn), tr, ACT, c, names=("spring", "compliance"),
             check=chk)


# ----------------------------------------------------------------------------------------------- round 2: independent answers
# Each case below has an expected answer computed without the code under test: an analytic optimum, a brute-force
# grid of eq. 9 written out in tests/test_r2_reference.py, the matrix exponential of eq. 6, or a documented bound.
from test_r2_reference import _ref_thermal, ref_energy_convex  # noqa: E402 - the second implementation


def _k_star(f, a_q, a_tau, act):
    """Analytic parallel optimum for a rigid series path and an in-phase sinusoid: A_tau/A_q + eta I_m r^2 w^2.

    With alpha = 0 the motor velocity r q̇_l does not depend on k_p; eq. 9 is then
    sum (I_m r q̈ + b_m r q̇ - (tau - k q)/(r eta))^2/km^2 + terms constant or vanishing in k (k q q̇ sums to
    0 over a cycle); the sin part vanishes at k = A_tau/A_q + eta I_m r^2 w^2, the cos part does not depend on k.
    """
    return a_tau / a_q + act.gear_efficiency * act.inertia_kg_m2 * act.gear_ratio**2 * (2 * np.pi * f) ** 2


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(f=st.sampled_from([0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0]), a_q=st.floats(0.05, 1.0), a_tau=st.floats(0.0, 50.0), r=st.floats(5.0, 100.0),
       eta=st.floats(0.5, 1.0))
def test_h_parallel_analytic_optimum(f, a_q, a_tau, r, eta):
    tr = LoadTrajectory.sinusoid(f, position_amplitude_rad=a_q, torque_amplitude_nm=a_tau)
    act = ACT.replace(gear_ratio=r).with_gear_efficiency(eta)
    want = _k_star(f, a_q, a_tau, act)

    def eq9(k):  # the reference eq. 9 of the series path
        return ref_energy_convex(LoadTrajectory(
            tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2, tr.torque_nm - k * tr.position_rad,
            tr.torque_rate_nm_per_s - k * tr.velocity_rad_per_s, tr.torque_accel_nm_per_s2 - k * tr.acceleration_rad_per_s2,
            periodic=True), act, 0.0)

    def check(k):
        # A minimum found from function values is located to sqrt(eps |E| / E'') only: where eq. 9 is flat
        # (a small k* against large constant terms, e.g. 0.0148 N·m/rad for r = 5, eta = 0.5) that is ~1e-6 of k*.
        # So: within 1e-6 of the analytic k*, or indistinguishable from it in eq. 9 (8 ulps of the energy).
        e_k, e_star = eq9(k), eq9(want)
        _assert(close(k, want, 1e-6, 1e-9) or e_k <= e_star + 8 * np.finfo(float).eps * abs(e_star),
                f"k = {k!r}, analytic {want!r}; eq. 9 {e_k!r} vs {e_star!r}")

    classify("parallel", f"optimal_parallel_stiffness(f={f:.3g}, A_q={a_q!r}, A_tau={a_tau!r}, r={r!r}, "
             f"eta={eta!r})", parallel.optimal_parallel_stiffness, tr, act, 0.0, valid=True, check=check)


def test_parallel_table():
    m = "parallel"
    sin2 = SIN2
    for bad, nm in [(None, "bounds_nm_per_rad"), ((0.0,), "bounds_nm_per_rad"), ((NAN, None), "bounds_nm_per_rad"),
                    ((5.0, 1.0), "bounds_nm_per_rad"), (("0", None), "bounds_nm_per_rad")]:
        classify(m, f"optimal_parallel_stiffness(bounds={bad!r})", parallel.optimal_parallel_stiffness, sin2, ACT, 0.0,
                 bounds_nm_per_rad=bad, names=nm, check=REFUSE)
    for args, nm in [((None, ACT), "traj"), ((sin2, None), "actuator"), ((sin2, ACT, NAN), "spring"),
                     ((sin2, ACT, -0.01), "spring")]:
        classify(m, f"optimal_parallel_stiffness{tuple(_bad_label(a) for a in args)}",
                 parallel.optimal_parallel_stiffness, *args, names=(nm, "compliance", "tasks"), check=REFUSE)
    want = _k_star(2.0, float(np.max(np.abs(sin2.position_rad))), float(np.max(np.abs(sin2.torque_nm))), ACT)
    classify(m, "optimal_parallel_stiffness(sin2) = 172.374", parallel.optimal_parallel_stiffness, sin2, ACT, 0.0,
             valid=True, check=lambda k: _assert(close(k, want, 1e-6) and abs(want - 172.374) < 1e-3, (k, want)))
    # a finite upper bound below the optimum: the bound
    classify(m, "optimal_parallel_stiffness(bounds=(0, 100))", parallel.optimal_parallel_stiffness, sin2, ACT, 0.0,
             bounds_nm_per_rad=(0.0, 100.0), valid=True, check=lambda k: _assert(close(k, 100.0, 1e-9), k))
    # the joint never moves: every k_p gives the same energy, the lower bound is returned
    still = traj_from(np.zeros(N), 3 * np.sin(2 * np.pi * TT))
    classify(m, "optimal_parallel_stiffness(joint at rest)", parallel.optimal_parallel_stiffness, still, ACT, 0.0,
             valid=True, check=lambda k: _assert(k == 0.0, k))
    # a linear series spring: against a brute-force grid of eq. 9 written out (reference implementation)
    tr = traj_from(0.3 * np.sin(2 * np.pi * TT), 8 * np.sin(2 * np.pi * TT + 0.4))

    def series(k):
        return LoadTrajectory(tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2,
                              tr.torque_nm - k * tr.position_rad, tr.torque_rate_nm_per_s - k * tr.velocity_rad_per_s,
                              tr.torque_accel_nm_per_s2 - k * tr.acceleration_rad_per_s2, periodic=True)

    grid = np.linspace(0.0, 200.0, 2001)
    e = np.array([ref_energy_convex(series(k), ACT, 0.004) for k in grid])
    classify(m, "optimal_parallel_stiffness(alpha 0.004) vs grid", parallel.optimal_parallel_stiffness, tr, ACT,
             0.004, valid=True, check=lambda k: _assert(ref_energy_convex(series(k), ACT, 0.004) <= e.min() + 1e-12
                                                        and abs(k - grid[e.argmin()]) <= grid[1], (k, grid[e.argmin()])))
    # with a (nearly) rigid series spring eq. 9 is convex in k_p with its minimum at 172.374: the best grid point
    classify(m, "design_with_parallel_spring(rigid series, grid [0, 100, 172.374, 250])",
             parallel.design_with_parallel_spring, sin2, ACT, [0.0, 100.0, 172.374, 250.0],
             max_compliance_rad_per_nm=1e-15, valid=True, raw=True,
             check=lambda d: _assert(d.parallel_stiffness_nm_per_rad == 172.374, d.table))
    for g in [[], [NAN], "1", None, [[1.0, 2.0], [3.0]]]:
        classify(m, f"design_with_parallel_spring({_bad_label(g)})", parallel.design_with_parallel_spring, sin2, ACT, g,
                 names="parallel_stiffnesses_nm_per_rad", check=REFUSE)


@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck))
@given(eta=st.one_of(st.floats(0.3, 1.0), st.sampled_from([1.0, 0.5])), dd=st.booleans(),
       alpha=st.floats(0.0, 0.02), seed=st.integers(0, 50))
def test_h_efficiency_against_the_reference(eta, dd, alpha, seed):
    from test_r2_reference import _harmonic_traj

    tr = _harmonic_traj(n=96, seed=seed)
    act = ACT.with_gear_efficiency(eta, direction_dependent=dd)
    want = ref_energy_convex(tr, act, alpha)
    classify("efficiency", f"energy_convex(eta={eta:.3g}, dd={dd}, alpha={alpha:.3g}, seed={seed})",
             energy.energy_convex, tr, act, alpha, valid=True,
             check=lambda e: _assert(close(e, want, 1e-9, 1e-12), f"{e!r} != reference {want!r}"))


def test_efficiency_table():
    m = "efficiency"
    for v in [0.0, -0.5, 1.2, NAN, INF, "0.9", None, True]:
        classify(m, f"with_gear_efficiency({v!r})", ACT.with_gear_efficiency, v, names="efficiency", check=REFUSE)
    classify(m, "with_gear_efficiency(0.9, 'yes')", ACT.with_gear_efficiency, 0.9, "yes", names="direction_dependent",
             check=REFUSE)
    # the direction-dependent model: eta driving, 1/eta back-driven is eta_bar plus c_l|tau|/r (documented identity)
    for eta in (0.5, 0.8, 1.0):
        classify(m, f"with_gear_efficiency({eta}, direction_dependent=True)", ACT.with_gear_efficiency, eta, True,
                 valid=True, check=lambda a, eta=eta: _assert(
                     close(1 / a.gear_efficiency, 0.5 * (eta + 1 / eta), 1e-12)
                     and close(a.gear_load_coulomb_fraction, 0.5 * (1 / eta - eta), 1e-12, 1e-15), a))
    # the runner's gear_efficiency: (0, 1]
    for v, ok in [(1.0, True), (0.3, True), (1.0 + 1e-9, False), (1.2, False), (1.5, False), (0.0, False), (NAN, False)]:
        classify(m, f"runner gear_efficiency={v!r}", runner.validate_parameters, False, gear_efficiency=v,
                 valid=ok, check=(lambda p, v=v: _assert(p.gear_efficiency == v, p)) if ok else REFUSE)


@settings(max_examples=50, deadline=None, suppress_health_check=list(HealthCheck))
@given(cur=st.lists(st.floats(0.0, 9.0), min_size=2, max_size=6), steps=st.lists(st.floats(0.5, 2000.0), min_size=5,
                                                                                       max_size=5))
def test_h_thermal_against_the_matrix_exponential(cur, steps):
    n = len(cur)
    t = np.concatenate([[0.0], np.cumsum(steps[: n - 1])])
    i = np.array(cur)
    # stay below runaway (the closed form has no steady state there; runaway is its own error, tested apart)
    i = np.minimum(i, 0.9 * thermal.runaway_current_a(ACT, THERM))
    ref = _ref_thermal(t, i, ACT, THERM) + THERM.ambient_temperature_c
    if np.max(ref[:, 0]) > thermal.MODEL_CEILING_C:
        classify("thermal", f"winding_temperature(above the ceiling {cur})", thermal.winding_temperature, t, i, ACT,
                 THERM, names=("current_a", "runaway"), check=REFUSE)
        return
    classify("thermal", f"winding_temperature({cur}, {steps})", thermal.winding_temperature, t, i, ACT, THERM,
             valid=True, check=lambda r: (np.testing.assert_allclose(r.winding_c, ref[:, 0], rtol=1e-9, atol=1e-9),
                                          np.testing.assert_allclose(r.housing_c, ref[:, 1], rtol=1e-9, atol=1e-9)))


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(kv_rpm=st.floats(100.0, 170.0), name=st.one_of(st.just("ok"), st.sampled_from([None, ["a", "b"], 3, "", True])))
def test_h_motor_loader(kv_rpm, name):
    import tempfile

    import yaml

    raw = yaml.safe_load((motors.catalogue_dir() / "maxon_ec45flat_30w_36v.yaml").read_text(encoding="utf-8"))
    kv = kv_rpm * 2 * np.pi / 60
    raw["values"]["speed_constant_rad_per_s_per_v"] = {"value": kv, "published": f"{kv_rpm!r} rpm/V",
                                                       "source": "maxon_2012"}
    raw["values"].pop("no_load_speed_rad_per_s")
    raw["not_published"]["no_load_speed_rad_per_s"] = "removed by the fuzz case"
    if name != "ok":
        raw["name"] = name
    product = raw["values"]["torque_constant_nm_per_a"]["value"] * kv
    ok = name == "ok" and abs(product - 1) <= motors.KT_KV_TOLERANCE * (1 - 1e-9)
    edge = abs(abs(product - 1) - motors.KT_KV_TOLERANCE) < 1e-9  # rounding at the tolerance: either answer
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "fuzz_motor.yaml"
        p.write_text(yaml.safe_dump(raw, allow_unicode=True, sort_keys=False), encoding="utf-8")
        label = f"load_motor_file(kt*kv={product:.4f}, name={name!r})"
        if edge:
            return
        if ok:
            classify("motors", label, motors.load_motor_file, p, valid=True,
                     check=lambda mo: _assert(close(mo.speed_constant_rad_per_s_per_v, kv, 1e-12), mo))
        else:
            classify("motors", label, motors.load_motor_file, p, names=("fuzz_motor.yaml",),
                     check=REFUSE)


def test_motors_round2_table(tmp_path):
    import yaml

    m = "motors"
    base = yaml.safe_load((motors.catalogue_dir() / "maxon_ec45flat_30w_36v.yaml").read_text(encoding="utf-8"))
    cases = {
        "name null": lambda r: r.__setitem__("name", None),
        "manufacturer list": lambda r: r.__setitem__("manufacturer", ["a", "b"]),
        "model number": lambda r: r.__setitem__("model", 3),
        "part_number list": lambda r: r.__setitem__("part_number", ["1", "2"]),
        "1e200 V": lambda r: r["values"].__setitem__("nominal_voltage_v", {"value": 1e200, "published": "1e200 V",
                                                                           "source": "maxon_2012"}),
        "reason null": lambda r: r["not_published"].__setitem__("mass_kg", None),
    }
    for label, edit in cases.items():
        raw = yaml.safe_load(yaml.safe_dump(base))
        edit(raw)
        p = tmp_path / f"case_{len(label)}.yaml"
        p.write_text(yaml.safe_dump(raw, allow_unicode=True, sort_keys=False), encoding="utf-8")
        classify(m, f"load_motor_file({label})", motors.load_motor_file, p, names=(p.name,), check=REFUSE)
    mo = motors.motor("maxon_ec45flat_30w_36v")
    for v in [NAN, -300.0, "25", None]:
        classify(m, f"thermal_from_motor(ambient={v!r})", motors.thermal_from_motor, mo, ambient_temperature_c=v,
                 names="ambient_temperature_c", check=REFUSE)
    th = motors.thermal_from_motor(mo)
    # derived capacitances: C_w = tau_w / R_wh, C_h = tau_m / R_ha (documented)
    classify(m, "thermal_from_motor(maxon 30 W) capacitances", lambda: th, valid=True, check=lambda t: _assert(
        close(t.c_wa_j_per_k, 11.5 / 3.96, 1e-12) and close(t.c_ha_j_per_k, 251.0 / 5.7, 1e-12), t))


def _ref_rigid_eq8(tr, act):
    """Eq. 8 of the rigid actuator (α = 0), with sign(q̇_m) = 0 inside the package's documented standstill band
    |q̇_m| <= 1e-9·r·max|q̇_l| (a sinusoid's turning points are round-off, not motion)."""
    r = act.gear_ratio
    dq, ddq = r * tr.velocity_rad_per_s, r * tr.acceleration_rad_per_s2
    sign = np.where(np.abs(dq) <= 1e-9 * r * float(np.max(np.abs(tr.velocity_rad_per_s))), 0.0, np.sign(dq))
    mu = act.coulomb_nm + act.gear_load_coulomb_fraction * np.abs(tr.torque_nm) / r
    tau = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + mu * sign - tr.torque_nm / (r * act.gear_efficiency)
    km2 = act.torque_constant_nm_per_a ** 2 / act.resistance_ohm
    return tr.dt_s * float(np.sum(tau * tau / km2 + tau * dq))


def test_atlas_round2_table():
    m = "atlas"
    act0 = ACT.replace(coulomb_nm=0.0)
    for tr, a, lab in [(ALL_ZERO, act0, "all zero, no Coulomb"), (ALL_ZERO, ACT, "all zero"),
                       (ZERO_TORQUE, ACT, "zero torque")]:
        classify(m, f"design_cell({lab}, stand-in) saving", atlas.design_cell, tr, a, LIMITS, THERM, valid=True,
                 raw=True, model="convex", check=lambda row, tr=tr, a=a: _assert(
                     close(row["rigid_j"], ref_energy_convex(tr, a, 0.0), 1e-9, 1e-12) and row["saving_pct"] == 0.0,
                     row))
        classify(m, f"design_cell({lab}, true model) saving", atlas.design_cell, tr, a, LIMITS, THERM, valid=True,
                 raw=True, check=lambda row, tr=tr, a=a: _assert(
                     close(row["rigid_j"], _ref_rigid_eq8(tr, a), 1e-9, 1e-12) and row["saving_pct"] == 0.0
                     and row["energy_j"] == row["energy_exact_j"], row))
        classify(m, f"nonlinear_gain({lab})", atlas.nonlinear_gain, tr, a, LIMITS, valid=True, raw=True,
                 check=lambda g: _assert(g["saving_j"] == 0.0 and g["saving_pct"] == 0.0, g))
    classify(m, "derivative_comparison(constant torque)", atlas.derivative_comparison, {("c", "knee"): CONSTANT},
             {("c", "knee"): CONSTANT}, ACT, valid=True, raw=True,
             check=lambda df: _assert(df.difference_pct.iloc[0] == 0.0 and df.torque_rate_rms_diff_pct.iloc[0] == 0.0,
                                      df.T))
    # the unconstrained optimum of a cell against a brute-force grid of the reference eq. 9
    grid = np.linspace(0.0, 0.03, 3001)
    e = np.array([ref_energy_convex(SIN1, ACT, a) for a in grid])
    classify(m, "design_cell(sin1) unconstrained vs grid", atlas.design_cell, SIN1, ACT, LIMITS, THERM, valid=True,
             raw=True, model="convex", check=lambda row: _assert(
                 ref_energy_convex(SIN1, ACT, row["unconstrained_mrad_per_nm"] * 1e-3) <= e.min() + 1e-12
                 and abs(row["unconstrained_mrad_per_nm"] * 1e-3 - grid[e.argmin()]) <= grid[1], row))
    for lim in [None, [1, 2], "paper"]:
        for fn, args in [(atlas.design_cell, (SIN2, ACT, lim, THERM)), (atlas.nonlinear_gain, (SIN2, ACT, lim))]:
            classify(m, f"{fn.__name__}(limits={lim!r})", fn, *args, names="limits", check=REFUSE)
    for d in [0.0, -5.0, NAN, "1"]:
        classify(m, f"hour_temperature_c(duration_s={d!r})", atlas.hour_temperature_c, SIN2, ACT, 0.0, THERM,
                 duration_s=d, names="duration_s", check=REFUSE)


#: The runner's documented integer maxima (seadesign.book.runner.INTEGER_MAXIMUM), written out independently.
RUNNER_INT_MAX = {"segments": 1000, "n_compliances": 100_000, "sweep_points": 1000, "gear_ratio_points": 1000,
                  "parallel_stiffness_points": 1000, "monte_carlo_draws": 10**7}


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(key=st.sampled_from(sorted(RUNNER_INT_MAX)),
       v=st.one_of(st.integers(-5, 10**13), st.sampled_from([NAN, INF, 2.5, 1e300, "3", None, True])))
def test_h_runner_integer_ranges(key, v):
    ok = isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= RUNNER_INT_MAX[key]
    classify("runner", f"validate_parameters({key}={v!r})", runner.validate_parameters, False, **{key: v},
             valid=ok, names=key, check=(lambda p: _assert(getattr(p, key) == v, p)) if ok else REFUSE)


def test_cli_runner_round2(tmp_path, stub_papermill):
    for key, v in [("n_compliances", 10**12), ("segments", 10**8), ("segments", ".nan"), ("gear_efficiency", 1.2)]:
        p = tmp_path / f"{key}.yml"
        p.write_text(f"01_modeling:\n  {key}: {v}\n" if key == "n_compliances" else f"04_optimization:\n  {key}: {v}\n"
                     if key == "segments" else f"07_actuator:\n  {key}: {v}\n")
        classify("runner", f"runner CLI {key}={v}", _cli, runner.main, [str(p), "--out", str(tmp_path / "o")],
                 tmp_path / "o", names=(key,), check=REFUSE)


# ----------------------------------------------------------------------------------------------- actuator / drive limits
# Expected answers from outside the code under test: eq. 1/5/7/8 written out again with a compliance grid
# (tests/test_true_model.py's reference and brute_force), eq. 1 without its Coulomb term and eq. 9 written out
# below (the drive limits of the convex model), eq. 6's closed form and its matrix exponential, a periodic
# derivative by numpy's FFT, and the motor records read as their documentation says.
from test_true_model import brute_force, reference  # noqa: E402 - eq. 1/5/7/8 again, and a grid over compliance

from seadesign import actuator as actsel  # noqa: E402
from seadesign.design import drive_limits  # noqa: E402

#: eq. 6's copper coefficient that thermal_from_motor documents as its default [1/K]
COPPER_ALPHA = 0.00393


def _elastic_traj(seed, n=200, period=1.0, stiffness=150.0, scale=1.0):
    """A periodic load of harmonics 1-3, partly elastic (a spring of about 1/stiffness helps), analytic derivatives."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * period / n
    ch = np.zeros((6, n))  # q, q', q'', noise, noise', noise''
    for k in (1, 2, 3):
        w = 2 * np.pi * k / period
        for row, amp in ((0, rng.uniform(0.05, 0.25) / k), (3, rng.uniform(1.0, 5.0) / k)):
            p = rng.uniform(0, 2 * np.pi)
            ch[row] += amp * np.sin(w * t + p)
            ch[row + 1] += amp * w * np.cos(w * t + p)
            ch[row + 2] -= amp * w**2 * np.sin(w * t + p)
    tau = scale * (stiffness * ch[:3] + ch[3:])
    return LoadTrajectory(t, ch[0], ch[1], ch[2], tau[0], tau[1], tau[2], periodic=True, label=f"elastic {seed}")


def _ref_free_current(tr, act, alpha):
    """Eq. 1 without the Coulomb term (the drive limits of the convex model) / k_t, and eq. 7's q̇_m.

    Samples along axis 0, compliances ``alpha`` along axis 1 [A], [rad/s]. Constant gear efficiency only.
    """
    a = np.atleast_1d(np.asarray(alpha, dtype=float))[None, :]
    r = act.gear_ratio
    dq = r * (tr.velocity_rad_per_s[:, None] - tr.torque_rate_nm_per_s[:, None] * a)
    ddq = r * (tr.acceleration_rad_per_s2[:, None] - tr.torque_accel_nm_per_s2[:, None] * a)
    tau_m = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq - tr.torque_nm[:, None] / (r * act.gear_efficiency)
    return tau_m / act.torque_constant_nm_per_a, dq


def _ref_ddt(x, dt):
    """Periodic time derivative along axis 0 over every harmonic (numpy's FFT); exact on a band-limited signal."""
    n = x.shape[0]
    c = np.fft.rfft(x, axis=0) * (2j * np.pi * np.arange(n // 2 + 1) / (n * dt))[:, None]
    if n % 2 == 0:
        c[-1] = 0.0
    return np.fft.irfft(c, n, axis=0)


def _ref_free_voltage(tr, act, alpha, inductance=0.0):
    """Eq. 5 without friction, R_m i_m + L di_m/dt + k_t q̇_m, per sample and compliance [V]."""
    i, dq = _ref_free_current(tr, act, alpha)
    return act.resistance_ohm * i + inductance * _ref_ddt(i, tr.dt_s) + act.torque_constant_nm_per_a * dq


def _ref_eq9(tr, act, alphas):
    return np.array([ref_energy_convex(tr, act, float(a)) for a in np.atleast_1d(alphas)])


def _ref_steady_c(i_rms, r0, th):
    """Eq. 6 at rest, T_w = T_a + (R_wh + R_ha) i² R0 (1 + α_Cu (T_w − T_a)), solved for T_w [°C]; inf: runaway."""
    g = i_rms**2 * r0 * (th.r_wh_k_per_w + th.r_ha_k_per_w)
    den = 1.0 - th.copper_coefficient_per_k * g
    return th.ambient_temperature_c + g / den if den > 0 else math.inf


def _ref_rms_for(t_max, r0, th):
    """The same closed form solved for the RMS current that gives T_w = t_max [A]."""
    rise = t_max - th.ambient_temperature_c
    return math.sqrt(rise / (r0 * (th.r_wh_k_per_w + th.r_ha_k_per_w) * (1.0 + th.copper_coefficient_per_k * rise)))


def _ref_motor_thermal(m, ambient=25.0):
    """Eq. 6's network from a motor record as documented: published capacitances, else C_w = τ_w/R_wh, C_h = τ_m/R_ha."""
    import types

    r_wh, r_ha = m.thermal_resistance_winding_housing_k_per_w, m.thermal_resistance_housing_ambient_k_per_w
    c_w = m.thermal_capacitance_winding_j_per_k or m.thermal_time_constant_winding_s / r_wh
    c_h = m.thermal_capacitance_housing_j_per_k or m.thermal_time_constant_motor_s / r_ha
    return types.SimpleNamespace(r_wh_k_per_w=r_wh, r_ha_k_per_w=r_ha, c_wa_j_per_k=c_w, c_ha_j_per_k=c_h,
                                 copper_coefficient_per_k=COPPER_ALPHA, ambient_temperature_c=ambient)


def _ref_hour_c(m, r0, i_rms, duration_s, ambient):
    """Winding temperature after duration_s at a constant current: eq. 6 by the matrix exponential [°C]."""
    import types

    th = _ref_motor_thermal(m, ambient)
    return ambient + float(_ref_thermal(np.array([0.0, duration_s]), np.array([i_rms, i_rms]),
                                        types.SimpleNamespace(resistance_ohm=r0), th)[-1, 0])


def _ref_resistance(m):
    """R_m of the model from the record: phase-to-phase and q-axis as published, per-phase doubled (documented)."""
    return m.terminal_resistance_ohm * (2.0 if m.resistance_convention == "per_phase" else 1.0)


def _ref_candidate(m, r, mu):
    """The documented candidate: the motor record's k_t, R, rotor inertia, viscous friction, speed, torque, voltage."""
    speed = m.max_speed_rad_per_s if m.max_speed_rad_per_s is not None else m.no_load_speed_rad_per_s
    b_m = m.viscous_nm_s_per_rad if m.viscous_nm_s_per_rad is not None else \
        m.torque_constant_nm_per_a * m.no_load_current_a / m.no_load_speed_rad_per_s  # Sec. II-A.1
    return dict(torque_constant_nm_per_a=m.torque_constant_nm_per_a, resistance_ohm=_ref_resistance(m),
                inertia_kg_m2=m.rotor_inertia_kg_m2, viscous_nm_s_per_rad=b_m,
                coulomb_nm=mu, gear_ratio=r, max_velocity_rad_per_s=speed, continuous_torque_nm=m.continuous_torque_nm,
                voltage_v=m.nominal_voltage_v)


def _ref_limits(m, act):
    """design_actuator's documented limits of one motor, as numbers (rated speed, nominal voltage, I_cont)."""
    irms = m.continuous_current_a if m.continuous_current_a is not None else \
        act.continuous_torque_nm / act.torque_constant_nm_per_a
    lim = {"max_velocity_rad_per_s": act.max_velocity_rad_per_s, "max_voltage_v": act.voltage_v,
           "max_rms_current_a": irms}
    if m.peak_current_a is not None:
        lim["max_current_a"] = m.peak_current_a
    return lim


#: catalogue motors with a thermal model and a viscous friction (so design_actuator's best rows are all finite)
ACT_MOTORS = ("maxon_ec45flat_30w_36v", "maxon_ec90flat_260w_48v", "tmotor_u8_kv100_table_i")


def _pareto_ref(energy, size):
    """Non-dominated rows (lower energy and lower size are better), by pairwise comparison."""
    e, s = np.asarray(energy, float), np.asarray(size, float)
    return [not any((e[j] <= e[i] and s[j] <= s[i]) and (e[j] < e[i] or s[j] < s[i]) for j in range(len(e)))
            for i in range(len(e))]


def _check_selection(sel, tasks_, weights, names, ratios, mu, eta, limits=actsel.LIMITS):
    """Every candidate of design_actuator against eq. 8 and its limits written out (reference) and a compliance grid
    (brute_force, one task), against design_spring called per candidate (a second path), and the ranking, the
    hour-long winding (matrix exponential of eq. 6) and the Pareto front recomputed from those."""
    cat = motors.load_catalogue()
    cand = sel.candidates
    _assert(len(cand) == len(names) * len(ratios), f"{len(cand)} candidates for {len(names)} x {len(ratios)}")
    periods = [len(t.time_s) * (t.time_s[1] - t.time_s[0]) for t in tasks_]  # one cycle each: n dt
    wsum = float(sum(weights))
    mine = {}
    for _, row in cand.iterrows():
        mo, r = cat[row["motor"]], float(row["gear_ratio"])
        _assert(r in ratios, row)
        act = motors.actuator_from_motor(mo, r, coulomb_friction_nm=mu, max_velocity_rad_per_s=(
            None if mo.max_speed_rad_per_s is not None else "no_load")).with_gear_efficiency(eta)
        lim = _ref_limits(mo, act)
        lim = {k: v for k, v in lim.items() if {"max_velocity_rad_per_s": "velocity", "max_voltage_v": "voltage",
                                                 "max_rms_current_a": "rms_current",
                                                 "max_current_a": "current"}[k] in limits}
        kw = {k: (True if k in ("max_velocity_rad_per_s", "max_voltage_v") else v) for k, v in lim.items()}
        try:
            d = design_spring(tasks_, act, weights=weights, model="true", **kw)  # the second path
        except InfeasibleDesignError:
            d = None
        _assert(bool(row["feasible"]) == (d is not None), f"feasible {row['feasible']} but design_spring gives {d}")
        if len(tasks_) == 1:
            bf = brute_force(tasks_[0], act, lim, 0.6)
            if bf is not None:
                _assert(row["feasible"], f"{row['motor']} r={r}: the grid finds {bf} but the candidate is infeasible")
        if not row["feasible"]:
            continue
        c = 1e-3 * float(row["compliance_mrad_per_nm"])
        refs = [reference(t, act, np.array([c])) for t in tasks_]
        for key, bound in lim.items():
            k2 = "max_velocity_rad_per_s (peak)" if key == "max_velocity_rad_per_s" else key
            worst = max(float(rf[k2][0]) for rf in refs)
            _assert(worst <= bound * (1 + FEASIBILITY_RTOL) + 1e-12,
                    f"{row['motor']} r={r}: {key} {worst!r} > {bound!r} (eq. 1/5/7)")
        e = sum(w * float(rf["energy"][0]) for w, rf in zip(weights, refs)) / wsum  # per cycle, weighted mean
        # tolerances: the same compliance through two sums of eq. 8 agrees to round-off (1e-9); two solves of the
        # same problem (the second path) agree to the exact solver's tie level, far inside 1e-6
        _assert(close(float(row["energy_j"]), e, 1e-9, 1e-12), f"energy_j {row['energy_j']!r} != eq. 8 {e!r}")
        c2 = d.spring.compliance_rad_per_nm  # the second path's spring, its eq. 8 written out
        e2 = sum(w * float(reference(t, act, np.array([c2]))["energy"][0]) for w, t in zip(weights, tasks_)) / wsum
        _assert(close(float(row["energy_j"]), e2, 1e-6, 1e-12),
                f"energy_j {row['energy_j']!r} != {e2!r}, design_spring's spring (c = {c2!r}) by eq. 8")
        if len(tasks_) == 1 and bf is not None:
            _assert(e <= bf[1] + 1e-9 * abs(bf[1]) + 1e-12, f"{row['motor']} r={r}: {e!r} worse than the grid {bf}")
        share = [w * p for w, p in zip(weights, periods)]
        rms = math.sqrt(sum(s * float(rf["max_rms_current_a"][0]) ** 2 for s, rf in zip(share, refs)) / sum(share))
        _assert(close(float(row["rms_current_a"]), rms, 1e-9, 1e-12),
                f"rms_current_a {row['rms_current_a']!r} != {rms!r}")
        mine[(row["motor"], r)] = (e2, rms, act)
    # the ranking from the second path's energies
    best = sel.best.set_index("motor")
    want_best = {}
    for name in names:
        per = {r: v for (n, r), v in mine.items() if n == name}
        if per:
            order = sorted(per, key=lambda r: per[r][0])
            if len(order) > 1:  # a tie would leave either answer right; the inputs give none
                assert per[order[1]][0] - per[order[0]][0] > 1e-6 * abs(per[order[0]][0]), per
            want_best[name] = order[0]
    _assert(sorted(best.index) == sorted(want_best), f"best motors {sorted(best.index)} != {sorted(want_best)}")
    for name, r in want_best.items():
        _assert(float(best.at[name, "gear_ratio"]) == r, f"{name}: best ratio {best.at[name, 'gear_ratio']} != {r}")
        e, rms, act = mine[(name, r)]
        hour = _ref_hour_c(cat[name], _ref_resistance(cat[name]), rms, 3600.0, 25.0)
        _assert(close(float(best.at[name, "winding_1h_c"]), hour, 1e-9, 1e-9),
                f"{name}: winding_1h_c {best.at[name, 'winding_1h_c']!r} != eq. 6 {hour!r}")
    if want_best:
        winner = min(want_best, key=lambda n: mine[(n, want_best[n])][0])
        _assert(sel.winner == winner, f"winner {sel.winner} != {winner}")
        ns = sorted(want_best)
        front = _pareto_ref([mine[(n, want_best[n])][0] for n in ns], [cat[n].continuous_torque_nm for n in ns])
        _assert([bool(best.at[n, "pareto"]) for n in ns] == front, f"pareto {list(best['pareto'])} != {front}")


def test_actuator_table():
    m = "actuator"
    cat = motors.load_catalogue()
    m30 = cat["maxon_ec45flat_30w_36v"]
    # (a) malformed arguments of design_actuator, each refused with an error naming it
    da = functools.partial(actsel.design_actuator, tasks=[SIN1], motors=[m30], gear_ratios=[50.0],
                           coulomb_friction_nm=0.02, progress=False)
    bad = [("tasks", None), ("tasks", []), ("tasks", "walk"), ("tasks", 3.0),
           ("gear_ratios", "50"), ("gear_ratios", ["30", "60"]), ("gear_ratios", [True]), ("gear_ratios", True),
           ("gear_ratios", None), ("gear_ratios", []), ("gear_ratios", [NAN]), ("gear_ratios", [30.0, INF]),
           ("gear_ratios", [-5.0]), ("gear_ratios", [0.0]), ("gear_ratios", [[30.0, 60.0], [1.0]]),
           ("gear_ratios", [[30.0, 60.0]]), ("gear_ratios", np.array([30 + 1j])), ("gear_ratios", np.zeros(0)),
           ("ambient_temperature_c", NAN), ("ambient_temperature_c", INF), ("ambient_temperature_c", 1e6),
           ("ambient_temperature_c", -300.0), ("ambient_temperature_c", "25"), ("ambient_temperature_c", None),
           ("ambient_temperature_c", True), ("coulomb_friction_nm", -1.0), ("coulomb_friction_nm", NAN),
           ("coulomb_friction_nm", "0.02"), ("coulomb_friction_nm", None), ("gear_efficiency", 0.0),
           ("gear_efficiency", 1.5), ("gear_efficiency", NAN), ("gear_efficiency", "0.9"), ("gear_efficiency", True),
           ("direction_dependent", "yes"), ("inductance", "yes"), ("segments", 0), ("segments", "2"),
           ("segments", 2.5), ("limits", ["bogus"]), ("limits", "velocity"), ("limits", [3]), ("limits", None),
           ("tasks", [SIN1, "x"]), ("motors", 3), ("transmission", "x"), ("transmission", {"bogus": 1}),
           ("n_jobs", "x"), ("n_jobs", 0), ("progress", "x"),
           ("size", "bogus"), ("size", "mass_kg"), ("model", "bogus"), ("model", None), ("motors", []),
           ("motors", ["nope"]), ("motors", [3]), ("motors", "nope"), ("motors", {}), ("weights", [-1.0]),
           ("weights", [NAN]), ("weights", ["1"]), ("weights", [1.0, 2.0]), ("max_elongation_rad", -1.0),
           ("max_elongation_rad", NAN), ("max_elongation_rad", "0.1")]
    for k, v in bad:
        classify(m, f"design_actuator({k}={_bad_label(v)})", da, **{k: v}, names=("weight",) if k == "weights" else k,
                 check=REFUSE)
    # hour_winding_temperature_c: a bad argument is refused, never answered with a sentinel (inf or NaN)
    act50 = actsel.candidate_actuator(m30, 50.0, coulomb_friction_nm=0.02)
    hour = actsel.hour_winding_temperature_c
    for k, vals in [("rms_current_a", [-1.0, NAN, INF, -INF, "1", None, True, [1.0]]),
                    ("duration_s", [0.0, -5.0, NAN, INF, "10", None, True]),
                    ("ambient_temperature_c", [NAN, -300.0, -273.15, INF, 1e6, "25", None, True])]:
        for v in vals:
            kw = {"rms_current_a": 0.5, k: v}
            classify(m, f"hour_winding_temperature_c({k}={_bad_label(v)})", hour, m30, act50, **kw, names=k,
                     check=REFUSE)
    for args, nm in [((None, act50, 0.5), "m must"), (("maxon_ec45flat_30w_36v", act50, 0.5), "m must"),
                     ((m30, None, 0.5), "act must"), ((m30, "table_i", 0.5), "act must"),
                     ((m30, act50.to_dict(), 0.5), "act must")]:
        classify(m, f"hour_winding_temperature_c{tuple(_bad_label(a)[:20] for a in args)}", hour, *args, names=nm,
                 check=REFUSE)
    # candidate_actuator
    for k, v in [("gear_ratio", NAN), ("gear_ratio", -1.0), ("gear_ratio", 0.0), ("gear_ratio", "50"),
                 ("gear_ratio", True), ("gear_ratio", None), ("gear_ratio", [50.0]), ("coulomb_friction_nm", -1.0),
                 ("coulomb_friction_nm", NAN), ("coulomb_friction_nm", "0.1"), ("coulomb_friction_nm", None),
                 ("gear_efficiency", 0.0), ("gear_efficiency", 1.2), ("gear_efficiency", NAN),
                 ("gear_efficiency", "0.9"), ("gear_efficiency", True), ("gear_efficiency", None),
                 ("direction_dependent", "yes"), ("direction_dependent", None),
                 ("transmission_inertia_kg_m2", -1.0), ("transmission_inertia_kg_m2", NAN)]:
        kw = {"gear_ratio": 50.0, "coulomb_friction_nm": 0.02, k: v}
        classify(m, f"candidate_actuator({k}={_bad_label(v)})", actsel.candidate_actuator, m30, **kw, names=k,
                 check=REFUSE)
    # mix_rms_current_a
    tk = [design.Task(SIN1)]
    classify(m, "mix_rms_current_a(act=None)", actsel.mix_rms_current_a, tk, None, 0.008, names="act", check=REFUSE)
    for t_bad in (None, [], [None], [SIN1, "x"]):  # (round 3: these raised "not iterable" or returned 0.0)
        classify(m, f"mix_rms_current_a(tasks={_bad_label(t_bad)})", actsel.mix_rms_current_a, t_bad, ACT, 0.008,
                 names="tasks", check=REFUSE)
    classify(m, "candidate_actuator(m=None)", actsel.candidate_actuator, None, 50.0, coulomb_friction_nm=0.02,
             names="m", check=REFUSE)
    for s in [NAN, -0.01, INF, "0.01", None]:
        classify(m, f"mix_rms_current_a(spring={_bad_label(s)})", actsel.mix_rms_current_a, tk, ACT, s,
                 names=("spring", "compliance"), check=REFUSE)

    # (b) valid inputs against answers computed here
    # candidate_actuator: the record's values as documented, the efficiency as with_gear_efficiency documents it
    for name in ACT_MOTORS:
        mo = cat[name]
        for r, eta, dd, j_t in [(30.0, 1.0, False, 0.0), (80.0, 0.85, False, 2e-6), (50.0, 0.7, True, 0.0)]:
            want = _ref_candidate(mo, r, 0.03)
            want["inertia_kg_m2"] += j_t

            def chk(a, want=want, eta=eta, dd=dd):
                for f, v in want.items():
                    _assert(close(getattr(a, f), v, 1e-12, 0.0), f"{f}: {getattr(a, f)!r} != record {v!r}")
                eff = (1 / (0.5 * (eta + 1 / eta)), 0.5 * (1 / eta - eta)) if dd else (eta, 0.0)
                _assert(close(a.gear_efficiency, eff[0], 1e-12) and close(a.gear_load_coulomb_fraction, eff[1], 1e-12,
                                                                          1e-15), a)

            classify(m, f"candidate_actuator({name}, r={r}, eta={eta}, dd={dd}, J_t={j_t})", actsel.candidate_actuator,
                     mo, r, coulomb_friction_nm=0.03, gear_efficiency=eta, direction_dependent=dd,
                     transmission_inertia_kg_m2=j_t, valid=True, check=chk)
    # mix_rms_current_a: eq. 1 with friction per sample (reference), each task by weight x period
    tr1, tr2 = _elastic_traj(1, scale=0.1), _elastic_traj(2, n=300, period=2.0, scale=0.1)
    a1 = ACT.replace(coulomb_nm=0.05).with_gear_efficiency(0.8)
    a2 = ACT.replace(gear_ratio=30.0)
    for w1, w2, own in [(1.0, 1.0, False), (0.7, 0.3, False), (1.0, 0.0, False), (0.2, 0.8, True)]:
        for c in (0.0, 0.004, 0.011):
            acts = (a1, a2 if own else a1)
            ms = [float(reference(t, a, np.array([c]))["max_rms_current_a"][0]) ** 2 for t, a in zip((tr1, tr2), acts)]
            want = math.sqrt((w1 * 1.0 * ms[0] + w2 * 2.0 * ms[1]) / (w1 * 1.0 + w2 * 2.0))
            tks = [design.Task(tr1, weight=w1), design.Task(tr2, weight=w2, actuator=a2 if own else None)]
            classify(m, f"mix_rms_current_a(w=({w1}, {w2}), own actuator={own}, c={c})", actsel.mix_rms_current_a,
                     tks, a1, c, valid=True,
                     check=lambda x, want=want: _assert(close(x, want, 1e-9, 1e-12), f"{x!r} != {want!r}"))
    # hour_winding_temperature_c: eq. 6 by the matrix exponential, its steady closed form, and the two sentinels
    for name in ACT_MOTORS:
        mo = cat[name]
        a = actsel.candidate_actuator(mo, 50.0, coulomb_friction_nm=0.02)
        r0, th = _ref_resistance(mo), _ref_motor_thermal(mo)
        i_run = 1.0 / math.sqrt(COPPER_ALPHA * r0 * (th.r_wh_k_per_w + th.r_ha_k_per_w))  # denominator of eq. 6 = 0
        for frac, dur, amb in [(0.0, 3600.0, 25.0), (0.3, 3600.0, 25.0), (0.6, 600.0, 40.0), (0.6, 3600.0, -20.0),
                               (0.8, 60.0, 25.0)]:
            # the package's eq. 6 is exact at its samples (documented), the reference by expm: round-off apart
            want = _ref_hour_c(mo, r0, frac * i_run, dur, amb)
            classify(m, f"hour_winding_temperature_c({name}, {frac} I_runaway, {dur} s, {amb} °C)", hour, mo, a,
                     frac * i_run, duration_s=dur, ambient_temperature_c=amb, valid=True,
                     check=lambda x, want=want: _assert(close(x, want, 1e-9, 1e-9), f"{x!r} != eq. 6 {want!r}"))
        for frac in (0.3, 0.6):
            want = _ref_steady_c(frac * i_run, r0, _ref_motor_thermal(mo, 25.0))
            classify(m, f"hour_winding_temperature_c({name}, {frac} I_runaway, 1e7 s) = steady", hour, mo, a,
                     frac * i_run, duration_s=1e7, valid=True,
                     check=lambda x, want=want: _assert(close(x, want, 1e-9, 1e-9), f"{x!r} != closed form {want!r}"))
        above = _ref_hour_c(mo, r0, 1.5 * i_run, 3600.0, 25.0)
        assert above > thermal.MODEL_CEILING_C  # the hour above runaway leaves the model: its "runaway" is right
        classify(m, f"hour_winding_temperature_c({name}, 1.5 I_runaway) = inf (runaway)", hour, mo, a, 1.5 * i_run,
                 valid=True, raw=True, check=lambda x: _assert(x == math.inf, x))
    no_th = cat["maxon_ec45flat_50w_36v"]
    assert no_th.thermal_resistance_housing_ambient_k_per_w is None or no_th.thermal_time_constant_motor_s is None \
        or no_th.thermal_resistance_winding_housing_k_per_w is None or no_th.thermal_time_constant_winding_s is None
    classify(m, "hour_winding_temperature_c(no thermal data) = NaN", hour, no_th,
             actsel.candidate_actuator(no_th, 50.0, coulomb_friction_nm=0.02), 0.5, valid=True, raw=True,
             check=lambda x: _assert(math.isnan(x), x))
    # design_actuator: every candidate, the ranking, the hour-long winding and the front recomputed
    tr = _elastic_traj(3, scale=0.1)
    ratios = [10.0, 20.0, 40.0, 80.0]
    for lim in (actsel.LIMITS, ("velocity", "rms_current")):
        classify(m, f"design_actuator(1 task, 3 motors x {ratios}, limits={lim})", actsel.design_actuator, [tr],
                 list(ACT_MOTORS), ratios, coulomb_friction_nm=0.02, gear_efficiency=0.85, limits=lim, progress=False,
                 valid=True, raw=True, check=lambda s, lim=lim: _check_selection(s, [tr], [1.0], ACT_MOTORS, ratios,
                                                                                 0.02, 0.85, lim))
    tb = _elastic_traj(5, n=300, period=2.0, scale=0.1)
    # two activities of different periods (1 s, 2 s): energies the weighted mean per cycle, the RMS current by time
    classify(m, "design_actuator(2 tasks, weights 0.75/0.25, 3 motors)", actsel.design_actuator, [tr, tb],
             list(ACT_MOTORS), [20.0, 40.0, 80.0], weights=[0.75, 0.25], coulomb_friction_nm=0.02, progress=False,
             valid=True, raw=True,
             check=lambda s: _check_selection(s, [tr, tb], [0.75, 0.25], ACT_MOTORS, [20.0, 40.0, 80.0], 0.02, 1.0))


def test_drive_limits_table():
    m = "drive limits"
    ds, cv = design_spring, constraint_values
    # (a) malformed limits: refused whether or not the limit they modify is set, by design_spring and constraint_values
    for k, vals in [("max_current_a", [NAN, -1.0, 0.0, INF, -INF, "5", True, [1.0], 1 + 1j, np.array([1.0, 2.0])]),
                    ("max_rms_current_a", [NAN, -1.0, 0.0, INF, "5", "True", [1.0], np.array([1.0, 2.0]), 1 + 1j]),
                    ("winding_inductance_h", [NAN, -1.0, INF, "1e-3", True, [1e-3], 1 + 1j])]:
        for v in vals:
            for extra in ({}, {"max_voltage_v": True}) if k == "winding_inductance_h" else ({},):
                lab = f"{k}={_bad_label(v)}" + (", max_voltage_v=True" if extra else "")
                classify(m, f"design_spring(sin2, {lab})", ds, SIN2, ACT, **{k: v}, **extra, names=k, check=REFUSE)
                classify(m, f"constraint_values(0.008, sin2, {lab})", cv, 0.008, SIN2, ACT, **{k: v}, **extra,
                         names=k, check=REFUSE)
    for v in [NAN, INF, -INF, "100", True, [100.0], 20.0, 25.0, -300.0]:  # not a number, or not above ambient
        for fn, args in [(ds, (SIN2, ACT)), (cv, (0.008, SIN2, ACT))]:
            classify(m, f"{fn.__name__}(max_winding_temperature_c={_bad_label(v)}, thermal=table_i)", fn, *args,
                     max_winding_temperature_c=v, thermal=THERM, names="max_winding_temperature_c", check=REFUSE)
    for th in ["table_i", 3, THERM.to_dict(), ACT]:
        classify(m, f"design_spring(thermal={_bad_label(th)})", ds, SIN2, ACT, thermal=th, names="thermal",
                 check=REFUSE)
        classify(m, f"design_spring(max_winding_temperature_c=100, thermal={_bad_label(th)})", ds, SIN2, ACT,
                 max_winding_temperature_c=100.0, thermal=th, names="thermal", check=REFUSE)
    classify(m, "design_spring(max_winding_temperature_c=100) without thermal", ds, SIN2, ACT,
             max_winding_temperature_c=100.0, names="thermal", check=REFUSE)
    for k, v in [("max_rms_current_a", NAN), ("max_current_a", -1.0), ("winding_inductance_h", "1e-3"),
                 ("max_winding_temperature_c", 20.0)]:
        kw = {k: v, **({"thermal": THERM} if k == "max_winding_temperature_c" else {})}
        classify(m, f"design_spring(sin2, model='true', {k}={v!r})", ds, SIN2, ACT, model="true", **kw, names=k,
                 check=REFUSE)
    wtl = drive_limits.winding_temperature_limit
    for args, nm in [((NAN, ACT, THERM), "temperature_c"), (("100", ACT, THERM), "temperature_c"),
                     ((True, ACT, THERM), "temperature_c"), ((20.0, ACT, THERM), "temperature_c"),
                     ((100.0, ACT, None), "thermal"), ((100.0, ACT, "table_i"), "thermal"),
                     ((100.0, None, THERM), "actuator")]:
        classify(m, f"winding_temperature_limit{tuple(_bad_label(a)[:20] for a in args)}", wtl, *args, names=nm,
                 check=REFUSE)
    x8 = np.sin(2 * np.pi * np.arange(8) / 8)
    for args, nm in [((x8, NAN), "dt_s"), ((x8, -0.1), "dt_s"), ((x8, 0.0), "dt_s"), ((x8, "0.1"), "dt_s"),
                     (([], 0.1), "x"), (([1.0, NAN, 2.0], 0.1), "x"), (([1.0, INF, 2.0], 0.1), "x"),
                     ((x8, 0.1, -1), "max_harmonic"), ((x8, 0.1, 2.5), "max_harmonic"), ((None, 0.1), "x"),
                     (("abc", 0.1), "x"), (([[1.0, 2.0], [3.0]], 0.1), "x"), ((np.array([True, False, True]), 0.1), "x")]:
        classify(m, f"spectral_derivative({_bad_label(args[0])}, {args[1:]!r})", drive_limits.spectral_derivative,
                 *args, names=nm, check=REFUSE)

    for v in (None, "walk", np.zeros(8)):  # (round 3: AttributeError before)
        classify(m, f"bandwidth_harmonic({_bad_label(v)})", drive_limits.bandwidth_harmonic, v, names="traj",
                 check=REFUSE)

    # (b) valid limits against eq. 1/5/6/9 written out and a compliance grid
    tr, act = _elastic_traj(7, scale=0.3), ACT
    grid = np.linspace(0.0, 0.1, 8001)
    e9 = _ref_eq9(tr, act, grid)
    j_free = int(np.argmin(e9))
    assert 0 < j_free < grid.size - 1, j_free  # the unconstrained optimum inside the grid
    cur = _ref_free_current(tr, act, grid)[0]
    rms_g, pk_g = np.sqrt(np.mean(cur**2, axis=0)), np.max(np.abs(cur), axis=0)
    r0 = act.resistance_ohm
    temp_g = np.array([_ref_steady_c(i, r0, THERM) for i in rms_g])
    i_free = cur[:, j_free]
    di_free = _ref_ddt(i_free[:, None], tr.dt_s)[:, 0]
    v_plain_free = float(np.max(np.abs(_ref_free_voltage(tr, act, grid[j_free]))))
    ind = 0.4 * v_plain_free / float(np.max(np.abs(di_free)))  # L di/dt of 40 % of the voltage's peak
    v_ind_g = np.max(np.abs(_ref_free_voltage(tr, act, grid, ind)), axis=0)
    v_plain_g = np.max(np.abs(_ref_free_voltage(tr, act, grid)), axis=0)
    b_rms = 0.5 * (rms_g.min() + rms_g[j_free])
    b_pk = 0.5 * (pk_g.min() + pk_g[j_free])
    t_max = _ref_steady_c(b_rms, r0, THERM)
    v_max = 0.95 * v_ind_g[j_free]

    def rms_of(c):
        return float(np.sqrt(np.mean(_ref_free_current(tr, act, c)[0] ** 2)))

    cases = [
        ("max_rms_current_a (binding)", dict(max_rms_current_a=b_rms), rms_g <= b_rms, rms_of, b_rms, True),
        ("max_rms_current_a=True (tau_cont/k_t)", dict(max_rms_current_a=True),
         rms_g <= act.continuous_torque_nm / act.torque_constant_nm_per_a, rms_of,
         act.continuous_torque_nm / act.torque_constant_nm_per_a, False),
        ("max_current_a (binding)", dict(max_current_a=b_pk), pk_g <= b_pk,
         lambda c: float(np.max(np.abs(_ref_free_current(tr, act, c)[0]))), b_pk, True),
        ("max_winding_temperature_c (binding)", dict(max_winding_temperature_c=t_max, thermal=THERM),
         temp_g <= t_max, lambda c: _ref_steady_c(rms_of(c), r0, THERM), t_max, True),
        ("max_voltage_v with winding_inductance_h (binding)", dict(max_voltage_v=v_max, winding_inductance_h=ind),
         v_ind_g <= v_max, lambda c: float(np.max(np.abs(_ref_free_voltage(tr, act, c, ind)))), v_max, True),
        ("max_voltage_v with winding_inductance_h=0", dict(max_voltage_v=v_max, winding_inductance_h=0.0),
         v_plain_g <= v_max, lambda c: float(np.max(np.abs(_ref_free_voltage(tr, act, c)))), v_max, False),
    ]
    # the inductance changes which springs are allowed (else the inductive case would test the plain bound)
    assert np.sum((v_ind_g <= v_max) != (v_plain_g <= v_max)) > 0.01 * grid.size
    for label, kw, ok, value_of, bound, binds in cases:
        assert ok.any() and (ok[j_free] != binds), label  # feasible; a binding limit refuses the free optimum
        e_best = float(e9[ok].min())

        def chk(d, label=label, value_of=value_of, bound=bound, binds=binds, e_best=e_best):
            c = d.spring.compliance_rad_per_nm
            v = value_of(c)
            _assert(v <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, f"{label}: {v!r} > bound {bound!r} (eq. 1/5/6)")
            e = float(_ref_eq9(tr, act, c)[0])
            _assert(close(d.energy_convex_j, e, 1e-9, 1e-12), f"energy_convex_j {d.energy_convex_j!r} != eq. 9 {e!r}")
            _assert(e <= e_best + 1e-9 * abs(e_best) + 1e-12, f"{label}: eq. 9 {e!r} above the grid's {e_best!r}")
            if binds:
                _assert(close(v, bound, 1e-6), f"{label}: {v!r} does not reach the bound {bound!r}")

        classify(m, f"design_spring(elastic, {label})", ds, tr, act, **kw, valid=True, check=chk)
    # the constraint table reports the temperature of eq. 6 at the RMS current, and the voltage with L di/dt
    for c in (0.0, 0.004, 0.012):
        want = {"max_current_a": (float(np.max(np.abs(_ref_free_current(tr, act, c)[0]))), 1.0),
                "max_rms_current_a": (rms_of(c), 1.0),
                "max_winding_temperature_c": (_ref_steady_c(rms_of(c), r0, THERM), 100.0),
                "max_voltage_v (with L di/dt)": (float(np.max(np.abs(_ref_free_voltage(tr, act, c, ind)))), 10.0)}

        def chk_cv(res, want=want):
            _assert(set(res) == set(want), f"keys {sorted(res)}")
            for k, (v, b) in want.items():
                _assert(close(res[k][0], v, 1e-9, 1e-12) and res[k][1] == b and res[k][2] == (v <= b),
                        f"{k}: {res[k]!r} != ({v!r}, {b!r})")

        classify(m, f"constraint_values({c}, every drive limit)", cv, c, tr, act, max_current_a=1.0,
                 max_rms_current_a=1.0, max_winding_temperature_c=100.0, thermal=THERM, max_voltage_v=10.0,
                 winding_inductance_h=ind, valid=True, check=chk_cv)
    # below the least RMS current any compliance reaches (the quadratic's minimum over c >= 0): named infeasible
    i0 = _ref_free_current(tr, act, 0.0)[0][:, 0]
    i1 = _ref_free_current(tr, act, 1.0)[0][:, 0] - i0  # i_m is affine in the compliance
    c_min = max(0.0, -float(np.mean(i0 * i1)) / float(np.mean(i1 * i1)))
    rms_min = float(np.sqrt(np.mean((i0 + c_min * i1) ** 2)))
    assert rms_min <= rms_g.min() * (1 + 1e-12)
    classify(m, "design_spring(max_rms_current_a below its minimum)", ds, tr, act, max_rms_current_a=0.9 * rms_min,
             names="max_rms_current_a", check=REFUSE)
    classify(m, "design_spring(max_winding_temperature_c below the coolest spring's)", ds, tr, act,
             max_winding_temperature_c=_ref_steady_c(0.9 * rms_min, r0, THERM), thermal=THERM,
             names="max_winding_temperature_c", check=REFUSE)
    # the true model: the same limits with Coulomb friction kept, against brute_force (eq. 1/8 written out, a grid)
    act_t = ACT.replace(coulomb_nm=0.1)
    ref_g = reference(tr, act_t, grid)
    j_t = int(np.argmin(ref_g["energy"]))
    assert 0 < j_t < grid.size - 1
    bt_rms = 0.5 * (float(ref_g["max_rms_current_a"].min()) + float(ref_g["max_rms_current_a"][j_t]))
    bt_pk = 0.5 * (float(ref_g["max_current_a"].min()) + float(ref_g["max_current_a"][j_t]))
    tt_max = _ref_steady_c(bt_rms, act_t.resistance_ohm, THERM)
    for label, kw, lim in [("max_rms_current_a", dict(max_rms_current_a=bt_rms), {"max_rms_current_a": bt_rms}),
                           ("max_current_a", dict(max_current_a=bt_pk), {"max_current_a": bt_pk}),
                           # T_w rises with the RMS current (closed form): T_w <= T_max iff i_rms <= its inverse
                           ("max_winding_temperature_c", dict(max_winding_temperature_c=tt_max, thermal=THERM),
                            {"max_rms_current_a": _ref_rms_for(tt_max, act_t.resistance_ohm, THERM)})]:
        bf = brute_force(tr, act_t, lim, 0.1)
        assert bf is not None
        key, bound = next(iter(lim.items()))
        assert ref_g[key][j_t] > bound  # the limit binds

        def chk_t(d, key=key, bound=bound, bf=bf, label=label):
            c = d.spring.compliance_rad_per_nm
            ref = reference(tr, act_t, np.array([c]))
            _assert(float(ref[key][0]) <= bound * (1 + FEASIBILITY_RTOL) + 1e-12,
                    f"{label}: {key} {float(ref[key][0])!r} > {bound!r} with friction kept")
            e = float(ref["energy"][0])
            _assert(close(d.energy_exact_j, e, 1e-9, 1e-12), f"energy_exact_j {d.energy_exact_j!r} != eq. 8 {e!r}")
            _assert(e <= bf[1] + 1e-9 * abs(bf[1]) + 1e-12, f"{label}: eq. 8 {e!r} above the grid's {bf!r}")

        classify(m, f"design_spring(elastic, model='true', {label} binding)", ds, tr, act_t, model="true", **kw,
                 valid=True, check=chk_t)
    # winding_temperature_limit: the closed form solved for the current, and the temperature back
    for t in (30.0, 100.0, 155.0, 600.0):
        want = _ref_rms_for(t, ACT.resistance_ohm, THERM)
        classify(m, f"winding_temperature_limit({t})", wtl, t, ACT, THERM, valid=True,
                 check=lambda lim, want=want, t=t: _assert(close(lim.bound, want, 1e-12) and lim.reported_bound == t,
                                                           (lim.bound, want)))
    lim100 = wtl(100.0, ACT, THERM)
    i_run = 1.0 / math.sqrt(THERM.copper_coefficient_per_k * ACT.resistance_ohm * (THERM.r_wh_k_per_w
                                                                                    + THERM.r_ha_k_per_w))
    for i in (0.0, 1.0, 5.0, 0.5 * i_run, 1.2 * i_run):
        want = _ref_steady_c(i, ACT.resistance_ohm, THERM)
        assert want == math.inf or want < 900.0  # below the model's ceiling, or runaway
        classify(m, f"WindingTemperatureLimit.temperature({i:.4g} A)", lim100.temperature, i, valid=True, raw=True,
                 check=lambda x, want=want: _assert(x == want == math.inf or close(x, want, 1e-12), (x, want)))
    # the spectral derivative on band-limited signals, and the bandwidth of a 3-harmonic load
    n = 64
    tt = np.arange(n) / n
    x = np.sin(2 * np.pi * tt) + 0.5 * np.cos(2 * np.pi * 3 * tt) + 0.2 * np.sin(2 * np.pi * 5 * tt)
    dx_all = 2 * np.pi * (np.cos(2 * np.pi * tt) - 1.5 * np.sin(2 * np.pi * 3 * tt) + np.cos(2 * np.pi * 5 * tt))
    dx_3 = 2 * np.pi * (np.cos(2 * np.pi * tt) - 1.5 * np.sin(2 * np.pi * 3 * tt))
    for args, want in [((x, 1 / n), dx_all), ((x, 1 / n, 3), dx_3), ((x, 1 / n, 0), np.zeros(n)),
                       ((np.stack([x, 2 * x], axis=1), 1 / n), np.stack([dx_all, 2 * dx_all], axis=1))]:
        classify(m, f"spectral_derivative(harmonics 1, 3, 5, {args[1:]!r}, shape {np.shape(args[0])})",
                 drive_limits.spectral_derivative, *args, valid=True,
                 check=lambda d, want=want: np.testing.assert_allclose(d, want, rtol=0, atol=1e-9))
    for t_, want in [(tr, 3), (SIN2, 1)]:
        classify(m, f"bandwidth_harmonic({t_.label})", drive_limits.bandwidth_harmonic, t_, valid=True,
                 check=lambda k, want=want: _assert(k == want, k))


# ----------------------------------------------------------------------------------------------- summary
@pytest.fixture(scope="module", autouse=True)
def _no_side_effects():
    """After the module: data/ and notebooks/ unchanged, no new top-level entry (any order, any subset)."""
    yield
    assert _tree_hash(ROOT / "data", ROOT / "notebooks") == HASH_BEFORE, "data/ or notebooks/ changed"
    assert _top_level() == TOP_BEFORE, f"new top-level entries {_top_level() ^ TOP_BEFORE}"


def summary_table(results) -> str:
    """The module x outcome table of ``results`` (the calls recorded by :func:`classify`)."""
    table = collections.defaultdict(collections.Counter)
    for r in results:
        table[r["module"]][r["outcome"]] += 1
    width = max([len(k) for k in table] + [8])
    lines = [f"{'module':<{width}} " + " ".join(f"{o:>13}" for o in OUTCOMES) + f" {'total':>6}"]
    for mod in sorted(table):
        c = table[mod]
        lines.append(f"{mod:<{width}} " + " ".join(f"{c[o]:>13}" for o in OUTCOMES) + f" {sum(c.values()):>6}")
    tot = collections.Counter(r["outcome"] for r in results)
    lines.append(f"{'TOTAL':<{width}} " + " ".join(f"{tot[o]:>13}" for o in OUTCOMES) + f" {len(results):>6}")
    failing = [r for r in results if r["outcome"] in FAILING_OUTCOMES]
    return "\n".join(lines) + "\n\nFAILING CASES (each also failed its own test)\n" + "\n".join(
        f"[{r['outcome']}] {r['module']}: {r['label']} -> {r['detail']}" for r in failing)


def test_zz_summary():
    """Print the table of this session's calls (informational: each case asserted where it ran)."""
    report = summary_table(RESULTS)
    print(report)
    out = os.environ.get("SEADESIGN_FUZZ_REPORT")
    if out:
        Path(out).write_text(report + "\n")
