"""Benchmark of the catalogue co-selection: every maxon and Faulhaber motor x gearbox pair with its spring, timed,
and a random 200-pair subset solved with one CVXPY program per pair (the brute-force approach) in the same run.

    python benchmarks/bench_catalogue.py [--pairs 200] [--reps 3] [--seed 0] [--out benchmarks/results/bench_catalogue.csv]

Workload: the ankle of a 70 kg user, 70 % level walking and 30 % stair ascent (Winter; Riener), a 5.44:1 belt
(η = 0.95) between gearbox and joint, every limit (speed, voltage, RMS current, gearbox ratings, 0.3 rad
elongation). Scenario "peak limits only" drops the RMS current and gearbox ratings so that every pair reaches
the O(n) per-sample stage (the worst case of the batch path). The CVXPY check takes 200 random pairs of
that scenario (100 the batch path finds feasible, 100 of the others) and solves eq. 9 for each with ``design_spring(...,
method="cvxpy")`` (Clarabel through CVXPY) under the same limits; it reports whether both agree on
feasibility and the relative difference of the optima. Medians of repeated runs; the machine is shared, so
the ratios measured in one run are what to compare.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from seadesign.catalogue import load_catalogue  # noqa: E402
from seadesign.data import gait  # noqa: E402
from seadesign.design import InfeasibleDesignError, design_spring  # noqa: E402
from seadesign.design.problem import Task  # noqa: E402
from seadesign.pairs import pair_arrays, solve_pairs  # noqa: E402
from seadesign.selection import drive_actuator, drive_limits, select_drives  # noqa: E402

STAGE = dict(output_ratio=5.44, output_efficiency=0.95)
ELONG = 0.3
PEAK_ONLY = ("velocity", "voltage", "torque", "elongation")


def tasks(joint="ankle", body_kg=70.0):
    return [Task(gait("walk_Winter", joint, body_kg), 0.7, name="walk"),
            Task(gait("stairAscent_Riener", joint, body_kg), 0.3, name="stairs")]


def timed(fn, reps, cpu=False):
    """Median and minimum wall time of ``reps`` runs [s], the last result, and (``cpu``) the median CPU time of
    this process over the runs (both threads) [s]."""
    times, cpus, out = [], [], None
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        times.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return (statistics.median(times), min(times), out) + ((statistics.median(cpus),) if cpu else ())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=200, help="pairs solved one CVXPY program each")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=None, help="CSV of the timings")
    a = ap.parse_args(argv)
    if a.pairs < 1 or a.reps < 1:
        ap.error("--pairs and --reps must be at least 1")

    t_load, _, cat = timed(lambda: load_catalogue(), 1)
    T = tasks()
    rows = []
    for label, lim in (("every limit", None), ("peak limits only", PEAK_ONLY)):
        kw = {} if lim is None else {"limits": lim}
        load = os.getloadavg()[0]
        med, best, sel, cpu = timed(lambda: select_drives(T, cat, max_elongation_rad=ELONG, top=10, progress=False,
                                                          **STAGE, **kw), a.reps, cpu=True)
        c = sel.counts
        rows.append({"scenario": label, "pairs": c["pairs_searched"], "feasible": c["feasible"],
                     "pruned_filters": c["no_efficiency"] + c.get("gearbox continuous torque < RMS load torque", 0)
                     + c.get("gearbox intermittent torque < peak load torque", 0),
                     "pruned_bounds": c["pruned_by_bounds"], "infeasible_peaks": c["infeasible_peak_limits"],
                     "every_sample": c["solved_on_every_sample"],
                     "median_s": med, "min_s": best, "cpu_s": cpu, "batch_s": sel.elapsed_s["batch_search"],
                     "verify_s": sel.elapsed_s["verification"], "verified": len(sel.ranking),
                     "target_met": med <= 3.0, "load_avg": load})
    timing = pd.DataFrame(rows)
    print(f"catalogue load (checks and checksums): {t_load:.2f} s; {len(cat.pairs)} pairs of "
          f"{sum(cat.pairs_listed.values())} listed (the others involve a record set aside)")
    print(f"select_drives on all pairs x {len(T)} activities (median of {a.reps}; cpu_s: CPU time of this process, "
          f"both threads; load_avg: the machine's 1-min load average before the runs, {os.cpu_count()} CPUs):")
    print(timing.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print("every_sample: pairs whose optimum on the pilot's samples broke a limit elsewhere, solved again on every "
          "sample; verified: rows of the ranking re-designed with design_spring (the top 10 also with the true model)")

    # the brute-force check: one CVXPY program per pair, on the scenario where every pair reaches the peak stage
    # a random subset, half drawn from the pairs the batch path finds feasible and half from the others with a
    # published efficiency (so that both the optima and the refusals are held to CVXPY)
    rng = np.random.default_rng(a.seed)
    p_full = pair_arrays(cat, **STAGE)
    full = solve_pairs(p_full, T, limits=PEAK_ONLY, max_elongation_rad=ELONG, progress=False)
    feas = np.flatnonzero(full["feasible"])
    other = np.flatnonzero(~full["feasible"] & np.isfinite(p_full["efficiency"]))
    half = min(a.pairs // 2, feas.size)
    pick = np.concatenate((rng.choice(feas, half, replace=False),
                           rng.choice(other, min(a.pairs - half, other.size), replace=False)))
    sub_pairs = [cat.pairs[k] for k in rng.permutation(pick)]
    sub = pair_arrays(cat, sub_pairs, **STAGE)
    t_sub, _, res = timed(lambda: solve_pairs(sub, T, limits=PEAK_ONLY, max_elongation_rad=ELONG, progress=False),
                          a.reps)
    t_full, _, _ = timed(lambda: solve_pairs(p_full, T, limits=PEAK_ONLY, max_elongation_rad=ELONG, progress=False),
                         a.reps)
    agree_feas, rel, t_cvx = 0, [], 0.0
    for k, (m, g) in enumerate(sub_pairs):
        act = drive_actuator(cat, m, g, **STAGE)
        kw = drive_limits(cat, m, g, limits=PEAK_ONLY, max_elongation_rad=ELONG)
        t0 = time.perf_counter()
        try:
            d = design_spring(T, act, method="cvxpy", **kw)
            feas, e = True, d.energy_convex_j / sum(t.weight for t in T)
        except InfeasibleDesignError:
            feas, e = False, np.nan
        t_cvx += time.perf_counter() - t0
        agree_feas += feas == bool(res["feasible"][k])
        if feas and res["feasible"][k]:
            rel.append(abs(e - res["energy_j"][k]) / abs(res["energy_j"][k]))
    n = len(sub_pairs)
    rel = np.array(rel)
    print(f"\nCVXPY check on {n} random pairs (peak limits only): feasibility agrees on {agree_feas}/{n}; "
          f"{rel.size} feasible in both, relative difference of eq. 9 at the optima: max {rel.max():.2e}, "
          f"median {np.median(rel):.2e}" if rel.size else "no pair feasible in both")
    per_cvx, per_batch = t_cvx / n, t_full / p_full["gear_ratio"].size
    print(f"CVXPY: {t_cvx:.2f} s for {n} pairs ({1e3 * per_cvx:.1f} ms per pair); batch on the same {n} pairs: "
          f"{1e3 * t_sub:.1f} ms; batch on all {p_full['gear_ratio'].size} pairs: {t_full:.2f} s "
          f"({1e6 * per_batch:.1f} µs per pair)")
    print(f"speed ratio per pair, measured in this run: {per_cvx / per_batch:,.0f}x (CVXPY over the batch path); "
          f"all pairs by CVXPY would take about {per_cvx * p_full['gear_ratio'].size / 60:.0f} min")
    if a.out is not None:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        timing.assign(cvxpy_pairs=n, cvxpy_s=t_cvx, feasibility_agree=agree_feas,
                      max_rel_diff=rel.max() if rel.size else np.nan, speed_ratio=per_cvx / per_batch).to_csv(a.out,
                                                                                                            index=False)
    return 0 if agree_feas == n and (rel.size == 0 or rel.max() < 1e-6) else 1


if __name__ == "__main__":
    sys.exit(main())
