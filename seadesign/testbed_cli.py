"""The simulated bench's command line: ``python -m seadesign.testbed --out data/bench [--force]``.

Writes the synthetic data set (:func:`seadesign.testbed.generate_dataset`) and refuses to
overwrite without ``--force``.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["main"]


def main(argv=None) -> int:
    """Run the command line; returns the exit code (0, or 2 on a refused output).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (``sys.argv[1:]`` by default).
    """
    from .testbed import BenchConfig, generate_dataset
    from . import testbed

    parser = argparse.ArgumentParser(prog="python -m seadesign.testbed", description=testbed.__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="output folder (e.g. data/bench)")
    parser.add_argument("--seed", type=int, default=BenchConfig.seed)
    parser.add_argument("--trials", type=int, default=BenchConfig.trials)
    parser.add_argument("--cycles", type=int, default=BenchConfig.cycles)
    parser.add_argument("--only", action="append", default=None, metavar="F:N:T",
                        help="simulate only frequency F [Hz], stack N, trial T (repeatable)")
    parser.add_argument("--force", action="store_true", help="overwrite existing files")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        config = BenchConfig(seed=args.seed, trials=args.trials, cycles=args.cycles)
    except (TypeError, ValueError) as exc:
        parser.error(f"--seed/--trials/--cycles: {exc}")
    only = None
    if args.only:
        only = []
        for item in args.only:
            try:
                f, n, t = item.split(":")
                only.append((float(f), int(n), int(t)))
            except ValueError:
                parser.error(f"--only must look like F:N:T (e.g. 4:6:1), got {item!r}")
    try:
        manifest = generate_dataset(args.out, config, overwrite=args.force, only=only, show_progress=not args.quiet)
    except (FileExistsError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {len(manifest['files'])} file(s) to {args.out} in {manifest['generation_time_s']} s")
    return 0
