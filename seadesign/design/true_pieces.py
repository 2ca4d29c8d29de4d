r"""Eq. 8's pieces from per-trajectory prefix sums: for one actuator, or for many gear ratios at once.

With the standstill windows of :mod:`~seadesign.design.true_model` sorted (their order does not
depend on the actuator), eq. 8 of a linear spring
is :math:`a_2\alpha^2 + a_{1,k}\alpha + a_{0,k}` in state ``k`` (``k`` events passed). Sample *i*'s
Coulomb sign changes by :math:`-b_i` at each of its two events (:math:`b_i` its sign below the
window), so with :math:`\mu_i = \mu_t + \lambda|\tau_{l,i}|` (:math:`\lambda = c_l/r`) and the
channel rows of eqs. 7 and 1 (:math:`u_i = u\cdot X_i`, :math:`v_i = v\cdot X_i`,
:math:`T_{0,i} = t_0\cdot X_i`, :math:`T_{1,i} = t_1\cdot X_i` over the five load channels
:math:`X_i`, :func:`seadesign.affine.affine_rows`) the changes at an event are

.. math:: \Delta a_1 = -w\mu_i b_i\,g_1\cdot X_i,\qquad
          \Delta a_0 = -w\mu_i b_i\,g_0\cdot X_i + \kappa\,w\mu_i^2/k_m^2,

:math:`g_1 = 2t_1/k_m^2 + v`, :math:`g_0 = 2t_0/k_m^2 + u`, :math:`\kappa = -1` entering and
:math:`+1` leaving a window. Both are linear in a handful of per-event channels
(:math:`b X`, :math:`\kappa`, and, for a load-dependent Coulomb level, :math:`b|\tau_l|X`,
:math:`\kappa|\tau_l|`, :math:`\kappa\tau_l^2`) whose prefix sums depend on the trajectory alone
(:class:`EventSums`, cached). So every state's coefficients are one matrix product with an
actuator's (or ``K`` gear ratios') coefficient rows, and the value below every window is a
quadratic form of the channels' Gram matrix. :func:`sweep` solves ``K`` ratios at once with
:func:`~seadesign.design.intervals.minimize_rows` and checks every design by one evaluation of
eqs. 7 and 1 (the model's kernels) over all ratios.
"""

from __future__ import annotations

import math

import numpy as np

from ..model import _coulomb_level, _eq1, _eq5, _eq7, _power, _sign
from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .drive_limits import CurrentLimit
from .errors import InfeasibleDesignError, SolverError
from .intervals import minimize_rows
from .report import FEASIBILITY_RTOL

__all__ = ["EventSums", "start_sums", "event_coefficients", "sweep"]


