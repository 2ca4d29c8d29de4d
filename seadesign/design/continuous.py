r"""The spring with continuous compliance designed on the paper's stand-in, eq. 9 with the :math:`\alpha'` term kept.

With :math:`\alpha(\tau) = \sum_k c_k\varphi_k(\tau)` (:class:`~seadesign.springs_continuous.ContinuousSpring`)
every per-sample quantity of the stand-in is affine in the knot values :math:`c`:

.. math:: \dot q_{m,i} = r(\dot q_{l,i} - \alpha_i\dot\tau_{l,i}),\qquad
          \ddot q_{m,i} = r(\ddot q_{l,i} - \alpha_i\ddot\tau_{l,i} - \alpha'_i\dot\tau_{l,i}^2),

with :math:`\alpha_i = \Phi_i c` and :math:`\alpha'_i = D_i c` (two knots per sample,
:func:`~seadesign.springs_continuous.hat_matrix`, :func:`~seadesign.springs_continuous.hat_slope_matrix`);
so are the friction-free torque of eq. 1 and the voltage of eq. 5. Eq. 9 with the term kept —
the paper's two approximations (:math:`\mathrm{sign}^2 \approx 1`, the Coulomb–load cross term
dropped) and nothing else — is then a convex quadratic plus :math:`\Delta t\sum_i w_i|\dot q_{l,i} -
\dot\tau_{l,i}\Phi_i c|`: a QP in :math:`c` whose Hessian is tridiagonal (each sample couples two
neighbouring knots). Eq. 9's periodic terms still vanish: :math:`q_m` is smooth and periodic, and
:math:`\oint\tau_l\alpha(\tau_l)\dot\tau_l\,dt = 0` for any :math:`\alpha(\tau)`.

:func:`solve_standin` states the QP with one epigraph variable per sample that carries a Coulomb
term and hands it to Clarabel directly (as :mod:`~seadesign.design.qp` does for eq. 10's spring); the
quadratic's coefficients come from :func:`~seadesign.energy.eq9_quadratic_sums` (eq. 9 written once)
with a matrix inner product. The design is then evaluated by the model's kernels
(:func:`~seadesign.energy.energy_convex_slope` and :mod:`seadesign.model`, which keep the :math:`\alpha'` term) and
checked against every limit before it is returned.

**What it covers** (``COVERS``): ``objective="energy"``, one or several tasks (``aggregate="sum"``,
weights), no compliance tolerance, and the limits of the paper's method with friction neglected:
peak velocity (``max_velocity_rad_per_s`` with ``velocity_norm="peak"``), ``max_elongation_rad``,
``max_torque_nm``, ``max_current_a`` and ``max_voltage_v`` (without ``winding_inductance_h``).
Everything else — RMS velocity or current, winding temperature, the power bound, the inductive
voltage, tolerances, ``aggregate="max"``, other objectives — is refused by :func:`covers` with a
message that names the argument.
"""

from __future__ import annotations

import math
import time
from functools import cached_property

import numpy as np

from ..affine import motor_affine
from ..energy import (EnergyCoefficients, coefficients_from_affine, energy_convex_slope, eq9_per_sample,  # noqa: F401
                      eq9_quadratic_sums)  # energy_convex_slope: eq. 9 with the α' term, re-exported here
from ..model import _eq1, _eq5, _eq7
from ..springs_continuous import ContinuousSpring, _hat, _hat_slope, _knots, _primitive
from .constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from .continuous_kkt import kkt_optimum as _kkt_optimum
from .drive_limits import CurrentLimit
from .errors import InfeasibleDesignError, SolverError
from .qp import clarabel_qp
from .report import FEASIBILITY_RTOL, SpringDesign

__all__ = ["COVERS", "covers", "knots_for", "KnotRows", "standin_limits", "solve_standin",
           "ContinuousDesign", "spring_of", "covers_request", "run_standin", "run_true"]

