"""Design studies on the gait atlas (Chapter 6): one spring for a mix of activities, and robustness.

* :func:`activity_mix` — one spring for a weighted mix of activities, every
  activity's constraints enforced, the cost of the compromise on each activity
  and the cross-feasibility of the single-activity optima;
* :func:`variation_study` — body mass over a range and cadence (time scaling),
  spring and motor tolerances: robust against nominal design, with Monte Carlo
  violation rates.

Both are re-exported by :mod:`seadesign.atlas`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from . import tasks as _tasks
from ._atlas_checks import _check_limits, _check_mapping, _check_records, _check_traj, short_conflicts
from ._checks import as_int, as_nonnegative, as_positive
from .design import InfeasibleDesignError, Task, design_spring
from .energy import energy_convex, energy_exact
from .parameters import ActuatorParams
from .trajectories import LoadTrajectory

__all__ = ["MAX_DRAWS", "activity_mix", "variation_study"]

#: Most Monte Carlo draws :func:`variation_study` runs (each draw keeps a few floats per design).
MAX_DRAWS = 10**7


def _pair_feasibility(alpha: float, traj: LoadTrajectory, actuator: ActuatorParams, limits: dict,
                      model: str = "convex") -> str:
    """"ok" if compliance ``alpha`` meets ``limits`` on ``traj`` (as ``model`` states them), else the violated ones."""
    try:
        design_spring(traj, actuator, min_compliance_rad_per_nm=alpha * (1 - 1e-9),
                      max_compliance_rad_per_nm=max(alpha * (1 + 1e-9), 1e-15), model=model, **limits)
    except InfeasibleDesignError as exc:
        return short_conflicts(c for c in exc.conflicts if c not in ("min_compliance_rad_per_nm",
                                                                      "max_compliance_rad_per_nm")) or "violated"
    return "ok"


def activity_mix(loads: dict, weights: dict, actuator: ActuatorParams, limits: dict, model: str = "true") -> dict:
    """One linear spring for a weighted mix of activities, every activity's constraints enforced.

    Parameters
    ----------
    loads : dict
        ``{name: LoadTrajectory}`` (one joint).
    weights : dict
        ``{name: weight}`` (e.g. share of the day's cycles); same names as ``loads``.
    actuator : ActuatorParams
        At the gear ratio of the design.
    limits : dict
        Constraints.
    model : {"true", "convex"}, default "true"
        ``"true"``: eq. 8 with every limit met with friction kept; ``"convex"``: the paper's
        stand-in (eq. 9, limits with friction neglected).

    Returns
    -------
    dict
        ``design`` (the mix's :class:`~seadesign.design.SpringDesign`, or
        None with ``conflicts`` when infeasible), ``costs``: one row per
        activity with its own optimum's compliance and energy, the mix's
        energy on it and the extra energy of the compromise [J per cycle] (the model's energy:
        eq. 8 or eq. 9); ``cross``: whether each single-activity optimum (rows) meets the
        constraints of each activity (columns), as the model states them: "ok" or the violated
        limits.
    """
    _check_mapping("loads", loads)
    if not isinstance(weights, dict):
        raise TypeError(f"weights must be a dict {{activity: weight}}, got {weights!r:.80}")
    _check_records(actuator)
    _check_limits(limits)
    names = list(loads)
    if set(weights) != set(names):
        raise ValueError(f"weights must name the same activities as loads: {sorted(names)}, got {sorted(weights)}")
    w = {k: as_nonnegative(f"weights[{k!r}]", weights[k]) for k in names}
    if sum(w.values()) <= 0:
        raise ValueError("weights must not all be zero")
    if model not in ("true", "convex"):
        raise ValueError(f"model must be 'true' or 'convex', got {model!r}")
    energy = energy_exact if model == "true" else energy_convex
    own = {}
    for k in names:
        try:
            own[k] = design_spring(loads[k], actuator, model=model, **limits)
        except InfeasibleDesignError as exc:
            own[k] = exc
    try:
        mix = design_spring([Task(loads[k], w[k], name=k) for k in names], actuator, model=model, **limits)
        conflicts = ""
    except InfeasibleDesignError as exc:
        mix, conflicts = None, short_conflicts(exc.conflicts)
    rows = []
    for k in names:
        o = own[k]
        row = {"activity": k, "weight": w[k]}
        if isinstance(o, InfeasibleDesignError):
            row.update(own_mrad_per_nm=math.nan, own_j=math.nan)
        else:
            row.update(own_mrad_per_nm=1e3 * o.spring.compliance_rad_per_nm,
                       own_j=o.energy_exact_j if model == "true" else o.energy_convex_j)
        if mix is not None:
            e = energy(loads[k], actuator, mix.spring)
            row.update(mix_j=e, extra_j=e - row["own_j"])
        rows.append(row)
    cross = pd.DataFrame(index=[f"{k} only" for k in names], columns=names, dtype=object)
    for k in names:
        for j in names:
            o = own[k]
            cross.loc[f"{k} only", j] = ("infeasible alone" if isinstance(o, InfeasibleDesignError)
                                         else _pair_feasibility(o.spring.compliance_rad_per_nm, loads[j], actuator, limits,
                                                                model))
    return {"design": mix, "conflicts": conflicts, "costs": pd.DataFrame(rows), "cross": cross}


def variation_study(traj_per_kg: LoadTrajectory, actuator: ActuatorParams, limits: dict, body_mass_kg: float = 70.0,
                    body_mass_range_kg=(50.0, 110.0), cadence_tolerance: float = 0.15, spring_tolerance: float = 0.10,
                    motor_tolerance: float = 0.05, draws: int = 10000, seed: int = 0) -> dict:
    """Robust against nominal design under body mass, cadence, spring and motor variation.

    The nominal design is the optimum at ``body_mass_kg`` and nominal cadence.
    The robust design (:func:`seadesign.tasks.robust_design`, expected energy)
    meets every limit at every vertex of the box: body mass at both ends of
    ``body_mass_range_kg``, the cycle time scaled by ``1 ± cadence_tolerance``,
    compliance ``1 ± spring_tolerance``, :math:`k_t` and :math:`R_m`
    ``1 ± motor_tolerance``. Both are then checked by
    :func:`seadesign.tasks.monte_carlo` with the same box sampled uniformly
    (its voltage check keeps Coulomb friction, which the convex voltage
    constraint neglects).

    Parameters
    ----------
    traj_per_kg : LoadTrajectory
        The task for a body mass of 1 kg (torques in N·m/kg).
    actuator : ActuatorParams
        At the gear ratio of the design.
    limits : dict
        Constraints (:func:`~seadesign.atlas.paper_limits`).
    body_mass_kg : float, default 70
        Nominal body mass [kg].
    body_mass_range_kg : (float, float), default (50, 110)
        Range of body masses [kg].
    cadence_tolerance, spring_tolerance, motor_tolerance : float
        Relative half-widths (±).
    draws, seed : int
        Monte Carlo draws (1 … ``MAX_DRAWS``) and seed (≥ 0).

    Returns
    -------
    dict
        ``table`` (one row per design: compliance, nominal energy, Monte
        Carlo violation rate overall and per limit [%], mean and 95th
        percentile energy [J]), ``nominal`` and ``robust`` designs (``robust``
        None with ``robust_conflicts`` when the box is infeasible), and the
        Monte Carlo results ``mc_nominal``, ``mc_robust``.
    """
    _check_traj("traj_per_kg", traj_per_kg)
    _check_records(actuator)
    _check_limits(limits)
    m = as_positive("body_mass_kg", body_mass_kg)
    if not (isinstance(body_mass_range_kg, (tuple, list)) and len(body_mass_range_kg) == 2):
        raise TypeError(f"body_mass_range_kg must be a (lightest, heaviest) pair [kg], got {body_mass_range_kg!r}")
    lo, hi = (as_positive("body_mass_range_kg", v) for v in body_mass_range_kg)
    if not lo < hi:
        raise ValueError(f"body_mass_range_kg must be increasing, got {body_mass_range_kg!r}")
    for name, tol in (("cadence_tolerance", cadence_tolerance), ("spring_tolerance", spring_tolerance),
                      ("motor_tolerance", motor_tolerance)):
        if not as_nonnegative(name, tol) < 1.0:
            raise ValueError(f"{name} must be below 1 (a relative half-width), got {tol!r}")
    if as_int("draws", draws, minimum=1) > MAX_DRAWS:
        raise ValueError(f"draws={draws} is above MAX_DRAWS={MAX_DRAWS:g}")
    as_int("seed", seed, minimum=0)
    mid = 0.5 * (lo + hi)
    centre = traj_per_kg.scaled(torque_scale=mid)
    nominal_traj = traj_per_kg.scaled(torque_scale=m)
    unc = dict(spring_tolerance=spring_tolerance, torque_scale_tolerance=(hi - lo) / (hi + lo),
               speed_tolerance=cadence_tolerance, motor_tolerance=motor_tolerance)
    nominal = design_spring(nominal_traj, actuator, **limits)
    try:
        robust, robust_conflicts = _tasks.robust_design(centre, actuator, "expected", **unc, **limits), ""
    except InfeasibleDesignError as exc:
        robust, robust_conflicts = None, short_conflicts(exc.conflicts)
    mc_kw = dict(draws=draws, seed=seed, max_velocity_rad_per_s=actuator.max_velocity_rad_per_s,
                 max_elongation_rad=limits.get("max_elongation_rad"), max_voltage_v=actuator.voltage_v, **unc)
    rows, mcs = [], {}
    for label, d in (("nominal", nominal), ("robust", robust)):
        if d is None:
            continue
        mc = _tasks.monte_carlo(d.spring, centre, actuator, **mc_kw)
        mcs[label] = mc
        rows.append({"design": label, "compliance_mrad_per_nm": 1e3 * d.spring.compliance_rad_per_nm,
                     "energy_nominal_j": energy_convex(nominal_traj, actuator, d.spring),
                     "violation_pct": 100 * mc.violation_rate,
                     **{f"{k}_violation_pct": 100 * float(v.mean()) for k, v in mc.violations.items()},
                     "energy_mean_j": float(mc.energy_j.mean()),
                     "energy_p95_j": float(np.percentile(mc.energy_j, 95))})
    return {"table": pd.DataFrame(rows), "nominal": nominal, "robust": robust, "robust_conflicts": robust_conflicts,
            "mc_nominal": mcs.get("nominal"), "mc_robust": mcs.get("robust"), "uncertainty": unc}


