"""Kill tests for ``seadesign/design/true_model.py`` (mutmut 3.8.1, issue 21).

Every expected value is computed here sample by sample with numpy from the definitions at a given compliance
(eqs. 7, 1 with the Coulomb sign 0 within the package's threshold 1e-9·r·max|q̇_l|, 5, 8; the RMS current and the
steady winding temperature of eq. 6 in closed form; a sinusoid's di/dt analytically), or is a dense compliance
grid's best feasible point; nothing from the module under test makes its own reference.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import seadesign as sd
from seadesign.design import InfeasibleDesignError, true_model
from seadesign.design.constraints import ElongationLimit, TorqueLimit, VelocityLimit, VoltageLimit
from seadesign.design.drive_limits import CurrentLimit, InductiveVoltageLimit, RmsCurrentLimit
from seadesign.design.problem import DesignProblem, as_tasks, normalised
from seadesign.trajectories import LoadTrajectory

ACT = sd.ActuatorParams.table_i()
LOADED = ACT.with_gear_efficiency(0.8, direction_dependent=True)

QD = np.array([0.8, -0.5, 1.2, 0.3, -0.9, 0.1, -0.1, -0.7, 0.0, 0.5])
TD = np.array([20.0, -10.0, 25.0, 15.0, -12.0, 0.0, 0.0, -25.0, 0.0, 8.0])  # samples 5, 6, 8 have no window
QDD = np.array([3.0, -2.0, 1.0, 4.0, -1.0, 2.0, -3.0, 0.5, 1.0, -2.0])
TAU = np.array([5.0, -8.0, 12.0, 3.0, -6.0, 9.0, -4.0, 7.0, 2.0, -10.0])
TDD = np.array([100.0, -50.0, 80.0, -120.0, 60.0, 40.0, -30.0, 90.0, -70.0, 20.0])


def _traj(qd=QD, td=TD, qdd=QDD, tau=TAU, tdd=TDD, dt=0.05, periodic=False):
    t = np.arange(qd.size) * dt
    return LoadTrajectory(t, np.zeros(qd.size), qd, qdd, tau, td, tdd, periodic=periodic, label="by hand")


def ref(tr, act, alpha):
    """Eqs. 7, 1 (Coulomb sign with the package's threshold), 5 and 8 per sample at sample compliances ``alpha``.

    Returns a dict of arrays (K,) and the per-sample arrays ``dq``, ``tau`` (n, K).
    """
    a = np.atleast_1d(np.asarray(alpha, dtype=float))[None, :]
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
            "v": np.abs(dq).max(axis=0), "v2": np.sqrt(np.mean(dq * dq, axis=0)),
            "v3": np.mean(np.abs(dq) ** 3, axis=0) ** (1 / 3), "t": np.abs(tau).max(axis=0),
            "u": np.abs(volt).max(axis=0), "i_rms": np.sqrt(np.mean(tau * tau, axis=0)) / kt,
            "i": np.abs(tau).max(axis=0) / kt, "dq": dq, "tau": tau}


def _sinusoid(n=200, f=2.0, aq=0.3, at=20.0, phase=0.7):
    """q = aq sin ωt, τ = at sin(ωt + φ) on one period, with the analytic derivatives (one harmonic)."""
    w = 2 * np.pi * f
    t = np.arange(n) / (n * f)
    q, tq = w * t, w * t + phase
    return LoadTrajectory(t, aq * np.sin(q), aq * w * np.cos(q), -aq * w * w * np.sin(q), at * np.sin(tq),
                          at * w * np.cos(tq), -at * w * w * np.sin(tq), periodic=True, label="sinusoid")


CONS = [VelocityLimit(1e3), VelocityLimit(1e3, p=2.0), VelocityLimit(1e3, p=3.0), ElongationLimit(1.0),
        VoltageLimit(1e3), TorqueLimit(1e3), CurrentLimit(1e3), RmsCurrentLimit(1e3)]
KEYS = ["v", "v2", "v3", None, "u", "t", "i", "i_rms"]


@pytest.mark.parametrize("act", [ACT, LOADED], ids=["table I", "c_l"])
def test_evaluate_with_friction_against_the_definitions(act):
    """Every covered limit, eq. 8 and its magnitude at one compliance, two tasks × two tolerance scales, the
    default weights (the task's weight shared by its scales) and given ones; a linear compliance as a float and
    as a LinearSpring (the kernels' path), which agree."""
    tr1, tr2 = _traj(), _traj(qd=QD[::-1] * 1.3, td=np.roll(TD, 3) * 0.7, tau=np.roll(TAU, 2))
    tasks = normalised(as_tasks([tr1, tr2], weights=[3.0, 1.0]))
    alpha, scales = 0.031, (0.9, 1.1)
    at = {(j, s): ref(tr, act, s * alpha) for j, tr in enumerate((tr1, tr2)) for s in scales}
    for weights in (None, [0.1, 0.2, 0.3, 0.4]):
        w = [0.375, 0.375, 0.125, 0.125] if weights is None else weights
        for spring in (alpha, sd.LinearSpring(alpha)):
            table, e8, mag = true_model.evaluate_with_friction(tasks, act, CONS, spring, scales, weights=weights)
            keys = [(j, s) for j in range(2) for s in scales]
            assert e8 == pytest.approx(sum(wk * at[k]["e8"][0] for wk, k in zip(w, keys)), rel=1e-9)
            assert mag == pytest.approx(sum(wk * at[k]["mag"][0] for wk, k in zip(w, keys)), rel=1e-9)
            assert list(table) == [c.name for c in CONS]
            for con, key in zip(CONS, KEYS):
                want = 1.1 * alpha * 12.0 if key is None else max(at[k][key][0] for k in keys)
                assert table[con.name][0] == pytest.approx(want, rel=1e-9), con.name
                assert table[con.name][1] == con.bound
            lim = true_model.limits_with_friction(tasks, act, CONS, spring, scales)
            assert lim.keys() == table.keys()
            for name in lim:
                assert lim[name] == pytest.approx(table[name], rel=1e-12)
    # a single scale by default
    table, e8, _ = true_model.evaluate_with_friction(normalised(as_tasks(tr1)), act, CONS[:1], alpha)
    assert e8 == pytest.approx(ref(tr1, act, alpha)["e8"][0], rel=1e-9)
    assert table[CONS[0].name][0] == pytest.approx(ref(tr1, act, alpha)["v"][0], rel=1e-9)


def test_evaluate_with_friction_at_a_standstill_and_the_task_actuator():
    """At α = z_0 sample 0 rests (sign 0); a task's own actuator is used instead of the default."""
    tr = _traj()
    alpha = 0.8 / 20.0
    got = true_model.evaluate_with_friction(normalised(as_tasks(tr)), LOADED, [TorqueLimit(1e3)], alpha)
    want = ref(tr, LOADED, alpha)
    assert want["dq"][0, 0] == pytest.approx(0.0, abs=1e-12)
    assert got[1] == pytest.approx(want["e8"][0], rel=1e-9) and got[0]["max_torque_nm"][0] == pytest.approx(
        want["t"][0], rel=1e-9)
    from seadesign.design.problem import Task

    own = [Task(tr, 1.0, LOADED.replace(gear_ratio=20.0), "own")]
    got = true_model.evaluate_with_friction(own, LOADED, [TorqueLimit(1e3)], alpha)
    want = ref(tr, LOADED.replace(gear_ratio=20.0), alpha)
    assert got[1] == pytest.approx(want["e8"][0], rel=1e-9)


def test_winding_temperature_and_fallback_entries():
    """The winding-temperature limit reports eq. 6's steady temperature at the RMS current, and its T_max; a limit
    the module does not cover is taken from ``fallback`` or left out."""
    from seadesign.design.drive_limits import winding_temperature_limit
    from seadesign.design.constraints import PowerBound

    th = sd.ThermalParams.table_i()
    tr = _traj()
    con = winding_temperature_limit(120.0, ACT, th)
    table, _, _ = true_model.evaluate_with_friction(normalised(as_tasks(tr)), ACT, [con], 0.02)
    i = ref(tr, ACT, 0.02)["i_rms"][0]
    # eq. 6 steady state: T_w − T_a = i² R R_th / (1 − α_Cu i² R R_th), R_th = R_wh + R_ha
    rth = th.r_wh_k_per_w + th.r_ha_k_per_w
    x = i * i * ACT.resistance_ohm * rth
    want = th.ambient_temperature_c + x / (1.0 - th.copper_coefficient_per_k * x)
    assert table[con.name] == pytest.approx((want, 120.0), rel=1e-9)
    power = PowerBound(10.0)
    out = true_model.limits_with_friction(normalised(as_tasks(tr)), ACT, [power, con], 0.02,
                                          fallback={power.name: [3.0, 10.0]})
    assert list(out) == [power.name, con.name] and out[power.name] == (3.0, 10.0)
    assert out[con.name] == table[con.name]  # the limit after one not covered is still evaluated
    out = true_model.limits_with_friction(normalised(as_tasks(tr)), ACT, [power, con], 0.02)
    assert list(out) == [con.name]
    out = true_model.limits_with_friction(normalised(as_tasks(tr)), ACT, [power], 0.02, fallback={})
    assert out == {}


def _inductive_volt(tr, act, alpha, L, w):
    """R_m i + L di₀/dt + k_t q̇_m per sample (n, K), di₀/dt of the friction-free current of one harmonic at ω."""
    a = np.atleast_1d(np.asarray(alpha, dtype=float))[None, :]
    at = ref(tr, act, alpha)
    r, eta, kt = act.gear_ratio, act.gear_efficiency, act.torque_constant_nm_per_a
    qd, td = tr.velocity_rad_per_s[:, None], tr.torque_rate_nm_per_s[:, None]
    qdd, tdd = tr.acceleration_rad_per_s2[:, None], tr.torque_accel_nm_per_s2[:, None]
    qddd, tddd = -w * w * qd, -w * w * td  # d/dt of q̈ is −ω² q̇ for one harmonic
    di0 = (act.inertia_kg_m2 * r * (qddd - a * tddd) + act.viscous_nm_s_per_rad * r * (qdd - a * tdd)
           - td / (r * eta)) / kt
    return act.resistance_ohm * at["tau"] / kt + L * di0 + kt * at["dq"]


def test_inductive_voltage_of_a_sinusoid():
    """|R_m i + L di₀/dt + k_t q̇_m| with di₀/dt of the friction-free current, analytic for one harmonic."""
    tr = _sinusoid()
    w = 2 * np.pi * 2.0
    L, alpha = 2e-3, 0.004
    con = InductiveVoltageLimit(1e3, inductance_h=L)
    table, _, _ = true_model.evaluate_with_friction(normalised(as_tasks(tr)), ACT, [con], alpha)
    volt = _inductive_volt(tr, ACT, alpha, L, w)[:, 0]
    assert table[con.name][0] == pytest.approx(float(np.max(np.abs(volt))), rel=1e-9)
    with pytest.raises(ValueError, match=re.escape("winding_inductance_h needs a periodic trajectory (di/dt is a "
                                                   "spectral derivative)")):
        true_model.evaluate_with_friction(normalised(as_tasks(_traj())), ACT, [con], alpha)


def _scenarios(trs, weights, scales):
    """(trajectory, scenario weight, scale) in the order tasks × scales, the weight shared by the scales."""
    total = sum(weights)
    return [(tr, w / total / len(scales), s) for tr, w in zip(trs, weights) for s in scales]


def _on_grid(scen, act, grid):
    """Eq. 8 over the scenarios and each limit quantity's worst scenario on a compliance grid."""
    ats = [(w, ref(tr, act, s * grid)) for tr, w, s in scen]
    out = {"e8": sum(w * a["e8"] for w, a in ats), "mag": sum(w * a["mag"] for w, a in ats)}
    for key in ("v", "v2", "t", "u", "i", "i_rms"):
        out[key] = np.max([a[key] for _, a in ats], axis=0)
    out["elong"] = max(s for _, _, s in scen) * np.abs(grid) * max(float(np.max(np.abs(tr.torque_nm)))
                                                                    for tr, _, _ in scen)
    return out


def _key(con):
    if isinstance(con, VelocityLimit):
        return "v" if con.p == math.inf else "v2"
    return {ElongationLimit: "elong", VoltageLimit: "u", TorqueLimit: "t", CurrentLimit: "i",
            RmsCurrentLimit: "i_rms"}[type(con)]


def _solve_and_check(trs, weights, scales, act, cons, lower=0.0, upper=0.1):
    weights = weights or [1.0] * len(trs)
    tasks = normalised(as_tasks(trs, weights=weights))
    problem = DesignProblem(tasks, act, 1, None, list(scales), "sum")
    x, value = true_model.solve(problem, cons, lower, upper)
    scen = _scenarios(trs, weights, scales)
    at = _on_grid(scen, act, np.array([x]))
    assert lower <= x <= upper
    assert abs(value - at["e8"][0]) <= 1e-9 * at["mag"][0]
    for con in cons:
        assert at[_key(con)][0] <= con.bound * (1 + 1e-9), con.name
    grid = np.linspace(lower, upper, 6001)
    g = _on_grid(scen, act, grid)
    ok = np.ones(grid.size, dtype=bool)
    for con in cons:
        ok &= g[_key(con)] <= con.bound
    assert ok.any()
    assert value <= np.min(g["e8"][ok]) + 1e-9 * at["mag"][0]
    return x, value, g, grid


TR2 = dict(qd=QD[::-1] * 1.3, td=np.roll(TD, 3) * 0.7, tau=np.roll(TAU, 2))


@pytest.mark.parametrize("act", [ACT, LOADED], ids=["table I", "c_l"])
@pytest.mark.parametrize("setup", ["one", "scales", "tasks"])
def test_solve_free_and_with_binding_limits_against_a_grid(act, setup):
    trs, weights, scales = {"one": ([_traj()], None, [1.0]), "scales": ([_traj()], None, [0.9, 1.1]),
                            "tasks": ([_traj(), _traj(**TR2)], [3.0, 1.0], [1.0])}[setup]
    x0, v0, g, grid = _solve_and_check(trs, weights, scales, act, [])
    at0 = _on_grid(_scenarios(trs, weights or [1.0] * len(trs), scales), act, np.array([x0]))
    # each limit half way between its value at the free optimum and its least value on [0, 0.1]: binding
    moved = []
    for con_type, key in [(lambda b: RmsCurrentLimit(b), "i_rms"), (lambda b: VelocityLimit(b, p=2.0), "v2"),
                          (lambda b: VelocityLimit(b), "v"), (lambda b: TorqueLimit(b), "t"),
                          (lambda b: VoltageLimit(b), "u"), (lambda b: CurrentLimit(b), "i")]:
        lo = float(np.min(g[key]))
        if not at0[key][0] > lo * 1.01:
            continue
        con = con_type(0.5 * (lo + at0[key][0]))
        x, _, _, _ = _solve_and_check(trs, weights, scales, act, [con])
        assert x != pytest.approx(x0, rel=1e-6, abs=1e-9), con.name  # the limit moved the optimum
        moved.append(key)
    assert len(moved) >= 5 and {"v", "t", "u", "i"} <= set(moved)
    # an elongation limit below the free optimum's elongation: the optimum moves to B/(s_max max|τ_l|) or below
    peak = max(scales) * 12.0  # max|τ_l| = 12 N·m in both tasks
    if x0 > 0.005:
        x, _, _, _ = _solve_and_check(trs, weights, scales, act, [ElongationLimit(0.5 * x0 * peak)])
        assert x <= 0.5 * x0 * (1 + 1e-12)


def test_covers_and_quadratic_limits():
    """What the true model covers, each refusal's exact text."""
    from types import SimpleNamespace

    from seadesign.design.constraints import PowerBound

    energy = SimpleNamespace(labels={"energy": 1.0})
    assert true_model.covers(energy, [VelocityLimit(1.0), VelocityLimit(1.0, p=2.0), TorqueLimit(1.0)]) is None
    assert true_model.covers(SimpleNamespace(labels={"energy": 0.5}), []) == (
        "model='true' minimises eq. 8 (objective='energy'), got objective {'energy': 0.5}")
    assert true_model.covers(energy, [PowerBound(1.0)]) == (
        "model='true' does not cover max_power_w (convex bound) (a PowerBound)")
    assert true_model.covers(energy, [VelocityLimit(1.0, p=3.0)]) == (
        "model='true' covers peak and RMS velocity limits, not the p = 3 norm")
    assert true_model.covers(energy, [VelocityLimit(1.0, p=1.0)]) == (
        "model='true' covers peak and RMS velocity limits, not the p = 1 norm")
    assert [true_model.is_quadratic_limit(c) for c in (RmsCurrentLimit(1.0), VelocityLimit(1.0, p=2.0),
                                                        VelocityLimit(1.0), TorqueLimit(1.0))] == [
        True, True, False, False]
    from seadesign.design.drive_limits import winding_temperature_limit

    assert true_model.is_quadratic_limit(winding_temperature_limit(120.0, ACT, sd.ThermalParams.table_i()))


def test_solve_refuses_an_empty_set_by_name():
    tr = _traj()
    problem = DesignProblem(normalised(as_tasks(tr)), ACT, 1, None, [1.0], "sum")
    peak_free = ref(tr, ACT, np.linspace(0.0, 0.1, 2001))["v"]
    con = VelocityLimit(0.5 * float(np.min(peak_free)))  # below the least peak velocity on [0, 0.1]
    with pytest.raises(InfeasibleDesignError) as exc:
        true_model.solve(problem, [TorqueLimit(1e3), con], 0.0, 0.1)
    assert str(exc.value) == ("no linear spring meets every limit with friction kept (true model): max_velocity_rad_per_s "
                              "(peak) alone excludes every compliance in the compliance bounds [0, 0.1] rad/(N·m)")
    assert exc.value.conflicts == (con.name,)
    with pytest.raises(InfeasibleDesignError) as exc:
        true_model.solve(problem, [], 0.02, 0.01)
    assert str(exc.value) == ("no linear spring meets every limit with friction kept (true model): the compliance "
                              "bounds [0.02, 0.01] rad/(N·m) are empty")
    assert exc.value.conflicts == ("min_compliance_rad_per_nm", "max_compliance_rad_per_nm")
    # an RMS limit alone below the least RMS current: infeasible through the sublevel sets
    i_rms = ref(tr, ACT, np.linspace(0.0, 0.1, 2001))["i_rms"]
    rms = RmsCurrentLimit(0.5 * float(np.min(i_rms)))
    with pytest.raises(InfeasibleDesignError) as exc:
        true_model.solve(problem, [VelocityLimit(1e3), rms], 0.0, 0.1)
    assert exc.value.conflicts == (rms.name,)


def test_solve_checked_reports_what_moved_the_design():
    tr = _traj()
    problem = DesignProblem(normalised(as_tasks(tr)), ACT, 1, None, [1.0], "sum")
    x0, v0, table0, e0, m0 = true_model.solve_checked(problem, [], 0.0, 0.1)
    at0 = ref(tr, ACT, x0)
    assert table0 == {} and e0 == pytest.approx(at0["e8"][0], rel=1e-9) and m0 == pytest.approx(at0["mag"][0],
                                                                                                  rel=1e-9)
    lo = float(np.min(ref(tr, ACT, np.linspace(0.0, 0.1, 2001))["v"]))
    con = VelocityLimit(0.5 * (lo + at0["v"][0]))
    report = {}
    x, value, table, e8, mag = true_model.solve_checked(problem, [con, TorqueLimit(1e3)], 0.0, 0.1, report)
    at = ref(tr, ACT, x)
    assert report == {"moved_by": (con.name,)}
    assert table[con.name] == (pytest.approx(at["v"][0], rel=1e-9), con.bound) and at["v"][0] <= con.bound * (1 + 1e-9)
    assert value == pytest.approx(at["e8"][0], rel=1e-9) and e8 == pytest.approx(at["e8"][0], rel=1e-9)
    assert mag == pytest.approx(at["mag"][0], rel=1e-9)
    report = {}
    true_model.solve_checked(problem, [TorqueLimit(1e3), RmsCurrentLimit(1e3)], 0.0, 0.1, report)
    assert report == {"moved_by": ()}
    # an RMS limit only (quadratic): solved in one go, nothing moved it in the per-sample sense
    i0 = at0["i_rms"][0]
    report = {}
    x, *_ = true_model.solve_checked(problem, [RmsCurrentLimit(0.99 * i0)], 0.0, 0.1, report)
    assert report == {"moved_by": ()} and ref(tr, ACT, x)["i_rms"][0] <= 0.99 * i0 * (1 + 1e-9)
    assert x != pytest.approx(x0, rel=1e-6)


def test_elongation_limit_of_a_zero_torque_scenario_forbids_nothing():
    tr = _traj(tau=np.zeros(10))
    problem = DesignProblem(normalised(as_tasks(tr)), ACT, 1, None, [1.0], "sum")
    x, value = true_model.solve(problem, [ElongationLimit(1e-6)], 0.0, 0.1)
    x0, value0 = true_model.solve(problem, [], 0.0, 0.1)
    assert (x, value) == (x0, value0)
    _solve_and_check([tr], None, [1.0], ACT, [ElongationLimit(1e-6)])
    # with a binding velocity limit after it: the limits' forbidden ends are concatenated in turn
    v = ref(tr, ACT, np.linspace(0.0, 0.1, 2001))["v"]
    vel = VelocityLimit(0.5 * (float(np.min(v)) + float(ref(tr, ACT, x0)["v"][0])))
    assert vel.bound < ref(tr, ACT, x0)["v"][0]
    x, _, _, _ = _solve_and_check([tr], None, [1.0], ACT, [ElongationLimit(1e-6), vel])
    assert x != pytest.approx(x0, rel=1e-6)


@pytest.mark.parametrize("scale", [1.0, 0.9])
@pytest.mark.parametrize("act", [ACT, LOADED.replace(coulomb_nm=0.2)], ids=["table I", "c_l"])
def test_forbidden_sets_against_point_membership(act, scale):
    """``_forbidden`` with ``feasible_set``: a probe compliance is in the set exactly where the limit, evaluated
    sample by sample with the Coulomb sign (0 inside a sample's standstill window), is met. Probes: a grid, every
    window's centre z_i/s and points half way to its ends, at bounds spread over the limit's range."""
    from seadesign.design.intervals import feasible_set, in_set

    tr = _traj()
    problem = DesignProblem(normalised(as_tasks(tr)), act, 1, None, [scale], "sum")
    blk = true_model._Block(problem.scenarios[0])
    i = TD != 0
    z, half = QD[i] / (scale * TD[i]), 1.2e-9 / np.abs(scale * TD[i])
    probes = np.unique(np.concatenate((np.linspace(-0.2, 0.2, 4001), z, z - 0.5 * half, z + 0.5 * half)))
    at = ref(tr, act, scale * probes)
    values = {"v": at["v"], "t": at["t"], "i": at["i"], "u": at["u"],
              "elong": scale * np.abs(probes) * 12.0}
    cons = {"v": VelocityLimit, "t": TorqueLimit, "i": CurrentLimit, "u": VoltageLimit, "elong": ElongationLimit}
    changed = 0
    for key, make in cons.items():
        for q in (0.05, 0.3, 0.6, 0.9):
            bound = float(np.quantile(values[key], q)) * (1 + 1e-7)
            con = make(bound)
            lo, hi = true_model._forbidden(blk, con)
            set_lo, set_hi = feasible_set(lo, hi, -0.2, 0.2)
            want = values[key] <= bound
            assert np.array_equal(in_set(probes, set_lo, set_hi), want), (key, q)
            changed += int(want.any() and not want.all())
    assert changed == 20
    # a load torque of 200 N·m at sample 0 sets the peak motor torque near z_0: inside its window the Coulomb term
    # is off, just below the window it adds to |τ_m|, just above it takes off
    big = _traj(tau=np.where(np.arange(10) == 0, 200.0, TAU))
    blk = true_model._Block(DesignProblem(normalised(as_tasks(big)), act, 1, None, [scale], "sum").scenarios[0])
    z0, h0 = z[0], half[0]
    near = z0 + h0 * np.array([-3.0, -1.5, -0.9, -0.5, 0.0, 0.5, 0.9, 1.5, 3.0])
    t_near = ref(big, act, scale * near)["t"]
    for bound in (t_near[4] * (1 + 1e-9), 0.5 * (t_near[0] + t_near[4]), 0.5 * (t_near[-1] + t_near[4])):
        for make, f in ((TorqueLimit, 1.0), (CurrentLimit, 1.0 / ACT.torque_constant_nm_per_a)):
            set_lo, set_hi = feasible_set(*true_model._forbidden(blk, make(bound * f)), -0.2, 0.2)
            assert np.array_equal(in_set(near, set_lo, set_hi), t_near * f <= bound * f), (bound, make)
    # a bound equal to the peak torque at the window's centre: inside the window (sign 0) it is met on one side of the
    # centre only (the torque's slope in α), so the window itself is cut
    # (and, with sample 0's velocity and torque rate negated, z_0 the same, on the other side)
    within = z0 + h0 * np.array([-0.9, -0.7, -0.5, -0.3, -0.1, 0.1, 0.3, 0.5, 0.7, 0.9])
    flip = _traj(qd=np.where(np.arange(10) == 0, -0.8, QD), td=np.where(np.arange(10) == 0, -20.0, TD),
                 tau=np.where(np.arange(10) == 0, 200.0, TAU), tdd=np.where(np.arange(10) == 0, -3000.0, TDD))
    sides = []
    for tr_cut in (big, flip):
        b_cut = true_model._Block(DesignProblem(normalised(as_tasks(tr_cut)), act, 1, None, [scale],
                                                "sum").scenarios[0])
        t_within = ref(tr_cut, act, scale * within)["t"]
        bound = float(ref(tr_cut, act, scale * np.array([z0]))["t"][0])
        assert 0 < np.sum(t_within <= bound) < within.size
        set_lo, set_hi = feasible_set(*true_model._forbidden(b_cut, TorqueLimit(bound)), -0.2, 0.2)
        assert np.array_equal(in_set(within, set_lo, set_hi), t_within <= bound)
        sides.append(bool(t_within[0] <= bound))
    assert sides[0] != sides[1]  # one cut keeps the window's lower part, the other its upper part
    inside = t_near[2:7] <= t_near[4] * (1 + 1e-9)
    assert inside.all() and (t_near[0] > t_near[4] * (1 + 1e-6) or t_near[-1] > t_near[4] * (1 + 1e-6))


def test_solve_with_the_inductive_voltage_against_a_grid():
    tr = _sinusoid()
    w, L = 2 * np.pi * 2.0, 2e-3
    problem = DesignProblem(normalised(as_tasks(tr)), ACT, 1, None, [1.0], "sum")
    grid = np.linspace(0.0, 0.03, 6001)
    x0, _ = true_model.solve(problem, [], 0.0, 0.03)
    u0 = float(np.max(np.abs(_inductive_volt(tr, ACT, x0, L, w))))
    u_grid = np.max(np.abs(_inductive_volt(tr, ACT, grid, L, w)), axis=0)
    bound = 0.5 * (u0 + float(np.min(u_grid)))
    assert bound < u0
    con = InductiveVoltageLimit(bound, inductance_h=L)
    x, value = true_model.solve(problem, [con], 0.0, 0.03)
    at = ref(tr, ACT, x)
    assert float(np.max(np.abs(_inductive_volt(tr, ACT, x, L, w)))) <= bound * (1 + 1e-9)
    assert abs(value - at["e8"][0]) <= 1e-9 * at["mag"][0]
    e_grid = ref(tr, ACT, grid)["e8"]
    assert value <= np.min(e_grid[u_grid <= bound]) + 1e-9 * at["mag"][0]
    with pytest.raises(TypeError, match="^PowerBound$"):
        from seadesign.design.constraints import PowerBound

        true_model._Block(problem.scenarios[0]).peak_channel(PowerBound(1.0))


def test_windows_states_and_bounds_edge_cases():
    """The windows' states (ends below x plus the entering ends at x), a sample without a torque rate resting within
    the threshold (sign 0 below every window), one-point and unbounded compliance ranges."""
    tr = _traj()
    for scale in (1.0, 0.8):
        win = true_model._windows(tr, ACT, scale)
        assert true_model._windows(tr, ACT.replace(gear_ratio=7.0), scale) is win  # the band θ/r does not depend on r
        i = TD != 0
        z, half = QD[i] / (scale * TD[i]), 1.2e-9 / np.abs(scale * TD[i])
        enter, leave = z - half, z + half
        ends = np.sort(np.concatenate((enter, leave)))
        assert np.array_equal(win.pos, ends)
        probe = np.concatenate((ends, 0.5 * (ends[1:] + ends[:-1]), [ends[0] - 1, ends[-1] + 1]))
        want = [np.sum(ends < x) + np.sum(enter == x) for x in probe]
        assert np.array_equal(win.state_of_point(probe), want)
        assert win.below.tolist() == np.sign(TD[i]).tolist()
        assert win.still_sign.tolist() == [1.0, -1.0, 0.0]
        assert win.inside is win.inside and win.sums(tr) is win.sums(tr)
    # q̇_l = 1e-10 at sample 8 (no torque rate): within θ/r = 1.2e-9, at rest at every compliance
    rest = _traj(qd=np.where(np.arange(10) == 8, 1e-10, QD))
    assert true_model._windows(rest, ACT, 1.0).still_sign.tolist() == [1.0, -1.0, 0.0]
    _solve_and_check([rest], None, [1.0], ACT, [])
    _solve_and_check([rest], None, [1.0], LOADED, [TorqueLimit(0.99 * float(ref(rest, LOADED, 0.0)["t"][0]))])
    moving = _traj(qd=np.where(np.arange(10) == 8, 1e-8, QD))  # above θ/r: moving, sign +1
    assert true_model._windows(moving, ACT, 1.0).still_sign.tolist() == [1.0, -1.0, 1.0]
    _solve_and_check([moving], None, [1.0], ACT, [])
    problem = DesignProblem(normalised(as_tasks(tr)), ACT, 1, None, [1.0], "sum")
    x, value = true_model.solve(problem, [], 0.02, 0.02)
    assert x == 0.02 and value == pytest.approx(ref(tr, ACT, 0.02)["e8"][0], rel=1e-9)
    x, value = true_model.solve(problem, [VelocityLimit(1e3)], 0.02, 0.02)
    assert x == 0.02
    x, value = true_model.solve(problem, [], 0.0, None)  # unbounded above: the grid on [0, 0.5] holds the optimum
    _solve_and_check([tr], None, [1.0], ACT, [], 0.0, 0.5)
    assert x == pytest.approx(true_model.solve(problem, [], 0.0, 0.5)[0], rel=1e-12)


@pytest.mark.parametrize("tdd5", [40.0, 0.0], ids=["tau_dd", "constant"])
def test_forbidden_sets_of_a_dominant_sample_without_a_torque_rate(tdd5):
    """A load torque of 200 N·m at sample 5 (no torque rate, sign fixed +): its motor torque sets the peak; with
    τ̈_l = 0 there too it is constant in α, and a bound below it forbids every compliance."""
    from seadesign.design.intervals import feasible_set, in_set

    tr = _traj(tau=np.where(np.arange(10) == 5, 200.0, TAU), tdd=np.where(np.arange(10) == 5, tdd5, TDD))
    for act in (ACT, LOADED):
        blk = true_model._Block(DesignProblem(normalised(as_tasks(tr)), act, 1, None, [1.0], "sum").scenarios[0])
        probes = np.linspace(-0.2, 0.2, 2001)
        t = ref(tr, act, probes)["t"]
        for q in (0.0, 0.3, 0.7, 1.0):
            for bound in (float(np.quantile(t, q)) * (1 + 1e-7), float(np.quantile(t, q)) * (1 - 1e-7)):
                set_lo, set_hi = feasible_set(*true_model._forbidden(blk, TorqueLimit(bound)), -0.2, 0.2)
                assert np.array_equal(in_set(probes, set_lo, set_hi), t <= bound), (q, bound)
        if tdd5 == 0.0:  # constant: one value everywhere, allowed or forbidden as a whole
            problem = DesignProblem(normalised(as_tasks(tr)), act, 1, None, [1.0], "sum")
            with pytest.raises(InfeasibleDesignError) as exc:
                true_model.solve(problem, [TorqueLimit(float(np.min(t)) * (1 - 1e-7))], 0.0, 0.1)
            assert exc.value.conflicts == ("max_torque_nm",)


def test_band_edge_and_upper_bound_in_solve_checked():
    """A sample without a torque rate at exactly the band θ/r rests (|q̇_m| <= θ, closed); the upper compliance bound
    is passed to both solves of ``solve_checked``; a limit met with equality at the free optimum did not move it."""
    from seadesign.model import standstill_threshold_rad_per_s

    band = standstill_threshold_rad_per_s(_traj(), ACT) / ACT.gear_ratio
    edge = _traj(qd=np.where(np.arange(10) == 8, band, QD))
    assert true_model._windows(edge, ACT, 1.0).still_sign.tolist() == [1.0, -1.0, 0.0]
    tr = _traj()
    problem = DesignProblem(normalised(as_tasks(tr)), ACT, 1, None, [1.0], "sum")
    x0 = true_model.solve_checked(problem, [], 0.0, 0.1)[0]
    assert x0 > 0.02
    x1 = true_model.solve_checked(problem, [], 0.0, 0.01)[0]
    assert x1 == pytest.approx(0.01, rel=1e-11)
    x = true_model.solve_checked(problem, [RmsCurrentLimit(1e3)], 0.0, 0.01)[0]
    assert x == pytest.approx(0.01, rel=1e-11)
    # the peak velocity falls from 60 rad/s at α = 0 to about 21 at α ≈ 0.042 and rises again; eq. 8 is least near
    # α ≈ 0.035, where it is about 24: a bound of 22 allows only α ≈ [0.039, 0.046], above an upper bound of 0.037
    g = np.linspace(0.0, 0.1, 10001)
    v = ref(tr, ACT, g)["v"]
    vel = VelocityLimit(22.0)
    assert np.min(g[v <= 22.0]) > 0.038 and np.max(g[v <= 22.0]) < 0.047 and ref(tr, ACT, x0)["v"][0] > 23.0
    with pytest.raises(InfeasibleDesignError):
        true_model.solve_checked(problem, [vel], 0.0, 0.037)
    report = {}
    x, *_ = true_model.solve_checked(problem, [vel], 0.0, 0.1, report)
    assert report["moved_by"] == (vel.name,) and 0.038 < x < 0.047
    assert ref(tr, ACT, x)["v"][0] <= vel.bound * (1 + 1e-9)
    t0 = true_model.limits_with_friction(problem.tasks, ACT, [TorqueLimit(1e3)], x0)["max_torque_nm"][0]
    report = {}
    true_model.solve_checked(problem, [TorqueLimit(t0), vel], 0.0, 0.1, report)
    assert report["moved_by"] == (vel.name,)  # the torque limit holds with equality there: it did not move it


def test_solve_merged_states_of_two_tasks(monkeypatch):
    """The state ``solve`` hands the kernel for several scenarios: ends below x plus the entering ends at x, counted
    from the two tasks' windows by hand (the kernel is wrapped to see its arguments)."""
    seen = []
    kernel = true_model.minimize_pieces

    def spy(pos, state_of_point, *args):
        seen.append((pos, state_of_point))
        return kernel(pos, state_of_point, *args)

    monkeypatch.setattr(true_model, "minimize_pieces", spy)
    trs = [_traj(), _traj(**TR2)]
    _solve_and_check(trs, [3.0, 1.0], [1.0], ACT, [])
    pos, sop = seen[-1]
    enter = np.concatenate([t.velocity_rad_per_s[t.torque_rate_nm_per_s != 0] / t.torque_rate_nm_per_s[
        t.torque_rate_nm_per_s != 0] - 1.2e-9 * (1.3 if k else 1.0) / np.abs(t.torque_rate_nm_per_s[
            t.torque_rate_nm_per_s != 0]) for k, t in enumerate(trs)])
    leave = 2 * np.concatenate([t.velocity_rad_per_s[t.torque_rate_nm_per_s != 0] / t.torque_rate_nm_per_s[
        t.torque_rate_nm_per_s != 0] for t in trs]) - enter
    ends = np.sort(np.concatenate((enter, leave)))
    assert np.allclose(pos, ends, rtol=1e-15, atol=0) and pos.size == 28
    probe = np.concatenate((pos, 0.5 * (pos[1:] + pos[:-1])))
    want = [np.sum(pos < x) + np.sum(np.isclose(enter, x, rtol=1e-15, atol=0)) for x in probe]
    assert max(want[:28]) > 0 and want[28:] == [k + 1 for k in range(27)]
    assert np.array_equal(sop(probe), want)
