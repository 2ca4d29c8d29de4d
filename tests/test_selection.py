"""Co-selection over motor x gearbox pairs, held to a second implementation of eq. 9 and its limits on compliance grids."""

import math

import numpy as np
import pytest

from seadesign.catalogue import load_catalogue
from seadesign.data import gait
from seadesign.design import design_spring
from seadesign.design.problem import Task
from seadesign.selection import drive_actuator, drive_limits, pareto_mask, select_drives

BODY_KG, BELT = 20.0, 5.44  # a light user and a belt stage: hundreds of feasible pairs, and every pruning stage used
TASKS = [Task(gait("walk_Winter", "ankle", BODY_KG), 0.7, name="walk"),
         Task(gait("stairAscent_Riener", "ankle", BODY_KG), 0.3, name="stairs")]
STAGE = dict(output_ratio=BELT, output_efficiency=0.95)
ELONG = 0.3


@pytest.fixture(scope="module")
def cat():
    return load_catalogue()


@pytest.fixture(scope="module")
def sel(cat):
    return select_drives(TASKS, cat, progress=False, top=6, max_elongation_rad=ELONG, coulomb_friction_nm=0.002,
                         **STAGE)


def _pair(cat, motor, gearbox, coulomb=0.002):
    """The pair's constants read from the records directly (not through pair_arrays)."""
    m, g = cat.motors[motor], cat.gearboxes[gearbox]
    b = m.viscous_nm_s_per_rad if math.isfinite(m.viscous_nm_s_per_rad) else m.torque_constant_nm_per_a * \
        m.no_load_current_a / m.no_load_speed_rad_per_s
    mu = (m.coulomb_friction_nm if math.isfinite(m.coulomb_friction_nm) else 0.0) + coulomb
    speed = m.max_speed_rad_per_s if math.isfinite(m.max_speed_rad_per_s) else m.no_load_speed_rad_per_s
    return dict(r=g.ratio * BELT, eta=g.efficiency * 0.95, J=m.rotor_inertia_kg_m2 + g.input_inertia_kg_m2, b=b, mu=mu,
                kt=m.torque_constant_nm_per_a, R=m.model_resistance_ohm, V=m.nominal_voltage_v, w=speed,
                I=m.continuous_current_a)


def _reference(p, alphas):
    """Eq. 9 (weighted mean over the tasks) and feasibility on a grid of compliances, written from the paper.

    Per sample, with q̇_m = r(q̇_l - α τ̇_l), q̈_m = r(q̈_l - α τ̈_l), τ_0 = J q̈_m + b q̇_m - τ_l/(rη) and
    k_m² = k_t²/R: eq. 9's summand τ_0²/k_m² + μ²/k_m² + μ(1 + 2b/k_m²)|q̇_m| + b q̇_m² - τ_l q̇_l/η; limits
    |q̇_m| <= ω_max, |R τ_0/k_t + k_t q̇_m| <= V, RMS(τ_0/k_t) <= I on each task, |α| max|τ_l| <= elongation.
    """
    a = np.asarray(alphas)[:, None]
    km2 = p["kt"] ** 2 / p["R"]
    energy, ok = np.zeros(a.shape[0]), np.ones(a.shape[0], dtype=bool)
    for t in TASKS:
        tr = t.trajectory
        qd, qdd, tau = tr.velocity_rad_per_s, tr.acceleration_rad_per_s2, tr.torque_nm
        td, tdd = tr.torque_rate_nm_per_s, tr.torque_accel_nm_per_s2
        vm = p["r"] * (qd - a * td)
        am = p["r"] * (qdd - a * tdd)
        t0 = p["J"] * am + p["b"] * vm - tau / (p["r"] * p["eta"])
        e = (t0 ** 2 / km2 + p["mu"] ** 2 / km2 + p["mu"] * (1 + 2 * p["b"] / km2) * np.abs(vm) + p["b"] * vm ** 2
             - tau * qd / p["eta"])
        energy += t.weight * tr.dt_s * e.sum(axis=1)
        ok &= np.abs(vm).max(axis=1) <= p["w"] * (1 + 1e-9)
        ok &= np.abs(p["R"] * t0 / p["kt"] + p["kt"] * vm).max(axis=1) <= p["V"] * (1 + 1e-9)
        ok &= np.sqrt(np.mean((t0 / p["kt"]) ** 2, axis=1)) <= p["I"] * (1 + 1e-9)
        ok &= np.abs(a[:, 0]) * np.abs(tau).max() <= ELONG * (1 + 1e-9)
    return energy / sum(t.weight for t in TASKS), ok


