"""The primal side of :mod:`~seadesign.design.true_segments`: moves that keep every limit and lower eq. 8.

A dual point is made feasible (:func:`repair`), then improved one segment at a time exactly
(:func:`descend`), and, where an elongation row holds with equality, by trading two segments along it
(:func:`pair_moves`, sampled) or through a tight RMS coupling (:func:`coupled_pair_moves`). None of
these claims optimality: the dual bound does.
"""

from __future__ import annotations

import math

import numpy as np

from .intervals import in_set, minimize_pieces

__all__ = ["descend", "repair", "pair_moves", "coupled_pair_moves"]


def descend(segs, cp, alpha, obj, sweeps=60):
    """Exact coordinate descent from a point that meets the couplings: each segment's 1-D optimum, the others held.

    Minimises ``obj @ channels`` (eq. 8: ``obj = [1, 0, ...]``); returns ``(α, value)``.

    Parameters
    ----------
    segs : list of _Segment
        The segments' pieces and sets (:func:`seadesign.design.true_segments.solve` builds them).
    cp : _Couplings
        The coupling rows.
    alpha : ndarray, shape (m,)
        The start [rad/(N·m)].
    obj : ndarray, shape (K,)
        Weights of the channels in the objective.
    sweeps : int, default 60
        Most passes over the segments.
    """
    alpha = alpha.copy()
    rhs = cp.rhs()
    chans = np.array([sg.channels_at(float(x)) for sg, x in zip(segs, alpha)])  # (m, K)
    for _ in range(sweeps):
        improved = False
        for s, sg in enumerate(segs):
            best = _best_for(segs, cp, alpha, chans, s, obj, rhs)
            if best is None:
                continue
            old = float(obj @ chans[s])
            if best[1] < old - 1e-13 * max(abs(old), 1e-300):
                alpha[s] = best[0]
                chans[s] = sg.channels_at(best[0])
                improved = True
        if not improved:
            break
    return alpha, float(np.sum(chans @ obj))


def _best_for(segs, cp, alpha, chans, s, obj, rhs):
    """Segment ``s``'s exact optimum ``(x, value)`` with every other segment held, or None (nothing feasible)."""
    sg = segs[s]
    lo, hi = sg.set_lo, sg.set_hi
    if cp.nl:  # elongation: g_j,s α_s <= e_j - Σ_{t≠s} g_j,t α_t
        room = rhs[: cp.nl] - (cp.G @ alpha - cp.G[:, s] * alpha[s])
        gs = cp.G[:, s]
        caps = [room[j] / gs[j] for j in range(cp.nl) if gs[j] > 0]
        if caps:
            hi = np.minimum(hi, min(caps))
            keep = lo <= hi
            lo, hi = lo[keep], hi[keep]
    if not lo.size:
        return None
    subs = []
    for q in range(cp.n - cp.nl):  # each RMS coupling: this segment's share below what the others leave
        others = float(np.sum(chans[:, 1 + q]) - chans[s, 1 + q])
        subs.append((float(sg.a2[1 + q]), sg.A1[1 + q], sg.A0[1 + q], float(rhs[cp.nl + q] - others)))
    try:
        best = minimize_pieces(sg.pos, sg.state_of_point, float(obj @ sg.a2), obj @ sg.A1, obj @ sg.A0, lo, hi, subs)
    except ValueError:  # unbounded on this segment's set without the multipliers: keep its compliance
        return None
    return None if best is None else (best[0], best[1])


def coupled_pair_moves(segs, cp, alpha, obj, points=33, max_segments=24):
    r"""One pass of moves that trade two segments through a tight RMS coupling: one sampled, the other exact.

    Coordinate descent stalls where an RMS coupling holds with equality: lowering one segment's
    energy needs room that only another segment can give. For each ordered pair :math:`(s, t)`
    segment :math:`s` is moved over ``points`` samples of its set and :math:`t` takes its exact
    optimum given the rest (:func:`descend`'s step); the best pair that lowers the objective and
    meets every coupling is taken. A local improvement (the dual bound says how good), run only
    with quadratic couplings and at most ``max_segments`` segments (its cost grows as
    :math:`m^2`). Returns ``(α, improved)``.

    Parameters
    ----------
    segs : list of _Segment
        The segments' pieces and sets.
    cp : _Couplings
        The coupling rows.
    alpha : ndarray, shape (m,)
        The start, meeting every coupling [rad/(N·m)].
    obj : ndarray, shape (K,)
        Weights of the channels in the objective.
    points : int, default 33
        Samples of the moved segment's set.
    max_segments : int, default 24
        Above this many segments the move is not tried.
    """
    m = len(segs)
    if cp.n == cp.nl or m > max_segments or m < 2:
        return alpha, False
    rhs = cp.rhs()
    chans = np.array([sg.channels_at(float(x)) for sg, x in zip(segs, alpha)])
    per = chans @ obj
    cur = float(per.sum())
    best_total, best = cur - 1e-12 * max(abs(cur), 1e-300), None
    span = 4.0 * max(float(np.max(alpha)), 1e-9)
    for s in range(m):
        sg = segs[s]
        top = min(float(sg.set_hi[-1]), float(sg.set_lo[0]) + span)
        xs = np.linspace(float(sg.set_lo[0]), top, points)
        xs = xs[in_set(xs, sg.set_lo, sg.set_hi)]
        cs = sg.channels_many(xs)  # (K, len(xs))
        for k, x in enumerate(xs):
            a = alpha.copy()
            a[s] = x
            ch = chans.copy()
            ch[s] = cs[:, k]
            rest = float(per.sum() - per[s] + obj @ cs[:, k])
            for t in range(m):
                if t == s:
                    continue
                res = _best_for(segs, cp, a, ch, t, obj, rhs)
                if res is None:
                    continue
                total = rest - per[t] + res[1]
                if total < best_total:
                    best_total, best = total, (s, x, t, res[0])
    if best is None:
        return alpha, False
    s, x, t, y = best
    out = alpha.copy()
    out[s], out[t] = x, y
    use = cp.usage(segs, out)
    if not cp.meets(use):  # the sample's couplings with t at its optimum: checked as a whole before taking it
        return alpha, False
    return out, True


