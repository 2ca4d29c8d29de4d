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
from ._pair_kernels import (_NAMES, _PILOT, _Eq9, _GramForms, _PeakLimits, _Task, _conflicts, _meets,
                            _quadratic_interval, _rows)
from .design.report import FEASIBILITY_RTOL

__all__ = ["pair_arrays", "solve_pairs", "PAIR_LIMITS", "COPPER_COEFFICIENT_PER_K"]

#: Limits :func:`solve_pairs` can apply.
PAIR_LIMITS = ("velocity", "voltage", "torque", "rms_current", "gearbox", "elongation")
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
    M, G = catalogue.motors, catalogue.gearboxes
    mkeys, gkeys, mpos, gpos = cached_on(catalogue, "_record_positions", lambda: (
        np.array(list(M), dtype=object), np.array(list(G), dtype=object), {k: i for i, k in enumerate(M)},
        {k: i for i, k in enumerate(G)}))

    def positions(pairs):
        try:
            return (np.fromiter((mpos[m] for m, _ in pairs), dtype=np.intp, count=len(pairs)),
                    np.fromiter((gpos[g] for _, g in pairs), dtype=np.intp, count=len(pairs)))
        except KeyError as exc:
            raise ValueError(f"pairs: unknown motor or gearbox key {exc.args[0]!r}") from None

    if pairs is None:  # every pair: positions kept on the (frozen) catalogue, made again if its list changed length
        n, im, ig = cached_on(catalogue, "_pair_positions", lambda: (len(catalogue.pairs), *positions(catalogue.pairs)))
        if n != len(catalogue.pairs):
            im, ig = positions(catalogue.pairs)
            object.__setattr__(catalogue, "_pair_positions", (len(catalogue.pairs), im, ig))
        pairs = catalogue.pairs
    else:
        im, ig = positions(pairs)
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