def test_counts_add_up(sel):
    c = sel.counts
    assert c["pairs_listed"] == 84789 and c["pairs_loaded"] == 83530 == c["pairs_searched"]
    stages = ("no_efficiency", "gearbox continuous torque < RMS load torque",
              "gearbox intermittent torque < peak load torque", "pruned_by_bounds", "infeasible_peak_limits", "feasible")
    assert sum(c[s] for s in stages) == c["pairs_searched"]
    assert c["pruned_by_bounds"] > 0 and c["infeasible_peak_limits"] > 0 and c["feasible"] > 100
    t = sel.table
    assert int(t["feasible"].sum()) == c["feasible"] and (t.loc[~t["feasible"], "reason"] != "").all()


def test_feasible_optima_match_a_brute_force_grid(cat, sel):
    feas = sel.table[sel.table["feasible"]]
    rng = np.random.default_rng(0)
    rows = list(feas.sort_values("energy_j").index[:2]) + list(rng.choice(feas.index, 4, replace=False))
    for k in rows:
        row = feas.loc[k]
        p = _pair(cat, row["motor"], row["gearbox"])
        x = row["compliance_rad_per_nm"]
        e_x, ok_x = _reference(p, [x])
        assert ok_x[0], (row["motor"], row["gearbox"])  # the reported design meets every limit
        assert e_x[0] == pytest.approx(row["energy_j"], rel=1e-9)
        # a coarse grid over [0, 3x] and a fine one within ±0.1 % of x (the optimum may sit on a bound)
        grid = np.concatenate((np.linspace(0.0, 3.0 * x, 20001), x * (1.0 + np.linspace(-1e-3, 1e-3, 2001))))
        e, ok = _reference(p, grid)
        assert ok.any()
        # the batch optimum is no worse than any feasible grid point, and the best grid point is close to it
        assert row["energy_j"] <= e[ok].min() * (1 + 1e-9) + 1e-12
        # the fine grid's step is 1e-6 x: the energy a step away differs by ~1e-6 x |dE/dα|, below 1e-6 relative
        assert e[ok].min() <= row["energy_j"] + 1e-6 * abs(row["energy_j"])


def test_pruned_pairs_have_no_feasible_grid_point(cat, sel):
    t = sel.table
    pruned = t[t["reason"].str.startswith("bound:") | (t["reason"].isin(["velocity", "voltage", "rms_current"]))
               | t["reason"].str.contains(", ")]
    pruned = pruned[~pruned["reason"].str.startswith("gearbox") & ~pruned["reason"].str.startswith("filter")]
    assert len(pruned) > 50
    rng = np.random.default_rng(1)
    for k in rng.choice(pruned.index, 12, replace=False):
        row = t.loc[k]
        p = _pair(cat, row["motor"], row["gearbox"])
        grid = np.concatenate(([0.0], np.geomspace(1e-6, ELONG / 5.0, 4000)))
        _, ok = _reference(p, grid)
        assert not ok.any(), (row["motor"], row["gearbox"], row["reason"])


def test_gearbox_pruning_against_the_load_torque(cat, sel):
    t = sel.table
    rms = max(np.sqrt(np.mean(x.trajectory.torque_nm ** 2)) for x in TASKS)
    cont = t[t["reason"] == "gearbox continuous torque < RMS load torque"]
    assert len(cont) > 0
    for g in cont["gearbox"].unique()[:50]:
        assert cat.gearboxes[g].max_continuous_torque_nm * BELT * 0.95 < rms
    kept = t[t["feasible"]]
    for g in kept["gearbox"].unique():
        assert cat.gearboxes[g].max_continuous_torque_nm * BELT * 0.95 >= rms


