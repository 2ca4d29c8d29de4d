"""The solvers of :func:`~seadesign.design.design_spring`, each declaring what it covers.

:func:`~seadesign.design.design_spring` reads and checks its arguments into a :class:`Request`
and hands it to :func:`dispatch`, which takes the first entry of ``SOLVERS`` whose model and
method match and whose ``covers`` returns None (a reason otherwise); the entry's ``run`` returns
the checked :class:`~seadesign.design.report.SpringDesign`, or None when it declines after a
look (the one-pass paths decline when their cached structure does not apply). So adding a solver
is adding an entry, and a problem no entry covers is refused with every entry's reason.

======================  ========  =======  ====================================================
entry                   model     method   covers
======================  ========  =======  ====================================================
continuous (true)       true      local    ``knots=``: eq. 8 improved locally from the stand-in
continuous (stand-in)   convex    exact    ``knots=``: eq. 9 with the α' term, peak limits
true model (linear)     true      exact    eq. 8, linear spring, peak/RMS limits with friction
one-pass linear         convex    exact    eq. 9, linear, one task, peak limits
one-pass nonlinear      convex    exact    eq. 9, nonlinear, one task, peak limits
exact linear            convex    exact    any objective and limit of a linear spring
separable nonlinear     convex    exact    eq. 9 sum, nonlinear, limits that split by segment
CVXPY program           convex    cvxpy    everything convex
======================  ========  =======  ====================================================
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import cached_property
from typing import Callable

import numpy as np

from ..springs import LinearSpring, PiecewiseLinearSpring
from .errors import InfeasibleDesignError, SolverError
from .problem import DesignProblem
from .report import FEASIBILITY_RTOL, SpringDesign, constraint_table, violations

__all__ = ["Request", "Solver", "SOLVERS", "dispatch", "check_returned"]


@dataclass
class Request:
    """A design request, its arguments read and checked by :func:`~seadesign.design.design_spring`.

    Attributes
    ----------
    tasks : list of Task
        The tasks.
    actuator : ActuatorParams
        The actuator of tasks that carry none.
    objective : WeightedObjective
        The objective.
    constraints : list of Constraint
        The limits.
    segments : int
        1 for a linear spring.
    breakpoints : ndarray or None
        Torque breakpoints of a nonlinear spring [N·m].
    scales : list of float
        Tolerance scales of the compliance [-].
    aggregate : str
        ``"sum"`` or ``"max"``.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    method : str
        ``"auto"``, ``"exact"`` or ``"cvxpy"``.
    solver : str or None
        CVXPY solver name.
    model : str
        ``"convex"`` (eq. 9, friction neglected in the limits) or ``"true"`` (eq. 8, friction kept).
    """

    tasks: list
    actuator: object
    objective: object
    constraints: list
    segments: int
    breakpoints: np.ndarray | None
    scales: list
    aggregate: str
    lower: float
    upper: float | None
    method: str
    solver: str | None
    model: str
    extra: dict = field(default_factory=dict)

    @cached_property
    def problem(self) -> DesignProblem:
        """The general problem (tasks × scales, segments), built once when a solver needs it."""
        return DesignProblem(self.tasks, self.actuator, self.segments, self.breakpoints, self.scales, self.aggregate)

    @property
    def one_task(self) -> bool:
        """One task without a tolerance: what the one-pass paths need."""
        return len(self.tasks) == 1 and self.scales == [1.0]


@dataclass(frozen=True)
class Solver:
    """An entry of ``SOLVERS``: a name, the model and method it serves, what it covers, how it runs.

    Attributes
    ----------
    name : str
        As reported in refusals.
    model : str
        ``"convex"`` or ``"true"``.
    method : str
        The ``method=`` that selects it besides ``"auto"`` (``"exact"`` or ``"cvxpy"``).
    covers : callable
        ``Request -> str or None``: None when it covers the request, else why not.
    run : callable
        ``Request -> SpringDesign or None``.
    knots : bool, default False
        Whether it designs the spring with continuous compliance (``design_spring(..., knots=...)``,
        :mod:`~seadesign.design.continuous`); a request is only offered to the entries of its kind.
    """

    name: str
    model: str
    method: str
    covers: Callable
    run: Callable
    knots: bool = False


def check_returned(table, alpha_min, alpha_max, lower, upper, mname):
    """Never return a design that breaks a constraint it was given: :class:`SolverError` otherwise.

    Parameters
    ----------
    table : dict
        ``name -> (value, bound)`` at the design.
    alpha_min, alpha_max : float
        Its smallest and largest compliance [rad/(N·m)].
    lower, upper : float or None
        The compliance bounds [rad/(N·m)].
    mname : str
        The method, for the message.
    """
    outside = not alpha_min >= lower * (1 - FEASIBILITY_RTOL) or (upper is not None
                                                                and not alpha_max <= upper * (1 + FEASIBILITY_RTOL))
    if outside or not all(v <= b * (1 + FEASIBILITY_RTOL) for v, b in table.values()):
        bad = violations(table)
        shown = "; ".join(f"{k}: {v:.9g} > {b:.9g}" for k, (v, b) in bad.items()) or "compliance bounds"
        raise SolverError(f"the {mname} solution violates its constraints: {shown}", "infeasible_result")


# ---------------------------------------------------------------------------- the true model
def _covers_true(req):
    from . import true_model

    if req.segments != 1 or req.breakpoints is not None:
        return f"a linear spring (segments=1); got segments={req.segments}"
    if req.aggregate != "sum":
        return f"model='true' takes aggregate='sum', got aggregate={req.aggregate!r}"
    return true_model.covers(req.objective, req.constraints)


def _run_true(req):
    from . import true_model

    t0 = time.perf_counter()
    problem = DesignProblem(req.tasks, req.actuator, 1, None, req.scales, "sum")
    report = {}
    x, value, table, kernel, scale = true_model.solve_checked(problem, req.constraints, req.lower, req.upper, report)
    elapsed = time.perf_counter() - t0
    check_returned(table, x, x, req.lower, req.upper, "exact (true model)")
    if not abs(kernel - value) <= 1e-9 * scale + 1e-300:
        raise SolverError(f"the true-model solver's energy {value!r} J differs from eq. 8 evaluated by the model "
                          f"{kernel!r} J", "inconsistent")
    from .true_limits import also_active

    active = also_active(problem, req.constraints, float(x), report["moved_by"])  # beyond those at their bound
    return SpringDesign(LinearSpring._trusted(float(x)), req.objective.labels, kernel, table, "exact",
                        "piecewise-quadratic (eq. 8)", "optimal", elapsed, req.tasks, req.actuator,
                        None if problem.flat else True, constraint_list=req.constraints, scales=req.scales,
                        model="true", also_active=active)


def _covers_true_segments(req):
    from . import true_segments

    if req.segments == 1 and req.breakpoints is None:
        return "a nonlinear spring (segments > 1)"
    if req.aggregate != "sum":
        return f"model='true' takes aggregate='sum', got aggregate={req.aggregate!r}"
    return true_segments.covers(req.objective, req.constraints)


def _run_true_segments(req):
    from . import separable, true_segments
    from .true_model import evaluate_with_friction

    t0 = time.perf_counter()
    problem = DesignProblem(req.tasks, req.actuator, req.segments, req.breakpoints, req.scales, "sum")
    start = None  # the paper's stand-in optimum (eq. 9, limits with friction neglected): a start if it meets them kept
    standin = DesignProblem(req.tasks, req.actuator, req.segments, req.breakpoints, req.scales, "sum")
    if separable.applies(standin, req.objective, req.constraints):
        try:
            start = separable.solve(standin, req.objective, req.constraints, req.lower, req.upper)[0]
        except (InfeasibleDesignError, SolverError):
            start = None
    alpha, cert = true_segments.solve(problem, req.constraints, req.lower, req.upper, start)
    spring = PiecewiseLinearSpring._trusted(req.breakpoints, alpha)
    weights = [sc.weight for sc in problem.scenarios]
    table, energy, magnitude = evaluate_with_friction(req.tasks, req.actuator, req.constraints, spring, req.scales,
                                                      weights=weights)
    elapsed = time.perf_counter() - t0
    check_returned(table, float(np.min(alpha)), float(np.max(alpha)), req.lower, req.upper,
                   "true model (segments)")
    residue = _kinetic_residue_j(req.tasks, req.actuator, spring, req.scales, weights)
    cert.kinetic_residue_j = residue
    if not abs(energy - residue - cert.energy_j) <= 1e-9 * magnitude + 1e-300:
        raise SolverError(f"the segment solver's energy {cert.energy_j!r} J differs from eq. 8 evaluated by the "
                          f"model less the net inertial work, {energy - residue!r} J", "inconsistent")
    status = "optimal" if cert.certified_optimal else "bounded"
    d = SpringDesign(spring, req.objective.labels, cert.energy_j, table, "bounded",
                     "Lagrangian dual bound + exact coordinate descent (eq. 8, kinetic energy closed)", status,
                     elapsed, req.tasks,
                     req.actuator, None, constraint_list=req.constraints, scales=req.scales, model="true")
    d.certificate = cert
    return d


def _kinetic_residue_j(tasks, actuator, spring, scales, weights):
    """:func:`~seadesign.model.inertial_work_j`, weighted over tasks × scales [J]."""
    from ..model import inertial_work_j
    from .report import _scaled

    total, k = 0.0, 0
    for t in tasks:
        for s in scales:
            total += weights[k] * inertial_work_j(t.trajectory, t.actuator or actuator, _scaled(spring, s))
            k += 1
    return total


# ---------------------------------------------------------------------------- the paper's stand-in
def _covers_one_pass_linear(req):
    if req.segments != 1 or req.breakpoints is not None or not req.one_task or not req.objective.energy_only:
        return "one task without a tolerance, a linear spring and an eq. 9 objective"
    return None


def _one_pass(req, solve, spring_of, solver_name, unique_of):
    """Run a one-pass path (``solve(trajectory, actuator)``); None when its cached structure does not apply."""
    t0 = time.perf_counter()
    task = req.tasks[0]
    one = solve(task.trajectory, task.actuator or req.actuator)
    if one is None:  # e.g. a load-dependent Coulomb level
        return None
    alpha, table, value, flat = one
    elapsed = time.perf_counter() - t0
    a = np.atleast_1d(alpha)
    check_returned(table, float(np.min(a)), float(np.max(a)), req.lower, req.upper, "exact")
    return SpringDesign(spring_of(alpha), req.objective.labels, task.weight * value, table, "exact", solver_name,
                        "optimal", elapsed, req.tasks, req.actuator, unique_of(flat),
                        constraint_list=req.constraints, scales=req.scales)


def _run_one_pass_linear(req):
    from . import linear

    return _one_pass(req, lambda tr, act: linear.solve(tr, act, req.objective, req.constraints, req.lower, req.upper),
                     LinearSpring._trusted, "piecewise-quadratic", lambda flat: not flat)


def _covers_one_pass_nonlinear(req):
    if req.segments == 1 or not req.one_task or req.aggregate != "sum" or not req.objective.energy_only:
        return "one task without a tolerance, a nonlinear spring, an eq. 9 objective summed"
    return None


def _run_one_pass_nonlinear(req):
    from . import piecewise

    return _one_pass(req, lambda tr, act: piecewise.solve(tr, act, req.objective, req.constraints, req.lower, req.upper,
                                                          req.breakpoints),
                     lambda alpha: PiecewiseLinearSpring._trusted(req.breakpoints, alpha), "separable",
                     lambda flat: False if flat else None)


def _covers_exact_linear(req):
    return None if req.segments == 1 else "a linear spring (segments=1)"


def _run_exact_linear(req):
    from . import exact

    t0 = time.perf_counter()
    problem = req.problem
    lo, hi = exact.feasible_interval(problem, req.constraints, req.lower, req.upper)
    x, solver_used = exact.solve_linear(problem, req.objective, lo, hi)
    return _general_result(req, np.array([x]), "exact", solver_used, "optimal", time.perf_counter() - t0)


def _covers_separable(req):
    from . import separable

    if req.segments == 1:
        return "a nonlinear spring (segments > 1)"
    if not separable.applies(req.problem, req.objective, req.constraints):
        return ("an energy objective with aggregate='sum' and limits that split by segment (not the power bound, "
                "the voltage with inductance, velocity norms but the peak and the RMS)")
    return None


def _run_separable(req):
    from . import separable

    t0 = time.perf_counter()
    alpha, solver_used = separable.solve(req.problem, req.objective, req.constraints, req.lower, req.upper)
    return _general_result(req, alpha, "exact", solver_used, "optimal", time.perf_counter() - t0)


def _run_cvxpy(req):
    from . import convex

    t0 = time.perf_counter()
    alpha, solver_used, status, _ = convex.solve_cvxpy(req.problem, req.objective, req.constraints, req.lower,
                                                       req.upper, req.solver)
    return _general_result(req, alpha, "cvxpy", solver_used, status, time.perf_counter() - t0)


def _general_result(req, alpha, mname, solver_used, status, elapsed):
    """Check a general solver's compliances against every constraint and report them."""
    problem, obj = req.problem, req.objective
    table = constraint_table(problem, req.constraints, alpha)
    check_returned(table, float(np.min(alpha)), float(np.max(alpha)), req.lower, req.upper, mname)
    spring = (LinearSpring(float(alpha[0])) if req.breakpoints is None
              else PiecewiseLinearSpring._trusted(req.breakpoints, alpha))
    value = getattr(problem, "objective_at_optimum", None)  # the exact solvers' own evaluation
    if value is None:
        vals = [sc.weight * obj.value(sc, sc.at_samples(alpha)) for sc in problem.scenarios]
        value = max(vals) if req.aggregate == "max" else sum(vals)
    if problem.flat:
        unique = False
    elif req.breakpoints is None and mname == "exact" and (obj.energy_only or obj.rms_only):
        unique = True
    else:
        unique = None
    return SpringDesign(spring, obj.labels, value, table, mname, solver_used, status, elapsed, req.tasks,
                        req.actuator, unique, constraint_list=req.constraints, scales=req.scales)


