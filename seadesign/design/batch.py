r"""Many linear-spring designs at once: a trailing axis of gear ratios.

For a linear spring every ingredient of the exact solver is a column
operation: the affine parts of eqs. 7, 1 and 5 for ``K`` gear ratios are
``(n, K)`` matrices (:func:`seadesign.model.motor_affine` with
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

from .._checks import MAX_MAGNITUDE, as_array, as_nonnegative, as_positive
from ..model import _power, _sign, motor_affine  # the package-internal (unchecked) kernels of eqs. 1 and 8
from ..parameters import ActuatorParams
from .constraints import ElongationLimit, VelocityLimit
from .core import build_constraints
from .exact import argmin_sorted_batch
from .problem import as_tasks
from .report import FEASIBILITY_RTOL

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


def _interval_columns(slope, offset, bound):
    """Per-column α-interval where ``|slope·α + offset| <= bound`` for every row (see ``interval_affine``)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (-bound - offset) / slope
        b = (bound - offset) / slope
        lo, hi = np.max(np.fmin(a, b), axis=0), np.min(np.fmax(a, b), axis=0)
    still = slope == 0
    if still.any():  # rows with zero slope: no bound if met, empty otherwise
        bad = (still & (np.abs(offset) > bound * (1 + 1e-12))).any(axis=0)
        lo, hi = np.where(bad, np.inf, np.nan_to_num(lo, nan=-np.inf)), np.where(bad, -np.inf, np.nan_to_num(hi, nan=np.inf))
    return lo, hi


