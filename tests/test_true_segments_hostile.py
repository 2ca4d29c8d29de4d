"""A hostile campaign against ``design_spring(segments=m, model="true")`` (eq. 10's spring on the true model).

Everything is compared with answers computed here or in ``tests/test_true_segments.py`` (its numpy ``reference``
of eqs. 7, 1, 5, 8 per segment), never with the solver: several weighted tasks (the weighted mean of eq. 8, every
limit on every task), a compliance tolerance (each compliance scaled by 1 ± x, the energy the mean over the two
scales, every limit at both), RMS current, RMS and peak motor velocity, the steady winding temperature of eq. 6
(written again from its closed form), a direction-dependent gear (written again from its definition, eta driving and
1/eta back-driven, not from the package's eta-bar / c_l rewriting), large Coulomb friction, segments that hold only
zero torque or only samples of zero torque rate, explicit breakpoints with and without zero among them, m = 2..4.

What must hold of every returned design:

1. it meets every limit by the reference (to FEASIBILITY_RTOL);
2. its reported energy is the reference's eq. 8 less the net inertial work dt sum J ddq dq, its energy_exact_j the
   per-sample eq. 8 of the nominal spring, its kinetic_residue_j that work (rel 1e-9);
3. the certificate's lower bound is at most every feasible point found (grid, refined grid, the probe);
4. a certified optimum costs no more than the best feasible point found;
5. InfeasibleDesignError (or SolverError) only where nothing feasible is known (here: never when the probe
   spring the limits were built around is feasible);
6. when a linear spring is feasible, the design is no worse than the best linear spring by the reference.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from test_true_model import spring_like
from test_true_segments import reference

import seadesign as sd
from seadesign.design import FEASIBILITY_RTOL, InfeasibleDesignError, SolverError, Task, design_spring

# a random limit can be far from a real spring's (e.g. 120° of elongation): the plausibility warnings are not the point
pytestmark = pytest.mark.filterwarnings("ignore::seadesign.plausibility.PlausibilityWarning")

LO = 1e-6  # the nonlinear spring's default smallest compliance
GAPS = []  # (case, gap_rel, certified) of every design below
EXCESS = []  # (case, (design - best feasible found) / |best|): how far a design is above the grid (reported)
STATS = {"designs": 0, "certified": 0, "bounded": 0, "infeasible": 0, "linear_checked": 0}


# ---------------------------------------------------------------------------- independent references
def reference_eta(traj, act, eta, breakpoints, alpha):
    """Eq. 8 and the peaks with a direction-dependent gear written from its definition (``act`` has eta = 1).

    The gear torque on the motor side is -tau/(r eta) when the motor drives the load (-tau dq_m > 0) and
    -eta tau / r when the load back-drives it; at dq_m = 0 (the package's sign band) the mean of the two,
    -tau/(r eta_bar) with 1/eta_bar = (eta + 1/eta)/2 (the paper's sign(0) = 0 convention).
    """
    alpha = np.asarray(alpha, dtype=float)
    b = np.asarray(breakpoints, dtype=float)
    tau1 = traj.torque_nm
    seg = np.clip(np.searchsorted(b, tau1, side="right") - 1, 0, b.size - 2)
    a = alpha[seg]
    r = act.gear_ratio
    qd, qdd = traj.velocity_rad_per_s[:, None], traj.acceleration_rad_per_s2[:, None]
    tau, td, tdd = tau1[:, None], traj.torque_rate_nm_per_s[:, None], traj.torque_accel_nm_per_s2[:, None]
    dq = r * (qd - td * a)
    ddq = r * (qdd - tdd * a)
    threshold = 1e-9 * r * (np.max(np.abs(traj.velocity_rad_per_s)) + 1e-300)
    moving = np.abs(dq) > threshold
    sign = np.where(moving, np.sign(dq), 0.0)
    driving = -tau * dq > 0
    gear = np.where(driving, -tau / (r * eta), -eta * tau / r)
    gear = np.where(moving, gear, -tau * 0.5 * (eta + 1.0 / eta) / r)
    tau_m = act.inertia_kg_m2 * ddq + act.viscous_nm_s_per_rad * dq + act.coulomb_nm * sign + gear
    kt, rm = act.torque_constant_nm_per_a, act.resistance_ohm
    current = tau_m / kt
    volt = rm * current + kt * dq
    base = reference(traj, act, b, alpha)  # only its elongation (independent of the gear)
    eq8 = traj.dt_s * (current * volt).sum(axis=0)
    residue = traj.dt_s * (act.inertia_kg_m2 * ddq * dq).sum(axis=0)  # the net inertial work
    return {
        "energy": eq8 - residue,  # the solver's objective: eq. 8 less the net inertial work
        "eq8": eq8,
        "residue": residue,
        "max_velocity_rad_per_s": np.abs(dq).max(axis=0),
        "max_torque_nm": np.abs(tau_m).max(axis=0),
        "max_current_a": np.abs(current).max(axis=0),
        "max_rms_current_a": np.sqrt(np.mean(current * current, axis=0)),
        "max_voltage_v": np.abs(volt).max(axis=0),
        "max_elongation_rad": base["max_elongation_rad"],
    }


def rms_velocity(traj, act, breakpoints, alpha):
    """RMS of eq. 7's motor velocity, each sample at its segment's compliance."""
    b = np.asarray(breakpoints, dtype=float)
    seg = np.clip(np.searchsorted(b, traj.torque_nm, side="right") - 1, 0, b.size - 2)
    dq = act.gear_ratio * (traj.velocity_rad_per_s[:, None] - traj.torque_rate_nm_per_s[:, None] * alpha[seg])
    return np.sqrt(np.mean(dq * dq, axis=0))


def steady_temperature(mean_sq, act, th):
    """Eq. 6's steady winding temperature under a mean square current (R(T) = R_a(1 + a_Cu (T - T_a))) [°C]."""
    x = mean_sq * act.resistance_ohm * (th.r_wh_k_per_w + th.r_ha_k_per_w)
    den = 1.0 - th.copper_coefficient_per_k * x
    return np.where(den > 0, th.ambient_temperature_c + x / np.where(den > 0, den, 1.0), np.inf)


class Case:
    """Tasks (traj, act, weight, eta or None), breakpoints, tolerance, limits, bounds: the evaluator and the call."""

    def __init__(self, tasks, b, tol=0.0, hi=None, thermal=None, velocity_norm="peak"):
        self.tasks, self.b, self.tol, self.thermal, self.velocity_norm = tasks, np.asarray(b, float), tol, thermal, \
            velocity_norm
        self.m = self.b.size - 1
        self.scales = [1.0] if tol == 0 else [1.0 - tol, 1.0 + tol]
        self.hi = hi
        self.limits = {}

    def evaluate(self, mesh, scales=None):
        """Weighted-mean energy and the worst of every limit over tasks and scales at compliances (m, G)."""
        mesh = np.asarray(mesh, dtype=float)
        scales = self.scales if scales is None else scales
        wsum = sum(t[2] for t in self.tasks)
        summed = ("energy", "eq8", "residue")  # weighted means over tasks x scales; the rest: worst case
        out = {k: np.zeros(mesh.shape[1]) for k in summed}
        for traj, act, w, eta in self.tasks:
            for s in scales:
                a = s * mesh
                ref = reference(traj, act, self.b, a) if eta is None else reference_eta(traj, act, eta, self.b, a)
                ref["rms_velocity"] = rms_velocity(traj, act, self.b, a)
                if self.thermal is not None:
                    ref["temperature"] = steady_temperature(ref["max_rms_current_a"] ** 2, act, self.thermal)
                for k in summed:
                    out[k] = out[k] + w / wsum / len(scales) * ref[k]
                for k, v in ref.items():
                    if k not in summed:
                        out[k] = np.maximum(out[k], v) if k in out else v
        return out

    def ok(self, ref, rtol=0.0):
        good = np.ones(ref["energy"].shape, dtype=bool)
        for k, bound in self.limits.items():
            good &= ref[k] <= bound * (1 + rtol) + (1e-12 if rtol else 0.0)
        return good

    def kwargs(self):
        kw = dict(model="true", segments=self.m, breakpoints_nm=self.b, max_compliance_rad_per_nm=self.hi)
        if len(self.tasks) == 1:
            traj = self.tasks[0][0]
        else:
            traj = [Task(t[0], t[2]) for t in self.tasks]
        if self.tol:
            kw["compliance_tolerance"] = self.tol
        names = {"max_elongation_rad": "max_elongation_rad", "max_torque_nm": "max_torque_nm",
                 "max_current_a": "max_current_a", "max_rms_current_a": "max_rms_current_a",
                 "max_voltage_v": "max_voltage_v"}
        for k, v in self.limits.items():
            if k in names:
                kw[names[k]] = v
            elif k == "max_velocity_rad_per_s":
                kw["max_velocity_rad_per_s"] = v
            elif k == "rms_velocity":
                kw["max_velocity_rad_per_s"], kw["velocity_norm"] = v, "rms"
            elif k == "temperature":
                kw["max_winding_temperature_c"], kw["thermal"] = v, self.thermal
        assert not ("max_velocity_rad_per_s" in self.limits and "rms_velocity" in self.limits)
        return traj, self.actuator(), kw

    def actuator(self):
        traj, act, w, eta = self.tasks[0]
        assert all(t[1] is act and t[3] == eta for t in self.tasks)
        return act if eta is None else act.with_gear_efficiency(eta, direction_dependent=True)

    def grid_best(self, points, refine=3, extra=()):
        """Best feasible point of a grid on [LO, hi]^m refined ``refine`` times, and of the columns ``extra``."""
        best = None

        def best_of(axes):
            mesh = np.array(np.meshgrid(*axes, indexing="ij")).reshape(self.m, -1)
            found = None
            for j0 in range(0, mesh.shape[1], 20000):
                chunk = mesh[:, j0:j0 + 20000]
                ref = self.evaluate(chunk)
                e = np.where(self.ok(ref), ref["energy"], np.inf)
                j = int(np.argmin(e))
                if np.isfinite(e[j]) and (found is None or e[j] < found[1]):
                    found = (chunk[:, j].copy(), float(e[j]))
            return found

        best = best_of([np.linspace(LO, self.hi, points)] * self.m)
        for col in extra:
            ref = self.evaluate(np.asarray(col, float)[:, None])
            if self.ok(ref)[0] and (best is None or ref["energy"][0] < best[1]):
                best = (np.asarray(col, float), float(ref["energy"][0]))
        if best is None:
            return None
        step = (self.hi - LO) / (points - 1)
        for _ in range(refine):
            axes = [np.linspace(max(LO, c - step), min(self.hi, c + step), points) for c in best[0]]
            found = best_of(axes)
            if found is not None and found[1] < best[1]:
                best = found
            step = 2 * step / (points - 1)
        return best

    def linear_best(self, points=4001):
        """Best feasible linear spring (all segments equal) on a fine 1-D grid, refined."""
        grid = np.linspace(LO, self.hi, points)
        best = None
        for _ in range(3):
            ref = self.evaluate(np.tile(grid, (self.m, 1)))
            e = np.where(self.ok(ref), ref["energy"], np.inf)
            j = int(np.argmin(e))
            if np.isfinite(e[j]) and (best is None or e[j] < best[1]):
                best = (float(grid[j]), float(e[j]))
            if best is None:
                return None
            step = grid[1] - grid[0]
            grid = np.linspace(max(LO, best[0] - step), min(self.hi, best[0] + step), 401)
        return best


def check(case, label, points, extra=(), must_be_feasible=False, linear=False):
    """Run the design and assert properties 1-6 against the case's own grid. Returns the design or None."""
    traj, act, kw = case.kwargs()
    expected = case.grid_best(points, extra=extra)
    if must_be_feasible:
        assert expected is not None, "the probe was built feasible"
    try:
        d = design_spring(traj, act, **kw)
    except (InfeasibleDesignError, SolverError) as exc:
        STATS["infeasible"] += 1
        assert expected is None, f"{label}: {type(exc).__name__} {exc}; the reference found {expected}"
        return None
    STATS["designs"] += 1
    alpha = np.asarray(d.spring.compliances_rad_per_nm, dtype=float)
    assert alpha.shape == (case.m,)
    np.testing.assert_array_equal(d.spring.breakpoints_nm, case.b)
    assert np.all(alpha >= LO * (1 - 1e-12)) and np.all(alpha <= case.hi * (1 + 1e-12))
    ref = case.evaluate(alpha[:, None])
    for k, bound in case.limits.items():  # (1)
        assert ref[k][0] <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, f"{label}: {k} {ref[k][0]!r} > {bound!r}"
    e = float(ref["energy"][0])
    assert d.objective_value == pytest.approx(e, rel=1e-9, abs=1e-12), label  # (2)
    nominal = float(case.evaluate(alpha[:, None], scales=[1.0])["eq8"][0])  # the spring as made, no tolerance
    assert d.energy_exact_j == pytest.approx(nominal, rel=1e-9, abs=1e-12), label  # eq. 8 per sample
    cert = d.certificate
    assert cert.kinetic_residue_j == pytest.approx(float(ref["residue"][0]), rel=1e-7, abs=1e-9), label
    assert cert.energy_j == pytest.approx(e, rel=1e-9, abs=1e-12), label
    assert cert.gap_j == pytest.approx(cert.energy_j - cert.lower_bound_j, rel=1e-9, abs=1e-12)
    assert cert.gap_j >= -1e-9 * abs(cert.energy_j), label
    assert d.status == ("optimal" if cert.certified_optimal else "bounded"), label
    assert all(v >= 0 for v in cert.multipliers.values()), label
    GAPS.append((label, float(cert.gap_rel), bool(cert.certified_optimal)))
    STATS["certified" if cert.certified_optimal else "bounded"] += 1
    slack = 1e-9 * (abs(e) + 1e-9)
    if expected is not None:
        assert cert.lower_bound_j <= expected[1] + slack, (
            f"{label}: the bound {cert.lower_bound_j!r} is above the feasible {expected}")  # (3)
        EXCESS.append((label, (e - expected[1]) / (abs(expected[1]) + 1e-12), bool(cert.certified_optimal)))
        if cert.certified_optimal:  # (4)
            assert e <= expected[1] + slack, f"{label}: certified {e!r} > feasible {expected}"
    # the bound is also below the design's own energy by the reference
    assert cert.lower_bound_j <= e + slack, label
    if linear:  # (6)
        lin = case.linear_best()
        if lin is not None:
            STATS["linear_checked"] += 1
            assert cert.lower_bound_j <= lin[1] + slack, f"{label}: bound above the linear {lin}"
            assert e <= lin[1] + slack, f"{label}: {e!r} worse than the best linear spring {lin}"
    return d


# ---------------------------------------------------------------------------- random cases
def _spring(rng):
    """spring_like's random elastic load, drawn again until it closes (a few draws miss the periodicity check)."""
    for _ in range(20):
        try:
            return spring_like(rng, n=48, harmonics=3)
        except ValueError:
            continue
    raise AssertionError("no periodic draw")


def _hi(trajs):
    z = []
    for traj in trajs:
        td = traj.torque_rate_nm_per_s
        z.append(np.abs(traj.velocity_rad_per_s[td != 0] / td[td != 0]))
    return 2.0 * float(np.percentile(np.concatenate(z), 80)) + 1e-6


def _breakpoints(trajs, m, rng, zero):
    lo = min(min(float(t.torque_nm.min()) for t in trajs), 0.0)
    hi = max(max(float(t.torque_nm.max()) for t in trajs), 0.0)
    if zero and lo < 0 < hi and m >= 2:
        k = int(rng.integers(1, m))  # zero is breakpoint k
        b = np.concatenate((np.linspace(lo, 0.0, k + 1)[:-1], np.linspace(0.0, hi, m - k + 1)))
    else:
        inner = np.sort(rng.uniform(0.15, 0.85, size=m - 1))
        b = lo + (hi - lo) * np.concatenate(([0.0], inner, [1.0]))
        b[1:-1] += 1e-3 * (hi - lo)  # away from zero (almost surely)
    return b


KEYS = ["max_elongation_rad", "max_rms_current_a", "max_velocity_rad_per_s", "rms_velocity", "temperature",
        "max_torque_nm", "max_current_a", "max_voltage_v"]


def random_case(seed, m, n_tasks, tol, coulomb, gear, which, factor, linear_probe, zero):
    rng = np.random.default_rng(seed)
    trajs = [_spring(rng) for _ in range(n_tasks)]
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=coulomb, gear_ratio=float(rng.choice([10.0, 50.0])))
    eta = None
    if gear == "constant":
        act = act.with_gear_efficiency(0.8)
    elif gear == "dd":
        eta = 0.7
    weights = [float(w) for w in rng.choice([0.0, 0.5, 1.0, 3.0], size=n_tasks)]
    if sum(weights) == 0:
        weights[0] = 1.0
    b = _breakpoints(trajs, m, rng, zero)
    hi = _hi(trajs)
    thermal = sd.ThermalParams.table_i() if "temperature" in which else None
    case = Case([(t, act, w, eta) for t, w in zip(trajs, weights)], b, tol, hi / (1 + tol), thermal)
    probe = np.full(m, rng.uniform(0.05, 0.9) * case.hi) if linear_probe else rng.uniform(0.05, 0.9, m) * case.hi
    at = case.evaluate(probe[:, None])
    for k in which:  # limits at a factor >= 1 of the probe's value: the probe is feasible
        if math.isfinite(float(at[k][0])):  # (a thermal runaway at the probe: no temperature limit)
            case.limits[k] = float(at[k][0]) * factor + 1e-9
    return case, probe


limit_sets = st.lists(st.sampled_from(KEYS), min_size=0, max_size=3, unique=True).filter(
    lambda w: not ("max_velocity_rad_per_s" in w and "rms_velocity" in w))


@settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow], derandomize=True,
          database=None, phases=[Phase.explicit, Phase.generate])
