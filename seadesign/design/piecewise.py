r"""A nonlinear spring in one pass: the common design (one task, peak limits, eq. 9) without the general problem.

The nonlinear-spring counterpart of :mod:`seadesign.design.linear`. With the spring of eq. 10,
sample :math:`i` sees the compliance of its segment :math:`s(i)`, and every quantity the
design needs is linear in the five load channels :math:`X`
(:data:`seadesign.affine.CHANNELS`):

* eq. 9 split by segment, :math:`\sum_s f_s(\alpha_s)`, from the per-segment Gram
  matrices of :math:`X` and the kinks in (segment, z) order, both cached per trajectory and
  breakpoints (:mod:`seadesign.design.segmentation`; :func:`~seadesign.design.separable.segment_energy`);
* each peak limit (motor velocity eq. 7, friction-free torque eq. 1, voltage eq. 5) is a
  row of offsets and one of slopes over the channels, so on the samples grouped by segment
  all their per-sample intervals (:func:`~seadesign.design.constraints.sample_intervals`)
  and their per-segment intersections come from one product and one reduction;
* the elongation limit is the two couplings at the extreme torques
  (:func:`~seadesign.design.separable.elongation_couplings`).

The exact decomposition solver (:func:`~seadesign.design.decomposition.solve_arrays`) then
gives the optimum, and the limits' values there come from the same rows.
:func:`~seadesign.design.design_spring` takes this path when it applies (one task without a
tolerance, ``segments > 1``, an eq. 9 objective, peak velocity, torque, voltage and elongation
limits, a constant Coulomb level); otherwise :func:`solve` returns None and the general
problem (:class:`~seadesign.design.problem.DesignProblem`, :func:`seadesign.design.separable.solve`)
is built. Both paths give the same design; a property test holds them together.
"""

from __future__ import annotations

import math

import numpy as np

from .constraints import sample_intervals
from .linear import _actuator_terms, is_flat, peak_kinds, trajectory_sums
from .segmentation import segmentation
from .separable import (_LOWER, _UPPER, _check_reachable, _tighten, elongation_couplings, limit_values,
                        segment_energy, solve_arrays)

__all__ = ["solve"]


def solve(traj, actuator, objective, constraints, lower, upper, breakpoints):
    """Design a nonlinear spring for one task in one pass, or None when this path does not apply.

    Parameters
    ----------
    traj : LoadTrajectory
        The task.
    actuator : ActuatorParams
        Motor and transmission.
    objective : WeightedObjective
        The objective (this path takes eq. 9 energies only).
    constraints : list of Constraint
        The limits (this path takes peak velocity, torque, voltage and elongation).
    lower, upper : float or None
        Compliance bounds [rad/(N·m)].
    breakpoints : ndarray, shape (m + 1,)
        Checked segment breakpoints [N·m].

    Returns
    -------
    tuple or None
        ``(compliances, constraint table, objective value, flat)``: the exact optimum
        [rad/(N·m)] per segment, ``name -> (value, bound)`` at it, eq. 9 there [J], and
        whether the objective is flat in the compliances.

    Raises
    ------
    InfeasibleDesignError
        No compliances meet the limits; ``conflicts`` names those in conflict.
    """
    if actuator.gear_load_coulomb_fraction:
        return None
    weights = objective.energy_weights
    if weights is None:
        return None
    kinds = peak_kinds(constraints)
    if kinds is None or kinds.count(None) > 1:
        return None
    peak = [(con, kind) for con, kind in zip(constraints, kinds) if kind is not None]
    elongation = next((con for con, kind in zip(constraints, kinds) if kind is None), None)

    G = segmentation(traj, breakpoints)
    a2, a1, a0, K = segment_energy(G, traj, actuator, *weights)
    m = G.m
    names = [_LOWER, _UPPER]
    lo, lo_by = np.full(m, float(lower)), np.zeros(m, np.intp)
    hi, hi_by = np.full(m, math.inf if upper is None else float(upper)), np.ones(m, np.intp)
    k = len(peak)
    if k:  # every peak limit on the samples grouped by segment: one product, one reduction per end
        rows = _actuator_terms(actuator).stacked(tuple(kind for _, kind in peak))
        OP = rows @ G.channels
        O, P = OP[:k], OP[k:]
        lo_i, hi_i = sample_intervals(P, O, np.array([con.bound for con, _ in peak])[:, None])
        seg_lo, seg_hi = np.full((k, m), -math.inf), np.full((k, m), math.inf)
        seg_lo[:, G.full] = np.maximum.reduceat(lo_i, G.starts, axis=1)
        seg_hi[:, G.full] = np.minimum.reduceat(hi_i, G.starts, axis=1)
        for j, (con, _) in enumerate(peak):
            _check_reachable(con, lo_i[j])
            names.append(con.name)
            _tighten(lo, hi, lo_by, hi_by, seg_lo[j], seg_hi[j], j + 2)
    names = np.array(names, dtype=object)
    el = None if elongation is None else elongation_couplings(G, elongation)
    shown = limit_values(constraints, lower, upper)  # an infeasible design's message gives each limit's value
    if K is None:
        alpha = solve_arrays(a2, a1, (), (), (), lo, hi, el, lo_names=names[lo_by], hi_names=names[hi_by],
                             limits=shown)
        value = float(a2 @ (alpha * alpha) + a1 @ alpha) + a0
    else:
        alpha = solve_arrays(a2, a1, K.z, K.w, K.seg, lo, hi, el, lo_names=names[lo_by], hi_names=names[hi_by],
                             kinks=K, limits=shown)
        value = float(a2 @ (alpha * alpha) + a1 @ alpha) + a0 + float(K.w @ np.abs(alpha[K.seg] - K.z))
    peaks = iter(np.abs(O + P * np.repeat(alpha, G.count)).max(axis=1).tolist() if k else ())
    table = {}
    for con in constraints:
        v = float(np.max(np.abs(G.elongation_rows @ alpha))) if con is elongation else next(peaks)
        table[con.name] = (v, con.bound)
    return alpha, table, value, is_flat(trajectory_sums(traj), _actuator_terms(actuator))
