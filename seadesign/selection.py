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
    in chunks of pairs on two threads.

Checks
    Every feasible optimum is re-evaluated (peaks at the compliance found) and refused beyond
    ``FEASIBILITY_RTOL``; the top candidates are designed again one by one with
    :func:`~seadesign.design.design_spring` and the same limits (the compliances must agree), and
    their eq. 8 energy with friction (:attr:`SpringDesign.energy_exact_j`) and the limits with
    Coulomb friction kept (:func:`seadesign.model.motor_torque_nm`, ``motor_velocity``, voltage)
    are reported beside eq. 9.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ._cache import cached_on
from .design.exact import argmin_sorted_batch
from .design.problem import as_tasks
from .design.report import FEASIBILITY_RTOL

__all__ = ["select_drives", "DriveSelection", "pair_arrays", "solve_pairs", "pareto_mask", "PAIR_LIMITS",
           "drive_actuator", "drive_limits"]

#: Limits :func:`select_drives` can apply.
PAIR_LIMITS = ("velocity", "voltage", "torque", "rms_current", "gearbox", "elongation")
_NAMES = ("min_compliance", "velocity", "voltage", "torque", "rms_current", "elongation")
_QD, _QDD, _TAU, _TD, _TDD = range(5)
_COPPER = 0.00393  # the package's copper coefficient (ThermalParams default) [1/K]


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


def pair_arrays(catalogue, pairs=None, *, coulomb_friction_nm: float = 0.0, output_ratio: float = 1.0,
                output_efficiency: float = 1.0) -> dict:
    """The constants of every pair as arrays (one entry per pair), in SI units.

    Parameters
    ----------
    catalogue : Catalogue
        From :func:`seadesign.catalogue.load_catalogue`.
    pairs : list of tuple, optional
        ``(motor key, gearbox key)``; default every pair of the catalogue.
    coulomb_friction_nm : float, default 0
        Added to each motor's published Coulomb friction, motor side [N·m].
    output_ratio, output_efficiency : float, default 1
        A fixed stage between the gearbox and the joint (e.g. a belt): the actuator's ratio is
        ``gearbox ratio × output_ratio``, its efficiency the product, and the gearbox's output
        torque ratings are compared with the load torque divided by ``output_ratio × output_efficiency``
        (the torque the gearbox delivers when driving). Its mass is not included.
    """
    pairs = catalogue.pairs if pairs is None else pairs
    M, G = catalogue.motors, catalogue.gearboxes
    mkeys, gkeys = list(M), list(G)
    mpos, gpos = {k: i for i, k in enumerate(mkeys)}, {k: i for i, k in enumerate(gkeys)}
    try:
        im = np.fromiter((mpos[m] for m, _ in pairs), dtype=np.intp, count=len(pairs))
        ig = np.fromiter((gpos[g] for _, g in pairs), dtype=np.intp, count=len(pairs))
    except KeyError as exc:
        raise ValueError(f"pairs: unknown motor or gearbox key {exc.args[0]!r}") from None
    recs = cached_on(catalogue, "_record_arrays", lambda: _record_arrays(M, G))
    ms, gs = recs["motor"], recs["gearbox"]

    def col(seq, attr, at):
        return seq[attr][at]

    def obj(values, at):
        return np.asarray(values, dtype=object)[at]

    r = col(gs, "ratio", ig) * output_ratio
    joint = output_ratio * output_efficiency  # gearbox output torque ratings seen at the joint
    out = {
        "motor": obj(mkeys, im), "gearbox": obj(gkeys, ig),
        "manufacturer": obj(ms["manufacturer"], im), "motor_type": obj(ms["motor_type"], im),
        "gear_ratio": r, "gearbox_ratio": col(gs, "ratio", ig),
        "efficiency": col(gs, "efficiency", ig) * output_efficiency,
        "inertia_kg_m2": col(ms, "rotor_inertia_kg_m2", im) + col(gs, "input_inertia_kg_m2", ig),
        "viscous_nm_s_per_rad": col(ms, "viscous_friction_nm_s_per_rad", im),
        "coulomb_nm": np.nan_to_num(col(ms, "coulomb_friction_nm", im), nan=0.0) + float(coulomb_friction_nm),
        "torque_constant_nm_per_a": col(ms, "torque_constant_nm_per_a", im),
        "resistance_ohm": col(ms, "model_resistance_ohm", im),
        "voltage_v": col(ms, "nominal_voltage_v", im),
        "max_speed_rad_per_s": col(ms, "speed_limit_rad_per_s", im),
        "max_torque_nm": col(ms, "max_torque_nm", im),
        "continuous_current_a": col(ms, "continuous_current_a", im),
        "thermal_resistance_k_per_w": col(ms, "thermal_resistance_k_per_w", im),
        "gearbox_continuous_nm": col(gs, "max_continuous_torque_nm", ig) * joint,
        "gearbox_intermittent_nm": col(gs, "max_intermittent_torque_nm", ig) * joint,
        "motor_mass_kg": col(ms, "mass_kg", im), "gearbox_mass_kg": col(gs, "mass_kg", ig),
        "inertia_estimated": ms["inertia_estimated"][im] | ~gs["inertia_published"][ig],
    }
    out["mass_kg"] = out["motor_mass_kg"] + out["gearbox_mass_kg"]
    out["reflected_inertia_kg_m2"] = r * r * out["inertia_kg_m2"]
    return out