@given(seed=st.integers(0, 10_000), m=st.sampled_from([2, 2, 3, 3, 4]), n_tasks=st.sampled_from([1, 2, 2]),
       tol=st.sampled_from([0.0, 0.0, 0.05, 0.2]), coulomb=st.sampled_from([0.0, 0.036, 0.6]),
       gear=st.sampled_from(["none", "constant", "dd"]), which=limit_sets,
       factor=st.sampled_from([1.0, 1.001, 1.05, 1.3]), linear_probe=st.booleans(), zero=st.booleans())
def test_random_against_grid(seed, m, n_tasks, tol, coulomb, gear, which, factor, linear_probe, zero):
    case, probe = random_case(seed, m, n_tasks, tol, coulomb, gear, tuple(which), factor, linear_probe, zero)
    points = {2: 81, 3: 25, 4: 11}[m]
    check(case, ("random", seed, m, n_tasks, tol, coulomb, gear, tuple(which), factor, linear_probe, zero), points,
          extra=[probe], must_be_feasible=True, linear=True)


@settings(deadline=None, max_examples=30, suppress_health_check=[HealthCheck.too_slow], derandomize=True,
          database=None, phases=[Phase.explicit, Phase.generate])
@given(seed=st.integers(0, 10_000), m=st.sampled_from([2, 2, 3]), n_tasks=st.sampled_from([1, 2]),
       tol=st.sampled_from([0.0, 0.1]), coulomb=st.sampled_from([0.036, 0.6]),
       gear=st.sampled_from(["none", "dd"]), which=limit_sets.filter(bool),
       factor=st.sampled_from([0.3, 0.6, 0.85, 0.95]), zero=st.booleans())