def test_ranking_is_redesigned_by_design_spring(cat, sel):
    r = sel.ranking
    assert len(r) >= 6 and (r["compliance_gap"] < 1e-8).all()
    w = r.iloc[0]
    act = drive_actuator(cat, w["motor"], w["gearbox"], coulomb_friction_nm=0.002, **STAGE)
    kw = drive_limits(cat, w["motor"], w["gearbox"], max_elongation_rad=ELONG)
    d = design_spring(TASKS, act, **kw)
    assert d.spring.compliance_rad_per_nm * 1e3 == pytest.approx(w["compliance_mrad_per_nm"], rel=1e-9)
    assert d.energy_exact_j == pytest.approx(w["energy_eq8_j"], rel=1e-12)
    feas = sel.table[sel.table["feasible"]]
    best = feas.loc[feas["energy_j"].idxmin()]
    assert (w["motor"], w["gearbox"]) == (best["motor"], best["gearbox"])
    assert w["energy_eq9_j"] == pytest.approx(best["energy_j"], rel=1e-12)  # design_spring's eq. 9 vs the batch's
    assert (r["peak_voltage_friction"] > 0).all()  # the limits with friction kept are reported


def test_pareto_fronts_are_the_non_dominated_pairs(sel):
    feas = sel.table[sel.table["feasible"]]
    for front, col in ((sel.pareto_mass, "mass_kg"), (sel.pareto_inertia, "reflected_inertia_kg_m2")):
        e, s = feas["energy_j"].to_numpy(), feas[col].to_numpy()
        ref = [not np.any((e <= e[i]) & (s <= s[i]) & ((e < e[i]) | (s < s[i]))) for i in range(e.size)]
        assert sorted(front.index) == sorted(feas.index[np.array(ref)])
        assert front[col].is_monotonic_increasing and front["energy_j"].is_monotonic_decreasing


def test_best_per_motor(sel):
    feas = sel.table[sel.table["feasible"]]
    best = sel.best_per_motor
    assert len(best) == feas["motor"].nunique()
    assert (best.set_index("motor")["energy_j"] == feas.groupby("motor")["energy_j"].min().loc[best["motor"]].values).all()


def test_filters(cat):
    s = select_drives(TASKS, cat, progress=False, top=0, max_mass_kg=0.5, manufacturers=["Faulhaber"],
                      voltage_range_v=(12, 24), motor_types=["BLDC"], **STAGE)
    t = s.table
    assert (t.loc[t["feasible"], "mass_kg"] <= 0.5).all() and (t.loc[t["feasible"], "manufacturer"] == "Faulhaber").all()
    assert s.counts["filter: manufacturer"] == sum(1 for m, _ in cat.pairs if m.startswith("MM_"))  # every maxon pair
    assert all(t["reason"][~t["feasible"]] != "")


def test_thermal_limit_from_the_steady_winding_temperature(cat):
    s = select_drives(TASKS, cat, progress=False, top=2, max_winding_temperature_c=60.0, **STAGE)
    f = s.table[s.table["feasible"]]
    assert len(f) > 0
    for _, row in f.head(30).iterrows():
        m = cat.motors[row["motor"]]
        g = row["rms_current_a"] ** 2 * m.model_resistance_ohm * m.thermal_resistance_k_per_w
        assert 25.0 + g / (1 - 0.00393 * g) == pytest.approx(row["winding_steady_c"], rel=1e-12)
    # every activity's own RMS current meets the limit, hence so does the mix; NaN exactly without thermal data
    thermal = np.array([cat.motors[k].thermal_convention != "none" for k in f["motor"]])
    assert thermal.any() and (~thermal).any()
    assert (f["winding_steady_c"][thermal] <= 60.0 * (1 + 1e-9)).all()
    assert f["winding_steady_c"][~thermal].isna().all()


def test_bad_arguments_are_named(cat):
    with pytest.raises(TypeError, match="^tasks must"):
        select_drives(None, cat, progress=False)
    with pytest.raises(ValueError, match="limits"):
        select_drives(TASKS, cat, limits=["speed"], progress=False)
    with pytest.raises(ValueError, match="output_efficiency"):
        select_drives(TASKS, cat, output_efficiency=1.5, progress=False)
    with pytest.raises(ValueError, match="ambient_temperature_c"):
        select_drives(TASKS, cat, ambient_temperature_c=float("nan"), progress=False)
    with pytest.raises(ValueError, match="max_winding_temperature_c"):
        select_drives(TASKS, cat, max_winding_temperature_c=10.0, progress=False)


