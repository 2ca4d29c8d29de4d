"""A 12-knot continuous-compliance design (stand-in with the alpha' term, then the true-model step), in one run.

    python benchmarks/bench_continuous.py [--quick]

Timed on the same machine in the same run as the eq. 9 one-pass design of a linear spring on the
same task (the machine is shared: read the ratios, not the milliseconds). Workload: the benchmarks'
periodic task (:func:`seadesign.book.benchmark.periodic_task`) at n = 3 000 (and 300) with the paper's
limits (2455 rpm, 36 V, 15°) and Table I. The goal (issue 19): a 12-knot nonlinear design, stand-in
then true-model step, in 5 ms at n = 3 000. The table says whether it is met.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import seadesign as sd  # noqa: E402
from seadesign.book.benchmark import limits, median_time, periodic_task  # noqa: E402
from seadesign.design import design_spring  # noqa: E402

GOAL_S = 5e-3


def main(quick: bool = False) -> None:
    act = sd.ActuatorParams.table_i()
    reps = 3 if quick else 7
    lim = limits(act)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs; median of {reps} runs after a warm-up")
    print(f"{'n':>5s} {'eq. 9 linear [ms]':>18s} {'stand-in [ms]':>14s} {'stand-in + true [ms]':>21s} "
          f"{'ratio':>7s}  goal (5 ms at n = 3000)")
    for n in (300, 3000):
        traj = periodic_task(n)
        linear = median_time(lambda: design_spring(traj, act, **lim), reps)
        standin = median_time(lambda: design_spring(traj, act, knots=12, **lim), reps)
        t0 = time.process_time()
        both = median_time(lambda: design_spring(traj, act, knots=12, model="true", **lim), reps)
        cpu = (time.process_time() - t0) / (reps + 1)
        verdict = (f"{'met' if both <= GOAL_S else 'NOT met'} ({both / GOAL_S:.0f}x the goal; CPU {1e3 * cpu:.1f} ms)"
                   if n == 3000 else "")
        print(f"{n:5d} {1e3 * linear:18.3f} {1e3 * standin:14.3f} {1e3 * both:21.3f} {both / linear:7.0f}  {verdict}")
        d9 = design_spring(traj, act, **lim)
        s = design_spring(traj, act, knots=12, **lim)
        t = design_spring(traj, act, knots=12, model="true", **lim)
        print(f"      energies [J]: linear eq. 9 {d9.energy_convex_j:.5g} / eq. 8 {d9.energy_exact_j:.5g}; 12 knots "
              f"stand-in eq. 9 {s.energy_convex_j:.5g} / eq. 8 {s.energy_exact_j:.5g}; true step eq. 8 "
              f"{t.energy_exact_j:.5g} ({t.status_detail}; {t.searches} line searches; best from the {t.start} optimum)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    main(parser.parse_args().quick)
