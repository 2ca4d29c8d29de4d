"""Argument checks and table helpers shared by :mod:`seadesign.atlas` and :mod:`seadesign.atlas_studies`."""

from __future__ import annotations

from .parameters import ActuatorParams, ThermalParams
from .trajectories import LoadTrajectory

#: Short names of :func:`~seadesign.design.design_spring`'s constraint names, for tables.
CONSTRAINT_SHORT = {
    "max_velocity_rad_per_s (peak)": "velocity",
    "max_elongation_rad": "elongation",
    "max_voltage_v": "voltage",
    "min_compliance_rad_per_nm": "min compliance",
    "max_compliance_rad_per_nm": "max compliance",
}


def _check_traj(name: str, traj) -> None:
    if not isinstance(traj, LoadTrajectory):
        raise TypeError(f"{name} must be a LoadTrajectory, got {type(traj).__name__}")


def _check_limits(limits) -> None:
    if not isinstance(limits, dict):
        raise TypeError(f"limits must be a dict of design_spring keywords (e.g. paper_limits()), got {limits!r:.80}")


def _check_records(actuator, thermal=None, need_thermal=False) -> None:
    if not isinstance(actuator, ActuatorParams):
        raise TypeError(f"actuator must be an ActuatorParams, got {type(actuator).__name__}")
    if need_thermal and not isinstance(thermal, ThermalParams):
        raise TypeError(f"thermal must be a ThermalParams, got {type(thermal).__name__}")


def _check_mapping(name: str, value, key_check=None) -> None:
    """A non-empty dict whose values are trajectories (and whose keys pass ``key_check``), or raise naming it."""
    if not isinstance(value, dict) or not value:
        raise TypeError(f"{name} must be a non-empty dict of LoadTrajectory, got {value!r:.80}")
    for k, v in value.items():
        if key_check is not None:
            key_check(k)
        _check_traj(f"{name}[{k!r}]", v)


def _task_key(key) -> None:
    if not (isinstance(key, tuple) and len(key) == 2 and all(isinstance(x, str) for x in key)):
        raise ValueError(f"loads: keys must be (name, joint) pairs of str, got {key!r}")


def _str_sequence(name: str, value) -> list:
    if isinstance(value, str) or not hasattr(value, "__iter__"):
        raise TypeError(f"{name} must be a sequence of str, got {value!r}")
    out = list(value)
    if not out or not all(isinstance(v, str) for v in out):
        raise TypeError(f"{name} must be a non-empty sequence of str, got {value!r}")
    return out



def short_conflicts(conflicts) -> str:
    """Constraint names shortened by ``CONSTRAINT_SHORT``, joined by ``" + "``.

    Parameters
    ----------
    conflicts : iterable of str
        Constraint names, e.g. the ``conflicts`` of a :class:`~seadesign.design.InfeasibleDesignError`.
    """
    if isinstance(conflicts, str) or not hasattr(conflicts, "__iter__"):
        raise TypeError(f"conflicts must be an iterable of constraint names, got {conflicts!r}")
    names = list(conflicts)
    if not all(isinstance(c, str) for c in names):
        raise TypeError(f"conflicts must hold constraint names (str), got {names!r}")
    return " + ".join(CONSTRAINT_SHORT.get(c, c) for c in names)

