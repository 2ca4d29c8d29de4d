"""The design core against the old one (seadesign before the design-core issue), measured in one run.

    python benchmarks/bench_core.py [--quick]

The old core is the package as of commit ae82ea0, unpacked from git into a temporary folder
(``git archive``) and imported as ``seadesign_old``; both are timed on the same machine in the
same run, so the ratios mean something even though the machine is shared. Prints one table:
workload, old [ms], new [ms], old/new, target [ms], new/target.
"""

from __future__ import annotations

import argparse
import importlib
import math
import subprocess
import sys
import tarfile
import tempfile
import io
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import seadesign as sd  # noqa: E402
from seadesign import data  # noqa: E402
from seadesign.book.benchmark import limits, median_time, periodic_task  # noqa: E402
from seadesign.design import design_spring  # noqa: E402
from seadesign.design.batch import design_gear_ratios  # noqa: E402

OLD_COMMIT = "ae82ea0"


def old_core():
    """Import the old package from git as ``seadesign_old``."""
    tmp = Path(tempfile.mkdtemp(prefix="seadesign_old_"))
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", OLD_COMMIT, "seadesign"], check=True,
                          capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
        tar.extractall(tmp, filter="data")
    (tmp / "seadesign").rename(tmp / "seadesign_old")
    sys.path.insert(0, str(tmp))
    return importlib.import_module("seadesign_old"), importlib.import_module("seadesign_old.design"), \
        importlib.import_module("seadesign_old.tasks")


def as_old(old, tr):
    return old.LoadTrajectory(tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2,
                              tr.torque_nm, tr.torque_rate_nm_per_s, tr.torque_accel_nm_per_s2, periodic=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    reps = 30 if args.quick else 300
    old, old_design, old_tasks = old_core()
    act, oact = sd.ActuatorParams.table_i(), old.ActuatorParams.table_i()
    rows = []

    def row(name, t_old, t_new, target):
        rows.append((name, t_old, t_new, target))

    for n, target in ((300, 50e-6), (3000, 150e-6)):
        tr = periodic_task(n)
        otr = as_old(old, tr)
        lim = {k: v for k, v in limits(act).items() if k != "max_elongation_rad"}
        t_old = median_time(lambda: old_design.design_spring(otr, oact, **lim), reps)
        t_new = median_time(lambda: design_spring(tr, act, **lim), reps)
        t_new_full = median_time(lambda: design_spring(tr, act, **lim).summary(), max(5, reps // 10))
        row(f"linear, n={n}, design_spring (report lazy)", t_old, t_new, target)
        row(f"linear, n={n}, design_spring + whole report", t_old, t_new_full, target)
    gait = data.gait("walk_Winter", joint="knee")
    ogait = as_old(old, gait)
    ratios = np.linspace(5.0, 150.0, 2000)
    lim = limits(act)
    t_new = median_time(lambda: design_gear_ratios(gait, act, ratios, **lim), 3)
    sub = ratios[:: 20]  # the old loop on every 20th ratio, scaled to 2 000
    t_old = median_time(lambda: old_tasks.gear_ratio_sweep(ogait, oact, sub, **lim), 1) * ratios.size / sub.size
    row("gear sweep, 2000 ratios, 300-sample gait cycle", t_old, t_new, 0.1)
    t_nl = median_time(lambda: design_gear_ratios(gait, act, ratios, segments=20, **lim), 3)
    row("gear sweep, nonlinear m=20 (goal: 3x the linear)", math.nan, t_nl, 3 * t_new)
    tr = periodic_task(3000)
    otr = as_old(old, tr)
    nl = dict(segments=50, max_velocity_rad_per_s=act.max_velocity_rad_per_s, max_elongation_rad=math.radians(15))
    t_old = median_time(lambda: old_design.design_spring(otr, oact, **nl), 3)
    reps_nl = 5 if args.quick else 30
    values = {}
    for label, kw, target in (("exact", dict(method="exact"), 1e-3),
                              ("cvxpy path (direct QP)", dict(method="cvxpy"), 10e-3),
                              ("cvxpy program", dict(method="cvxpy", solver="CLARABEL"), math.nan)):
        values[label] = design_spring(tr, act, **kw, **nl).objective_value
        t_new = median_time(lambda: design_spring(tr, act, **kw, **nl), reps_nl if label != "cvxpy program" else 3)
        row(f"nonlinear m=50, n=3000, {label}", t_old, t_new, target)
    agree = abs(values["cvxpy path (direct QP)"] - values["cvxpy program"]) / abs(values["cvxpy program"])
    print(f"{'workload':50s} {'old [ms]':>10s} {'new [ms]':>10s} {'old/new':>8s} {'target [ms]':>11s} {'new/target':>10s}")
    for name, a, b, tgt in rows:
        shown = f"{1e3 * tgt:11.3f} {b / tgt:10.2f}" if math.isfinite(tgt) else f"{'-':>11s} {'-':>10s}"
        old_ms, ratio = (f"{1e3 * a:10.3f}", f"{a / b:8.1f}") if math.isfinite(a) else (f"{'-':>10s}", f"{'-':>8s}")
        print(f"{name:50s} {old_ms} {1e3 * b:10.3f} {ratio} {shown}")
    print(f"batch throughput (gear sweep): {ratios.size / rows[4][2]:,.0f} linear designs per second (target >= 20,000); "
          f"nonlinear m=20: {ratios.size / rows[5][2]:,.0f} per second")
    print(f"direct QP against the plain CVXPY program: relative objective difference {agree:.1e} (target <= 1e-6); "
          f"exact against the CVXPY program: "
          f"{abs(values['exact'] - values['cvxpy program']) / abs(values['cvxpy program']):.1e}")
    if not args.quick:
        big = periodic_task(10**6, harmonics=3)
        lim = {k: v for k, v in limits(act).items() if k != "max_elongation_rad"}
        for label, fn in (("old", lambda: old_design.design_spring(as_old(old, big), oact, **lim)),
                          ("new", lambda: design_spring(big, act, **lim))):
            tracemalloc.start()
            fn()
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            print(f"peak memory, linear design at n = 10^6 ({label} core): {peak / 1e6:.0f} MB "
                  f"(the trajectory itself holds {7 * 8:d} MB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
