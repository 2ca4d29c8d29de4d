"""The design atlas (Chapter 6) against an independent computation on the same files.

The reference below does not use seadesign's loader, model, energy or solvers: it reads the CSV
with the csv module, types Table I from the paper, writes eq. 9 and the three limits as printed
in the paper, and minimises by brute force over a fine compliance grid (and the same gear-ratio
list). The thermal check is integrated independently with scipy's ODE solver.
"""

import csv
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import seadesign as sd
from seadesign import atlas, data

# Table I, typed from the paper (not from seadesign.parameters)
KT, RM, IM, BM, MU = 0.14, 0.279, 1.2e-4, 3.61e-3, 0.036
VMAX = 2455 * 2 * math.pi / 60  # rad/s
VS = 36.0  # V
ELONG = math.radians(15)
RWH, RHA, CWA, CHA, ACU = 1.1, 3.5, 36.0, 104.0, 0.00393
GRID = np.linspace(0.0, 0.02, 40001)  # compliances [rad/(N·m)], step 0.5 µrad/(N·m)
STEP = GRID[1] - GRID[0]
RATIOS = np.geomspace(5, 150, 60)


def read(name, joint, mass=70.0):
    with open(data.gait_dir() / f"{name}.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    col = lambda s: np.array([float(r[f"{joint}_{s}"]) for r in rows])  # noqa: E731
    t = col("time")
    return dict(dt=(t[-1] - t[0]) / (t.size - 1), q=col("position"), dq=col("velocity"), ddq=col("acceleration"),
                tau=mass * col("torque"), dtau=mass * col("torqueFirstDerivative"),
                ddtau=mass * col("torqueSecondDerivative"))


def brute(g, r, alphas=GRID):
    """Eq. 9 energy, peak motor velocity, elongation and eq. 5 voltage (friction neglected) on a grid."""
    a = alphas[None, :]
    km2 = KT**2 / RM
    x = g["dq"][:, None] - g["dtau"][:, None] * a  # q̇m / r
    tau_m = IM * r * (g["ddq"][:, None] - g["ddtau"][:, None] * a) + BM * r * x - g["tau"][:, None] / r
    e = g["dt"] * np.sum(tau_m**2 / km2 + MU**2 / km2 - (g["tau"] * g["dq"])[:, None]
                         + (MU * r + 2 * BM * MU * r / km2) * np.abs(x) + BM * r**2 * x**2, axis=0)
    vel = np.max(np.abs(r * x), axis=0)
    elong = np.max(np.abs(g["tau"][:, None] * a), axis=0)
    volt = np.max(np.abs(RM * tau_m / KT + KT * r * x), axis=0)
    return e, {"velocity": vel <= VMAX, "elongation": elong <= ELONG, "voltage": volt <= VS}, vel


def brute_true(g, r, alphas=GRID):
    """Eq. 8 with eq. 1's Coulomb sign kept, and the three limits with friction kept, on a grid."""
    a = alphas[None, :]
    km2 = KT**2 / RM
    x = g["dq"][:, None] - g["dtau"][:, None] * a  # q̇m / r
    tau_m = IM * r * (g["ddq"][:, None] - g["ddtau"][:, None] * a) + BM * r * x + MU * np.sign(x) - g["tau"][:, None] / r
    e = g["dt"] * np.sum(tau_m**2 / km2 + tau_m * r * x, axis=0)
    vel = np.max(np.abs(r * x), axis=0)
    elong = np.max(np.abs(g["tau"][:, None] * a), axis=0)
    volt = np.max(np.abs(RM * tau_m / KT + KT * r * x), axis=0)
    tol = 1 + 1e-9  # a limit met with equality at the optimum, to round-off
    return e, {"velocity": vel <= VMAX * tol, "elongation": elong <= ELONG * tol, "voltage": volt <= VS * tol}, vel


@pytest.fixture(scope="module")
def the_atlas():
    """The atlas on the paper's stand-in (eq. 9, limits with friction neglected)."""
    loads = atlas.load_tasks(body_mass_kg=70.0, derivatives="published")  # the reference reads those columns
    return atlas.design_atlas(loads, sd.ActuatorParams.table_i(), atlas.paper_limits(), sd.ThermalParams.table_i(),
                              RATIOS, model="convex")


@pytest.fixture(scope="module")
def true_atlas():
    """The atlas on the true model (the default)."""
    loads = atlas.load_tasks(body_mass_kg=70.0, derivatives="published")  # the reference reads those columns
    return atlas.design_atlas(loads, sd.ActuatorParams.table_i(), atlas.paper_limits(), sd.ThermalParams.table_i(),
                              RATIOS)


def test_true_atlas_matches_brute_force_eq8_with_friction_kept_limits(true_atlas):
    assert len(true_atlas) == 20 and set(true_atlas.model) == {"true"}
    designs = 0
    for _, row in true_atlas.iterrows():
        if not np.isfinite(row.gear_ratio):
            continue
        g = read(row["name"], row.joint)
        e, ok, vel = brute_true(g, row.gear_ratio)
        assert row.unconstrained_j <= e.min() + 1e-9 * abs(e.min())  # exact: never above the grid's best
        assert row.rigid_j == pytest.approx(e[0], rel=1e-9)
        feasible = ok["velocity"] & ok["elongation"] & ok["voltage"]
        assert bool(row.feasible) == bool(feasible.any()), (row["name"], row.joint, row.gear_ratio)
        if row.feasible:
            designs += 1
            a = 1e-3 * row.compliance_mrad_per_nm
            e_at, ok_at, v = brute_true(g, row.gear_ratio, np.array([a]))
            assert row.energy_j == pytest.approx(e_at[0], rel=1e-7) and row.energy_j == row.energy_exact_j
            assert all(o[0] for o in ok_at.values()), (row["name"], row.joint)  # meets every limit with friction
            assert row.energy_j <= e[feasible].min() + 1e-9 * abs(e[feasible].min())  # at least the grid's best
            assert row.feasible_stand_in
    assert designs >= 8  # the comparison ran on designs, not only on refusals


def test_atlas_matches_brute_force_at_every_cell(the_atlas):
    assert len(the_atlas) == 20
    finite = the_atlas[np.isfinite(the_atlas.gear_ratio)]
    assert finite.feasible.any() and not finite.feasible.all()  # both branches below run
    for _, row in the_atlas.iterrows():
        if not np.isfinite(row.gear_ratio):
            continue
        g = read(row["name"], row.joint)
        e, ok, vel = brute(g, row.gear_ratio)
        # unconstrained optimum and rigid energy
        assert 1e-3 * row.unconstrained_mrad_per_nm == pytest.approx(GRID[np.argmin(e)], abs=STEP)
        assert row.unconstrained_j == pytest.approx(e.min(), rel=1e-6, abs=1e-6)
        assert row.rigid_j == pytest.approx(e[0], rel=1e-9)
        feasible = ok["velocity"] & ok["elongation"] & ok["voltage"]
        assert bool(row.feasible_stand_in) == bool(feasible.any()), (row["name"], row.joint, row.gear_ratio)
        if row.feasible_stand_in:
            # and the stand-in's design is called feasible only if it meets every limit with friction kept
            _, ok_f, _ = brute_true(g, row.gear_ratio, np.array([1e-3 * row.compliance_mrad_per_nm]))
            assert bool(row.feasible) == all(o[0] for o in ok_f.values()), (row["name"], row.joint)
            k = np.flatnonzero(feasible)[np.argmin(e[feasible])]
            assert 1e-3 * row.compliance_mrad_per_nm == pytest.approx(GRID[k], abs=STEP)
            e_at, ok_at, v = brute(g, row.gear_ratio, np.array([1e-3 * row.compliance_mrad_per_nm * (1 - 1e-9)]))
            assert row.energy_j == pytest.approx(e_at[0], rel=1e-7)  # same eq. 9, independently written
            assert all(o[0] for o in ok_at.values())  # and the atlas's spring meets every limit
            assert row.energy_j <= e[k] + 1e-9 * abs(e[k])  # the exact solver is at least as good as the grid
            assert row.saving_pct == pytest.approx(100 * (e[0] - row.energy_j) / abs(e[0]), rel=1e-9, abs=1e-9)
            # the atlas's peak velocity includes nothing the reference omits (eq. 7)
            assert row.peak_velocity_rad_per_s == pytest.approx(v[0], rel=1e-9)
        else:
            # the binding constraints named by InfeasibleDesignError leave no compliance on the grid
            named = row.conflicts.split(" + ")
            assert named and all(n in ok for n in named)
            both = np.logical_and.reduce([ok[n] for n in named])
            assert not both.any(), (row["name"], row.joint, named)


@pytest.mark.slow
def test_best_gear_ratio_matches_brute_force(true_atlas):
    coarse = np.linspace(0.0, 0.02, 2001)
    for _, row in true_atlas[true_atlas.ratio == "best"].iterrows():
        if not np.isfinite(row.gear_ratio):
            continue
        g = read(row["name"], row.joint)
        best = math.inf
        for r in RATIOS:  # eq. 8 and the limits with friction kept, over the (r, α) grid
            e, ok, _ = brute_true(g, r, coarse)
            f = ok["velocity"] & ok["elongation"] & ok["voltage"]
            if f.any():
                best = min(best, e[f].min())
        # the grid's best (r, α) pair is no better than the atlas's, and the atlas's pair is feasible
        assert row.energy_j <= best + 1e-6 * abs(best) + 1e-9
        e, ok, _ = brute_true(g, row.gear_ratio, np.array([1e-3 * row.compliance_mrad_per_nm]))
        assert ok["velocity"][0] and ok["elongation"][0] and ok["voltage"][0]
        assert row.window_min <= row.gear_ratio <= row.window_max


def _winding_after(i_rms, duration_s, ta=25.0):
    def f(_, x):
        p = i_rms**2 * RM * (1 + ACU * x[0])
        return [(p - (x[0] - x[1]) / RWH) / CWA, ((x[0] - x[1]) / RWH - x[1] / RHA) / CHA]

    sol = solve_ivp(f, (0, duration_s), [0.0, 0.0], rtol=1e-10, atol=1e-10)
    return ta + sol.y[0, -1]


def test_hour_temperature_matches_an_independent_ode_and_the_full_trace(the_atlas):
    act, th = sd.ActuatorParams.table_i(), sd.ThermalParams.table_i()
    row = the_atlas[(the_atlas["name"] == "walk_Winter") & (the_atlas.joint == "ankle") & (the_atlas.ratio == "paper")]
    row = row.iloc[0]
    g = read("walk_Winter", "ankle")
    a = 1e-3 * row.compliance_mrad_per_nm
    r = act.gear_ratio
    x = g["dq"] - g["dtau"] * a
    tau_m = IM * r * (g["ddq"] - g["ddtau"] * a) + BM * r * x + MU * np.sign(x) - g["tau"] / r
    i_rms = float(np.sqrt(np.mean((tau_m / KT) ** 2)))
    assert row.winding_temperature_c == pytest.approx(_winding_after(i_rms, 3600.0), abs=0.05)
    # the RMS shortcut against the cycle-by-cycle current over 10 minutes
    tr = data.gait("walk_Winter", "ankle", derivatives="published")
    cycles = int(600 / tr.duration_s)
    rep = tr.repeated(cycles)
    trace = sd.thermal.winding_temperature(rep.time_s, np.tile(tau_m / KT, cycles), act, th)
    short = atlas.hour_temperature_c(tr, act, a, th, duration_s=rep.time_s[-1])
    assert short == pytest.approx(trace.winding_c[-1], abs=0.1)


@pytest.mark.parametrize("model", ["convex", "true"])
def test_activity_mix_is_the_brute_force_weighted_optimum(model):
    names = ["walk_Winter", "stairAscent_Riener", "sitToStand_Roebroeck"]
    w = {"walk_Winter": 0.6, "stairAscent_Riener": 0.3, "sitToStand_Roebroeck": 0.1}
    act = sd.ActuatorParams.table_i().replace(gear_ratio=20.0)
    res = atlas.activity_mix({n: data.gait(n, "knee", derivatives="published") for n in names}, w, act, atlas.paper_limits(), model=model)
    brute = globals()["brute_true" if model == "true" else "brute"]  # eq. 8 with friction-kept limits, or eq. 9
    total = np.zeros(GRID.size)
    feasible = np.ones(GRID.size, dtype=bool)
    for n in names:
        e, ok, _ = brute(read(n, "knee"), 20.0)
        total += w[n] * e
        feasible &= ok["velocity"] & ok["elongation"] & ok["voltage"]
    k = np.flatnonzero(feasible)[np.argmin(total[feasible])]
    assert res["design"].compliance_rad_per_nm == pytest.approx(GRID[k], abs=STEP)
    e_mix = sum(w[n] * brute(read(n, "knee"), 20.0, np.array([res["design"].compliance_rad_per_nm]))[0][0] for n in names)
    assert e_mix <= total[k] + 1e-9 * abs(total[k])  # the exact design is at least as good as the grid's best
    costs = res["costs"].set_index("activity")
    assert (costs.extra_j >= -1e-9).all()  # the compromise never beats an activity's own optimum
    for n in names:  # cross-feasibility agrees with the reference's constraint check
        a = costs.loc[n, "own_mrad_per_nm"] * 1e-3
        for m in names:
            _, ok, _ = brute(read(m, "knee"), 20.0, np.array([a]))
            assert (res["cross"].loc[f"{n} only", m] == "ok") == bool(ok["velocity"][0] and ok["elongation"][0]
                                                                       and ok["voltage"][0])


def _per_kg(name, joint):
    """A trajectory per kg of body mass, as variation_study takes (the 1 kg is intended, not a unit slip)."""
    import warnings

    from seadesign.plausibility import PlausibilityWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)
        return data.gait(name, joint, 1.0, derivatives="published")