def design_gear_ratios(traj, actuator: ActuatorParams, gear_ratios, *, weights=None, max_velocity_rad_per_s=None,
                       max_elongation_rad=None, max_torque_nm=None, max_voltage_v=None,
                       min_compliance_rad_per_nm: float = 0.0, max_compliance_rad_per_nm=None) -> BatchDesigns:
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
    min_compliance_rad_per_nm, max_compliance_rad_per_nm : float, optional
        Compliance bounds [rad/(N·m)].

    Returns
    -------
    BatchDesigns
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    r = np.array(as_array("gear_ratios", gear_ratios, max_abs=MAX_MAGNITUDE))
    if np.any(r <= 0):
        raise ValueError(f"gear_ratios must be positive, got {gear_ratios!r}")
    if actuator.gear_load_coulomb_fraction:
        raise ValueError("design_gear_ratios: a direction-dependent gear efficiency (gear_load_coulomb_fraction > 0) "
                         "is not vectorised; use design_spring per ratio")
    tasks = as_tasks(traj, weights)
    if any(t.actuator is not None for t in tasks):
        raise ValueError("design_gear_ratios: tasks with their own actuator are not supported; pass one actuator")
    lower = as_nonnegative("min_compliance_rad_per_nm", min_compliance_rad_per_nm)
    upper = np.inf if max_compliance_rad_per_nm is None else as_positive("max_compliance_rad_per_nm",
                                                                         max_compliance_rad_per_nm)
    cons = build_constraints(actuator.replace(gear_ratio=float(r[0])), max_velocity_rad_per_s=max_velocity_rad_per_s,
                             max_elongation_rad=max_elongation_rad, max_torque_nm=max_torque_nm,
                             max_voltage_v=max_voltage_v)
    if any(isinstance(con, VelocityLimit) and con.p != math.inf for con in cons):
        raise ValueError("design_gear_ratios supports a peak velocity limit only (velocity_norm='peak')")
    K = r.size
    km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
    mu, bm = actuator.coulomb_nm, actuator.viscous_nm_s_per_rad
    c_abs = mu * (1.0 + 2.0 * bm / km2)
    a2 = np.zeros(K)
    a1 = np.zeros(K)
    a0 = np.zeros(K)
    zs, ws = [], []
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
        a2 += f * (np.einsum("ik,ik->k", tau.slope, tau.slope) / km2 + bm * np.einsum("ik,ik->k", v.slope, v.slope))
        a1 += f * (2.0 * np.einsum("ik,ik->k", tau.slope, tau.offset) / km2
                   + 2.0 * bm * np.einsum("ik,ik->k", v.slope, v.offset))
        a0 += f * (np.einsum("ik,ik->k", tau.offset, tau.offset) / km2 + tr.n_samples * mu**2 / km2
                   - float(tr.torque_nm @ tr.velocity_rad_per_s) / actuator.gear_efficiency + bm * np.einsum("ik,ik->k", v.offset, v.offset))
        td, qd = tr.torque_rate_nm_per_s, tr.velocity_rad_per_s
        moving = td != 0
        if c_abs > 0:  # kinks where the motor rests, weights r·f·c_abs|τ̇_l| (eq. 7's slope is -r τ̇_l)
            zs.append(qd[moving] / td[moving])
            ws.append(f * c_abs * np.abs(td[moving]))
            a0 += f * c_abs * np.abs(v.offset[~moving]).sum(axis=0)
        for k, con in enumerate(cons):
            if isinstance(con, ElongationLimit):
                ext = max(abs(float(tr.torque_nm.min())), abs(float(tr.torque_nm.max())))
                lo_c, hi_c = (-np.inf, con.bound / ext) if ext > 0 else (-np.inf, np.inf)
                lo_c, hi_c = np.full(K, lo_c), np.full(K, hi_c)
            else:  # a per-sample limit: its own affine part, here with a column per ratio
                part = con.sample_bounds(SimpleNamespace(parts=parts))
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
    x = argmin_sorted_batch(a2, a1, z, cum, r, lo, np.maximum(lo, hi))
    x = np.where(feasible, x, np.nan)
    xf = np.where(feasible, x, 0.0)
    # Σ r w|x - z| from the cumulative sums: the kinks below x count x - z, the others z - x
    i = np.searchsorted(z, xf)
    e9 = a2 * xf**2 + a1 * xf + a0 + r * (xf * (2.0 * cum[i] - cum[-1]) - (2.0 * cwz[i] - cwz[-1]))
    e8 = np.zeros(K)
    peaks = {k: np.zeros(K) for k in ("v", "t", "u", "p")}
    viol = np.zeros(K, dtype=bool)
    act_flags = {c.name: np.zeros(K, dtype=bool) for c in cons}
    rk = actuator.resistance_ohm / actuator.torque_constant_nm_per_a
    for tr, wt, parts in per_task:
        # eqs. 7, 1 and 5 at each column's optimum from the affine parts; then the Coulomb term of eq. 1 (with
        # the package's sign convention) for the exact energy of eq. 8 and the peaks
        dq = parts.velocity.at(xf)
        tau0 = parts.torque.at(xf)
        volt0 = parts.voltage.at(xf)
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
        ext = max(abs(float(tr.torque_nm.min())), abs(float(tr.torque_nm.max())))
        peak_of = {"velocity": peak_dq, "torque": np.abs(tau0).max(axis=0), "voltage": np.abs(volt0).max(axis=0)}
        for con in cons:  # the feasibility check every design passes (friction neglected, as the constraints are)
            val = np.abs(xf) * ext if isinstance(con, ElongationLimit) else peak_of[con.part]
            viol |= feasible & (val > con.bound * (1 + FEASIBILITY_RTOL))
            act_flags[con.name] |= val >= con.bound * (1 - 1e-6)
    if viol.any():
        k = int(np.argmax(viol))
        raise RuntimeError(f"design_gear_ratios: the optimum at gear ratio {r[k]:g} violates a constraint (a bug)")
    nan = lambda a: np.where(feasible, a, np.nan)  # noqa: E731
    active = [tuple(n for n, f in act_flags.items() if f[k]) if feasible[k] else () for k in range(K)]
    return BatchDesigns(r, feasible, conflicts, x, nan(e9), nan(e8), nan(peaks["v"]), nan(peaks["t"]), nan(peaks["u"]),
                        nan(peaks["p"]), active)
