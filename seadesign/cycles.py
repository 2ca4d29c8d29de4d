r"""What a recorded activity is: a cycle (walking, running, stairs) or a transfer (sit-to-stand), and how to read it.

Eq. 9 assumes a periodic trajectory: the integrals it drops (the boundary terms
:math:`[\,\cdot\,]_0^T`) vanish over a period, and eq. 8 over a cycle that does not close counts
the net change of the spring's stored energy as if it were work. The published gait cycles are
slightly open (the walking knee: position 1.9 %, torque 7.9 % of their ranges), so the *periodic
reading* of a cyclic activity re-differentiates its position and torque over one cycle with a
10-harmonic Fourier fit (as the authors' toolbox does before designing), closing the cycle
(:meth:`~seadesign.trajectories.LoadTrajectory.from_samples`, ``max_harmonic=10``). The
published derivatives stay one argument away (``reading="published"``).

A transfer (sit-to-stand) is not a cycle: it starts and ends in different postures, so no
Fourier fit applies and its default reading is the published one. For it, eq. 8 is the
electrical energy drawn during the motion, *including* the change of the spring's stored
energy between its start and its end; eq. 9 is not an energy of the motion (its dropped
boundary terms do not vanish), and :func:`transfer_energies` reports the boundary terms beside it.
"""

from __future__ import annotations

__all__ = ["CYCLIC_ACTIVITIES", "TRANSFER_ACTIVITIES", "PERIODIC_HARMONICS", "activity_kind", "reading_options",
           "task", "transfer_energies"]

#: Activities of the gait manifest (``data/gait/manifest.json``) that repeat: read periodically by default.
CYCLIC_ACTIVITIES = frozenset({"walking", "running", "stair ascent", "stair descent"})
#: Activities that move from one posture to another once: read as published, not as a cycle.
TRANSFER_ACTIVITIES = frozenset({"sit-to-stand"})
#: Harmonics of the periodic reading's Fourier fit (the authors' toolbox uses 10).
PERIODIC_HARMONICS = 10


def activity_kind(name: str) -> str:
    """``"cycle"`` or ``"transfer"`` for a packaged gait trajectory (its manifest's ``activity``).

    Parameters
    ----------
    name : str
        A name of :func:`seadesign.data.gait_names <seadesign.gait_data.gait_names>`.
    """
    from .data import load_gait_manifest

    files = load_gait_manifest()["files"]
    if not isinstance(name, str) or name not in files:
        raise ValueError(f"unknown gait trajectory {name!r}; available: {list(files)}")
    activity = files[name].get("activity")
    if activity in CYCLIC_ACTIVITIES:
        return "cycle"
    if activity in TRANSFER_ACTIVITIES:
        return "transfer"
    raise ValueError(f"gait trajectory {name!r} has activity {activity!r}, neither a cycle "
                     f"{sorted(CYCLIC_ACTIVITIES)} nor a transfer {sorted(TRANSFER_ACTIVITIES)}")


def reading_options(name: str, reading: str = "default") -> dict:
    """The :func:`seadesign.data.gait <seadesign.gait_data.gait>` keywords of a reading of a packaged trajectory.

    Parameters
    ----------
    name : str
        A name of :func:`seadesign.data.gait_names <seadesign.gait_data.gait_names>`.
    reading : {"default", "periodic", "published"}
        ``"periodic"``: ``derivatives="spectral", max_harmonic=10`` (one cycle, Fourier fit, closed);
        ``"published"``: the file's derivatives; ``"default"``: periodic for a cycle, published for a
        transfer (a transfer asked for ``"periodic"`` is refused: it is not a cycle).
    """
    kind = activity_kind(name)
    if reading not in ("default", "periodic", "published"):
        raise ValueError(f"reading must be 'default', 'periodic' or 'published', got {reading!r}")
    if reading == "default":
        reading = "periodic" if kind == "cycle" else "published"
    if reading == "periodic" and kind == "transfer":
        raise ValueError(f"reading='periodic' needs a cycle; {name!r} is a transfer (it does not return to its "
                         "start): read it as published")
    if reading == "periodic":
        return {"derivatives": "spectral", "max_harmonic": PERIODIC_HARMONICS}
    return {"derivatives": "published"}


def task(name: str, joint: str = "knee", body_mass_kg: float = 70.0, reading: str = "default"):
    """A packaged gait trajectory read as what it is (:func:`reading_options`).

    Parameters
    ----------
    name : str
        A name of :func:`seadesign.data.gait_names <seadesign.gait_data.gait_names>`.
    joint : {"knee", "ankle"}
        The joint.
    body_mass_kg : float, default 70
        Multiplies the mass-normalised torques [kg].
    reading : {"default", "periodic", "published"}
        As in :func:`reading_options`.

    Returns
    -------
    LoadTrajectory
    """
    import warnings

    from .data import gait
    from .trajectories import OpenCycleWarning

    options = reading_options(name, reading)
    with warnings.catch_warnings():
        # the periodic reading closes the published cycles on purpose (their small opening is the point)
        warnings.simplefilter("ignore", OpenCycleWarning)
        return gait(name, joint, body_mass_kg, **options)


def transfer_energies(traj, actuator, spring) -> dict:
    """What each energy means for a transfer: eq. 8 (drawn during the motion), eq. 9, and the boundary terms [J].

    Parameters
    ----------
    traj : LoadTrajectory
        The motion (e.g. sit-to-stand, published reading).
    actuator : ActuatorParams
        Motor and transmission.
    spring : float, LinearSpring or PiecewiseLinearSpring
        The spring.

    Returns
    -------
    dict
        ``energy_exact_j`` (eq. 8: the electrical energy drawn from start to end, the change of the
        spring's stored energy included), ``energy_convex_j`` (eq. 9) and ``boundary_terms_j`` (the
        integrals eq. 9 drops because they vanish over a period: what separates the two besides
        friction, :func:`seadesign.energy.approximation_gap`'s ``periodic_terms``).
    """
    from .energy import approximation_gap, energy_convex, energy_exact

    return {"energy_exact_j": energy_exact(traj, actuator, spring), "energy_convex_j": energy_convex(traj, actuator, spring),
            "boundary_terms_j": approximation_gap(traj, actuator, spring)["periodic_terms"]}
