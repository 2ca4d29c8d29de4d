"""A simulated bench standing in for the paper's experiments (Sec. III, Fig. 4).

The paper's measurements are not public. This module simulates the rig of
Sec. III, deliberately *richer* than the design model of Sec. II so that the
design model is tested against physics it does not contain:

* SEA motor (Table I: :math:`k_t`, :math:`R_m`, inertia) with winding
  inductance and a PI current loop at the 18 kHz simulation rate, saturated at
  the 36 V supply and at a current limit;
* winding resistance that follows the winding temperature of eq. 6;
* a 50:1 transmission with its own input inertia, viscous friction and
  Coulomb friction with *stiction* (static > kinetic friction), integrated
  implicitly so that the motor really sticks at zero velocity;
* the torque sensor between motor and transmission (eqs. 12–13);
* a stack of 3–6 torsional springs in parallel, each spring off nominal by a
  random manufacturing error;
* a load motor that tracks the reference load position of eq. 11 with a
  finite-bandwidth position loop (so the spring torque disturbs it), and an
  SEA motor position loop at 1 kHz that tracks the reference load torque by
  commanding elongation with the *nominal* stack compliance;
* sensors as on the bench: 14-bit motor and load encoders, noisy q-axis
  current and torque sensor, logged at 300 Hz.

Everything it produces is **synthetic** and labelled so. A seed gives the same
data on any machine with the pinned packages; each trial has its own random
stream (derived from the seed, the frequency, the stack and the trial), so
one trial can be regenerated alone.

Command line::

    python -m seadesign.testbed --out data/bench          # the whole data set
    python -m seadesign.testbed --out /tmp/x --only 4:6:1  # one trial
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ._checks import as_bool, as_bounded, as_int, as_nonnegative, as_positive
from .parameters import ActuatorParams, ThermalParams

__all__ = ["BenchConfig", "BenchTruth", "simulate_trials", "generate_dataset", "trial_filename", "stack_compliances"]

SCHEMA_VERSION = 1


@dataclass(frozen=True)
class BenchTruth:
    """The simulated bench's hidden physics (what identification should recover).

    Attributes are SI: inertias [kg·m²], viscous [N·m·s/rad], Coulomb [N·m],
    inductance [H], current limit [A], load inertia [kg·m²].
    """

    rotor_inertia_kg_m2: float = 1.10e-4
    transmission_inertia_kg_m2: float = 0.10e-4
    motor_viscous_nm_s_per_rad: float = 0.21e-3
    transmission_viscous_nm_s_per_rad: float = 3.40e-3
    coulomb_kinetic_nm: float = 0.036
    coulomb_static_nm: float = 0.042
    inductance_h: float = 0.15e-3
    current_limit_a: float = 20.0
    load_inertia_kg_m2: float = 0.30
    load_viscous_nm_s_per_rad: float = 0.05

    def __post_init__(self):
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, as_positive(f.name, getattr(self, f.name)))


@dataclass(frozen=True)
class BenchConfig:
    """Configuration of the simulated data set.

    Parameters
    ----------
    seed : int
        Root seed of every random stream.
    frequencies_hz : tuple of float
        Load frequencies of eq. 11 [Hz].
    stacks : tuple of int
        Numbers of springs stacked in parallel.
    trials : int
        Trials per frequency and stack.
    cycles : int
        Logged load cycles per trial (after ``warmup_cycles`` unlogged ones).
    single_spring_compliance_rad_per_nm : float
        Nominal compliance of one spring [rad/(N·m)]; a stack of ``n`` has
        ``c/n``. The default 30.5 mrad/(N·m) gives 10.2, 7.6, 6.1 and 5.1
        mrad/(N·m), bracketing the convex optimum (8.0–8.2) as in Fig. 7.
    spring_tolerance : float
        Standard deviation of each spring's relative stiffness error.

    Raises
    ------
    TypeError, ValueError
        On construction, naming the field: every field is checked (counts are
        whole numbers, rates, bandwidths, compliances and the encoder
        resolution positive, amplitudes finite and at most
        ``seadesign._checks.MAX_MAGNITUDE``, noises and tolerances
        non-negative, ``frequencies_hz`` and ``stacks`` non-empty, each
        frequency a whole number of samples per cycle at ``sample_rate_hz``,
        each stack at most ``springs_available``, ``truth`` a :class:`BenchTruth`).
    """

    seed: int = 2021
    frequencies_hz: tuple = (1.0, 2.0, 4.0)
    stacks: tuple = (3, 4, 5, 6)
    trials: int = 3
    cycles: int = 10
    warmup_cycles: int = 1
    position_amplitude_rad: float = 0.04
    torque_amplitude_nm: float = 5.0
    single_spring_compliance_rad_per_nm: float = 30.5e-3
    spring_tolerance: float = 0.02
    springs_available: int = 6
    sample_rate_hz: float = 300.0
    sim_rate_hz: float = 18000.0
    position_loop_hz: float = 1000.0
    sea_loop_bandwidth_hz: float = 40.0
    load_loop_bandwidth_hz: float = 20.0
    current_loop_bandwidth_hz: float = 800.0
    encoder_counts_per_rev: int = 16384
    current_noise_a: float = 0.03
    torque_sensor_noise_nm: float = 0.004
    truth: BenchTruth = field(default_factory=BenchTruth)

    def __post_init__(self):
        as_int("seed", self.seed, minimum=0)
        as_int("trials", self.trials, minimum=1)
        as_int("cycles", self.cycles, minimum=1)
        as_int("warmup_cycles", self.warmup_cycles, minimum=0)
        as_int("springs_available", self.springs_available, minimum=1)
        as_int("encoder_counts_per_rev", self.encoder_counts_per_rev, minimum=2)
        for name in ("sample_rate_hz", "sim_rate_hz", "position_loop_hz", "sea_loop_bandwidth_hz",
                     "load_loop_bandwidth_hz", "current_loop_bandwidth_hz", "single_spring_compliance_rad_per_nm"):
            as_positive(name, as_bounded(name, getattr(self, name)))
        for name in ("position_amplitude_rad", "torque_amplitude_nm"):
            as_bounded(name, getattr(self, name))
        for name in ("spring_tolerance", "current_noise_a", "torque_sensor_noise_nm"):
            as_nonnegative(name, as_bounded(name, getattr(self, name)))
        if not isinstance(self.truth, BenchTruth):
            raise TypeError(f"truth must be a BenchTruth, got {type(self.truth).__name__}")
        for name in ("frequencies_hz", "stacks"):
            value = getattr(self, name)
            if not isinstance(value, (tuple, list)) or not value:
                raise TypeError(f"{name} must be a non-empty tuple, got {value!r}")
        for f in self.frequencies_hz:
            as_positive("frequencies_hz", f)
            if abs(self.sample_rate_hz / f - round(self.sample_rate_hz / f)) > 1e-9:
                raise ValueError(f"frequencies_hz: {f!r} Hz gives no whole number of samples per cycle at "
                                 f"sample_rate_hz={self.sample_rate_hz!r}")
        for n in self.stacks:
            as_int("stacks", n, minimum=1)
            if n > self.springs_available:
                raise ValueError(f"stacks: {n} springs requested but springs_available={self.springs_available}")
        for a, b in (("sim_rate_hz", "sample_rate_hz"), ("sim_rate_hz", "position_loop_hz")):
            ratio = getattr(self, a) / getattr(self, b)
            if abs(ratio - round(ratio)) > 1e-9:
                raise ValueError(f"{a} must be a whole multiple of {b}, got {getattr(self, a)} / {getattr(self, b)}")

    def to_dict(self) -> dict:
        """The configuration as plain data (JSON-ready), as stored in the manifest."""
        d = dataclasses.asdict(self)
        d["frequencies_hz"] = list(self.frequencies_hz)
        d["stacks"] = list(self.stacks)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "BenchConfig":
        """Rebuild a configuration from :meth:`BenchConfig.to_dict` (e.g. a manifest's ``config``), given as ``d``.

        Parameters
        ----------
        d : dict
            A configuration as :meth:`BenchConfig.to_dict` gives it.
        """
        d = dict(d)
        d["truth"] = BenchTruth(**d.get("truth", {}))
        d["frequencies_hz"] = tuple(d["frequencies_hz"])
        d["stacks"] = tuple(d["stacks"])
        return cls(**d)


def stack_compliances(config: BenchConfig) -> dict:
    """Nominal and true compliance of every stack [rad/(N·m)].

    The bench has ``springs_available`` springs, each with a stiffness error
    drawn once from the seed; a stack of ``n`` uses springs ``1 … n``.

    Parameters
    ----------
    config : BenchConfig
        The data set's configuration.
    """
    _check_config(config)
    rng = np.random.default_rng(np.random.SeedSequence([config.seed, 999]))
    errors = rng.normal(0.0, config.spring_tolerance, config.springs_available)
    k1 = 1.0 / config.single_spring_compliance_rad_per_nm
    out = {}
    for n in config.stacks:
        out[int(n)] = {
            "nominal_rad_per_nm": config.single_spring_compliance_rad_per_nm / n,
            "true_rad_per_nm": 1.0 / float(np.sum(k1 * (1.0 + errors[:n]))),
        }
    return out


def _check_config(config) -> None:
    """Raise ``TypeError`` naming ``config`` when it is not a :class:`BenchConfig`."""
    if not isinstance(config, BenchConfig):
        raise TypeError(f"config must be a BenchConfig, got {type(config).__name__}")


def _check_run(config: BenchConfig, frequency_hz, stack, trial) -> tuple[float, int, int]:
    """``(frequency_hz, stack, trial)`` checked against ``config`` (a frequency, stack and trial it holds)."""
    f = as_positive("frequency_hz", frequency_hz)
    if f not in config.frequencies_hz:
        raise ValueError(f"frequency_hz={f:g} Hz is not in the configuration's frequencies_hz "
                         f"{list(config.frequencies_hz)}")
    s = as_int("stack", stack)
    if s not in config.stacks:
        raise ValueError(f"stack={s} is not in the configuration's stacks {list(config.stacks)}")
    t = as_int("trial", trial)
    if not 1 <= t <= config.trials:
        raise ValueError(f"trial={t} is outside 1..{config.trials} (the configuration's trials)")
    return f, s, t


def trial_filename(frequency_hz: float, stack: int, trial: int, config: BenchConfig | None = None) -> str:
    """File name of one trial's log.

    Parameters
    ----------
    frequency_hz : float
        Load frequency [Hz], one of the configuration's ``frequencies_hz``.
    stack : int
        Springs in the stack, one of its ``stacks``.
    trial : int
        Trial number, ``1 … trials``.
    config : BenchConfig, optional
        The data set's configuration (default: :class:`BenchConfig` (), the committed data set's).

    Raises
    ------
    TypeError, ValueError
        Naming the argument that the configuration does not hold.
    """
    config = BenchConfig() if config is None else config
    _check_config(config)
    f, s, t = _check_run(config, frequency_hz, stack, trial)
    return f"bench_f{f:g}hz_n{s}_t{t}.csv.gz"


def _trial_rng(config, frequency_hz, stack, trial):
    return np.random.default_rng(np.random.SeedSequence([config.seed, int(round(frequency_hz * 1000)), int(stack), int(trial)]))


def simulate_trials(config: BenchConfig, frequency_hz: float, runs, actuator: ActuatorParams | None = None,
                    thermal: ThermalParams | None = None, progress=None,
                    compliances_rad_per_nm=None) -> list[pd.DataFrame]:
    """Simulate several (stack, trial) runs at one frequency, vectorised over the runs.

    Parameters
    ----------
    config : BenchConfig
    frequency_hz : float
        Load frequency [Hz]: one of ``config.frequencies_hz`` (with virtual
        springs, any frequency with a whole number of samples per cycle).
    runs : sequence of (stack, trial)
        Which runs to simulate (at least one): stacks of ``config.stacks`` and
        trials ``1 … config.trials`` (with virtual springs, any stack number
        ≥ 0 and trial ≥ 1: they only select the random streams).
    actuator, thermal : optional
        Motor data (Table I by default).
    progress : callable, optional
        Called with the number of simulated seconds done, for a progress bar.
    compliances_rad_per_nm : sequence of float, optional
        One compliance per run for *virtual* springs (exactly known: nominal =
        true), e.g. a finer sweep than the stacks allow; the run's stack number
        then only selects its random stream.

    Returns
    -------
    list of pandas.DataFrame
        One log per run, in the schema of ``data/README.md``.
    """
    _check_config(config)
    act = actuator or ActuatorParams.table_i()
    th = thermal or ThermalParams.table_i()
    tr = config.truth
    if isinstance(runs, (str, bytes)) or not hasattr(runs, "__len__") or len(runs) == 0:
        raise ValueError(f"runs must be a non-empty sequence of (stack, trial) pairs, got {runs!r}")
    checked = []
    for run in runs:
        if not hasattr(run, "__len__") or len(run) != 2:
            raise ValueError(f"runs: each run must be a (stack, trial) pair, got {run!r}")
        if compliances_rad_per_nm is None:
            checked.append(_check_run(config, frequency_hz, *run))
        else:
            f = as_positive("frequency_hz", frequency_hz)
            if abs(config.sample_rate_hz / f - round(config.sample_rate_hz / f)) > 1e-9:
                raise ValueError(f"frequency_hz={f!r} Hz gives no whole number of samples per cycle at "
                                 f"sample_rate_hz={config.sample_rate_hz!r}")
            checked.append((f, as_int("stack", run[0], minimum=0), as_int("trial", run[1], minimum=1)))
    f = checked[0][0]
    runs = [(s, t) for _, s, t in checked]
    B = len(runs)
    if compliances_rad_per_nm is None:
        comp = stack_compliances(config)
        alpha_nom = np.array([comp[s]["nominal_rad_per_nm"] for s, _ in runs])
        k_true = np.array([1.0 / comp[s]["true_rad_per_nm"] for s, _ in runs])
    else:
        alpha_nom = np.array([as_positive("compliances_rad_per_nm", a) for a in compliances_rad_per_nm])
        if alpha_nom.size != B:
            raise ValueError(f"compliances_rad_per_nm needs one value per run ({B}), got {alpha_nom.size}")
        k_true = 1.0 / alpha_nom
    rngs = [_trial_rng(config, f, s, t) for s, t in runs]

    r, kt, r0 = act.gear_ratio, act.torque_constant_nm_per_a, act.resistance_ohm
    i_motor = tr.rotor_inertia_kg_m2 + tr.transmission_inertia_kg_m2
    b_total = tr.motor_viscous_nm_s_per_rad + tr.transmission_viscous_nm_s_per_rad
    dt = 1.0 / config.sim_rate_hz
    per_log = int(round(config.sim_rate_hz / config.sample_rate_hz))
    per_ctrl = int(round(config.sim_rate_hz / config.position_loop_hz))
    dt_c = per_ctrl * dt
    w_ref = 2 * math.pi * f
    aq, at = config.position_amplitude_rad, config.torque_amplitude_nm
    total_s = (config.warmup_cycles + config.cycles) / f
    n_steps = int(round(total_s * config.sim_rate_hz))
    log_start = int(round(config.warmup_cycles / f * config.sim_rate_hz))
    n_log = int(round(config.cycles / f * config.sample_rate_hz))

    # gains
    wb = 2 * math.pi * config.sea_loop_bandwidth_hz
    kp_m, kd_m = i_motor * wb**2, 2 * 0.7 * i_motor * wb
    wl = 2 * math.pi * config.load_loop_bandwidth_hz
    kp_l, kd_l = tr.load_inertia_kg_m2 * wl**2, 2 * 0.7 * tr.load_inertia_kg_m2 * wl
    wc = 2 * math.pi * config.current_loop_bandwidth_hz
    kp_c, ki_c = tr.inductance_h * wc, r0 * wc
    q_motor = 2 * math.pi / config.encoder_counts_per_rev
    q_load = q_motor / r  # load motor encoder behind its own 50:1 gear
    filt = math.exp(-2 * math.pi * 150.0 * dt_c)  # velocity-estimate low-pass

    # random per-run offsets: encoder zero and a small start phase jitter of the logging clock
    enc_off_m = np.array([g.uniform(0, q_motor) for g in rngs])
    enc_off_l = np.array([g.uniform(0, q_load) for g in rngs])

    # state
    qm = np.zeros(B); wm = np.zeros(B); ql = np.zeros(B); wlv = np.zeros(B)
    cur = np.zeros(B); integ = np.zeros(B); icmd = np.zeros(B)
    xw = np.zeros(B); xh = np.zeros(B)
    qm_prev_meas = np.zeros(B); ql_prev_meas = np.zeros(B); wm_est = np.zeros(B); wl_est = np.zeros(B)
    tau_load_motor = np.zeros(B)
    stuck = np.ones(B, dtype=bool)
    volt = np.zeros(B)
    logs = {k: np.zeros((n_log, B)) for k in ("qm", "ql", "cur", "futek", "tw", "volt")}
    t_log = np.zeros(n_log)
    ref_q = np.zeros(n_log); ref_t = np.zeros(n_log)
    j = 0
    alpha_cu = th.copper_coefficient_per_k
    report_every = int(config.sim_rate_hz)
    for k in range(n_steps):
        t = k * dt
        if k % per_ctrl == 0:
            s, c = math.sin(w_ref * t), math.cos(w_ref * t)
            qlr, dqlr, ddqlr = aq * s, aq * w_ref * c, -aq * w_ref**2 * s
            taur, dtaur, ddtaur = at * s, at * w_ref * c, -at * w_ref**2 * s
            qm_meas = np.floor((qm + enc_off_m) / q_motor) * q_motor
            ql_meas = np.floor((ql + enc_off_l) / q_load) * q_load
            if k == 0:
                qm_prev_meas, ql_prev_meas = qm_meas, ql_meas
            wm_est = filt * wm_est + (1 - filt) * (qm_meas - qm_prev_meas) / dt_c
            wl_est = filt * wl_est + (1 - filt) * (ql_meas - ql_prev_meas) / dt_c
            qm_prev_meas, ql_prev_meas = qm_meas, ql_meas
            # SEA motor: command the elongation that gives the reference torque with the nominal stack
            qm_des = r * (ql_meas - alpha_nom * taur)
            wm_des = r * (dqlr - alpha_nom * dtaur)
            am_des = r * (ddqlr - alpha_nom * ddtaur)
            tau_cmd = kp_m * (qm_des - qm_meas) + kd_m * (wm_des - wm_est) + i_motor * am_des - taur / r
            icmd = np.clip(tau_cmd / kt, -tr.current_limit_a, tr.current_limit_a)
            # load motor: position loop with acceleration feed-forward; the spring torque is a disturbance
            tau_load_motor = tr.load_inertia_kg_m2 * ddqlr + kp_l * (qlr - ql_meas) + kd_l * (dqlr - wl_est)
            # winding temperature (eq. 6), forward Euler at 1 kHz (time constants are tens of seconds)
            res = r0 * (1 + alpha_cu * xw)
            p = cur**2 * res
            dxw = (p - (xw - xh) / th.r_wh_k_per_w) / th.c_wa_j_per_k
            dxh = ((xw - xh) / th.r_wh_k_per_w - xh / th.r_ha_k_per_w) / th.c_ha_j_per_k
            xw = xw + dt_c * dxw
            xh = xh + dt_c * dxh
        res = r0 * (1 + alpha_cu * xw)
        # current loop (PI with back-EMF feed-forward), saturated at the supply voltage
        err = icmd - cur
        volt_unsat = kp_c * err + integ + kt * wm
        volt = np.clip(volt_unsat, -act.voltage_v, act.voltage_v)
        integ = integ + np.where(volt == volt_unsat, ki_c * err * dt, 0.0)
        # winding electrics, exact for constant voltage over the step
        i_inf = (volt - kt * wm) / res
        cur = i_inf + (cur - i_inf) * np.exp(-res * dt / tr.inductance_h)
        # mechanics: spring, motor with implicit Coulomb friction and stiction
        tau_s = k_true * (ql - qm / r)
        w_free = wm + dt / i_motor * (kt * cur - b_total * wm + tau_s / r)
        limit = np.where(stuck, tr.coulomb_static_nm, tr.coulomb_kinetic_nm) * dt / i_motor
        stick_now = np.abs(w_free) <= limit
        friction = np.where(stick_now, w_free * i_motor / dt, np.sign(w_free) * tr.coulomb_kinetic_nm)
        w_new = np.where(stick_now, 0.0, w_free - np.sign(w_free) * tr.coulomb_kinetic_nm * dt / i_motor)
        acc_m = (w_new - wm) / dt
        wm = w_new
        stuck = stick_now
        qm = qm + dt * wm
        acc_l = (tau_load_motor - tau_s - tr.load_viscous_nm_s_per_rad * wlv) / tr.load_inertia_kg_m2
        wlv = wlv + dt * acc_l
        ql = ql + dt * wlv
        if k >= log_start and (k - log_start) % per_log == 0 and j < n_log:
            futek = tau_s / r - friction - tr.transmission_viscous_nm_s_per_rad * wm - tr.transmission_inertia_kg_m2 * acc_m
            t_log[j] = j / config.sample_rate_hz
            ref_q[j] = aq * math.sin(w_ref * t)
            ref_t[j] = at * math.sin(w_ref * t)
            logs["qm"][j] = np.floor((qm + enc_off_m) / q_motor) * q_motor
            logs["ql"][j] = np.floor((ql + enc_off_l) / q_load) * q_load
            logs["cur"][j] = cur
            logs["futek"][j] = futek
            logs["tw"][j] = th.ambient_temperature_c + xw
            logs["volt"][j] = volt
            j += 1
        if progress is not None and (k + 1) % report_every == 0:
            progress(1.0)
    out = []
    for b, (stack, trial) in enumerate(runs):
        g = rngs[b]
        n = n_log
        df = pd.DataFrame({
            "time_s": t_log,
            "reference_load_position_rad": ref_q,
            "reference_load_torque_nm": ref_t,
            "motor_position_rad": logs["qm"][:, b],
            "load_position_rad": logs["ql"][:, b],
            "motor_current_a": logs["cur"][:, b] + g.normal(0, config.current_noise_a, n),
            "sensor_torque_nm": logs["futek"][:, b] + g.normal(0, config.torque_sensor_noise_nm, n),
            "true_winding_temperature_c": logs["tw"][:, b],
            "true_supply_voltage_v": logs["volt"][:, b],
        })
        df.insert(0, "trial", trial)
        df.insert(0, "stack_springs", stack)
        df.insert(0, "frequency_hz", float(f))
        out.append(df)
    return out


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def write_log(df: pd.DataFrame, path: Path, overwrite: bool = False) -> None:
    """Write one log as deterministic gzip-compressed CSV (no timestamp in the header)."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; pass overwrite=True (--force) to replace it")
    df.to_csv(path, index=False, float_format="%.10g", compression={"method": "gzip", "mtime": 0})


