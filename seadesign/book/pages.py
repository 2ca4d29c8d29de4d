"""What every chapter of the book shares: loading the bench data, saving figures, HTML tables, glued numbers.

A chapter's set-up cell is ``B = book_setup(P)`` after
:func:`~seadesign.book.runner.validate_parameters`; its tables are
``show(frame, digits)`` (an HTML table, no index, numbers rounded so that
stored outputs are stable) and its numbers in the prose are
``glue_numbers(name=value, ...)`` pasted with ``{glue:text}`name:.3g```.
"""

from __future__ import annotations

import math
import re
from types import SimpleNamespace

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["BookSetup", "book_setup", "show", "glue_numbers", "format_table", "assumptions", "show_assumptions",
           "temperature_text", "rise_text", "HUMAN_NAMES", "human"]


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
    _TABLE_COUNTER[0] = 0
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
    if isinstance(v, str) and v not in HUMAN_NAMES and _KEYWORD.fullmatch(v):
        return _KEYWORD.sub(lambda m: m.group(1).replace("_", " "), v)
    if isinstance(v, str) and re.fullmatch(r"[A-Za-z0-9_]+", v) and ("_" in v or v in HUMAN_NAMES):
        return human(v)  # a file stem, motor key or snake_case label: the reader's name
    if isinstance(v, str):  # a constraint keyword inside a sentence: its name without the unit suffix
        return _KEYWORD.sub(lambda m: m.group(1).replace("_", " "), v)
    return str(v)


_KEYWORD = re.compile(r"\b((?:max|min)_[a-z_]+?)(?:_rad_per_s|_rad_per_nm|_rad|_v|_a|_nm|_w|_c)?\b")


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


#: Human names of the gait files, motors and columns the chapters show (a file stem is never printed).
HUMAN_NAMES = {
    "walk_Winter": "walking (Winter)",
    "run_Novacheck": "running (Novacheck)",
    "stairAscent_Riener": "stair ascent (Riener)",
    "stairDescent_Riener": "stair descent (Riener)",
    "sitToStand_Roebroeck": "sit-to-stand (Roebroeck)",
    "tmotor_u8_kv100_table_i": "T-motor U8 KV100 (Table I)",
    "maxon_ec45flat_30w_36v": "maxon EC 45 flat 30 W, 36 V",
    "maxon_ec45flat_50w_36v": "maxon EC 45 flat 50 W, 36 V",
    "maxon_ec45flat_70w_36v": "maxon EC 45 flat 70 W, 36 V",
    "maxon_ec4pole32_hd_220w_48v": "maxon EC-4pole 32 HD 220 W, 48 V",
}


def human(name) -> str:
    """The reader's name of a gait file stem, motor key or snake_case label (unknown names: underscores as spaces).

    Parameters
    ----------
    name : str
        A key.
    """
    if not isinstance(name, str):
        return name
    return HUMAN_NAMES.get(name, name.replace("_", " "))


_TABLE_COUNTER = [0]


def show(df: pd.DataFrame, digits=3, classes: str = "", caption: str = ""):
    """Display a frame as an HTML table (no index, rounded numbers, fixed markup so stored outputs are stable).

    The table sits in its own scroll box (a table wider than the column scrolls, never its words
    broken), with its caption above it, numbered per page.

    Parameters
    ----------
    df : DataFrame
        The table; put units in the column names (``"energy [J]"``).
    digits : int or dict, default 3
        See :func:`format_table`.
    classes : str, default ''
        Extra CSS classes of the ``<table>`` (e.g. ``"scorecard"``).
    caption : str, default ''
        What the table shows (plain text).
    """
    import html as _html

    from IPython.display import HTML, display

    frame = format_table(df, digits)
    frame = frame.rename(columns={c: human(c).replace("[mrad/Nm]", "[mrad/(N·m)]") if re.fullmatch(r"[A-Za-z0-9_]+", str(c))
                                  else str(c).replace("[mrad/Nm]", "[mrad/(N·m)]") for c in frame.columns})
    table = frame.to_html(index=False, escape=True, border=0,
                          classes=" ".join(["dataframe", "sd-table", classes]).strip())
    if caption:
        _TABLE_COUNTER[0] += 1
        cap = (f'<caption><span class="sd-caption-number">Table {_TABLE_COUNTER[0]}.</span> '
               f"{_html.escape(caption)}</caption>")
        head, rest = table.split(">", 1)
        table = f"{head}>\n  {cap}{rest}"
    display(HTML(f'<div class="sd-table-wrap">{table}</div>'))


