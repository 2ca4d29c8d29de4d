"""Kill tests for ``seadesign/design/true_pieces.py`` (mutmut 3.8.1, issue 21).

Every expected value is eq. 8 (or eq. 9, or a peak of eqs. 1, 5, 7) summed sample by sample with numpy from
the definitions, at a given compliance: :math:`\\dot q_m = r(\\dot q_l - s\\alpha\\dot\\tau_l)`,
:math:`\\ddot q_m = r(\\ddot q_l - s\\alpha\\ddot\\tau_l)`,
:math:`\\tau_m = I_m\\ddot q_m + b_m\\dot q_m - \\tau_l/(r\\eta) + \\mu_i\\,\\mathrm{sign}(\\dot q_m)` with the sign 0
within :math:`10^{-9}r\\max|\\dot q_l|` and :math:`\\mu_i = \\mu_t + c_l|\\tau_{l,i}|/r`, eq. 8
:math:`w\\Delta t\\sum(\\tau_m^2/k_m^2 + \\tau_m\\dot q_m)`. Nothing from the module under test makes its own
reference. The pieces of eq. 8 (``start_sums``, ``event_coefficients``, ``EventSums``) are checked at three
points inside every piece between the sorted window ends (eq. 8 is one quadratic there, so three points fix
it); ``sweep``'s optimum against a dense compliance grid (no grid point within the bounds, and meeting the
limits, is lower) and its columns against the brute force at the optimum it returns.

The trajectory is made by hand (ten samples, no consistency between the channels is needed): seven samples
with a torque rate and so a standstill window at :math:`z_i = \\dot q_{l,i}/(s\\dot\\tau_{l,i})`, two without a
torque rate whose sign is fixed (+ and −), and one without either (fixed sign 0).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import seadesign as sd
from seadesign.design import true_model
from seadesign.design.constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from seadesign.design.drive_limits import CurrentLimit, RmsCurrentLimit
from seadesign.design.errors import InfeasibleDesignError, SolverError
from seadesign.design.problem import as_tasks, normalised
from seadesign.design.true_pieces import (EventSums, _checked_columns, _ratio_rows, event_coefficients,
                                          start_sums, sweep)
from seadesign.trajectories import LoadTrajectory

from test_r2_reference import ref_energy_convex

ACT = sd.ActuatorParams.table_i()
LOADED = ACT.with_gear_efficiency(0.8, direction_dependent=True)  # a load-dependent Coulomb level (c_l > 0)

QD = np.array([0.8, -0.5, 1.2, 0.3, -0.9, 0.1, -0.1, -0.7, 0.0, 0.5])
TD = np.array([20.0, -10.0, 25.0, 15.0, -12.0, 0.0, 0.0, -25.0, 0.0, 8.0])  # samples 5, 6, 8 have no window
QDD = np.array([3.0, -2.0, 1.0, 4.0, -1.0, 2.0, -3.0, 0.5, 1.0, -2.0])
TAU = np.array([5.0, -8.0, 12.0, 3.0, -6.0, 9.0, -4.0, 7.0, 2.0, -10.0])
TDD = np.array([100.0, -50.0, 80.0, -120.0, 60.0, 40.0, -30.0, 90.0, -70.0, 20.0])


def _traj(qd=QD, td=TD, qdd=QDD, tau=TAU, tdd=TDD, dt=0.05):
    t = np.arange(qd.size) * dt
    return LoadTrajectory(t, np.zeros(qd.size), qd, qdd, tau, td, tdd, periodic=False, label="by hand")


def _fresh(tr):
    """The same samples in a new record (no cached windows or sums from another test)."""
    return _traj(tr.velocity_rad_per_s.copy(), tr.torque_rate_nm_per_s.copy(), tr.acceleration_rad_per_s2.copy(),
                 tr.torque_nm.copy(), tr.torque_accel_nm_per_s2.copy(), tr.dt_s)


def ref(tr, act, alpha, scale=1.0):
    """Eqs. 7, 1 (Coulomb sign with the package's threshold), 5 and 8 per sample at compliances ``alpha`` (K,).

    Returns a dict of arrays (K,): eq. 8 ``e8`` and ``mag`` (Δt Σ|power|), peaks ``v``, ``t``, ``u``, ``p``.
    """
    a = scale * np.atleast_1d(np.asarray(alpha, dtype=float))[None, :]
    r, eta = act.gear_ratio, act.gear_efficiency
    qd, td = tr.velocity_rad_per_s[:, None], tr.torque_rate_nm_per_s[:, None]
    qdd, tdd, tau_l = tr.acceleration_rad_per_s2[:, None], tr.torque_accel_nm_per_s2[:, None], tr.torque_nm[:, None]
    dq = r * (qd - a * td)
    ddq = r * (qdd - a * tdd)
    theta = 1e-9 * r * np.max(np.abs(tr.velocity_rad_per_s))
    sign = np.where(np.abs(dq) <= theta, 0.0, np.sign(dq))
    mu = act.coulomb_nm + act.gear_load_coulomb_fraction * np.abs(tau_l) / r
    tau = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq - tau_l / (r * eta) + mu * sign
    kt, rm = act.torque_constant_nm_per_a, act.resistance_ohm
    power = tau * tau / (kt * kt / rm) + tau * dq
    volt = rm * tau / kt + kt * dq
    return {"e8": tr.dt_s * power.sum(axis=0), "mag": tr.dt_s * np.abs(power).sum(axis=0),
            "v": np.abs(dq).max(axis=0), "t": np.abs(tau).max(axis=0), "u": np.abs(volt).max(axis=0),
            "p": power.max(axis=0)}


def _piece_points(pos):
    """Three compliances strictly inside each of the ``pos.size + 1`` open pieces between sorted ends."""
    ends = np.concatenate(([-np.inf], pos, [np.inf]))
    pts = []
    for lo, hi in zip(ends[:-1], ends[1:]):
        if np.isinf(lo):
            pts.append(hi - np.array([0.01, 0.02, 0.05]))
        elif np.isinf(hi):
            pts.append(lo + np.array([0.01, 0.02, 0.05]))
        else:
            pts.append(lo + (hi - lo) * np.array([0.25, 0.5, 0.75]))
    return pts


def _windows_by_hand(tr, scale):
    """The sorted window ends z_i ∓ θ/(r|s τ̇_i|) of the samples with a torque rate (θ/r = 1e-9 max|q̇_l|)."""
    qd, td = tr.velocity_rad_per_s, scale * tr.torque_rate_nm_per_s
    i = td != 0
    z, half = qd[i] / td[i], 1e-9 * np.max(np.abs(qd)) / np.abs(td[i])
    return np.sort(np.concatenate((z - half, z + half)))


def _enters_by_hand(tr):
    """The entering ends z_i − θ/(r|τ̇_i|) in sample order."""
    qd, td = tr.velocity_rad_per_s, tr.torque_rate_nm_per_s
    i = td != 0
    return qd[i] / td[i] - 1e-9 * np.max(np.abs(qd)) / np.abs(td[i])


def _check_pieces(tr, act, a2, a1, a0, w, scale=1.0):
    pos = _windows_by_hand(tr, scale)
    assert a1.shape == a0.shape == (pos.size + 1,)
    for k, x in enumerate(_piece_points(pos)):
        want = ref(tr, act, x, scale)  # Δt Σ: w is the weight times Δt
        f = w / tr.dt_s
        got = a2 * x * x + a1[k] * x + a0[k]
        assert np.all(np.abs(got - f * want["e8"]) <= 1e-9 * f * want["mag"]), (k, got, f * want["e8"])


@pytest.mark.parametrize("scale", [1.0, 0.8])
@pytest.mark.parametrize("act", [ACT, LOADED, ACT.replace(coulomb_nm=0.0)], ids=["table I", "c_l", "no Coulomb"])
def test_one_actuator_pieces_against_eq8_per_sample(act, scale):
    """``start_sums`` (one actuator's 2-D rows) and ``event_coefficients`` with ``EventSums.prefix``."""
    tr = _traj()
    win = true_model._windows(tr, act, scale)
    assert np.array_equal(win.pos, _windows_by_hand(tr, scale))
    S = EventSums(tr, win)
    rows, _ = true_model._rows(act, scale)
    load = bool(act.gear_load_coulomb_fraction)
    km2, lam, w = act.motor_constant_nm_per_sqrt_w ** 2, act.gear_load_coulomb_fraction / act.gear_ratio, 0.7 * tr.dt_s
    a2, s1, s0 = start_sums(S, rows, act.coulomb_nm, lam, km2, w)
    assert isinstance(a2, float) and isinstance(s1, float) and isinstance(s0, float)
    c10 = event_coefficients(rows, act.coulomb_nm, lam, km2, load)
    assert c10.shape == (2, 13 if load else 6)
    P = S.prefix(load)
    assert P.shape == (c10.shape[1], 2 * 7 + 1) and np.all(P[:, 0] == 0.0)
    assert S.prefix(load) is P  # cached
    a1, a0 = s1 + w * (c10[0] @ P), s0 + w * (c10[1] @ P)
    _check_pieces(tr, act, a2, a1, a0, w, scale)
    # the per-event changes are the differences of the pieces
    E = S.rows(load)
    assert np.allclose(np.cumsum(w * (c10[0] @ E)), a1[1:] - a1[0], rtol=0, atol=1e-12 * np.max(np.abs(a1)))
    # the load-dependent columns of a load-free actuator: the same pieces with zero extra coefficients
    if not load:
        c13 = event_coefficients(rows, act.coulomb_nm, 0.0, km2, True)
        P13 = S.prefix(True)
        assert P13.shape[0] == 13 and S.prefix(False) is P
        assert np.allclose(s1 + w * (c13[0] @ P13), a1, rtol=1e-12, atol=0)
        assert np.allclose(s0 + w * (c13[1] @ P13), a0, rtol=1e-12, atol=0)


def test_one_actuator_products_are_kept_per_rows_object():
    """Two actuators (other gear ratios, the same windows) on one trajectory's sums, in turn and back again."""
    tr = _traj()
    acts = [LOADED.replace(gear_ratio=g) for g in (50.0, 20.0, 120.0)]
    win = true_model._windows(tr, acts[0], 1.0)
    S = EventSums(tr, win)
    for act in acts + acts[::-1] + acts:
        rows, _ = true_model._rows(act, 1.0)
        km2, lam, w = act.motor_constant_nm_per_sqrt_w ** 2, act.gear_load_coulomb_fraction / act.gear_ratio, tr.dt_s
        a2, s1, s0 = start_sums(S, rows, act.coulomb_nm, lam, km2, w)
        c10 = event_coefficients(rows, act.coulomb_nm, lam, km2, True)
        P = S.prefix(True)
        _check_pieces(tr, act, a2, s1 + w * (c10[0] @ P), s0 + w * (c10[1] @ P), w)
    # the products of the rows: Σ of each pair over the samples, and with s0 and |τ_l| s0
    rows, _ = true_model._rows(acts[0], 1.0)
    X = tr._block[2:]
    s0 = np.array([np.sign(TD[i]) if TD[i] else np.sign(QD[i]) for i in range(QD.size)])  # below every window: sign(τ̇_l)
    Q, H = S.products(rows)
    assert np.allclose(Q, (rows @ X) @ (rows @ X).T, rtol=1e-13, atol=0)
    assert np.allclose(H, np.stack(((rows @ X) @ s0, (rows @ X) @ (np.abs(TAU) * s0)), axis=1), rtol=1e-13, atol=0)
    # nine other rows objects push the first out: it is computed again, to the same values
    for j in range(9):
        S.products(rows + j + 1.0)
    assert S.products(rows) == (Q, H) and len(S._products) == 8


def test_fixed_signs_enter_the_sums():
    """s0 of a sample without a torque rate is sign(q̇_l) (0 at q̇_l = 0): the start sums ``h`` and ``q``."""
    tr = _traj()
    S = EventSums(tr, true_model._windows(tr, LOADED, 1.0))
    s0 = np.array([np.sign(TD[i]) if TD[i] else np.sign(QD[i]) for i in range(QD.size)])  # below every window: sign(τ̇_l)
    assert s0[5] == 1.0 and s0[6] == -1.0 and s0[8] == 0.0
    X = np.stack((QD, QDD, TAU, TD, TDD))
    assert np.allclose(S.G, X @ X.T, rtol=1e-14, atol=0)
    assert np.allclose(S.h, np.stack((X @ s0, X @ (np.abs(TAU) * s0))), rtol=1e-14, atol=0)
    assert S.q == pytest.approx([9.0, float(np.sum(np.abs(TAU))) - 2.0, float(np.sum(TAU ** 2)) - 4.0], rel=1e-14)
    assert S.n == 10 and S.ev.size == 14 and sorted(S.ev[S.kappa < 0].tolist()) == [0, 1, 2, 3, 4, 7, 9]


@pytest.mark.parametrize("act", [ACT, LOADED], ids=["table I", "c_l"])
def test_ratio_rows_and_pieces_against_eq8_per_sample(act):
    """``_ratio_rows``, ``start_sums`` and ``event_coefficients`` with one row block per gear ratio (3-D)."""
    tr = _traj()
    r = np.array([7.0, 50.0, 180.0])
    rows8 = _ratio_rows(act, r)
    assert rows8.shape == (3, 8, 5)
    rows = rows8[:, [0, 1, 4, 5]]
    for k, g in enumerate(r):  # eq. 7's rows by hand: u = r q̇_l, v = -r τ̇_l
        assert np.allclose(rows[k, 0], [g, 0, 0, 0, 0], rtol=1e-13, atol=1e-13)
        assert np.allclose(rows[k, 1], [0, 0, 0, -g, 0], rtol=1e-13, atol=1e-13)
    S = EventSums(tr, true_model._windows(tr, act, 1.0))
    load = bool(act.gear_load_coulomb_fraction)
    km2, lam, w = act.motor_constant_nm_per_sqrt_w ** 2, act.gear_load_coulomb_fraction / r, 0.3 * tr.dt_s
    a2, s1, s0 = start_sums(S, rows, act.coulomb_nm, lam, km2, w)
    c10 = event_coefficients(rows, act.coulomb_nm, lam, km2, load)
    assert a2.shape == s1.shape == s0.shape == (3,) and c10.shape == (3, 2, 13 if load else 6)
    P = S.prefix(load)
    for k, g in enumerate(r):
        one = act.replace(gear_ratio=float(g))
        _check_pieces(tr, one, a2[k], s1[k] + w * (c10[k, 0] @ P), s0[k] + w * (c10[k, 1] @ P), w)


def test_ratio_rows_without_the_split_are_the_kernels_per_ratio(monkeypatch):
    """``_ratio_rows`` when the r/1-r split is not available: each ratio's own rows."""
    from seadesign import affine

    r = np.array([7.0, 50.0])
    split = _ratio_rows(ACT, r)
    monkeypatch.setattr(affine, "_ratio_rows", lambda a: None)
    per = _ratio_rows(ACT, r)
    assert per.shape == (2, 8, 5)
    assert np.allclose(per, split, rtol=1e-12, atol=1e-14)
    assert np.allclose(per[1, 0], [50.0, 0, 0, 0, 0]) and np.allclose(per[0, 1], [0, 0, 0, -7.0, 0])


def _never(k):
    raise AssertionError(f"one_ratio({k}) called")


def _grid_check(trs, weights, act, lower, upper, x, value, limit=None):
    """``value`` is eq. 8 at ``x`` and no grid compliance in [lower, upper] (meeting ``limit``) is lower."""
    grid = np.linspace(lower, upper, 4001)
    at = [ref(tr, act, np.array([x])) for tr in trs]
    e8 = sum(w * a["e8"][0] for w, a in zip(weights, at))
    mag = sum(w * a["mag"][0] for w, a in zip(weights, at))
    assert abs(value - e8) <= 1e-9 * mag
    on = [ref(tr, act, grid) for tr in trs]
    g8 = sum(w * a["e8"] for w, a in zip(weights, on))
    if limit is not None:
        key, bound = limit
        g8 = g8[np.max([a[key] for a in on], axis=0) <= bound]
    assert value <= np.min(g8) + 1e-9 * mag
    return at


@pytest.mark.parametrize("act", [ACT, LOADED], ids=["table I", "c_l"])
def test_sweep_free_optimum_against_a_grid(act):
    tr = _traj()
    r = np.array([5.0, 30.0, 50.0, 100.0, 140.0])
    tasks = normalised(as_tasks(tr))
    for lower, upper in [(0.0, 0.1), (-0.05, 0.03), (0.01, 0.01)]:
        out = sweep(tasks, act, r, [], lower, upper, _never)
        assert out["feasible"].tolist() == [True] * 5
        assert out["conflicts"] == [()] * 5 and out["also_active"] == [()] * 5
        if upper == 0.1:  # at r = 100 the optimum is the infimum just below sample 0's standstill window
            assert 0.0 < 0.04 - 1.2e-9 / 20 - out["x"][3] <= 1e-13
        for k, g in enumerate(r):
            one = act.replace(gear_ratio=float(g))
            x = out["x"][k]
            assert lower <= x <= upper
            (at,) = _grid_check([tr], [1.0], one, lower, upper, x, out["value"][k])
            for key in ("e8", "mag", "v", "t", "u", "p"):
                assert out[key][k] == pytest.approx(at[key][0], rel=1e-9), key
            assert out["e9"][k] == pytest.approx(ref_energy_convex(tr, one, x), rel=1e-9)
    # no upper bound: the optimum is interior here (a2 > 0), the grid is wide enough to hold it
    out = sweep(tasks, act, r, [], 0.0, None, _never)
    for k, g in enumerate(r):
        _grid_check([tr], [1.0], act.replace(gear_ratio=float(g)), 0.0, 0.5, out["x"][k], out["value"][k])


def test_sweep_several_tasks_against_a_grid():
    """Two tasks with weights 0.7 and 0.3: the merged events and the weights folded into the prefix sums."""
    tr1 = _traj()
    tr2 = _traj(qd=QD[::-1] * 1.3, td=np.roll(TD, 3) * 0.7, qdd=QDD * 0.5, tau=np.roll(TAU, 2), tdd=TDD[::-1])
    tasks = normalised(as_tasks([tr1, tr2], weights=[7.0, 3.0]))
    r = np.array([10.0, 50.0, 90.0])
    for act in (ACT, LOADED):
        out = sweep(tasks, act, r, [], 0.0, 0.1, _never)
        for k, g in enumerate(r):
            one = act.replace(gear_ratio=float(g))
            at = _grid_check([tr1, tr2], [0.7, 0.3], one, 0.0, 0.1, out["x"][k], out["value"][k])
            assert out["e8"][k] == pytest.approx(0.7 * at[0]["e8"][0] + 0.3 * at[1]["e8"][0], rel=1e-9)
            assert out["mag"][k] == pytest.approx(0.7 * at[0]["mag"][0] + 0.3 * at[1]["mag"][0], rel=1e-9)
            for key in ("v", "t", "u", "p"):
                assert out[key][k] == pytest.approx(max(at[0][key][0], at[1][key][0]), rel=1e-9), key
            e9 = 0.7 * ref_energy_convex(tr1, one, out["x"][k]) + 0.3 * ref_energy_convex(tr2, one, out["x"][k])
            assert out["e9"][k] == pytest.approx(e9, rel=1e-9)


def _long(n=2000):
    t = np.arange(n) / n
    w = 2 * np.pi
    return LoadTrajectory(t, np.sin(w * t), w * np.cos(w * t), -w * w * np.sin(w * t), 20 * np.sin(w * t + 0.4),
                          20 * w * np.cos(w * t + 0.4), -20 * w * w * np.sin(w * t + 0.4), periodic=True)


def test_sweep_many_ratios_in_blocks():
    """More ratios than one block of ``sweep``: 4000 window ends, 40 000 // 4001 = 9 ratios per block."""
    tr = _long()
    assert _windows_by_hand(tr, 1.0).size == 4000
    r = np.linspace(5.0, 200.0, 30)
    out = sweep(normalised(as_tasks(tr)), LOADED, r, [], 0.0, 0.1, _never)
    assert np.all(out["feasible"]) and np.all((out["x"] >= 0.0) & (out["x"] <= 0.1))
    for k in (0, 9, 18, 29):
        _grid_check([tr], [1.0], LOADED.replace(gear_ratio=float(r[k])), 0.0, 0.1, out["x"][k], out["value"][k])


def test_checked_columns_in_blocks_and_every_limit():
    """``_checked_columns`` over more columns than one block (1e6 // n), each limit's value by brute force."""
    tr = _long(200_000)
    K = 11  # 5 columns per block
    rng = np.random.default_rng(3)
    r = rng.uniform(5.0, 150.0, K)
    x = rng.uniform(-0.02, 0.05, K)
    cons = [VelocityLimit(100.0), ElongationLimit(0.3), VoltageLimit(20.0), TorqueLimit(1.0), CurrentLimit(5.0)]
    out = _checked_columns(normalised(as_tasks(tr)), LOADED, r, x, cons)
    for k in (0, 4, 5, 9, 10):
        one = LOADED.replace(gear_ratio=float(r[k]))
        at = ref(tr, one, np.array([x[k]]))
        for key in ("e8", "mag", "v", "t", "u", "p"):
            assert out[key][k] == pytest.approx(at[key][0], rel=1e-9), (key, k)
        assert out["e9"][k] == pytest.approx(ref_energy_convex(tr, one, x[k]), rel=1e-9)
        assert out[cons[0].name][k] == pytest.approx(at["v"][0], rel=1e-9)
        assert out["max_elongation_rad"][k] == pytest.approx(abs(x[k]) * 20.0, rel=1e-6)
        assert out["max_voltage_v"][k] == pytest.approx(at["u"][0], rel=1e-9)
        assert out["max_torque_nm"][k] == pytest.approx(at["t"][0], rel=1e-9)
        assert out["max_current_a"][k] == pytest.approx(at["t"][0] / 0.14, rel=1e-9)
    # compliances inside the hand-made trajectory's standstill windows, half way between z_i and an end: sign 0
    hand = _traj()
    i = TD != 0
    z, half = QD[i] / TD[i], 1.2e-9 / np.abs(TD[i])
    for g in (5.0, 100.0):
        xs = np.concatenate((z - 0.5 * half, z + 0.5 * half))
        cols = _checked_columns(normalised(as_tasks(hand)), LOADED, np.full(xs.size, g), xs, [])
        at = ref(hand, LOADED.replace(gear_ratio=g), xs)
        for key in ("e8", "mag", "t", "u", "p"):
            assert np.allclose(cols[key], at[key], rtol=1e-9, atol=0), key
    with pytest.raises(TypeError, match="^RmsCurrentLimit$"):
        _checked_columns(normalised(as_tasks(tr)), LOADED, r[:2], x[:2], [RmsCurrentLimit(1.0)])


def _worst(trs, act, x, key):
    return max(ref(tr, act, np.array([x]))[key][0] for tr in trs)


def test_sweep_with_a_binding_limit_calls_the_general_path_where_the_free_optimum_breaks_it():
    """A velocity limit that the free optimum breaks at some ratios: exactly those go to ``one_ratio``."""
    from seadesign.design.batch import design_gear_ratios

    tr = _traj()
    r = np.array([5.0, 20.0, 50.0, 100.0, 160.0])
    tasks = normalised(as_tasks(tr))
    free = sweep(tasks, ACT, r, [], 0.0, 0.1, _never)
    peaks = np.array([_worst([tr], ACT.replace(gear_ratio=float(g)), free["x"][k], "v") for k, g in enumerate(r)])
    assert peaks.tolist() == pytest.approx([6.0, 24.0, 24.34, 42.0, 65.32], rel=1e-3)
    bound = 40.0  # three ratios meet it free, two do not (160: no compliance in [0, 0.1] does, see below)
    called = []

    def one_ratio(k):
        called.append(k)
        raise InfeasibleDesignError("by hand", ["max_velocity_rad_per_s (peak)", "max_compliance_rad_per_nm"])

    cons = [VelocityLimit(bound)]
    out = sweep(tasks, ACT, r, cons, 0.0, 0.1, one_ratio)
    assert called == [3, 4]
    for k in range(r.size):
        if k in called:
            assert not out["feasible"][k]
            assert out["conflicts"][k] == ("max_velocity_rad_per_s (peak)", "max_compliance_rad_per_nm")
        else:
            assert out["feasible"][k] and out["conflicts"][k] == ()
            assert out[cons[0].name][k] == pytest.approx(peaks[k], rel=1e-9)
    # the real general path: each design meets the limit with friction kept and no feasible grid point is lower
    res = design_gear_ratios(tr, ACT, r, model="true", max_velocity_rad_per_s=bound, max_compliance_rad_per_nm=0.1)
    assert res.feasible.tolist() == [True, True, True, True, False]
    grid = np.linspace(0.0, 0.1, 4001)
    assert np.min(ref(tr, ACT.replace(gear_ratio=160.0), grid)["v"]) > 1.5 * bound  # r·min max|q̇_l − ατ̇_l| ≈ 61
    for k, g in enumerate(r[:4]):
        one = ACT.replace(gear_ratio=float(g))
        x = res.compliance_rad_per_nm[k]
        assert _worst([tr], one, x, "v") <= bound * (1 + 1e-9)
        _grid_check([tr], [1.0], one, 0.0, 0.1, x, res.energy_exact_j[k], limit=("v", bound))
    assert res.compliance_rad_per_nm[3] != pytest.approx(free["x"][3], rel=1e-3)  # moved by the limit


def _fake(x, value_factor=1.0, table=None, also=None, tr=None, act=ACT, r=None):
    """A ``one_ratio`` returning the design at compliance ``x`` by brute force (its value scaled)."""
    calls = []

    def one_ratio(k):
        calls.append(k)
        at = ref(tr, act.replace(gear_ratio=float(r[k])), np.array([x]))
        out = (x, value_factor * at["e8"][0], dict(table or {}), at["e8"][0], at["mag"][0])
        return out + (also,) if also is not None else out

    return one_ratio, calls


def test_sweep_takes_the_general_paths_design():
    """Where the free optimum breaks the limit, ``one_ratio``'s design replaces it, with its table and names."""
    tr = _traj()
    r = np.array([5.0, 160.0])
    tasks = normalised(as_tasks(tr))
    cons = [VelocityLimit(1e-9)]  # every free optimum breaks it
    one_ratio, calls = _fake(0.02, table={cons[0].name: (5e-10, 1e-9)}, also=["max_torque_nm"], tr=tr, r=r)
    out = sweep(tasks, ACT, r, cons, 0.0, 0.1, one_ratio)
    assert calls == [0, 1]
    for k, g in enumerate(r):
        at = ref(tr, ACT.replace(gear_ratio=float(g)), np.array([0.02]))
        assert out["x"][k] == 0.02 and out["feasible"][k]
        assert out["value"][k] == out["e8"][k] == at["e8"][0] and out["mag"][k] == at["mag"][0]
        assert out[cons[0].name][k] == 5e-10  # the table's entry
        assert out["also_active"][k] == ("max_torque_nm",)
        for key in ("v", "t", "u", "p"):
            assert out[key][k] == pytest.approx(at[key][0], rel=1e-9)
    one_ratio, _ = _fake(0.02, table={cons[0].name: (5e-10, 1e-9)}, tr=tr, r=r)  # no also_active given
    assert sweep(tasks, ACT, r, cons, 0.0, 0.1, one_ratio)["also_active"] == [(), ()]


def test_sweep_refuses_an_inconsistent_or_infeasible_general_design():
    tr = _traj()
    r = np.array([5.0, 160.0])
    tasks = normalised(as_tasks(tr))
    cons = [VelocityLimit(1e-9)]
    def second_off(k):  # the second ratio's value 1e-6 off: the first ratio named is the second
        at = ref(tr, ACT.replace(gear_ratio=float(r[k])), np.array([0.02]))
        return 0.02, at["e8"][0] * (1.0 + 1e-6 * k), {cons[0].name: (5e-10, 1e-9)}, at["e8"][0], at["mag"][0]

    with pytest.raises(SolverError, match=re.escape("at gear ratio 160 the true-model solver's eq. 8 differs from the "
                                                    "model's")) as exc:
        sweep(tasks, ACT, r, cons, 0.0, 0.1, second_off)
    assert exc.value.status == "inconsistent" and str(exc.value).startswith("design_gear_ratios: ")
    # within the tolerance 1e-9 of the magnitude: accepted
    one_ratio, _ = _fake(0.02, value_factor=1.0 + 1e-13, table={cons[0].name: (5e-10, 1e-9)}, tr=tr, r=r)
    assert sweep(tasks, ACT, r, cons, 0.0, 0.1, one_ratio)["feasible"].all()
    # a table entry above the bound beyond FEASIBILITY_RTOL (the second ratio only: the first named is the second)
    calls = []

    def above(k):
        calls.append(k)
        at = ref(tr, ACT.replace(gear_ratio=float(r[k])), np.array([0.02]))
        return 0.02, at["e8"][0], {cons[0].name: (5e-10 if k == 0 else 2e-9, 1e-9)}, at["e8"][0], at["mag"][0]

    with pytest.raises(SolverError, match=re.escape("design_gear_ratios: the true-model optimum at gear ratio 160 "
                                                    "violates a limit with friction kept")) as exc:
        sweep(tasks, ACT, r, cons, 0.0, 0.1, above)
    assert exc.value.status == "infeasible_result"


def test_sweep_empty_bounds_and_a_concave_energy_go_to_the_general_path():
    tr = _traj()
    r = np.array([5.0, 50.0])
    tasks = normalised(as_tasks(tr))
    one_ratio, calls = _fake(0.02, tr=tr, r=r)
    out = sweep(tasks, ACT, r, [], 0.02, 0.01, one_ratio)  # lower > upper: nothing on the bounds
    assert calls == [0, 1] and out["feasible"].all()
    # τ̈_l = -322 τ̇_l: with y = b_m - I_m·322 = -0.035, eq. 8's α² coefficient r²s²Σ τ̇²(y²/k_m² + y) is negative
    conc = _traj(tdd=-322.0 * TD)
    one = ACT.replace(gear_ratio=50.0)
    grid = np.array([-1.0, 0.0, 1.0])
    e = ref(conc, one, grid)["e8"]  # far from every window the energy is one quadratic: its second difference
    assert e[0] + e[2] - 2 * e[1] < 0
    one_ratio, calls = _fake(0.02, tr=conc, r=r)
    out = sweep(normalised(as_tasks(conc)), ACT, r, [], 0.0, 0.1, one_ratio)
    assert calls == [0, 1] and out["x"].tolist() == [0.02, 0.02]


def test_sweep_tolerances_met_with_equality():
    """The consistency test |e8 − value| <= 1e-9·mag + 1e-300 and the limits' bound·(1 + FEASIBILITY_RTOL), each met
    with equality (``one_ratio`` here reports e8, its magnitude and the table itself)."""
    from seadesign.design.report import FEASIBILITY_RTOL

    tr = _traj()
    r = np.array([5.0, 160.0])
    tasks = normalised(as_tasks(tr))
    cons = [VelocityLimit(1e-9)]
    edge = 1e-9 * (1 + FEASIBILITY_RTOL)
    for e8, value in [(0.0, 0.0), (0.0, 1e-300)]:
        def one_ratio(k, e8=e8, value=value):
            return 0.02, value, {cons[0].name: (edge, 1e-9)}, e8, 0.0

        out = sweep(tasks, ACT, r, cons, 0.0, 0.1, one_ratio)
        assert out["feasible"].all() and out["value"].tolist() == [value, value]
        assert out[cons[0].name].tolist() == [edge, edge]


def test_sweep_limit_met_with_equality_on_the_bounds():
    """At r = 5 the free optimum is the lower bound 0, where the peak velocity is r·max|q̇_l| = 5·1.2: a limit equal
    to it is met there, and the general path is not needed."""
    tr = _traj()
    cons = [VelocityLimit(5.0 * 1.2)]
    out = sweep(normalised(as_tasks(tr)), ACT, np.array([5.0]), cons, 0.0, 0.1, _never)
    assert out["x"].tolist() == [0.0] and out["feasible"].tolist() == [True]
    assert out[cons[0].name].tolist() == [5.0 * 1.2]


def test_sweep_small_and_zero_quadratic_coefficient():
    """Torque rates 1000 times smaller: eq. 8's α² coefficient is below 1 but positive, still solved on the bounds;
    no torque rate at all: eq. 8 does not depend on α (a2 = 0), which goes to the general path."""
    r = np.array([5.0, 50.0])
    small = _traj(td=TD * 1e-3, tdd=TDD * 1e-3)
    tasks = normalised(as_tasks(small))
    for act in (ACT, LOADED):
        rows = _ratio_rows(act, r)[:, [0, 1, 4, 5]]
        S = EventSums(small, true_model._windows(small, act, 1.0))
        a2, _, _ = start_sums(S, rows, act.coulomb_nm, act.gear_load_coulomb_fraction / r,
                              act.motor_constant_nm_per_sqrt_w ** 2, small.dt_s)
        assert np.all((a2 > 0) & (a2 < 1))
        out = sweep(tasks, act, r, [], 0.0, 0.1, _never)
        for k, g in enumerate(r):
            _grid_check([small], [1.0], act.replace(gear_ratio=float(g)), 0.0, 0.1, out["x"][k], out["value"][k])
    still = _traj(td=np.zeros(10), tdd=np.zeros(10))
    one_ratio, calls = _fake(0.02, tr=still, r=r)
    out = sweep(normalised(as_tasks(still)), ACT, r, [], 0.0, 0.1, one_ratio)
    assert calls == [0, 1] and out["x"].tolist() == [0.02, 0.02]


@pytest.mark.parametrize("second", ["other", "same"])
def test_structure_states_of_several_tasks(second):
    """``_structure`` of two tasks: the merged ends sorted, and the state at x is the number of ends below x plus
    the entering ends at x (windows closed), counted here from the two tasks' ends by hand."""
    from seadesign.design.true_pieces import _structure

    tr1 = _traj()
    tr2 = _traj(qd=QD[::-1] * 1.3, td=np.roll(TD, 3) * 0.7) if second == "other" else _traj()
    tasks = normalised(as_tasks([tr1, tr2], weights=[7.0, 3.0]))
    pos, sop, P, sums, weights, folded = _structure(tasks, LOADED, True)
    assert folded and weights == pytest.approx([0.7 * tr1.dt_s, 0.3 * tr2.dt_s], rel=1e-15)
    ends = [_windows_by_hand(t, 1.0) for t in (tr1, tr2)]
    allends = np.sort(np.concatenate(ends))
    enters = np.concatenate([_enters_by_hand(t) for t in (tr1, tr2)])
    assert np.array_equal(pos, allends) and P.shape == (13, 29) and np.all(P[:, 0] == 0.0)
    probe = np.concatenate((pos, 0.5 * (pos[1:] + pos[:-1]), [pos[0] - 1.0, pos[-1] + 1.0]))
    want = np.array([np.sum(allends < x) + np.sum(enters == x) for x in probe])
    assert np.array_equal(sop(probe), want)
    assert np.sum(want[: pos.size] > np.searchsorted(pos, pos[: pos.size], side="left")) >= 14  # enters counted
    # one task: its own windows, the weight kept out of the prefix sums
    pos1, sop1, P1, _, w1, folded1 = _structure(normalised(as_tasks(tr1)), LOADED, True)
    assert not folded1 and np.array_equal(pos1, ends[0]) and w1 == [tr1.dt_s]
    assert np.array_equal(sop1(pos1), [np.sum(ends[0] < x) + np.sum(enters[:7] == x) for x in pos1])
