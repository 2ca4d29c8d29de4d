"""Timings of the design core, for the book's performance page and ``benchmarks/bench_core.py``.

Every function returns times measured in the same run (medians of repeats), so
that their *ratios* mean something on a shared machine; none of them asserts a
time. The workloads are the design core's goals: a linear spring
end to end (``design_spring`` plus reading its report), a 2 000-ratio gear sweep
of a 300-sample gait cycle with velocity, voltage and elongation limits, a
nonlinear spring of 50 segments at n = 3 000, batch throughput, and the peak
memory of a design at n = 10⁶.
"""

from __future__ import annotations

import math
import statistics
import time
import tracemalloc

import numpy as np
import pandas as pd

from .. import data as _data
from ..design import design_spring
from ..design.batch import design_gear_ratios
from ..parameters import ActuatorParams
from ..trajectories import LoadTrajectory

__all__ = ["median_time", "periodic_task", "limits", "run"]


def median_time(fn, reps: int) -> float:
    """Median wall time of ``reps`` calls of ``fn`` [s].

    Parameters
    ----------
    fn : callable
        Called without arguments.
    reps : int
        Number of timed calls (after one untimed warm-up call).
    """
    fn()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _once(fn) -> float:
    """Wall time of one call of ``fn`` [s]."""
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def periodic_task(n: int, seed: int = 0, harmonics: int = 6, position_amplitude_rad: float = 0.03,
                  torque_amplitude_nm: float = 5.0, spring_like_nm_per_rad: float = 100.0) -> LoadTrajectory:
    """A band-limited periodic knee-like task, ``n`` samples over 1 s (the benchmarks' workload).

    Harmonic ``k`` has random amplitude ``A/k`` and phase in position and torque;
    ``spring_like_nm_per_rad`` times the position is added to the torque.

    Parameters
    ----------
    n : int
        Samples.
    seed : int, default 0
        Seed of the random Fourier coefficients.
    harmonics : int, default 6
        Harmonics of the position and torque.
    position_amplitude_rad : float, default 0.03
        Scale ``A`` of the position harmonics [rad].
    torque_amplitude_nm : float, default 5
        Scale ``A`` of the torque harmonics [N·m].
    spring_like_nm_per_rad : float, default 100
        Stiffness of the spring-like part of the torque [N·m/rad].
    """
    rng = np.random.default_rng(seed)
    t = np.arange(n) / n
    q = np.zeros(n)
    tau = np.zeros(n)
    for k in range(1, harmonics + 1):
        w = 2 * np.pi * k
        q += position_amplitude_rad / k * rng.normal() * np.sin(w * t + rng.uniform(0, 6.3))
        tau += torque_amplitude_nm / k * rng.normal() * np.sin(w * t + rng.uniform(0, 6.3))
    tau += spring_like_nm_per_rad * q
    return LoadTrajectory.from_samples(t, q, tau)


def limits(actuator: ActuatorParams) -> dict:
    """The paper's limits: 2455 rpm, the 36 V supply and 15° of elongation.

    Parameters
    ----------
    actuator : ActuatorParams
        Gives the ratings.
    """
    return dict(max_velocity_rad_per_s=actuator.max_velocity_rad_per_s, max_voltage_v=actuator.voltage_v,
                max_elongation_rad=math.radians(15))


def run(quick: bool = False) -> pd.DataFrame:
    """Time the workloads; one row per measurement with its time and the ratio to its target.

    Parameters
    ----------
    quick : bool, default False
        Fewer repeats and no n = 10⁶ memory run (for the book).

    Returns
    -------
    DataFrame
        ``workload``, ``time_ms`` (per design), ``target_ms`` and ``time / target``.
    """
    act = ActuatorParams.table_i()
    reps = 20 if quick else 200
    rows = []

    def add(name, seconds, target_s):  # target NaN: shown for scale, no goal
        rows.append({"workload": name, "time_ms": 1e3 * seconds, "target_ms": 1e3 * target_s,
                     "time / target": seconds / target_s})

    for n, target in ((300, 50e-6), (3000, 150e-6)):
        tr = periodic_task(n)
        lim = {k: v for k, v in limits(act).items() if k != "max_elongation_rad"}
        add(f"linear spring, n = {n}: design_spring", median_time(lambda: design_spring(tr, act, **lim), reps), target)
        add(f"linear spring, n = {n}: design_spring + full report",
            median_time(lambda: design_spring(tr, act, **lim).summary(), max(3, reps // 10)), target)
    gait = _data.gait("walk_Winter", joint="knee")
    ratios = np.linspace(5.0, 150.0, 2000)
    t_sweep = median_time(lambda: design_gear_ratios(gait, act, ratios, **limits(act)), 3 if quick else 7)
    add("gear sweep, 2 000 ratios, n = 300 gait cycle", t_sweep, 0.1)
    rows[-1]["designs per s"] = ratios.size / t_sweep
    tr = periodic_task(3000)
    nl = dict(segments=50, max_velocity_rad_per_s=act.max_velocity_rad_per_s, max_elongation_rad=math.radians(15))
    values = {}
    for label, kw, target in (("exact decomposition", dict(method="exact"), 1e-3),
                              ("CVXPY path (sparse QP, Clarabel)", dict(method="cvxpy"), 10e-3),
                              ("plain CVXPY program", dict(method="cvxpy", solver="CLARABEL"), math.nan)):
        values[label] = design_spring(tr, act, **kw, **nl).objective_value
        slow = "solver" in kw  # the plain CVXPY program: fewer repeats
        t = median_time(lambda: design_spring(tr, act, **kw, **nl), (2 if quick else 5) if slow else (10 if quick else 30))
        add(f"nonlinear spring, m = 50, n = 3 000: {label}", t, target)
    # the hardest case of the exact solver: both elongation sides binding, coupled through the segment that
    # straddles zero (the bound at 60 % of the smaller side of the unconstrained optimum's elongation)
    free = design_spring(tr, act, segments=50, max_velocity_rad_per_s=act.max_velocity_rad_per_s)
    ends = free.spring.elongation_rad(np.array([tr.torque_nm.min(), tr.torque_nm.max()]))
    both = dict(segments=50, max_velocity_rad_per_s=act.max_velocity_rad_per_s,
                max_elongation_rad=0.6 * float(np.min(np.abs(ends))))
    name = "nonlinear spring, m = 50, n = 3 000, both elongation sides binding: exact"
    add(name, median_time(lambda: design_spring(tr, act, **both), 10 if quick else 30), 1e-3)
    fresh = [periodic_task(3000) for _ in range(3 if quick else 9)]  # the same data, new trajectory objects
    add(f"{name}, first design on a new trajectory",
        statistics.median(_once(lambda f=f: design_spring(f, act, **both)) for f in fresh), math.nan)
    add(f"{name} + full report",
        median_time(lambda: design_spring(tr, act, **both).summary(), 5 if quick else 15), math.nan)
    out = pd.DataFrame(rows)
    ref = values["plain CVXPY program"]
    out.attrs["qp_vs_cvxpy_rel"] = abs(values["CVXPY path (sparse QP, Clarabel)"] - ref) / abs(ref)
    out.attrs["exact_vs_cvxpy_rel"] = abs(values["exact decomposition"] - ref) / abs(ref)
    if not quick:
        big = periodic_task(10**6, harmonics=3)
        tracemalloc.start()
        design_spring(big, act, **{k: v for k, v in limits(act).items() if k != "max_elongation_rad"})
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        out.attrs["peak_memory_mb_n1e6"] = peak / 1e6
        out.attrs["trajectory_mb_n1e6"] = 7 * 8 * 10**6 / 1e6
    return out