#: The limits the stand-in design covers (friction neglected, as in the paper's method).
COVERS = (VelocityLimit, ElongationLimit, TorqueLimit, CurrentLimit, VoltageLimit)

#: The name of the direct QP path.
SOLVER_QP = "CLARABEL (continuous QP)"

_ARGUMENT = {"RmsCurrentLimit": "max_rms_current_a", "WindingTemperatureLimit": "max_winding_temperature_c",
             "PowerBound": "max_power_w", "InductiveVoltageLimit": "winding_inductance_h"}


def covers(tasks, objective, constraints, scales, aggregate) -> str | None:
    """None if the continuous-compliance designs cover the problem, else the reason, naming the argument.

    Parameters
    ----------
    tasks : list of Task
        The tasks.
    objective : WeightedObjective
        Only ``"energy"`` (eq. 9 with the :math:`\\alpha'` term, or eq. 8 for the true model).
    constraints : list of Constraint
        The limits.
    scales : list of float
        Tolerance scales (only ``[1.0]``).
    aggregate : str
        Only ``"sum"``.
    """
    if objective.labels != {"energy": 1.0}:
        return f"knots= designs minimise energy (objective='energy'), got objective {objective.labels}"
    if list(scales) != [1.0]:
        return "knots= does not take compliance_tolerance (a tolerance scenario of a knot spring is not built)"
    if aggregate != "sum":
        return f"knots= takes aggregate='sum', got aggregate={aggregate!r}"
    for con in constraints:
        kind = type(con).__name__
        if kind in _ARGUMENT:
            return f"knots= does not cover {_ARGUMENT[kind]} (a {kind})"
        if type(con) not in COVERS:
            return f"knots= does not cover {con.name} (a {kind})"
        if isinstance(con, VelocityLimit) and con.p != math.inf:
            return f"knots= covers the peak velocity only, not velocity_norm={'rms' if con.p == 2 else con.p!r}"
    return None


def knots_for(tasks, knots) -> np.ndarray:
    """The torque knots [N·m]: ``knots`` equally spaced over the tasks' torque range, or the given array, checked.

    Parameters
    ----------
    tasks : list of Task
        The tasks (their torque range places the default knots).
    knots : int or array_like
        A number of knots (at least 2) or strictly increasing knots [N·m].
    """
    if isinstance(knots, bool):
        raise TypeError(f"knots must be a number of knots or an array of torques [N·m], got {knots!r}")
    if isinstance(knots, (int, np.integer)):
        k = int(knots)
        if k < 2:
            raise ValueError(f"knots must be at least 2 (a continuous compliance needs two knots), got {k}")
        if k > 1000:
            raise ValueError(f"knots must be at most 1000, got {k}")
        lo = min(float(np.min(t.trajectory.torque_nm)) for t in tasks)
        hi = max(float(np.max(t.trajectory.torque_nm)) for t in tasks)
        if not hi > lo:
            raise ValueError(f"knots={k}: the tasks' torque is constant ({lo:g} N·m), give the knots in N·m")
        return np.linspace(lo, hi, k)
    t = _knots(knots)
    if t.size > 1000:
        raise ValueError(f"knots must hold at most 1000 torques, got {t.size}")
    return t