def test_tight_limits_infeasible_only_when_the_grid_agrees(seed, m, n_tasks, tol, coulomb, gear, which, factor, zero):
    """Limits below the probe's values (feasibility unknown): a refusal only where the grid finds nothing."""
    case, probe = random_case(seed, m, n_tasks, tol, coulomb, gear, tuple(which), factor, False, zero)
    check(case, ("tight", seed, m, n_tasks, tol, coulomb, gear, tuple(which), factor, zero), {2: 81, 3: 25}[m],
          linear=True)


def test_tasks_with_their_own_actuators():
    """Two tasks, each a Task carrying its own actuator (gear ratio 10 and 50, one direction-dependent gear)."""
    rng = np.random.default_rng(11)
    t1, t2 = _spring(rng), _spring(rng)
    a1 = sd.ActuatorParams.table_i().replace(gear_ratio=10.0, coulomb_nm=0.3)
    a2 = sd.ActuatorParams.table_i()
    b = _breakpoints([t1, t2], 3, rng, zero=True)
    for eta2 in (None, 0.7):
        case = Case([(t1, a1, 1.0, None), (t2, a2, 2.0, eta2)], b, 0.05, _hi([t1, t2]))
        probe = rng.uniform(0.1, 0.9, 3) * case.hi
        at = case.evaluate(probe[:, None])
        case.limits = {"max_elongation_rad": float(at["max_elongation_rad"][0]) + 1e-9,
                       "max_rms_current_a": float(at["max_rms_current_a"][0]) + 1e-9}
        expected = case.grid_best(25, extra=[probe])
        act2 = a2 if eta2 is None else a2.with_gear_efficiency(eta2, direction_dependent=True)
        d = design_spring([Task(t1, 1.0, a1), Task(t2, 2.0, act2)], a2, model="true", segments=3, breakpoints_nm=b,
                          max_compliance_rad_per_nm=case.hi, compliance_tolerance=0.05, **case.limits)
        alpha = d.spring.compliances_rad_per_nm
        ref = case.evaluate(alpha[:, None])
        for k, bound in case.limits.items():
            assert ref[k][0] <= bound * (1 + FEASIBILITY_RTOL) + 1e-12, k
        assert d.objective_value == pytest.approx(float(ref["energy"][0]), rel=1e-9)
        assert d.certificate.lower_bound_j <= expected[1] * (1 + 1e-9)
        if d.certificate.certified_optimal:
            assert d.objective_value <= expected[1] * (1 + 1e-9)
        GAPS.append((("own actuators", eta2), float(d.certificate.gap_rel), bool(d.certificate.certified_optimal)))


