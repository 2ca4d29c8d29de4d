"""Unit tests written to kill mutants that survived ``make mutation`` (mutmut 3.8.1) on the physics modules.

Each test names the module and the mutants it kills. The expected values come from the second
implementation of eqs. 1, 5 and 7 in :mod:`test_r2_reference` (plain numpy from the paper), never
from the kernels under test.

Why fresh actuators: mutmut forks every mutant's run from a process that has already run the
tests once, so caches on module-level records (``affine_rows``' LRU cache, the ``_affine_matrix``
and ``_ratio_rows`` kept on an ``ActuatorParams``) still hold the unmutated values. A test that
builds an actuator nobody has used before evaluates the mutated code; one that reuses Table I may not.
"""

from __future__ import annotations

import numpy as np
import pytest

import seadesign as sd
from seadesign.affine import affine_rows, motor_affine

from test_r2_reference import (_harmonic_traj, ref_motor_acceleration, ref_motor_velocity, ref_torque,
                               ref_voltage)

TR = _harmonic_traj(n=160, seed=3)


def _fresh_actuator(ratio):
    """Table I with values no other test uses (so no cache holds its rows), friction and an efficiency."""
    return sd.ActuatorParams.table_i().replace(gear_ratio=ratio, inertia_kg_m2=3.1e-5, viscous_nm_s_per_rad=2.7e-3,
                                               coulomb_nm=0.041, gear_efficiency=0.83)


def _reference_parts(act, alpha):
    """Velocity, acceleration, friction-free torque and voltage at a linear compliance, by the reference."""
    free = act.replace(coulomb_nm=0.0, gear_load_coulomb_fraction=0.0)  # motor_affine neglects friction
    return (ref_motor_velocity(TR, free, alpha), ref_motor_acceleration(TR, free, alpha), ref_torque(TR, free, alpha),
            ref_voltage(TR, free, alpha))


def _check_parts(parts, act, column=None):
    """Offsets are the reference at α = 0, slopes its change per unit α (each part is affine in α)."""
    at0, at1 = _reference_parts(act, 0.0), _reference_parts(act, 1.0)
    for name, part, r0, r1 in zip(("velocity", "acceleration", "torque", "voltage"), parts, at0, at1):
        off, slope = (part.offset, part.slope) if column is None else (part.offset[:, column], part.slope[:, column])
        scale = float(np.max(np.abs(r0)) + np.max(np.abs(r1 - r0)))
        # the same sums in another order: a few ulps of the largest term; 1e-11 of it is far below any mutant
        np.testing.assert_allclose(off, r0, rtol=0, atol=1e-11 * scale, err_msg=f"{name} offset")
        np.testing.assert_allclose(slope, r1 - r0, rtol=0, atol=1e-11 * scale, err_msg=f"{name} slope")


def test_motor_affine_of_a_fresh_actuator_against_the_reference():
    """affine.py: kills _affine_parts mutants 2 (zero = 1), 25 and 48 (slope at α = 2), 69 and 85 (friction kept)."""
    act = _fresh_actuator(41.7)
    _check_parts(motor_affine(TR, act), act)
    rows = affine_rows(act)  # the rows over the channels, applied to the channels by hand
    X = np.array([getattr(TR, c) for c in ("velocity_rad_per_s", "acceleration_rad_per_s2", "torque_nm",
                                           "torque_rate_nm_per_s", "torque_accel_nm_per_s2")])
    _check_parts([sd.affine.Affine(p.offset @ X, p.slope @ X) for p in rows], act)


@pytest.mark.parametrize("ratios", [[7.0, 41.7, 133.0], [55.5]])
def test_motor_affine_over_gear_ratios_against_the_reference(ratios):
    """affine.py: kills the motor_affine(gear_ratios=...) mutants (the r·M₁ + M₋₁/r split, every column) and the
    _ratio_rows ones (its fit at r = 1, 2 and check at r = 3)."""
    act = _fresh_actuator(19.3)
    parts = motor_affine(TR, act, gear_ratios=ratios)
    for part in parts:
        assert part.offset.shape == part.slope.shape == (TR.time_s.size, len(ratios))
    for k, g in enumerate(ratios):
        _check_parts(parts, act.replace(gear_ratio=g), column=k)


def test_the_ratio_split_is_found_and_exact():
    """affine.py: kills the _ratio_rows fit mutants (points 2, 2, 3; the M₁/M₋₁ solve's signs and factors; ``ok``
    None; the default of the cache lookup): eqs. 7, 1 and 5 hold r and 1/r only, so the split must exist and give
    the rows at any other ratio."""
    from seadesign.affine import _ratio_rows, _stacked_rows

    act = _fresh_actuator(23.9)
    split = _ratio_rows(act)
    assert split is not None
    up, down = split
    for g in (0.7, 5.5, 310.0):
        np.testing.assert_allclose(g * up + down / g, _stacked_rows(act.replace(gear_ratio=g)), rtol=1e-12,
                                   atol=1e-12 * float(np.max(np.abs(_stacked_rows(act.replace(gear_ratio=g))))))


def test_motor_affine_per_ratio_kernels_when_no_split():
    """affine.py: the fallback (the kernels per ratio, taken when the split's check fails) against the reference;
    kills the mutants of its argument list. The split is removed from a fresh record's cache slot to reach it."""
    act = _fresh_actuator(31.1)
    object.__setattr__(act, "_ratio_rows", None)
    ratios = [9.0, 77.0]
    parts = motor_affine(TR, act, gear_ratios=ratios)
    for k, g in enumerate(ratios):
        _check_parts(parts, act.replace(gear_ratio=g), column=k)