#: The solvers in order of preference: ``design_spring`` takes the first that matches and covers.
def _covers_continuous(req):
    from . import continuous

    return continuous.covers_request(req)


def _run_continuous(req):
    from . import continuous

    return continuous.run_standin(req) if req.model == "convex" else continuous.run_true(req)


SOLVERS = (
    Solver("continuous compliance (true model, local)", "true", "local", _covers_continuous, _run_continuous, True),
    Solver("continuous compliance (stand-in QP)", "convex", "exact", _covers_continuous, _run_continuous, True),
    Solver("true model (linear)", "true", "exact", _covers_true, _run_true),
    Solver("true model (eq. 10 segments, dual bound)", "true", "bounded", _covers_true_segments, _run_true_segments),
    Solver("one-pass linear", "convex", "exact", _covers_one_pass_linear, _run_one_pass_linear),
    Solver("one-pass nonlinear", "convex", "exact", _covers_one_pass_nonlinear, _run_one_pass_nonlinear),
    Solver("exact linear", "convex", "exact", _covers_exact_linear, _run_exact_linear),
    Solver("separable nonlinear", "convex", "exact", _covers_separable, _run_separable),
    Solver("CVXPY program", "convex", "cvxpy", lambda req: None, _run_cvxpy),
)


def dispatch(req: Request) -> SpringDesign:
    """The design from the first solver of ``SOLVERS`` that matches the request's model and method and covers it.

    Parameters
    ----------
    req : Request
        The checked request.

    Raises
    ------
    ValueError
        No solver covers it: every matching entry's reason is given.
    """
    reasons = []
    knots = req.extra.get("knots") is not None
    for entry in SOLVERS:
        if entry.model != req.model or req.method not in ("auto", entry.method) or entry.knots != knots:
            continue
        why = entry.covers(req)
        if why is not None:
            reasons.append(f"{entry.name}: {why}")
            continue
        design = entry.run(req)
        if design is not None:
            return design
        reasons.append(f"{entry.name}: declined (its one-pass structure does not apply)")
    if (req.model == "true" or knots) and len(reasons) == 1:
        raise ValueError(reasons[0].split(": ", 1)[1])
    raise ValueError(f"method={req.method!r} does not cover this problem with model={req.model!r}: "
                     + "; ".join(reasons))