class EventSums:
    """A trajectory's per-event channels in the windows' sorted order, and their prefix sums (cached per trajectory).

    Parameters
    ----------
    traj : LoadTrajectory
        The task.
    win : _Windows
        Its standstill windows at one compliance scale.
    """

    def __init__(self, traj, win):
        X = traj._block[2:]  # (5, n): q̇_l, q̈_l, τ_l, τ̇_l, τ̈_l (seadesign.affine.CHANNELS)
        i, m = win.moving, win.moving.size
        self.X, self.tau, self.n = X, X[2], X.shape[1]
        self.ev = np.concatenate((i, i))[win.order]  # the sample of each sorted event
        self.b = np.concatenate((win.below, win.below))[win.order]
        self.kappa = np.concatenate((-np.ones(m), np.ones(m)))[win.order]
        s0 = np.empty(self.n)  # every sample's sign below all windows
        fixed = np.ones(self.n, dtype=bool)
        fixed[i] = False
        s0[i], s0[fixed] = win.below, win.still_sign
        at = np.abs(self.tau)
        self.G = X @ X.T
        self.h = np.stack((X @ s0, X @ (at * s0)))
        s02 = s0 * s0
        self.q = np.array([float(np.sum(s02)), float(at @ s02), float((self.tau * self.tau) @ s02)])
        self._prefix = {}
        self._products = []  # (rows, products): the rows are kept per actuator, so identity is enough

    def products(self, rows):
        """``(Q, H)`` as nested lists: the sums of products of the rows' channels (``rows @ G @ rows.T``) and of
        each with ``s0`` and ``|τ_l| s0`` (``rows @ h.T``); kept for the last few actuators' rows.

        Parameters
        ----------
        rows : ndarray, shape (4, 5)
            One actuator's channel rows (:func:`start_sums`'s ``rows``); kept by identity.
        """
        for kept, value in self._products:
            if kept is rows:
                return value
        value = ((rows @ self.G @ rows.T).tolist(), (rows @ self.h.T).tolist())
        self._products = [(rows, value)] + self._products[:7]
        return value

    def rows(self, load: bool) -> np.ndarray:
        r"""The per-event channels ``(C, 2m)``: :math:`bX` (5 rows) and :math:`\kappa`; with ``load`` also
        :math:`b|\tau_l|X`, :math:`\kappa|\tau_l|`, :math:`\kappa\tau_l^2` (13 rows).

        Parameters
        ----------
        load : bool
            Whether the Coulomb level depends on the load torque (a direction-dependent gear): the
            channels weighted by :math:`|\tau_l|` are then added.
        """
        bx = self.X[:, self.ev] * self.b
        parts = [bx, self.kappa[None, :]]
        if load:
            ate = np.abs(self.tau[self.ev])
            parts += [bx * ate, (self.kappa * ate)[None, :], (self.kappa * ate * ate)[None, :]]
        return np.concatenate(parts)

    def prefix(self, load: bool) -> np.ndarray:
        """The prefix sums of :meth:`rows` over the sorted events, ``(C, 2m + 1)`` starting at 0 (cached).

        Parameters
        ----------
        load : bool
            As for :meth:`rows`.
        """
        P = self._prefix.get(load)
        if P is None:
            E = self.rows(load)
            P = np.zeros((E.shape[0], E.shape[1] + 1))
            np.cumsum(E, axis=1, out=P[:, 1:])
            self._prefix[load] = P
        return P


def start_sums(S, rows, mu_t, lam, km2, w):
    r"""Eq. 8's :math:`a_2` and its ``(a1, a0)`` below every window, from the trajectory's Gram matrix.

    Parameters
    ----------
    S : EventSums
        The trajectory's sums (its Gram matrix ``G``, ``h`` and ``q``).
    rows : ndarray, shape (4, 5) or (R, 4, 5)
        Channel rows of the motor velocity's offset and slope (eq. 7) and of the friction-free
        torque's offset and slope (eq. 1), slopes times the compliance scale: one actuator, or
        one per gear ratio.
    mu_t : float
        Constant Coulomb level [N·m].
    lam : float or ndarray, shape (R,)
        :math:`\lambda = c_l/r`, the load-dependent level per N·m of load torque [-].
    km2 : float
        :math:`k_m^2` [N²·m²/W].
    w : float
        Weight times the sample period [s].

    Returns
    -------
    a2, start1, start0 : float or ndarray, shape (R,)
        [J·(N·m/rad)², J·N·m/rad, J].
    """
    q0, q1, q2 = S.q
    if rows.ndim == 2:  # one actuator: plain floats, its products kept with the trajectory's sums
        Q, H = S.products(rows)
        lam = float(lam)

        def q(a, b):
            return Q[a][b]

        def h(a, j):
            return H[a][j]
    else:
        Q = rows @ S.G @ np.swapaxes(rows, -1, -2)  # every Σ of a product of two of u, v, T0, T1
        H = rows @ S.h.T  # Σ of each times s0 and times |τ_l| s0

        def q(a, b):
            return Q[:, a, b]

        def h(a, j):
            return H[:, a, j]
    U, V, T0, T1 = 0, 1, 2, 3
    a2 = w * (q(T1, T1) / km2 + q(T1, V))
    start1 = w * (2.0 * q(T1, T0) / km2 + q(T1, U) + q(T0, V) + mu_t * (2.0 * h(T1, 0) / km2 + h(V, 0))
                  + lam * (2.0 * h(T1, 1) / km2 + h(V, 1)))
    start0 = w * (q(T0, T0) / km2 + q(T0, U) + mu_t * (2.0 * h(T0, 0) / km2 + h(U, 0))
                  + lam * (2.0 * h(T0, 1) / km2 + h(U, 1))
                  + (mu_t * mu_t * q0 + 2.0 * mu_t * lam * q1 + lam * lam * q2) / km2)
    return a2, start1, start0