def test_pareto_mask_ties_and_nan():
    assert list(pareto_mask([1, 2, 3, 2, 1], [3, 2, 1, 3, 3])) == [True, True, True, False, True]
    assert list(pareto_mask([1, np.nan], [1, 0])) == [True, False]


def test_nonlinear_and_direction_dependent_columns(cat):
    s = select_drives(TASKS, cat, progress=False, top=3, nonlinear_segments=6, direction_dependent=True,
                      max_elongation_rad=ELONG, **STAGE)
    r = s.ranking
    assert len(r) > 3
    head, rest = r.head(3), r.iloc[3:]
    # a nonlinear spring is the linear one when its segments are equal: never worse (solver tolerance 1e-9)
    assert (head["energy_eq9_nonlinear_j"] <= head["energy_eq9_j"] * (1 + 1e-9) + 1e-12).all()
    # the rows beyond the top 3 were re-designed (convex) but not with the nonlinear spring or the true model
    assert rest["energy_eq9_nonlinear_j"].isna().all()
    assert rest["true_energy_eq8_j"].isna().all() and rest["true_binding"].str.startswith("not designed").all()
    assert not head["true_binding"].str.startswith("not designed").any()
    w = r.iloc[0]
    act = drive_actuator(cat, w["motor"], w["gearbox"], direction_dependent=True, **STAGE)
    assert act.gear_load_coulomb_fraction == pytest.approx(0.5 * (1 / act_eta(cat, w) - act_eta(cat, w)), rel=1e-12)
    kw = drive_limits(cat, w["motor"], w["gearbox"], max_elongation_rad=ELONG)
    d = design_spring(TASKS, act, **kw)
    # the batch ranked with the direction-dependent program: its eq. 9 is design_spring's for that actuator
    feas = s.table[s.table["feasible"]]
    best = feas.sort_values("energy_j").iloc[0]
    # records with identical constants (e.g. maxon's A and B variants of a motor) tie exactly: the winner is one of them
    tied = feas[feas["energy_j"] <= best["energy_j"] * (1 + 1e-12)]
    assert (w["motor"], w["gearbox"]) in set(zip(tied["motor"], tied["gearbox"]))
    best = tied[(tied["motor"] == w["motor"]) & (tied["gearbox"] == w["gearbox"])].iloc[0]
    assert best["energy_j"] == pytest.approx(d.energy_convex_j / sum(t.weight for t in TASKS), rel=1e-9)
    assert d.energy_exact_j / sum(t.weight for t in TASKS) == pytest.approx(w["energy_eq8_j"], rel=1e-12)
    with pytest.raises(ValueError, match="nonlinear_segments"):
        select_drives(TASKS, cat, progress=False, nonlinear_segments=1)


def act_eta(cat, w):
    """The pair's efficiency: the gearbox's rated one times the belt's."""
    return cat.gearboxes[w["gearbox"]].efficiency * 0.95


def test_friction_kept_limits_are_reported_against_an_independent_evaluation(cat, sel):
    for _, w in sel.ranking.head(3).iterrows():
        p = _pair(cat, w["motor"], w["gearbox"])
        a = w["compliance_mrad_per_nm"] * 1e-3
        peak_u = 0.0
        for t in TASKS:  # eq. 1 with the Coulomb term sign(q̇_m), eq. 5 with that current
            tr = t.trajectory
            vm = p["r"] * (tr.velocity_rad_per_s - a * tr.torque_rate_nm_per_s)
            am = p["r"] * (tr.acceleration_rad_per_s2 - a * tr.torque_accel_nm_per_s2)
            tm = p["J"] * am + p["b"] * vm - tr.torque_nm / (p["r"] * p["eta"]) + p["mu"] * np.sign(vm)
            peak_u = max(peak_u, float(np.abs(p["R"] * tm / p["kt"] + p["kt"] * vm).max()))
        assert w["peak_voltage_friction"] == pytest.approx(peak_u, rel=1e-6)
        assert w["peak_limits_met_with_friction"] == bool(peak_u <= p["V"] * (1 + 1e-9)
                                                          and w["peak_velocity_friction"] <= p["w"] * (1 + 1e-9))


