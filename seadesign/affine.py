r"""The parts of eqs. 7, 1 and 5 that are affine in the compliance, for the design core.

For a linear spring (or per sample, a nonlinear one) the motor velocity of eq. 7, its
acceleration, the friction-free torque of eq. 1 and the voltage of eq. 5 are
``offset + slope·α``. :func:`motor_affine` gets both parts by evaluating the kernels of
:mod:`seadesign.model` themselves (no second copy of the equations), for one gear ratio or a
trailing axis of them; :func:`affine_rows` gives them as coefficient rows over the five load
channels (``CHANNELS``), so that a trajectory's sums serve every actuator.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from .model import _check, _eq1, _eq5, _eq7
from .parameters import ActuatorParams
from .trajectories import LoadTrajectory

__all__ = ["Affine", "MotorAffine", "motor_affine", "affine_rows", "CHANNELS"]


class Affine(NamedTuple):
    """A per-sample quantity ``offset + slope * α`` (both ``(n,)`` arrays)."""

    offset: np.ndarray
    slope: np.ndarray

    def at(self, alpha):
        """Its value at per-sample compliances ``alpha`` (broadcast).

        Parameters
        ----------
        alpha : float or array_like
            Compliance of each sample [rad/(N·m)]; broadcasts against ``offset`` and ``slope``.
        """
        return self.offset + self.slope * alpha


class MotorAffine(NamedTuple):
    """Motor velocity (eq. 7), acceleration, friction-free torque (eq. 1) and voltage (eq. 5) as :class:`Affine`."""

    velocity: Affine
    acceleration: Affine
    torque: Affine
    voltage: Affine


def motor_affine(traj: LoadTrajectory, actuator: ActuatorParams, gear_ratios=None) -> MotorAffine:
    r"""The parts of eqs. 7, 1 and 5 that are affine in the compliance, from the kernels themselves.

    Each kernel is linear in its compliance-dependent inputs, so evaluating it
    at :math:`\alpha = 0` gives the offset and evaluating it on the
    compliance-proportional part alone gives the slope, exactly (no
    difference of two evaluations). With friction neglected the motor torque is
    :math:`\gamma_1\alpha_s + \gamma_2` (the :math:`\gamma` of eq. 8).

    Parameters
    ----------
    traj : LoadTrajectory
        The load.
    actuator : ActuatorParams
        Motor and transmission.
    gear_ratios : array_like, optional
        Ratios to evaluate at once instead of the actuator's: every part then has
        shape ``(n, len(gear_ratios))``.
    """
    _check(traj, actuator)
    if gear_ratios is None:  # one product of the kernels' coefficient rows with the channel block
        rows = _stacked_rows(actuator) @ traj._block[2:]
        return MotorAffine(*(Affine(rows[2 * k], rows[2 * k + 1]) for k in range(4)))
    r = np.asarray(gear_ratios, dtype=float)
    split = _ratio_rows(actuator)
    if split is not None:  # each part is r·(row₁ @ X) + (row₋₁ @ X)/r: two products per part, not the kernels per column
        up, down = split
        X = traj._block[2:]
        pu, pd = up @ X, down @ X  # (8, n)
        inv = 1.0 / r
        cols = []
        for k in range(8):
            a = np.multiply.outer(pu[k], r) if up[k].any() else None
            if down[k].any():
                d = np.multiply.outer(pd[k], inv)
                a = d if a is None else a + d
            cols.append(a if a is not None else np.zeros((X.shape[1], r.size)))
        return MotorAffine(*(Affine(cols[2 * k], cols[2 * k + 1]) for k in range(4)))
    r, col = r[None, :], (lambda v: v[:, None])
    return _affine_parts(col(traj.velocity_rad_per_s), col(traj.acceleration_rad_per_s2), col(traj.torque_nm),
                         col(traj.torque_rate_nm_per_s), col(traj.torque_accel_nm_per_s2), actuator, r)


def _affine_parts(qd, ddq_l, tau_l, td, ddtau, actuator, r) -> MotorAffine:
    """Eqs. 7, 1 (friction neglected) and 5 split into offset and slope, evaluated by the kernels."""
    zero = 0.0  # the compliance-free or load-free input of each kernel (broadcasts)
    dq = Affine(_eq7(qd, zero, 0.0, r), _eq7(zero, td, 1.0, r))
    ddq = Affine(_eq7(ddq_l, zero, 0.0, r), _eq7(zero, ddtau, 1.0, r))
    tau = Affine(_eq1(ddq.offset, dq.offset, tau_l, actuator, 0.0, False, r),
                 _eq1(ddq.slope, dq.slope, zero, actuator, 0.0, False, r))
    kt, rm = actuator.torque_constant_nm_per_a, actuator.resistance_ohm
    volt = Affine(_eq5(tau.offset, dq.offset, kt, rm), _eq5(tau.slope, dq.slope, kt, rm))
    return MotorAffine(dq, ddq, tau, volt)


def _stacked_rows(actuator) -> np.ndarray:
    """:func:`affine_rows` as one ``(8, 5)`` matrix: offset and slope of each part in turn (cached on the record)."""
    rows = actuator.__dict__.get("_affine_matrix")
    if rows is None:
        rows = np.array([v for part in affine_rows(actuator) for v in part])
        object.__setattr__(actuator, "_affine_matrix", rows)
    return rows


def _ratio_rows(actuator):
    """``(M₁, M₋₁)`` with ``affine_rows`` at ratio r equal to ``r M₁ + M₋₁/r`` (eqs. 7, 1, 5 hold r and 1/r only).

    Found from the kernels at r = 1 and r = 2 and checked at r = 3; None if the check fails
    (then :func:`motor_affine` evaluates the kernels per ratio). Cached on the record.
    """
    split = actuator.__dict__.get("_ratio_rows", False)
    if split is False:
        m1, m2, m3 = (_stacked_rows(actuator.replace(gear_ratio=g)) for g in (1.0, 2.0, 3.0))
        up = (m2 - 0.5 * m1) / 1.5  # from m(1) = M₁ + M₋₁ and m(2) = 2M₁ + M₋₁/2
        down = m1 - up
        ok = np.allclose(3.0 * up + down / 3.0, m3, rtol=1e-12, atol=1e-300)
        split = (up, down) if ok else None
        object.__setattr__(actuator, "_ratio_rows", split)
    return split


#: The load channels that eqs. 7, 1 and 5 are linear in, in the order of :func:`affine_rows`.
CHANNELS = ("velocity_rad_per_s", "acceleration_rad_per_s2", "torque_nm", "torque_rate_nm_per_s",
            "torque_accel_nm_per_s2")


@functools.lru_cache(maxsize=512)
def affine_rows(actuator: ActuatorParams) -> MotorAffine:
    r""":func:`motor_affine` as coefficient rows over the load channels (``CHANNELS``).

    Eqs. 7, 1 (friction neglected) and 5 are linear in the five load channels
    :math:`(\dot q_l, \ddot q_l, \tau_l, \dot\tau_l, \ddot\tau_l)`, so each offset and slope is
    ``row @ X`` for the trajectory's ``(5, n)`` channel matrix ``X``. The rows are the
    kernels evaluated on the unit basis of the channels (not a second copy of the
    equations); cached per actuator (the record is frozen).

    Parameters
    ----------
    actuator : ActuatorParams
        Motor and transmission.

    Returns
    -------
    MotorAffine
        Every offset and slope as a ``(5,)`` row of channel coefficients.

    Examples
    --------
    >>> import seadesign as sd
    >>> rows = affine_rows(sd.ActuatorParams.table_i())
    >>> rows.velocity.slope.tolist()  # eq. 7: -r times the torque rate
    [0.0, 0.0, 0.0, -50.0, 0.0]
    """
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    basis = np.eye(len(CHANNELS))
    parts = _affine_parts(*basis, actuator, actuator.gear_ratio)
    return MotorAffine(*(Affine(np.broadcast_to(a.offset, (5,)).copy(), np.broadcast_to(a.slope, (5,)).copy())
                         for a in parts))