class KnotRows:
    r"""One task's per-sample quantities as ``offset + rows @ c`` in the knot values (eqs. 7, 1, 5 by their kernels).

    Attributes ``velocity``, ``acceleration``, ``torque`` (friction neglected) and ``voltage``
    (friction neglected) are ``(offset (n,), rows (n, K))`` pairs; ``coef`` the eq. 9
    coefficients of the task (:class:`~seadesign.energy.EnergyCoefficients`), ``phi`` and
    ``dphi`` the hat matrix and its slope, ``mu`` the Coulomb level per sample.

    Parameters
    ----------
    traj : LoadTrajectory
        The task's load.
    actuator : ActuatorParams
        Motor and transmission.
    knots : ndarray
        Checked torque knots [N·m].
    """

    def __init__(self, traj, actuator, knots):
        from ..model import coulomb_level_nm

        self.traj, self.actuator, self.knots = traj, actuator, knots
        tau = traj.torque_nm
        r = actuator.gear_ratio
        parts = motor_affine(traj, actuator)
        self.phi, self.dphi = _hat(tau, knots), _hat_slope(tau, knots)
        # the α' channel: acceleration -r τ̇² per unit α' (eq. 7 differentiated), its torque (eq. 1) and voltage (eq. 5)
        acc1 = _eq7(0.0, traj.torque_rate_nm_per_s ** 2, 1.0, r)
        tor1 = _eq1(acc1, 0.0, 0.0, actuator, 0.0, False, r)
        vol1 = _eq5(tor1, 0.0, actuator.torque_constant_nm_per_a, actuator.resistance_ohm)
        a, d = self.phi, self.dphi
        self.velocity = (parts.velocity.offset, parts.velocity.slope[:, None] * a)
        self.acceleration = (parts.acceleration.offset, parts.acceleration.slope[:, None] * a + acc1[:, None] * d)
        self.torque = (parts.torque.offset, parts.torque.slope[:, None] * a + tor1[:, None] * d)
        self.voltage = (parts.voltage.offset, parts.voltage.slope[:, None] * a + vol1[:, None] * d)
        self.coef = coefficients_from_affine(traj, actuator, parts)
        self.slope_torque = tor1
        self.mu = np.broadcast_to(np.asarray(coulomb_level_nm(tau, actuator), dtype=float), tau.shape)

    @cached_property
    def elongation_rows(self) -> np.ndarray:
        """``(2, K)``: the elongation at the smallest and the largest load torque per knot value [N·m]."""
        tau = self.traj.torque_nm
        ext = np.array([float(np.min(tau)), float(np.max(tau))])
        return _primitive(ext, self.knots) - _primitive(np.zeros(1), self.knots)

    def quadratic(self):
        r"""Eq. 9 with the :math:`\alpha'` term, smooth part: ``(A2 (K, K), a1 (K,), a0)`` with value :math:`c^TA_2c + a_1^Tc + a_0` [J].

        :func:`~seadesign.energy.eq9_quadratic_sums` with the inner product :math:`u^Tv` over the
        samples of vectors or row matrices: :math:`\gamma_1\alpha` becomes the torque rows
        (with the :math:`\alpha'` channel), :math:`\dot\tau_l\alpha` the velocity rows over :math:`-r`.
        """
        c = self.coef
        r = self.actuator.gear_ratio

        def dot(u, v):
            return u.T @ v

        return eq9_quadratic_sums(dot, self.torque[1], self.torque[0], c.load_velocity, -self.velocity[1] / r,
                                  float(np.sum(c.load_power_w)), c.dt_s, c.km2, c.viscous_weight)


def standin_limits(tasks, actuator, constraints, spring) -> dict:
    """``name -> (value, bound)`` of the stand-in's limits (friction neglected) on a spring, worst task, by the kernels.

    Parameters
    ----------
    tasks : list of Task
        The tasks.
    actuator : ActuatorParams
        The actuator of tasks that carry none.
    constraints : list of Constraint
        Limits of the types in ``COVERS``.
    spring : ContinuousSpring
        The spring.
    """
    from ..model import elongation_rad, motor_torque_nm, motor_velocity_rad_per_s, supply_voltage_v

    out = {}
    for con in constraints:
        vals = []
        for t in tasks:
            tr, act = t.trajectory, t.actuator or actuator
            if isinstance(con, VelocityLimit):
                v = np.max(np.abs(motor_velocity_rad_per_s(tr, act, spring)))
            elif isinstance(con, ElongationLimit):
                v = np.max(np.abs(elongation_rad(tr, spring)))
            elif isinstance(con, VoltageLimit):
                v = np.max(np.abs(supply_voltage_v(tr, act, spring, friction=False)))
            elif isinstance(con, TorqueLimit):
                v = np.max(np.abs(motor_torque_nm(tr, act, spring, friction=False)))
            elif isinstance(con, CurrentLimit):
                v = np.max(np.abs(motor_torque_nm(tr, act, spring, friction=False))) / act.torque_constant_nm_per_a
            else:
                raise TypeError(f"standin_limits does not cover {con.name}")
            vals.append(float(v))
        out[con.name] = (max(vals), con.bound)
    return out


