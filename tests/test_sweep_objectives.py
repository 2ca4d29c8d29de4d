"""Gear sweeps with a motor-velocity objective run at batch speed and give design_spring's answer at every ratio."""

import math

import numpy as np
import pytest

import seadesign as sd
from seadesign import data
from seadesign.design import InfeasibleDesignError, design_spring
from seadesign.design.batch import design_gear_ratios
from seadesign.tasks import gear_ratio_sweep

ACT = sd.ActuatorParams.table_i()
KNEE = data.gait("walk_Winter", "knee", 70.0)
LIMITS = dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(15), max_voltage_v=True)
RATIOS = np.geomspace(5.0, 150.0, 40)


def _norm(traj, r, alpha, peak):
    """Eq. 7 by hand: r|q̇_l − α τ̇_l|, its peak or RMS over the cycle."""
    v = r * np.abs(traj.velocity_rad_per_s - alpha * traj.torque_rate_nm_per_s)
    return float(v.max()) if peak else float(np.sqrt(np.mean(v * v)))


@pytest.mark.parametrize("objective", ["rms_velocity", "peak_velocity"])
def test_every_ratio_as_design_spring_gives_it(objective):
    sweep = gear_ratio_sweep(KNEE, ACT, RATIOS, objective=objective, **LIMITS)
    peak = objective == "peak_velocity"
    n_feasible = 0
    for k, r in enumerate(RATIOS):
        try:
            d = design_spring(KNEE, ACT.replace(gear_ratio=float(r)), objective=objective, **LIMITS)
        except InfeasibleDesignError:
            assert not sweep.feasible[k]
            continue
        n_feasible += 1
        assert sweep.feasible[k]
        a = 1e-3 * sweep.compliance_mrad_per_nm[k]
        # the same objective value (Brent's 1e-13 bracket on a piecewise-linear peak: 1e-9 relative is ample)
        assert _norm(KNEE, r, a, peak) <= _norm(KNEE, r, d.compliance_rad_per_nm, peak) * (1 + 1e-9)
        # the least-squares optimum of the RMS is unique: the same compliance to rounding
        if not peak:
            assert a == pytest.approx(d.compliance_rad_per_nm, rel=1e-12)
        # the energies at those springs: equal to rounding for the RMS; for the peak, Brent's two runs (one
        # unbounded, one on the ratio's interval) locate the same kink of max|q̇_m| to ~1e-8 relative in compliance
        assert sweep.energy_convex_j[k] == pytest.approx(d.energy_convex_j, rel=1e-6 if peak else 1e-11)
    assert 0 < n_feasible < len(RATIOS)  # some ratios feasible, some not: both branches ran


def test_the_unconstrained_rms_optimum_is_the_same_at_every_ratio():
    b = design_gear_ratios(KNEE, ACT, RATIOS, objective="rms_velocity")
    # independently: least squares of q̇_l − α τ̇_l, which the gear ratio only scales
    qd, td = KNEE.velocity_rad_per_s, KNEE.torque_rate_nm_per_s
    np.testing.assert_allclose(b.compliance_rad_per_nm, float(qd @ td) / float(td @ td), rtol=1e-12)


def test_a_velocity_objective_on_the_true_model_or_a_nonlinear_spring_is_refused_by_name():
    with pytest.raises(ValueError, match="objective='rms_velocity'.*linear springs on the stand-in"):
        design_gear_ratios(KNEE, ACT, RATIOS, objective="rms_velocity", model="true")
    with pytest.raises(ValueError, match="objective='peak_velocity'.*linear springs on the stand-in"):
        design_gear_ratios(KNEE, ACT, RATIOS, objective="peak_velocity", segments=4)
    with pytest.raises(ValueError, match="objective must be one of"):
        design_gear_ratios(KNEE, ACT, RATIOS, objective="power")


def _rms_current(act, a):
    """Eq. 1's friction-free motor current by hand, its RMS over the cycle [A]."""
    r = act.gear_ratio
    qm = r * (KNEE.velocity_rad_per_s - a * KNEE.torque_rate_nm_per_s)
    qdd = r * (KNEE.acceleration_rad_per_s2 - a * KNEE.torque_accel_nm_per_s2)
    tau_m = act.inertia_kg_m2 * qdd + act.viscous_nm_s_per_rad * qm - KNEE.torque_nm / (r * act.gear_efficiency)
    return float(np.sqrt(np.mean((tau_m / act.torque_constant_nm_per_a) ** 2)))


@pytest.mark.parametrize("factor", [None, 1.02, 1.10])
def test_an_rms_current_limit_in_a_sweep_is_design_springs_at_every_ratio(factor):
    """The batch interval of the RMS current against design_spring per ratio, and eq. 1's current by hand.

    ``factor`` scales the least RMS current of the designs without the limit (None: the rating, True): a little
    above 1 the limit moves or excludes the designs of the ratios that draw more.
    """
    free = gear_ratio_sweep(KNEE, ACT, RATIOS, **LIMITS)
    least = min(_rms_current(ACT.replace(gear_ratio=float(r)), 1e-3 * c)
                for r, c, ok in zip(RATIOS, free.compliance_mrad_per_nm, free.feasible) if ok)
    bound = True if factor is None else factor * least
    lim = dict(LIMITS, max_rms_current_a=bound)
    sweep = gear_ratio_sweep(KNEE, ACT, RATIOS, **lim)
    seen = {True: 0, False: 0}
    for k, r in enumerate(RATIOS):
        act = ACT.replace(gear_ratio=float(r))
        try:
            d = design_spring(KNEE, act, **lim)
        except InfeasibleDesignError:
            assert not sweep.feasible[k]
            seen[False] += 1
            continue
        seen[True] += 1
        assert sweep.feasible[k]
        assert 1e-3 * sweep.compliance_mrad_per_nm[k] == pytest.approx(d.compliance_rad_per_nm, rel=1e-9, abs=1e-15)
        i_bound = act.continuous_torque_nm / act.torque_constant_nm_per_a if bound is True else bound
        assert _rms_current(act, 1e-3 * sweep.compliance_mrad_per_nm[k]) <= i_bound * (1 + 1e-9)
    assert seen[True] > 0
    if factor is not None:  # the limit acts: some design moved, or some ratio the others allow is excluded
        moved = np.sum(free.feasible & sweep.feasible
                       & ~np.isclose(sweep.compliance_mrad_per_nm, free.compliance_mrad_per_nm, rtol=1e-6))
        assert moved + (seen[False] - (~free.feasible).sum()) > 0


def test_an_rms_current_limit_is_refused_where_it_is_not_vectorised():
    with pytest.raises(ValueError, match="max_rms_current_a=.*vectorised for linear springs on the stand-in"):
        design_gear_ratios(KNEE, ACT, RATIOS, max_rms_current_a=6.0, model="true")
    # the sweep takes design_spring per ratio there instead, and agrees with it
    s = gear_ratio_sweep(KNEE, ACT, [18.0, 20.0, 22.0], model="true", max_rms_current_a=True,
                         max_velocity_rad_per_s=True)
    d = design_spring(KNEE, ACT.replace(gear_ratio=18.0), model="true", max_rms_current_a=True,
                      max_velocity_rad_per_s=True)
    assert 1e-3 * s.compliance_mrad_per_nm[0] == pytest.approx(d.compliance_rad_per_nm, rel=1e-12)