def solve_pairs(p: dict, tasks, *, limits=PAIR_LIMITS, max_elongation_rad=None, max_winding_temperature_c=None,
                ambient_temperature_c: float = 25.0, direction_dependent: bool = False, chunk: int = 4096,
                n_threads: int = 2, progress: bool = True) -> dict:
    r"""Eq. 9's optimal linear spring for every pair of :func:`pair_arrays` at once.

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
    direction_dependent : bool, default False
        Each pair's efficiency :math:`\eta` as
        :meth:`~seadesign.parameters.ActuatorParams.with_gear_efficiency` ``(η, True)`` models it (η driving,
        1/η back-driven): the constant :math:`\bar\eta = 2\eta/(1+\eta^2)` in eqs. 1 and 5 and in the limits,
        and eq. 9's per-sample Coulomb level :math:`\mu_i = \mu + c_l|\tau_{l,i}|/r`,
        :math:`c_l = (1/\eta - \eta)/2` — exactly the program ``design_spring`` solves for that actuator.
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
        ``binding`` (limits within 1e-6 of their bound at the optimum, as ``design_spring`` reports them),
        ``compliance_rad_per_nm``, ``energy_j`` (eq. 9, weighted mean per cycle), ``rms_current_a``
        (activity mix, friction neglected), ``winding_steady_c``, the peaks ``peak_velocity_rad_per_s``,
        ``peak_voltage_v``, ``peak_torque_nm``, and ``counts`` of the stages.

    Notes
    -----
    The peak limits: the intervals of a pilot set of pairs (every sample) name the samples that set their
    ends; the intervals of every pair on those samples only contain its feasible set (fewer constraints),
    so an empty one proves the pair infeasible, and where the optimum over it meets the limits at every
    sample it is the optimum over the feasible set. Pairs whose optimum breaks a limit at some sample are
    solved again on every sample (``counts["solved_on_every_sample"]``). Feasibility, the optima and
    what binds are therefore those of every sample; the reason of a pair found infeasible on the pilot's
    samples names limits in conflict there, hence on every sample.
    """
    from tqdm import tqdm

    P = p["gear_ratio"].size
    T = [_Task(t) for t in tasks]
    wsum = sum(t.w for t in T)
    lim = set(limits)
    eta_rated = p["efficiency"]
    if direction_dependent:  # ActuatorParams.with_gear_efficiency(eta, True)
        with np.errstate(invalid="ignore", divide="ignore"):
            eta, cl = np.minimum(1.0, 2.0 * eta_rated / (1.0 + eta_rated ** 2)), 0.5 * (1.0 / eta_rated - eta_rated)
    else:
        eta, cl = eta_rated, np.zeros(P)
    los = np.full((len(_NAMES), P), -np.inf)
    his = np.full((len(_NAMES), P), np.inf)
    los[0] = 0.0  # compliance is non-negative
    reason = np.full(P, "", dtype=object)
    alive = np.isfinite(eta_rated)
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
    ot, st, ou, su = _rows(p, eta, slice(None))
    kt = p["torque_constant_nm_per_a"]
    irms = p["continuous_current_a"].copy() if "rms_current" in lim else np.full(P, np.inf)
    if max_winding_temperature_c is not None and "rms_current" in lim:
        dT = max_winding_temperature_c - ambient_temperature_c
        rth = p["thermal_resistance_k_per_w"]
        with np.errstate(invalid="ignore"):
            i_th = np.sqrt(dT / (rth * p["resistance_ohm"] * (1 + _COPPER * dT)))
        irms = np.fmin(irms, np.where(np.isfinite(rth), i_th, np.inf))
    A = np.flatnonzero(alive)
    forms = [_GramForms(p, eta, t, A, P) for t in T]
    bounds = {}
    for t, fm in zip(T, forms):
        n = t.n
        if np.isfinite(irms[A]).any():
            ik = kt[A] * np.where(np.isfinite(irms[A]), irms[A], 0.0)
            lo, hi = _quadratic_interval(fm.sGs[A], 2 * fm.oGs[A], fm.oGo[A] - n * ik ** 2)
            fin = np.isfinite(irms[A])
            los[4, A], his[4, A] = np.maximum(los[4, A], np.where(fin, lo, -np.inf)), \
                np.minimum(his[4, A], np.where(fin, hi, np.inf))
        for name, (ss, os_, oo), B in (("voltage", fm.voltage(p, A), p["voltage_v"][A]),
                                       ("velocity", fm.velocity(p, A), p["max_speed_rad_per_s"][A])):
            if name not in lim:
                continue
            fin = np.isfinite(B)
            lo, hi = _quadratic_interval(ss, 2 * os_, oo - n * np.where(fin, B, 0.0) ** 2)
            b = bounds.setdefault(name, [np.full(P, -np.inf), np.full(P, np.inf)])
            b[0][A] = np.maximum(b[0][A], np.where(fin, lo, -np.inf))
            b[1][A] = np.minimum(b[1][A], np.where(fin, hi, np.inf))
    # pruning by bounds: the exact RMS current and elongation intervals, the RMS envelopes of the peak limits
    lo_all, hi_all = los.max(axis=0), his.min(axis=0)
    for name, (lo, hi) in bounds.items():
        lo_all, hi_all = np.maximum(lo_all, lo), np.minimum(hi_all, hi)
    pruned = alive & ~_meets(lo_all, hi_all)
    names = list(_NAMES) + [n_ + " (RMS bound)" for n_ in bounds]
    L = np.vstack([los] + [b[0][None, :] for b in bounds.values()])
    H = np.vstack([his] + [b[1][None, :] for b in bounds.values()])
    reason[pruned] = _conflicts(L[:, pruned], H[:, pruned], names, "bound: ")
    counts["pruned_by_bounds"] = int(pruned.sum())
    alive &= ~pruned
    # the peak limits of the survivors: on the samples that bound a pilot set, then checked on every sample
    idx = np.flatnonzero(alive)
    use_torque = "torque" in lim and np.isfinite(p["max_torque_nm"][idx]).any()
    peak = _PeakLimits(p, T, lim, use_torque, (ot, st, ou, su))
    blocks = lambda ix: [ix[k:k + chunk] for k in range(0, ix.size, chunk)]  # noqa: E731
    bar = tqdm(total=0, disable=not progress, desc=f"{P} pairs: peak limits of {idx.size} survivors")
    with ThreadPoolExecutor(max_workers=max(1, int(n_threads))) as pool:
        def run(fn, ix):
            bs = blocks(ix)
            bar.total += len(bs)
            bar.refresh()
            for out in pool.map(fn, bs):
                bar.update()
                yield out

        if idx.size:
            peak.pick_samples(idx[np.unique(np.linspace(0, idx.size - 1, min(idx.size, _PILOT)).astype(np.intp))])
        for ix, res in run(peak.intervals, idx):
            for k, (lo, hi) in res.items():
                los[k, ix], his[k, ix] = np.maximum(los[k, ix], lo), np.minimum(his[k, ix], hi)
        lo_all, hi_all = los.max(axis=0), his.min(axis=0)
        infeasible = alive & ~_meets(lo_all, hi_all)
        reason[infeasible] = _conflicts(los[:, infeasible], his[:, infeasible], list(_NAMES))
        cand = np.flatnonzero(alive & ~infeasible)
        eq9 = _Eq9(p, T, forms, eta, cl, cand)
        x = eq9.argmin(lo_all[cand], np.maximum(lo_all[cand], hi_all[cand]))
        pk = np.vstack([out for _, out in run(lambda ix: (ix, peak.at(ix, x[np.searchsorted(cand, ix)])), cand)]).T \
            if cand.size else np.zeros((3, 0))
        redo = ~peak.met(cand, pk, 1e-12)  # an optimum over the pilot's samples that breaks a limit elsewhere
        counts["solved_on_every_sample"] = int(redo.sum())
        rx = cand[redo]
        for ix, res in run(lambda ix: peak.intervals(ix, every_sample=True), rx):
            for k, (lo, hi) in res.items():  # the exact intervals replace those of the pilot's samples
                los[k, ix], his[k, ix] = lo, hi
        lo_r, hi_r = los[:, rx].max(axis=0), his[:, rx].min(axis=0)
        bad = ~_meets(lo_r, hi_r)
        reason[rx[bad]] = _conflicts(los[:, rx[bad]], his[:, rx[bad]], list(_NAMES))
        infeasible[rx[bad]] = True
        ok_r = np.flatnonzero(redo)[~bad]
        if ok_r.size:
            x[ok_r] = eq9.argmin(lo_r[~bad], np.maximum(lo_r[~bad], hi_r[~bad]), ok_r)
            pk[:, ok_r] = np.vstack([out for _, out in run(lambda ix: (ix, peak.at(ix, x[np.searchsorted(cand, ix)])),
                                                                cand[ok_r])]).T
    bar.close()
    counts["infeasible_peak_limits"] = int(infeasible.sum())
    keep = ~infeasible[cand]
    f, x, pk = cand[keep], x[keep], pk[:, keep]
    feas = np.zeros(P, dtype=bool)
    feas[f] = True
    counts["feasible"] = int(f.size)
    e9 = eq9.energy(x, keep)
    comp, energy = np.full(P, np.nan), np.full(P, np.nan)
    comp[f], energy[f] = x, e9 / wsum
    # the check every reported optimum passes (every sample), and what binds
    ms_i, share, irms_f = np.zeros(f.size), 0.0, np.zeros(f.size)
    for t, fm in zip(T, forms):
        i2 = (x * x * fm.sGs[f] + 2 * x * fm.oGs[f] + fm.oGo[f]) / (t.n * kt[f] ** 2)
        irms_f = np.maximum(irms_f, np.sqrt(np.maximum(i2, 0.0)))
        ms_i += t.w * t.duration * i2
        share += t.w * t.duration
    if not (peak.met(f, pk, FEASIBILITY_RTOL).all() and (irms_f <= irms[f] * (1 + FEASIBILITY_RTOL)).all()):
        k = f[int(np.argmin(peak.met(f, pk, FEASIBILITY_RTOL) & (irms_f <= irms[f] * (1 + FEASIBILITY_RTOL))))]
        raise RuntimeError(f"select_drives: the optimum of pair {p['motor'][k]} + {p['gearbox'][k]} breaks a limit "
                           "beyond FEASIBILITY_RTOL; not reported")
    tau_peak = max(t.tau_peak for t in T)
    values = {1: (pk[0], p["max_speed_rad_per_s"][f]), 2: (pk[1], p["voltage_v"][f]),
              3: (pk[2], p["max_torque_nm"][f]), 4: (irms_f, irms[f]), 5: (x * tau_peak, max_elongation_rad)}
    masks = (x <= 1e-15).astype(np.int64)  # at zero compliance
    for k, (v, b) in values.items():
        if _NAMES[k] in lim and b is not None and not (k == 3 and not use_torque):
            masks |= (np.isfinite(b) & (v >= b * (1 - 1e-6))).astype(np.int64) << k
    binding = np.full(P, "", dtype=object)
    text = {m: ", ".join(_NAMES[k] for k in range(len(_NAMES)) if m >> k & 1) or "none" for m in np.unique(masks)}
    binding[f] = [text[m] for m in masks]
    out = {"feasible": feas, "reason": reason, "binding": binding, "compliance_rad_per_nm": comp, "energy_j": energy,
           "rms_current_limit_a": irms, "counts": counts}
    for key, v in (("rms_current_a", np.sqrt(ms_i / share) if share else ms_i), ("peak_velocity_rad_per_s", pk[0]),
                   ("peak_voltage_v", pk[1]), ("peak_torque_nm", pk[2])):
        out[key] = np.full(P, np.nan)
        out[key][f] = v
    out["winding_steady_c"] = np.full(P, np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        g = out["rms_current_a"][f] ** 2 * p["resistance_ohm"][f] * p["thermal_resistance_k_per_w"][f]
        # NaN without thermal data; inf past thermal runaway (no steady state)
        out["winding_steady_c"][f] = np.where(np.isnan(g), np.nan, np.where(
            g * _COPPER < 1, ambient_temperature_c + g / (1 - _COPPER * g), np.inf))
    return out
