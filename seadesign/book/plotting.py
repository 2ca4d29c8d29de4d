"""Figures of the book (matplotlib and seaborn); each function draws on the axes it is given."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..energy import energy_convex_curve, energy_exact_curve
from ..friction import motor_side_torque_nm, spring_side_torque_nm

__all__ = ["use_style", "plot_energy_curves", "plot_thermal", "plot_torque_model", "plot_figure7", "figure7_axes",
           "plot_spring_curves", "SYNTHETIC_NOTE"]

#: Appended to every title of a figure drawn from the simulated bench.
SYNTHETIC_NOTE = "synthetic data (simulated bench)"


#: seaborn 0.13's theme ``set_theme(context="notebook", style="whitegrid", palette="colorblind")`` as the
#: matplotlib settings it makes (its "rocket" colour map aside: no figure of the book uses one), so that a
#: kernel does not import seaborn (and scipy.stats) for it: ~2 s of CPU per notebook.
#: ``tests/test_book_style.py`` holds it to seaborn's own.
SEABORN_THEME = {
    "axes.axisbelow": True, "axes.edgecolor": ".8", "axes.grid": True, "axes.labelcolor": ".15",
    "axes.labelsize": 12.0, "axes.linewidth": 1.25, "axes.titlesize": 12.0,
    "font.sans-serif": ["Arial", "DejaVu Sans", "Liberation Sans", "Bitstream Vera Sans", "sans-serif"],
    "font.size": 12.0, "grid.color": ".8", "grid.linewidth": 1.0, "legend.fontsize": 11.0,
    "legend.title_fontsize": 12.0, "lines.solid_capstyle": "round", "patch.edgecolor": "w",
    "patch.force_edgecolor": True, "text.color": ".15", "xtick.bottom": False, "xtick.color": ".15",
    "xtick.labelsize": 11.0, "xtick.major.size": 6.0, "xtick.major.width": 1.25, "xtick.minor.size": 4.0,
    "xtick.minor.width": 1.0, "ytick.color": ".15", "ytick.labelsize": 11.0, "ytick.left": False,
    "ytick.major.size": 6.0, "ytick.major.width": 1.25, "ytick.minor.size": 4.0, "ytick.minor.width": 1.0,
}
#: seaborn's "colorblind" palette.
COLORBLIND = ["#0173b2", "#de8f05", "#029e73", "#d55e00", "#cc78bc", "#ca9161", "#fbafe4", "#949494", "#ece133",
              "#56b4e9"]


def use_style():
    """A quiet, print-friendly style for the book's figures (seaborn's whitegrid theme, colour-blind palette)."""
    import matplotlib as mpl
    from cycler import cycler

    mpl.rcParams.update(SEABORN_THEME)
    mpl.rcParams["axes.prop_cycle"] = cycler(color=COLORBLIND)
    mpl.rcParams.update({"figure.dpi": 96, "savefig.dpi": 150, "figure.figsize": (7.5, 4.0), "axes.titlesize": 11})


def plot_energy_curves(ax, traj, actuator, compliances_rad_per_nm, per_cycle: float = 1.0):
    """Exact (eq. 8) and convex (eq. 9) energy against compliance, with and without Coulomb friction.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on (returned).
    traj : LoadTrajectory
        Load trajectory the energies are integrated over.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I); its ``coulomb_nm`` is also zeroed for the third curve.
    compliances_rad_per_nm : array_like
        Linear-spring compliances of the x axis [rad/(N·m)] (plotted in mrad/(N·m)).
    per_cycle : float, default 1
        Number of cycles in ``traj``; energies are divided by it [J per cycle].
    """
    x = np.asarray(compliances_rad_per_nm)
    nf = actuator.replace(coulomb_nm=0.0)
    ax.plot(1e3 * x, energy_exact_curve(traj, actuator, x) / per_cycle, label="exact, eq. 8 (with µt)")
    ax.plot(1e3 * x, energy_convex_curve(traj, actuator, x) / per_cycle, "--", label="convex, eq. 9 (with µt)")
    ax.plot(1e3 * x, energy_convex_curve(traj, nf, x) / per_cycle, ":", label="µt = 0 (eq. 8 = eq. 9)")
    ax.set_xlabel("compliance α [mrad/(N·m)]")
    ax.set_ylabel("motor energy per cycle [J]")
    ax.legend(fontsize=8)
    return ax


def plot_thermal(ax, result, rms_result, ambient_c: float, title: str = ""):
    """Fig. 5: winding temperature from the measured current and from its constant RMS value.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on (returned).
    result : ThermalResult
        Winding temperature trace driven by the measured current [°C].
    rms_result : ThermalResult
        Trace driven by the constant RMS of that current [°C].
    ambient_c : float
        Ambient temperature [°C], subtracted to plot the rise [K].
    title : str, default ''
        Axes title.
    """
    rise = np.asarray(result.winding_c) - ambient_c
    rise_rms = np.asarray(rms_result.winding_c) - ambient_c
    scale, unit = (1e3, "mK") if max(np.max(np.abs(rise)), np.max(np.abs(rise_rms))) < 1.0 else (1.0, "K")
    ax.plot(result.time_s, scale * rise, label="i_m (measured current)")
    ax.plot(rms_result.time_s, scale * rise_rms, "--", label="RMS(i_m)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"winding temperature rise [{unit}]")
    ax.set_title(title)
    ax.legend(fontsize=8)
    return ax


def _phase_stats(phase, values, bins):
    idx = np.clip((phase * bins).astype(int), 0, bins - 1)
    df = pd.DataFrame({"b": idx, "v": values})
    g = df.groupby("b")["v"]
    return g.mean().to_numpy(), g.std(ddof=0).to_numpy()


def plot_torque_model(ax, log: pd.DataFrame, fit, actuator, motor_viscous_nm_s_per_rad: float = 0.0, bins: int = 60,
                      title: str = ""):
    """Fig. 6: measured torque, eq. 12 (motor side) and eq. 13 (spring side), mean ± 2σ over cycles, vs phase.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on (returned).
    log : DataFrame
        One bench log at one frequency (``time_s``, ``frequency_hz``, motor current, velocity and
        acceleration, sensor and spring torque columns).
    fit : FrictionFit
        Coulomb [N·m] and viscous [N·m·s/rad] transmission friction fitted with eq. 13.
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    motor_viscous_nm_s_per_rad : float, default 0
        Motor-side viscous coefficient of eq. 12 [N·m·s/rad].
    bins : int, default 60
        Number of phase bins over one load cycle.
    title : str, default ''
        Axes title.
    """
    f = float(log["frequency_hz"].iloc[0])
    phase = ((log["time_s"].to_numpy() * f) % 1.0)
    v, a = log["motor_velocity_rad_per_s"].to_numpy(), log["motor_acceleration_rad_per_s2"].to_numpy()
    series = {
        "Futek (measured)": log["sensor_torque_nm"].to_numpy(),
        "Motor, eq. 12": motor_side_torque_nm(log["motor_current_a"], v, a, actuator, motor_viscous_nm_s_per_rad),
        "Spring, eq. 13": spring_side_torque_nm(log["spring_torque_nm"], v, actuator.gear_ratio, max(fit.coulomb_nm, 0),
                                                max(fit.viscous_nm_s_per_rad, 0)),
        "Inertia I_m q̈_m": actuator.inertia_kg_m2 * a,
        "Viscous b q̇_m": fit.viscous_nm_s_per_rad * v,
    }
    x = (np.arange(bins) + 0.5) / bins * 100
    for (name, y), style in zip(series.items(), ["-", "--", "-.", ":", ":"]):
        m, s = _phase_stats(phase, y, bins)
        ax.plot(x, 1e3 * m, style, label=name)
        ax.fill_between(x, 1e3 * (m - 2 * s), 1e3 * (m + 2 * s), alpha=0.2)
    ax.set_xlabel("load cycle [%]")
    ax.set_ylabel("torque [mN·m]")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=2)
    return ax


def figure7_axes(n_panels: int, width_in: float = 7.5, panel_in: float = 2.1, spread_in: float = 1.15):
    """A figure for :func:`plot_figure7`: per frequency an energy panel over a spread panel, all sharing x.

    Parameters
    ----------
    n_panels : int
        Number of load frequencies.
    width_in, panel_in, spread_in : float
        Figure width, height of each energy panel and of each spread panel [in].

    Returns
    -------
    fig, axes, spread_axes
        The figure (constrained layout), the energy axes and the spread axes (one per frequency each).
    """
    import matplotlib.pyplot as plt

    fig, grid = plt.subplots(2 * n_panels, 1, figsize=(width_in, n_panels * (panel_in + spread_in) + 1.0),
                             sharex=True, layout="constrained",
                             gridspec_kw={"height_ratios": [panel_in, spread_in] * n_panels})
    grid = np.atleast_1d(grid)
    return fig, grid[0::2], grid[1::2]


def plot_figure7(axes, table: pd.DataFrame, curves: dict | None = None, optima: dict | None = None,
                 spread_axes=None):
    """Fig. 7: per-cycle electrical energy of every stack at its true compliance (numeric axis), the eq. 9
    curve of the measured trajectories through them, the eq. 9 optimum, and each stack's violin.

    The cycle-to-cycle spread of a stack (a few mJ) is small against the differences between stacks
    (tens of mJ and more), so on the energy axis a violin is a flat tick. With ``spread_axes`` the
    energy panel shows each stack's mean and range, and the violins are drawn in the spread panel
    below it, at the same compliances, as per-cycle energy minus the stack's mean [mJ].

    Parameters
    ----------
    axes : array of matplotlib.axes.Axes
        One axes per frequency, in increasing frequency (returned). Their figure gets one legend above
        the axes (create it with ``layout="constrained"``, e.g. by :func:`figure7_axes`).
    table : DataFrame
        Per-cycle energies from :func:`~seadesign.book.reproduction.figure7_table` [J].
    curves : dict, optional
        ``{frequency_hz: (compliances [mrad/(N·m)], eq. 9 energy per cycle [J])}``
        (:func:`~seadesign.book.reproduction.figure7_curves`).
    optima : dict, optional
        ``{frequency_hz: optimal compliance [mrad/(N·m)]}``, marked on the curve.
    spread_axes : array of matplotlib.axes.Axes, optional
        One axes per frequency for the violins of the per-cycle spread (sharing x with ``axes``);
        None draws the violins on the energy axes.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    freqs = sorted(table["frequency_hz"].unique())
    xs = sorted(table["compliance_mrad_per_nm"].unique())
    width = 0.6 * float(np.min(np.diff(xs))) if len(xs) > 1 else 0.5
    axes = np.atleast_1d(axes)
    spread = None if spread_axes is None else np.atleast_1d(spread_axes)

    def violins(ax, data):
        parts = ax.violinplot(data, positions=xs, widths=width, showextrema=False)
        for body in parts["bodies"]:
            body.set_facecolor("C0")
            body.set_alpha(0.45)
            body.set_edgecolor("C0")
        for x, e in zip(xs, data):
            for val, lw in ((e.min(), 0.8), (e.max(), 0.8), (e.mean(), 1.8)):
                ax.hlines(val, x - width / 3, x + width / 3, color="k", lw=lw)

    dev_max = 0.0
    for k, (ax, f) in enumerate(zip(axes, freqs)):
        d = table[table.frequency_hz == f]
        data = [d[d.compliance_mrad_per_nm == x]["electrical_j"].to_numpy() for x in xs]
        if spread is None:
            violins(ax, data)
        else:
            ax.plot(xs, [e.mean() for e in data], "o", color="C0", ms=6, zorder=3)
            dev = [1e3 * (e - e.mean()) for e in data]
            violins(spread[k], dev)
            spread[k].axhline(0, color="k", lw=0.6, zorder=0)
            spread[k].set_ylabel("cycle − mean\n[mJ]", fontsize=9)
            dev_max = max(dev_max, max(float(np.abs(v).max()) for v in dev))
        conv = d.groupby("compliance_mrad_per_nm")["convex_j"].mean()
        ax.plot(conv.index, conv.to_numpy(), "D", color="C1", ms=5, zorder=3)
        if curves is not None and f in curves:
            cx, cy = curves[f]
            ax.plot(cx, cy, "-", color="C1", lw=1.4, zorder=2)
            if optima is not None and f in optima:
                ax.axvline(optima[f], color="C3", ls="--", lw=1)
                ax.plot([optima[f]], [np.interp(optima[f], cx, cy)], "*", color="C3", ms=12, zorder=4)
                ax.annotate(f"optimum {optima[f]:.2f}", (optima[f], np.interp(optima[f], cx, cy)),
                            xytext=(8, 18), textcoords="offset points", color="C3", fontsize=8)
        ax.set_title(f"{f:g} Hz", fontsize=10)
        ax.set_ylabel("energy per cycle [J]")
        # zoom on the stacks (a zero-based axis hides the differences the figure is about)
        vals = np.concatenate([np.concatenate(data), conv.to_numpy()])
        lo, hi = float(np.min(vals)), float(np.max(vals))
        pad = 0.25 * (hi - lo) if hi > lo else 0.05 * abs(hi) + 1e-9
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_xlim(min(xs) - 1.5 * width, max(xs) + 1.5 * width)
    (axes if spread is None else spread)[-1].set_xlabel("compliance α [mrad/(N·m)]")
    if spread is None:
        first = Patch(facecolor="C0", alpha=0.45, label="electrical ∫i·v dt per cycle (violin: min, mean, max)")
    else:
        for sax in spread:  # one scale for every frequency, so the spreads compare
            sax.set_ylim(-1.2 * dev_max, 1.2 * dev_max)
        first = Line2D([], [], color="C0", marker="o", ls="none", ms=6,
                       label="electrical ∫i·v dt per cycle, stack mean (violins below: each cycle − the mean)")
    handles = [first,
               Line2D([], [], color="C1", marker="D", lw=1.4, label="eq. 9 of the measured trajectories (◆ per stack)"),
               Line2D([], [], color="C3", marker="*", ls="--", ms=10, label="eq. 9 optimum")]
    axes[0].figure.legend(handles=handles, loc="outside upper center", ncol=2, fontsize=8,
                          title=SYNTHETIC_NOTE, title_fontsize=8)
    return axes


def plot_spring_curves(ax, springs: dict, torque_nm):
    """Elongation against torque for several springs (``{label: spring}``).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on (returned).
    springs : dict
        ``{label: LinearSpring or PiecewiseLinearSpring}``.
    torque_nm : array_like
        Torques whose range the x axis spans [N·m].
    """
    tau = np.linspace(np.min(torque_nm), np.max(torque_nm), 400)
    for label, sp in springs.items():
        ax.plot(tau, np.degrees(sp.elongation_rad(tau)), label=label)
    ax.set_xlabel("spring torque [N·m]")
    ax.set_ylabel("elongation [deg]")
    ax.legend(fontsize=8)
    return ax
