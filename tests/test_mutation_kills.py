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


# ---------------------------------------------------------------------------- thermal.py
from scipy.linalg import expm  # noqa: E402

from seadesign import thermal  # noqa: E402
from seadesign.thermal import ABSOLUTE_ZERO_C, MODEL_CEILING_C, ThermalRunawayError  # noqa: E402

THERM = sd.ThermalParams.table_i()
T_ACT = sd.ActuatorParams.table_i()


def _reference_step(i_a, h_s, x0, act=T_ACT, th=THERM):
    """Eq. 6 with R(T) at a constant current over h, by scipy's matrix exponential of the augmented system."""
    r0, a = act.resistance_ohm, th.copper_coefficient_per_k
    A = np.array([[(i_a**2 * r0 * a - 1 / th.r_wh_k_per_w) / th.c_wa_j_per_k, 1 / (th.r_wh_k_per_w * th.c_wa_j_per_k)],
                  [1 / (th.r_wh_k_per_w * th.c_ha_j_per_k),
                   -(1 / th.r_wh_k_per_w + 1 / th.r_ha_k_per_w) / th.c_ha_j_per_k]])
    b = np.array([i_a**2 * r0 / th.c_wa_j_per_k, 0.0])
    M = np.zeros((3, 3))
    M[:2, :2], M[:2, 2] = A * h_s, b * h_s
    return (expm(M) @ np.array([*x0, 1.0]))[:2]


def test_a_step_short_enough_for_the_series_branch():
    """thermal.py: kills the _zoh_steps mutants of the |λh| < 1e-8 series h(1 + λh/2) (62 … 68): steps of 0.1 and
    1 µs (Table I's eigenvalues are -0.035 and -0.0019 1/s), from rest at a 0 °C ambient so that the step's own
    rise (what the series computes) is the whole answer, not a round-off of 25 °C plus it."""
    th = THERM.replace(ambient_temperature_c=0.0)
    for h in (1e-7, 1e-6):
        res = thermal.winding_temperature([0.0, h], [4.0, 4.0], T_ACT, th)
        ref = _reference_step(4.0, h, (0.0, 0.0), th=th)
        np.testing.assert_allclose(res.winding_c[-1], ref[0], rtol=1e-12)  # a mutant is off by ~λh ≈ 1e-9


def test_runaway_is_caught_at_the_ceiling_by_the_winding():
    """thermal.py: kills ``ceiling = MODEL_CEILING_C + ta`` (143) and the housing in place of the winding (156): a
    current whose steady winding lies between the ceiling and the ceiling + 2 ambients, the housing below it."""
    r_sum = THERM.r_wh_k_per_w + THERM.r_ha_k_per_w
    rise = MODEL_CEILING_C + 20.0 - THERM.ambient_temperature_c  # steady winding 20 °C above the ceiling
    # T_w - T_a = i² R (ΣR) / (1 - α i² R ΣR): solve for i²
    i2 = rise / (T_ACT.resistance_ohm * r_sum * (1 + THERM.copper_coefficient_per_k * rise))
    with pytest.raises(ThermalRunawayError, match=r"current_a up to [\d.]+ A over [\d.e+]+ s"):
        thermal.winding_temperature_constant_current(float(np.sqrt(i2)), 1e6, T_ACT, THERM, n_points=201)


def test_the_runaway_message_names_the_current_and_the_time():
    """thermal.py: kills the runaway message's mutants (158, 166, 167, 168, 170): the peak current so far and the
    time since the start, for a trace whose current rises."""
    t = np.linspace(1e5, 3e5, 5)  # starts at 1e5 s: the elapsed time is t[k + 1] - t[0], not t[k + 1] (+ t[0])
    i = np.array([1.0, 50.0, 60.0, 60.0, 60.0])
    with pytest.raises(ThermalRunawayError) as exc:
        thermal.winding_temperature(t, i, T_ACT, THERM)
    msg = str(exc.value)
    steps = {f"{t[j + 1] - t[0]:.4g}": j for j in range(4)}  # the elapsed time at the end of each step
    elapsed = msg.split(" A over ")[1].split(" s")[0]
    assert elapsed in steps, msg
    assert f"current_a up to {np.max(i[: steps[elapsed] + 1]):.4g} A over" in msg, msg


