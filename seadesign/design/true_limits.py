"""What binds a true-model design, and what makes one impossible: the limits named, not listed.

With friction kept, the peak limits of a linear spring are unions of intervals of compliance
(:mod:`seadesign.design.true_model`). Two questions a designer asks of the exact optimum are
answered here from the same intervals: which limits the optimum rests against
(:func:`active_limits`, also where a jump of the friction-kept value leaves a limit a little
below its bound), and, when no compliance is feasible, which limits exclude every compliance
(:func:`conflicts`: each alone, else the pairs, else all of them together).
"""

from __future__ import annotations

import numpy as np

__all__ = ["active_limits", "also_active", "conflicts"]


def conflicts(feasible, names, lower, upper):
    """``(names, text)`` of the limits that exclude every compliance: alone, else a pair, else all together.

    Parameters
    ----------
    feasible : callable
        ``indices -> bool``: whether some compliance within the bounds meets those limits.
    names : list of str
        The limits' names.
    lower, upper : float
        The compliance bounds [rad/(N·m)].
    """
    bounds = f"compliance bounds [{lower:.6g}, {upper:.6g}] rad/(N·m)"
    if not feasible(()):
        return ["min_compliance_rad_per_nm", "max_compliance_rad_per_nm"], f"the {bounds} are empty"
    alone = [names[k] for k in range(len(names)) if not feasible((k,))]
    if alone:
        return alone, (", ".join(alone) + (" alone excludes" if len(alone) == 1 else " each alone exclude")
                       + f" every compliance in the {bounds}")
    pairs = [(names[i], names[j]) for i in range(len(names)) for j in range(i + 1, len(names))
             if not feasible((i, j))]
    if pairs:
        both = list(dict.fromkeys(n for p in pairs for n in p))
        return both, "no compliance meets both of " + "; ".join(f"{a} and {b}" for a, b in pairs)
    return list(names), "each limit and each pair of limits can be met, but not " + ", ".join(names) + " together"


def active_limits(problem, constraints, alpha) -> tuple:
    """The per-sample limits a true-model optimum rests against, whatever their value there.

    With friction kept, a peak (torque, current, voltage) jumps where some sample's motor comes to
    rest, so an optimum at the end of the feasible set can sit just below such a limit's bound (the
    compliance beyond that end breaks it). A limit is active here when one of the intervals it
    forbids ends at ``alpha`` (to 1e-9 relative, the solver's step into an open interval).

    Parameters
    ----------
    problem : DesignProblem
        The scenarios of a linear spring.
    constraints : list of Constraint
        The limits.
    alpha : float
        The design's compliance [rad/(N·m)].
    """
    from .true_model import _Block, _forbidden, is_quadratic_limit

    blocks = [_Block(sc) for sc in problem.scenarios]
    tol = 1e-9 * abs(alpha) + 1e-300
    out = []
    for con in constraints:
        if is_quadratic_limit(con):
            continue
        for blk in blocks:
            lo, hi = _forbidden(blk, con)
            real = lo < hi
            if np.any(real & ((np.abs(lo - alpha) <= tol) | (np.abs(hi - alpha) <= tol))):
                out.append(con.name)
                break
    return tuple(out)


def also_active(problem, constraints, alpha, moved_by) -> tuple:
    """The limits a true-model design reports active beyond those at their bound (one rule for every path).

    A limit that the optimum without the peak limits breaks moved the design (eq. 8 is not
    convex, so it need not hold with equality at the optimum); once some limit moved it, one it
    rests against where its friction-kept value jumps (:func:`active_limits`) is active too. An
    optimum that no peak limit moved rests against none of them.

    Parameters
    ----------
    problem : DesignProblem
        The scenarios of a linear spring.
    constraints : list of Constraint
        The limits.
    alpha : float
        The design's compliance [rad/(N·m)].
    moved_by : tuple of str
        :func:`~seadesign.design.true_model.solve_checked`'s ``report["moved_by"]``.
    """
    moved = tuple(moved_by)
    return moved + active_limits(problem, constraints, alpha) if moved else ()
