r"""The data of a spring-design problem: tasks, their tolerance scenarios, and the segments of the spring.

A :class:`Scenario` is one task at one compliance scale (a manufacturing
tolerance evaluates every task at :math:`(1 \pm x)\alpha`). It holds, once,
every per-sample quantity the design needs in the form
``offset + slope * α_{s(i)}`` — motor velocity (eq. 7), acceleration, torque
with friction neglected (eq. 1) and supply voltage (eq. 5), from
:func:`seadesign.affine.motor_affine` — and the coefficients of eq. 9.
Trajectories are validated when they are built and trusted here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._cache import cached_on
from .._checks import as_int, as_nonnegative, as_positive
from ..energy import EnergyCoefficients, coefficients_from_affine
from ..model import Affine, MotorAffine, motor_affine
from ..parameters import ActuatorParams
from ..trajectories import LoadTrajectory
from .errors import InfeasibleDesignError
from .segmentation import segmentation

__all__ = ["Task", "Scenario", "DesignProblem", "as_tasks", "default_breakpoints", "compliance_bounds",
           "resolve_breakpoints", "normalised", "empty_segments", "check_segments_hold_samples",
           "NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM"]


@dataclass(frozen=True)
class Task:
    """One load trajectory in a (multi-task or robust) design.

    Parameters
    ----------
    trajectory : LoadTrajectory
        The task's load motion and torque.
    weight : float, default 1
        Weight of its energy in the objective (e.g. the share of time spent
        walking); weights need not sum to one: a design normalises them (a weighted
        mean). A weight of 0 keeps the task's constraints but not its energy.
    actuator : ActuatorParams, optional
        An actuator for this task only (e.g. a scenario with perturbed motor
        constants); the design's actuator otherwise.
    name : str
        Label used in reports.
    """

    trajectory: LoadTrajectory
    weight: float = 1.0
    actuator: ActuatorParams | None = None
    name: str = ""

    def __post_init__(self):
        if not isinstance(self.trajectory, LoadTrajectory):
            raise TypeError(f"trajectory must be a LoadTrajectory, got {type(self.trajectory).__name__}")
        object.__setattr__(self, "weight", as_nonnegative("weight", self.weight))
        if self.actuator is not None and not isinstance(self.actuator, ActuatorParams):
            raise TypeError(f"actuator must be an ActuatorParams, got {type(self.actuator).__name__}")
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a str, got {type(self.name).__name__} {self.name!r}")


def as_tasks(traj, weights=None, *, name: str = "traj") -> list[Task]:
    """Normalise a trajectory, a :class:`Task` or a sequence of them (with optional weights) to tasks.

    Parameters
    ----------
    traj : LoadTrajectory, Task or sequence of them
        The task(s).
    weights : sequence of float, optional
        One weight per task (overrides the tasks' own); see :func:`normalised`.
    name : str, default "traj"
        The argument's name in the caller's vocabulary (``"tasks"`` for ``design_actuator``), for errors.
    """
    if weights is None and type(traj) is LoadTrajectory:  # the common call: the trajectory's own task (cached)
        task = traj.__dict__.get("_task")
        if task is None:
            task = object.__new__(Task)
            for field, value in (("trajectory", traj), ("weight", 1.0), ("actuator", None), ("name", traj.label)):
                object.__setattr__(task, field, value)
            object.__setattr__(traj, "_task", task)
        return [task]
    if isinstance(traj, (LoadTrajectory, Task)):
        items = [traj]
    elif isinstance(traj, (list, tuple)):
        items = list(traj)
        if not items:
            raise ValueError(f"{name} must hold at least one trajectory, got an empty sequence")
    else:
        raise TypeError(f"{name} must be a LoadTrajectory, a Task or a sequence of them, got {type(traj).__name__}")
    if weights is not None:
        if isinstance(weights, (str, bytes)) or not hasattr(weights, "__len__"):
            raise TypeError(f"weights must be a sequence of numbers, got {weights!r}")
        w = list(weights)
        if len(w) != len(items):
            raise ValueError(f"weights must have one value per trajectory of {name} ({len(items)}), got {len(w)}")
    tasks = []
    for k, item in enumerate(items):
        if isinstance(item, Task):
            task = item if weights is None else Task(item.trajectory, weights[k], item.actuator, item.name)
        elif isinstance(item, LoadTrajectory):
            task = Task(item, 1.0 if weights is None else weights[k], None, item.label)
        else:
            raise TypeError(f"{name}[{k}] must be a LoadTrajectory or a Task, got {type(item).__name__}")
        tasks.append(task)
    if sum(t.weight for t in tasks) <= 0:
        raise ValueError("weights must not all be zero")
    return tasks


def normalised(tasks: list) -> list:
    """The tasks with weights scaled to sum to 1: a weighted *mean* of energy per cycle (the designs' convention).

    Parameters
    ----------
    tasks : list of Task
        From :func:`as_tasks`.
    """
    total = sum(t.weight for t in tasks)
    if total == 1.0:
        return tasks
    return [Task(t.trajectory, t.weight / total, t.actuator, t.name) for t in tasks]


def default_breakpoints(tasks_or_traj, segments: int) -> np.ndarray:
    """Equal-width torque segments covering every task's torque range and zero [N·m].

    Parameters
    ----------
    tasks_or_traj : LoadTrajectory, Task or sequence
        The task(s) whose torque range is divided.
    segments : int
        Number of segments."""
    tasks = as_tasks(tasks_or_traj, None)
    segments = as_int("segments", segments, minimum=1)
    lo = min(float(t.trajectory.torque_nm.min()) for t in tasks)
    hi = max(float(t.trajectory.torque_nm.max()) for t in tasks)
    lo, hi = min(lo, 0.0), max(hi, 0.0)
    if hi - lo <= 0:
        raise ValueError("the load torque is identically zero: no torque range to divide into segments; "
                         "pass breakpoints_nm explicitly")
    return np.linspace(lo, hi, segments + 1)


#: The default smallest compliance of a nonlinear spring's segments [rad/(N·m)]: a stiffness of at
#: most 1e6 N·m/rad (0.1 mrad at 100 N·m, rigid in practice), so that every segment can be inverted
#: (``spring.torque_nm(deflection)``); a linear spring's default is 0 (the rigid actuator).
NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM = 1e-6


def compliance_bounds(min_compliance_rad_per_nm, max_compliance_rad_per_nm, segments: int = 1):
    """The checked compliance bounds ``(lower, upper)`` [rad/(N·m)] (``upper`` None: none), or the conflict.

    Parameters
    ----------
    min_compliance_rad_per_nm : float or None
        Lower bound, ``>= 0``; None: 0 for a linear spring, ``NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM``
        for a nonlinear one (``segments > 1``), which keeps every segment invertible.
    max_compliance_rad_per_nm : float or None
        Upper bound, ``> 0``, or None.
    segments : int, default 1
        Segments of the spring.
    """
    if min_compliance_rad_per_nm is None:
        min_compliance_rad_per_nm = NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM if segments > 1 else 0.0
    lower = as_nonnegative("min_compliance_rad_per_nm", min_compliance_rad_per_nm)
    upper = None if max_compliance_rad_per_nm is None else as_positive("max_compliance_rad_per_nm",
                                                                        max_compliance_rad_per_nm)
    if upper is not None and upper < lower:
        raise InfeasibleDesignError(f"max_compliance_rad_per_nm={upper!r} is below min_compliance_rad_per_nm={lower!r}",
                                    ["min_compliance_rad_per_nm", "max_compliance_rad_per_nm"])
    return lower, upper


def resolve_breakpoints(tasks, segments: int, breakpoints_nm=None):
    """The torque breakpoints of an ``m``-segment spring [N·m], checked; None for a linear spring.

    Parameters
    ----------
    tasks : list of Task
        The tasks (their torque range and zero set the default equal-width segments).
    segments : int
        Number of segments (already checked).
    breakpoints_nm : array_like, optional
        Given breakpoints (``segments + 1`` increasing values), checked even for ``segments == 1``.
    """
    if segments == 1 and breakpoints_nm is None:
        return None
    if breakpoints_nm is None:
        if len(tasks) != 1:
            b = default_breakpoints(tasks, segments)
            check_segments_hold_samples(tasks, b)
            return b
        # one task: its default breakpoints, computed once per trajectory and segment count (read-only)
        store = cached_on(tasks[0].trajectory, "_default_breakpoints", dict)
        b = store.get(segments)
        if b is None:
            b = default_breakpoints(tasks, segments)
            check_segments_hold_samples(tasks, b)
            b.flags.writeable = False
            store[segments] = b
        return b
    from ..springs import PiecewiseLinearSpring

    b = PiecewiseLinearSpring(breakpoints_nm, np.zeros(np.size(breakpoints_nm) - 1)).breakpoints_nm
    if b.size - 1 != segments:
        raise ValueError(f"breakpoints_nm gives {b.size - 1} segments but segments={segments}")
    return b if segments > 1 else None


def empty_segments(tasks, breakpoints_nm) -> np.ndarray:
    """The segments that hold no sample of any task's load torque (indices, increasing).

    Parameters
    ----------
    tasks : list of Task
        The tasks.
    breakpoints_nm : ndarray, shape (m + 1,)
        Increasing torque breakpoints [N·m] (the outer segments extend to ±inf).
    """
    from ..springs import _segment_index

    b = np.asarray(breakpoints_nm, dtype=float)
    held = np.zeros(b.size - 1, dtype=bool)
    for t in tasks:
        held[_segment_index(t.trajectory.torque_nm, b)] = True
    return np.flatnonzero(~held)


def check_segments_hold_samples(tasks, breakpoints_nm) -> None:
    """Refuse default (equal-width) segments of which some hold no sample, and suggest a count that has none.

    A segment no sample falls in has no energy of its own: its compliance is set only by the
    elongation limit and the bounds (rigid, or any value), which no data support. The suggested
    count is the largest below ``m`` whose equal-width segments all hold a sample (at most the
    torque range over the largest torque step between neighbouring samples, cycle closed, always
    qualifies).

    Parameters
    ----------
    tasks : list of Task
        The tasks.
    breakpoints_nm : ndarray, shape (m + 1,)
        The default breakpoints of ``m`` segments [N·m].

    Raises
    ------
    ValueError
        Naming how many segments are empty, which, and the suggested ``segments``.
    """
    m = np.size(breakpoints_nm) - 1
    empty = empty_segments(tasks, breakpoints_nm)
    if not empty.size:
        return
    tau = np.concatenate([t.trajectory.torque_nm for t in tasks])
    lo, hi = min(float(tau.min()), 0.0), max(float(tau.max()), 0.0)
    suggest = 1
    for k in range(min(m - 1, np.unique(tau).size), 1, -1):  # k distinct torques fill at most k segments
        if np.unique(np.searchsorted(np.linspace(lo, hi, k + 1)[1:-1], tau, side="right")).size == k:
            suggest = k  # as default_breakpoints(tasks, k) and empty_segments would find, in one pass
            break
    shown = ", ".join(str(int(k)) for k in empty[:10]) + (", …" if empty.size > 10 else "")
    n = sum(t.trajectory.torque_nm.size for t in tasks)
    raise ValueError(f"segments={m}: {empty.size} of the {m} equal-width torque segments hold no sample of the "
                     f"load ({n} samples; empty: {shown}), so no data set their compliance; segments={suggest} "
                     "leaves none empty (or pass breakpoints_nm)")


class _Once:
    """``f(*args)``, computed on the first call and kept (shared by a task's scenarios)."""

    __slots__ = ("f", "args", "value")

    def __init__(self, f, *args):
        self.f, self.args, self.value = f, args, None

    def __call__(self):
        if self.value is None:
            self.value = self.f(*self.args)
        return self.value


def _scaled(a: Affine, s: float) -> Affine:
    return a if s == 1.0 else Affine(a.offset, s * a.slope)


class Scenario:
    """One task at one compliance scale ``s``: the realised compliance is ``s * α``.

    Attributes
    ----------
    task : Task
        The task.
    actuator : ActuatorParams
        Its actuator.
    weight : float
        Weight in the objective (the task's, shared between its scales for a sum).
    scale : float
        Compliance scale [-].
    segment : ndarray of int or None
        Segment of each sample (None for a linear spring).
    segmentation : Segmentation or None
        The trajectory's segment structure (:mod:`~seadesign.design.segmentation`; None for a linear spring).
    parts : MotorAffine
        Eqs. 7, 1 (friction neglected) and 5 as offset + slope·α, slopes scaled by ``s``.
    coef : EnergyCoefficients
        Eq. 9's coefficients with the compliance scaled by ``s``.
    """

    def __init__(self, task: Task, actuator: ActuatorParams, weight: float, scale: float, parts: MotorAffine,
                 coef, segment, elongation_rows, segmentation=None):
        self.task, self.actuator, self.weight, self.scale = task, actuator, weight, scale
        self.traj = task.trajectory
        self.parts = MotorAffine(*(_scaled(a, scale) for a in parts))
        self._coef = coef  # EnergyCoefficients, or a function computing them (shared by a task's scales)
        self.segment = segment
        self.segmentation = segmentation
        self.elongation_rows = scale * elongation_rows  # (2, m): elongation at the smallest and largest torque

    @cached_property
    def coef(self) -> EnergyCoefficients:
        """Eq. 9's coefficients with the compliance scaled by ``scale`` (computed when first asked for)."""
        coef = self._coef if isinstance(self._coef, EnergyCoefficients) else self._coef()
        if self.scale == 1.0:
            return coef
        import dataclasses

        return dataclasses.replace(coef, gamma1=self.scale * coef.gamma1, torque_rate=self.scale * coef.torque_rate)

    def at_samples(self, alpha: np.ndarray) -> np.ndarray:
        """Per-sample compliance from the design vector ``alpha`` (length m); its one entry if linear.

        Parameters
        ----------
        alpha : ndarray, shape (m,)
            Design vector: one compliance per segment [rad/(N·m)].
        """
        return alpha[self.segment] if self.segment is not None else alpha[0]


class DesignProblem:
    """Tasks × tolerance scales, segmentation and aggregation of one design.

    Parameters
    ----------
    tasks : list of Task
        From :func:`as_tasks`.
    actuator : ActuatorParams
        The design's actuator (a task may carry its own).
    segments : int
        1 for a linear spring.
    breakpoints : ndarray or None
        Segment breakpoints [N·m] (None for a linear spring).
    scales : list of float
        Compliance scales of the tolerance (``[1.0]`` without one).
    aggregate : {"sum", "max"}
        How scenario objectives combine.
    """

    def __init__(self, tasks, actuator, segments, breakpoints, scales, aggregate):
        self.tasks, self.actuator, self.m = tasks, actuator, segments
        self.breakpoints, self.scales, self.aggregate = breakpoints, scales, aggregate
        self.scenarios = []
        share = len(scales) if aggregate == "sum" else 1
        for task in tasks:
            act = task.actuator or actuator
            traj = task.trajectory
            parts = motor_affine(traj, act)
            coef = _Once(coefficients_from_affine, traj, act, parts)
            tau = traj.torque_nm
            if breakpoints is None:
                seg = grouping = None
                rows = np.array([[float(tau.min())], [float(tau.max())]])
            else:  # 0 … m-1: the outer segments extend; computed once per (trajectory, breakpoints)
                grouping = segmentation(traj, breakpoints)
                seg, rows = grouping.segment, grouping.elongation_rows
            for s in scales:
                self.scenarios.append(Scenario(task, act, task.weight / share, s, parts, coef, seg, rows, grouping))

    @property
    def nominal(self) -> list:
        """The scenarios at scale 1 (one per task), or all of them when there is a tolerance."""
        return [sc for sc in self.scenarios if sc.scale == 1.0] or self.scenarios

    @cached_property
    def flat(self) -> bool:
        """True when no compliance changes anything: zero torque rate and zero γ1 in every task."""
        # eq. 7's slope is -r τ̇_l and eq. 1's (friction neglected) is γ1
        return all(not np.any(sc.parts.velocity.slope) and not np.any(sc.parts.torque.slope) for sc in self.scenarios)

    @cached_property
    def kink_scale(self) -> float:
        """The largest :math:`|\\dot q_l/\\dot\\tau_l|` over the tasks [rad/(N·m)]: beyond it every motor velocity only grows."""
        zmax = 0.0
        for sc in self.scenarios:
            td, qd = sc.coef.torque_rate, sc.coef.load_velocity
            nz = td != 0
            if np.any(nz):
                zmax = max(zmax, float(np.max(np.abs(qd[nz] / td[nz]))))
        return zmax if zmax > 0 else 1e-3

    @staticmethod
    def norm_p(p) -> float:
        """A velocity norm's ``p`` as a float (inf for the peak).

        Parameters
        ----------
        p : float
            Norm order, ``math.inf`` for the peak.
        """
        return math.inf if p == math.inf else float(p)