def test_initial_temperatures_at_the_limits_are_accepted():
    """thermal.py: kills ``<=`` absolute zero (63) and ``>=`` the ceiling (65): both limits are allowed values."""
    for w, h in ((ABSOLUTE_ZERO_C, 25.0), (MODEL_CEILING_C, 25.0), (25.0, ABSOLUTE_ZERO_C)):
        res = thermal.winding_temperature([0.0], [0.0], T_ACT, THERM, initial_winding_c=w, initial_housing_c=h)
        assert res.winding_c[0] == w and res.housing_c[0] == h


def test_a_non_increasing_time_is_named_at_its_sample():
    """thermal.py: kills the index mutants of the message (42, 45, 46, 47): steps below 1 s before the bad one."""
    with pytest.raises(ValueError, match=r"time_s must be strictly increasing; time_s\[2\]=[^,]*1\.0\W*, time_s\[3\]=[^,]*0\.8"):
        thermal.winding_temperature([0.0, 0.5, 1.0, 0.8], [1.0] * 4, T_ACT, THERM)


def test_the_thermal_records_and_arguments_are_named():
    """thermal.py: kills the mutants of argument names and checks in the messages (_check_records 2, 3, 5, 6;
    winding_temperature 2, 5, 8, 9, 10, 11, 17, 20, 21, 59; the constant-current and steady-state names)."""
    cases = [
        (lambda: thermal.winding_temperature([0.0, 1.0], [1.0, 1.0], "x", THERM),
         "actuator must be an ActuatorParams, got str"),
        (lambda: thermal.winding_temperature([0.0, 1.0], [1.0, 1.0], T_ACT, "x"),
         "thermal must be a ThermalParams, got str"),
        (lambda: thermal.winding_temperature([], [], T_ACT, THERM), "time_s"),
        (lambda: thermal.winding_temperature([0.0, 1e300], [1.0, 1.0], T_ACT, THERM), "time_s"),
        (lambda: thermal.winding_temperature([0.0, 1.0], [1.0, 1e300], T_ACT, THERM), "current_a"),
        (lambda: thermal.winding_temperature([0.0], [], T_ACT, THERM), "current_a"),
        (lambda: thermal.winding_temperature([0.0], [1.0], T_ACT, THERM, initial_winding_c="hot"),
         "initial_winding_c"),
        (lambda: thermal.winding_temperature_constant_current(-1.0, 10.0, T_ACT, THERM), "current_rms_a"),
        (lambda: thermal.winding_temperature_constant_current(float("nan"), 10.0, T_ACT, THERM), "current_rms_a"),
        (lambda: thermal.winding_temperature_constant_current(1.0, 0.0, T_ACT, THERM), "duration_s"),
        (lambda: thermal.winding_temperature_constant_current(1.0, float("inf"), T_ACT, THERM), "duration_s"),
        (lambda: thermal.winding_temperature_constant_current(1.0, 10.0, T_ACT, THERM, n_points=1), "n_points"),
        (lambda: thermal.winding_temperature_constant_current(1.0, 10.0, T_ACT, THERM, n_points=1.5), "n_points"),
        (lambda: thermal.steady_state_temperature(-1.0, T_ACT, THERM), "current_a"),
        (lambda: thermal.steady_state_temperature(float("nan"), T_ACT, THERM), "current_a"),
        (lambda: thermal.steady_state_temperature(1e300, T_ACT, THERM), "current_a"),
    ]
    for call, name in cases:  # the name as a word (a mutant's "XXtime_sXX" contains "time_s")
        with pytest.raises((TypeError, ValueError), match=rf"(?<![A-Za-z_]){name}(?![A-Za-z_])"):
            call()
    with pytest.raises(ThermalRunawayError, match="thermal runaway, where eq. 6 no longer models a motor$"):
        thermal.winding_temperature([0.0], [0.0], T_ACT, THERM, initial_winding_c=MODEL_CEILING_C + 1.0)


def test_the_constant_current_default_samples():
    """thermal.py: kills the default ``n_points=601`` mutant (the documented default)."""
    assert thermal.winding_temperature_constant_current(1.0, 60.0, T_ACT, THERM).time_s.size == 601
