"""What binds a true-model design and what makes one impossible, held to brute-force grids."""

import math

import numpy as np
import pytest

import seadesign as sd
from seadesign import data
from seadesign.design import InfeasibleDesignError, design_spring
from seadesign.energy import energy_exact

T1 = sd.ActuatorParams.table_i()
SINE = sd.LoadTrajectory.sinusoid(2.0)
GRID = np.linspace(0.0, 0.05, 200001)  # compliances [rad/(N·m)]


def _peak_velocity(traj, act, alphas):
    """Eq. 7 by hand: r|q̇_l − α τ̇_l|, worst sample, per compliance."""
    return act.gear_ratio * np.max(np.abs(traj.velocity_rad_per_s[:, None]
                                          - traj.torque_rate_nm_per_s[:, None] * alphas[None, :]), axis=0)


def test_a_pair_that_cannot_hold_together_is_named_and_nothing_else():
    v0 = _peak_velocity(SINE, T1, GRID)
    bound_v = 0.3 * v0[0]  # the rigid spring breaks it; some compliances meet it
    ok_v = v0 <= bound_v
    assert ok_v.any() and not ok_v[0]
    a_min = GRID[np.argmax(ok_v)]  # the least compliance the velocity allows
    bound_e = 0.5 * a_min * float(np.max(np.abs(SINE.torque_nm)))  # elongation allows only α <= a_min / 2
    ok_e = GRID * float(np.max(np.abs(SINE.torque_nm))) <= bound_e
    assert ok_e.any() and not (ok_v & ok_e).any()  # each alone feasible on the grid, together not
    with pytest.raises(InfeasibleDesignError) as err:
        design_spring(SINE, T1, model="true", max_velocity_rad_per_s=bound_v, max_elongation_rad=bound_e,
                      max_voltage_v=1e3)
    assert set(err.value.conflicts) == {"max_velocity_rad_per_s (peak)", "max_elongation_rad"}
    assert "no compliance meets both of max_velocity_rad_per_s (peak) and max_elongation_rad" in str(err.value)


def test_a_limit_that_excludes_everything_alone_is_named_alone():
    knee = data.gait("walk_Winter", "knee", 70.0)
    act = T1.replace(gear_ratio=20.0)
    least = float(_peak_velocity(knee, act, GRID).min())  # no compliance moves the motor slower (grid, convex)
    with pytest.raises(InfeasibleDesignError) as err:
        design_spring(knee, act, model="true", max_velocity_rad_per_s=0.5 * least,
                      max_elongation_rad=math.radians(15))
    assert err.value.conflicts == ("max_velocity_rad_per_s (peak)",)
    assert "alone excludes every compliance" in str(err.value)


def test_a_limit_that_moved_the_optimum_is_reported_active_even_below_its_bound():
    """The ankle mix at 48 V: eq. 8's optimum with the voltage limit sits below 48 V (eq. 8 is not convex)."""
    mix = {"walk_Winter": 0.7, "stairAscent_Riener": 0.1, "stairDescent_Riener": 0.1, "sitToStand_Roebroeck": 0.1}
    from seadesign.actuator import candidate_actuator
    from seadesign.motors import load_catalogue

    tasks = [data.gait(n, "ankle", 70.0) for n in mix]
    w = np.array(list(mix.values()))
    act = candidate_actuator(load_catalogue()["maxon_ec4pole32_hd_220w_48v"], 256.65, coulomb_friction_nm=0.036)
    limits = dict(max_velocity_rad_per_s=True, max_elongation_rad=math.radians(30), max_rms_current_a=4.87)
    d = design_spring(tasks, act, weights=list(w), model="true", max_voltage_v=True, **limits)
    free = design_spring(tasks, act, weights=list(w), model="true", **limits)
    v, b = d.constraints["max_voltage_v"]
    # independently: eq. 8 on a grid, the free optimum is better and breaks the voltage with friction kept
    grid = np.linspace(0.0, 8e-3, 801)
    e = np.array([w @ [energy_exact(t, act, a) for t in tasks] / w.sum() for a in grid])
    assert e.min() < d.energy_exact_j  # the limit costs energy
    assert free.energy_exact_j < d.energy_exact_j and "max_voltage_v" not in free.limits_with_friction
    from seadesign.model import supply_voltage_v
    peak_free = max(np.max(np.abs(supply_voltage_v(t, act, free.spring, friction=True))) for t in tasks)
    assert peak_free > b  # the free optimum breaks it, so the limit moved the design
    assert v < b * (1 - 1e-6)  # below its bound: the value test alone would not call it active
    assert "max_voltage_v" in d.active_constraints
