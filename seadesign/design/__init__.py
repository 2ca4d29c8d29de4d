"""Globally optimal spring design by convex programming (Sec. II-B).

:func:`design_spring` returns the linear or piecewise-linear spring that
minimises motor energy (eq. 9), its frictionless special case, or a norm of
motor velocity (eq. 7), subject to convex actuator constraints (Sec. II-B.4).

The package, by concept:

* :mod:`~seadesign.design.problem` — tasks, tolerance scenarios, segments; the
  affine parts of eqs. 7, 1, 5 and the coefficients of eq. 9, computed once;
* :mod:`~seadesign.design.objectives` — eq. 9 and velocity norms, one type each;
* :mod:`~seadesign.design.constraints` — velocity, torque, voltage, elongation
  and power limits, one type each;
* :mod:`~seadesign.design.exact` — the exact solver of a linear spring;
* :mod:`~seadesign.design.linear` — the same design in one pass, for the common
  case (one task, peak limits, eq. 9), without building the general problem;
* :mod:`~seadesign.design.segmentation` — what a nonlinear spring needs of one
  trajectory and one set of breakpoints (segments, per-segment Gram matrices,
  kinks, elongation rows), computed once per trajectory;
* :mod:`~seadesign.design.separable` — the exact decomposition solver of a
  nonlinear spring (the problem splits by segment);
* :mod:`~seadesign.design.piecewise` — a nonlinear design in one pass, for the
  common case (one task, peak limits, eq. 9), without building the general problem;
* :mod:`~seadesign.design.convex` — the CVXPY program;
* :mod:`~seadesign.design.qp` — the same program as one sparse QP for Clarabel;
* :mod:`~seadesign.design.batch` — many designs at once (gear ratios), linear and nonlinear;
* :mod:`~seadesign.design.report` — :class:`SpringDesign` and the feasibility check;
* :mod:`~seadesign.design.core` — :func:`design_spring`, the orchestrator.
"""

from .core import CONSTRAINT_KEYWORDS, build_constraints, constraint_values, design_spring
from .errors import InfeasibleDesignError, SolverError
from .objectives import OBJECTIVES
from .problem import Task, default_breakpoints
from .report import FEASIBILITY_RTOL, SpringDesign

__all__ = [
    "Task",
    "SpringDesign",
    "InfeasibleDesignError",
    "SolverError",
    "design_spring",
    "default_breakpoints",
    "OBJECTIVES",
    "FEASIBILITY_RTOL",
    "constraint_values",
    "build_constraints",
    "CONSTRAINT_KEYWORDS",
]
