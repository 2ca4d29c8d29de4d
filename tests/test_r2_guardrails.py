"""A nonlinear design's refusals: each conflicting limit named with its value, and the spring's guard-rails."""

from __future__ import annotations

import numpy as np
import pytest

import seadesign as sd
from seadesign.affine import motor_affine
from seadesign.design import InfeasibleDesignError, design_spring

ACT = sd.ActuatorParams.table_i()
SINE = sd.LoadTrajectory.sinusoid(2.0)
# the same load at a slower pace: two tasks take the general problem (separable.solve), not the one-pass path
SLOW = sd.LoadTrajectory.sinusoid(1.0)


def _conflict(traj, **kw):
    with pytest.raises(InfeasibleDesignError) as exc:
        design_spring(traj, ACT, segments=4, **kw)
    return exc.value


def _rigid_peak_velocity(trajs):
    """Peak motor velocity of the rigid actuator (eq. 7 at α = 0), written out: r·max|q̇_l|."""
    return max(ACT.gear_ratio * float(np.max(np.abs(t.velocity_rad_per_s))) for t in trajs)


@pytest.mark.parametrize("traj, method", [(SINE, "exact"), ([SINE, SLOW], "exact"), (SINE, "cvxpy"),
                                          ([SINE, SLOW], "cvxpy")])
def test_elongation_against_velocity_names_both_with_their_values(traj, method):
    trajs = traj if isinstance(traj, list) else [traj]
    # half the rigid peak velocity needs compliance (eq. 7: the rigid motor is the fastest at this load, A_q/A_τ
    # rests it), and an elongation of 1 µrad forbids any compliance that helps
    v = 0.5 * _rigid_peak_velocity(trajs)
    assert v == pytest.approx(0.5 * float(np.max(np.abs(motor_affine(SINE, ACT).velocity.offset))), rel=1e-12)
    err = _conflict(traj, method=method, max_velocity_rad_per_s=v, max_elongation_rad=1e-6)
    assert set(err.conflicts) == {"max_velocity_rad_per_s (peak)", "max_elongation_rad"}
    msg = str(err)
    assert f"max_velocity_rad_per_s={v:g} (peak)" in msg, msg
    assert "max_elongation_rad=1e-06" in msg, msg


@pytest.mark.parametrize("traj", [SINE, [SINE, SLOW]])
def test_elongation_against_the_lower_compliance_names_both_with_their_values(traj):
    err = _conflict(traj, min_compliance_rad_per_nm=0.01, max_elongation_rad=1e-4)
    assert set(err.conflicts) == {"max_elongation_rad", "min_compliance_rad_per_nm"}
    assert "max_elongation_rad=0.0001" in str(err) and "min_compliance_rad_per_nm=0.01" in str(err), str(err)


def test_an_empty_box_names_both_ends_with_their_values():
    v = 0.5 * _rigid_peak_velocity([SINE])
    err = _conflict(SINE, max_velocity_rad_per_s=v, max_compliance_rad_per_nm=1e-6)
    assert set(err.conflicts) == {"max_velocity_rad_per_s (peak)", "max_compliance_rad_per_nm"}
    msg = str(err)
    assert f"max_velocity_rad_per_s={v:g} (peak)" in msg and "max_compliance_rad_per_nm=1e-06" in msg, msg
    assert "allows at most 1e-06" in msg, msg  # the segment's box, end by end


def test_rms_against_elongation_names_both_with_their_values():
    v = 0.5 * _rigid_peak_velocity([SINE]) / np.sqrt(2)  # half the rigid RMS of a sinusoid (peak/√2)
    err = _conflict([SINE, SLOW], max_velocity_rad_per_s=v, velocity_norm="rms", max_elongation_rad=1e-7)
    assert {"max_velocity_rad_per_s (rms)", "max_elongation_rad"} <= set(err.conflicts)
    assert f"max_velocity_rad_per_s={v:g} (rms)" in str(err) and "max_elongation_rad=1e-07" in str(err), str(err)
