r"""The batch solver behind :func:`seadesign.selection.select_drives`: every motor × gearbox pair at once.

:func:`pair_arrays` turns a catalogue's compatible pairs into arrays of constants (one entry per
pair); :func:`solve_pairs` finds eq. 9's optimal linear spring for all of them under their limits.
The method (Gram matrices, shared kinks, pruning by bounds, blocks on threads) is described in
:mod:`seadesign.selection`.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ._cache import cached_on
from .design.exact import argmin_sorted_batch
from .design.report import FEASIBILITY_RTOL

__all__ = ["pair_arrays", "solve_pairs", "PAIR_LIMITS", "COPPER_COEFFICIENT_PER_K"]

#: Limits :func:`solve_pairs` can apply.
PAIR_LIMITS = ("velocity", "voltage", "torque", "rms_current", "gearbox", "elongation")
_NAMES = ("min_compliance", "velocity", "voltage", "torque", "rms_current", "elongation")
_QD, _QDD, _TAU, _TD, _TDD = range(5)
#: Copper's temperature coefficient, the package's (``ThermalParams`` default) [1/K].
COPPER_COEFFICIENT_PER_K = 0.00393
_COPPER = COPPER_COEFFICIENT_PER_K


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
    """``u_p^T G v_p`` per row ``p`` (rows of ``(C, 5)`` arrays), over the columns that are not all zero.

    The rows of eqs. 1, 5 and 7 use two or three of the five channels, so the form is a handful of
    column products weighted by entries of ``G`` (a ``(C, 5) @ (5, 5)`` product is slower at these shapes).
    """
    iu = np.flatnonzero(np.any(u != 0, axis=0))
    iv = iu if v is u else np.flatnonzero(np.any(v != 0, axis=0))
    out = np.zeros(u.shape[0])
    for i in iu:
        ui = u[:, i]
        for j in iv:
            if G[i, j] != 0:
                out += G[i, j] * (ui * v[:, j])
    return out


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
    r"""α-interval where ``|o_i + α s_i| <= bound`` for every sample (rows of pairs): (lo, hi) per row.

    Per sample the interval is :math:`-o_i/s_i \pm B/|s_i|`; a sample with :math:`s_i = 0` does not depend on
    the compliance and either meets the bound or empties the row's interval.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / s
        c = o * inv
        np.negative(c, out=c)
        h = np.abs(inv, out=inv)
        h *= bound[:, None]
        lo = np.subtract(c, h).max(axis=1)
        c += h
        hi = c.min(axis=1)
    still = s == 0
    rows = np.flatnonzero(still.any(axis=1))
    for k in rows:  # rare: recompute the rows with compliance-free samples
        m = ~still[k]
        bad = np.abs(o[k, still[k]]).max() > bound[k] * (1 + 1e-12)
        lo_k = np.max(-o[k, m] / s[k, m] - bound[k] / np.abs(s[k, m]), initial=-np.inf)
        hi_k = np.min(-o[k, m] / s[k, m] + bound[k] / np.abs(s[k, m]), initial=np.inf)
        lo[k], hi[k] = (np.inf, -np.inf) if bad else (lo_k, hi_k)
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
                B = p["max_speed_rad_per_s"][ix] / r[ix]  # |q̇_l - α τ̇_l| <= ω_max/r: z_i ± B/|τ̇_l,i|
                h = np.multiply.outer(B, t.u)
                lo = np.max(np.subtract(t.z, h), axis=1, initial=-np.inf)
                h += t.z
                hi = np.min(h, axis=1, initial=np.inf)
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
        # NaN without thermal data; inf past thermal runaway (no steady state)
        wind[f] = np.where(np.isnan(g), np.nan, np.where(g * _COPPER < 1, ambient_temperature_c + g / (1 - _COPPER * g),
                                                           np.inf))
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