def test_a_users_own_records_are_searched(tmp_path):
    """A user's motor (a copy of a feasible maxon record under a new key) and gearbox join the search."""
    from test_catalogue import GEARBOX_HEADER, MOTOR_HEADER

    base = load_catalogue(["Maxon"])
    m = base.motors["MM_634043"]
    row = ",".join(str(x) for x in ("CU_MINE", "Custom", "MINE", m.motor_type, m.nominal_voltage_v,
                                     m.torque_constant_nm_per_a, m.resistance_ohm, m.inductance_h, m.mass_kg,
                                     m.rotor_inertia_kg_m2, m.no_load_speed_rad_per_s, m.no_load_current_a,
                                     m.continuous_current_a, "inf", m.max_speed_rad_per_s, "inf", "inf", "", "",
                                     m.rth_winding_housing_k_per_w, m.rth_housing_ambient_k_per_w,
                                     "phase_to_phase", "datasheet", "motor"))
    (tmp_path / "mine_motors.csv").write_text(MOTOR_HEADER + ",resistance_convention,inertia_convention,record_level\n"
                                              + row + "\n")
    g = base.gearboxes["MM_223087"]
    (tmp_path / "mine_gearboxes.csv").write_text(GEARBOX_HEADER + "\n" + ",".join(str(x) for x in (
        "CU_GB_R26", "Custom", "GB_R26", g.gear_type, g.stages, g.ratio, g.mass_kg, g.input_inertia_kg_m2,
        g.efficiency, 1, g.max_intermittent_torque_nm, g.max_continuous_torque_nm)) + "\n")
    (tmp_path / "mine_compatibility.csv").write_text("CU_MINE,CU_GB_R*\n")
    cat = load_catalogue(["Maxon"], user_folder=tmp_path)
    s = select_drives(TASKS, cat, progress=False, top=3, max_elongation_rad=ELONG, **STAGE)
    t = s.table.set_index(["motor", "gearbox"])
    mine, theirs = t.loc[("CU_MINE", "CU_GB_R26")], t.loc[("MM_634043", "MM_223087")]
    assert mine["feasible"] and mine["energy_j"] == pytest.approx(theirs["energy_j"], rel=1e-12)


def _two_node_rise(i, r0, rwh, rha, cw, ch, duration, alpha=0.00393):
    """Eq. 6 written out (winding and housing nodes, copper resistance r0 (1 + α ΔT_w)), integrated by scipy."""
    from scipy.integrate import solve_ivp

    def f(_, x):
        tw, th = x
        q = i * i * r0 * (1 + alpha * tw)
        return [(q - (tw - th) / rwh) / cw, ((tw - th) / rwh - th / rha) / ch]

    return solve_ivp(f, (0.0, duration), [0.0, 0.0], method="LSODA", rtol=1e-10, atol=1e-12).y[0, -1]


def test_winding_after_a_duration_from_published_time_constants(cat):
    from seadesign.motors import load_catalogue as load_sourced
    from seadesign.selection import winding_after_duration

    sourced = load_sourced()
    m = cat.motors["MM_323218"]  # maxon EC-4pole 22, 24 V: time constants on its catalogue page (data/motors/)
    gb = next(g for k, g in cat.pairs if k == "MM_323218")
    act = drive_actuator(cat, "MM_323218", gb)
    t, basis = winding_after_duration(m, act, 2.0, 600.0, ambient_temperature_c=25.0, sourced=sourced)
    assert basis.startswith("eq. 6 with the published thermal time constants of data/motors/maxon_ec4pole22_90w_24v")
    rec = sourced["maxon_ec4pole22_90w_24v"]
    rwh, rha = rec.thermal_resistance_winding_housing_k_per_w, rec.thermal_resistance_housing_ambient_k_per_w
    ref = _two_node_rise(2.0, act.resistance_ohm, rwh, rha, rec.thermal_time_constant_winding_s / rwh,
                         rec.thermal_time_constant_motor_s / rha, 600.0)
    assert t == pytest.approx(25.0 + ref, rel=1e-6)