def generate_dataset(out_dir, config: BenchConfig | None = None, overwrite: bool = False, only=None,
                     show_progress: bool = True) -> dict:
    """Simulate the whole data set into ``out_dir`` and write its manifest.

    Parameters
    ----------
    out_dir : path
        Target folder (created). Existing files are never replaced unless
        ``overwrite`` is True.
    config : BenchConfig, optional
        Defaults to :class:`BenchConfig` ().
    only : sequence of (frequency_hz, stack, trial), optional
        Simulate just these runs (no manifest written).
    show_progress : bool
        Show a progress bar on standard error.
    overwrite : bool, default False
        Replace existing files (otherwise refused).

    Returns
    -------
    dict
        The manifest.
    """
    config = BenchConfig() if config is None else config
    _check_config(config)
    overwrite = as_bool("overwrite", overwrite)
    show_progress = as_bool("show_progress", show_progress)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"out_dir {str(out)!r} is an existing file, not a folder")
    if only is None:
        plan = [(f, s, t) for f in config.frequencies_hz for s in config.stacks for t in range(1, config.trials + 1)]
    else:
        plan = []
        for item in only:
            try:
                f, s, t = item
                f, s, t = float(f), int(s), int(t)
            except (TypeError, ValueError):
                raise ValueError(f"only: each run must be (frequency_hz, stack, trial), got {item!r}") from None
            if f not in config.frequencies_hz:
                raise ValueError(f"only: frequency {f:g} Hz is not in the configuration's frequencies_hz "
                                 f"{list(config.frequencies_hz)}")
            if s not in config.stacks:
                raise ValueError(f"only: stack {s} is not in the configuration's stacks {list(config.stacks)}")
            if not 1 <= t <= config.trials:
                raise ValueError(f"only: trial {t} is outside 1..{config.trials} (the configuration's trials)")
            plan.append((f, s, t))
        if not plan:
            raise ValueError("only: no run given")
    targets = [out / trial_filename(f, s, t, config) for f, s, t in plan]
    manifest_path = out / "manifest.json"
    out.mkdir(parents=True, exist_ok=True)
    if not overwrite:
        existing = [p for p in targets if p.exists()] + ([manifest_path] if only is None and manifest_path.exists() else [])
        if existing:
            raise FileExistsError(
                f"{len(existing)} file(s) already exist in {out} (first: {existing[0].name}); "
                "refusing to overwrite them: pass --force (overwrite=True)"
            )
    from tqdm.auto import tqdm

    by_freq = {}
    for f, s, t in plan:
        by_freq.setdefault(f, []).append((s, t))
    total = sum((config.warmup_cycles + config.cycles) / f for f in by_freq)
    bar = tqdm(total=round(total), unit="sim-s", desc="simulating bench", disable=not show_progress, file=sys.stderr)
    t0 = time.perf_counter()
    files = []
    for f, runs in by_freq.items():
        logs = simulate_trials(config, f, runs, progress=bar.update)
        for (s, t), df in zip(runs, logs):
            path = out / trial_filename(f, s, t, config)
            write_log(df, path, overwrite=overwrite)
            files.append({"file": path.name, "frequency_hz": f, "stack_springs": s, "trial": t,
                          "rows": int(len(df)), "sha256": _sha256(path)})
    bar.close()
    elapsed = time.perf_counter() - t0
    manifest = {
        "schema_version": SCHEMA_VERSION,
        "synthetic": True,
        "description": "Simulated bench logs standing in for the non-public measurements of Bolívar-Nieto et al. (IROS 2021)",
        "generator": "seadesign.testbed",
        "command": "python -m seadesign.testbed --out data/bench",
        "config": config.to_dict(),
        "stack_compliances_rad_per_nm": {str(k): v for k, v in stack_compliances(config).items()},
        "packages": {"numpy": np.__version__, "pandas": pd.__version__},
        "generation_time_s": round(elapsed, 1),
        "files": files,
    }
    if only is None:
        with open(manifest_path, "w") as fh:
            json.dump(manifest, fh, indent=2)
            fh.write("\n")
    return manifest


# the command line (python -m seadesign.testbed) lives in seadesign.testbed_cli; importable from here as before
from .testbed_cli import main  # noqa: E402


if __name__ == "__main__":
    raise SystemExit(main())
