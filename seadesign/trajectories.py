"""Load trajectories: the kinematics and kinetics the SEA must produce.

A :class:`LoadTrajectory` holds uniformly sampled time, load position,
velocity, acceleration, load torque and its first two derivatives. The design
model (Sec. II-B) takes the load trajectory as known; its energy expression
(eq. 9) assumes the trajectory is periodic (assumption 2 of Sec. II-B.2).

Samples are periodic in the sense ``t_k = t_0 + k Δt``, ``k = 0 … n-1``, with
the period ``n Δt``: the start is *not* repeated at the end.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ._checks import MAX_MAGNITUDE, as_bool, as_array, as_bounded, as_float, as_int, as_positive, same_length

__all__ = ["LoadTrajectory", "OpenCycleWarning", "spectral_derivatives", "cycle_gap", "slope_gap"]

MIN_SAMPLES = 8
#: Largest number of samples :meth:`LoadTrajectory.sinusoid` and :meth:`LoadTrajectory.repeated` generate
#: (a memory guard: seven float arrays of this length take 0.56 GB; 10**7 samples at 300 Hz are 9 hours).
MAX_SAMPLES = 10**7
#: Fewest samples per dominant period for which :meth:`LoadTrajectory.from_samples` checks the closure of a
#: signal (:func:`cycle_gap` and :func:`slope_gap`): both extrapolate the last samples with a quadratic,
#: whose error on a coarser cycle is itself several percent of the range (9 % for a sine sampled 8 times
#: per period), so a coarse cycle is taken as periodic as given.
MIN_SAMPLES_PER_PERIOD_FOR_CLOSURE = 32


class OpenCycleWarning(UserWarning):
    """The end of a trajectory does not meet its start (assumption 2 of Sec. II-B.2)."""


def spectral_derivatives(x, dt_s: float, max_harmonic: int | None = None):
    """First and second derivative of one period of a periodic signal via the FFT.

    Parameters
    ----------
    x : array_like
        One period of samples (the first sample not repeated at the end).
    dt_s : float
        Sample period [s].
    max_harmonic : int, optional
        Keep harmonics ``0 … max_harmonic`` only (a low-pass for noisy logs);
        the signal itself is then also returned smoothed, so that the three
        outputs are consistent.

    Returns
    -------
    x_smooth, dx, ddx : ndarray
        The (possibly smoothed) signal and its derivatives [unit/s, unit/s²].

    Notes
    -----
    The Nyquist bin of an even-length signal is dropped from the derivatives,
    which keeps them real and makes the discrete sums
    :math:`\\sum x\\dot x` vanish to machine precision, the discrete form of
    :math:`\\oint x\\,dx = 0` used in the derivation of eq. 9.
    """
    x = as_array("x", x, min_length=2, max_abs=MAX_MAGNITUDE)
    dt_s = as_positive("dt_s", dt_s)
    if max_harmonic is not None:
        max_harmonic = as_int("max_harmonic", max_harmonic, minimum=0)
    n = x.size
    spectrum = np.fft.rfft(x)
    k = np.arange(spectrum.size)
    keep = np.ones(spectrum.size, dtype=bool)
    if n % 2 == 0:
        keep[-1] = False
    if max_harmonic is not None:
        keep &= k <= max_harmonic
        x = np.fft.irfft(np.where(k <= max_harmonic, spectrum, 0.0), n)
    with np.errstate(over="ignore", invalid="ignore"):
        omega = 2.0 * np.pi * k / (n * dt_s)
        d1 = np.fft.irfft(np.where(keep, 1j * omega * spectrum, 0.0), n)
        d2 = np.fft.irfft(np.where(keep, -(omega**2) * spectrum, 0.0), n)
    if not (np.all(np.isfinite(d2)) and np.max(np.abs(d2), initial=0.0) <= MAX_MAGNITUDE):
        raise ValueError(f"x (peak {np.max(np.abs(x)):g}) sampled at dt_s={dt_s!r} has derivatives above "
                         f"{MAX_MAGNITUDE:g} in magnitude (they would overflow in the model)")
    return x, d1, d2


def _dominant_harmonic(x: np.ndarray) -> int:
    """Index of the largest non-constant FFT bin of ``x`` (the number of periods ``x`` holds), at least 1."""
    spectrum = np.abs(np.fft.rfft(x - x.mean()))
    return int(np.argmax(spectrum[1:])) + 1 if spectrum.size > 1 else 1


def cycle_gap(x) -> float:
    """How far the end of one period misses its start.

    Extrapolates the last three samples one step (quadratically) and returns
    the distance to the first sample, relative to the signal's range (0 for a
    closed cycle).

    Parameters
    ----------
    x : array_like
        One or more periods of samples (the first not repeated at the end), at least 3.
    """
    x = as_array("x", x, min_length=3, max_abs=MAX_MAGNITUDE)
    span = np.ptp(x)
    if span == 0.0:
        return 0.0
    predicted = 3.0 * x[-1] - 3.0 * x[-2] + x[-3]
    return float(abs(predicted - x[0]) / span)


def slope_gap(x, window: int | None = None) -> float:
    """How far the slope at the end of one period misses the slope at its start.

    Fits a quadratic to the last and to the first ``window`` samples
    (default: a fortieth of the dominant period, at least 4), evaluates both slopes at the wrap point and
    returns their difference relative to the signal's peak slope (the largest
    ``window``-sample difference per sample, which averages out noise). 0 for
    a smooth closed cycle; 2 for half a sine cycle.

    Parameters
    ----------
    x : array_like
        One or more periods of samples (the first not repeated at the end), at least 6.
    window : int, optional
        Samples per side of the fits, from 3 to half the number of samples.
        The default is clipped to that range.

    Raises
    ------
    ValueError
        ``window`` outside 3 … ``len(x) // 2``.
    """
    x = as_array("x", x, min_length=6, max_abs=MAX_MAGNITUDE)
    n = x.size
    if window is None:  # a fortieth of the dominant period (a log may hold many cycles)
        k = min(max(4, n // (40 * _dominant_harmonic(x))), n // 2)
    else:
        k = as_int("window", window, minimum=3)
        if k > n // 2:
            raise ValueError(f"window must be at most half the number of samples ({n // 2}), got {k}")
    if np.ptp(x) == 0.0:
        return 0.0
    u_end = np.arange(-k, 0, dtype=float)  # samples before the wrap point (t = n ≡ 0)
    u_start = np.arange(0, k, dtype=float)
    slope_end = np.polyfit(u_end, x[-k:], 2)[1]
    slope_start = np.polyfit(u_start, x[:k], 2)[1]
    scale = float(np.max(np.abs(x[k:] - x[:-k]))) / k
    if scale == 0.0:  # x repeats exactly every k samples: use the steepest one-sample step
        scale = float(np.max(np.abs(np.diff(x))))
    return float(abs(slope_end - slope_start) / scale)


def _coarse_closure(x):
    """(value, slope) closure of a coarsely sampled cycle: wrap step and wrap curvature over twice the others'."""
    x = np.asarray(x, dtype=float)
    d = np.diff(x)
    wrap = x[0] - x[-1]
    scale = max(float(np.max(np.abs(d))), 1e-300 + 1e-12 * float(np.ptp(x)))
    if np.ptp(x) == 0:
        return 0.0, 0.0
    gap = abs(wrap) / (2.0 * scale)
    dd = np.diff(d)
    wrap_dd = np.array([wrap - d[-1], d[0] - wrap])  # second differences at the last and the first sample
    inner = float(np.max(np.abs(dd))) if dd.size else 0.0
    kink = float(np.max(np.abs(wrap_dd))) / (2.0 * inner) if inner > 0 else (0.0 if np.all(wrap_dd == 0) else np.inf)
    return gap, kink