def _own_actuators_case():
    """The reproducer of the bounded design above a feasible spring: two tasks with their own actuators, 5 %."""
    rng = np.random.default_rng(11)
    t1, t2 = _spring(rng), _spring(rng)
    a1 = sd.ActuatorParams.table_i().replace(gear_ratio=10.0, coulomb_nm=0.3)
    a2 = sd.ActuatorParams.table_i()
    b = _breakpoints([t1, t2], 3, rng, zero=True)  # [-27.854, -13.927, 0, 25.135]
    case = Case([(t1, a1, 1.0, None), (t2, a2, 2.0, None)], b, 0.05, _hi([t1, t2]))  # hi = 0.031392
    case.limits = {"max_rms_current_a": 10.301610387240087}
    kw = dict(model="true", segments=3, breakpoints_nm=b, max_compliance_rad_per_nm=case.hi, compliance_tolerance=0.05,
              max_rms_current_a=10.301610387240087)
    witness = np.array([0.01097797, 0.00583499, 0.0021103])  # found by case.grid_best(41)
    return case, [Task(t1, 1.0, a1), Task(t2, 2.0, a2)], a2, kw, witness


def test_own_actuators_witness_is_feasible_and_above_the_bound():
    case, tasks, act, kw, witness = _own_actuators_case()
    ref = case.evaluate(witness[:, None])
    assert ref["max_rms_current_a"][0] <= case.limits["max_rms_current_a"]
    assert ref["energy"][0] == pytest.approx(14.00689, rel=1e-5)  # eq. 8 less the net inertial work
    d = design_spring(tasks, act, **kw)
    assert d.certificate.lower_bound_j <= ref["energy"][0]  # the certificate is honest: a gap of 6.2 % is reported
    assert d.status == "bounded"


