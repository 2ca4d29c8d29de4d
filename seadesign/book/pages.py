"""What every chapter of the book shares: loading the bench data, saving figures, HTML tables, glued numbers.

A chapter's set-up cell is ``B = book_setup(P)`` after
:func:`~seadesign.book.runner.validate_parameters`; its tables are
``show(frame, digits)`` (an HTML table, no index, numbers rounded so that
stored outputs are stable) and its numbers in the prose are
``glue_numbers(name=value, ...)`` pasted with ``{glue:text}`name:.3g```.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["BookSetup", "book_setup", "show", "glue_numbers", "format_table"]


@dataclass
class BookSetup:
    """A chapter's data and helpers (see :func:`book_setup`).

    Attributes
    ----------
    bench : DataFrame or None
        Bench logs with derived columns (None when the chapter uses no bench data).
    manifest : dict
        The data set's manifest (empty without bench data).
    compliances : dict
        ``{stack size: nominal compliance [rad/(N·m)]}`` of the data set.
    synthetic : bool
        Whether the data set comes from the simulated bench.
    frequencies_hz : list of float
        Load frequencies present in the data, increasing.
    stacks : list of int
        Stack sizes present in the data, increasing.
    n_trials : int
        Number of trials (frequency, stack, trial) in the data.
    output_dir : Path or None
        Folder figure files are written to (None: none are written).
    """

    bench: pd.DataFrame | None = None
    manifest: dict = field(default_factory=dict)
    compliances: dict = field(default_factory=dict)
    synthetic: bool = False
    frequencies_hz: list = field(default_factory=list)
    stacks: list = field(default_factory=list)
    n_trials: int = 0
    output_dir: Path | None = None

    def save(self, fig, name: str):
        """Write ``fig`` as ``output_dir/name.png`` (nothing when the chapter has no output folder).

        Parameters
        ----------
        fig : matplotlib.figure.Figure
            The figure.
        name : str
            File stem.
        """
        if self.output_dir is not None:
            fig.savefig(Path(self.output_dir) / f"{name}.png", bbox_inches="tight")

    def bench_config(self):
        """The simulator's configuration from the manifest (:class:`seadesign.testbed.BenchConfig`), or None.

        None for a data set that was not simulated: only the simulated bench can run
        virtual springs.
        """
        from .. import testbed

        if not self.synthetic or "config" not in self.manifest:
            return None
        return testbed.BenchConfig.from_dict(self.manifest["config"])

    def sensor_noise(self) -> dict:
        """The simulated sensors' noise from the manifest (``torque_sensor_noise_nm``, ``current_noise_a``), if stated."""
        cfg = self.manifest.get("config", {})
        return {k: cfg[k] for k in ("torque_sensor_noise_nm", "current_noise_a") if k in cfg}


def book_setup(P, bench: bool = True) -> BookSetup:
    """Load what a chapter needs from its validated parameters and set the figure style.

    Parameters
    ----------
    P : types.SimpleNamespace
        Validated parameters (:func:`~seadesign.book.runner.validate_parameters`); ``P.data_dir``,
        ``P.actuator`` and ``P.output_dir`` are used when present.
    bench : bool, default True
        Load the bench logs of ``P.data_dir`` (with derived columns for ``P.actuator``).

    Returns
    -------
    BookSetup
    """
    from .. import data
    from . import plotting

    plotting.use_style()
    out = BookSetup(output_dir=getattr(P, "output_dir", None))
    if not bench:
        return out
    logs = data.load_bench(P.data_dir, P.actuator)
    manifest = data.load_manifest(P.data_dir)
    out.bench = logs
    out.manifest = manifest
    out.compliances = {int(k): v["nominal_rad_per_nm"] for k, v in manifest["stack_compliances_rad_per_nm"].items()}
    out.synthetic = bool(manifest.get("synthetic", False))
    out.frequencies_hz = sorted(float(f) for f in logs["frequency_hz"].unique())
    out.stacks = sorted(int(n) for n in logs["stack_springs"].unique())
    out.n_trials = int(logs.groupby(["frequency_hz", "stack_springs", "trial"]).ngroups)
    return out


def _fmt(v, digits):
    if v is None or (isinstance(v, float) and np.isnan(v)):
        return "–"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return f"{int(v)}"
    if isinstance(v, (float, np.floating)):
        s = f"{float(v):.{digits}f}" if digits is not None else f"{float(v):.4g}"
        return "0" + s[2:] if s.startswith("-0") and float(s) == 0 else s.replace("-", "−")
    return str(v)


def format_table(df: pd.DataFrame, digits=3) -> pd.DataFrame:
    """The frame with every cell as text: floats to ``digits`` decimals, NaN as a dash, booleans as yes/no.

    Parameters
    ----------
    df : DataFrame
        The table (its index is dropped; put what matters in columns).
    digits : int or dict, default 3
        Decimals of every float column, or ``{column: decimals}`` (columns not listed: 3;
        ``None``: four significant digits).
    """
    out = df.reset_index(drop=True).copy()
    for c in out.columns:
        d = digits.get(c, 3) if isinstance(digits, dict) else digits
        out[c] = [_fmt(v, d) for v in out[c]]
    return out


def show(df: pd.DataFrame, digits=3, classes: str = ""):
    """Display a frame as an HTML table (no index, rounded numbers, fixed markup so stored outputs are stable).

    Parameters
    ----------
    df : DataFrame
        The table; put units in the column names (``"energy [J]"``).
    digits : int or dict, default 3
        See :func:`format_table`.
    classes : str, default ''
        Extra CSS classes of the ``<table>`` (e.g. ``"scorecard"``).
    """
    from IPython.display import HTML, display

    html = format_table(df, digits).to_html(index=False, escape=True, border=0,
                                            classes=" ".join(["dataframe", "sd-table", classes]).strip())
    display(HTML(html))


def glue_numbers(**values):
    """``myst_nb.glue`` every keyword, without displaying it, for ``{glue:text}`name:.3g``` in the prose.

    Parameters
    ----------
    **values
        ``name=value`` pairs (numbers or short strings).
    """
    from myst_nb import glue

    for name, v in values.items():
        if isinstance(v, (np.floating, np.integer)):
            v = v.item()
        if isinstance(v, float) and math.isfinite(v):
            # 12 significant digits: the prose shows at most a few, and nbval compares the stored record
            # exactly, so a last-digit rounding change of the computation must not fail the notebook
            v = float(f"{v:.12g}")
        glue(name, v, display=False)
