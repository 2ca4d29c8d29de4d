r"""A certified fast path for the continuous spring's stand-in: :math:`\min c^TQc + a_1^Tc + \sum_i w_i|o_i + m_ic|` on a box.

The stand-in of :mod:`~seadesign.design.continuous` is this problem plus per-sample limits. When
its optimum on the bounds alone meets every limit, that is the optimum with them; this module finds
it without an interior-point solve and certifies it by its KKT conditions (:func:`kkt_optimum`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["kkt_optimum"]


def kkt_optimum(Q, a1, w, o, m, lower, upper):
    r"""The minimiser of :math:`c^TQc + a_1^Tc + \sum_i w_i|o_i + m_ic|` on the box, with its KKT certificate, or None.

    A Huber-smoothed problem is solved by projected Newton steps with the smoothing width shrinking
    to nothing; its solution names the samples at their kink (:math:`o_i + m_ic = 0`), the other
    samples' signs and the knots at a bound. The equality-constrained QP of that pattern is then
    solved exactly, and the point is returned only if it *is* the optimum: every other sample keeps
    its sign, every kink's multiplier lies in :math:`[-w_i, w_i]` (a subgradient of its term), every
    bound's multiplier has the sign of a bound holding the point back (the KKT conditions of a
    convex problem, to round-off). Otherwise None: the caller solves the QP with Clarabel.

    Parameters
    ----------
    Q : ndarray, shape (K, K)
        The quadratic's matrix (symmetric, positive semidefinite) [J per unit², in the caller's scaled units].
    a1 : ndarray, shape (K,)
        The linear coefficients [J per unit].
    w : ndarray, shape (n,)
        The weights of the absolute values, non-negative [J per unit of ``o``].
    o : ndarray, shape (n,)
        Their offsets.
    m : ndarray, shape (n, K)
        Their rows in the variables.
    lower : float
        Lower bound of every variable.
    upper : float or None
        Upper bound of every variable (None: none).

    Returns
    -------
    ndarray or None
        The certified minimiser, or None.
    """
    K = a1.size
    up = math.inf if upper is None else upper
    c = np.clip(np.full(K, max(lower, 1e-3)), lower, up)
    delta0 = delta = max(float(np.median(np.abs(o + m @ c))), 1e-12) if o.size else 1.0

    def F(cc, delta):
        xx = o + m @ cc
        hub = np.where(np.abs(xx) <= delta, xx * xx / (2 * delta), np.abs(xx) - delta / 2)
        return float(cc @ Q @ cc + a1 @ cc + w @ hub)

    for _ in range(14):  # continuation: the smoothing width shrinks by 10 per stage
        for _ in range(15):  # projected Newton steps on the smoothed problem
            x = o + m @ c
            inner = np.abs(x) <= delta
            g = 2.0 * Q @ c + a1 + m.T @ (w * np.where(inner, x / delta, np.sign(x)))
            H = 2.0 * Q + (m[inner].T * (w[inner] / delta)) @ m[inner]
            free = ~(((c <= lower) & (g > 0)) | ((c >= up) & (g < 0)))
            if not np.any(free):
                break
            step = np.zeros(K)
            try:
                step[free] = -np.linalg.solve(H[np.ix_(free, free)], g[free])
            except np.linalg.LinAlgError:
                return None
            f0, t = F(c, delta), 1.0
            for _ in range(30):
                cn = np.clip(c + t * step, lower, up)
                if F(cn, delta) <= f0:
                    break
                t *= 0.25
            else:
                break
            moved = float(np.max(np.abs(cn - c)))
            c = cn
            if moved <= 1e-10 * (1.0 + float(np.max(np.abs(c)))):
                break
        if delta <= 1e-4 * delta0:
            out = _kkt_certify(Q, a1, w, o, m, lower, up, c, delta)
            if out is not None:
                return out
        delta *= 0.1
    return None


def _kkt_certify(Q, a1, w, o, m, lower, up, c, delta):
    """The exact optimum of the sign pattern and kink set that ``c`` names, if its KKT conditions hold; else None."""
    K = a1.size
    x = o + m @ c
    tol = 10.0 * delta + 1e-12 * (np.abs(o) + np.abs(m) @ np.abs(c))
    kink = np.abs(x) <= tol
    at_lo, at_hi = c <= lower + 1e-12 * (1.0 + abs(lower)), c >= up - 1e-12 * (1.0 + abs(up))
    s = np.sign(x)
    g = a1 + m[~kink].T @ (w[~kink] * s[~kink])
    E = np.vstack([m[kink], np.eye(K)[at_lo | at_hi]])
    e = np.concatenate([-o[kink], np.where(at_lo, lower, up)[at_lo | at_hi]])
    nE = E.shape[0]
    if nE > K or (nE and np.linalg.matrix_rank(E) < nE):
        return None
    kkt = np.block([[2.0 * Q, E.T], [E, np.zeros((nE, nE))]])
    try:
        sol = np.linalg.solve(kkt, np.concatenate([-g, e]))
    except np.linalg.LinAlgError:
        return None
    c, nu = sol[:K], sol[K:]
    x = o + m @ c
    size = np.abs(o) + np.abs(m) @ np.abs(c)
    nk = int(np.sum(kink))
    ok = (np.all(s[~kink] * x[~kink] >= -1e-12 * size[~kink])  # the other samples keep their signs
          and np.all(np.abs(nu[:nk]) <= w[kink] * (1 + 1e-9))  # kink multipliers: subgradients
          and np.all(c >= lower - 1e-12 * (1.0 + abs(lower))) and np.all(c <= up + 1e-12 * (1.0 + abs(up))))
    b = nu[nk:]
    lo_rows = at_lo[at_lo | at_hi]
    grad_scale = float(np.max(np.abs(g)) + np.max(np.abs(2.0 * Q @ c)) + 1e-300)
    ok = ok and np.all(b[lo_rows] <= 1e-9 * grad_scale) and np.all(b[~lo_rows] >= -1e-9 * grad_scale)
    return np.clip(c, lower, up) if ok else None