def _peak_rows(rows: KnotRows, con):
    """``(offset, rows)`` of the quantity a per-sample limit bounds in magnitude (friction neglected)."""
    if isinstance(con, VelocityLimit):
        return rows.velocity
    if isinstance(con, VoltageLimit):
        return rows.voltage
    o, m = rows.torque
    if isinstance(con, CurrentLimit):
        kt = rows.actuator.torque_constant_nm_per_a
        return o / kt, m / kt
    return o, m


def _limits_hold(rows, constraints, c) -> bool:
    """Every stand-in limit (friction neglected) at knot values ``c``, from the rows, to ``FEASIBILITY_RTOL``."""
    for con in constraints:
        B = con.bound * (1 + FEASIBILITY_RTOL)
        for kr in rows:
            if isinstance(con, ElongationLimit):
                v = np.abs(kr.elongation_rows @ c)
            else:
                o, m = _peak_rows(kr, con)
                v = np.abs(o + m @ c)
            if float(np.max(v)) > B:
                return False
    return True


def solve_standin(tasks, actuator, constraints, knots, lower, upper):
    """The exact optimum of eq. 9 with the :math:`\\alpha'` term over the knot values, limits with friction neglected.

    Parameters
    ----------
    tasks : list of Task
        The tasks (weights normalised).
    actuator : ActuatorParams
        The actuator of tasks that carry none.
    constraints : list of Constraint
        Limits of the types in ``COVERS``.
    knots : ndarray
        Checked torque knots [N·m].
    lower, upper : float or None
        Bounds on every knot value [rad/(N·m)].

    Returns
    -------
    c : ndarray
        The knot values [rad/(N·m)].
    value : float
        The QP's eq. 9 there, weighted [J].
    rows : list of KnotRows
        Each task's rows (reused by the true-model step).
    solve_time_s : float
        The solver's own time [s].
    solver : str
        ``"KKT (continuous QP, certified)"`` when the optimum on the bounds meets every limit and its
        KKT conditions are verified (:func:`~seadesign.design.continuous_kkt.kkt_optimum`), else ``SOLVER_QP`` (Clarabel on the whole QP).

    Raises
    ------
    InfeasibleDesignError
        No knot values meet the limits.
    """
    from scipy import sparse

    K = knots.size
    rows = [KnotRows(t.trajectory, t.actuator or actuator, knots) for t in tasks]
    A2, a1, a0 = np.zeros((K, K)), np.zeros(K), 0.0
    abs_w, abs_o, abs_m = [], [], []
    for t, kr in zip(tasks, rows):
        q2, q1, q0 = kr.quadratic()
        A2, a1, a0 = A2 + t.weight * q2, a1 + t.weight * q1, a0 + t.weight * q0
        c = kr.coef
        w = t.weight * c.dt_s * np.broadcast_to(np.asarray(c.abs_weight, dtype=float), c.gamma1.shape)
        w0 = t.weight * c.dt_s * np.broadcast_to(np.asarray(c.coulomb_heat_w, dtype=float), c.gamma1.shape)
        a0 += float(np.sum(w0))
        o, m = c.load_velocity, kr.velocity[1] / kr.actuator.gear_ratio  # x = q̇_l - τ̇ α = q̇_m / r
        moving = np.any(m != 0, axis=1) & (w > 0)
        a0 += float(np.sum(w[~moving] * np.abs(o[~moving])))
        abs_w.append(w[moving])
        abs_o.append(o[moving])
        abs_m.append(m[moving])
    abs_w, abs_o, abs_m = np.concatenate(abs_w), np.concatenate(abs_o), np.vstack(abs_m)
    # knot values in units of a typical kink (q̇_l/τ̇_l: where the motor rests), the objective in its own size
    td = np.concatenate([kr.coef.torque_rate for kr in rows])
    qd = np.concatenate([kr.coef.load_velocity for kr in rows])
    z = np.abs(qd[td != 0] / td[td != 0])
    scale = float(np.median(z)) if z.size else 0.0
    scale = scale if scale > 0 and math.isfinite(scale) else 1e-3
    t0 = time.perf_counter()
    fast = _kkt_optimum(A2 * scale * scale, a1 * scale, abs_w, abs_o, abs_m * scale, lower / scale,
                        None if upper is None else upper / scale)
    if fast is not None and _limits_hold(rows, constraints, fast * scale):  # the optimum on the box meets the limits
        c = fast * scale
        value = float(c @ A2 @ c + a1 @ c + a0 + np.sum(abs_w * np.abs(abs_o + abs_m @ c)))
        return c, value, rows, time.perf_counter() - t0, "KKT (continuous QP, certified)"
    size = float(np.sum(np.abs(A2)) * scale * scale + np.sum(np.abs(a1)) * scale + np.sum(abs_w * np.abs(abs_o)))
    size = size if size > 0 and math.isfinite(size) else 1.0
    na = abs_w.size
    P = sparse.block_diag([sparse.csc_matrix(2.0 * A2 * scale * scale / size), sparse.csc_matrix((na, na))],
                          format="csc")
    q = np.concatenate([a1 * scale, abs_w]) / size
    # rows G y <= h with y = (c/scale, t): the epigraphs ±(o + m c) <= t, the peak limits, elongation, the box
    G, h = [], []
    eye = sparse.identity(na, format="csc")
    ms = sparse.csc_matrix(abs_m * scale)
    G += [sparse.hstack([ms, -eye]), sparse.hstack([-ms, -eye])]
    h += [-abs_o, abs_o]
    zeros = lambda k: sparse.csc_matrix((k, na))  # noqa: E731
    for con in constraints:
        if isinstance(con, ElongationLimit):
            e = np.vstack([kr.elongation_rows for kr in rows]) * scale / con.bound
            G += [sparse.hstack([sparse.csc_matrix(e), zeros(e.shape[0])]),
                  sparse.hstack([sparse.csc_matrix(-e), zeros(e.shape[0])])]
            h += [np.ones(e.shape[0]), np.ones(e.shape[0])]
            continue
        for kr in rows:
            o, m = _peak_rows(kr, con)
            keep = np.any(m != 0, axis=1)
            if np.any(np.abs(o[~keep]) > con.bound * (1 + FEASIBILITY_RTOL)):
                raise InfeasibleDesignError(f"{con.name}={con.bound:g} cannot be met by any spring: a sample of "
                                            "constant value exceeds it", [con.name])
            mm = m[keep] * (scale / con.bound)
            oo = o[keep] / con.bound
            G += [sparse.hstack([sparse.csc_matrix(mm), zeros(mm.shape[0])]),
                  sparse.hstack([sparse.csc_matrix(-mm), zeros(mm.shape[0])])]
            h += [1.0 - oo, 1.0 + oo]
    box = sparse.hstack([sparse.identity(K, format="csc"), zeros(K)])
    G.append(-box)
    h.append(np.full(K, -lower / scale))
    if upper is not None:
        G.append(box)
        h.append(np.full(K, upper / scale))
    A = sparse.vstack(G, format="csc")
    b = np.concatenate(h)
    x, status, elapsed = clarabel_qp(P, q, A, b)
    if "Infeasible" in status:
        names = [con.name for con in constraints]
        raise InfeasibleDesignError("no continuous-compliance spring meets every limit (stand-in, friction "
                                    "neglected): " + ", ".join(names), names)
    if status not in ("Solved", "AlmostSolved"):
        raise SolverError(f"Clarabel returned status {status!r} on the continuous-compliance QP", status)
    c = np.asarray(x[:K], dtype=float) * scale
    c = np.clip(c, lower, math.inf if upper is None else upper)
    value = float(c @ A2 @ c + a1 @ c + a0 + np.sum(abs_w * np.abs(abs_o + abs_m @ c)))
    return c, value, rows, elapsed, SOLVER_QP


