r"""Co-selection of motor, gearbox and series spring over every compatible pair of real catalogues.

For each compatible motor × gearbox pair of :mod:`seadesign.catalogue`, :func:`select_drives`
finds the optimal *linear* series spring — the paper's eq. 9 summed over the activities with
their weights — under the pair's limits, all pairs at once, and ranks them.

The pair as an actuator
    Gear ratio :math:`r` and constant efficiency :math:`\eta` of the gearbox; motor-side inertia
    :math:`J = J_{rotor} + J_{gearbox,in}`; viscous friction the motor's (published, or
    :math:`k_t I_{nl}/\omega_{nl}`); Coulomb friction the motor's published value (0 where none)
    plus the caller's ``coulomb_friction_nm``; :math:`k_t` and the model resistance of the record's
    convention. Actuator mass = motor + gearbox; reflected inertia :math:`r^2 J`.

Limits (each from the records; friction neglected in them, as :func:`~seadesign.design.design_spring` states them)
    * ``velocity``: peak motor speed (eq. 7) ≤ the motor's maximum (else no-load) speed;
    * ``voltage``: peak supply voltage (eq. 5) ≤ the motor's nominal voltage;
    * ``torque``: peak motor torque (eq. 1) ≤ the motor's intermittent torque, where published;
    * ``rms_current``: RMS current of each activity ≤ the motor's rated current, and, with
      ``max_winding_temperature_c``, ≤ the current whose steady winding temperature (eq. 6,
      :func:`seadesign.thermal.steady_state_temperature`, Rth1 + Rth2 only) is that maximum;
    * ``gearbox``: RMS load torque ≤ the gearbox's continuous output torque and peak load torque
      ≤ its intermittent output torque (no spring changes them: a pruning filter);
    * ``elongation``: :math:`|\alpha\tau_l| \le` ``max_elongation_rad``.

    Every limit holds on every activity.

How all pairs are solved at once
    Eqs. 7, 1 and 5 are linear in the load channels :math:`X = (\dot q_l, \ddot q_l, \tau_l,
    \dot\tau_l, \ddot\tau_l)` with coefficients that are products of the pair's constants, so eq. 9's
    smooth part is three quadratic forms of each activity's :math:`5\times5` Gram matrix
    :math:`XX^T` (:func:`seadesign.energy.eq9_quadratic_sums`), and the RMS limits are quadratic
    inequalities in :math:`\alpha` from the same matrix: :math:`O(1)` per pair. The Coulomb term's
    kinks :math:`z_i = \dot q_{l,i}/\dot\tau_{l,i}` do not depend on the pair (its constants only
    scale their weights), so they are sorted once and one set of prefix sums serves every pair
    (:func:`~seadesign.design.exact.argmin_sorted_batch`). Pairs that no spring can make feasible
    are pruned by bounds first: the gearbox ratings, the RMS current, and the RMS of the voltage
    and of the speed (a peak is at least the RMS, so :math:`\{\alpha: \mathrm{rms} \le B\}`
    contains the peak-feasible set). Only the peak limits of the survivors take :math:`O(n)` work,
    in chunks of pairs on two threads, and most of it on a few samples: the samples that set the
    ends of a pilot set of pairs' intervals (every sample) bound the intervals of all the others on
    fewer constraints, so they contain the feasible sets (an empty one proves a pair infeasible);
    each optimum over them is then checked on every sample, and the few pairs whose optimum breaks a
    limit elsewhere are solved again on every sample — the answer every sample gives, at a fraction
    of the work.

Gear efficiency
    Constant (the gearbox's rated efficiency times the output stage's) by default. With
    ``direction_dependent=True`` every stage — pruning, the batch optimum, the ranking and the
    true-model design — uses the direction-dependent model of
    :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`: in eq. 9 its Coulomb level
    :math:`\mu + c_l|\tau_{l,i}|/r` varies per sample, so the kinks carry two shared weight sets
    (:math:`|\dot\tau_{l,i}|` and :math:`|\tau_{l,i}\dot\tau_{l,i}|`), each scaled per pair — still one
    sort and prefix sums for every pair, and exactly the program ``design_spring`` solves for that actuator.

Checks
    Every feasible optimum is re-evaluated on every sample (peaks at the compliance found) and refused
    beyond ``FEASIBILITY_RTOL``; the top candidates and the Pareto points are designed again one by one
    with :func:`~seadesign.design.design_spring` and the same limits (eq. 9 must agree), and their eq. 8
    energy with friction (:attr:`~seadesign.design.SpringDesign.energy_exact_j`) and the limits with
    Coulomb friction kept (:func:`seadesign.model.motor_torque_nm`, ``motor_velocity``, voltage) are reported
    beside eq. 9; the ``top`` lowest-energy of them also get the true-model design.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .design.problem import as_tasks
from .design.report import FEASIBILITY_RTOL
from .pairs import PAIR_LIMITS, pair_arrays, solve_pairs

__all__ = ["select_drives", "DriveSelection", "pair_arrays", "solve_pairs", "pareto_mask", "PAIR_LIMITS",
           "drive_actuator", "drive_limits", "winding_after_duration", "THERMAL_BASES"]



def pareto_mask(cost_a, cost_b) -> np.ndarray:
    """True where no other point is at least as good in both costs and better in one (both minimised).

    Parameters
    ----------
    cost_a, cost_b : array_like of float
        Equal lengths; NaN is never on the front.

    Notes
    -----
    Sort by ``cost_a`` then ``cost_b``; a point is on the front when its ``cost_b`` is below every
    earlier point's (ties in both costs: all kept). :math:`O(n\\log n)`.
    """
    a, b = _costs("cost_a", cost_a), _costs("cost_b", cost_b)
    if a.shape != b.shape:
        raise ValueError(f"cost_a and cost_b must have the same length, got {a.size} and {b.size}")
    out = np.zeros(a.shape, dtype=bool)
    ok = np.flatnonzero(np.isfinite(a) & np.isfinite(b))
    order = ok[np.lexsort((b[ok], a[ok]))]
    best_b, best_a = math.inf, math.nan
    for i in order:
        if b[i] < best_b:
            out[i] = True
            best_b, best_a = b[i], a[i]
        elif b[i] == best_b and a[i] == best_a:
            out[i] = True  # an exact duplicate of a front point
    return out


def _costs(name, v) -> np.ndarray:
    if v is None or isinstance(v, (str, bytes)):
        raise TypeError(f"{name} must be an array of numbers, got {v!r}")
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of numbers, got {v!r}") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {a.shape}")
    return a


def drive_actuator(catalogue, motor_key: str, gearbox_key: str, *, coulomb_friction_nm: float = 0.0,
                   output_ratio: float = 1.0, output_efficiency: float = 1.0, direction_dependent: bool = False):
    """The :class:`~seadesign.parameters.ActuatorParams` of one pair, as :func:`select_drives` models it.

    Parameters
    ----------
    catalogue : Catalogue
    motor_key, gearbox_key : str
    coulomb_friction_nm : float, default 0
        Added to the motor's published Coulomb friction [N·m].
    output_ratio, output_efficiency : float, default 1
        As :func:`~seadesign.pairs.pair_arrays`.
    direction_dependent : bool, default False
        The gearbox efficiency as :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`
        ``(eta, direction_dependent=True)`` (η driving, 1/η back-driven) instead of a constant.
    """
    from .parameters import ActuatorParams

    p = pair_arrays(catalogue, [(motor_key, gearbox_key)], coulomb_friction_nm=coulomb_friction_nm,
                    output_ratio=output_ratio, output_efficiency=output_efficiency)
    g = {k: v[0] for k, v in p.items()}
    speed = g["max_speed_rad_per_s"] if math.isfinite(g["max_speed_rad_per_s"]) else 1e12
    act = ActuatorParams(torque_constant_nm_per_a=float(g["torque_constant_nm_per_a"]),
                         resistance_ohm=float(g["resistance_ohm"]), inertia_kg_m2=float(g["inertia_kg_m2"]),
                         viscous_nm_s_per_rad=float(g["viscous_nm_s_per_rad"]), coulomb_nm=float(g["coulomb_nm"]),
                         gear_ratio=float(g["gear_ratio"]), max_velocity_rad_per_s=float(speed),
                         continuous_torque_nm=float(g["torque_constant_nm_per_a"] * g["continuous_current_a"]),
                         voltage_v=float(g["voltage_v"]))
    return act.with_gear_efficiency(float(g["efficiency"]), direction_dependent)


def drive_limits(catalogue, motor_key: str, gearbox_key: str, *, limits=PAIR_LIMITS, max_elongation_rad=None,
                 rms_current_limit_a=None) -> dict:
    """The :func:`~seadesign.design.design_spring` keywords of the limits :func:`select_drives` applies to one pair.

    Parameters
    ----------
    catalogue : Catalogue
    motor_key, gearbox_key : str
    limits : sequence of str
        As :func:`select_drives`.
    max_elongation_rad : float, optional
        [rad].
    rms_current_limit_a : float, optional
        The RMS current bound (default the motor's rated current) [A].
    """
    m = catalogue.motors[motor_key]
    kw = {}
    if "velocity" in limits and math.isfinite(m.speed_limit_rad_per_s):
        kw["max_velocity_rad_per_s"] = m.speed_limit_rad_per_s
    if "voltage" in limits:
        kw["max_voltage_v"] = m.nominal_voltage_v
    if "torque" in limits and math.isfinite(m.max_torque_nm):
        kw["max_torque_nm"] = m.max_torque_nm
    i = m.continuous_current_a if rms_current_limit_a is None else rms_current_limit_a
    if "rms_current" in limits and math.isfinite(i):
        kw["max_rms_current_a"] = float(i)
    if "elongation" in limits and max_elongation_rad is not None:
        kw["max_elongation_rad"] = max_elongation_rad
    return kw


#: What a temperature after a duration of :func:`winding_after_duration` rests on (the ``basis`` it returns).
THERMAL_BASES = {
    "published": "eq. 6 with the published thermal time constants of {file}",
    "bound": "at most the steady temperature (eq. 6, Rth1 + Rth2): no thermal capacitance published",
    "none": "no thermal data published (neither Rth1 nor Rth2)",
}


def winding_after_duration(motor, actuator, rms_current_a: float, duration_s: float, *,
                           ambient_temperature_c: float = 25.0, sourced=None) -> tuple:
    r"""The winding temperature after ``duration_s`` at a constant RMS current, and what it rests on.

    Parameters
    ----------
    motor : CatalogueMotor
        The catalogue record (its thermal resistances; :mod:`seadesign.catalogue`).
    actuator : ActuatorParams
        Its ``resistance_ohm`` is the winding's model resistance at ambient [Ω].
    rms_current_a : float
        RMS winding current [A].
    duration_s : float
        Duration from ambient [s].
    ambient_temperature_c : float, default 25
        [°C].
    sourced : dict, optional
        Hand-sourced records (``name -> Motor``, :func:`seadesign.motors.load_catalogue`): one of the same
        manufacturer and part number with published thermal time constants gives the capacitances.

    Returns
    -------
    tuple
        ``(temperature [°C], basis)``, the basis one of :data:`THERMAL_BASES` in words: with a sourced
        record, eq. 6 integrated over ``duration_s`` on its thermal network
        (:func:`seadesign.actuator.hour_winding_temperature_c`); without capacitances, the steady
        temperature of eq. 6 as an **upper bound** (flagged so in the basis); NaN without thermal resistances;
        ``inf`` past thermal runaway (no steady state).

    Notes
    -----
    MGDB publishes Rth1 and Rth2 but no thermal capacitances, and no time constants. From ambient, eq. 6
    at a constant current is :math:`\dot x = Ax + b` with :math:`A` Metzler (non-negative off-diagonal:
    heat flows from the hotter node) and :math:`b \ge 0`, so :math:`\dot x(t) = e^{At}b \ge 0`
    (:math:`e^{At}` is non-negative for a Metzler :math:`A`): the rise is monotone, and below the steady
    state :math:`-A^{-1}b` at every time, whatever the capacitances are. The bound is reached after a few
    motor time constants (maxon's are 265–1180 s for the records of ``data/motors/``).
    """
    from .actuator import hour_winding_temperature_c

    rms_current_a = float(rms_current_a)
    if not (math.isfinite(rms_current_a) and rms_current_a >= 0):
        raise ValueError(f"rms_current_a must be a non-negative current [A], got {rms_current_a!r}")
    if not (isinstance(duration_s, (int, float)) and math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"duration_s must be a positive duration [s], got {duration_s!r}")
    maker = motor.manufacturer.split()[0].lower()
    for name, rec in (sourced or {}).items():
        if (rec.part_number == motor.part_id and (rec.manufacturer or "").split()[0].lower() == maker
                and rec.thermal_time_constant_winding_s is not None and rec.thermal_time_constant_motor_s is not None):
            t = hour_winding_temperature_c(rec, actuator, rms_current_a, duration_s, ambient_temperature_c)
            return t, THERMAL_BASES["published"].format(file=f"data/motors/{name}.yaml")
    rth = motor.thermal_resistance_k_per_w
    if not math.isfinite(rth):
        return math.nan, THERMAL_BASES["none"]
    from .pairs import COPPER_COEFFICIENT_PER_K as alpha

    g = rms_current_a ** 2 * actuator.resistance_ohm * rth
    if g * alpha >= 1:
        return math.inf, "thermal runaway: eq. 6 has no steady state at this current"
    return ambient_temperature_c + g / (1 - alpha * g), THERMAL_BASES["bound"]


@dataclass(frozen=True)
class DriveSelection:
    """The result of :func:`select_drives`.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per pair searched: ``motor``, ``gearbox``, ``manufacturer``, ``motor_type``, ``gear_ratio``,
        ``efficiency``, ``mass_kg`` (motor + gearbox), ``reflected_inertia_kg_m2`` (:math:`r^2J`), ``feasible``,
        ``reason`` (why not: pruned by a filter, a bound or the limits in conflict), ``binding`` (active limits),
        ``compliance_rad_per_nm``, ``energy_j`` (eq. 9, weighted mean per cycle), ``rms_current_a``,
        ``winding_steady_c`` (eq. 6 at steady state, Rth1 + Rth2, RMS current of the mix, friction neglected).
    best_per_motor : pandas.DataFrame
        The lowest-energy feasible pair of each motor.
    ranking : pandas.DataFrame
        The top candidates re-designed one by one with :func:`~seadesign.design.design_spring` (same limits),
        with eq. 9 and eq. 8 (friction kept) energies and the limits with Coulomb friction kept; and, where
        ``design_spring`` offers ``model="true"``, the exact eq. 8 design of the ``top`` lowest-energy rows
        (``true_*`` columns: its compliance, energy and binding limits, or the limits that friction makes
        infeasible; rows beyond the ``top`` say "not designed" in ``true_binding``). With ``thermal_duration_s``,
        ``rms_current_friction_a``, ``winding_after_c`` and ``winding_after_basis`` (:func:`winding_after_duration`).
    pareto_mass, pareto_inertia : pandas.DataFrame
        The feasible pairs on the fronts of energy against actuator mass and against reflected inertia.
    counts : dict
        Pairs listed, filtered, pruned (by reason), feasible.
    elapsed_s : dict
        Wall time of the stages [s].
    """

    table: object
    best_per_motor: object
    ranking: object
    pareto_mass: object
    pareto_inertia: object
    counts: dict
    elapsed_s: dict

    @property
    def winner(self):
        """The best row of ``ranking`` (lowest eq. 9 energy)."""
        if self.ranking.empty:
            raise ValueError("no pair is feasible")
        return self.ranking.iloc[0]


def select_drives(tasks, catalogue=None, *, weights=None, manufacturers=None, voltage_range_v=None,
                  max_mass_kg=None, motor_types=None, coulomb_friction_nm: float = 0.0, output_ratio: float = 1.0,
                  output_efficiency: float = 1.0, limits=PAIR_LIMITS,
                  max_elongation_rad=None, max_winding_temperature_c=None, ambient_temperature_c: float = 25.0,
                  allow_estimated_inertia: bool = True, top: int = 10, direction_dependent: bool = False,
                  nonlinear_segments: int | None = None, thermal_duration_s: float | None = None, thermal_motors=None,
                  progress: bool = True, n_threads: int = 2) -> DriveSelection:
    r"""Co-select motor, gearbox and linear series spring over every compatible pair of the catalogues.

    Parameters
    ----------
    tasks : LoadTrajectory, Task or sequence of them
        The activities (one cycle each), e.g. :func:`seadesign.data.gait <seadesign.gait_data.gait>`.
    catalogue : Catalogue, optional
        Default :func:`seadesign.catalogue.load_catalogue` (maxon and Faulhaber).
    weights : sequence of float, optional
        Activity weights (shares of cycles).
    manufacturers : sequence of str, optional
        Keep the pairs of these motor manufacturers (``"Maxon"``, ``"Faulhaber"``, ...).
    voltage_range_v : (float, float), optional
        Keep motors whose nominal voltage is in this range [V].
    max_mass_kg : float, optional
        Mass budget of motor + gearbox [kg].
    motor_types : sequence of str, optional
        ``"BLDC"``, ``"DC"``.
    coulomb_friction_nm : float, default 0
        Transmission Coulomb friction added to each motor's published one, motor side [N·m].
    output_ratio, output_efficiency : float, default 1
        A fixed stage between gearbox and joint (:func:`~seadesign.pairs.pair_arrays`), e.g. a belt.
    limits : sequence of str, default :data:`~seadesign.pairs.PAIR_LIMITS`
        Which limits apply (see the module docstring).
    max_elongation_rad : float, optional
        Series spring elongation limit [rad].
    max_winding_temperature_c : float, optional
        Steady winding temperature limit [°C] (MGDB publishes no maximum winding temperature).
    ambient_temperature_c : float, default 25
        [°C].
    allow_estimated_inertia : bool, default True
        Keep pairs whose inertia is estimated or not published (AK records, Faulhaber gearboxes
        without input inertia); their ``inertia_estimated`` column says so.
    top : int, default 10
        The best pair of each of the ``top`` best motors and every point of the Pareto fronts are re-designed
        with :func:`~seadesign.design.design_spring` for ``ranking``; the ``top`` of those with the lowest
        eq. 9 energy also get the true-model design (and the nonlinear one, with ``nonlinear_segments``).
    direction_dependent : bool, default False
        The gearbox efficiency :math:`\eta` direction-dependent in every stage — the batch search and its
        pruning, the ranking's re-design and the true-model design alike: :math:`\eta` when the motor drives
        the load, :math:`1/\eta` when the load back-drives it
        (:meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency` ``(η, True)``: eqs. 1 and 5 and
        the limits with :math:`\bar\eta = 2\eta/(1+\eta^2)`, eq. 9 with the Coulomb level
        :math:`c_l|\tau_l|/r` per sample, :math:`c_l = (1/\eta - \eta)/2`). Default: :math:`\eta` constant.
    nonlinear_segments : int, optional
        In ``ranking``, also the optimal nonlinear (piecewise-linear, eq. 10) series spring of that many
        torque segments for each of the ``top`` lowest-energy candidates, same limits
        (``energy_eq9_nonlinear_j``; NaN for the other rows of ``ranking``).
    thermal_duration_s : float, optional
        In ``ranking``, also the winding temperature after this long from ambient at the RMS current of the
        mix with Coulomb friction kept (``rms_current_friction_a``): ``winding_after_c`` and what it rests on,
        ``winding_after_basis`` (:func:`winding_after_duration`: published time constants, or the steady
        temperature as an upper bound where MGDB gives no capacitances) [s].
    thermal_motors : dict, optional
        Hand-sourced records for ``thermal_duration_s`` (default :func:`seadesign.motors.load_catalogue`).
    progress : bool, default True
        A tqdm bar.
    n_threads : int, default 2
        Threads for the per-sample work.

    Returns
    -------
    DriveSelection

    Notes
    -----
    The objective is :math:`\sum_k w_k E_{9,k}(\alpha)` (eq. 9 per cycle of activity :math:`k`); the
    tables show :math:`\sum_k w_k E_k/\sum_k w_k`.
    """
    import pandas as pd

    from ._checks import as_bool, as_int, as_nonnegative, as_positive
    from .catalogue import load_catalogue

    t0 = time.perf_counter()
    task_list = _tasks(tasks, weights)
    cat = load_catalogue() if catalogue is None else catalogue
    bad = set(limits) - set(PAIR_LIMITS) if not isinstance(limits, str) else {limits}
    if bad:
        raise ValueError(f"limits must be a subset of {PAIR_LIMITS}, got {sorted(bad)!r}")
    top = as_int("top", top, minimum=0)
    if nonlinear_segments is not None:
        nonlinear_segments = as_int("nonlinear_segments", nonlinear_segments, minimum=2)
    thermal = None
    if thermal_duration_s is not None:
        from .motors import load_catalogue as load_sourced

        thermal = (as_positive("thermal_duration_s", thermal_duration_s),
                   load_sourced() if thermal_motors is None else dict(thermal_motors))
    progress = as_bool("progress", progress)
    direction_dependent = as_bool("direction_dependent", direction_dependent)
    as_nonnegative("coulomb_friction_nm", coulomb_friction_nm)
    if max_elongation_rad is not None:
        as_positive("max_elongation_rad", max_elongation_rad)
    amb = float(ambient_temperature_c) if not isinstance(ambient_temperature_c, bool) else math.nan
    if not -273.15 < amb < 1000:
        raise ValueError(f"ambient_temperature_c must be a temperature in (-273.15, 1000) °C, got {ambient_temperature_c!r}")
    if max_winding_temperature_c is not None and not amb < float(max_winding_temperature_c) < 1000:
        raise ValueError(f"max_winding_temperature_c must be above the ambient and below 1000 °C, "
                         f"got {max_winding_temperature_c!r}")
    output_ratio = as_positive("output_ratio", output_ratio)
    output_efficiency = as_positive("output_efficiency", output_efficiency)
    if output_efficiency > 1:
        raise ValueError(f"output_efficiency must be in (0, 1], got {output_efficiency!r}")
    stage = {"output_ratio": output_ratio, "output_efficiency": output_efficiency}
    p = pair_arrays(cat, coulomb_friction_nm=coulomb_friction_nm, **stage)
    t_load = time.perf_counter()
    keep = np.ones(p["gear_ratio"].size, dtype=bool)
    why = np.full(keep.size, "", dtype=object)
    filters = []
    if manufacturers is not None:
        filters.append(("manufacturer", np.isin(p["manufacturer"], list(np.atleast_1d(manufacturers)))))
    if voltage_range_v is not None:
        lo_v, hi_v = voltage_range_v
        filters.append(("voltage range", (p["voltage_v"] >= lo_v) & (p["voltage_v"] <= hi_v)))
    if max_mass_kg is not None:
        filters.append(("mass budget", p["mass_kg"] <= as_positive("max_mass_kg", max_mass_kg)))
    if motor_types is not None:
        filters.append(("motor type", np.isin(p["motor_type"], list(np.atleast_1d(motor_types)))))
    if not as_bool("allow_estimated_inertia", allow_estimated_inertia):
        filters.append(("estimated inertia", ~p["inertia_estimated"]))
    counts = {"pairs_listed": int(sum(cat.pairs_listed.values())), "pairs_loaded": int(keep.size),
              "records_set_aside": len(cat.rejected)}
    for name, ok in filters:
        out = keep & ~ok
        why[out] = "filter: " + name
        counts["filter: " + name] = int(out.sum())
        keep &= ok
    sub = {k: v[keep] for k, v in p.items()}
    res = solve_pairs(sub, task_list, limits=limits, max_elongation_rad=max_elongation_rad,
                      max_winding_temperature_c=max_winding_temperature_c, ambient_temperature_c=amb,
                      direction_dependent=direction_dependent, n_threads=n_threads, progress=progress)
    t_solve = time.perf_counter()
    counts.update({k: v for k, v in res.pop("counts").items() if k != "pairs"})
    counts["pairs_searched"] = int(keep.sum())
    cols = ["motor", "gearbox", "manufacturer", "motor_type", "gearbox_ratio", "gear_ratio", "efficiency", "mass_kg",
            "reflected_inertia_kg_m2", "inertia_estimated"]
    table = pd.DataFrame({c: sub[c] for c in cols})
    for k in ("feasible", "reason", "binding", "compliance_rad_per_nm", "energy_j", "rms_current_a",
              "winding_steady_c", "peak_velocity_rad_per_s", "peak_voltage_v", "peak_torque_nm"):
        table[k] = res[k]
    feas = table[table["feasible"]]
    best = feas.loc[feas.groupby("motor", sort=False)["energy_j"].idxmin()].sort_values("energy_j")
    pm = feas[pareto_mask(feas["energy_j"].to_numpy(), feas["mass_kg"].to_numpy())].sort_values("mass_kg")
    pi = feas[pareto_mask(feas["energy_j"].to_numpy(), feas["reflected_inertia_kg_m2"].to_numpy())]
    pi = pi.sort_values("reflected_inertia_kg_m2")
    cand = list(dict.fromkeys(list(best.index[:top]) + list(pm.index) + list(pi.index)))
    cand.sort(key=lambda k: table.at[k, "energy_j"])  # the first `top` get the true-model (and nonlinear) design
    ranking = _verify(cat, table, cand, task_list, limits, max_elongation_rad, dict(coulomb_friction_nm=coulomb_friction_nm,
                      **stage), res["rms_current_limit_a"], direction_dependent, nonlinear_segments, top,
                      thermal=None if thermal is None else (*thermal, amb))
    t_ver = time.perf_counter()
    elapsed = {"pair_arrays": t_load - t0, "batch_search": t_solve - t_load, "verification": t_ver - t_solve,
               "total": t_ver - t0}
    return DriveSelection(table, best, ranking, pm, pi, counts, elapsed)


def _tasks(tasks, weights):
    """``as_tasks`` with errors naming ``tasks`` (the argument of the function called)."""
    return as_tasks(tasks, weights, name="tasks")


def _verify(cat, table, rows, tasks, limits, max_elongation_rad, model_kw, irms_limits, direction_dependent,
            nonlinear_segments=None, top=None, thermal=None):
    """Each candidate designed again with design_spring (same limits): compliances agree, eq. 8 and friction kept.

    The first ``top`` rows (all if None) also get the nonlinear and the true-model design.
    """
    import pandas as pd

    import inspect

    from .design import InfeasibleDesignError, SolverError, design_spring
    from .model import motor_current_a, motor_torque_nm, motor_velocity_rad_per_s

    true_model = "model" in inspect.signature(design_spring).parameters
    out = []
    for rank_, k in enumerate(rows):
        row = table.loc[k]
        first = top is None or rank_ < top
        act = drive_actuator(cat, row["motor"], row["gearbox"], direction_dependent=direction_dependent, **model_kw)
        kw = drive_limits(cat, row["motor"], row["gearbox"], limits=limits, max_elongation_rad=max_elongation_rad,
                          rms_current_limit_a=float(irms_limits[k]) if math.isfinite(irms_limits[k]) else None)
        d = design_spring(tasks, act, **kw)
        c = d.spring.compliance_rad_per_nm
        gap = abs(c - row["compliance_rad_per_nm"]) / max(abs(c), 1e-12)
        wsum = sum(t.weight for t in tasks)
        de9 = abs(d.energy_convex_j / wsum - row["energy_j"]) / max(abs(row["energy_j"]), 1e-12)
        if de9 > 1e-6:
            raise RuntimeError(f"select_drives: batch eq. 9 {row['energy_j']!r} J of {row['motor']} + {row['gearbox']} "
                               f"differs from design_spring's {d.energy_convex_j / wsum!r} J by {de9:.2e}")
        fr = {"peak_velocity_friction": 0.0, "peak_torque_friction": 0.0, "peak_voltage_friction": 0.0}
        heat, span = 0.0, 0.0  # time-weighted mean square current of the mix, friction kept
        for t in tasks:
            tr = t.trajectory
            v = motor_velocity_rad_per_s(tr, act, d.spring)
            tq = motor_torque_nm(tr, act, d.spring, friction=True)
            i = motor_current_a(tr, act, d.spring, friction=True)
            u = act.resistance_ohm * i + act.torque_constant_nm_per_a * v
            fr["peak_velocity_friction"] = max(fr["peak_velocity_friction"], float(np.abs(v).max()))
            fr["peak_torque_friction"] = max(fr["peak_torque_friction"], float(np.abs(tq).max()))
            fr["peak_voltage_friction"] = max(fr["peak_voltage_friction"], float(np.abs(u).max()))
            heat += t.weight * tr.duration_s * float(np.mean(i * i))
            span += t.weight * tr.duration_s
        entry = {"motor": row["motor"], "gearbox": row["gearbox"], "gear_ratio": row["gear_ratio"],
                 "mass_kg": row["mass_kg"], "reflected_inertia_kg_m2": row["reflected_inertia_kg_m2"],
                 "compliance_mrad_per_nm": 1e3 * c, "compliance_gap": gap, "energy_eq9_j": d.energy_convex_j / wsum,
                 "energy_eq8_j": d.energy_exact_j / wsum, "binding": ", ".join(d.active_constraints) or "none",
                 "batch_binding": row["binding"], "voltage_limit_v": kw.get("max_voltage_v", math.nan),
                 "speed_limit_rad_per_s": kw.get("max_velocity_rad_per_s", math.nan),
                 "rms_current_a": row["rms_current_a"], "winding_steady_c": row["winding_steady_c"], **fr}
        # the peak limits with Coulomb friction kept (the design states them without): met or not, shown
        tol = 1 + FEASIBILITY_RTOL
        entry["peak_limits_met_with_friction"] = bool(
            fr["peak_velocity_friction"] <= kw.get("max_velocity_rad_per_s", math.inf) * tol
            and fr["peak_voltage_friction"] <= kw.get("max_voltage_v", math.inf) * tol
            and fr["peak_torque_friction"] <= kw.get("max_torque_nm", math.inf) * tol)
        if nonlinear_segments is not None and first:  # a nonlinear spring can only do better at the same pair and limits
            dn = design_spring(tasks, act, segments=nonlinear_segments, **kw)
            entry["energy_eq9_nonlinear_j"] = dn.energy_convex_j / wsum
        if true_model and not first:
            entry.update(true_compliance_mrad_per_nm=math.nan, true_energy_eq8_j=math.nan,
                         true_binding=f"not designed: beyond the top {top} by eq. 9")
        elif true_model:  # the exact eq. 8 design (friction and the gear's direction kept in the limits too)
            try:
                dt_ = design_spring(tasks, act, model="true", **kw)
                entry.update(true_compliance_mrad_per_nm=1e3 * dt_.spring.compliance_rad_per_nm,
                             true_energy_eq8_j=dt_.energy_exact_j / wsum,
                             true_binding=", ".join(dt_.active_constraints) or "none")
            except InfeasibleDesignError as exc:
                entry.update(true_compliance_mrad_per_nm=math.nan, true_energy_eq8_j=math.nan,
                             true_binding="infeasible with friction: " + ", ".join(exc.conflicts))
            except SolverError as exc:  # the true-model solver refused its own answer: shown, not hidden
                entry.update(true_compliance_mrad_per_nm=math.nan, true_energy_eq8_j=math.nan,
                             true_binding=f"true-model solver error: {str(exc)[:120]}")
        if thermal is not None:
            duration, sourced, amb = thermal
            entry["rms_current_friction_a"] = math.sqrt(heat / span)
            entry["winding_after_c"], entry["winding_after_basis"] = winding_after_duration(
                cat.motors[row["motor"]], act, entry["rms_current_friction_a"], duration, ambient_temperature_c=amb,
                sourced=sourced)
        out.append(entry)
    rank = pd.DataFrame(out)
    return rank.sort_values("energy_eq9_j").reset_index(drop=True) if not rank.empty else rank