def event_coefficients(rows, mu_t, lam, km2, load):
    """The coefficients of the events' channels in :math:`a_1` and :math:`a_0` at unit weight.

    Parameters
    ----------
    rows : ndarray, shape (4, 5) or (R, 4, 5)
        As for :func:`start_sums`.
    mu_t, lam, km2 : float or ndarray
        As for :func:`start_sums`.
    load : bool
        Whether to give the load-dependent columns (13 instead of 6).

    Returns
    -------
    ndarray, shape (2, C) or (R, 2, C)
        ``a1, a0 = start + w * (this @ P)`` with ``P = EventSums.prefix(load)``.
    """
    U, V, T0, T1 = 0, 1, 2, 3
    g1 = 2.0 * rows[..., T1, :] / km2 + rows[..., V, :]
    g0 = 2.0 * rows[..., T0, :] / km2 + rows[..., U, :]
    lead = g1.shape[:-1]
    lam_c = np.reshape(lam, (-1, 1)) if lead else float(lam)

    def col(v):
        return np.broadcast_to(np.reshape(v, (-1, 1)) if lead else np.reshape(v, (1,)), lead + (1,))

    c1 = [-mu_t * g1, col(0.0)]
    c0 = [-mu_t * g0, col(mu_t * mu_t / km2)]
    if load:
        c1 += [-lam_c * g1, col(0.0), col(0.0)]
        c0 += [-lam_c * g0, col(2.0 * mu_t * lam / km2), col(lam * lam / km2)]
    return np.stack((np.concatenate(c1, axis=-1), np.concatenate(c0, axis=-1)), axis=-2)


def _ratio_rows(actuator, r) -> np.ndarray:
    """The coefficient rows of eqs. 7, 1 and 5 at every gear ratio, ``(K, 8, 5)`` (as :func:`~seadesign.affine.affine_rows`)."""
    from ..affine import _ratio_rows as split_rows, _stacked_rows

    split = split_rows(actuator)
    if split is None:  # the kernels per ratio
        return np.stack([_stacked_rows(actuator.replace(gear_ratio=float(g))) for g in r])
    up, down = split
    return r[:, None, None] * up[None] + down[None] / r[:, None, None]


def _structure(tasks, actuator, load):
    """Sorted events of every task at once: ``(breaks, state_of_point, P, per-task sums, weights folded into P)``."""
    from .true_model import _windows

    wins = [_windows(t.trajectory, actuator, 1.0) for t in tasks]
    sums = [w.sums(t.trajectory) for w, t in zip(wins, tasks)]
    weights = [t.weight * t.trajectory.dt_s for t in tasks]
    if len(tasks) == 1:  # the trajectory's own cached prefix sums; the weight stays in the coefficients
        return wins[0].pos, wins[0].state_of_point, sums[0].prefix(load), sums, weights, False
    allpos = np.concatenate([w.pos for w in wins])
    # entering before leaving at a tie across tasks too, as within one (state_of_point counts entering ends)
    merged = np.lexsort((np.concatenate([w.kinds for w in wins]), allpos))
    pos = allpos[merged]
    enters = np.sort(np.concatenate([w.enters for w in wins]))

    def state_of_point(x):
        at = np.searchsorted(enters, x, side="right") - np.searchsorted(enters, x, side="left")
        return np.searchsorted(pos, x, side="left") + at

    E = np.concatenate([w * S.rows(load) for w, S in zip(weights, sums)], axis=1)[:, merged]
    P = np.zeros((E.shape[0], E.shape[1] + 1))
    np.cumsum(E, axis=1, out=P[:, 1:])
    return pos, state_of_point, P, sums, weights, True