# Found by this campaign: the descent stalled at alpha_3 = 0.00819 (14.903 J, 6.4 % above the feasible spring
# (0.010978, 0.005835, 0.002110) of 14.007 J) where the RMS coupling holds with equality; fixed by the moves that
# trade two segments through a tight RMS coupling (segment_moves.coupled_pair_moves).
def test_own_actuators_design_no_worse_than_a_feasible_spring():
    case, tasks, act, kw, witness = _own_actuators_case()
    d = design_spring(tasks, act, **kw)
    e_witness = float(case.evaluate(witness[:, None])["energy"][0])
    assert d.objective_value <= e_witness * (1 + 1e-5)


# ---------------------------------------------------------------------------- fixed hostile cases
def _traj(tau, q=None, td=None, tdd=None, n=None, period=1.0):
    """A trajectory from explicit arrays (derivatives given, not differentiated)."""
    tau = np.asarray(tau, float)
    n = tau.size
    t = np.arange(n) * period / n
    w = 2 * np.pi / period
    q = 0.3 * np.sin(w * t) if q is None else q
    qd = 0.3 * w * np.cos(w * t)
    qdd = -0.3 * w * w * np.sin(w * t)
    td = np.gradient(tau, t) if td is None else np.asarray(td, float)
    tdd = np.gradient(td, t) if tdd is None else np.asarray(tdd, float)
    return sd.LoadTrajectory(t, q, qd, qdd, tau, td, tdd, periodic=True)


