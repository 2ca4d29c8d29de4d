r"""The design as a CVXPY program (Sec. II-B): data, objective, constraints, ``Problem``.

Used for nonlinear springs where the problem does not split by segment
(``aggregate="max"``, a velocity-norm objective) and as the cross-check of the
exact solvers. Every returned point is checked against the constraints it was
given and polished until it meets them to
``seadesign.design.report.FEASIBILITY_RTOL``, or refused.
"""

from __future__ import annotations

import time
from itertools import combinations

import numpy as np

from .errors import InfeasibleDesignError, SolverError
from .report import constraint_table, violations

__all__ = ["cvxpy_program", "solve_cvxpy"]


def cvxpy_program(problem, objective, constraints, lower, upper):
    """The CVXPY program: ``(alpha variable, Minimize(...), [(name, [constraints]), ...])``.

    Parameters
    ----------
    problem : DesignProblem
        Tasks, scenarios and segments.
    objective : WeightedObjective
        The objective.
    constraints : list of Constraint
        The constraints.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    """
    import cvxpy as cp

    alpha = cp.Variable(problem.m, name="compliance")
    a = alpha[0] if problem.breakpoints is None else alpha  # a linear spring: one scalar compliance
    per_scenario = [sc.weight * objective.cvxpy(sc, a) for sc in problem.scenarios]
    if problem.aggregate == "max":
        total = cp.maximum(*per_scenario) if len(per_scenario) > 1 else per_scenario[0]
    else:
        total = cp.sum(per_scenario) if len(per_scenario) > 1 else per_scenario[0]
    named = [(con.name, [c for sc in problem.scenarios for c in con.cvxpy(sc, alpha)]) for con in constraints]
    bounds = [alpha >= lower] + ([alpha <= upper] if upper is not None else [])
    named.append(("compliance bounds", bounds))
    return alpha, cp.Minimize(total), named


def _solve_once(problem, objective, constraints, lower, upper, solver):
    if solver is None:
        from . import qp

        if qp.applies(problem, objective, constraints):
            got = qp.solve_once(problem, objective, constraints, lower, upper)
            if got is not None:
                return got
    import cvxpy as cp

    solver = solver or "CLARABEL"
    alpha, obj, named = cvxpy_program(problem, objective, constraints, lower, upper)
    prob = cp.Problem(obj, [c for _, group in named for c in group])
    t0 = time.perf_counter()
    try:
        prob.solve(solver=solver)
    except cp.error.SolverError as exc:
        raise SolverError(f"CVXPY solver {solver!r} failed: {exc}", "solver_error") from None
    elapsed = time.perf_counter() - t0
    if prob.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        from .separable import limit_values

        conflicts = _conflicts(named, solver)
        shown = limit_values(constraints, lower, upper)  # each conflicting limit with its value
        shown["compliance bounds"] = (f"compliance bounds [{float(lower):g}, "
                                      f"{'inf' if upper is None else format(float(upper), 'g')}] rad/(N·m)")
        raise InfeasibleDesignError(
            f"no spring satisfies the constraints; in conflict: {', '.join(shown.get(c, c) for c in conflicts)} "
            f"(solver status {prob.status})", conflicts)
    if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or alpha.value is None:
        raise SolverError(f"CVXPY returned status {prob.status!r}", prob.status)
    used = prob.solver_stats.solver_name if prob.solver_stats is not None else str(solver)
    value = np.maximum(np.asarray(alpha.value, dtype=float), lower)
    if upper is not None:
        value = np.minimum(value, upper)
    return value, used, prob.status, elapsed


def solve_cvxpy(problem, objective, constraints, lower, upper, solver=None):
    """Solve with CVXPY, check the point against every constraint, polish it or refuse it.

    An interior-point solver meets its constraints only to its own tolerance.
    When the returned point violates a bound by more than ``FEASIBILITY_RTOL``,
    the violated bounds are tightened by a few times the violation and the
    program is solved again (at most three times); a point that still violates
    is refused with :class:`SolverError` naming the constraints.

    Parameters
    ----------
    problem : DesignProblem
        Tasks, scenarios and segments.
    objective : WeightedObjective
        The objective.
    constraints : list of Constraint
        The constraints.
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    solver : str, optional
        CVXPY solver name. By default a nonlinear spring with an eq. 9 objective, ``aggregate="sum"``
        and peak and elongation limits is stated as one sparse QP and handed to Clarabel directly
        (:mod:`~seadesign.design.qp`); everything else, an infeasible QP (so that the conflicting
        limits are named) and any named solver go through the CVXPY program with ``"CLARABEL"``
        by default.

    Returns
    -------
    tuple
        ``(alpha, solver name, status, solve time [s])``.
    """
    from .report import FEASIBILITY_RTOL

    current = list(constraints)
    total = 0.0
    for _ in range(4):
        alpha, used, status, elapsed = _solve_once(problem, objective, current, lower, upper, solver)
        total += elapsed
        bad = violations(constraint_table(problem, constraints, alpha))
        if not bad:
            return alpha, used, status, total
        current = [c.tightened(max(1.0 - 4.0 * max(bad[o.name][0] / bad[o.name][1] - 1.0, FEASIBILITY_RTOL), 0.5))
                   if o.name in bad else c for c, o in zip(current, constraints)]
    shown = "; ".join(f"{k}: {v:.9g} > {b:.9g}" for k, (v, b) in bad.items())
    raise SolverError(f"the CVXPY solution violates its constraints beyond the relative tolerance "
                      f"{FEASIBILITY_RTOL:g} even after polishing: {shown}", "inaccurate")


def _conflicts(named, solver):
    """The smallest group of named constraints (with the compliance bounds) that is infeasible."""
    import cvxpy as cp

    solver = solver or "CLARABEL"
    base, others = named[-1][1], named[:-1]

    def feasible(groups):
        prob = cp.Problem(cp.Minimize(0), base + [c for _, g in groups for c in g])
        prob.solve(solver=solver)
        return prob.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE)

    for size in (1, 2, 3):
        for combo in combinations(others, size):
            if not feasible(list(combo)):
                return [n for n, _ in combo] + (["compliance bounds"] if size == 1 else [])
    return [n for n, _ in others] + ["compliance bounds"]