def test_winding_after_a_duration_without_capacitances_is_the_steady_bound(cat):
    from seadesign.selection import winding_after_duration

    key, gb = next((k, g) for k, g in cat.pairs if cat.motors[k].thermal_convention == "two_resistances"
                   and math.isfinite(cat.gearboxes[g].efficiency))
    m = cat.motors[key]
    act = drive_actuator(cat, key, gb)
    i = 0.5 * m.continuous_current_a
    t, basis = winding_after_duration(m, act, i, 3600.0, sourced={})
    assert basis.startswith("at most the steady temperature")
    g = i * i * act.resistance_ohm * (m.rth_winding_housing_k_per_w + m.rth_housing_ambient_k_per_w)
    assert t == pytest.approx(25.0 + g / (1 - 0.00393 * g), rel=1e-12)
    # a bound whatever the capacitances: the rise integrated with a spread of them never passes it
    rwh, rha = m.rth_winding_housing_k_per_w, m.rth_housing_ambient_k_per_w
    for cw, ch in ((1.0, 10.0), (10.0, 1000.0), (100.0, 10.0), (0.1, 0.1)):
        for duration in (10.0, 600.0, 36000.0):
            assert 25.0 + _two_node_rise(i, act.resistance_ohm, rwh, rha, cw, ch, duration) <= t * (1 + 1e-9)
    # no thermal data: said, not a silent NaN; runaway: inf, said
    none_key, gb_n = next((k, g) for k, g in cat.pairs if cat.motors[k].thermal_convention == "none"
                          and math.isfinite(cat.gearboxes[g].efficiency))
    act_n = drive_actuator(cat, none_key, gb_n)
    t_n, basis_n = winding_after_duration(cat.motors[none_key], act_n, 1.0, 60.0, sourced={})
    assert math.isnan(t_n) and basis_n.startswith("no thermal data")
    t_r, basis_r = winding_after_duration(m, act, 1e3 * i + 1e3, 60.0, sourced={})
    assert t_r == math.inf and "runaway" in basis_r
    with pytest.raises(ValueError, match="duration_s"):
        winding_after_duration(m, act, i, 0.0)
    with pytest.raises(ValueError, match="rms_current_a"):
        winding_after_duration(m, act, -1.0, 60.0)


def test_ranking_reports_the_winding_after_a_duration(cat):
    from seadesign.selection import THERMAL_BASES

    s = select_drives(TASKS, cat, progress=False, top=2, max_elongation_rad=ELONG, thermal_duration_s=3600.0,
                      thermal_motors={}, **STAGE)
    r = s.ranking
    assert (r["winding_after_basis"] != "").all() and r["winding_after_c"].notna().sum() > 0
    bound = r["winding_after_basis"] == THERMAL_BASES["bound"]
    assert bound.any()
    # the bound is eq. 6's steady temperature at the friction-kept RMS current of the mix (time-weighted)
    from seadesign.model import motor_current_a

    for _, w in r[bound].head(3).iterrows():
        m = cat.motors[w["motor"]]
        act = drive_actuator(cat, w["motor"], w["gearbox"], **STAGE)
        ms = [(t.weight * t.trajectory.duration_s, np.mean(motor_current_a(t.trajectory, act, 1e-3 * w[
            "compliance_mrad_per_nm"], friction=True) ** 2)) for t in TASKS]
        rms = math.sqrt(sum(a * b for a, b in ms) / sum(a for a, _ in ms))
        assert w["rms_current_friction_a"] == pytest.approx(rms, rel=1e-9)
        g = rms ** 2 * m.model_resistance_ohm * (m.rth_winding_housing_k_per_w + m.rth_housing_ambient_k_per_w)
        assert w["winding_after_c"] == pytest.approx(25.0 + g / (1 - 0.00393 * g), rel=1e-9)
    with pytest.raises(ValueError, match="thermal_duration_s"):
        select_drives(TASKS, cat, progress=False, top=0, thermal_duration_s=-1.0)