def _elastic(n=48, k=120.0, phase=0.4, noise=5.0):
    t = np.arange(n) / n
    w = 2 * np.pi
    q = 0.3 * np.sin(w * t)
    tau = k * q + noise * np.sin(2 * w * t + phase)
    td = k * 0.3 * w * np.cos(w * t) + noise * 2 * w * np.cos(2 * w * t + phase)
    tdd = -k * 0.3 * w * w * np.sin(w * t) - noise * 4 * w * w * np.sin(2 * w * t + phase)
    return _traj(tau, q, td, tdd)


def test_segment_of_zero_torque_rate_only():
    """A torque plateau: the middle segment holds only samples whose torque rate is zero (its compliance acts on the
    elongation alone), with and without an elongation limit."""
    n = 60
    t = np.arange(n) / n
    w = 2 * np.pi
    base = 40.0 * np.sin(w * t)
    tau = np.clip(base, -25.0, 25.0)  # plateaus at ±25 N·m
    td = np.where(np.abs(base) < 25.0, 40.0 * w * np.cos(w * t), 0.0)
    tdd = np.where(np.abs(base) < 25.0, -40.0 * w * w * np.sin(w * t), 0.0)
    traj = _traj(tau, 0.3 * np.sin(w * t), td, tdd)
    act = sd.ActuatorParams.table_i()
    b = np.array([-25.0, 0.0, 24.999, 30.0])  # the top segment [24.999, ∞) holds only the plateau
    for limits in ({}, {"max_elongation_rad": 0.1}, {"max_elongation_rad": 0.05, "max_rms_current_a": 12.0}):
        case = Case([(traj, act, 1.0, None)], b, 0.0, 0.02)
        case.limits = dict(limits)
        check(case, ("plateau", tuple(limits)), 25, extra=[np.full(3, LO)])


