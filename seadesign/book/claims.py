"""The paper's quantitative claims, in one table, and the scorecard computed from it.

``CLAIMS`` is the only place where a value of the paper is typed: the claim,
its value and unit, the tolerance that decides whether ours reproduces it, where
it is in the paper, what a match or a mismatch tests (the method, the simulated
bench, or inputs the paper does not state), and the function that computes ours.
:func:`scorecard` evaluates every claim on the data; the verdict is only
``within tolerance`` of ours against the paper's value (:func:`verdict`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import reproduction as _r

__all__ = ["Claim", "CLAIMS", "claims_table", "paper_value", "verdict", "Evidence", "evidence", "scorecard",
           "VERDICTS", "get_claim", "winding_rise_at", "winding_rise_table"]

#: The three verdicts (the only words a verdict can be).
VERDICTS = ("reproduced", "not reproduced", "not computable")


@dataclass(frozen=True)
class Claim:
    """One quantitative claim of the paper.

    Attributes
    ----------
    key : str
        Identifier (the name of the function in this module that computes ours is ``_ours_<kind>``).
    kind : str
        Which computation gives ours (see :func:`scorecard`).
    text : str
        The claim, in words.
    value : float or bool
        The paper's value.
    unit : str
        Its unit ("" for a yes/no claim).
    tolerance : tuple
        ``("abs", d)``: reproduced if \\|ours − paper\\| ≤ d; ``("rel", q)``: if ≤ q·\\|paper\\|;
        ``("max", None)``: if ours < paper (an upper bound); ``("equal", None)``: a yes/no claim;
        ``("half step", None)``: ours is an offset, reproduced if at most half the sweep's step.
    where : str
        Section, figure or table of the paper.
    tests : str
        What the comparison tests: ``"method"`` (the design method on data it did not generate),
        ``"simulator"`` (how closely the simulated bench resembles the paper's hardware), or
        ``"paper's inputs"`` (a number whose inputs the paper does not all state), or ``"own inputs"``
        (an identification that recovers what the simulator was given).
    frequency_hz : float or None
        Load frequency the claim is about (None: every frequency of the data, or none).
    condition : dict
        Inputs the paper states for the claim (e.g. the current and duration of the hour-long check).
    """

    key: str
    kind: str
    text: str
    value: object
    unit: str
    tolerance: tuple
    where: str
    tests: str
    frequency_hz: float | None = None
    condition: tuple = ()


#: The paper's quantitative claims: the only place a value of the paper is typed.
CLAIMS: tuple[Claim, ...] = (
    Claim("optimal_compliance", "optimal_compliance", "optimal compliance (eq. 9, measured trajectories)", 8.1,
          "mrad/(N·m)", ("abs", 0.05), "Sec. III-C, Fig. 7", "simulator"),
    Claim("winding_change", "winding_change",
          "largest winding temperature change in the experiments, at the paper's 1.25 A RMS", 2.0, "K",
          ("max", None), "Sec. III-A", "paper's inputs",
          condition=(("current_a", 1.25), ("duration_s", 600.0))),
    Claim("rms_current", "rms_current", "RMS current of the highest-current trajectory", 1.25, "A",
          ("rel", 0.10), "Sec. III-A, Fig. 5", "simulator"),
    Claim("hour_temperature", "hour_temperature", "winding temperature after an hour at the ActPack's current",
          106.0, "°C", ("abs", 5.0), "Sec. III-A, Fig. 5", "paper's inputs",
          condition=(("current_a", 8.5), ("duration_s", 3600.0))),
    Claim("rms_eq12_4hz", "rms_eq12", "RMS error of eq. 12 (motor side)", 53.0, "mN·m", ("rel", 0.25),
          "Sec. III-B, Fig. 6", "simulator", frequency_hz=4.0),
    Claim("rms_eq13_4hz", "rms_eq13", "RMS error of eq. 13 (spring side)", 39.0, "mN·m", ("rel", 0.25),
          "Sec. III-B, Fig. 6", "simulator", frequency_hz=4.0),
    Claim("rms_eq12_1hz", "rms_eq12", "RMS error of eq. 12 (motor side)", 16.0, "mN·m", ("rel", 0.25),
          "Sec. III-B, Fig. 6", "simulator", frequency_hz=1.0),
    Claim("rms_eq13_1hz", "rms_eq13", "RMS error of eq. 13 (spring side)", 10.5, "mN·m", ("rel", 0.25),
          "Sec. III-B, Fig. 6", "simulator", frequency_hz=1.0),
    Claim("coulomb", "coulomb", "identified Coulomb friction µt", 0.036, "N·m", ("abs", 0.002), "Table I",
          "own inputs"),
    Claim("viscous", "viscous", "identified viscous friction b", 3.61, "mN·m·s/rad", ("abs", 0.4), "Table I",
          "own inputs"),
    Claim("fig7_convex", "fig7_convex", "measured energy convex in compliance", True, "", ("equal", None),
          "Sec. III-C, Fig. 7", "method"),
    Claim("fig7_minimum", "fig7_minimum", "eq. 9 optimum between the neighbours of the least-energy stack", True,
          "", ("equal", None), "Sec. III-C, Fig. 7", "method"),
    Claim("sweep_minimum", "sweep_minimum",
          "least measured energy at the eq. 9 optimum (virtual springs, simulated bench only): offset", 0.0,
          "mrad/(N·m)", ("half step", None), "Sec. III-C (\"matching our measurements\")", "method"),
)


def claims_table() -> pd.DataFrame:
    """``CLAIMS`` as a frame (one row per claim: value, unit, tolerance, where, what it tests, computed by)."""
    rows = []
    for c in CLAIMS:
        tol = _tolerance_text(c)
        rows.append({"claim": c.text + (f" at {c.frequency_hz:g} Hz" if c.frequency_hz else ""),
                     "paper": _show(c.value), "unit": c.unit, "tolerance": tol, "where": c.where, "tests": c.tests,
                     "computed by": f"claims._ours_{c.kind}"})
    return pd.DataFrame(rows)


def _tolerance_text(c: Claim) -> str:
    kind, d = c.tolerance
    if kind == "abs":
        return f"± {d:g} {c.unit}"
    if kind == "rel":
        return f"± {100 * d:g} %"
    return {"max": "below (upper bound)", "equal": "same answer", "half step": "± half the sweep step"}[kind]


def paper_value(key: str):
    """The paper's value of claim ``key``.

    Parameters
    ----------
    key : str
        A ``Claim.key``.
    """
    return get_claim(key).value


def get_claim(key: str) -> Claim:
    """The claim ``key`` of ``CLAIMS``.

    Parameters
    ----------
    key : str
        A ``Claim.key``.
    """
    for c in CLAIMS:
        if c.key == key:
            return c
    raise KeyError(f"no claim {key!r}; claims: {[c.key for c in CLAIMS]}")


def verdict(claim: Claim, ours, step: float | None = None) -> str:
    """``reproduced`` when ours is within the claim's tolerance of the paper's value, else ``not reproduced``.

    Parameters
    ----------
    claim : Claim
        The claim.
    ours : float or bool or None
        Our value (None or NaN: ``not computable``).
    step : float, optional
        The sweep step, for a ``"half step"`` tolerance.
    """
    if ours is None or (isinstance(ours, float) and math.isnan(ours)):
        return VERDICTS[2]
    kind, d = claim.tolerance
    p = claim.value
    ok = {"abs": lambda: abs(ours - p) <= d + 1e-12,
          "rel": lambda: abs(ours - p) <= d * abs(p),
          "max": lambda: ours < p,
          "equal": lambda: bool(ours) == bool(p),
          "half step": lambda: abs(ours - p) <= step / 2 + 1e-9}[kind]()
    return VERDICTS[0] if ok else VERDICTS[1]


@dataclass
class Evidence:
    """Everything the claims are computed from, computed once (see :func:`evidence`).

    ``optima``, ``thermal``, ``hour``, ``friction``, ``figure7``, ``shape`` and ``sweep`` are the results
    of :mod:`~seadesign.book.reproduction`'s functions (``sweep`` None without a simulator);
    ``actuator``, ``thermal_params``, ``compliances``, ``synthetic``, ``sensor_noise`` and ``truth``
    (the simulator's parameters from the manifest) are the inputs.
    """

    optima: pd.DataFrame
    thermal: dict
    hour: dict
    friction: dict
    figure7: pd.DataFrame
    shape: pd.DataFrame
    sweep: pd.DataFrame | None
    actuator: object
    thermal_params: object
    compliances: dict
    synthetic: bool
    sensor_noise: dict
    truth: dict


def evidence(setup, actuator, thermal, sweep: pd.DataFrame | None = None) -> Evidence:
    """Compute what the claims need from a chapter's :class:`~seadesign.book.pages.BookSetup`.

    Parameters
    ----------
    setup : BookSetup
        From :func:`~seadesign.book.pages.book_setup` (bench, compliances, manifest).
    actuator : ActuatorParams
        Motor and transmission parameters (Table I).
    thermal : ThermalParams
        Thermal network of the winding (Table I, eq. 6).
    sweep : DataFrame, optional
        Chapter 5's virtual-spring sweep (:func:`~seadesign.book.reproduction.virtual_sweep`); None: no sweep row.
    """
    bench = setup.bench
    hour = dict(get_claim("hour_temperature").condition)
    opt = _r.optimal_compliances(bench, actuator)
    fig7 = _r.figure7_table(bench, actuator, setup.compliances)
    return Evidence(
        optima=opt, thermal=_r.thermal_check(bench, actuator, thermal),
        hour=_r.hour_at_current(actuator, thermal, hour["current_a"], hour["duration_s"],
                                target_c=paper_value("hour_temperature")),
        friction=_r.friction_check(bench, actuator), figure7=fig7, shape=_r.figure7_shape(fig7, opt), sweep=sweep,
        actuator=actuator, thermal_params=thermal, compliances=setup.compliances, synthetic=setup.synthetic,
        sensor_noise=setup.sensor_noise(), truth=setup.manifest.get("config", {}).get("truth", {}))


# ---- ours, per kind: each returns a list of (frequency or None, ours, explanation) ------------------------------

def _ours_optimal_compliance(ev: Evidence, c: Claim):
    out = []
    for f, g in ev.optima.groupby("frequency_hz"):
        ours = g["optimum_measured_mrad_per_nm"]
        ref = g["optimum_reference_mrad_per_nm"].iloc[0]
        ratio = g["amplitude_ratio_mrad_per_nm"].mean()
        commanded = float(g["reference_position_amplitude_rad"].mean())
        short = 100 * (1 - g["position_amplitude_rad"].mean() / commanded)
        out.append((f, float(ours.mean()),
                    f"eq. 9 on the commanded eq. 11 gives {ref:.2f}; on the logs the optimum follows the measured "
                    f"amplitude ratio A_q/A_τ = {ratio:.2f} (trials {ours.min():.2f}–{ours.max():.2f}): the load "
                    f"loop leaves the position {short:.1f} % short of the commanded {commanded:.3g} rad. The "
                    f"paper's value implies a measured ratio {100 * (c.value / ref - 1):.1f} % above the "
                    "commanded one."))
    return out


def winding_rise_at(current_a: float, duration_s: float, actuator, thermal) -> float:
    """Winding temperature rise [K] after ``duration_s`` at a constant ``current_a`` (eq. 6, Table I network).

    Parameters
    ----------
    current_a : float
        Constant RMS current [A].
    duration_s : float
        Duration [s].
    actuator : ActuatorParams
        Motor and transmission.
    thermal : ThermalParams
        Thermal network of the winding.
    """
    from ..thermal import winding_temperature_constant_current

    return float(winding_temperature_constant_current(current_a, duration_s, actuator, thermal, n_points=2).max_rise_k)


def winding_rise_table(current_a: float, actuator, thermal, durations_s=(10.0, 600.0, 1200.0, 3600.0)) -> dict:
    """The winding rise at ``current_a`` after each duration, the steady rise and when a 2 K rise is reached.

    Parameters
    ----------
    current_a : float
        Constant RMS current [A].
    actuator : ActuatorParams
        Motor and transmission.
    thermal : ThermalParams
        Thermal network of the winding.
    durations_s : sequence of float
        Durations to evaluate [s].

    Returns
    -------
    dict
        ``rise_k`` ({duration [s]: rise [K]}), ``steady_k`` (steady rise [K]) and ``time_to_2k_s``
        (the time at which the rise reaches 2 K [s]; inf if it never does).
    """
    from ..thermal import steady_state_temperature

    rises = {float(d): winding_rise_at(current_a, d, actuator, thermal) for d in durations_s}
    steady = steady_state_temperature(current_a, actuator, thermal)[0] - thermal.ambient_temperature_c
    t2 = math.inf
    if steady > 2.0:
        lo, hi = 0.0, 10.0
        while winding_rise_at(current_a, hi, actuator, thermal) < 2.0:
            lo, hi = hi, 2 * hi
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if winding_rise_at(current_a, mid, actuator, thermal) < 2.0 else (lo, mid)
        t2 = hi
    return {"rise_k": rises, "steady_k": float(steady), "time_to_2k_s": t2}


def _ours_winding_change(ev: Evidence, c: Claim):
    per = ev.thermal["per_trial"]
    cond = dict(c.condition)
    i, d = cond["current_a"], cond["duration_s"]
    w = winding_rise_table(i, ev.actuator, ev.thermal_params, (10.0, d, 1200.0))
    r = w["rise_k"]
    reach = (f"it reaches 2 K after {w['time_to_2k_s'] / 60:.0f} min and {w['steady_k']:.2f} K at steady state, so "
             f"the claim holds for experiments shorter than {w['time_to_2k_s'] / 60:.0f} min at this current"
             if math.isfinite(w["time_to_2k_s"]) else f"the steady rise is {w['steady_k']:.2f} K")
    return [(None, r[d],
             f"eq. 6 with Table I's network at {i:g} A RMS for {d / 60:g} min (the paper gives neither the length "
             f"of its experiments nor their current traces; {d / 60:g} min is our assumption): {1e3 * r[10.0]:.0f} mK "
             f"after 10 s, {r[1200.0]:.2f} K after 20 min; {reach}. The simulated trials (at most "
             f"{per.duration_s.max():.1f} s each) warm the winding by only {1e3 * per['max_change_k'].max():.0f} mK, "
             "a check that cannot fail")]


def _ours_rms_current(ev: Evidence, c: Claim):
    per = ev.thermal["per_trial"]
    f, n, _ = ev.thermal["hottest"]
    model = _r.predicted_rms_current(ev.actuator, f, ev.compliances[int(n)])
    return [(None, float(per["rms_current_a"].max()),
             f"hottest trial: {f:g} Hz, {int(n)} springs; eq. 1 with Table I predicts {model:.2f} A for it, so the "
             f"paper's value needs a further {math.sqrt(max(c.value**2 - model**2, 0)):.2f} A RMS that Table I's "
             "model does not contain")]


def _ours_hour_temperature(ev: Evidence, c: Claim):
    h = ev.hour
    cond = dict(c.condition)
    return [(None, float(h["final_c"]),
             f"eq. 6 with Table I at {cond['current_a']:g} A for {cond['duration_s'] / 60:g} min, "
             f"T_a = {ev.thermal_params.ambient_temperature_c:g} °C; without the copper coefficient "
             f"{h['final_without_copper_coefficient_c']:.1f} °C. The paper's value needs "
             f"{h['current_for_target_a']:.2f} A, or an ambient of {h['ambient_for_target_c']:.1f} °C, or "
             f"R_m = {1e3 * h['resistance_for_target_ohm']:.0f} mΩ; R_m/2 gives {h['final_per_phase_resistance_c']:.1f} °C, "
             f"0.75 R_m {h['final_three_phase_power_c']:.1f} °C")]


def _ours_rms(ev: Evidence, c: Claim, eq: str):
    rms = ev.friction["rms"].set_index("frequency_hz")
    f = c.frequency_hz
    if f not in rms.index:
        return [(f, float("nan"), f"no trials at {f:g} Hz in the data; frequencies: {list(rms.index)}")]
    ours = float(rms.loc[f, f"rms_eq{eq}_mnm"])
    sig_t = 1e3 * ev.sensor_noise.get("torque_sensor_noise_nm", 0.0)
    sig_i = 1e3 * ev.sensor_noise.get("current_noise_a", 0.0) * ev.actuator.torque_constant_nm_per_a
    floor = math.hypot(sig_t, sig_i) if eq == "12" else sig_t
    model = math.sqrt(max(ours**2 - floor**2, 0.0))
    extra = math.sqrt(max(c.value**2 - ours**2, 0.0))
    return [(f, ours, f"{floor:.1f} mN·m of simulated sensor noise ⊕ {model:.1f} mN·m of model error; the paper's "
                      f"value needs a further {extra:.1f} mN·m (RMS, independent)")]


def _ours_rms_eq12(ev, c):
    return _ours_rms(ev, c, "12")


def _ours_rms_eq13(ev, c):
    return _ours_rms(ev, c, "13")


def _ours_coulomb(ev: Evidence, c: Claim):
    fit = ev.friction["fit"]
    truth = ev.truth.get("coulomb_kinetic_nm")
    note = f"least squares on eq. 13, ± {fit.coulomb_std_nm:.4f} (1σ)"
    if truth is not None:
        note += (f". The simulated bench's friction was set from Table I (kinetic {truth:g} N·m, manifest), so this "
                 "recovers the simulator's own input: it tests the identification (least squares on eq. 13 through "
                 "noise, stiction and unmodelled inertia), not whether Table I describes the paper's hardware")
    return [(None, float(fit.coulomb_nm), note)]


def _ours_viscous(ev: Evidence, c: Claim):
    fit = ev.friction["fit"]
    tr = ev.truth.get("transmission_viscous_nm_s_per_rad")
    note = "least squares on eq. 13 (the transmission's share; Table I lumps motor and transmission)"
    if tr is not None:
        note += (f"; simulated transmission {1e3 * tr:.2f}, motor "
                 f"{1e3 * ev.truth.get('motor_viscous_nm_s_per_rad', float('nan')):.2f} mN·m·s/rad (manifest), set "
                 "from Table I: the row recovers the simulator's own input (it tests the identification, not the "
                 "hardware)")
    return [(None, 1e3 * float(fit.viscous_nm_s_per_rad), note)]


def _ours_fig7_convex(ev: Evidence, c: Claim):
    return [(s.frequency_hz, bool(s.measured_curve_convex),
             f"mean per-cycle electrical energy over the {ev.figure7.stack_springs.nunique()} stacks; eq. 9 and the "
             f"electrical energy differ by {s.mean_abs_error_pct:.0f} % on average")
            for s in ev.shape.itertuples()]


def _ours_fig7_minimum(ev: Evidence, c: Claim):
    return [(s.frequency_hz, bool(s.optimum_between_neighbours),
             f"least energy at the {s.best_stack_mrad_per_nm:.2f} stack; eq. 9 optimum {s.optimum_mrad_per_nm:.2f}")
            for s in ev.shape.itertuples()]


def _ours_sweep_minimum(ev: Evidence, c: Claim):
    sw = ev.sweep
    if sw is None:
        return [(None, float("nan"), "needs the simulated bench (virtual springs)")]
    s = _r.sweep_summary(sw)
    return [(s["frequency_hz"], s["offset_mrad_per_nm"],
             f"{len(sw)} virtual springs {s['step_mrad_per_nm']:.2f} apart: least energy at "
             f"{s['best_mrad_per_nm']:.2f}, eq. 9 optimum {s['predicted_mrad_per_nm']:.2f}; near it eq. 9 is "
             f"{s['error_at_optimum_pct']:+.0f} % off the electrical energy")]


def _show(v, digits=None):
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.{digits}f}" if digits is not None else f"{v:g}"


def _digits(c: Claim) -> int:
    kind, d = c.tolerance
    if kind == "abs":
        return max(0, -int(math.floor(math.log10(d))) + 1)
    if kind in ("max", "half step"):
        return 3 if kind == "max" else 2
    text = f"{c.value:g}"
    return len(text.split(".")[1]) + 1 if "." in text else 1


def scorecard(ev: Evidence) -> pd.DataFrame:
    """Every claim of ``CLAIMS`` evaluated on the evidence: paper, ours, verdict (from the tolerance), why.

    One row per claim and, for a claim about every frequency, per frequency of the data.

    Parameters
    ----------
    ev : Evidence
        From :func:`evidence`.

    Returns
    -------
    DataFrame
        Columns ``claim``, ``where``, ``tests``, ``paper``, ``ours``, ``unit``, ``tolerance``, ``verdict``,
        ``explanation``; ``ours`` as text rounded to one digit beyond the tolerance.
    """
    step = None
    if ev.sweep is not None:
        step = _r.sweep_summary(ev.sweep)["step_mrad_per_nm"]
    rows = []
    for c in CLAIMS:
        for f, ours, why in globals()[f"_ours_{c.kind}"](ev, c):
            name = c.text + (f" at {f:g} Hz" if f is not None else "")
            rows.append({"claim": name, "where": c.where, "tests": c.tests, "paper": _show(c.value),
                         "ours": _show(ours, None if isinstance(ours, bool) else _digits(c)), "unit": c.unit,
                         "tolerance": _tolerance_text(c),
                         "verdict": verdict(c, ours, step), "explanation": why})
    out = pd.DataFrame(rows)
    out.insert(3, "data", "synthetic bench" if ev.synthetic else "bench")
    return out
