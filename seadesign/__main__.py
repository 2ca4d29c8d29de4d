"""``python -m seadesign design PARAMS.yml --out DIR`` (and ``select``): see :mod:`seadesign.cli`."""

from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