def test_zero_torque_segment_and_flat_task():
    """A task whose torque is zero throughout (flat) with a moving one, and a segment [0, c) that holds only the
    zero-torque samples; weights with a zero weight (its limits still hold)."""
    moving = _elastic()
    n = moving.n_samples
    flat = _traj(np.zeros(n), td=np.zeros(n), tdd=np.zeros(n))
    act = sd.ActuatorParams.table_i().replace(coulomb_nm=0.2)
    lo, hi = float(moving.torque_nm.min()), float(moving.torque_nm.max())
    b = np.array([lo, 0.0, 1e-9, hi])
    for weights, limits in (((1.0, 1.0), {}), ((2.0, 0.0), {"max_elongation_rad": 0.15}),
                            ((1.0, 3.0), {"max_rms_current_a": 6.0, "max_velocity_rad_per_s": 150.0})):
        case = Case([(moving, act, weights[0], None), (flat, act, weights[1], None)], b, 0.0, 0.02)
        case.limits = dict(limits)
        check(case, ("flat", weights, tuple(limits)), 25, extra=[np.full(3, LO)], linear=True)


def test_large_coulomb_with_tolerance_and_temperature():
    """Coulomb friction dominating the load torque term, a 20 % tolerance, a winding temperature limit."""
    traj = _elastic(noise=2.0)
    th = sd.ThermalParams.table_i()
    for coulomb in (0.5, 1.5):
        act = sd.ActuatorParams.table_i().replace(coulomb_nm=coulomb)
        lo, hi = float(traj.torque_nm.min()), float(traj.torque_nm.max())
        b = np.array([lo, 0.0, hi])
        case = Case([(traj, act, 1.0, None)], b, 0.2, 0.015, thermal=th)
        at = case.evaluate(np.array([[0.004], [0.006]]))
        assert math.isfinite(float(at["temperature"][0]))
        case.limits = {"temperature": float(at["temperature"][0]) + 1e-9}
        check(case, ("coulomb", coulomb), 121, extra=[np.array([0.004, 0.006])], must_be_feasible=True, linear=True)


