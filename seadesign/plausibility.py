"""Plausibility checks: warnings that name the likely cause of a unit mistake.

A value can be valid (positive, finite) and still be a unit mistake: ``max_elongation_rad=15``
(degrees meant) removes the limit, ``max_velocity_rad_per_s=2455`` (rpm meant) is ten times the
motor's no-load speed, ``torque_constant_nm_per_a=140`` (mN·m/A meant) makes the motor a hundred
times stronger, ``body_mass_kg=95000`` (grams meant) scales every torque by a thousand. Each check
here returns the messages of what it found and emits them as :class:`PlausibilityWarning`; none
changes a value or raises.

* :func:`check_limits` — the limits of :func:`~seadesign.design.design_spring`;
* :func:`check_actuator` — an :class:`~seadesign.parameters.ActuatorParams`;
* :func:`check_body_mass` — a body mass;
* :func:`check_gait_columns` — one joint's columns of a gait table (cycle duration, position
  range, torque per kg beyond the human range, velocity against the derivative of position,
  more than one cycle).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

__all__ = ["PlausibilityWarning", "check_limits", "check_actuator", "check_body_mass", "check_gait_columns",
           "count_cycles", "MAX_HUMAN_TORQUE_NM_PER_KG", "MAX_ELONGATION_RAD", "MAX_TORQUE_CONSTANT_NM_PER_A"]

#: Largest joint torque per body mass of human movement [N·m/kg]: sprinting and jumping reach about
#: 4–5 N·m/kg at the ankle and knee; the packaged data peak at 1.8 N·m/kg.
MAX_HUMAN_TORQUE_NM_PER_KG = 6.0
#: Largest plausible elongation of a series spring [rad] (about 115°).
MAX_ELONGATION_RAD = 2.0
#: Largest plausible motor torque constant [N·m/A]: large frameless torque motors reach a few N·m/A.
MAX_TORQUE_CONSTANT_NM_PER_A = 10.0
#: Plausible body masses [kg].
BODY_MASS_RANGE_KG = (5.0, 300.0)
#: Longest plausible gait cycle [s] (a slow stride is about 2 s, a sit-to-stand 3 s).
MAX_CYCLE_S = 10.0
RPM = 2.0 * math.pi / 60.0


class PlausibilityWarning(UserWarning):
    """A value is valid but probably given in the wrong unit; the message names the likely cause."""


def _emit(messages, stacklevel):
    for m in messages:
        warnings.warn(m, PlausibilityWarning, stacklevel=stacklevel + 1)
    return messages


def _number(value):
    if isinstance(value, bool) or value is None:
        return None
    try:
        x = float(value)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def check_limits(actuator=None, *, warn: bool = True, stacklevel: int = 2, **limits) -> list:
    """Messages about the limits of :func:`~seadesign.design.design_spring` that look like unit mistakes.

    Parameters
    ----------
    actuator : ActuatorParams, optional
        Gives the no-load speed :math:`V/k_t` and the voltage the limits are compared with.
    warn : bool, default True
        Emit each message as a :class:`PlausibilityWarning`.
    stacklevel : int, default 2
        Of the warnings (2: the caller of this function).
    **limits
        ``max_elongation_rad``, ``max_velocity_rad_per_s``, ``max_voltage_v``, ``max_torque_nm``
        (others are ignored); ``True``, ``None`` and ``False`` are not checked.

    Returns
    -------
    list of str
    """
    out = []
    e = _number(limits.get("max_elongation_rad"))
    if e is not None and e > MAX_ELONGATION_RAD:
        out.append(f"max_elongation_rad={e:g} is {math.degrees(e):.0f}°, more than a series spring can twist: "
                   f"degrees? ({e:g}° = {math.radians(e):.4g} rad)")
    v = _number(limits.get("max_velocity_rad_per_s"))
    if v is not None and actuator is not None:
        no_load = actuator.voltage_v / actuator.torque_constant_nm_per_a
        if v > 2.0 * no_load:
            hint = (f"rpm? ({v:g} rpm = {v * RPM:.4g} rad/s)" if v * RPM <= 2.0 * no_load
                    else "check the unit")
            out.append(f"max_velocity_rad_per_s={v:g} is {v / no_load:.3g} × the motor's no-load speed at "
                       f"{actuator.voltage_v:g} V (V/k_t = {no_load:.4g} rad/s = {no_load / RPM:.0f} rpm): {hint}")
    elif v is not None and v > 2.0e4:
        out.append(f"max_velocity_rad_per_s={v:g} is {v / RPM:.3g} rpm, faster than any motor: rpm? "
                   f"({v:g} rpm = {v * RPM:.4g} rad/s)")
    u = _number(limits.get("max_voltage_v"))
    if u is not None and u > 1000.0:
        out.append(f"max_voltage_v={u:g} V is above any servo drive's supply: mV? ({u:g} mV = {u / 1e3:g} V)")
    t = _number(limits.get("max_torque_nm"))
    if t is not None and actuator is not None and t > 100.0 * actuator.continuous_torque_nm:
        out.append(f"max_torque_nm={t:g} N·m (a motor-side torque) is {t / actuator.continuous_torque_nm:.3g} × the "
                   f"continuous torque {actuator.continuous_torque_nm:g} N·m: mN·m, or a load-side torque? "
                   f"(divide by the gear ratio {actuator.gear_ratio:g})")
    return _emit(out, stacklevel) if warn else out


def check_actuator(actuator, *, warn: bool = True, stacklevel: int = 2) -> list:
    """Messages about an :class:`~seadesign.parameters.ActuatorParams` whose fields look like unit mistakes.

    Parameters
    ----------
    actuator : ActuatorParams
        The record (its fields are SI: N·m/A, Ω, kg·m², rad/s, V).
    warn : bool, default True
        Emit each message as a :class:`PlausibilityWarning`.
    stacklevel : int, default 2
        Of the warnings.

    Returns
    -------
    list of str
    """
    a = actuator
    out = []
    kt = a.torque_constant_nm_per_a
    if kt > MAX_TORQUE_CONSTANT_NM_PER_A:
        out.append(f"torque_constant_nm_per_a={kt:g} N·m/A is far above any motor's (at most a few N·m/A): mN·m/A? "
                   f"({kt:g} mN·m/A = {kt / 1e3:g} N·m/A)")
    else:
        no_load = a.voltage_v / kt
        if a.max_velocity_rad_per_s > 2.0 * no_load:
            v = a.max_velocity_rad_per_s
            hint = f"rpm? ({v:g} rpm = {v * RPM:.4g} rad/s)" if v * RPM <= 2.0 * no_load else "check the unit"
            out.append(f"max_velocity_rad_per_s={v:g} is {v / no_load:.3g} × the no-load speed at voltage_v="
                       f"{a.voltage_v:g} V (V/k_t = {no_load:.4g} rad/s = {no_load / RPM:.0f} rpm): {hint}")
    if a.resistance_ohm > 100.0:
        out.append(f"resistance_ohm={a.resistance_ohm:g} Ω is above a servo motor's winding: mΩ? "
                   f"({a.resistance_ohm:g} mΩ = {a.resistance_ohm / 1e3:g} Ω)")
    if a.inertia_kg_m2 > 0.01:
        out.append(f"inertia_kg_m2={a.inertia_kg_m2:g} kg·m² is above a servo rotor's: kg·cm² or g·cm²? "
                   f"({a.inertia_kg_m2:g} kg·cm² = {a.inertia_kg_m2 * 1e-4:g} kg·m²)")
    if a.voltage_v > 1000.0:
        out.append(f"voltage_v={a.voltage_v:g} V is above any servo drive's supply: mV? ({a.voltage_v / 1e3:g} V)")
    return _emit(out, stacklevel) if warn else out


def check_body_mass(body_mass_kg, *, name: str = "body_mass_kg", warn: bool = True, stacklevel: int = 2) -> list:
    """Messages about a body mass outside the human range.

    Parameters
    ----------
    body_mass_kg : float
        [kg].
    name : str, default "body_mass_kg"
        The argument's name in the messages.
    warn : bool, default True
        Emit each message as a :class:`PlausibilityWarning`.
    stacklevel : int, default 2
        Of the warnings.
    """
    m = _number(body_mass_kg)
    out = []
    lo, hi = BODY_MASS_RANGE_KG
    if m is not None and m > hi:
        out.append(f"{name}={m:g} is {m / 1e3:g} t, not a person's mass: grams? ({m:g} g = {m / 1e3:g} kg)")
    elif m is not None and 0 < m < lo and m != 1.0:  # 1 kg: the per-kg trajectory (torque per body mass), on purpose
        out.append(f"{name}={m:g} kg is below any person's mass (at least {lo:g} kg): tonnes or the wrong column?")
    return _emit(out, stacklevel) if warn else out


def count_cycles(x, k: int | None = None) -> int:
    """How many periods a signal holds: its dominant harmonic, confirmed by the signal repeating itself.

    Returns ``k`` when the signal repeats after ``n/k`` samples (correlation above 0.8), 1 otherwise;
    ``k`` defaults to the dominant harmonic of the spectrum.

    Parameters
    ----------
    x : array_like
        Samples (the first not repeated at the end).
    k : int, optional
        The number of periods to test (e.g. the count found in another signal of the same log).
    """
    x = np.asarray(x, dtype=float)
    if x.size < 16 or np.ptp(x) == 0:
        return 1
    if k is None:
        spectrum = np.abs(np.fft.rfft(x - x.mean()))
        k = int(np.argmax(spectrum[1:])) + 1 if spectrum.size > 1 else 1
    if k < 2 or x.size // k < 4:
        return 1
    lag = int(round(x.size / k))
    a, b = x[:-lag] - x.mean(), x[lag:] - x.mean()
    norm = math.sqrt(float(np.dot(a, a)) * float(np.dot(b, b)))
    return k if norm > 0 and float(np.dot(a, b)) / norm > 0.8 else 1


def check_gait_columns(time_s, position_rad, torque, velocity_rad_per_s=None, *, per_kg: bool = True,
                       body_mass_kg=None, where: str = "", warn: bool = True, stacklevel: int = 2) -> list:
    """File checks of one joint's gait columns (in the units the reader assumed).

    Parameters
    ----------
    time_s, position_rad : array_like
        One joint's time [s] and position [rad] as read.
    torque : array_like
        Its torque: [N·m/kg] when ``per_kg``, else [N·m] (then ``body_mass_kg`` gives the per-kg peak).
    velocity_rad_per_s : array_like, optional
        A velocity column [rad/s], compared with the derivative of position (:func:`numpy.gradient`).
    per_kg : bool, default True
        Whether ``torque`` is per kg of body mass.
    body_mass_kg : float, optional
        For the per-kg peak of an absolute torque.
    where : str
        Prefix of the messages (the file and its columns).
    warn : bool, default True
        Emit each message as a :class:`PlausibilityWarning`.
    stacklevel : int, default 2
        Of the warnings.

    Returns
    -------
    list of str
        One message per finding: a cycle longer than ``MAX_CYCLE_S`` (time in percent?), a position
        range above π (degrees?), a torque per kg above ``MAX_HUMAN_TORQUE_NM_PER_KG`` (already in
        N·m?), a velocity column that is not the derivative of position (with the ratio and its
        likely cause), more than one cycle.
    """
    t = np.asarray(time_s, dtype=float)
    q = np.asarray(position_rad, dtype=float)
    tau = np.asarray(torque, dtype=float)
    pre = f"{where}: " if where else ""
    out = []
    span = float(t[-1] - t[0]) * t.size / max(t.size - 1, 1)
    if span > MAX_CYCLE_S:
        guess = ("percent of the cycle? (give the stride time or the cadence)" if 90 <= span <= 110
                 else "milliseconds or percent of the cycle?")
        out.append(f"{pre}the time column spans {span:.4g} s for one cycle (a stride takes about 1 s): {guess}")
    if np.ptp(q) > math.pi:
        out.append(f"{pre}the position spans {np.ptp(q):.4g} rad = {math.degrees(np.ptp(q)):.0f}°, more than a joint "
                   f"moves: degrees? ({np.ptp(q):.4g}° = {math.radians(np.ptp(q)):.4g} rad)")
    peak = float(np.max(np.abs(tau))) if tau.size else 0.0
    per = peak if per_kg else (peak / body_mass_kg if body_mass_kg else None)
    if per is not None and per > MAX_HUMAN_TORQUE_NM_PER_KG:
        if per_kg:
            out.append(f"{pre}the torque peaks at {peak:.4g} N·m/kg, beyond the human range (at most about "
                       f"{MAX_HUMAN_TORQUE_NM_PER_KG:g} N·m/kg): already in N·m? (then do not scale it by a body mass)")
        else:
            out.append(f"{pre}the torque peaks at {peak:.4g} N·m = {per:.4g} N·m/kg for {body_mass_kg:g} kg, beyond the "
                       f"human range (about {MAX_HUMAN_TORQUE_NM_PER_KG:g} N·m/kg): N·m/kg scaled twice, or N·mm?")
    if velocity_rad_per_s is not None and t.size >= 3:
        v = np.asarray(velocity_rad_per_s, dtype=float)
        dq = np.gradient(q, t)
        nv, nd = float(np.sqrt(np.mean(v * v))), float(np.sqrt(np.mean(dq * dq)))
        if nd > 0 and nv > 0:
            err = float(np.sqrt(np.mean((v - dq) ** 2))) / nv
            if err > 0.2:
                ratio = nv / nd
                if abs(ratio / (180 / math.pi) - 1) < 0.1:
                    cause = "the position is in radians and the velocity in degrees per second?"
                elif abs(ratio * 180 / math.pi - 1) < 0.1:
                    cause = "the position is in degrees and the velocity in rad/s? (give the position's unit)"
                elif ratio > 5 or ratio < 0.2:
                    cause = "the time is not in seconds, or position and velocity use different units?"
                elif abs(ratio - 1) < 0.2:
                    cause = "a different joint, sign or phase?"
                else:
                    cause = "inconsistent columns"
                out.append(f"{pre}the velocity column is not the derivative of the position (RMS {nv:.4g} against "
                           f"{nd:.4g} rad/s, ratio {ratio:.3g}; relative error {err:.0%}): {cause}")
    k = max(count_cycles(q), 1)
    if k > 1 and count_cycles(tau, k) == k:
        out.append(f"{pre}the columns hold {k} cycles, not one: every energy per cycle would be {k} × too large "
                   "(keep one cycle, or import with seadesign.importer.import_gait(..., cycles='average'))")
    return _emit(out, stacklevel) if warn else out
