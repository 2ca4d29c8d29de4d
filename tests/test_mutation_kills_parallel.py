"""Kill tests for the survivors of ``make mutation`` on ``seadesign/parallel.py`` (see mutation/RESULTS.md).

Expected answers are computed here, never by ``parallel.py``: the series path is τ_l − k_p q_l written out;
eq. 9 is the paper reference of ``tests/test_r2_reference.py`` (numpy, sample by sample); and for a rigid
series spring (α = 0) eq. 9 is a quadratic in k_p whose minimiser is in closed form. With α = 0 and no
load-dependent Coulomb term, only two terms of eq. 9 move with k_p:

    free_i(k) = c_i + k q_i/(r η),  c_i = I_m r q̈_i + b_m r q̇_i − τ_i/(r η)   (squared, over k_m²)
    −τ_s,i q̇_i/η = −τ_i q̇_i/η + k q_i q̇_i/η

so dE/dk = 0 at  k* = −r η [Σ c_i q_i + (r k_m²/2) Σ q_i q̇_i] / Σ q_i²  (per task; weighted sums for several:
numerator and denominator each summed with w_t Δt_t and the task's own actuator).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_r2_reference import ref_energy_convex

import seadesign as sd
from seadesign import parallel
from seadesign.design import InfeasibleDesignError, Task, design_spring
from seadesign.trajectories import LoadTrajectory

ACT = sd.ActuatorParams.table_i()


def _traj(n=64, phase=0.4, aq=0.3, at=8.0, label="t"):
    """One 1 s cycle: q a first and a second harmonic, τ = at sin(ω t + phase) + 1.5; analytic derivatives."""
    t = np.arange(n) / n
    w = 2 * np.pi
    q = aq * np.sin(w * t) + 0.1 * np.cos(2 * w * t + 0.3)
    dq = aq * w * np.cos(w * t) - 0.2 * w * np.sin(2 * w * t + 0.3)
    ddq = -aq * w**2 * np.sin(w * t) - 0.4 * w**2 * np.cos(2 * w * t + 0.3)
    tau = at * np.sin(w * t + phase) + 1.5
    dtau = at * w * np.cos(w * t + phase)
    ddtau = -at * w**2 * np.sin(w * t + phase)
    return LoadTrajectory(t, q, dq, ddq, tau, dtau, ddtau, periodic=True, label=label)


def _series(tr, k):
    """τ_l − k q_l and its derivatives, written out here."""
    return LoadTrajectory(tr.time_s, tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2,
                          tr.torque_nm - k * tr.position_rad, tr.torque_rate_nm_per_s - k * tr.velocity_rad_per_s,
                          tr.torque_accel_nm_per_s2 - k * tr.acceleration_rad_per_s2, periodic=tr.periodic)


def _rigid_terms(tr, act):
    """(numerator, denominator) of dE/dk = 0 for one task at α = 0 (module docstring), times Δt."""
    r, eta, im, bm = act.gear_ratio, act.gear_efficiency, act.inertia_kg_m2, act.viscous_nm_s_per_rad
    km2 = act.torque_constant_nm_per_a**2 / act.resistance_ohm
    q, dq, ddq, tau = tr.position_rad, tr.velocity_rad_per_s, tr.acceleration_rad_per_s2, tr.torque_nm
    c = im * r * ddq + bm * r * dq - tau / (r * eta)
    # dE/dk = Δt [2/(r η k_m²) (Σ c q + k Σ q²/(r η)) + Σ q q̇/η]
    num = tr.dt_s * (2 / (r * eta * km2) * np.sum(c * q) + np.sum(q * dq) / eta)
    den = tr.dt_s * 2 / ((r * eta) ** 2 * km2) * np.sum(q * q)
    return num, den


def _k_star(pairs):
    """Minimiser of Σ w_t E_t(k) from (weight, trajectory, actuator) triples."""
    num = sum(w * _rigid_terms(tr, a)[0] for w, tr, a in pairs)
    den = sum(w * _rigid_terms(tr, a)[1] for w, tr, a in pairs)
    return -num / den


# --------------------------------------------------------------------------- series_path_trajectory
@pytest.mark.parametrize("k", [1.0, -2.5, 40.0])
def test_series_path_by_hand(k):
    tr = _traj(label="walk")
    sp = parallel.series_path_trajectory(tr, k)
    np.testing.assert_allclose(sp.torque_nm, tr.torque_nm - k * tr.position_rad, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sp.torque_rate_nm_per_s, tr.torque_rate_nm_per_s - k * tr.velocity_rad_per_s,
                               rtol=0, atol=1e-11)
    np.testing.assert_allclose(sp.torque_accel_nm_per_s2,
                               tr.torque_accel_nm_per_s2 - k * tr.acceleration_rad_per_s2, rtol=0, atol=1e-10)
    for name in ("time_s", "position_rad", "velocity_rad_per_s", "acceleration_rad_per_s2"):
        np.testing.assert_array_equal(getattr(sp, name), getattr(tr, name))
    assert sp.periodic is True and sp.label == "walk"


def test_series_path_at_zero_is_the_load_and_refusals_are_named():
    tr = _traj()
    sp = parallel.series_path_trajectory(tr, 0.0)
    np.testing.assert_array_equal(sp.torque_nm, tr.torque_nm)
    with pytest.raises(TypeError, match=r"^traj must be a LoadTrajectory, got ndarray$"):
        parallel.series_path_trajectory(np.zeros(3), 1.0)
    with pytest.raises(ValueError, match=r"^parallel_stiffness_nm_per_rad must be finite, got nan$"):
        parallel.series_path_trajectory(tr, float("nan"))


# --------------------------------------------------------------------------- parallel_tasks
def test_parallel_tasks_keep_weight_actuator_and_name():
    a2 = ACT.replace(gear_ratio=30.0)
    tr1, tr2 = _traj(label="a"), _traj(phase=1.0, label="b")
    out = parallel.parallel_tasks([Task(tr1, 2.0, a2, "one"), Task(tr2, 0.5, None, "two")], 12.0)
    assert [(t.weight, t.actuator, t.name) for t in out] == [(2.0, a2, "one"), (0.5, None, "two")]
    np.testing.assert_allclose(out[0].trajectory.torque_nm, tr1.torque_nm - 12.0 * tr1.position_rad, atol=1e-12)
    np.testing.assert_allclose(out[1].trajectory.torque_nm, tr2.torque_nm - 12.0 * tr2.position_rad, atol=1e-12)
    out = parallel.parallel_tasks([tr1, tr2], 3.0, [1.0, 4.0])
    assert [t.weight for t in out] == [1.0, 4.0]


# --------------------------------------------------------------------------- optimal_parallel_stiffness
def test_rigid_optimum_in_closed_form_one_task():
    tr = _traj()
    want = _k_star([(1.0, tr, ACT)])
    assert 20.0 < want < 200.0
    # the reference eq. 9 is flat at want (sanity of the closed form, independent of parallel.py)
    e = [ref_energy_convex(_series(tr, want + d), ACT, 0.0) for d in (-1e-3, 0.0, 1e-3)]
    assert e[1] < e[0] and e[1] < e[2]
    k = parallel.optimal_parallel_stiffness(tr, ACT, 0.0)
    assert parallel.optimal_parallel_stiffness(tr, ACT) == k  # the default series spring is rigid
    # Brent on a smooth quadratic reaches ~1e-8 relative; 1e-6 is far below any changed bracket's error
    assert k == pytest.approx(want, rel=1e-6)


def test_rigid_optimum_weighted_tasks_with_their_own_actuators():
    a2 = ACT.replace(gear_ratio=20.0, coulomb_nm=0.0)
    tr1, tr2 = _traj(), _traj(phase=1.3, aq=0.2, at=20.0)
    want = _k_star([(3.0, tr1, ACT), (1.0, tr2, a2)])
    k = parallel.optimal_parallel_stiffness([Task(tr1, 3.0), Task(tr2, 1.0, a2)], ACT, 0.0)
    assert k == pytest.approx(want, rel=1e-6)
    # the same weights through weights=, and another weighting moves the optimum
    k_w = parallel.optimal_parallel_stiffness([tr1, tr2], ACT, 0.0, weights=[1.0, 3.0])
    assert k_w == pytest.approx(_k_star([(1.0, tr1, ACT), (3.0, tr2, ACT)]), rel=1e-6)
    assert abs(k_w - k) > 1.0


def test_rigid_optimum_with_the_bounds():
    tr = _traj()
    want = _k_star([(1.0, tr, ACT)])
    # a finite interval holding the optimum, one below it (convex: the upper end), one above it (the lower end)
    assert parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(0.0, 500.0)) == pytest.approx(
        want, rel=1e-6)
    assert parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(0.0, want / 2)) == pytest.approx(
        want / 2, rel=1e-6)
    assert parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(2 * want, None)) == pytest.approx(
        2 * want, rel=1e-6)
    # a negative lower bound with an open upper end still finds the optimum
    assert parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=[-50.0, None]) == pytest.approx(
        want, rel=1e-6)


def test_negative_rigid_optimum_with_a_negative_lower_bound():
    """τ in antiphase with q: the optimum k* ≈ −8.6 N·m/rad lies below 0, inside (−500, open upper end)."""
    tr = _traj(phase=np.pi)
    want = _k_star([(1.0, tr, ACT)])
    assert -20.0 < want < -1.0
    assert parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(-500.0, None)) == pytest.approx(
        want, rel=1e-6)
    assert parallel.optimal_parallel_stiffness(tr, ACT, 0.0) == 0.0  # default bounds: the lower end


def test_series_spring_optimum_against_a_reference_grid():
    """α ≠ 0: eq. 9 is convex with kinks; the reference eq. 9 on a grid brackets the minimiser (≈ −134)."""
    tr = _traj()
    k = parallel.optimal_parallel_stiffness(tr, ACT, 0.004, bounds_nm_per_rad=(-300.0, None))
    grid = np.linspace(-300.0, 100.0, 4001)
    e = np.array([ref_energy_convex(_series(tr, x), ACT, 0.004) for x in grid])
    i = int(np.argmin(e))
    assert 0 < i < grid.size - 1
    assert grid[i - 1] <= k <= grid[i + 1]
    assert ref_energy_convex(_series(tr, k), ACT, 0.004) <= e[i] + 1e-12


def test_optimal_parallel_stiffness_refusals_are_named():
    tr = _traj()
    with pytest.raises(TypeError, match=r"^actuator must be an ActuatorParams, got dict$"):
        parallel.optimal_parallel_stiffness(tr, {}, 0.0)
    with pytest.raises(TypeError, match=r"^bounds_nm_per_rad must be a \(lower, upper or None\) pair"):
        parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(0.0, 1.0, 2.0))
    with pytest.raises(ValueError, match=r"^bounds_nm_per_rad must be increasing, got \(3\.0, 3\.0\)$"):
        parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(3.0, 3.0))
    with pytest.raises(ValueError, match=r"^bounds_nm_per_rad\[0\] must be finite, got nan$"):
        parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(float("nan"), 1.0))
    with pytest.raises(ValueError, match=r"^bounds_nm_per_rad\[1\] must be finite, got nan$"):
        parallel.optimal_parallel_stiffness(tr, ACT, 0.0, bounds_nm_per_rad=(0.0, float("nan")))


# --------------------------------------------------------------------------- design_with_parallel_spring
def test_design_with_parallel_spring_table_against_direct_designs():
    tr = LoadTrajectory.sinusoid(2.0)
    grid = [0.0, 60.0, 172.0]
    res = parallel.design_with_parallel_spring(tr, ACT, grid)
    assert list(res.table["parallel_stiffness_nm_per_rad"]) == grid
    direct = [design_spring(_series(tr, k), ACT) for k in grid]
    for (_, row), d in zip(res.table.iterrows(), direct):
        assert row["feasible"] is True or row["feasible"] == True  # noqa: E712 (numpy bool)
        assert row["energy_convex_j"] == pytest.approx(d.energy_convex_j, rel=1e-9)
        assert row["energy_exact_j"] == pytest.approx(d.energy_exact_j, rel=1e-9)
        assert row["energy_no_regen_j"] == pytest.approx(d.energy_no_regen_j, rel=1e-9)
        assert row["compliance_mrad_per_nm"] == pytest.approx(1e3 * d.spring.compliance_rad_per_nm, rel=1e-9,
                                                              abs=1e-12)
        assert row["binding"] == ", ".join(d.active_constraints)
    best = int(np.argmin([d.objective_value for d in direct]))
    assert res.parallel_stiffness_nm_per_rad == grid[best]
    assert res.design.objective_value == pytest.approx(direct[best].objective_value, rel=1e-9)
    # a scalar is a grid of one
    one = parallel.design_with_parallel_spring(tr, ACT, 60.0)
    assert list(one.table["parallel_stiffness_nm_per_rad"]) == [60.0]
    assert one.parallel_stiffness_nm_per_rad == 60.0


def _conflicts(tr, k, **kw):
    with pytest.raises(InfeasibleDesignError) as exc:
        design_spring(_series(tr, k), ACT, **kw)
    return exc.value.conflicts


def test_design_with_parallel_spring_infeasible_rows():
    """A 5 rad/s peak-velocity limit: feasible at 0 and 60 N·m/rad, not at 125 or 172 (checked directly)."""
    tr = LoadTrajectory.sinusoid(2.0)
    grid = [172.0, 0.0, 125.0, 60.0]
    res = parallel.design_with_parallel_spring(tr, ACT, grid, max_velocity_rad_per_s=5.0)
    table = res.table
    assert list(table.columns) == ["parallel_stiffness_nm_per_rad", "feasible", "binding", "compliance_mrad_per_nm",
                                   "energy_convex_j", "energy_exact_j", "energy_no_regen_j"]
    assert list(table["parallel_stiffness_nm_per_rad"]) == grid
    assert list(table["feasible"]) == [False, True, False, True]
    for i in (0, 2):
        row = table.iloc[i]
        assert row["binding"] == ", ".join(_conflicts(tr, grid[i], max_velocity_rad_per_s=5.0))
        assert all(np.isnan(row[c]) for c in ("compliance_mrad_per_nm", "energy_convex_j", "energy_exact_j",
                                               "energy_no_regen_j"))
    d0, d60 = (design_spring(_series(tr, k), ACT, max_velocity_rad_per_s=5.0) for k in (0.0, 60.0))
    assert d60.objective_value < d0.objective_value
    assert res.parallel_stiffness_nm_per_rad == 60.0
    assert res.design.objective_value == pytest.approx(d60.objective_value, rel=1e-9)
    assert table.iloc[1]["energy_convex_j"] == pytest.approx(d0.energy_convex_j, rel=1e-9)


def test_design_with_parallel_spring_all_infeasible():
    tr = LoadTrajectory.sinusoid(2.0)
    kw = dict(max_elongation_rad=1e-3, max_velocity_rad_per_s=5.0)
    grid = [0.0, 172.0]
    want = sorted(set(c for k in grid for c in _conflicts(tr, k, **kw)))
    with pytest.raises(InfeasibleDesignError,
                       match=r"^no parallel stiffness of the grid admits a feasible series spring$") as exc:
        parallel.design_with_parallel_spring(tr, ACT, grid, **kw)
    assert list(exc.value.conflicts) == want


def test_design_with_parallel_spring_weights_and_a_named_grid():
    tr1, tr2 = LoadTrajectory.sinusoid(2.0), LoadTrajectory.sinusoid(1.0, torque_amplitude_nm=20.0)
    res = parallel.design_with_parallel_spring([tr1, tr2], ACT, [60.0], weights=[1.0, 3.0])
    d = design_spring([Task(_series(tr1, 60.0), 1.0), Task(_series(tr2, 60.0), 3.0)], ACT)
    d_equal = design_spring([_series(tr1, 60.0), _series(tr2, 60.0)], ACT)
    assert abs(d.energy_convex_j - d_equal.energy_convex_j) > 1e-6  # the weights matter here
    assert res.design.energy_convex_j == pytest.approx(d.energy_convex_j, rel=1e-9)
    with pytest.raises(ValueError, match=r"^parallel_stiffnesses_nm_per_rad must be finite; 1 non-finite"):
        parallel.design_with_parallel_spring(tr1, ACT, [0.0, float("nan")])


def test_design_with_parallel_spring_tie_goes_to_the_first_grid_point():
    """A joint at rest: the series path is the load for every k_p, so every grid point ties; the first wins."""
    n = 64
    z = np.zeros(n)
    w = 2 * np.pi
    t = np.arange(n) / n
    still = LoadTrajectory(t, z, z, z, 3 * np.sin(w * t), 3 * w * np.cos(w * t), -3 * w**2 * np.sin(w * t),
                           periodic=True)
    res = parallel.design_with_parallel_spring(still, ACT, [7.0, 3.0, 11.0])
    assert res.parallel_stiffness_nm_per_rad == 7.0