def _close_cycle(x):
    """Subtract the linear drift that makes the extrapolated end meet the start."""
    n = x.size
    drift = (3.0 * x[-1] - 3.0 * x[-2] + x[-3]) - x[0]
    return x - drift * np.arange(n) / n


@dataclass(frozen=True, eq=False)
class LoadTrajectory:
    """Uniformly sampled load kinematics and kinetics.

    Parameters
    ----------
    time_s : array_like
        Sample times, uniform and increasing [s].
    position_rad : array_like
        Load position :math:`q_l` [rad].
    velocity_rad_per_s : array_like
        Load velocity :math:`\\dot q_l` [rad/s].
    acceleration_rad_per_s2 : array_like
        Load acceleration :math:`\\ddot q_l` [rad/s²].
    torque_nm : array_like
        Load torque :math:`\\tau_l` (= spring torque :math:`\\tau_s`) [N·m].
    torque_rate_nm_per_s : array_like
        :math:`\\dot\\tau_l` [N·m/s].
    torque_accel_nm_per_s2 : array_like
        :math:`\\ddot\\tau_l` [N·m/s²].
    periodic : bool, default True
        Whether the samples are one or more whole periods (eq. 9 needs it).
    label : str, default ""
        A short name shown in plots and tables.
    """

    time_s: np.ndarray
    position_rad: np.ndarray
    velocity_rad_per_s: np.ndarray
    acceleration_rad_per_s2: np.ndarray
    torque_nm: np.ndarray
    torque_rate_nm_per_s: np.ndarray
    torque_accel_nm_per_s2: np.ndarray
    periodic: bool = True
    label: str = ""

    _ARRAYS = (
        "time_s",
        "position_rad",
        "velocity_rad_per_s",
        "acceleration_rad_per_s2",
        "torque_nm",
        "torque_rate_nm_per_s",
        "torque_accel_nm_per_s2",
    )

    def __post_init__(self):
        arrays = {}
        for name in self._ARRAYS:
            arrays[name] = as_array(name, getattr(self, name), min_length=MIN_SAMPLES, max_abs=MAX_MAGNITUDE)
        same_length(**arrays)
        # one read-only (7, n) block whose rows are the fields: the last five are the channels
        # that eqs. 7, 1 and 5 are linear in (seadesign.affine.CHANNELS), a view without a copy
        block = np.empty((len(self._ARRAYS), arrays["time_s"].size))
        for k, name in enumerate(self._ARRAYS):
            block[k] = arrays[name]
        block.flags.writeable = False
        for k, name in enumerate(self._ARRAYS):
            object.__setattr__(self, name, block[k])
        object.__setattr__(self, "_block", block)
        steps = np.diff(self.time_s)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0])
            raise ValueError(
                f"time_s must be strictly increasing; time_s[{i}]={self.time_s[i]!r} "
                f"is followed by {self.time_s[i + 1]!r}"
            )
        dt = steps.mean()
        if np.max(np.abs(steps - dt)) > 1e-4 * dt:  # relative only: an absolute slack would pass any tiny steps
            i = int(np.argmax(np.abs(steps - dt)))
            raise ValueError(
                f"time_s must be uniformly sampled; step {i} is {steps[i]!r} s, the mean step is {dt!r} s"
            )
        object.__setattr__(self, "periodic", as_bool("periodic", self.periodic))
        if not isinstance(self.label, str):
            raise TypeError(f"label must be a str, got {self.label!r}")

    # ------------------------------------------------------------------ properties
    @property
    def n_samples(self) -> int:
        """Number of samples :math:`n`."""
        return int(self.time_s.size)

    @property
    def dt_s(self) -> float:
        """Sample period :math:`\\Delta t` [s]."""
        return float((self.time_s[-1] - self.time_s[0]) / (self.n_samples - 1))

    @property
    def duration_s(self) -> float:
        """Covered duration :math:`n\\Delta t` [s] (the period for one cycle)."""
        return self.n_samples * self.dt_s

    # ------------------------------------------------------------------ constructors
    @classmethod
    def sinusoid(
        cls,
        frequency_hz: float,
        position_amplitude_rad: float = 0.04,
        torque_amplitude_nm: float = 5.0,
        sample_rate_hz: float = 300.0,
        cycles: int = 1,
        torque_phase_rad: float = 0.0,
    ) -> "LoadTrajectory":
        """The paper's sinusoidal bench task (eq. 11).

        :math:`q_l(t) = A_q \\sin(2\\pi f_l t)`, :math:`\\tau_l(t) = A_\\tau \\sin(2\\pi f_l t + \\varphi)`
        with analytic derivatives.

        Parameters
        ----------
        frequency_hz : float
            Load frequency :math:`f_l` [Hz]; the paper uses 1, 2 and 4 Hz.
        position_amplitude_rad : float, default 0.04
            :math:`A_q` [rad].
        torque_amplitude_nm : float, default 5.0
            :math:`A_\\tau` [N·m].
        sample_rate_hz : float, default 300.0
            Sample rate [Hz] (the bench logged at 300 Hz). Must give a whole
            number of samples per cycle.
        cycles : int, default 1
            Number of whole periods.
        torque_phase_rad : float, default 0.0
            Phase of torque relative to position [rad] (0 in eq. 11).
        """
        f = as_positive("frequency_hz", frequency_hz)
        aq = as_bounded("position_amplitude_rad", position_amplitude_rad)
        at = as_bounded("torque_amplitude_nm", torque_amplitude_nm)
        fs = as_positive("sample_rate_hz", sample_rate_hz)
        cycles = as_int("cycles", cycles, minimum=1)
        phase = as_float("torque_phase_rad", torque_phase_rad)
        per_cycle = fs / f
        if not per_cycle * cycles <= MAX_SAMPLES:
            raise ValueError(f"frequency_hz={f!r} at sample_rate_hz={fs!r} over cycles={cycles} needs "
                             f"{per_cycle * cycles:.3g} samples; at most MAX_SAMPLES={MAX_SAMPLES:g} are supported")
        if abs(per_cycle - round(per_cycle)) > 1e-9 * per_cycle:
            raise ValueError(
                f"sample_rate_hz / frequency_hz must be a whole number of samples per cycle, "
                f"got {fs!r} / {f!r} = {per_cycle!r}"
            )
        w = 2.0 * np.pi * f
        for name, amp in (("position_amplitude_rad", aq), ("torque_amplitude_nm", at)):
            if abs(amp) * max(1.0, w) ** 2 > MAX_MAGNITUDE:
                raise ValueError(f"{name}={amp!r} at frequency_hz={f!r} gives a second derivative above "
                                 f"{MAX_MAGNITUDE:g} in magnitude (it would overflow in the model)")
        n = int(round(per_cycle)) * cycles
        if n < MIN_SAMPLES:
            raise ValueError(f"frequency_hz={f!r} at sample_rate_hz={fs!r} gives only {n} samples; at least {MIN_SAMPLES} "
                             "are needed")
        t = np.arange(n) / fs
        s, c = np.sin(w * t), np.cos(w * t)
        st, ct = np.sin(w * t + phase), np.cos(w * t + phase)
        return cls(
            time_s=t,
            position_rad=aq * s,
            velocity_rad_per_s=aq * w * c,
            acceleration_rad_per_s2=-aq * w**2 * s,
            torque_nm=at * st,
            torque_rate_nm_per_s=at * w * ct,
            torque_accel_nm_per_s2=-at * w**2 * st,
            periodic=True,
            label=f"sinusoid {f:g} Hz",
        )

    @classmethod
    def from_samples(
        cls,
        time_s,
        position_rad,
        torque_nm,
        periodic: bool = True,
        *,
        max_harmonic: int | None = None,
        smoothing_window: int = 11,
        closure_tolerance: float = 0.01,
        slope_tolerance: float = 0.25,
        allow_open: bool = False,
        label: str = "",
    ) -> "LoadTrajectory":
        """Build a trajectory from measured position and torque, differentiating them.

        Parameters
        ----------
        time_s, position_rad, torque_nm : array_like
            Uniform samples [s], [rad], [N·m].
        periodic : bool, default True
            If True the samples are whole periods and are differentiated
            spectrally (FFT); this is exact for band-limited periodic data and
            keeps the discrete identities behind eq. 9. If False a
            Savitzky–Golay smoothing differentiator (cubic, ``smoothing_window``
            samples) is used, which tolerates noise but does not assume
            periodicity (eq. 9 then only approximates the energy).
        max_harmonic : int, optional
            With ``periodic=True``: keep only harmonics up to this order (a
            low-pass for noisy bench logs: the derivative of quantised encoder
            data is otherwise dominated by noise). Position and torque are
            smoothed with the same filter.
        smoothing_window : int, default 11
            Window length of the Savitzky–Golay differentiator (odd, at least
            5; at most the number of samples when ``periodic=False``, where it
            is used). Checked whatever ``periodic`` is.
        closure_tolerance : float, default 0.01
            Largest allowed gap between the extrapolated end and the start of
            the cycle, relative to the signal's range (see :func:`cycle_gap`).
        slope_tolerance : float, default 0.25
            Largest allowed mismatch between the slope at the end and at the
            start of the cycle, relative to the signal's peak slope (see
            :func:`slope_gap`): half a sine cycle closes in value but not in
            slope (a 200 % mismatch).

            A signal whose dominant period holds fewer than
            ``MIN_SAMPLES_PER_PERIOD_FOR_CLOSURE`` samples is too coarse to
            extrapolate; its closure is judged instead by the step across the
            wrap, which must not exceed twice the largest other step (value), and
            the second difference across the wrap, which must not exceed twice
            the largest other one (slope): an 8-sample sine is a cycle, a ramp or
            half a sine is not.
        allow_open : bool, default False
            If False an open cycle raises ``ValueError``. If True it is closed
            by removing a linear drift, with an :class:`OpenCycleWarning`.
        label : str
            Name shown in plots.
        """
        t = as_array("time_s", time_s, min_length=MIN_SAMPLES, max_abs=MAX_MAGNITUDE)
        q = as_array("position_rad", position_rad, min_length=MIN_SAMPLES, max_abs=MAX_MAGNITUDE)
        tau = as_array("torque_nm", torque_nm, min_length=MIN_SAMPLES, max_abs=MAX_MAGNITUDE)
        same_length(time_s=t, position_rad=q, torque_nm=tau)
        tol = as_positive("closure_tolerance", closure_tolerance)
        slope_tol = as_positive("slope_tolerance", slope_tolerance)
        periodic = as_bool("periodic", periodic)
        allow_open = as_bool("allow_open", allow_open)
        if max_harmonic is not None:
            max_harmonic = as_int("max_harmonic", max_harmonic, minimum=1)
        w = as_int("smoothing_window", smoothing_window, minimum=5)
        if w % 2 == 0:
            raise ValueError(f"smoothing_window must be odd, got {w}")
        if not isinstance(label, str):
            raise TypeError(f"label must be a str, got {label!r}")
        steps = np.diff(t)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0])
            raise ValueError(f"time_s must be strictly increasing; time_s[{i}]={t[i]!r}, time_s[{i + 1}]={t[i + 1]!r}")
        dt = float((t[-1] - t[0]) / (t.size - 1))
        if periodic:
            signals = (("position_rad", q), ("torque_nm", tau))
            fine = {k: x for k, x in signals if x.size // _dominant_harmonic(x) >= MIN_SAMPLES_PER_PERIOD_FOR_CLOSURE}
            coarse = {k: x for k, x in signals if k not in fine}
            open_ones = {k: v for k, v in ((k, cycle_gap(x)) for k, x in fine.items()) if v > tol}
            kinked = {k: v for k, v in ((k, slope_gap(x)) for k, x in fine.items()) if v > slope_tol}
            for k, x in coarse.items():  # too few samples to extrapolate: compare the wrap with the other steps
                gap, kink = _coarse_closure(x)
                if gap > 1.0:
                    open_ones[k] = abs(float(x[0] - x[-1])) / float(np.ptp(x))  # shown relative to the range
                elif kink > 1.0:
                    kinked[k] = kink
            if open_ones or kinked:
                shown = ", ".join([f"{k} misses its start by {100 * v:.1f} % of its range" for k, v in open_ones.items()]
                                  + [f"the slope of {k} at the end misses the slope at the start by {100 * v:.0f} % "
                                     f"(slope_tolerance={slope_tol:g})" for k, v in kinked.items()])
                if not allow_open:
                    raise ValueError(
                        f"the trajectory is not periodic: {shown} (closure_tolerance={tol:g}); "
                        "eq. 9 assumes equal initial and final kinematics and kinetics. "
                        "Pass allow_open=True to close it by removing a linear drift."
                    )
                warnings.warn(f"open cycle closed by removing a linear drift: {shown}", OpenCycleWarning, stacklevel=2)
                if "position_rad" in open_ones:
                    q = _close_cycle(q)
                if "torque_nm" in open_ones:
                    tau = _close_cycle(tau)
            q, dq, ddq = spectral_derivatives(q, dt, max_harmonic)
            tau, dtau, ddtau = spectral_derivatives(tau, dt, max_harmonic)
        else:
            if w > t.size:
                raise ValueError(f"smoothing_window must be at most the number of samples ({t.size}), got {w}")
            from scipy.signal import savgol_filter  # here: importing scipy.signal costs ~3 s of CPU per process

            dq = savgol_filter(q, w, 3, deriv=1, delta=dt, mode="interp")
            ddq = savgol_filter(q, w, 3, deriv=2, delta=dt, mode="interp")
            dtau = savgol_filter(tau, w, 3, deriv=1, delta=dt, mode="interp")
            ddtau = savgol_filter(tau, w, 3, deriv=2, delta=dt, mode="interp")
        return cls(t, q, dq, ddq, tau, dtau, ddtau, periodic=bool(periodic), label=label)

    # ------------------------------------------------------------------ transforms
    def scaled(self, position_scale: float = 1.0, torque_scale: float = 1.0, time_scale: float = 1.0,
               label: str | None = None) -> "LoadTrajectory":
        """A copy with position, torque and time scaled.

        ``time_scale > 1`` slows the task down (e.g. a slower walking speed):
        velocities divide by ``time_scale``, accelerations by its square.

        Parameters
        ----------
        position_scale : float, default 1
            Factor on position, velocity and acceleration [-].
        torque_scale : float, default 1
            Factor on torque and its derivatives [-] (e.g. body mass).
        time_scale : float, default 1
            Factor on time [-], positive; above 1 slows the task down.
        label : str, optional
            Label of the copy; the original's by default.

        Raises
        ------
        ValueError
            A scale that is not finite (``time_scale`` not positive), or that
            takes a scaled sample above ``seadesign._checks.MAX_MAGNITUDE``
            (the message names the scale).
        """
        a = as_float("position_scale", position_scale)
        b = as_float("torque_scale", torque_scale)
        s = as_positive("time_scale", time_scale)
        if label is not None and not isinstance(label, str):
            raise TypeError(f"label must be a str, got {label!r}")
        peak = lambda *arrays: max(float(np.max(np.abs(x))) for x in arrays)  # noqa: E731
        with np.errstate(over="ignore"):
            reach = {"time_scale": peak(self.time_s) * s,
                     "position_scale": abs(a) * peak(self.position_rad, self.velocity_rad_per_s / s,
                                                     self.acceleration_rad_per_s2 / s**2),
                     "torque_scale": abs(b) * peak(self.torque_nm, self.torque_rate_nm_per_s / s,
                                                   self.torque_accel_nm_per_s2 / s**2)}
        for name, value in reach.items():
            if not value <= MAX_MAGNITUDE:
                raise ValueError(f"{name} (position_scale={a!r}, torque_scale={b!r}, time_scale={s!r}) takes a "
                                 f"sample to {value:g}, above {MAX_MAGNITUDE:g} in magnitude (it would overflow in "
                                 "the model)")
        return LoadTrajectory(
            self.time_s * s,
            a * self.position_rad,
            a * self.velocity_rad_per_s / s,
            a * self.acceleration_rad_per_s2 / s**2,
            b * self.torque_nm,
            b * self.torque_rate_nm_per_s / s,
            b * self.torque_accel_nm_per_s2 / s**2,
            periodic=self.periodic,
            label=self.label if label is None else label,
        )

    def repeated(self, cycles: int) -> "LoadTrajectory":
        """The trajectory repeated ``cycles`` times back to back.

        Parameters
        ----------
        cycles : int
            Repetitions, at least 1; at most ``MAX_SAMPLES`` samples in all.
        """
        cycles = as_int("cycles", cycles, minimum=1)
        if self.n_samples * cycles > MAX_SAMPLES:
            raise ValueError(f"cycles={cycles} repeats {self.n_samples} samples into {self.n_samples * cycles:.3g}; "
                             f"at most MAX_SAMPLES={MAX_SAMPLES:g} are supported")
        t = self.time_s[0] + self.dt_s * np.arange(self.n_samples * cycles)
        tile = lambda a: np.tile(a, cycles)  # noqa: E731
        return LoadTrajectory(
            t, tile(self.position_rad), tile(self.velocity_rad_per_s), tile(self.acceleration_rad_per_s2),
            tile(self.torque_nm), tile(self.torque_rate_nm_per_s), tile(self.torque_accel_nm_per_s2),
            periodic=self.periodic, label=self.label,
        )

    def __repr__(self) -> str:
        return (
            f"LoadTrajectory({self.label!r}, n={self.n_samples}, dt={self.dt_s:.4g} s, "
            f"duration={self.duration_s:.4g} s, periodic={self.periodic})"
        )