def repair(segs, cp, alpha):
    r"""``alpha`` scaled down until the elongation rows hold, each segment then moved to the nearest point of its set.

    A dual point :math:`\alpha(\lambda)` breaks the couplings by little near the best multipliers; this makes it
    a start for the descent (it may still break an RMS coupling: the caller checks).

    Parameters
    ----------
    segs : list of _Segment
        The segments' pieces and sets (:func:`seadesign.design.true_segments.solve` builds them).
    cp : _Couplings
        The coupling rows.
    alpha : ndarray, shape (m,)
        The start [rad/(N·m)].
    """
    a = alpha.copy()
    if cp.nl:
        use = cp.G @ a
        over = use > cp.e
        if np.any(over):
            a = a * float(np.min(cp.e[over] / use[over]))
    for s, sg in enumerate(segs):  # the largest point of the set at or below a_s, else the set's smallest
        below = sg.set_lo <= a[s]
        a[s] = min(a[s], float(sg.set_hi[below][-1])) if below.any() else float(sg.set_lo[0])
    return a


def pair_moves(segs, cp, alpha, obj, points=65):
    r"""One pass of moves along each tight elongation row: two segments traded against each other, sampled.

    Coordinate descent stops where a row holds with equality (a vertex of the couplings); a move
    :math:`(\alpha_s, \alpha_t) + \delta(g_t, -g_s)` keeps the row and may still lower eq. 8. The move is
    sampled on ``points`` values of :math:`\delta` over the range the other rows and both sets allow, and taken
    only if it lowers the objective and meets every coupling: a local improvement, no optimality claim.
    Returns ``(α, improved)``.

    Parameters
    ----------
    segs : list of _Segment
        The segments' pieces and sets (:func:`seadesign.design.true_segments.solve` builds them).
    cp : _Couplings
        The coupling rows.
    alpha : ndarray, shape (m,)
        The start [rad/(N·m)].
    obj : ndarray, shape (K,)
        Weights of the channels in the objective.
    points : int, default 65
        Samples of each move (three rounds, the later two around the best).
    """
    if not cp.nl:
        return alpha, False
    rhs = cp.rhs()
    improved = False
    chans = np.array([sg.channels_at(float(x)) for sg, x in zip(segs, alpha)])  # (m, K), kept up to date
    for j in range(cp.nl):
        g = cp.G[j]
        if g @ alpha < rhs[j] * (1 - 1e-9):
            continue
        live = np.flatnonzero(g > 0)
        for a_i, s in enumerate(live):
            for t in live[a_i + 1:]:
                ss, st = segs[s], segs[t]
                # δ so that both stay in their outer bounds: α_s + g_t δ in [lo_s, hi_s], α_t - g_s δ in [lo_t, hi_t]
                d_lo = max((ss.set_lo[0] - alpha[s]) / g[t], (alpha[t] - st.set_hi[-1]) / g[s])
                d_hi = min((ss.set_hi[-1] - alpha[s]) / g[t], (alpha[t] - st.set_lo[0]) / g[s])
                if not (math.isfinite(d_lo) and math.isfinite(d_hi)) or d_hi <= d_lo:
                    d_lo = max(d_lo, -abs(alpha[s]) / g[t]) if math.isfinite(d_lo) else -abs(alpha[s]) / g[t]
                    d_hi = min(d_hi, abs(alpha[t]) / g[s]) if math.isfinite(d_hi) else abs(alpha[t]) / g[s]
                    if d_hi <= d_lo:
                        continue
                cur = None
                for _ in range(3):  # the range, then twice around its best sample
                    d = np.linspace(d_lo, d_hi, points)
                    xs, xt = alpha[s] + g[t] * d, alpha[t] - g[s] * d
                    ok = in_set(xs, ss.set_lo, ss.set_hi) & in_set(xt, st.set_lo, st.set_hi)
                    cs, ct = ss.channels_many(xs), st.channels_many(xt)  # (K, points)
                    base = chans.sum(axis=0) - chans[s] - chans[t]
                    tot = base[:, None] + cs + ct
                    for r in range(cp.nl):  # the other rows with the move
                        if r != j:
                            gr = cp.G[r]
                            use = gr @ alpha + gr[s] * (xs - alpha[s]) + gr[t] * (xt - alpha[t])
                            ok &= use <= rhs[r] * (1 + 1e-12)
                    nq = cp.n - cp.nl
                    if nq:
                        ok &= np.all(tot[1:1 + nq] <= rhs[cp.nl:, None] * (1 + 1e-12), axis=0)
                    val = obj @ tot
                    if cur is None:
                        cur = float(obj @ (base + chans[s] + chans[t]))
                    if not ok.any():
                        break
                    k = int(np.argmin(np.where(ok, val, np.inf)))
                    step = d[1] - d[0]
                    if val[k] < cur - 1e-12 * max(abs(cur), 1e-300):
                        alpha = alpha.copy()
                        alpha[s], alpha[t] = xs[k], xt[k]
                        chans[s], chans[t] = cs[:, k], ct[:, k]
                        cur = float(val[k])
                        improved = True
                    d_lo, d_hi = -step, step  # around the (new) point: δ is measured from it
    return alpha, improved