def test_robust_design_holds_at_every_vertex_independently():
    act = sd.ActuatorParams.table_i().replace(gear_ratio=20.0)
    res = atlas.variation_study(_per_kg("walk_Winter", "knee"), act, atlas.paper_limits(), 70.0,
                                draws=2000, seed=3)
    a = res["robust"].compliance_rad_per_nm
    g1 = read("walk_Winter", "knee", 1.0)
    for mass in (50.0, 110.0):
        for s in (0.85, 1.15):
            for ks in (0.9, 1.1):
                g = {k: v * mass if k.endswith("tau") else v for k, v in g1.items()}
                g = dict(g, dq=g["dq"] / s, ddq=g["ddq"] / s**2, dtau=g["dtau"] / s, ddtau=g["ddtau"] / s**2,
                         dt=g["dt"] * s)
                _, ok, _ = brute(g, 20.0, np.array([a * ks]))
                assert ok["velocity"][0] and ok["elongation"][0]
    t = res["table"].set_index("design")
    assert t.loc["robust", "elongation_violation_pct"] <= t.loc["nominal", "elongation_violation_pct"]


def test_derivative_comparison_explains_walking_knee():
    act = sd.ActuatorParams.table_i()
    keys = [("walk_Winter", "knee"), ("stairAscent_Riener", "knee")]
    pub = atlas.load_tasks(["walk_Winter", "stairAscent_Riener"], ["knee"], derivatives="published")
    spec = atlas.load_tasks(["walk_Winter", "stairAscent_Riener"], ["knee"], derivatives="spectral")
    t = atlas.derivative_comparison(pub, spec, act).set_index(["name", "joint"])
    w = t.loc[keys[0]]
    assert -35 < w.difference_pct < -20  # the "about 28 % below"
    assert w.torque_gap_pct > 1 and "open cycle" in w.reason
    assert "closed cycle" in t.loc[keys[1]].reason
    with pytest.raises(ValueError, match="same tasks"):
        atlas.derivative_comparison(pub, {keys[0]: spec[keys[0]]}, act)


def test_nonlinear_never_worse_and_bad_inputs_are_refused():
    act = sd.ActuatorParams.table_i()
    g = atlas.nonlinear_gain(data.gait("walk_Winter", "ankle"), act, atlas.paper_limits(), segments=6)
    assert g["saving_j"] >= -1e-6
    with pytest.raises(ValueError, match="weights must name the same activities"):
        atlas.activity_mix({"a": data.gait("walk_Winter")}, {"b": 1.0}, act, {})
    with pytest.raises(ValueError, match="body_mass_range_kg must be increasing"):
        atlas.variation_study(_per_kg("walk_Winter", "knee"), act, {}, body_mass_range_kg=(110, 50))
    with pytest.raises(ValueError, match="max_elongation_deg must be positive"):
        atlas.paper_limits(-1)
    with pytest.raises(ValueError, match="unknown gait trajectory 'jog'"):
        atlas.load_tasks(["jog"])
