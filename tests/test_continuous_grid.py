"""Grid stability: the continuous-compliance spring's energies on 300 and 3 000 samples of the same cycle.

The cycle is a packaged gait (walking ankle, 80 kg), fitted by its first 20 harmonics
(``derivatives="spectral"``) and resampled periodically (zero-padded spectrum), so that both grids hold
the same band-limited curve. The eq. 10 spring (compliance constant per segment) is shown *not* to be
grid-stable once the α' term is kept: its motor velocity jumps where the torque crosses a breakpoint,
so the acceleration — here the central difference in time of the motor velocity, as the authors'
toolbox computes it — is an impulse whose energy grows as the grid refines.
"""

import warnings

import numpy as np
import pytest

import seadesign as sd
from seadesign import data, motors
from seadesign.design import design_spring
from seadesign.model import electrical_power_w_kernel, eq1_torque_nm, motor_velocity_rad_per_s, \
    standstill_threshold_rad_per_s
from seadesign.springs_continuous import ContinuousSpring

HARMONICS = 20


def cycle(n, name="walk_Winter", joint="ankle", mass_kg=80.0):
    """The gait cycle's 20-harmonic fit on ``n`` samples."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = data.gait(name, joint=joint, body_mass_kg=mass_kg, derivatives="spectral", max_harmonic=HARMONICS)
    period = base.n_samples * base.dt_s

    def up(x):
        spec = np.fft.rfft(x)[:HARMONICS + 1]
        return np.fft.irfft(spec, n) * (n / x.size)

    t = np.arange(n) * period / n
    return sd.LoadTrajectory.from_samples(t, up(base.position_rad), up(base.torque_nm), periodic=True,
                                          max_harmonic=HARMONICS)


@pytest.fixture(scope="module")
def actuator():
    """The maxon EC-4pole 30 at r = 300 with a direction-dependent gear of 0.7 each way (the issue's case)."""
    cat = motors.load_catalogue()
    name = [k for k in cat if "ec4pole30" in k][0]
    act = motors.actuator_from_motor(cat[name], 300.0, coulomb_friction_nm=0.0)
    return act.with_gear_efficiency(0.7, direction_dependent=True)


@pytest.fixture(scope="module")
def grids():
    return cycle(300), cycle(3000)


#: Table I's actuator on the walking ankle (r = 50) and knee (r = 18.8, chapter 6's ratio), 70 kg.
TABLE_I_CASES = [("ankle", 50.0), ("knee", 18.8)]


def differenced_energy(traj, act, spring):
    """Eq. 8 with q̈_m the central difference in time of the motor velocity (eq. 7), by eq. 1's and eq. 8's kernels."""
    dq = motor_velocity_rad_per_s(traj, act, spring)
    ddq = (np.roll(dq, -1) - np.roll(dq, 1)) / (2.0 * traj.dt_s)
    tau = eq1_torque_nm(ddq, dq, traj.torque_nm, act, standstill_threshold_rad_per_s(traj, act))
    return traj.dt_s * float(np.sum(electrical_power_w_kernel(tau, dq, act.motor_constant_nm_per_sqrt_w ** 2)))


def test_the_two_grids_hold_the_same_cycle(grids):
    coarse, fine = grids
    assert coarse.n_samples == 300 and fine.n_samples == 3000
    np.testing.assert_allclose(fine.torque_nm[::10], coarse.torque_nm, atol=1e-9 * np.ptp(coarse.torque_nm))
    np.testing.assert_allclose(fine.position_rad[::10], coarse.position_rad, atol=1e-9)


@pytest.mark.parametrize("joint, ratio", TABLE_I_CASES)
def test_continuous_designs_are_grid_stable(joint, ratio):
    """12 knots, Table I: the stand-in's eq. 9 (α' kept) and the true-model step's eq. 8, designed on each grid,
    within 0.5 %; and one spring's energies on both grids."""
    from seadesign.design.continuous import energy_convex_slope

    act = sd.ActuatorParams.table_i().replace(gear_ratio=ratio)
    coarse, fine = cycle(300, joint=joint, mass_kg=70.0), cycle(3000, joint=joint, mass_kg=70.0)
    out = {}
    for key, traj in (("300", coarse), ("3000", fine)):
        s = design_spring(traj, act, knots=12)
        t = design_spring(traj, act, knots=12, model="true")
        out[key] = (s.energy_convex_j, t.energy_exact_j, s.spring, t.spring)
    for i in range(2):
        a, b = out["300"][i], out["3000"][i]
        assert abs(a - b) <= 5e-3 * abs(b), (i, a, b)
    for sp in out["3000"][2:]:
        for f in (energy_convex_slope, sd.energy_exact, differenced_energy):
            a, b = f(coarse, act, sp), f(fine, act, sp)
            assert abs(a - b) <= 5e-3 * abs(b), (f.__name__, a, b)
        # the α' term of the model is the time derivative it stands for (differenced on the fine grid)
        assert sd.energy_exact(fine, act, sp) == pytest.approx(differenced_energy(fine, act, sp), rel=2e-3)


def test_standin_is_grid_stable_with_a_direction_dependent_gear(grids, actuator):
    """The issue's case (EC-4pole 30, r = 300, η = 0.7 each way): the stand-in's eq. 9 within 0.5 %.

    Eq. 8 of the true-model step is not (measured: 53.24 J on 300 samples, 51.84 J on 3 000): at its
    design the motor velocity changes sign often, and the Euler sum of eq. 8's Coulomb cross term, a
    step in time, is first-order in Δt (one spring evaluated on 300, 3 000 and 30 000 samples: 52.91,
    51.84 and 51.91 J).
    """
    coarse, fine = grids
    a = design_spring(coarse, actuator, knots=12).energy_convex_j
    b = design_spring(fine, actuator, knots=12).energy_convex_j
    assert abs(a - b) <= 5e-3 * abs(b), (a, b)


@pytest.mark.parametrize("joint, ratio", TABLE_I_CASES)
def test_eq10_spring_is_not_grid_stable_with_the_slope_term(joint, ratio):
    """A 20-segment eq. 10 spring (Table I): with the α' term (the differenced acceleration) eq. 8 grows as the grid
    refines — its motor velocity jumps at each breakpoint crossing — while a 20-knot continuous spring's does not."""
    act = sd.ActuatorParams.table_i().replace(gear_ratio=ratio)
    coarse, fine = cycle(300, joint=joint, mass_kg=70.0), cycle(3000, joint=joint, mass_kg=70.0)
    pwc = design_spring(coarse, act, segments=20).spring
    a, b = differenced_energy(coarse, act, pwc), differenced_energy(fine, act, pwc)
    assert b > a * 1.05, (a, b)  # more than 5 % apart
    cont = design_spring(coarse, act, knots=20).spring
    a, b = differenced_energy(coarse, act, cont), differenced_energy(fine, act, cont)
    assert abs(a - b) <= 5e-3 * abs(b), (a, b)


def test_continuous_spring_with_equal_knots_matches_linear_on_both_grids(grids, actuator):
    coarse, _ = grids
    sp = ContinuousSpring(np.linspace(coarse.torque_nm.min(), coarse.torque_nm.max(), 5), np.full(5, 0.0025))
    assert sd.energy_exact(coarse, actuator, sp) == pytest.approx(sd.energy_exact(coarse, actuator, 0.0025), rel=1e-12)
