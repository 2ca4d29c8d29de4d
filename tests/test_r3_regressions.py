"""Round 3 of issue 21: what the fuzz tables for the actuator and the drive limits found, each with its regression.

Each test names the call, what it returned before and what it must do now.
"""

import numpy as np
import pytest

import seadesign as sd
from seadesign.actuator import candidate_actuator, design_actuator, mix_rms_current_a
from seadesign.data import gait
from seadesign.design.drive_limits import bandwidth_harmonic, spectral_derivative, winding_temperature_limit
from seadesign.motors import MissingMotorDataError, load_catalogue

TRAJ = sd.LoadTrajectory.sinusoid(2.0)
ACT = sd.ActuatorParams.table_i()
U8 = ["tmotor_u8_kv100_table_i"]
KW = dict(coulomb_friction_nm=0.036, progress=False)


@pytest.mark.parametrize("call, error, match", [
    # was "traj[1] must be …" (the inner function's argument)
    (lambda: design_actuator([TRAJ, "x"], U8, [50], **KW), TypeError, r"^tasks\[1\] must be"),
    (lambda: design_actuator(None, U8, [50], **KW), TypeError, r"^tasks must be"),
    # were "'NoneType' object is not iterable" / "'int' object is not iterable"
    (lambda: design_actuator([TRAJ], U8, [50], limits=None, **KW), TypeError, r"^limits must be"),
    (lambda: design_actuator([TRAJ], U8, [50], limits=[3], **KW), ValueError, r"^limits must be"),
    (lambda: design_actuator([TRAJ], 3, [50], **KW), TypeError, r"^motors must be"),
    # were "dict() argument after ** must be a mapping" and an error naming actuator_from_motor()
    (lambda: design_actuator([TRAJ], U8, [50], transmission="x", **KW), TypeError, r"^transmission must be"),
    (lambda: design_actuator([TRAJ], U8, [50], transmission={"bogus": 1}, **KW), TypeError,
     r"^transmission: unknown keyword\(s\) \['bogus'\]"),
    # were accepted and ignored
    (lambda: design_actuator([TRAJ], U8, [50], coulomb_friction_nm=0.0, progress="x"), TypeError, r"^progress must"),
    (lambda: design_actuator([TRAJ], U8, [50], n_jobs="x", **KW), TypeError, r"^n_jobs must"),
    (lambda: design_actuator([TRAJ], U8, [50], n_jobs=0, **KW), ValueError, r"^n_jobs must"),
    # was AttributeError
    (lambda: candidate_actuator(None, 50.0, coulomb_friction_nm=0.0), TypeError, r"^m must be a catalogue Motor"),
    (lambda: candidate_actuator(load_catalogue()[U8[0]], 50.0, coulomb_friction_nm=0.0, bogus=1), TypeError,
     r"^transmission: unknown keyword"),
    # were "not iterable" / AttributeError, and 0.0 for an empty list
    (lambda: mix_rms_current_a(None, ACT, 0.008), TypeError, r"^tasks must be"),
    (lambda: mix_rms_current_a([None], ACT, 0.008), TypeError, r"^tasks\[0\] must be"),
    (lambda: mix_rms_current_a([], ACT, 0.008), ValueError, r"^tasks must hold at least one"),
    (lambda: mix_rms_current_a([TRAJ], None, 0.008), TypeError, r"^act must be ActuatorParams"),
    # was AttributeError
    (lambda: winding_temperature_limit(100.0, None, sd.ThermalParams.table_i()), TypeError, r"^actuator must be"),
    # were IndexError, "could not convert string to float", numpy's "inhomogeneous shape", zeros for booleans
    (lambda: spectral_derivative(None, 0.01), TypeError, r"^x must be"),
    (lambda: spectral_derivative("abc", 0.01), TypeError, r"^x must be"),
    (lambda: spectral_derivative([[1.0, 2.0], [3.0]], 0.01), ValueError, r"^x must be a rectangular"),
    (lambda: spectral_derivative(np.array([True, False, True]), 0.01), TypeError, r"^x must be an array of real"),
    (lambda: spectral_derivative(np.ones(8), -0.01), ValueError, r"dt_s"),
    # was AttributeError
    (lambda: bandwidth_harmonic(None), TypeError, r"^traj must be a LoadTrajectory"),
    (lambda: bandwidth_harmonic(np.zeros(8)), TypeError, r"^traj must be a LoadTrajectory"),
])
def test_refused_naming_the_argument(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_mix_rms_current_of_a_bare_trajectory_is_its_own_rms_current():
    """A trajectory counts once: its RMS current by eq. 1, written out here (friction kept, Coulomb sign)."""
    alpha = 0.006
    r = ACT.gear_ratio
    dq = r * (TRAJ.velocity_rad_per_s - TRAJ.torque_rate_nm_per_s * alpha)
    ddq = r * (TRAJ.acceleration_rad_per_s2 - TRAJ.torque_accel_nm_per_s2 * alpha)
    band = 1e-9 * r * np.max(np.abs(TRAJ.velocity_rad_per_s))
    sign = np.where(np.abs(dq) <= band, 0.0, np.sign(dq))
    tau = (ACT.inertia_kg_m2 * ddq + ACT.viscous_nm_s_per_rad * dq + ACT.coulomb_nm * sign
           - TRAJ.torque_nm / (r * ACT.gear_efficiency))
    expected = float(np.sqrt(np.mean((tau / ACT.torque_constant_nm_per_a) ** 2)))
    assert mix_rms_current_a(TRAJ, ACT, alpha) == pytest.approx(expected, rel=1e-12)
    assert mix_rms_current_a([TRAJ], ACT, alpha) == pytest.approx(expected, rel=1e-12)


def test_the_whole_catalogue_runs_and_says_which_records_cannot_be_modelled():
    """motors=None (documented as the whole catalogue) raised for the two records without viscous friction."""
    cat = load_catalogue()
    unmodelled = [n for n, m in cat.items() if m.viscous_friction_nm_s_per_rad is None]
    assert unmodelled, "the catalogue has records without viscous friction (the case this test is about)"
    sel = design_actuator([gait("walk_Winter", "ankle")], None, [50.0, 100.0], **KW)
    c = sel.candidates
    assert set(c["motor"]) == set(cat)  # every record has its rows
    rows = c[c["motor"].isin(unmodelled)]
    assert (~rows["feasible"]).all() and rows["binding"].str.startswith("not modelled: ").all()
    assert rows["binding"].str.contains("no viscous friction").all()
    assert sel.winner not in unmodelled and c["feasible"].any()
    with pytest.raises(MissingMotorDataError, match="no viscous friction"):  # the record's own refusal, by name
        candidate_actuator(cat[unmodelled[0]], 50.0, coulomb_friction_nm=0.0)


def test_design_actuator_designs_eq10_springs_on_the_true_model():
    """segments > 1 with model='true' was refused; each candidate now carries the solver's status and certificate."""
    sel = design_actuator([gait("walk_Winter", "ankle")], U8, [50.0], segments=4, max_elongation_rad=0.5, **KW)
    row = sel.candidates.iloc[0]
    assert row["feasible"] and row["status"] in ("optimal", "bounded")
    d = sel.designs[U8[0]]
    assert d.model == "true" and d.certificate is not None
    assert d.certificate.lower_bound_j <= d.objective_value * (1 + 1e-9)
    assert row["energy_exact_j"] == pytest.approx(d.energy_exact_j, rel=1e-12)


def test_a_tie_between_two_tasks_windows_counts_the_entering_end_first():
    """Several tasks' window ends merged with a plain stable sort put one task's leaving end before another's
    entering end at an exact tie, so the state at that compliance counted the wrong event (0.14634 J against
    0.13860 J by eq. 8 sample by sample). Found by the mutation campaign on true_model.py."""
    from test_mutation_kills_true_model import QD, TD, _traj, ref

    from seadesign.design import true_model
    from seadesign.design.problem import DesignProblem, as_tasks, normalised

    from seadesign.design.true_model import _Windows
    from seadesign.model import standstill_threshold_rad_per_s

    qd, td = QD.copy(), TD.copy()
    td[1] = 20.0
    tie = None
    for q1 in 0.8000000024 + 1e-17 * np.arange(-400, 400):  # sample 1's window starting where sample 0's ends
        qd[1] = q1
        tr = _traj(qd=qd, td=td)
        win = _Windows(tr, 1.0, standstill_threshold_rad_per_s(tr, ACT) / ACT.gear_ratio)  # the package's ends
        k0, k1 = (int(np.flatnonzero(win.moving == i)[0]) for i in (0, 1))
        if win.leave[k0] == win.enter[k1]:
            tie = float(win.leave[k0])
            break
    assert tie is not None, "the case needs an exact tie"
    leave0 = tie
    for act in (ACT, ACT.with_gear_efficiency(0.8, direction_dependent=True)):
        problem = DesignProblem(normalised(as_tasks([tr, tr], weights=[0.5, 0.5])), act, 1, None, [1.0], "sum")
        x, value = true_model.solve(problem, [], leave0, leave0)
        want = ref(tr, act, np.array([leave0]))
        assert x == leave0
        assert abs(value - float(want["e8"][0])) <= 1e-9 * float(want["mag"][0])
