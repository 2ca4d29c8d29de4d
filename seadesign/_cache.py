"""Derived data kept on an immutable record (a trajectory, an actuator), computed on first use."""

from __future__ import annotations

__all__ = ["cached_on"]


def cached_on(record, name: str, make):
    """``record.<name>``, made by ``make()`` the first time and kept on the (frozen, immutable) record.

    Parameters
    ----------
    record : object
        A frozen record whose fields never change (e.g. a validated ``LoadTrajectory``).
    name : str
        Attribute that holds the derived value (private: starts with ``_``).
    make : callable
        Computes the value, without arguments.
    """
    value = record.__dict__.get(name)
    if value is None:
        value = make()
        object.__setattr__(record, name, value)
    return value