def _record_arrays(M: dict, G: dict) -> dict:
    """Every field the pairs need, one array per field over the motors and over the gearboxes (cached)."""
    num_m = ("rotor_inertia_kg_m2", "viscous_friction_nm_s_per_rad", "coulomb_friction_nm", "torque_constant_nm_per_a",
             "model_resistance_ohm", "nominal_voltage_v", "speed_limit_rad_per_s", "max_torque_nm",
             "continuous_current_a", "thermal_resistance_k_per_w", "mass_kg")
    num_g = ("ratio", "efficiency", "input_inertia_kg_m2", "max_continuous_torque_nm", "max_intermittent_torque_nm",
             "mass_kg")
    ms, gs = list(M.values()), list(G.values())
    m = {a: np.array([getattr(x, a) for x in ms], dtype=float) for a in num_m}
    m.update(manufacturer=np.array([x.manufacturer for x in ms], dtype=object),
             motor_type=np.array([x.motor_type for x in ms], dtype=object),
             inertia_estimated=np.array([x.inertia_convention == "estimated" for x in ms], dtype=bool))
    g = {a: np.array([getattr(x, a) for x in gs], dtype=float) for a in num_g}
    g["inertia_published"] = np.array([x.inertia_published for x in gs], dtype=bool)
    return {"motor": m, "gearbox": g}


class _Task:
    """What the pairs need of one activity (channels, Gram matrix, torque statistics)."""

    def __init__(self, task):
        tr = task.trajectory
        self.w, self.dt, self.n, self.duration = float(task.weight), tr.dt_s, tr.n_samples, tr.duration_s
        self.X = np.ascontiguousarray(tr._block[2:])
        self.G = self.X @ self.X.T
        qd, td = self.X[_QD], self.X[_TD]
        self.moving = td != 0
        self.z = qd[self.moving] / td[self.moving]
        self.u = 1.0 / np.abs(td[self.moving])
        self.still_qd = float(np.abs(qd[~self.moving]).max(initial=0.0))
        self.still_abs_qd = float(np.abs(qd[~self.moving]).sum())
        tau = self.X[_TAU]
        self.tau_peak = float(np.abs(tau).max())
        self.tau_rms = float(np.sqrt(np.mean(tau * tau)))


def _rows(p: dict, idx):
    """Offset and slope rows (C, 5) of eqs. 1 and 5 (friction neglected) for the pairs ``idx``."""
    r, eta, J, b = p["gear_ratio"][idx], p["efficiency"][idx], p["inertia_kg_m2"][idx], p["viscous_nm_s_per_rad"][idx]
    kt, R = p["torque_constant_nm_per_a"][idx], p["resistance_ohm"][idx]
    C = r.size
    ot, st = np.zeros((C, 5)), np.zeros((C, 5))
    ot[:, _QD], ot[:, _QDD], ot[:, _TAU] = b * r, J * r, -1.0 / (r * eta)  # eq. 1: J q̈_m + b q̇_m - τ_l/(rη)
    st[:, _TD], st[:, _TDD] = -b * r, -J * r  # q̇_m = r(q̇_l - α τ̇_l), q̈_m = r(q̈_l - α τ̈_l)
    ou, su = (R / kt)[:, None] * ot, (R / kt)[:, None] * st  # eq. 5: R τ_m/k_t + k_t q̇_m
    ou[:, _QD] += kt * r
    su[:, _TD] -= kt * r
    return ot, st, ou, su


