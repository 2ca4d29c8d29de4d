r"""Many linear-spring designs at once: a trailing axis of gear ratios.

For a linear spring every ingredient of the exact solver is a column
operation: the affine parts of eqs. 7, 1 and 5 for ``K`` gear ratios are
``(n, K)`` matrices (:func:`seadesign.affine.motor_affine` with
``gear_ratios``), eq. 9 is

.. math:: E(\alpha) = \Delta t\sum_i\Big[\frac{(\tau_{0,i} + \tau_{1,i}\alpha)^2 + \mu_t^2}{k_m^2}
          - \tau_{l,i}\dot q_{l,i} + \mu_t\Big(1 + \frac{2b_m}{k_m^2}\Big)|v_{0,i} + v_{1,i}\alpha|
          + b_m(v_{0,i} + v_{1,i}\alpha)^2\Big]

with :math:`\tau_m = \tau_0 + \tau_1\alpha` (friction neglected) and
:math:`\dot q_m = v_0 + v_1\alpha` — the same function as the
:class:`~seadesign.design.objectives.Energy` of one design, written with the
motor-side parts — and every constraint is an interval per column. The
minimiser of each column comes from
:func:`~seadesign.design.exact.argmin_sorted_batch`; the kinks
:math:`z_i = \dot q_{l,i}/\dot\tau_{l,i}` do not depend on the ratio (their weights scale
with it), so they are sorted once and searched for every ratio at once. Each design is checked against its constraints, as
:func:`~seadesign.design.design_spring` checks one.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from dataclasses import dataclass

import numpy as np

from .._checks import MAX_MAGNITUDE, as_array, as_int
from ..energy import _coulomb_weights, eq9_quadratic_sums
from ..model import _power, _sign, motor_affine  # the package-internal (unchecked) kernels of eqs. 1 and 8
from ..parameters import ActuatorParams
from .constraints import ElongationLimit, VelocityLimit, sample_intervals
from .drive_limits import RmsCurrentLimit
from .core import build_constraints
from .errors import InfeasibleDesignError, SolverError
from .exact import argmin_sorted_batch, argmin_sorted_ranges
from .intervals import quadratic_sublevel
from .problem import as_tasks, compliance_bounds, normalised, resolve_breakpoints
from .report import FEASIBILITY_RTOL
from .segmentation import segmentation

__all__ = ["BatchDesigns", "design_gear_ratios"]


@dataclass(frozen=True, eq=False)
class BatchDesigns:
    """Optimal linear springs for ``K`` gear ratios (arrays of length K; NaN where infeasible).

    Attributes
    ----------
    gear_ratio : ndarray
        The ratios [-].
    feasible : ndarray of bool
        Whether some compliance meets every constraint.
    conflicts : list of tuple of str
        The constraints in conflict where infeasible (as :class:`~seadesign.design.InfeasibleDesignError` names them).
    compliance_rad_per_nm : ndarray
        The optimum [rad/(N·m)].
    energy_convex_j, energy_exact_j : ndarray
        Eq. 9 and eq. 8 at the optimum, weighted over the tasks [J].
    peak_velocity_rad_per_s, peak_torque_nm, peak_voltage_v, peak_power_w : ndarray
        Worst task, with friction (eqs. 7, 1, 5, 8) [rad/s], [N·m], [V], [W].
    active : list of tuple of str
        Constraints holding with equality (1e-6 relative) at each optimum.
    compliances_rad_per_nm : ndarray, shape (K, m), optional
        A nonlinear spring's segment compliances at each ratio [rad/(N·m)] (``compliance_rad_per_nm``
        is then their largest).
    breakpoints_nm : ndarray, optional
        Its torque breakpoints [N·m].
    feasible_with_friction : ndarray of bool
        Whether the design meets every limit with the transmission's Coulomb friction kept (eq. 1's
        sign): what the hardware sees. For ``model="true"`` the same as ``feasible``; for the
        paper's stand-in a design can meet its limits with friction neglected and break them here.
    """

    gear_ratio: np.ndarray
    feasible: np.ndarray
    conflicts: list
    compliance_rad_per_nm: np.ndarray
    energy_convex_j: np.ndarray
    energy_exact_j: np.ndarray
    peak_velocity_rad_per_s: np.ndarray
    peak_torque_nm: np.ndarray
    peak_voltage_v: np.ndarray
    peak_power_w: np.ndarray
    active: list
    compliances_rad_per_nm: np.ndarray | None = None
    breakpoints_nm: np.ndarray | None = None
    feasible_with_friction: np.ndarray | None = None


def _interval_columns(slope, offset, bound):
    """Per-column α-interval where ``|slope·α + offset| <= bound`` for every row (:func:`sample_intervals`)."""
    lo, hi = sample_intervals(slope, offset, bound)
    return np.max(lo, axis=0), np.min(hi, axis=0)


#: The objectives a gear sweep runs at batch speed (linear springs on the stand-in for all but ``"energy"``).
SWEEP_OBJECTIVES = ("energy", "energy_frictionless", "rms_velocity", "peak_velocity")


def design_gear_ratios(traj, actuator: ActuatorParams, gear_ratios, *, weights=None, max_velocity_rad_per_s=None,
                       max_elongation_rad=None, max_torque_nm=None, max_voltage_v=None, max_current_a=None,
                       max_rms_current_a=None, min_compliance_rad_per_nm: float | None = None, max_compliance_rad_per_nm=None, segments: int = 1,
                       breakpoints_nm=None, model: str = "convex", objective: str = "energy") -> BatchDesigns:
    """The energy-optimal linear spring (eq. 9) at every gear ratio at once, vectorised over the ratios.

    Gives, column by column, what :func:`~seadesign.design.design_spring` gives
    for ``actuator.replace(gear_ratio=r)`` with the same limits (tested).

    Parameters
    ----------
    traj : LoadTrajectory, Task or sequence of them
        The task(s); with several, energies are weighted and every constraint holds on every task
        (a task's own actuator is not supported here).
    actuator : ActuatorParams
        Motor and transmission; its gear ratio is replaced by each of ``gear_ratios``.
    gear_ratios : array_like
        Ratios to design for [-].
    weights : sequence of float, optional
        Task weights.
    max_velocity_rad_per_s, max_elongation_rad, max_torque_nm, max_voltage_v : float or True, optional
        As for :func:`~seadesign.design.design_spring` (peak velocity; friction neglected in torque and voltage).
    max_current_a : float, optional
        Peak motor current [A], friction neglected (as for :func:`~seadesign.design.design_spring`).
    max_rms_current_a : float or True, optional
        RMS motor current [A] of every task, friction neglected (as for
        :func:`~seadesign.design.design_spring`): at each ratio the mean of :math:`i_m^2` is a
        convex quadratic in the compliance, so the limit is one interval per ratio (linear springs
        on the stand-in).
    min_compliance_rad_per_nm, max_compliance_rad_per_nm : float, optional
        Compliance bounds [rad/(N·m)]; the lower one by default as for
        :func:`~seadesign.design.design_spring` (0 linear, a small floor for a nonlinear spring).
    segments : int, default 1
        ``m > 1``: a nonlinear spring of ``m`` segments at every ratio: the
        segments' problems for all ratios at once, and the exact decomposition solver of
        :mod:`~seadesign.design.separable` for the ratios whose elongation limit binds.
    breakpoints_nm : array_like, optional
        The segments' torque breakpoints [N·m] (default: equal widths over the torque range and zero).
    objective : {"energy", "energy_frictionless", "rms_velocity", "peak_velocity"}, default "energy"
        Eq. 9, or eq. 9 with the Coulomb terms dropped (:math:`\\mu_t = 0`, as
        :func:`~seadesign.design.design_spring`'s ``objective="energy_frictionless"``) minimised;
        or a norm of the motor velocity (eq. 7), which is the gear ratio times a function of the
        compliance alone, so its minimiser :math:`\\alpha^*` is one for every ratio and the
        optimum at a ratio is :math:`\\alpha^*` clipped to that ratio's feasible interval (the
        objective is convex in the compliance). The reported energies are the actuator's own
        either way (linear springs, ``model="convex"``).
    model : {"convex", "true"}, default "convex"
        ``"true"``: eq. 8 with every limit with friction kept, the exact design of
        :mod:`~seadesign.design.true_model` at each ratio (linear springs; a direction-dependent gear
        efficiency is allowed), each checked by the model's kernels. Vectorised over the ratios
        (:func:`~seadesign.design.true_pieces.sweep`); a ratio whose optimum on the compliance bounds
        breaks a limit costs one :func:`~seadesign.design.design_spring` call.

    Returns
    -------
    BatchDesigns
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    r = np.array(as_array("gear_ratios", gear_ratios, max_abs=MAX_MAGNITUDE))
    if np.any(r <= 0):
        raise ValueError(f"gear_ratios must be positive, got {gear_ratios!r}")
    if model not in ("convex", "true"):
        raise ValueError(f"model must be 'convex' or 'true', got {model!r}")
    if objective not in SWEEP_OBJECTIVES:
        raise ValueError(f"objective must be one of {SWEEP_OBJECTIVES} in a gear sweep, got {objective!r}")
    frictionless = objective == "energy_frictionless"
    if objective != "energy" and (model == "true" or as_int("segments", segments, minimum=1) != 1
                                  or breakpoints_nm is not None):
        raise ValueError(f"design_gear_ratios(objective={objective!r}) designs linear springs on the stand-in "
                         "(model='convex', segments=1)")
    if max_rms_current_a is not None and (model == "true" or as_int("segments", segments, minimum=1) != 1
                                          or breakpoints_nm is not None):
        raise ValueError("design_gear_ratios(max_rms_current_a=...) is vectorised for linear springs on the stand-in "
                         "(model='convex', segments=1); design other cases with design_spring per ratio")
    if model == "true":
        limits = dict(max_velocity_rad_per_s=max_velocity_rad_per_s, max_elongation_rad=max_elongation_rad,
                      max_torque_nm=max_torque_nm, max_voltage_v=max_voltage_v, max_current_a=max_current_a)
        if as_int("segments", segments, minimum=1) != 1 or breakpoints_nm is not None:
            raise ValueError("design_gear_ratios(model='true') designs linear springs (segments=1)")
        return _true_model(normalised(as_tasks(traj, weights)), actuator, r, limits, *compliance_bounds(
            min_compliance_rad_per_nm, max_compliance_rad_per_nm))
    if actuator.gear_load_coulomb_fraction:
        raise ValueError("design_gear_ratios: a direction-dependent gear efficiency (gear_load_coulomb_fraction > 0) "
                         "is not vectorised; use design_spring per ratio")
    tasks = normalised(as_tasks(traj, weights))  # energies are a weighted mean per cycle, as design_spring's
    if any(t.actuator is not None for t in tasks):
        raise ValueError("design_gear_ratios: tasks with their own actuator are not supported; pass one actuator")
    lower, upper = compliance_bounds(min_compliance_rad_per_nm, max_compliance_rad_per_nm,
                                     as_int("segments", segments, minimum=1))
    upper = np.inf if upper is None else upper
    cons = build_constraints(actuator.replace(gear_ratio=float(r[0])), max_velocity_rad_per_s=max_velocity_rad_per_s,
                             max_elongation_rad=max_elongation_rad, max_torque_nm=max_torque_nm,
                             max_voltage_v=max_voltage_v, max_current_a=max_current_a,
                             max_rms_current_a=max_rms_current_a)
    if any(isinstance(con, VelocityLimit) and con.p != math.inf for con in cons):
        raise ValueError("design_gear_ratios supports a peak velocity limit only (velocity_norm='peak')")
    b = resolve_breakpoints(tasks, as_int("segments", segments, minimum=1), breakpoints_nm)
    if b is not None:
        return _nonlinear(tasks, actuator, r, cons, lower, upper, b)
    K = r.size
    km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
    bm = actuator.viscous_nm_s_per_rad
    c_abs, heat = _coulomb_weights(actuator.coulomb_nm, actuator.replace(gear_ratio=1.0), km2)  # eq. 9's: r·c_abs
    a2 = np.zeros(K)
    a1 = np.zeros(K)
    a0 = np.zeros(K)
    zs, ws = [], []
    heat_a0 = np.zeros(K)  # eq. 9's Coulomb terms that do not depend on α: reported, and minimised unless frictionless
    names = ["min_compliance_rad_per_nm", "max_compliance_rad_per_nm"] + [c.name for c in cons]
    los = [np.full(K, lower), np.full(K, -np.inf)] + [np.full(K, -np.inf) for _ in cons]
    his = [np.full(K, np.inf), np.full(K, upper)] + [np.full(K, np.inf) for _ in cons]
    per_task = []
    total_w = 0.0
    for t in tasks:
        tr, wt = t.trajectory, t.weight
        total_w += wt
        parts = motor_affine(tr, actuator, r)
        v, tau = parts.velocity, parts.torque
        dt = tr.dt_s
        f = wt * dt
        td, qd = tr.torque_rate_nm_per_s, tr.velocity_rad_per_s
        # eq. 9's smooth part, one sum per ratio (friction-free eq. 1 is γ1 α + γ2 column by column)
        s2, s1, s0 = eq9_quadratic_sums(_column_dot, tau.slope, tau.offset, qd, td,
                                        float(tr.torque_nm @ qd) / actuator.gear_efficiency, dt, km2, bm * r * r)
        a2 += wt * s2
        a1 += wt * s1
        a0 += wt * s0
        heat_a0 += f * tr.n_samples * heat
        moving = td != 0
        if c_abs > 0:  # kinks where the motor rests, weights r·f·c_abs|τ̇_l| (eq. 7's slope is -r τ̇_l)
            zs.append(qd[moving] / td[moving])
            ws.append(f * c_abs * np.abs(td[moving]))
            heat_a0 += f * c_abs * np.abs(v.offset[~moving]).sum(axis=0)
        for k, con in enumerate(cons):
            if isinstance(con, ElongationLimit):
                ext = max(abs(float(tr.torque_nm.min())), abs(float(tr.torque_nm.max())))
                lo_c, hi_c = (-np.inf, con.bound / ext) if ext > 0 else (-np.inf, np.inf)
                lo_c, hi_c = np.full(K, lo_c), np.full(K, hi_c)
            elif isinstance(con, RmsCurrentLimit):  # mean i² <= I², a convex quadratic in α per ratio
                kt = actuator.torque_constant_nm_per_a
                i1, i0 = tau.slope / kt, tau.offset / kt  # the current's slope and offset, a column per ratio
                lo_c, hi_c = quadratic_sublevel(np.mean(i1 * i1, axis=0), 2.0 * np.mean(i1 * i0, axis=0),
                                                np.mean(i0 * i0, axis=0), con.bound ** 2)
            else:  # a per-sample limit: its own affine part, here with a column per ratio
                part = con.sample_bounds(SimpleNamespace(parts=parts, actuator=actuator))
                lo_c, hi_c = _interval_columns(part.slope, part.offset, con.bound)
            los[2 + k] = np.maximum(los[2 + k], lo_c)
            his[2 + k] = np.minimum(his[2 + k], hi_c)
        per_task.append((tr, wt, parts))
    L, H = np.array(los), np.array(his)
    lo, hi = L.max(axis=0), H.min(axis=0)
    empty = L > H * (1 + 1e-12) + 1e-15
    feasible = ~empty.any(axis=0) & (lo <= hi * (1 + 1e-12) + 1e-15)
    any_empty, first_empty = empty.any(axis=0), empty.argmax(axis=0)
    lo_at, hi_at = L.argmax(axis=0), H.argmin(axis=0)
    conflicts = [() if feasible[k] else (names[first_empty[k]],) if any_empty[k]
                 else tuple(dict.fromkeys((names[lo_at[k]], names[hi_at[k]]))) for k in range(K)]
    z = np.concatenate(zs) if zs else np.zeros(0)
    order = np.argsort(z, kind="stable")
    z, w = z[order], (np.concatenate(ws) if ws else np.zeros(0))[order]
    cum, cwz = np.concatenate(([0.0], np.cumsum(w))), np.concatenate(([0.0], np.cumsum(w * z)))
    if objective in ("rms_velocity", "peak_velocity"):  # r times a function of α: one minimiser, clipped per ratio
        from .core import design_spring

        star = design_spring(tasks, actuator.replace(gear_ratio=float(r[0])), objective=objective,
                             min_compliance_rad_per_nm=lower,
                             max_compliance_rad_per_nm=None if math.isinf(upper) else upper).compliance_rad_per_nm
        x = np.clip(star, lo, np.maximum(lo, hi))
    else:  # the frictionless objective: the same quadratic without the kinks (μ_t = 0 in eq. 9's Coulomb terms)
        x = argmin_sorted_batch(a2, a1, z, np.zeros_like(cum) if frictionless else cum, r, lo, np.maximum(lo, hi))
    x = np.where(feasible, x, np.nan)
    xf = np.where(feasible, x, 0.0)
    # Σ r w|x - z| from the cumulative sums: the kinks below x count x - z, the others z - x
    i = np.searchsorted(z, xf)
    e9 = a2 * xf**2 + a1 * xf + a0 + heat_a0 + r * (xf * (2.0 * cum[i] - cum[-1]) - (2.0 * cwz[i] - cwz[-1]))
    states = [(tr, wt, parts, xf, np.abs(xf) * max(abs(float(tr.torque_nm.min())), abs(float(tr.torque_nm.max()))))
              for tr, wt, parts in per_task]
    return _checked(states, cons, actuator, r, feasible, conflicts, x, e9, np.zeros(K, dtype=bool))


def _true_model(tasks, actuator, r, limits, lower, upper) -> BatchDesigns:
    """``model="true"``: the exact eq. 8 design with friction-kept limits at each ratio, checked by the kernels.

    Vectorised over the ratios (:func:`~seadesign.design.true_pieces.sweep`: the standstill windows'
    order does not depend on the ratio); a ratio whose optimum on the compliance bounds breaks a
    limit is designed by :func:`~seadesign.design.true_model.solve_checked`, as ``design_spring`` designs it.
    """
    from . import true_model
    from .problem import DesignProblem
    from .true_limits import also_active
    from .true_pieces import sweep

    if any(t.actuator is not None for t in tasks):
        raise ValueError("design_gear_ratios: tasks with their own actuator are not supported; pass one actuator")
    K = r.size
    cons = build_constraints(actuator.replace(gear_ratio=float(r[0])), **limits)
    if [(c.name, c.bound) for c in cons] == [(c.name, c.bound) for c in build_constraints(
            actuator.replace(gear_ratio=float(r[-1])), **limits)]:
        groups = [(np.arange(K), cons)]  # the limits do not move with the ratio: every ratio at once
    else:
        groups = [(np.array([k]), build_constraints(actuator.replace(gear_ratio=float(g)), **limits))
                  for k, g in enumerate(r)]
    out = {"conflicts": [()] * K}
    active = [()] * K
    for idx, cons in groups:
        def one(j, idx=idx, cons=cons):  # as design_spring: the design, and the limits it names active besides
            act = actuator.replace(gear_ratio=float(r[idx[j]]))
            problem, report = DesignProblem(tasks, act, 1, None, [1.0], "sum"), {}
            x, *rest = true_model.solve_checked(problem, cons, lower, upper, report)
            return (x, *rest, also_active(problem, cons, float(x), report["moved_by"]))
        part = sweep(tasks, actuator, r[idx], cons, lower, upper, one)
        for key in ("x", "e9", "e8", "v", "t", "u", "p", "feasible"):
            out.setdefault(key, np.zeros(K, dtype=part[key].dtype))[idx] = part[key]
        for j, k in enumerate(idx.tolist()):
            out["conflicts"][k] = part["conflicts"][j]
            also = part["also_active"][j]
            active[k] = tuple(c.name for c in cons if part[c.name][j] >= c.bound * (1 - 1e-6) or c.name in also) if \
                part["feasible"][j] else ()
    feasible = out["feasible"]
    nan = lambda a: np.where(feasible, a, np.nan)  # noqa: E731
    return BatchDesigns(r, feasible, list(out["conflicts"]), nan(out["x"]), nan(out["e9"]), nan(out["e8"]),
                        nan(out["v"]), nan(out["t"]), nan(out["u"]), nan(out["p"]), active,
                        feasible_with_friction=feasible.copy())


def _column_dot(u, v):
    """Sum over the samples of ``u * v``: per column for ``(n, K)`` arrays, a number for ``(n,)`` ones."""
    return np.einsum("i...,i...->...", u, v)


def _checked(states, cons, actuator, r, feasible, conflicts, compliance, e9, outside, **extra) -> BatchDesigns:
    """Eqs. 7, 1 (with friction), 5 and 8 at each column's optimum, the check every design passes, the result.

    Parameters
    ----------
    states : list of tuple
        Per task ``(trajectory, weight, motor-affine parts (n, K), compliance per sample (K,) or (n, K),
        peak elongation per ratio (K,))``.
    cons : list of Constraint
        The limits, checked with friction neglected as they are stated.
    actuator : ActuatorParams
        Motor and transmission (its ratio replaced by ``r``).
    r : ndarray, shape (K,)
        Gear ratios.
    feasible : ndarray of bool, shape (K,)
        Which ratios have a design.
    conflicts : list
        The conflicts of the others.
    compliance : ndarray, shape (K,)
        The reported compliance.
    e9 : ndarray, shape (K,)
        Eq. 9 at the optimum [J].
    outside : ndarray of bool, shape (K,)
        Ratios whose compliances leave their bounds.
    **extra
        Further fields of :class:`BatchDesigns`.
    """
    K = r.size
    km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
    mu, kt = actuator.coulomb_nm, actuator.torque_constant_nm_per_a
    rk = actuator.resistance_ohm / kt
    e8 = np.zeros(K)
    peaks = {k: np.zeros(K) for k in ("v", "t", "u", "p")}
    viol = feasible & outside
    broken = np.zeros(K, dtype=bool)  # a limit broken with friction kept (the stand-in's limits neglect it)
    act_flags = {c.name: np.zeros(K, dtype=bool) for c in cons}
    for tr, wt, parts, a_s, elongation in states:
        # eqs. 7, 1 and 5 at each column's optimum from the affine parts; then the Coulomb term of eq. 1 (with
        # the package's sign convention) for the exact energy of eq. 8 and the peaks
        dq = parts.velocity.at(a_s)
        tau0 = parts.torque.at(a_s)
        volt0 = parts.voltage.at(a_s)
        threshold = 1e-9 * r * (float(np.max(np.abs(tr.velocity_rad_per_s))) + 1e-300)
        friction = mu * _sign(dq, threshold)
        tau_f = tau0 + friction
        power = _power(tau_f, dq, km2)
        e8 += wt * tr.dt_s * power.sum(axis=0)
        peak_dq = np.abs(dq).max(axis=0)
        peaks["v"] = np.maximum(peaks["v"], peak_dq)
        peaks["t"] = np.maximum(peaks["t"], np.abs(tau_f).max(axis=0))
        peaks["u"] = np.maximum(peaks["u"], np.abs(volt0 + rk * friction).max(axis=0))
        peaks["p"] = np.maximum(peaks["p"], power.max(axis=0))
        peak_tau0 = np.abs(tau0).max(axis=0)
        peak_of = {"velocity": peak_dq, "torque": peak_tau0, "voltage": np.abs(volt0).max(axis=0)}
        with_friction = {"velocity": peak_dq, "torque": np.abs(tau_f).max(axis=0),
                         "voltage": np.abs(volt0 + rk * friction).max(axis=0)}
        for con in cons:  # the feasibility check every design passes (friction neglected, as the constraints are)
            if isinstance(con, ElongationLimit):
                val = val_f = elongation
            elif isinstance(con, RmsCurrentLimit):  # this task's RMS current, friction neglected and kept
                val, val_f = np.sqrt(np.mean(tau0 * tau0, axis=0)) / kt, np.sqrt(np.mean(tau_f * tau_f, axis=0)) / kt
            elif con.part is None:  # the peak current: the friction-free torque over k_t
                val, val_f = peak_tau0 / kt, with_friction["torque"] / kt
            else:
                val, val_f = peak_of[con.part], with_friction[con.part]
            viol |= feasible & (val > con.bound * (1 + FEASIBILITY_RTOL))
            broken |= val_f > con.bound * (1 + FEASIBILITY_RTOL)
            act_flags[con.name] |= val >= con.bound * (1 - 1e-6)
    if viol.any():  # never return a design that breaks a limit it was given
        k = int(np.argmax(viol))
        raise SolverError(f"design_gear_ratios: the optimum at gear ratio {r[k]:g} violates a limit it was given "
                          "beyond FEASIBILITY_RTOL (rounding at these scales); design that ratio with design_spring",
                          "infeasible_result")
    nan = lambda a: np.where(feasible, a, np.nan)  # noqa: E731
    active = [tuple(n for n, f in act_flags.items() if f[k]) if feasible[k] else () for k in range(K)]
    return BatchDesigns(r, feasible, conflicts, compliance, nan(e9), nan(e8), nan(peaks["v"]), nan(peaks["t"]),
                        nan(peaks["u"]), nan(peaks["p"]), active, **extra, feasible_with_friction=feasible & ~broken)


def _one_coupling(a2, a1, z, cum, kstart, cnt, r, lo, hi, g, e):
    r"""Minimisers of :math:`\sum_s f_s` on the box with :math:`g\cdot\alpha \le e` tight, for ``R`` ratios at once.

    For a multiplier :math:`\lambda \ge 0` the segments' minimisers of :math:`f_s + \lambda g_s\alpha`
    give a non-increasing, piecewise-linear coupling :math:`C(\lambda) = g\cdot\alpha(\lambda)`;
    :math:`C(\lambda) = e` is found by regula falsi (Illinois), which lands on the root once both
    ends share a linear piece. Returns ``(alpha (m, R), converged (R,))``; a ratio that has not
    converged is left to the exact solver.
    """
    m, R = a2.shape
    start, count, scale = np.repeat(kstart, R), np.repeat(cnt, R), np.tile(r, m)
    A2, LO, HI = a2.ravel(), lo.ravel(), hi.ravel()

    def at(lam):
        x = argmin_sorted_ranges(A2, (a1 + g[:, None] * lam[None, :]).ravel(), z, cum, start, count, scale, LO, HI)
        x = x.reshape(m, R)
        return x, g @ x

    tol = 1e-14 * e
    xa, ca = at(np.zeros(R))
    la = np.zeros(R)
    lb = np.ones(R)
    xb, cb = at(lb)
    for _ in range(120):  # a bracket: C(lb) <= e (C falls to g·lo <= e, checked by the caller's feasibility)
        high = cb > e
        if not high.any():
            break
        la, ca, xa = np.where(high, lb, la), np.where(high, cb, ca), np.where(high[None, :], xb, xa)
        lb = np.where(high, 16.0 * lb, lb)
        xb, cb = at(lb)
    fa, fb = ca - e, cb - e
    side = np.zeros(R, np.int8)
    done = np.abs(fb) <= tol
    for _ in range(60):
        if done.all():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = lb - fb * (lb - la) / (fb - fa)
        bad = ~np.isfinite(lam) | (lam <= la) | (lam >= lb)
        lam = np.where(bad, 0.5 * (la + lb), lam)
        x, c = at(lam)
        f = c - e
        hit = np.abs(f) <= tol
        upper = (f > 0) & ~done
        lower_ = (f <= 0) & ~done
        la, fa, xa = np.where(upper, lam, la), np.where(upper, f, fa), np.where(upper[None, :], x, xa)
        fb = np.where(upper & (side == 1), 0.5 * fb, fb)
        lb, fb, xb = np.where(lower_, lam, lb), np.where(lower_, f, fb), np.where(lower_[None, :], x, xb)
        fa = np.where(lower_ & (side == -1), 0.5 * fa, fa)
        side = np.where(upper, 1, np.where(lower_, -1, side)).astype(np.int8)
        done |= hit | (np.nextafter(la, lb) >= lb)
    cb_true = g @ xb
    ok = done & (np.abs(cb_true - e) <= tol) & (cb_true <= e * (1 + 1e-12))
    return xb, ok


def _nonlinear(tasks, actuator, r, cons, lower, upper, b) -> BatchDesigns:
    r"""A nonlinear spring (breakpoints ``b``) at every gear ratio ``r``: :func:`design_gear_ratios` with ``segments > 1``.

    At each ratio the problem is the separable one of :mod:`~seadesign.design.separable`: per
    segment :math:`a_{2s}\alpha^2 + a_{1s}\alpha + r\sum_k w_k|\alpha - z_k|` (the kinks do not
    depend on the ratio, their weights scale with it) on a box set by the per-sample limits, with
    the two elongation couplings. Everything but the couplings is computed for all (segment, ratio)
    pairs at once (:func:`~seadesign.design.exact.argmin_sorted_ranges`); where the box optimum
    breaks the elongation limit, the exact solver runs for that ratio.
    """
    from .separable import Elongation, solve_arrays, _per_sample

    K, m = r.size, b.size - 1
    km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
    mu, bm = actuator.coulomb_nm, actuator.viscous_nm_s_per_rad
    c1, heat = _coulomb_weights(mu, actuator.replace(gear_ratio=1.0), km2)  # c_abs = r·c1
    names = ["min_compliance_rad_per_nm", "max_compliance_rad_per_nm"] + [c.name for c in cons]
    lo, hi = np.full((m, K), lower), np.full((m, K), upper)
    lo_by, hi_by = np.zeros((m, K), np.intp), np.ones((m, K), np.intp)
    a2, a1, a0 = np.zeros((m, K)), np.zeros((m, K)), np.zeros(K)
    zs, ws, ss = [], [], []
    gp, gm = np.zeros(m), np.zeros(m)
    elong = next((c for c in cons if isinstance(c, ElongationLimit)), None)
    flat_bad = np.zeros((len(cons), K), dtype=bool)  # a limit that a compliance-free sample breaks, per ratio
    per_task = []
    for t in tasks:
        tr, wt = t.trajectory, t.weight
        dt = tr.dt_s
        tau, qd, td = tr.torque_nm, tr.velocity_rad_per_s, tr.torque_rate_nm_per_s
        grouping = segmentation(tr, b)  # segments, their samples and elongation rows, cached on the trajectory
        seg = grouping.segment
        E = np.zeros((m, tau.size))
        E[seg, np.arange(tau.size)] = 1.0  # segment membership: per-segment sums are E @ (per-sample products)

        def dot(u, v, E=E):
            p = u * v
            return E @ p if p.ndim == 2 else (E @ p)[:, None]

        parts = motor_affine(tr, actuator, r)
        g = parts.torque  # friction-free eq. 1, (n, K)
        s2, s1, s0 = eq9_quadratic_sums(dot, g.slope, g.offset, qd, td, dot(tau, qd) / actuator.gear_efficiency, dt,
                                        km2, bm * r * r)
        a2 += wt * s2
        a1 += wt * s1
        a0 += wt * s0.sum(axis=0)
        moving = td != 0
        if c1 > 0:
            zs.append(qd[moving] / td[moving])
            ws.append(wt * dt * c1 * np.abs(td[moving]))
            ss.append(seg[moving])
            a0 += wt * dt * (heat * tau.size + c1 * r * np.abs(qd[~moving]).sum())
        sc = SimpleNamespace(parts=parts, actuator=actuator)
        for k, con in enumerate(cons):
            if not _per_sample(con):
                continue
            part = con.sample_bounds(sc)
            lo_i, hi_i = sample_intervals(part.slope, part.offset, con.bound)
            # a compliance-free sample over the bound (an empty interval from below) is named alone, as
            # design_spring names it
            flat_bad[k] |= (lo_i == np.inf).any(axis=0)
            seg_lo = grouping.reduce(np.maximum, lo_i, -np.inf)
            seg_hi = grouping.reduce(np.minimum, hi_i, np.inf)
            up, dn = seg_lo > lo, seg_hi < hi
            lo, lo_by = np.where(up, seg_lo, lo), np.where(up, 2 + k, lo_by)
            hi, hi_by = np.where(dn, seg_hi, hi), np.where(dn, 2 + k, hi_by)
        rows = grouping.elongation_rows
        gp, gm = np.maximum(gp, np.max(np.maximum(rows, 0.0), axis=0)), np.maximum(gm, np.max(np.maximum(-rows, 0.0), axis=0))
        per_task.append((tr, wt, parts, seg, rows))
    # kinks sorted by (segment, z) once for every ratio
    z = np.concatenate(zs) if zs else np.zeros(0)
    w0 = np.concatenate(ws) if ws else np.zeros(0)
    kseg = np.concatenate(ss) if ss else np.zeros(0, np.intp)
    order = np.argsort(z, kind="stable")
    order = order[np.argsort(kseg[order], kind="stable")]
    z, w0, kseg = z[order], w0[order], kseg[order]
    cnt = np.bincount(kseg, minlength=m)
    kstart = np.cumsum(cnt) - cnt
    cum = np.concatenate(([0.0], np.cumsum(w0)))
    hopeless = flat_bad.any(axis=0)
    box_ok = np.all(lo <= hi * (1 + 1e-12) + 1e-15, axis=0) & ~hopeless
    hi_c = np.maximum(lo, hi)
    alpha = argmin_sorted_ranges(a2.ravel(), a1.ravel(), z, cum, np.repeat(kstart, K), np.repeat(cnt, K),
                                 np.tile(r, m), lo.ravel(), hi_c.ravel()).reshape(m, K)
    feasible = box_ok.copy()
    conflicts = [()] * K
    bad_cols = np.flatnonzero(~box_ok & ~hopeless)
    for k in np.flatnonzero(hopeless):
        conflicts[k] = (cons[int(np.argmax(flat_bad[:, k]))].name,)
    if bad_cols.size:  # the first empty segment of each infeasible ratio names its two limits
        s_bad = np.argmax(lo[:, bad_cols] > hi[:, bad_cols] * (1 + 1e-12) + 1e-15, axis=0)
        for k, i, j in zip(bad_cols.tolist(), lo_by[s_bad, bad_cols].tolist(), hi_by[s_bad, bad_cols].tolist()):
            conflicts[k] = tuple(dict.fromkeys((names[i], names[j])))
    if elong is not None:
        alpha = np.where(box_ok[None, :], alpha, 0.0)  # the infeasible ratios' boxes may be infinite
        over = box_ok & ((gp @ alpha > elong.bound * (1 + 1e-12)) | (gm @ alpha > elong.bound * (1 + 1e-12)))
        el = Elongation(gp, gm, elong.bound, elong.name)
        lo_names, hi_names = np.array(names, dtype=object)[lo_by], np.array(names, dtype=object)[hi_by]
        # one side over: its multiplier for all those ratios at once (regula falsi on the piecewise-linear
        # coupling), kept where it converges and leaves the other side within its bound
        for g, other in ((gp, gm), (gm, gp)):
            cols = np.flatnonzero(over & (g @ alpha > elong.bound * (1 + 1e-12))
                                  & (other @ alpha <= elong.bound * (1 + 1e-12)))
            if cols.size:
                got, ok = _one_coupling(a2[:, cols], a1[:, cols], z, cum, kstart, cnt, r[cols], lo[:, cols],
                                        hi_c[:, cols], g, elong.bound)
                ok &= other @ got <= elong.bound * (1 + 1e-12)
                alpha[:, cols[ok]] = got[:, ok]
                over[cols[ok]] = False
        for k in np.flatnonzero(over):  # the coupled problem, exactly, where the box optimum breaks the limit
            try:
                alpha[:, k] = solve_arrays(a2[:, k], a1[:, k], z, r[k] * w0, kseg, lo[:, k], hi[:, k], el,
                                           lo_names=lo_names[:, k], hi_names=hi_names[:, k], z_sorted=True)
            except InfeasibleDesignError as exc:
                feasible[k], conflicts[k] = False, tuple(exc.conflicts)
    af = np.where(feasible[None, :], alpha, 0.0)
    # eq. 9 at the optimum from the sums, Σ_s (a2 α² + a1 α) + a0 + r Σ_k w_k |α_s(k) - z_k|
    e9 = np.sum(a2 * af * af + a1 * af, axis=0) + a0 + r * (w0 @ np.abs(af[kseg] - z[:, None]))
    states = []
    for tr, wt, parts, seg, rows in per_task:
        states.append((tr, wt, parts, af[seg], np.abs(rows @ af).max(axis=0)))  # (n, K): each sample's segment
    outside = np.any(af < lower * (1 - FEASIBILITY_RTOL), axis=0) | np.any(af > upper * (1 + FEASIBILITY_RTOL), axis=0)
    comp = np.where(feasible[None, :], alpha, np.nan).T
    return _checked(states, cons, actuator, r, feasible, conflicts, np.max(comp, axis=1), e9, outside,
                    compliances_rad_per_nm=comp, breakpoints_nm=b)
