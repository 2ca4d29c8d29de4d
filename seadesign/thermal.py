"""Thermal model of the motor winding (eq. 6, Fig. 2, Fig. 5).

Two nodes, winding :math:`T_w` and housing :math:`T_h`, driven by Joule heat
:math:`P_{loss} = i_m^2 R_m(T_w)` with
:math:`R_m = R_{m@a}(1 + \\alpha_{Cu}(T_w - T_a))`:

.. math::
    P_{loss} = \\frac{T_w - T_h}{R_{wh}} + C_{wa}\\frac{d(T_w - T_a)}{dt},\\qquad
    \\frac{T_w - T_h}{R_{wh}} = \\frac{T_h - T_a}{R_{ha}} + C_{ha}\\frac{d(T_h - T_a)}{dt}.

With the current held over each sample interval (zero-order hold) the
network is linear in the temperature rise, so :func:`winding_temperature`
propagates it *exactly* with the matrix exponential of each interval: it is as
accurate for a 300 Hz log as for one step of an hour at constant current.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import MAX_MAGNITUDE, as_array, as_bounded, as_float, as_int, as_nonnegative, as_positive, same_length
from .parameters import ActuatorParams, ThermalParams

__all__ = ["ThermalResult", "ThermalRunawayError", "MODEL_CEILING_C", "ABSOLUTE_ZERO_C", "runaway_current_a", "winding_temperature", "winding_temperature_constant_current", "steady_state_temperature"]


@dataclass(frozen=True, eq=False)
class ThermalResult:
    """Temperatures over time.

    Attributes
    ----------
    time_s : ndarray
        Sample times [s].
    winding_c, housing_c : ndarray
        Winding and housing temperature [°C].
    resistance_ohm : ndarray
        Winding resistance at each sample [Ω].
    """

    time_s: np.ndarray
    winding_c: np.ndarray
    housing_c: np.ndarray
    resistance_ohm: np.ndarray

    @property
    def max_rise_k(self) -> float:
        """Largest winding temperature change from the first sample [K]."""
        return float(np.max(np.abs(self.winding_c - self.winding_c[0])))


#: Winding temperature above which eq. 6 is no longer a model of a motor [°C]: the
#: enamel and then the copper fail long before; reaching it means thermal runaway.
MODEL_CEILING_C = 1000.0
#: Absolute zero [°C]: no initial temperature may lie below it.
ABSOLUTE_ZERO_C = -273.15


class ThermalRunawayError(ValueError):
    """Eq. 6 runs away: the winding passes ``MODEL_CEILING_C`` (or has no steady state).

    A subclass of :class:`ValueError`, so that a caller that reports runaway as a value
    (e.g. ``inf`` °C in a table) catches *only* this, never a malformed argument.
    """


def _check_records(actuator, thermal) -> None:
    """Raise ``TypeError`` naming ``actuator`` or ``thermal`` when it is not the right record."""
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    if not isinstance(thermal, ThermalParams):
        raise TypeError(f"thermal must be a ThermalParams, got {type(thermal).__name__}")


def _rounded(x: np.ndarray) -> np.ndarray:
    """``x`` rounded to 12 significant digits of its largest magnitude (merges equal steps; never overflows)."""
    scale = float(np.max(np.abs(x))) if x.size else 0.0
    return x if scale == 0.0 else np.round(x / scale, 12) * scale


def runaway_current_a(actuator: ActuatorParams, thermal: ThermalParams) -> float:
    r"""Constant current above which eq. 6 has no steady state (thermal runaway) [A].

    Notes
    -----
    With :math:`R_m = R_{m@a}(1 + \alpha_{Cu}\Delta T_w)` the steady rise
    :math:`\Delta T_w = i^2R_{m@a}\Sigma R/(1 - \alpha_{Cu}i^2R_{m@a}\Sigma R)`
    exists only while the denominator is positive, i.e. for
    :math:`i < 1/\sqrt{\alpha_{Cu}R_{m@a}(R_{wh}+R_{ha})}` (infinite when
    :math:`\alpha_{Cu} = 0`). The same test decides runaway in
    :func:`steady_state_temperature` and :func:`winding_temperature`.

    Parameters
    ----------
    actuator : ActuatorParams
        Gives :math:`R_{m@a}` [Ω].
    thermal : ThermalParams
        The thermal network.
    """
    _check_records(actuator, thermal)
    g = thermal.copper_coefficient_per_k * actuator.resistance_ohm * (thermal.r_wh_k_per_w + thermal.r_ha_k_per_w)
    return float(np.inf) if g == 0 else float(1.0 / np.sqrt(g))


def _runaway_error(what: str, actuator, thermal) -> ThermalRunawayError:
    return ThermalRunawayError(f"{what}: thermal runaway — the winding passes {MODEL_CEILING_C:g} °C, where eq. 6 no longer "
                      f"models a motor (no steady state above {runaway_current_a(actuator, thermal):.4g} A)")


def _system(u_a2, r0, th: ThermalParams):
    """Matrices (A (k, 2, 2), b (k, 2)) of d(rise)/dt = A rise + b for held inputs u = i² [A²]."""
    u = np.atleast_1d(u_a2)
    A = np.zeros((u.size, 2, 2))
    A[:, 0, 0] = (u * r0 * th.copper_coefficient_per_k - 1.0 / th.r_wh_k_per_w) / th.c_wa_j_per_k
    A[:, 0, 1] = 1.0 / (th.r_wh_k_per_w * th.c_wa_j_per_k)
    A[:, 1, 0] = 1.0 / (th.r_wh_k_per_w * th.c_ha_j_per_k)
    A[:, 1, 1] = -(1.0 / th.r_wh_k_per_w + 1.0 / th.r_ha_k_per_w) / th.c_ha_j_per_k
    b = np.zeros((u.size, 2))
    b[:, 0] = u * r0 / th.c_wa_j_per_k
    return A, b


def _zoh_steps(A, b, h):
    r"""Exact zero-order-hold steps ``x -> Phi x + g`` for each (A, b) over each interval h.

    A 2×2 Metzler matrix (positive off-diagonal) has two distinct real
    eigenvalues, so :math:`e^{Ah} = V e^{\Lambda h} V^{-1}` in closed form; the
    affine part is :math:`(e^{Ah} - I)A^{-1}b`, written with
    :math:`(e^{\lambda h} - 1)/\lambda` so that it stays exact for long
    intervals (a stable system reaches its steady state, :math:`e^{\lambda h} = 0`)
    and for :math:`\lambda \to 0`.
    """
    a11, a12, a21, a22 = A[..., 0, 0], A[..., 0, 1], A[..., 1, 0], A[..., 1, 1]
    tr, disc = a11 + a22, np.sqrt((a11 - a22) ** 2 + 4 * a12 * a21)
    lam = np.stack([(tr - disc) / 2, (tr + disc) / 2], axis=-1)  # (..., 2)
    V = np.empty(A.shape)
    V[..., 0, :] = a12[..., None]
    V[..., 1, :] = lam - a11[..., None]
    Vinv = np.linalg.inv(V)
    with np.errstate(over="ignore", invalid="ignore"):
        lh = lam * h[..., None]
        e = np.exp(lh)
        phi1 = np.where(np.abs(lh) < 1e-8, h[..., None] * (1 + lh / 2), np.expm1(lh) / np.where(lam == 0, 1, lam))
        Phi = np.einsum("...ij,...j,...jk->...ik", V, e, Vinv)
        g = np.einsum("...ij,...j,...jk,...k->...i", V, phi1, Vinv, b)
    return Phi, g


def winding_temperature(
    time_s,
    current_a,
    actuator: ActuatorParams,
    thermal: ThermalParams,
    initial_winding_c: float | None = None,
    initial_housing_c: float | None = None,
) -> ThermalResult:
    """Winding and housing temperature from a current trace (eq. 6).

    Parameters
    ----------
    time_s : array_like
        Increasing sample times [s] (need not be uniform).
    current_a : array_like
        Motor (q-axis) current at each sample [A]; held until the next sample.
    actuator : ActuatorParams
        Gives the winding resistance at ambient :math:`R_{m@a}` [Ω].
    thermal : ThermalParams
        The thermal network and ambient temperature.
    initial_winding_c, initial_housing_c : float, optional
        Initial temperatures [°C], from absolute zero to ``MODEL_CEILING_C``; ambient by default.

    Returns
    -------
    ThermalResult

    Raises
    ------
    ValueError
        A malformed argument (named).
    ThermalRunawayError
        Thermal runaway (a :class:`ValueError` subclass): the winding passes
        ``MODEL_CEILING_C`` (the message names the current, or
        ``initial_winding_c`` when it starts above the ceiling). Any horizon
        is exact: a stable network reaches its steady state.
    """
    t = as_array("time_s", time_s, min_length=1, max_abs=MAX_MAGNITUDE)
    i = as_array("current_a", current_a, min_length=1, max_abs=MAX_MAGNITUDE)
    same_length(time_s=t, current_a=i)
    _check_records(actuator, thermal)
    h = np.diff(t)
    if np.any(h <= 0):
        k = int(np.flatnonzero(h <= 0)[0])
        raise ValueError(f"time_s must be strictly increasing; time_s[{k}]={t[k]!r}, time_s[{k + 1}]={t[k + 1]!r}")
    ta = thermal.ambient_temperature_c
    start = {}
    for name, value in (("initial_winding_c", initial_winding_c), ("initial_housing_c", initial_housing_c)):
        start[name] = ta if value is None else as_float(name, value)
        if start[name] < ABSOLUTE_ZERO_C:
            raise ValueError(f"{name}={start[name]!r} °C is below absolute zero ({ABSOLUTE_ZERO_C} °C)")
        if start[name] > MODEL_CEILING_C:
            raise ThermalRunawayError(f"{name}={start[name]!r} °C starts above MODEL_CEILING_C={MODEL_CEILING_C:g} °C: thermal "
                             "runaway, where eq. 6 no longer models a motor")
    xw0, xh0 = start["initial_winding_c"] - ta, start["initial_housing_c"] - ta
    r0 = actuator.resistance_ohm
    x = np.empty((t.size, 2))
    x[0] = (xw0, xh0)
    if t.size > 1:
        u = i[:-1] ** 2
        # Exact zero-order-hold transition, computed once per distinct (current, interval) pair.
        unique_u, inverse = np.unique(_rounded(u), return_inverse=True)
        unique_h, inverse_h = np.unique(_rounded(h), return_inverse=True)
        if unique_u.size * unique_h.size <= 4 * u.size:
            A, b = _system(unique_u, r0, thermal)
            Phi, g = _zoh_steps(A[:, None], b[:, None], np.broadcast_to(unique_h[None, :], (unique_u.size, unique_h.size)))
            Phi, g = Phi[inverse, inverse_h], g[inverse, inverse_h]
        else:
            A, b = _system(u, r0, thermal)
            Phi, g = _zoh_steps(A, b, h)
        state = np.array([xw0, xh0])
        ceiling = MODEL_CEILING_C - ta
        with np.errstate(over="ignore", invalid="ignore"):
            for k in range(u.size):
                state = Phi[k] @ state + g[k]
                if not state[0] <= ceiling:  # also catches inf and NaN
                    raise _runaway_error(f"current_a up to {np.sqrt(u[: k + 1].max()):.4g} A over "
                                         f"{t[k + 1] - t[0]:.4g} s", actuator, thermal)
                x[k + 1] = state
    winding = ta + x[:, 0]
    return ThermalResult(
        time_s=t,
        winding_c=winding,
        housing_c=ta + x[:, 1],
        resistance_ohm=r0 * (1.0 + thermal.copper_coefficient_per_k * x[:, 0]),
    )


def winding_temperature_constant_current(
    current_rms_a: float,
    duration_s: float,
    actuator: ActuatorParams,
    thermal: ThermalParams,
    n_points: int = 601,
) -> ThermalResult:
    """Temperatures under a constant (RMS) current, the shortcut of Fig. 5.

    Parameters
    ----------
    current_rms_a : float
        Constant current [A], e.g. the RMS of a sinusoidal trace.
    duration_s : float
        Simulated time [s].
    n_points : int, default 601
        Output samples (the result is exact at each, whatever their number).
    actuator : ActuatorParams
        Motor and transmission.
    thermal : ThermalParams
        Thermal network of the winding (eq. 6).
    """
    i = as_nonnegative("current_rms_a", as_bounded("current_rms_a", current_rms_a))
    d = as_positive("duration_s", as_bounded("duration_s", duration_s))
    n = as_int("n_points", n_points, minimum=2)
    t = np.linspace(0.0, d, n)
    return winding_temperature(t, np.full(n, i), actuator, thermal)


def steady_state_temperature(current_a: float, actuator: ActuatorParams, thermal: ThermalParams) -> tuple[float, float]:
    """Steady winding and housing temperature at a constant current [°C].

    Parameters
    ----------
    current_a : float
        Constant winding current [A].
    actuator : ActuatorParams
        Motor and transmission.
    thermal : ThermalParams
        Thermal network of the winding (eq. 6).

    Notes
    -----
    At rest eq. 6 gives :math:`T_w - T_a = P(R_{wh} + R_{ha})` with
    :math:`P = i^2R_{m@a}(1 + \\alpha_{Cu}(T_w - T_a))`, hence

    .. math:: T_w - T_a = \\frac{i^2 R_{m@a}(R_{wh}+R_{ha})}{1 - \\alpha_{Cu} i^2 R_{m@a}(R_{wh}+R_{ha})}.

    Raises :class:`ThermalRunawayError` (a ``ValueError``) when the denominator is not
    positive (no steady state: thermal runaway), ``ValueError`` naming a malformed argument.
    """
    i = as_nonnegative("current_a", as_bounded("current_a", current_a))
    _check_records(actuator, thermal)
    r_total = thermal.r_wh_k_per_w + thermal.r_ha_k_per_w
    p0 = i**2 * actuator.resistance_ohm
    denominator = 1.0 - thermal.copper_coefficient_per_k * p0 * r_total
    if denominator <= 0:
        raise ThermalRunawayError(f"current_a={i!r} A has no thermal steady state: thermal runaway above "
                         f"{runaway_current_a(actuator, thermal):.4g} A")
    rise_w = p0 * r_total / denominator
    if thermal.ambient_temperature_c + rise_w > MODEL_CEILING_C:
        raise _runaway_error(f"current_a={i!r} A", actuator, thermal)
    power = p0 * (1 + thermal.copper_coefficient_per_k * rise_w)
    rise_h = power * thermal.r_ha_k_per_w
    return thermal.ambient_temperature_c + rise_w, thermal.ambient_temperature_c + rise_h