def test_direction_dependent_gear_fixed_seeds():
    """eta = 0.7 direction-dependent, against the gear written from its definition, m = 2, 3, 4."""
    for seed, m in ((101, 2), (102, 3), (103, 4), (104, 2)):
        rng = np.random.default_rng(seed)
        traj = _spring(rng)
        act = sd.ActuatorParams.table_i()
        b = _breakpoints([traj], m, rng, zero=bool(seed % 2))
        case = Case([(traj, act, 1.0, 0.7)], b, 0.0, _hi([traj]))
        probe = rng.uniform(0.1, 0.9, m) * case.hi
        at = case.evaluate(probe[:, None])
        case.limits = {"max_elongation_rad": float(at["max_elongation_rad"][0]) + 1e-9,
                       "max_voltage_v": float(at["max_voltage_v"][0]) * 1.02}
        check(case, ("dd", seed, m), {2: 121, 3: 31, 4: 13}[m], extra=[probe], must_be_feasible=True, linear=True)


def test_infeasible_only_when_nothing_is():
    """Limits below anything reachable: the solver must refuse, and the grid must agree (and vice versa)."""
    rng = np.random.default_rng(7)
    traj = _spring(rng)
    act = sd.ActuatorParams.table_i()
    b = _breakpoints([traj], 3, rng, zero=True)
    case = Case([(traj, act, 1.0, None)], b, 0.0, _hi([traj]))
    grid = case.evaluate(np.array(np.meshgrid(*[np.linspace(LO, case.hi, 21)] * 3, indexing="ij")).reshape(3, -1))
    least = float(grid["max_rms_current_a"].min())
    case.limits = {"max_rms_current_a": 0.5 * least}
    with pytest.raises((InfeasibleDesignError, SolverError)):
        design_spring(*case.kwargs()[:2], **case.kwargs()[2])
    assert case.grid_best(21) is None


def test_zz_report():
    assert GAPS, "no design ran"
    worst = max(GAPS, key=lambda g: g[1])
    over = max(EXCESS, key=lambda g: g[1])
    print(f"\nlargest excess over the grid's best {over[1]:.3g} at {over[0]} (certified {over[2]})")
    print(f"\n{STATS}; largest gap {100 * worst[1]:.4g} % at {worst[0]} (certified {worst[2]})")
    assert math.isfinite(worst[1])
