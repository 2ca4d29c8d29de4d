"""The true-model design (eq. 8, limits with friction kept) against the paper's stand-in (eq. 9), in one run.

    python benchmarks/bench_true_model.py [--quick]

Both are timed on the same machine in the same run (the machine is shared: read the ratios,
not the milliseconds). Workloads: one linear design with the paper's limits at n = 300 and
3 000 samples (the eq. 9 design takes its one-pass path), a gear-ratio sweep, and eq. 10's nonlinear
spring on both models (reported, no goal). The goals
(from the design notes): a true-model linear design within 3x the eq. 9 one; a 2 000-ratio
true-model sweep in 0.2 s. The table says which are met.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import seadesign as sd  # noqa: E402
from seadesign.book.benchmark import limits, median_time, periodic_task  # noqa: E402
from seadesign.design import design_spring  # noqa: E402
from seadesign.design.batch import design_gear_ratios  # noqa: E402


def main(quick: bool = False) -> None:
    act = sd.ActuatorParams.table_i()
    reps = 5 if quick else 30
    rows = []
    for n in (300, 3000):
        traj = periodic_task(n)
        lim = limits(act)
        convex = median_time(lambda: design_spring(traj, act, **lim), reps)
        true = median_time(lambda: design_spring(traj, act, model="true", **lim), reps)
        d9, d8 = design_spring(traj, act, **lim), design_spring(traj, act, model="true", **lim)
        rows.append((f"linear design, n={n}", convex, true, 3.0, (d9.compliance_rad_per_nm, d8.compliance_rad_per_nm,
                                                                  d9.energy_exact_j, d8.energy_exact_j)))
    K = 200 if quick else 2000
    traj = periodic_task(300)
    ratios = np.linspace(5.0, 150.0, K)
    lim = dict(max_velocity_rad_per_s=act.max_velocity_rad_per_s, max_voltage_v=act.voltage_v)
    t0 = time.perf_counter()
    b9 = design_gear_ratios(traj, act, ratios, **lim)
    convex = time.perf_counter() - t0
    t0 = time.perf_counter()
    b8 = design_gear_ratios(traj, act, ratios, model="true", **lim)
    true = time.perf_counter() - t0
    rows.append((f"gear sweep, {K} ratios, n=300", convex, true, None, (np.nanmin(b9.energy_exact_j),
                                                                         np.nanmin(b8.energy_exact_j))))
    # every objective at batch speed: the frictionless objective's sweep against eq. 9's, same limits
    from seadesign.tasks import gear_ratio_sweep

    lim3 = dict(max_velocity_rad_per_s=True, max_torque_nm=2.0, max_voltage_v=act.voltage_v)
    t_e9 = median_time(lambda: gear_ratio_sweep(traj, act, ratios, **lim3), 3)
    t_fl = median_time(lambda: gear_ratio_sweep(traj, act, ratios, objective="energy_frictionless", **lim3), 3)
    print(f"gear sweep, {K} ratios, peak velocity, torque and voltage: eq. 9 {1e3 * t_e9:.1f} ms, "
          f"objective='energy_frictionless' {1e3 * t_fl:.1f} ms: {t_fl / t_e9:.2f}x (goal: batch speed, <= 2x)")
    t_rms = median_time(lambda: gear_ratio_sweep(traj, act, ratios, max_rms_current_a=True, **lim3), 3)
    print(f"gear sweep, {K} ratios, same limits and the RMS current: {1e3 * t_rms:.1f} ms: {t_rms / t_e9:.2f}x eq. 9's "
          "without it (goal: batch speed, <= 2x)")
    for obj in ("rms_velocity", "peak_velocity"):  # one minimiser for every ratio, clipped to each interval
        t_v = median_time(lambda: gear_ratio_sweep(traj, act, ratios, objective=obj, **lim3), 3)
        print(f"gear sweep, {K} ratios, same limits, objective={obj!r}: {1e3 * t_v:.1f} ms: {t_v / t_e9:.2f}x eq. 9's "
              "(goal: batch speed, <= 2x)")
    # eq. 10's spring: the stand-in's exact separable solver against the true model's dual bound and descent
    import math as _m

    for seg in (4, 12):
        for n in (300, 3000):
            tr = periodic_task(n)
            kw = dict(segments=seg, max_velocity_rad_per_s=True, max_elongation_rad=_m.radians(15))
            t9 = median_time(lambda: design_spring(tr, act, **kw), 3)
            t8 = median_time(lambda: design_spring(tr, act, model="true", **kw), 3)
            d8 = design_spring(tr, act, model="true", **kw)
            print(f"eq. 10 spring, {seg} segments, n={n}: stand-in {1e3 * t9:.1f} ms, true model {1e3 * t8:.1f} ms "
                  f"({t8 / t9:.1f}x; {d8.status}, gap {100 * max(d8.certificate.gap_rel, 0.0):.2g} %, "
                  f"{d8.certificate.dual_evaluations} dual evaluations; no goal set)")
    print(f"{'workload':34s} {'eq. 9 [ms]':>11s} {'true [ms]':>10s} {'true/eq.9':>10s}  goal")
    for name, c, t, goal, _ in rows:
        verdict = (f"<= {goal:g}x: {'met' if t / c <= goal else 'NOT met'}" if goal is not None
                   else f"{K} ratios in 0.2 s: {'met' if (t * 2000 / K) <= 0.2 else 'NOT met'} "
                        f"({t * 2000 / K:.2f} s per 2000)")
        print(f"{name:34s} {1e3 * c:11.3f} {1e3 * t:10.3f} {t / c:10.1f}  {verdict}")
    for name, *_, extra in rows:
        if len(extra) == 4:
            print(f"{name}: compliance eq. 9 {1e3 * extra[0]:.4f}, true {1e3 * extra[1]:.4f} mrad/(N·m); "
                  f"eq. 8 energy of each {extra[2]:.5g} J, {extra[3]:.5g} J")
        else:
            print(f"{name}: best eq. 8 energy over the ratios, eq. 9 designs {extra[0]:.5g} J, true designs "
                  f"{extra[1]:.5g} J")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions and ratios")
    main(parser.parse_args().quick)