def _quad(u, G, v):
    """``u_p^T G v_p`` per row ``p`` (rows of ``(C, 5)`` arrays)."""
    return ((u @ G) * v).sum(axis=1)


def _quadratic_interval(A, B, C):
    """α-interval where ``A α² + B α + C <= 0`` (A >= 0), empty as (inf, -inf)."""
    lo, hi = np.full(A.shape, -np.inf), np.full(A.shape, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = B * B - 4.0 * A * C
        sq = np.sqrt(np.maximum(disc, 0.0))
        quad = A > 0
        # roots in the cancellation-free form
        qq = -0.5 * (B + np.copysign(sq, B))
        r1, r2 = qq / np.where(quad, A, 1.0), C / np.where(qq != 0, qq, 1.0)
        r2 = np.where(qq != 0, r2, r1)
        lo = np.where(quad, np.minimum(r1, r2), lo)
        hi = np.where(quad, np.maximum(r1, r2), hi)
        empty = quad & (disc < 0)
        lin = ~quad & (B != 0)
        lo = np.where(lin & (B < 0), -C / B, lo)
        hi = np.where(lin & (B > 0), -C / B, hi)
        empty |= ~quad & (B == 0) & (C > 0)
    return np.where(empty, np.inf, lo), np.where(empty, -np.inf, hi)


def _peak_interval(o, s, bound):
    """α-interval where ``|o_i + α s_i| <= bound`` for every sample (rows of pairs): (lo, hi) per row."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / np.abs(s)
        c = -o / s
        half = bound[:, None] * inv
        lo = np.max(np.where(s != 0, c - half, -np.inf), axis=1)
        hi = np.min(np.where(s != 0, c + half, np.inf), axis=1)
    still = s == 0
    if still.any():
        bad = (still & (np.abs(o) > bound[:, None] * (1 + 1e-12))).any(axis=1)
        lo, hi = np.where(bad, np.inf, lo), np.where(bad, -np.inf, hi)
    return lo, hi


def solve_pairs(p: dict, tasks, *, limits=PAIR_LIMITS, max_elongation_rad=None, max_winding_temperature_c=None,
                ambient_temperature_c: float = 25.0, chunk: int = 4096, n_threads: int = 2,
                progress: bool = True) -> dict:
    """Eq. 9's optimal linear spring for every pair of :func:`pair_arrays` at once.

    Parameters
    ----------
    p : dict
        Pair arrays (:func:`pair_arrays`).
    tasks : list of Task
        The activities (``seadesign.design.problem.as_tasks``).
    limits : sequence of str
        A subset of :data:`PAIR_LIMITS`.
    max_elongation_rad : float, optional
        Spring elongation limit [rad].
    max_winding_temperature_c : float, optional
        Steady winding temperature limit (eq. 6) [°C]; MGDB publishes none.
    ambient_temperature_c : float, default 25
        [°C].
    chunk : int, default 4096
        Pairs per block of the :math:`O(n)` work.
    n_threads : int, default 2
        Threads for the blocks (numpy releases the GIL).
    progress : bool, default True
        A tqdm bar over the blocks.

    Returns
    -------
    dict
        Arrays per pair: ``feasible``, ``reason`` (pruning or conflicting limit, "" if feasible),
        ``binding`` (active limits), ``compliance_rad_per_nm``, ``energy_j`` (eq. 9, weighted mean per
        cycle), ``rms_current_a`` (activity mix, friction neglected), ``winding_steady_c``, the
        peaks ``peak_velocity_rad_per_s``, ``peak_voltage_v``, and ``counts`` of the pruning stages.
    """
    from tqdm import tqdm

    P = p["gear_ratio"].size
    T = [_Task(t) for t in tasks]
    wsum = sum(t.w for t in T)
    lim = set(limits)
    los = np.full((len(_NAMES), P), -np.inf)
    his = np.full((len(_NAMES), P), np.inf)
    los[0] = 0.0  # compliance is non-negative
    reason = np.full(P, "", dtype=object)
    alive = np.isfinite(p["efficiency"])
    reason[~alive] = "no efficiency published"
    counts = {"pairs": P, "no_efficiency": int((~alive).sum())}
    if "gearbox" in lim:
        cont = np.zeros(P, dtype=bool)
        inter = np.zeros(P, dtype=bool)
        for t in T:
            cont |= t.tau_rms > p["gearbox_continuous_nm"]
            inter |= t.tau_peak > p["gearbox_intermittent_nm"]
        for name, bad in (("gearbox continuous torque < RMS load torque", cont),
                          ("gearbox intermittent torque < peak load torque", inter & ~cont)):
            bad = bad & alive
            reason[bad] = name
            alive &= ~bad
            counts[name] = int(bad.sum())
    if max_elongation_rad is not None and "elongation" in lim:
        his[5] = min(max_elongation_rad / t.tau_peak if t.tau_peak > 0 else np.inf for t in T)
    # O(1) per pair: the RMS limits from each activity's Gram matrix
    ot, st, ou, su = _rows(p, slice(None))
    kt = p["torque_constant_nm_per_a"]
    irms = p["continuous_current_a"].copy() if "rms_current" in lim else np.full(P, np.inf)
    if max_winding_temperature_c is not None and "rms_current" in lim:
        dT = max_winding_temperature_c - ambient_temperature_c
        rth = p["thermal_resistance_k_per_w"]
        with np.errstate(invalid="ignore"):
            i_th = np.sqrt(dT / (rth * p["resistance_ohm"] * (1 + _COPPER * dT)))
        irms = np.fmin(irms, np.where(np.isfinite(rth), i_th, np.inf))
    e_qd, e_td = np.eye(5)[_QD], np.eye(5)[_TD]
    r = p["gear_ratio"]
    bounds = {}
    for t in T:
        n = t.n
        sGs, oGs, oGo = _quad(st, t.G, st), _quad(ot, t.G, st), _quad(ot, t.G, ot)
        if np.isfinite(irms).any():
            lo, hi = _quadratic_interval(sGs, 2 * oGs, oGo - n * (kt * np.where(np.isfinite(irms), irms, 0.0)) ** 2)
            lo, hi = np.where(np.isfinite(irms), lo, -np.inf), np.where(np.isfinite(irms), hi, np.inf)
            los[4], his[4] = np.maximum(los[4], lo), np.minimum(his[4], hi)
        for k, name, (o, s), B in ((2, "voltage", (ou, su), p["voltage_v"]),
                                   (1, "velocity", (r[:, None] * e_qd, -r[:, None] * e_td), p["max_speed_rad_per_s"])):
            if name not in lim:
                continue
            Bf = np.where(np.isfinite(B), B, 0.0)
            lo, hi = _quadratic_interval(_quad(s, t.G, s), 2 * _quad(o, t.G, s), _quad(o, t.G, o) - n * Bf ** 2)
            lo, hi = np.where(np.isfinite(B), lo, -np.inf), np.where(np.isfinite(B), hi, np.inf)
            bounds.setdefault(name, [np.full(P, -np.inf), np.full(P, np.inf)])
            bounds[name][0] = np.maximum(bounds[name][0], lo)
            bounds[name][1] = np.minimum(bounds[name][1], hi)
    # pruning by bounds: the exact RMS current and elongation intervals, the RMS envelopes of the peak limits
    lo_all, hi_all = los.max(axis=0), his.min(axis=0)
    for name, (lo, hi) in bounds.items():
        lo_all, hi_all = np.maximum(lo_all, lo), np.minimum(hi_all, hi)
    pruned = alive & ~(lo_all <= hi_all * (1 + 1e-12) + 1e-15)
    names = list(_NAMES) + [n_ + " (RMS bound)" for n_ in bounds]
    L = np.vstack([los] + [b[0][None, :] for b in bounds.values()])
    H = np.vstack([his] + [b[1][None, :] for b in bounds.values()])
    reason[pruned] = ["bound: " + c for c in _conflicts(L[:, pruned], H[:, pruned], names)]
    counts["pruned_by_bounds"] = int(pruned.sum())
    alive &= ~pruned
    # O(n) per surviving pair: the peak limits, in blocks
    idx = np.flatnonzero(alive)
    blocks = [idx[k:k + chunk] for k in range(0, idx.size, chunk)]
    use_torque = "torque" in lim and np.isfinite(p["max_torque_nm"][idx]).any()

    def block(ix):
        out = []
        otb, stb, oub, sub = ot[ix], st[ix], ou[ix], su[ix]
        for t in T:
            res = {}
            if "velocity" in lim:
                B = p["max_speed_rad_per_s"][ix] / r[ix]  # |q̇_l - α τ̇_l| <= ω_max/r
                lo = np.max(t.z[None, :] - B[:, None] * t.u[None, :], axis=1, initial=-np.inf)
                hi = np.min(t.z[None, :] + B[:, None] * t.u[None, :], axis=1, initial=np.inf)
                bad = t.still_qd > B * (1 + 1e-12)
                res[1] = (np.where(bad, np.inf, lo), np.where(bad, -np.inf, hi))
            if "voltage" in lim:
                res[2] = _peak_interval(oub @ t.X, sub @ t.X, p["voltage_v"][ix])
            if use_torque:
                tm = p["max_torque_nm"][ix]
                lo, hi = _peak_interval(otb @ t.X, stb @ t.X, np.where(np.isfinite(tm), tm, 1e300))
                res[3] = (lo, hi)
            out.append(res)
        return ix, out

    with ThreadPoolExecutor(max_workers=max(1, int(n_threads))) as pool:
        for ix, out in tqdm(pool.map(block, blocks), total=len(blocks), disable=not progress,
                            desc=f"{P} pairs: peak limits of {idx.size} survivors"):
            for res in out:
                for k, (lo, hi) in res.items():
                    los[k, ix], his[k, ix] = np.maximum(los[k, ix], lo), np.minimum(his[k, ix], hi)
    lo_all, hi_all = los.max(axis=0), his.min(axis=0)
    infeasible = alive & ~(lo_all <= hi_all * (1 + 1e-12) + 1e-15)
    reason[infeasible] = _conflicts(los[:, infeasible], his[:, infeasible], list(_NAMES))
    counts["infeasible_peak_limits"] = int(infeasible.sum())
    feas = alive & ~infeasible
    counts["feasible"] = int(feas.sum())
    # eq. 9 for the feasible pairs: quadratic forms of the Gram matrices, kinks shared
    f = np.flatnonzero(feas)
    otf, stf = ot[f], st[f]
    km2 = kt[f] ** 2 / p["resistance_ohm"][f]
    bm, rf, mu, eta = p["viscous_nm_s_per_rad"][f], r[f], p["coulomb_nm"][f], p["efficiency"][f]
    a2, a1, a0 = np.zeros(f.size), np.zeros(f.size), np.zeros(f.size)
    c1 = mu * (1.0 + 2.0 * bm / km2)  # eq. 9's Coulomb weight per unit ratio (seadesign.energy._coulomb_weights)
    zs, ws = [], []
    for t in T:
        vw = bm * rf * rf
        fw = t.w * t.dt
        a2 += fw * (_quad(stf, t.G, stf) / km2 + vw * t.G[_TD, _TD])
        a1 += fw * (2.0 * _quad(otf, t.G, stf) / km2 - 2.0 * vw * t.G[_QD, _TD])
        a0 += fw * (_quad(otf, t.G, otf) / km2 - t.G[_TAU, _QD] / eta + vw * t.G[_QD, _QD])
        a0 += fw * (t.n * mu * mu / km2 + c1 * rf * t.still_abs_qd)
        zs.append(t.z)
        ws.append(fw / t.u)
    z, w = np.concatenate(zs), np.concatenate(ws)
    order = np.argsort(z, kind="stable")
    z, w = z[order], w[order]
    cum, cwz = np.concatenate(([0.0], np.cumsum(w))), np.concatenate(([0.0], np.cumsum(w * z)))
    scale = rf * c1
    lo_f, hi_f = lo_all[f], np.maximum(lo_all[f], hi_all[f])
    x = argmin_sorted_batch(a2, a1, z, cum, scale, lo_f, hi_f)
    i = np.searchsorted(z, x)
    e9 = a2 * x * x + a1 * x + a0 + scale * (x * (2.0 * cum[i] - cum[-1]) - (2.0 * cwz[i] - cwz[-1]))
    comp = np.full(P, np.nan)
    energy = np.full(P, np.nan)
    comp[f], energy[f] = x, e9 / wsum
    # the check every reported optimum passes, and what binds
    pk_v, pk_u, ms_i, share = np.zeros(f.size), np.zeros(f.size), np.zeros(f.size), 0.0
    irms_f = np.full(f.size, 0.0)
    for t in T:
        vel = np.abs(rf[:, None] * (t.X[_QD][None, :] - x[:, None] * t.X[_TD][None, :])).max(axis=1)
        volt = np.abs(ou[f] @ t.X + x[:, None] * (su[f] @ t.X)).max(axis=1)
        i2 = (x * x * _quad(stf, t.G, stf) + 2 * x * _quad(otf, t.G, stf) + _quad(otf, t.G, otf)) / (t.n * kt[f] ** 2)
        pk_v, pk_u = np.maximum(pk_v, vel), np.maximum(pk_u, volt)
        irms_f = np.maximum(irms_f, np.sqrt(np.maximum(i2, 0.0)))
        ms_i += t.w * t.duration * i2
        share += t.w * t.duration
    tol = 1 + FEASIBILITY_RTOL
    broken = (("velocity" in lim) & (pk_v > p["max_speed_rad_per_s"][f] * tol)) | \
             (("voltage" in lim) & (pk_u > p["voltage_v"][f] * tol)) | (irms_f > irms[f] * tol)
    if broken.any():
        k = f[int(np.argmax(broken))]
        raise RuntimeError(f"select_drives: the optimum of pair {p['motor'][k]} + {p['gearbox'][k]} breaks a limit "
                           "beyond FEASIBILITY_RTOL; not reported")
    binding = np.full(P, "", dtype=object)
    close = lambda a, b: np.isfinite(b) & (np.abs(a - b) <= 1e-9 * np.abs(b) + 1e-15)  # noqa: E731
    masks = np.zeros(f.size, dtype=np.int64)
    for k in range(len(_NAMES)):
        masks |= (close(x, los[k, f]) | close(x, his[k, f])).astype(np.int64) << k
    names = {}
    for mval in np.unique(masks):
        names[mval] = ", ".join(_NAMES[k] for k in range(len(_NAMES)) if mval >> k & 1) or "none"
    binding[f] = [names[m] for m in masks]
    rms_mix = np.full(P, np.nan)
    rms_mix[f] = np.sqrt(ms_i / share)
    wind = np.full(P, np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        g = rms_mix[f] ** 2 * p["resistance_ohm"][f] * p["thermal_resistance_k_per_w"][f]
        wind[f] = np.where(g * _COPPER < 1, ambient_temperature_c + g / (1 - _COPPER * g), np.inf)
    peak_v, peak_u = np.full(P, np.nan), np.full(P, np.nan)
    peak_v[f], peak_u[f] = pk_v, pk_u
    return {"feasible": feas, "reason": reason, "binding": binding, "compliance_rad_per_nm": comp, "energy_j": energy,
            "rms_current_a": rms_mix, "winding_steady_c": wind, "peak_velocity_rad_per_s": peak_v,
            "peak_voltage_v": peak_u, "rms_current_limit_a": irms, "counts": counts}


def _conflicts(L, H, names) -> list:
    """Per column, the limits whose intervals cannot meet: one empty on its own, or the two that cross."""
    if L.shape[1] == 0:
        return []
    own = L > H * (1 + 1e-12) + 1e-15
    code = np.where(own.any(axis=0), own.argmax(axis=0) * (len(names) + 1) + len(names),
                    L.argmax(axis=0) * (len(names) + 1) + H.argmin(axis=0))
    text = {}
    for c in np.unique(code):
        a, b = divmod(int(c), len(names) + 1)
        text[c] = names[a] if b == len(names) else ", ".join(dict.fromkeys((names[a], names[b])))
    return [text[c] for c in code]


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
        As :func:`pair_arrays`.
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
        with eq. 9 and eq. 8 (friction kept) energies and the limits with Coulomb friction kept.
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
                  progress: bool = True, n_threads: int = 2) -> DriveSelection:
    r"""Co-select motor, gearbox and linear series spring over every compatible pair of the catalogues.

    Parameters
    ----------
    tasks : LoadTrajectory, Task or sequence of them
        The activities (one cycle each), e.g. :func:`seadesign.data.gait`.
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
        A fixed stage between gearbox and joint (:func:`pair_arrays`), e.g. a belt.
    limits : sequence of str, default :data:`PAIR_LIMITS`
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
        Candidates re-designed with :func:`~seadesign.design.design_spring` for ``ranking``; the Pareto
        fronts' points are re-designed too.
    direction_dependent : bool, default False
        In ``ranking``, also the exact design with the gearbox efficiency direction-dependent
        (:meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency`), its eq. 8 energy.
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
                      n_threads=n_threads, progress=progress)
    t_solve = time.perf_counter()
    counts.update({k: v for k, v in res.pop("counts").items() if k != "pairs"})
    counts["pairs_searched"] = int(keep.sum())
    cols = ["motor", "gearbox", "manufacturer", "motor_type", "gearbox_ratio", "gear_ratio", "efficiency", "mass_kg",
            "reflected_inertia_kg_m2", "inertia_estimated"]
    table = pd.DataFrame({c: sub[c] for c in cols})
    for k in ("feasible", "reason", "binding", "compliance_rad_per_nm", "energy_j", "rms_current_a",
              "winding_steady_c", "peak_velocity_rad_per_s", "peak_voltage_v"):
        table[k] = res[k]
    feas = table[table["feasible"]]
    best = feas.loc[feas.groupby("motor", sort=False)["energy_j"].idxmin()].sort_values("energy_j")
    pm = feas[pareto_mask(feas["energy_j"].to_numpy(), feas["mass_kg"].to_numpy())].sort_values("mass_kg")
    pi = feas[pareto_mask(feas["energy_j"].to_numpy(), feas["reflected_inertia_kg_m2"].to_numpy())]
    pi = pi.sort_values("reflected_inertia_kg_m2")
    cand = list(dict.fromkeys(list(best.index[:top]) + list(pm.index) + list(pi.index)))
    ranking = _verify(cat, table, cand, task_list, limits, max_elongation_rad, dict(coulomb_friction_nm=coulomb_friction_nm,
                      **stage), res["rms_current_limit_a"], direction_dependent)
    t_ver = time.perf_counter()
    elapsed = {"pair_arrays": t_load - t0, "batch_search": t_solve - t_load, "verification": t_ver - t_solve,
               "total": t_ver - t0}
    return DriveSelection(table, best, ranking, pm, pi, counts, elapsed)


def _tasks(tasks, weights):
    """``as_tasks`` with errors naming ``tasks`` (the argument of the function called)."""
    try:
        return as_tasks(tasks, weights)
    except (TypeError, ValueError) as exc:
        msg = str(exc)
        raise type(exc)(msg.replace("traj must", "tasks must", 1) if msg.startswith("traj") else f"tasks: {msg}") from None


def _verify(cat, table, rows, tasks, limits, max_elongation_rad, model_kw, irms_limits, direction_dependent):
    """Each candidate designed again with design_spring (same limits): compliances agree, eq. 8 and friction kept."""
    import pandas as pd

    from .design import design_spring
    from .model import motor_current_a, motor_torque_nm, motor_velocity_rad_per_s

    out = []
    for k in rows:
        row = table.loc[k]
        act = drive_actuator(cat, row["motor"], row["gearbox"], **model_kw)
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
        for t in tasks:
            tr = t.trajectory
            v = motor_velocity_rad_per_s(tr, act, d.spring)
            tq = motor_torque_nm(tr, act, d.spring, friction=True)
            i = motor_current_a(tr, act, d.spring, friction=True)
            u = act.resistance_ohm * i + act.torque_constant_nm_per_a * v
            fr["peak_velocity_friction"] = max(fr["peak_velocity_friction"], float(np.abs(v).max()))
            fr["peak_torque_friction"] = max(fr["peak_torque_friction"], float(np.abs(tq).max()))
            fr["peak_voltage_friction"] = max(fr["peak_voltage_friction"], float(np.abs(u).max()))
        entry = {"motor": row["motor"], "gearbox": row["gearbox"], "gear_ratio": row["gear_ratio"],
                 "mass_kg": row["mass_kg"], "reflected_inertia_kg_m2": row["reflected_inertia_kg_m2"],
                 "compliance_mrad_per_nm": 1e3 * c, "compliance_gap": gap, "energy_eq9_j": d.energy_convex_j / wsum,
                 "energy_eq8_j": d.energy_exact_j / wsum, "binding": ", ".join(d.active_constraints) or "none",
                 "batch_binding": row["binding"], "voltage_limit_v": kw.get("max_voltage_v", math.nan),
                 "speed_limit_rad_per_s": kw.get("max_velocity_rad_per_s", math.nan),
                 "rms_current_a": row["rms_current_a"], "winding_steady_c": row["winding_steady_c"], **fr}
        if direction_dependent:
            dd = design_spring(tasks, act.with_gear_efficiency(float(row["efficiency"]), True), **kw)
            entry["energy_eq8_direction_dependent_j"] = dd.energy_exact_j / wsum
        out.append(entry)
    rank = pd.DataFrame(out)
    return rank.sort_values("energy_eq9_j").reset_index(drop=True) if not rank.empty else rank