def _checked_columns(tasks, actuator, r, x, cons):
    r"""Every limit with friction kept, eq. 8, its magnitude and eq. 9 at compliance ``x[k]`` and ratio ``r[k]``.

    One evaluation of eqs. 7 and 1 (the model's kernels, with the Coulomb sign and the package's
    standstill threshold) per task over every column; the rest is derived from it, as
    :func:`~seadesign.design.true_model.evaluate_with_friction` derives it for one design.

    Returns
    -------
    dict
        ``name -> values (K,)`` of the limits, and ``"e8"``, ``"mag"``, ``"e9"`` [J], ``"v"``,
        ``"t"``, ``"u"``, ``"p"`` (peak velocity [rad/s], torque [N·m], voltage [V], power [W]).
    """
    K, n = r.size, max(t.trajectory.n_samples for t in tasks)
    step = max(1, 1_000_000 // n)  # ratios per block: bounded memory
    if K > step:
        parts = [_checked_columns(tasks, actuator, r[j:j + step], x[j:j + step], cons) for j in range(0, K, step)]
        return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
    kt, rm, bm = actuator.torque_constant_nm_per_a, actuator.resistance_ohm, actuator.viscous_nm_s_per_rad
    out = {key: np.zeros(K) for key in ("e8", "mag", "e9")}
    out.update({key: np.full(K, -np.inf) for key in ["v", "t", "u", "p"] + [c.name for c in cons]})
    R, A = r[None, :], x[None, :]
    for t in tasks:
        tr, f = t.trajectory, t.weight * t.trajectory.dt_s
        qd, td, tau_l = tr.velocity_rad_per_s[:, None], tr.torque_rate_nm_per_s[:, None], tr.torque_nm[:, None]
        dq = _eq7(qd, td, A, R)  # eq. 7
        threshold = 1e-9 * R * (float(np.max(np.abs(tr.velocity_rad_per_s))) + 1e-300)  # standstill_threshold_rad_per_s
        tau0 = _eq1(_eq7(tr.acceleration_rad_per_s2[:, None], tr.torque_accel_nm_per_s2[:, None], A, R), dq, tau_l,
                    actuator, threshold, False, R)
        mu = _coulomb_level(tau_l, actuator, R)
        tau = tau0 + mu * _sign(dq, threshold)  # eq. 1 with the Coulomb sign (as _eq1 adds it)
        power = _power(tau, dq, km2)
        out["e8"] += f * power.sum(axis=0)
        out["mag"] += f * np.abs(power).sum(axis=0)
        xl = qd - td * A  # eq. 9 (energy_convex's summand) from the same torque, friction neglected
        c_abs = mu * R + 2.0 * bm * mu * R / km2
        e9 = (tau0 * tau0 + mu * mu) / km2 - tau_l * qd / actuator.gear_efficiency + c_abs * np.abs(xl) \
            + bm * R * R * xl * xl
        out["e9"] += f * e9.sum(axis=0)
        peak = {"v": np.abs(dq).max(axis=0), "t": np.abs(tau).max(axis=0),
                "u": np.abs(_eq5(tau, dq, kt, rm)).max(axis=0), "p": power.max(axis=0)}
        for key, val in peak.items():
            out[key] = np.maximum(out[key], val)
        for con in cons:
            if isinstance(con, VelocityLimit):
                val = peak["v"]
            elif isinstance(con, ElongationLimit):  # a linear spring's |α τ_l| peaks where |τ_l| does
                val = np.abs(x) * float(np.max(np.abs(tr.torque_nm)))
            elif isinstance(con, VoltageLimit):
                val = peak["u"]
            elif isinstance(con, TorqueLimit):
                val = peak["t"]
            elif isinstance(con, CurrentLimit):
                val = peak["t"] / kt
            else:
                raise TypeError(type(con).__name__)
            out[con.name] = np.maximum(out[con.name], val)
    return out


def sweep(tasks, actuator, r, cons, lower, upper, one_ratio):
    """The exact true-model design at every gear ratio, vectorised over the ratios; each checked by the kernels.

    As :func:`~seadesign.design.true_model.solve_checked` per ratio: the optimum on the compliance
    bounds first (every ratio at once, :func:`~seadesign.design.intervals.minimize_rows`); where it
    meets every limit with friction kept it is the optimum, and the ratios where it does not (or
    whose eq. 8 is not convex in every piece) are designed by ``one_ratio`` (the general path).

    Parameters
    ----------
    tasks : list of Task
        Normalised tasks without their own actuator.
    actuator : ActuatorParams
        Motor and transmission (its ratio replaced by each of ``r``).
    r : ndarray, shape (K,)
        Gear ratios [-].
    cons : list of Constraint
        Peak limits (velocity, torque, current, voltage, elongation), the same at every ratio.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    one_ratio : callable
        ``k -> (alpha, value, table, energy, magnitude[, also_active])`` or InfeasibleDesignError: ratio
        ``k``'s design by :func:`~seadesign.design.true_model.solve_checked` (and the limits it names
        active besides those at their bound).

    Returns
    -------
    dict
        ``"x"``, ``"value"`` (the solver's eq. 8), ``"feasible"``, ``"conflicts"``, ``"also_active"``
        (``one_ratio``'s, empty for a ratio solved on its bounds) and the fields of
        ``_checked_columns`` (each limit's value by name among them), per ratio.
    """
    K = r.size
    hi_bound = math.inf if upper is None else float(upper)
    load = bool(actuator.gear_load_coulomb_fraction)
    km2 = actuator.motor_constant_nm_per_sqrt_w ** 2
    pos, state_of_point, P, sums, weights, folded = _structure(tasks, actuator, load)
    rows = _ratio_rows(actuator, r)[:, [0, 1, 4, 5]]  # u, v, T0, T1
    lam = actuator.gear_load_coulomb_fraction / r
    a2, s1, s0 = np.zeros(K), np.zeros(K), np.zeros(K)
    for S, w in zip(sums, weights):
        a2_t, s1_t, s0_t = start_sums(S, rows, actuator.coulomb_nm, lam, km2, w)
        a2, s1, s0 = a2 + a2_t, s1 + s1_t, s0 + s0_t
    c10 = event_coefficients(rows, actuator.coulomb_nm, lam, km2, load)
    if not folded:  # one task: its weight is not in its cached prefix sums
        c10 = weights[0] * c10
    c1, c0 = c10[:, 0], c10[:, 1]
    x, value = np.full(K, np.nan), np.full(K, np.nan)
    convex = a2 > 0
    if float(lower) <= hi_bound:
        step = max(1, 40_000 // (pos.size + 1))  # ratios per block: arrays that stay in cache
        for j in range(0, K, step):
            c = np.flatnonzero(convex[j:j + step]) + j
            if c.size:
                x[c], value[c] = minimize_rows(pos, state_of_point, a2[c], s1[c, None] + c1[c] @ P,
                                               s0[c, None] + c0[c] @ P, float(lower), hi_bound)
    out = _checked_columns(tasks, actuator, r, np.where(np.isfinite(x), x, 0.0), cons)
    ok = np.isfinite(x) & np.isfinite(value)
    for con in cons:
        ok &= out[con.name] <= con.bound
    out.update(x=x, value=value, feasible=ok.copy(), conflicts=[()] * K, also_active=[()] * K)
    for k in np.flatnonzero(~ok).tolist():  # the general path for that ratio: the feasible set, exactly
        try:
            xk, vk, table, e8, mag, *also = one_ratio(k)
        except InfeasibleDesignError as exc:
            out["feasible"][k], out["conflicts"][k] = False, tuple(exc.conflicts)
            continue
        one = _checked_columns(tasks, actuator.replace(gear_ratio=float(r[k])), r[k:k + 1], np.array([xk]), cons)
        for key, val in one.items():
            out[key][k] = val[0]
        out["x"][k], out["value"][k], out["e8"][k], out["mag"][k] = xk, vk, e8, mag
        out["also_active"][k] = tuple(also[0]) if also else ()
        for name, (v, _) in table.items():
            out[name][k] = v
        out["feasible"][k] = True
    bad = out["feasible"] & ~(np.abs(out["e8"] - out["value"]) <= 1e-9 * out["mag"] + 1e-300)
    if bad.any():
        g = float(r[int(np.argmax(bad))])
        raise SolverError(f"design_gear_ratios: at gear ratio {g:g} the true-model solver's eq. 8 differs from the "
                          "model's", "inconsistent")
    for con in cons:
        broken = out["feasible"] & ~(out[con.name] <= con.bound * (1 + FEASIBILITY_RTOL))
        if broken.any():
            g = float(r[int(np.argmax(broken))])
            raise SolverError(f"design_gear_ratios: the true-model optimum at gear ratio {g:g} violates a limit "
                              "with friction kept", "infeasible_result")
    return out
