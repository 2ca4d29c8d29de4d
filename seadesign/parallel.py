r"""A parallel spring: a linear stiffness between the joint and ground, beside the series elastic actuator.

A parallel spring of stiffness :math:`k_p` [N·m/rad] (rest position at the joint's zero angle,
:math:`q_l = 0`) carries :math:`\tau_p = k_p q_l` of the load torque; the series spring and the
motor carry the rest,

.. math:: \tau_s = \tau_l - k_p q_l,\quad \dot\tau_s = \dot\tau_l - k_p\dot q_l,\quad
          \ddot\tau_s = \ddot\tau_l - k_p\ddot q_l,

which is all eqs. 1, 5, 7 and 9 see (:func:`series_path_trajectory` returns it as a
:class:`~seadesign.trajectories.LoadTrajectory`, so every model kernel, energy and constraint
applies unchanged).

Convexity
---------
* **Series spring given** (rigid, :math:`\alpha = 0`, or any fixed compliance): the motor
  velocity :math:`r(\dot q_l - \dot\tau_s\alpha) = r(\dot q_l - \dot\tau_l\alpha + k_p\dot q_l\alpha)`
  and the friction-free torque are affine in :math:`k_p`, and the load-power term
  :math:`-\tau_s\dot q_l/\eta` too, so eq. 9 is a convex piecewise quadratic of :math:`k_p` and
  every constraint of :mod:`seadesign.design` a convex set of :math:`k_p`:
  :func:`optimal_parallel_stiffness` minimises it exactly (a convex function of one variable).
* **Series and parallel together** are *not* jointly convex: the motor velocity holds the
  product :math:`k_p\alpha`. :func:`design_with_parallel_spring` therefore sweeps
  :math:`k_p` over a grid and solves the (convex, exact) series design at each, returning the
  best grid point — a global optimum over the grid, not over a continuum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import as_array, as_bounded, as_float
from .design import InfeasibleDesignError, Task, design_spring
from .design.problem import as_tasks
from .energy import energy_convex
from .parameters import ActuatorParams
from .trajectories import LoadTrajectory

__all__ = ["series_path_trajectory", "parallel_tasks", "optimal_parallel_stiffness", "design_with_parallel_spring",
           "ParallelDesign"]


def series_path_trajectory(traj: LoadTrajectory, parallel_stiffness_nm_per_rad: float) -> LoadTrajectory:
    r"""The load the series spring and motor carry beside a parallel spring, :math:`\tau_l - k_p q_l`.

    Parameters
    ----------
    traj : LoadTrajectory
        The joint's load.
    parallel_stiffness_nm_per_rad : float
        :math:`k_p` [N·m/rad] (any sign is accepted; a negative stiffness is a
        negative-stiffness mechanism, rarely what is wanted).

    Returns
    -------
    LoadTrajectory
        Same kinematics; torque :math:`\tau_l - k_p q_l` and its two derivatives.
    """
    if not isinstance(traj, LoadTrajectory):
        raise TypeError(f"traj must be a LoadTrajectory, got {type(traj).__name__}")
    k = as_float("parallel_stiffness_nm_per_rad", parallel_stiffness_nm_per_rad)
    if k == 0.0:
        return traj
    return LoadTrajectory(
        traj.time_s, traj.position_rad, traj.velocity_rad_per_s, traj.acceleration_rad_per_s2,
        traj.torque_nm - k * traj.position_rad,
        traj.torque_rate_nm_per_s - k * traj.velocity_rad_per_s,
        traj.torque_accel_nm_per_s2 - k * traj.acceleration_rad_per_s2,
        periodic=traj.periodic, label=traj.label,
    )


def parallel_tasks(tasks, parallel_stiffness_nm_per_rad: float, weights=None) -> list:
    """Tasks (trajectories, :class:`~seadesign.design.Task`, or a list) with a parallel spring's torque taken off.

    Parameters
    ----------
    tasks : LoadTrajectory, Task or sequence of them
        The tasks.
    parallel_stiffness_nm_per_rad : float
        :math:`k_p` [N·m/rad].
    weights : sequence of float, optional
        Task weights (as :func:`~seadesign.design.design_spring`).
    """
    return [Task(series_path_trajectory(t.trajectory, parallel_stiffness_nm_per_rad), t.weight, t.actuator, t.name)
            for t in as_tasks(tasks, weights)]


def optimal_parallel_stiffness(traj, actuator: ActuatorParams, spring=0.0, *, weights=None,
                               bounds_nm_per_rad=(0.0, None)) -> float:
    r"""The parallel stiffness minimising eq. 9 for a *given* series spring [N·m/rad] (convex, exact).

    Parameters
    ----------
    traj : LoadTrajectory, Task or sequence of them
        The task(s); the objective is the weighted sum of eq. 9.
    actuator : ActuatorParams
        Motor and transmission.
    spring : float, LinearSpring or PiecewiseLinearSpring, default 0
        The series spring (0: rigid). A nonlinear series spring is indexed by the series-path
        torque, which moves with :math:`k_p`; only a linear one keeps eq. 9 convex in :math:`k_p`.
    weights : sequence of float, optional
        Task weights.
    bounds_nm_per_rad : (float, float or None), default (0, None)
        Search interval [N·m/rad]; an open upper end is found by doubling from a stiffness
        scale (load torque plus reflected motor inertia over the largest angle) until eq. 9
        increases, and the search then covers up to *twice* the last point (the minimiser of
        a convex function may lie between the last two). A joint that never moves returns
        the lower bound (every stiffness gives the same energy).

    Notes
    -----
    For a linear series spring eq. 9 is :math:`a_2 k_p^2 + a_1 k_p + a_0 + \sum w_i|x_i(k_p)|` with
    :math:`x_i` affine in :math:`k_p` (module docstring), so bounded Brent on the convex function
    finds its minimiser (``seadesign.design.exact.convex_scalar_min``).
    """
    from .design.exact import convex_scalar_min

    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    tasks = as_tasks(traj, weights)
    if not (isinstance(bounds_nm_per_rad, (tuple, list)) and len(bounds_nm_per_rad) == 2):
        raise TypeError(f"bounds_nm_per_rad must be a (lower, upper or None) pair [N·m/rad], got {bounds_nm_per_rad!r}")
    lo = as_bounded("bounds_nm_per_rad[0]", bounds_nm_per_rad[0])
    hi = np.inf if bounds_nm_per_rad[1] is None else as_bounded("bounds_nm_per_rad[1]", bounds_nm_per_rad[1])
    if not hi > lo:
        raise ValueError(f"bounds_nm_per_rad must be increasing, got {bounds_nm_per_rad!r}")

    def f(k):
        return sum(t.weight * energy_convex(series_path_trajectory(t.trajectory, k), t.actuator or actuator, spring)
                   for t in tasks)

    f(lo)  # checks the spring (named) before any search
    q_max = max(float(np.max(np.abs(t.trajectory.position_rad))) for t in tasks)
    if q_max == 0.0:  # the joint never moves: k_p carries nothing and changes nothing; ties go to the smallest
        return float(lo)
    if not np.isfinite(hi):
        # A stiffness scale: the one that carries the whole load at the largest angle, plus the one that
        # cancels the reflected motor inertia I_m r^2 (a sinusoid's optimum is A_tau/A_q + I_m r^2 w^2;
        # with zero load torque only the second term is left).
        scale = 0.0
        for t in tasks:
            a = t.actuator or actuator
            tr = t.trajectory
            scale = max(scale, (float(np.max(np.abs(tr.torque_nm)))
                                + a.inertia_kg_m2 * a.gear_ratio**2 * float(np.max(np.abs(tr.acceleration_rad_per_s2))))
                        / q_max)
        top = max(lo, 0.0) + max(scale, 1e-12)
        for _ in range(400):
            # convex: once f stops decreasing between top and 2 top, the minimiser is below 2 top
            # (not below top: the minimum may lie between the two)
            if f(2.0 * top) >= f(top):
                break
            top *= 2.0
        else:
            raise ValueError("eq. 9 keeps decreasing with the parallel stiffness: pass a finite "
                             "bounds_nm_per_rad[1]")
        hi = 2.0 * top
    return float(convex_scalar_min(f, lo, hi, (hi - lo) / 10.0))


@dataclass(frozen=True)
class ParallelDesign:
    """Result of :func:`design_with_parallel_spring`.

    Attributes
    ----------
    parallel_stiffness_nm_per_rad : float
        The best :math:`k_p` of the grid [N·m/rad].
    design : SpringDesign
        The optimal series spring at that :math:`k_p` (its energies are those of the series path).
    table : pandas.DataFrame
        One row per grid stiffness: feasibility, the binding constraints, compliance, and the
        energies of eq. 9, eq. 8 and without regeneration [J] (weighted sum over tasks).
    """

    parallel_stiffness_nm_per_rad: float
    design: object
    table: object


def design_with_parallel_spring(traj, actuator: ActuatorParams, parallel_stiffnesses_nm_per_rad, *, weights=None,
                                **design_kwargs) -> ParallelDesign:
    r"""Series and parallel spring together, by a sweep over :math:`k_p` with the exact series solve inside.

    Not jointly convex (the motor velocity holds :math:`k_p\alpha`), so the parallel stiffness
    is swept over the given grid and, at each, :func:`~seadesign.design.design_spring` finds
    the globally optimal series spring; the best grid point is returned.

    Parameters
    ----------
    traj : LoadTrajectory, Task or sequence of them
        The task(s).
    actuator : ActuatorParams
        Motor and transmission.
    parallel_stiffnesses_nm_per_rad : array_like
        Grid of :math:`k_p` [N·m/rad] (0 = no parallel spring; include it to compare).
    weights : sequence of float, optional
        Task weights.
    **design_kwargs
        Passed to :func:`~seadesign.design.design_spring` (objective, segments, limits).

    Raises
    ------
    InfeasibleDesignError
        When no grid stiffness admits a feasible series spring.
    """
    import pandas as pd

    k_grid = parallel_stiffnesses_nm_per_rad
    # one number is a grid of one; anything else is checked as given (np.atleast_1d of a ragged list would raise
    # numpy's unnamed "inhomogeneous shape")
    grid = as_array("parallel_stiffnesses_nm_per_rad", [k_grid] if np.isscalar(k_grid) else k_grid)
    rows, best = [], None
    for k in grid:
        tasks = parallel_tasks(traj, float(k), weights)
        try:
            d = design_spring(tasks, actuator, **design_kwargs)
        except InfeasibleDesignError as exc:
            rows.append({"parallel_stiffness_nm_per_rad": float(k), "feasible": False,
                         "binding": ", ".join(exc.conflicts), "compliance_mrad_per_nm": np.nan,
                         "energy_convex_j": np.nan, "energy_exact_j": np.nan, "energy_no_regen_j": np.nan})
            continue
        comp = getattr(d.spring, "compliance_rad_per_nm", np.nan)
        rows.append({"parallel_stiffness_nm_per_rad": float(k), "feasible": True,
                     "binding": ", ".join(d.active_constraints), "compliance_mrad_per_nm": 1e3 * comp,
                     "energy_convex_j": d.energy_convex_j, "energy_exact_j": d.energy_exact_j,
                     "energy_no_regen_j": d.energy_no_regen_j})
        if best is None or d.objective_value < best[1].objective_value:
            best = (float(k), d)
    table = pd.DataFrame(rows)
    if best is None:
        raise InfeasibleDesignError("no parallel stiffness of the grid admits a feasible series spring",
                                    sorted(set(", ".join(table["binding"]).split(", "))))
    return ParallelDesign(best[0], best[1], table)