class ContinuousDesign(SpringDesign):
    """A :class:`~seadesign.design.report.SpringDesign` of a :class:`~seadesign.springs_continuous.ContinuousSpring`.

    Its ``energy_convex_j`` is eq. 9 with the :math:`\\alpha'` term kept (:func:`~seadesign.energy.energy_convex_slope`),
    its ``energy_exact_j`` eq. 8 with the term (the model's kernels keep it), and it says what is known
    of its optimality.

    Attributes
    ----------
    status_detail : str
        ``"exact optimum of the stand-in"`` (eq. 9 with the :math:`\\alpha'` term, limits with friction
        neglected), or ``"local improvement from the stand-in"`` (eq. 8, limits with friction kept; no
        bound on the gap to the global optimum), or ``"stand-in kept"`` when the local search found nothing
        better that meets the limits with friction.
    standin : ContinuousDesign or None
        For a true-model result, the stand-in design it started from.
    start : str or None
        For a true-model result, the start its best descent came from: ``"stand-in"`` or
        ``"linear true"`` (every knot at the exact true-model optimum over linear springs).
    linear_start_rad_per_nm : float or None
        That linear compliance [rad/(N·m)] (None when no linear spring meets the limits with friction).
    searches : int or None
        Line searches the true-model step ran.
    """

    status_detail = "exact optimum of the stand-in"
    standin = start = linear_start_rad_per_nm = searches = None

    @cached_property
    def per_task(self) -> list:
        """As :attr:`~seadesign.design.SpringDesign.per_task`, with eq. 9 evaluated with the :math:`\\alpha'` term."""
        rows = SpringDesign.per_task.func(self)
        for row, t in zip(rows, self._tasks):
            row["energy_convex_j"] = energy_convex_slope(t.trajectory, t.actuator or self._actuator, self.spring)
        return rows

    def summary(self) -> str:
        """A short report: the knots, the status, both energies, the limits with friction kept."""
        sp = self.spring
        lim = "; ".join(f"{k} {v:.4g} (bound {b:.4g})" for k, (v, b) in self.limits_with_friction.items()) or "none"
        return (f"continuous-compliance spring, {sp.n_knots} knots from {sp.knots_nm[0]:.4g} to {sp.knots_nm[-1]:.4g} "
                f"N·m; {self.status_detail}; energy {self.energy_convex_j:.4g} J (eq. 9 with the alpha' term), "
                f"{self.energy_exact_j:.4g} J (eq. 8); limits with friction kept: {lim}; {self.method}/{self.solver} "
                f"in {1e3 * self.solve_time_s:.3g} ms")