def temperature_text(t_c: float, digits: int = 1) -> str:
    """A winding temperature for the reader: ``"runaway (no steady state)"`` when eq. 6 has none (inf), the value
    with "the winding burns" above 400 °C (far beyond any insulation class), else the value in °C.

    Parameters
    ----------
    t_c : float
        Temperature [°C] (inf: thermal runaway; NaN: no thermal data).
    digits : int, default 1
        Decimals.
    """
    if t_c is None or (isinstance(t_c, float) and math.isnan(t_c)):
        return "–"
    if not math.isfinite(t_c):
        return "runaway (no steady state)"
    if t_c > 400.0:
        return f"{t_c:.0f}: the winding burns (far beyond any insulation class)"
    return f"{t_c:.{digits}f}"


def rise_text(rise_k: float) -> str:
    """A temperature rise for the reader: mK below 1 K, K above.

    Parameters
    ----------
    rise_k : float
        Rise [K].
    """
    return f"{1e3 * rise_k:.0f} mK" if abs(rise_k) < 1.0 else f"{rise_k:.2f} K"


#: The assumptions a designing chapter may set, the paper's value of each (None: the paper sets none).
_ASSUMPTIONS = (
    ("actuator_preset", "actuator", "Table I", lambda v: "Table I" if v == "table_i" else str(v)),
    ("model", "designed on", "eq. 9, limits with friction neglected",
     lambda v: "eq. 8, every limit with friction kept (true model)" if v == "true"
     else "eq. 9, limits with friction neglected (the paper's stand-in)"),
    ("gear_ratio", "gear ratio r [-]", "50", lambda v: f"{v:g}"),
    ("body_mass_kg", "body mass [kg]", "– (bench load)", lambda v: f"{v:g}"),
    ("joint", "joint (mix, variation, gear ratio)", "– (bench)", str),
    ("activity_mix", "activity mix [share of cycles]", "– (one sinusoid)",
     lambda v: ", ".join(f"{human(k)} {100 * w:.0f} %" for k, w in v.items())),
    ("max_elongation_deg", "spring elongation limit [°]", "15", lambda v: f"{v:g}"),
    ("max_motor_velocity_rpm", "motor velocity limit [rpm]", "2455", lambda v: f"{v:.0f}"),
    ("supply_voltage_v", "supply voltage limit [V]", "36", lambda v: f"{v:.0f}"),
    ("max_winding_temperature_c", "winding temperature limit [°C]", "–", lambda v: f"{v:g}"),
    ("transmission_coulomb_nm", "transmission Coulomb friction [N·m]", "0.036", lambda v: f"{v:g}"),
    ("gear_efficiency", "gear efficiency (efficiency sections) [-]", "– (friction model)", lambda v: f"{v:g}"),
    ("ambient_temperature_c", "ambient temperature [°C]", "–", lambda v: f"{v:g}"),
)


def assumptions(P) -> pd.DataFrame:
    """The design assumptions of a chapter, from its validated parameters, beside the paper's.

    Parameters
    ----------
    P : types.SimpleNamespace
        The chapter's validated parameters (:func:`~seadesign.book.runner.validate_parameters`).
        The keyword names it was called with are read (a parameter the chapter does not set is left out).
    """
    rows = []
    given = getattr(P, "_given", None) or vars(P)
    for key, label, paper, fmt in _ASSUMPTIONS:
        if key not in given:
            continue
        v = given[key]
        if key == "actuator_preset" and not isinstance(v, str):
            continue
        rows.append({"assumption": label, "this chapter": fmt(v), "the paper": paper})
    return pd.DataFrame(rows)


def show_assumptions(P, **values):
    """Show :func:`assumptions` as a captioned table (the same table on every page that designs).

    Parameters
    ----------
    P : types.SimpleNamespace
        The chapter's validated parameters.
    **values
        Parameters read from the chapter's variables instead (e.g. ``activity_mix=...`` before validation
        turns it into loads).
    """
    given = dict(vars(P))
    given.update(values)
    show(assumptions(SimpleNamespace(_given=given)),
         caption="The assumptions of this chapter's designs, beside the paper's (a dash: the paper sets none).")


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
