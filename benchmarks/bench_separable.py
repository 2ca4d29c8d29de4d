"""Benchmark of the exact nonlinear-spring solver against the CVXPY path, end to end, in one run.

    python benchmarks/bench_separable.py [--quick]

For m = 5, 20, 50, 200 segments and n = 300, 3 000, 30 000 samples:
``design_spring(traj, act, segments=m, max_velocity_rad_per_s=True, max_elongation_rad=e)`` with
``e`` at 60 % of the smaller side of the unconstrained optimum's elongation (both sides active,
coupled through the segment that straddles zero): ``method="exact"``, the CVXPY path's direct QP
(``method="cvxpy"``: Clarabel on the sparse QP) and the plain CVXPY program
(``method="cvxpy", solver="CLARABEL"``), with the linear spring (``segments=1``, same limits) for
scale. Times are medians of repeats of the whole call (problem set-up, solve, constraint check and
the constraint report; the energies and peaks of the report are computed when first read); compare
the ratios, the machine is shared. Three times for the exact solver:

* ``exact``: a repeated design on the same trajectory (a design loop over limits or actuators:
  the trajectory's segment structure, :mod:`seadesign.design.segmentation`, is computed once);
* ``first``: the first design on a new trajectory (that structure computed in the call);
* ``+report``: ``exact`` and reading the whole report (``summary()``: eq. 8 and eq. 9 with
  friction, every peak).

The last line is the largest relative objective disagreement.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import seadesign as sd  # noqa: E402
from seadesign.book.benchmark import periodic_task  # noqa: E402
from seadesign.design import design_spring  # noqa: E402


def trajectory(n, seed=0, harmonics=6):
    """This benchmark's workload: :func:`seadesign.book.benchmark.periodic_task` at its own amplitudes."""
    return periodic_task(n, seed, harmonics, 0.1, 20.0, 0.0)


def timed(f, repeat):
    """Median wall time of ``repeat`` calls [s] and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="m = 5, 50 and n = 300, 3 000 only, fewer repeats")
    args = ap.parse_args(argv)
    act = sd.ActuatorParams.table_i()
    ms = (5, 50) if args.quick else (5, 20, 50, 200)
    ns = (300, 3000) if args.quick else (300, 3000, 30000)
    print(f"{'m':>4} {'n':>6} {'exact [ms]':>11} {'first [ms]':>11} {'+report [ms]':>13} {'linear [ms]':>12} "
          f"{'QP [ms]':>8} {'cvxpy [ms]':>11} {'cvxpy/exact':>12} {'exact/linear':>13} {'exact diff':>12} "
          f"{'QP diff':>12}")
    rows, worst, worst_qp = [], 0.0, 0.0
    for n in ns:
        tr = trajectory(n)
        tmin, tmax = float(tr.torque_nm.min()), float(tr.torque_nm.max())
        for m in ms:
            free = design_spring(tr, act, segments=m, max_velocity_rad_per_s=True)
            el = free.spring.elongation_rad(np.array([tmin, tmax]))
            kw = dict(max_velocity_rad_per_s=True, max_elongation_rad=0.6 * float(np.min(np.abs(el))))
            rep = 5 if args.quick else (50 if n <= 3000 else 10)
            t_ex, ex = timed(lambda: design_spring(tr, act, segments=m, **kw), rep)
            fresh = [trajectory(n) for _ in range(3 if args.quick or n > 3000 else 7)]  # the same data, new objects
            t_first = statistics.median(timed(lambda: design_spring(f, act, segments=m, **kw), 1)[0] for f in fresh)
            t_rep, _ = timed(lambda: design_spring(tr, act, segments=m, **kw).summary(), max(rep // 5, 3))
            t_lin, _ = timed(lambda: design_spring(tr, act, **kw), rep)
            t_qp, qp = timed(lambda: design_spring(tr, act, segments=m, method="cvxpy", **kw), rep)
            t_cv, cv = timed(lambda: design_spring(tr, act, segments=m, method="cvxpy", solver="CLARABEL", **kw),
                             1 if n > 3000 or args.quick else 3)
            assert ex.method == "exact" and len(ex.active_constraints) >= 1
            diff = (ex.objective_value - cv.objective_value) / abs(cv.objective_value)
            diff_qp = (qp.objective_value - cv.objective_value) / abs(cv.objective_value)
            worst, worst_qp = max(worst, abs(diff)), max(worst_qp, abs(diff_qp))
            rows.append((m, n, t_ex, t_lin, t_qp, t_cv))
            print(f"{m:>4} {n:>6} {1e3 * t_ex:>11.3f} {1e3 * t_first:>11.3f} {1e3 * t_rep:>13.3f} {1e3 * t_lin:>12.3f} "
                  f"{1e3 * t_qp:>8.2f} {1e3 * t_cv:>11.1f} "
                  f"{t_cv / t_ex:>12.0f} {t_ex / t_lin:>13.2f} {diff:>12.2e} {diff_qp:>12.2e}", flush=True)
    print(f"largest |objective - objective(CVXPY program)| / |objective(CVXPY program)|: exact {worst:.2e}, "
          f"direct QP {worst_qp:.2e}")
    sweeps(act, args.quick)
    return rows


def sweeps(act, quick):
    """A nonlinear spring in the gear-ratio sweep and the catalogue sweep, against a linear one (goal: <= 3x)."""
    from seadesign import data
    from seadesign.actuator import design_actuator
    from seadesign.book.benchmark import limits
    from seadesign.tasks import gear_ratio_sweep

    gait = data.gait("walk_Winter", joint="knee")
    ratios = np.linspace(5.0, 150.0, 200 if quick else 2000)
    lim = limits(act)
    t_lin, _ = timed(lambda: gear_ratio_sweep(gait, act, ratios, **lim), 3)
    t_nl, _ = timed(lambda: gear_ratio_sweep(gait, act, ratios, segments=20, **lim), 1 if quick else 3)
    print(f"gear-ratio sweep, {ratios.size} ratios, 300-sample gait cycle: linear (vectorised) {1e3 * t_lin:.1f} ms, "
          f"nonlinear m=20 (vectorised, exact solver where elongation binds) {1e3 * t_nl:.1f} ms: {t_nl / t_lin:.1f}x "
          f"(goal <= 3x)")
    tasks = [data.gait("walk_Winter", "ankle")]
    cat_ratios = np.linspace(20.0, 150.0, 10 if quick else 20)
    kw = dict(coulomb_friction_nm=0.036, progress=False, n_jobs=1, model="convex")  # linear against nonlinear, both eq. 9
    t_lin, sel_lin = timed(lambda: design_actuator(tasks, None, cat_ratios, **kw), 1 if quick else 3)
    t_nl, _ = timed(lambda: design_actuator(tasks, None, cat_ratios, segments=20, **kw), 1 if quick else 3)
    print(f"catalogue sweep, {len(sel_lin.candidates)} motor x ratio candidates: linear {1e3 * t_lin:.0f} ms, "
          f"nonlinear m=20 {1e3 * t_nl:.0f} ms: {t_nl / t_lin:.1f}x (goal <= 3x)")


if __name__ == "__main__":
    main()