def spring_of(knots, c) -> ContinuousSpring:
    """The :class:`~seadesign.springs_continuous.ContinuousSpring` of knot values ``c`` (round-off below 0 clipped).

    Parameters
    ----------
    knots : ndarray
        Torque knots [N·m].
    c : ndarray
        Knot values [rad/(N·m)].
    """
    return ContinuousSpring(knots, np.maximum(np.asarray(c, dtype=float), 0.0))


# ---------------------------------------------------------------------------- the SOLVERS entries
def covers_request(req) -> str | None:
    """The ``covers`` of both entries (stand-in and true model): :func:`covers` on a request, plus its spring.

    Parameters
    ----------
    req : Request
        A request with ``extra["knots"]`` (:func:`~seadesign.design.design_spring`'s ``knots=``).
    """
    if req.segments != 1 or req.breakpoints is not None:
        return (f"knots= is a spring of its own: give it without segments or breakpoints_nm (got segments="
                f"{req.segments})")
    return covers(req.tasks, req.objective, req.constraints, req.scales, req.aggregate)


def _standin_design(req, knots):
    t0 = time.perf_counter()
    c, value, rows, _, solver = solve_standin(req.tasks, req.actuator, req.constraints, knots, req.lower, req.upper)
    spring = spring_of(knots, c)
    table = standin_limits(req.tasks, req.actuator, req.constraints, spring)  # by the kernels, α' kept
    kernel = sum(t.weight * energy_convex_slope(t.trajectory, t.actuator or req.actuator, spring) for t in req.tasks)
    elapsed = time.perf_counter() - t0
    from .solvers import check_returned

    check_returned(table, float(np.min(c)), float(np.max(c)), req.lower, req.upper, "exact (continuous stand-in)")
    if not abs(kernel - value) <= 1e-9 * max(abs(kernel), abs(value), 1e-300) + 1e-12:
        raise SolverError(f"the continuous stand-in's eq. 9 {value!r} J differs from the kernels' {kernel!r} J",
                          "inconsistent")
    d = ContinuousDesign(spring, req.objective.labels, kernel, table, "exact", solver,
                         "optimal", elapsed, req.tasks, req.actuator, None, constraint_list=req.constraints,
                         scales=req.scales)
    return d, c, rows


