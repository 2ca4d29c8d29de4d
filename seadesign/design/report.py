"""The result of a design, :class:`SpringDesign`, and the check every design passes before it is returned.

The constraint table (every constraint's value at the optimum, worst scenario)
is computed with the design, since no design is returned without being checked
against it; energies, peaks and per-task figures are computed from the model
kernels the first time they are read, so that a sweep pays only for what it
asks.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from ..energy import _eq8, energy_convex, inductive_power_w
from ..model import _eq5, _motor_state, _power, elongation_rad
from ..springs import LinearSpring

__all__ = ["SpringDesign", "FEASIBILITY_RTOL", "constraint_table", "violations"]

#: Relative tolerance to which every returned design meets its constraints:
#: ``value <= bound * (1 + FEASIBILITY_RTOL)`` (all solvers; a CVXPY result is
#: polished until it does, or refused).
FEASIBILITY_RTOL = 1e-9


def constraint_table(problem, constraints, alpha) -> dict:
    """``name -> (value, bound)`` of every constraint at ``alpha``, worst scenario.

    Parameters
    ----------
    problem : DesignProblem
        The scenarios.
    constraints : list of Constraint
        The constraints.
    alpha : ndarray
        Design vector [rad/(N·m)].
    """
    return {con.name: (max(con.value(sc, alpha) for sc in problem.scenarios), getattr(con, "reported_bound", con.bound))
            for con in constraints}


def violations(table: dict) -> dict:
    """The entries of a constraint table that exceed their bound by more than ``FEASIBILITY_RTOL``.

    Parameters
    ----------
    table : dict
        From :func:`constraint_table`.
    """
    return {k: (v, b) for k, (v, b) in table.items() if not v <= b * (1 + FEASIBILITY_RTOL)}


class SpringDesign:
    """The result of :func:`~seadesign.design.design_spring`.

    Attributes
    ----------
    spring : LinearSpring or PiecewiseLinearSpring
        The optimal spring.
    objective : dict
        The objective as ``{name: weight}``.
    objective_value : float
        Its value at the optimum (J for energy, rad/s for velocity norms).
    energy_convex_j, energy_exact_j : float
        Eq. 9 and eq. 8 at the optimum, weighted sum over the tasks [J].
    energy_no_regen_j : float
        Eq. 8 for a driver that cannot regenerate, :math:`\\int\\max(i_m v_s + L\\,i_m\\,di_m/dt, 0)\\,dt`
        (:func:`~seadesign.energy.energy_no_regen`; :math:`L` the winding inductance of a voltage
        limit with inductance, 0 otherwise), weighted sum over the tasks [J].
    peak_velocity_rad_per_s, rms_velocity_rad_per_s : float
        Motor velocity at the optimum (worst task) [rad/s].
    peak_elongation_rad : float
        Largest spring elongation [rad].
    peak_torque_nm : float
        Largest motor torque with friction (eq. 1) [N·m].
    peak_voltage_v : float
        Largest supply voltage magnitude (eq. 5, with friction) [V].
    peak_power_w : float
        Largest electrical power :math:`i_m v_s` (with friction) [W].
    constraints : dict
        ``name -> (value, bound)`` for every constraint imposed (all met to
        ``FEASIBILITY_RTOL``).
    active_constraints : tuple of str
        Constraints holding with equality (within 1e-6 relative), and those the solver names in
        ``also_active``: for a true-model design, a limit whose friction-kept value jumps where the
        optimum rests against it (:func:`~seadesign.design.true_limits.active_limits`), and a limit
        that the optimum without the peak limits breaks (eq. 8 is not convex, so a limit that
        moved the design need not hold with equality at its optimum).
    method, solver, status : str
        How it was solved.
    solve_time_s : float
        Wall time of the solve [s].
    per_task : list of dict
        Energy and velocity of each task at the optimum.
    optimum_unique : bool or None
        ``False`` when the objective is flat in the compliance (e.g. zero or
        constant load torque: every compliance gives the same value) and the
        returned spring is the tie-break, the *smallest* feasible compliance;
        ``True`` when the objective is strictly convex; ``None`` when not known.
    certificate : SegmentCertificate or None
        For eq. 10's nonlinear spring on the true model (``segments > 1, model="true"``): the
        design's eq. 8, a lower bound on every spring of those segments that meets the limits with
        friction kept, and the gap (:class:`~seadesign.design.true_segments.SegmentCertificate`);
        ``status`` is ``"optimal"`` when the gap is at rounding level, else ``"bounded"``. None otherwise.
    """

    certificate = None

    def __init__(self, spring, objective: dict, objective_value: float, constraints: dict, method: str, solver: str,
                 status: str, solve_time_s: float, tasks, actuator, optimum_unique=None, *, constraint_list=(),
                 scales=(1.0,), model: str = "convex", also_active=()):
        self.spring = spring
        self.objective = objective
        self.objective_value = float(objective_value)
        self.constraints = constraints
        self.active_constraints = tuple(k for k, (v, b) in constraints.items()
                                        if v >= b * (1 - 1e-6) or k in also_active)
        self.method, self.solver, self.status = method, solver, status
        self.solve_time_s = solve_time_s
        self.optimum_unique = optimum_unique
        self._tasks, self._actuator = tasks, actuator
        self._constraint_list, self._scales, self.model = tuple(constraint_list), tuple(scales), model

    @cached_property
    def limits_with_friction(self) -> dict:
        """``name -> (value, bound)`` of every limit imposed, evaluated with Coulomb friction kept (eq. 1's sign).

        For ``model="true"`` these are :attr:`constraints`; for the paper's stand-in
        (``model="convex"``) the limits were met with friction *neglected*, and this says what
        the hardware sees. Worst task and tolerance scale.
        """
        from .true_model import limits_with_friction

        if self.model == "true":
            return dict(self.constraints)
        return limits_with_friction(self._tasks, self._actuator, self._constraint_list, self.spring, self._scales,
                                    fallback=self.constraints)

    @property
    def margins_with_friction(self) -> dict:
        """``name -> margin`` of every limit with friction kept, :math:`1 - \\text{value}/\\text{bound}` [-].

        Positive: the limit holds with that share of its bound to spare; negative: it breaks by
        that share (:attr:`limits_with_friction` holds the values and bounds).
        """
        return {k: (1.0 - v / b if b != 0 else (0.0 if v == 0 else -math.inf))
                for k, (v, b) in self.limits_with_friction.items()}

    @property
    def feasible_with_friction(self) -> bool:
        """Whether every limit holds with friction kept (to ``FEASIBILITY_RTOL``): what the hardware must survive."""
        return all(v <= b * (1 + FEASIBILITY_RTOL) for v, b in self.limits_with_friction.values())

    def __repr__(self) -> str:
        return f"SpringDesign({self.summary()})"

    @property
    def compliance_rad_per_nm(self) -> float:
        """Compliance of a linear design [rad/(N·m)] (error for a nonlinear one)."""
        if not isinstance(self.spring, LinearSpring):
            raise AttributeError("a nonlinear design has one compliance per segment: see spring.compliances_rad_per_nm")
        return self.spring.compliance_rad_per_nm

    @cached_property
    def per_task(self) -> list:
        """Energy, velocity, elongation, torque, voltage and power of each task at the optimum."""
        rows = []
        # a design limited with the winding inductance loses, without regeneration, what the inductance returns
        inductance = next((c.inductance_h for c in self._constraint_list if getattr(c, "inductance_h", 0.0)), None)
        for t in self._tasks:
            tr, act = t.trajectory, t.actuator or self._actuator
            v, tau = _motor_state(tr, act, self.spring, True)  # eqs. 7 and 1 once for everything below
            power = _power(tau, v, act.motor_constant_nm_per_sqrt_w ** 2)  # the integrand of eq. 8
            rows.append({
                "task": t.name or tr.label,
                "weight": t.weight,
                "energy_convex_j": energy_convex(tr, act, self.spring),
                "energy_exact_j": _eq8(power, tr.dt_s),  # energy_exact and energy_no_regen, from the same trace
                "energy_no_regen_j": _eq8(power if inductance is None else
                                          power + inductive_power_w(tr, act, self.spring, inductance),
                                          tr.dt_s, regenerate=False),
                "peak_velocity_rad_per_s": float(np.max(np.abs(v))),
                "rms_velocity_rad_per_s": float(np.sqrt(np.mean(v**2))),
                "peak_elongation_rad": float(np.max(np.abs(elongation_rad(tr, self.spring)))),
                "peak_torque_nm": float(np.max(np.abs(tau))),
                "peak_voltage_v": float(np.max(np.abs(_eq5(tau, v, act.torque_constant_nm_per_a, act.resistance_ohm)))),
                "peak_power_w": float(np.max(power)),
            })
        return rows

    def _sum(self, key):
        return float(sum(r["weight"] * r[key] for r in self.per_task))

    def _max(self, key):
        return float(max(r[key] for r in self.per_task))

    energy_convex_j = property(lambda self: self._sum("energy_convex_j"), doc="Eq. 9, weighted over tasks [J].")
    energy_exact_j = property(lambda self: self._sum("energy_exact_j"), doc="Eq. 8, weighted over tasks [J].")
    energy_no_regen_j = property(lambda self: self._sum("energy_no_regen_j"),
                                 doc="Eq. 8 without regeneration, ∫max(i v + L i di/dt, 0) dt (L of the "
                                     "voltage limit with inductance, else 0), weighted over tasks [J].")
    peak_velocity_rad_per_s = property(lambda self: self._max("peak_velocity_rad_per_s"), doc="[rad/s], worst task.")
    rms_velocity_rad_per_s = property(lambda self: self._max("rms_velocity_rad_per_s"), doc="[rad/s], worst task.")
    peak_elongation_rad = property(lambda self: self._max("peak_elongation_rad"), doc="[rad], worst task.")
    peak_torque_nm = property(lambda self: self._max("peak_torque_nm"), doc="Eq. 1 with friction [N·m].")
    peak_voltage_v = property(lambda self: self._max("peak_voltage_v"), doc="Eq. 5 with friction [V].")
    peak_power_w = property(lambda self: self._max("peak_power_w"), doc="Largest i·v with friction [W].")

    def spec(self, **options):
        """The design's spec sheet (:func:`seadesign.spec.spec_sheet`): dict, JSON, CSV, Markdown and a figure.

        Parameters
        ----------
        **options
            Passed to :func:`seadesign.spec.spec_sheet`.
        """
        from ..spec import spec_sheet

        return spec_sheet(self, **options)

    @property
    def rigid_segments(self) -> tuple:
        """Segments of a nonlinear spring at most ``NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM`` compliant (rigid in
        practice: a stiffness of 1e6 N·m/rad or more); ``()`` for a linear spring."""
        from .problem import NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM

        if isinstance(self.spring, LinearSpring):
            return ()
        a = np.asarray(self.spring.compliances_rad_per_nm)
        return tuple(int(k) for k in np.flatnonzero(a <= NONLINEAR_MIN_COMPLIANCE_RAD_PER_NM * (1 + 1e-9)))

    @property
    def empty_segments(self) -> tuple:
        """Segments of a nonlinear spring that hold no sample of any task (given breakpoints only: the
        default equal-width segments are refused when one is empty); ``()`` for a linear spring."""
        from .problem import empty_segments

        if isinstance(self.spring, LinearSpring):
            return ()
        return tuple(int(k) for k in empty_segments(self._tasks, self.spring.breakpoints_nm))

    def summary(self) -> str:
        """A short human-readable report: the spec sheet's headline (``spec().headline``), then the design's details.

        The headline (rigid baseline, saving, tightest margin with friction kept, winding
        temperature after an hour) costs a spec sheet's evaluation, tens of milliseconds.
        """
        if isinstance(self.spring, LinearSpring):
            what = f"linear spring, compliance {1e3 * self.spring.compliance_rad_per_nm:.4g} mrad/(N·m)"
        else:
            what = f"nonlinear spring, {self.spring.n_segments} segments"
            for label, seg in (("rigid", self.rigid_segments), ("holding no sample", self.empty_segments)):
                if seg:
                    shown = ", ".join(map(str, seg[:8])) + (", …" if len(seg) > 8 else "")
                    what += f"; {len(seg)} {label} ({shown})"
        if self.optimum_unique is False:
            what += " (objective flat in compliance: not unique, smallest feasible compliance returned)"
        act = ", ".join(self.active_constraints) or "none"
        if self.model == "true":
            what += "; designed against eq. 8 with every limit with friction kept"
        elif self._constraint_list and not self.feasible_with_friction:
            broken = [f"{k} {v:.4g} > {b:.4g}" for k, (v, b) in self.limits_with_friction.items()
                      if not v <= b * (1 + FEASIBILITY_RTOL)]
            what += "; BREAKS with friction kept: " + ", ".join(broken)
        return (
            f"{self.spec().headline}\n"
            f"{what}; energy {self.energy_convex_j:.4g} J (eq. 9), {self.energy_exact_j:.4g} J (eq. 8); "
            f"peak velocity {self.peak_velocity_rad_per_s:.4g} rad/s; peak elongation "
            f"{math.degrees(self.peak_elongation_rad):.3g} deg; active constraints: {act}; "
            f"{self.method}/{self.solver} {self.status} in {1e3 * self.solve_time_s:.3g} ms"
        )


def _scaled(spring, scale: float):
    """The spring whose every compliance is ``scale`` times this one's (a tolerance scenario)."""
    if scale == 1.0:
        return spring
    if isinstance(spring, (int, float)):
        return scale * spring
    if isinstance(spring, LinearSpring):
        return LinearSpring(scale * spring.compliance_rad_per_nm)
    from ..springs import PiecewiseLinearSpring

    return PiecewiseLinearSpring(spring.breakpoints_nm, scale * spring.compliances_rad_per_nm)