def run_standin(req) -> ContinuousDesign:
    """The ``run`` of the stand-in entry: eq. 9 with the :math:`\\alpha'` term, exact, limits with friction neglected.

    Parameters
    ----------
    req : Request
        A request :func:`covers_request` covers.
    """
    return _standin_design(req, knots_for(req.tasks, req.extra["knots"]))[0]


def run_true(req) -> ContinuousDesign:
    """The ``run`` of the true-model entry: the stand-in, then eq. 8 improved locally under the friction-kept limits.

    Parameters
    ----------
    req : Request
        A request :func:`covers_request` covers.
    """
    from . import continuous_true
    from .solvers import check_returned
    from .true_model import evaluate_with_friction

    from . import true_model
    from .problem import DesignProblem

    t0 = time.perf_counter()
    knots = knots_for(req.tasks, req.extra["knots"])
    standin, c0, rows = _standin_design(req, knots)
    try:  # the exact true-model optimum over linear springs: a second start that meets the limits with friction
        linear = true_model.solve_checked(DesignProblem(req.tasks, req.actuator, 1, None, [1.0], "sum"),
                                          req.constraints, req.lower, req.upper)[0]
    except InfeasibleDesignError:
        linear = None
    c, info = continuous_true.improve(req.tasks, req.actuator, req.constraints, rows, c0, req.lower, req.upper,
                                      linear)
    spring = spring_of(knots, c)
    table, energy, _ = evaluate_with_friction(req.tasks, req.actuator, req.constraints, spring)  # the kernels
    elapsed = time.perf_counter() - t0
    check_returned(table, float(np.min(c)), float(np.max(c)), req.lower, req.upper, "local (continuous, true model)")
    d = ContinuousDesign(spring, req.objective.labels, energy, table, "local",
                         f"exact line searches on eq. 8 from the {info['start']} optimum", "local", elapsed,
                         req.tasks, req.actuator, None, constraint_list=req.constraints, scales=req.scales,
                         model="true")
    d.status_detail, d.standin, d.searches, d.start = info["status"], standin, info["searches"], info["start"]
    d.linear_start_rad_per_nm = linear
    return d
