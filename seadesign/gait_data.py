"""The committed public gait data set (``data/gait``) and a user's gait CSV in its layout, read as :class:`~seadesign.trajectories.LoadTrajectory`.

:func:`gait` reads one of the committed trajectories by name and joint (checked against the data
set's own manifest); :func:`gait_trajectory` reads any CSV in that layout (``knee_time,
knee_position, …``; torques in N·m/kg), e.g. a user's own, scaled by a body mass. Both are
re-exported by :mod:`seadesign.data`, where a script finds them (``seadesign.data.gait``).
"""

from __future__ import annotations

import hashlib
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from ._checks import MAX_MAGNITUDE, as_bool, as_int, as_positive
from ._data_files import SchemaError, data_root
from ._data_files import as_folder as _as_folder, manifest_object as _manifest_object
from .plausibility import check_body_mass, check_gait_columns
from .trajectories import LoadTrajectory

__all__ = ["GAIT_SUFFIXES", "GaitDataError", "gait_dir", "gait_names", "gait", "load_gait_manifest",
           "gait_trajectory"]

GAIT_SUFFIXES = ("time", "position", "velocity", "acceleration", "torque", "torqueFirstDerivative",
                 "torqueSecondDerivative")


class GaitDataError(ValueError):
    """A committed gait file is missing, unknown, or differs from its manifest (checksum)."""


def gait_dir() -> Path:
    """The shipped public gait data set, ``data/gait`` (:func:`seadesign.data.data_root`)."""
    return data_root() / "gait"


def load_gait_manifest(folder=None) -> dict:
    """The gait data set's own ``manifest.json`` (file, SHA-256, rows, activity, citation of each file).

    ``folder`` defaults to :func:`gait_dir`.

    Parameters
    ----------
    folder : path, optional
        Folder holding the manifest (default: the committed data set).
    """
    folder = _as_folder(folder) if folder is not None else gait_dir()
    try:
        return _manifest_object(folder / "manifest.json", f"no manifest.json in {folder}")
    except (FileNotFoundError, ValueError) as exc:
        raise GaitDataError(str(exc)) from None


def gait_names() -> list[str]:
    """Names of the committed gait trajectories (file stems, e.g. ``"walk_Winter"``), in manifest order."""
    return list(load_gait_manifest()["files"])


def gait(name: str, joint: str = "knee", body_mass_kg: float = 70.0, derivatives: str = "default",
         allow_open: bool = True, verify: bool = True, max_harmonic: int | None = None) -> LoadTrajectory:
    """One committed public gait trajectory by name and joint, scaled by a body mass, read as what it is.

    A cyclic activity (walking, running, stairs) is read *periodically* by default: its position
    and torque are re-differentiated over one cycle with a 10-harmonic Fourier fit, which closes
    the slightly open published cycle, so that eq. 9's dropped boundary terms vanish as the paper
    assumes and eq. 8 counts no change of stored energy as work (:mod:`seadesign.cycles`). A
    transfer (sit-to-stand) does not return to its start and is read with its published
    derivatives. The published derivatives of a cycle are one argument away
    (``derivatives="published"``).

    Parameters
    ----------
    name : str
        A name of :func:`gait_names` (``"walk_Winter"``, ``"run_Novacheck"``,
        ``"stairAscent_Riener"``, ``"stairDescent_Riener"``, ``"sitToStand_Roebroeck"``).
    joint : {"knee", "ankle"}
    body_mass_kg : float, default 70
        Multiplies the mass-normalised torques [kg].
    derivatives : {"default", "periodic", "published", "spectral"}
        ``"default"``: ``"periodic"`` for a cycle, ``"published"`` for a transfer
        (:func:`seadesign.cycles.activity_kind`). ``"periodic"``: the 10-harmonic Fourier fit
        (``"spectral"`` with ``max_harmonic=10``; the fit closes the cycle on purpose, so no
        :class:`~seadesign.trajectories.OpenCycleWarning`; refused for a transfer).
        ``"published"`` and ``"spectral"`` (every harmonic, or ``max_harmonic``): as in
        :func:`gait_trajectory`.
    allow_open : bool, default True
        As in :func:`gait_trajectory` (``False`` refuses an open cycle, also with the periodic reading).
    verify : bool, default True
        Check the file's SHA-256 against ``data/gait/manifest.json``.
    max_harmonic : int, optional
        Harmonics of the fit [-]: with ``"spectral"``, or with ``"default"`` and
        ``"periodic"`` on a cycle in place of 10 (refused with a published reading).

    Raises
    ------
    ValueError
        Unknown name (the message lists the available ones).
    GaitDataError
        The file is missing or was modified (checksum mismatch).
    """
    verify = as_bool("verify", verify)
    man = load_gait_manifest()
    if not isinstance(name, str) or name not in man["files"]:
        raise ValueError(f"unknown gait trajectory {name!r}; available: {list(man['files'])}")
    entry = man["files"][name]
    path = gait_dir() / entry["file"]
    if not path.is_file():
        raise GaitDataError(f"{path} is missing (listed in data/gait/manifest.json)")
    if verify:
        got = hashlib.sha256(path.read_bytes()).hexdigest()
        if got != entry["sha256"]:
            raise GaitDataError(f"{entry['file']} was modified: SHA-256 {got} differs from the manifest's "
                                f"{entry['sha256']}; restore it from SOURCE.md's repository and commit")
    if derivatives not in ("default", "periodic", "published", "spectral"):
        raise ValueError(f"derivatives must be 'default', 'periodic', 'published' or 'spectral', got {derivatives!r}")
    label = f"{name} {joint} ({as_positive('body_mass_kg', body_mass_kg):g} kg)"
    if derivatives in ("default", "periodic"):
        from .cycles import reading_options

        reading = reading_options(name, "default" if derivatives == "default" else "periodic")["derivatives"]
        if reading == "published" and max_harmonic is not None:  # a transfer, read as published
            raise ValueError(f"max_harmonic={max_harmonic!r} needs a Fourier fit; {name!r} is a transfer, read "
                             "with its published derivatives (derivatives='default')")
        derivatives = "published" if reading == "published" else "periodic"
    return gait_trajectory(path, joint, body_mass_kg, derivatives=derivatives, allow_open=allow_open,
                           max_harmonic=max_harmonic, label=label)


def gait_trajectory(path, joint: str = "knee", body_mass_kg: float = 70.0, derivatives: str = "published",
                    allow_open: bool = True, label: str | None = None,
                    max_harmonic: int | None = None) -> LoadTrajectory:
    """Read a gait-trajectory CSV (the public data set's layout, or a user's own) into a :class:`~seadesign.trajectories.LoadTrajectory`.

    Parameters
    ----------
    path : path
        CSV with columns ``{joint}_time, {joint}_position, {joint}_velocity,
        {joint}_acceleration, {joint}_torque, {joint}_torqueFirstDerivative,
        {joint}_torqueSecondDerivative`` (s, rad, rad/s, rad/s², N·m/kg,
        N·m/(kg·s), N·m/(kg·s²); positive knee flexion / ankle
        plantarflexion; load torques), one cycle, uniformly sampled.
    joint : {"knee", "ankle"}
    body_mass_kg : float, default 70
        Multiplies the mass-normalised torques [kg].
    derivatives : {"published", "periodic", "spectral"}
        ``"published"`` (default: a file of unknown activity keeps its own
        columns) uses the file's velocity, acceleration and torque-derivative
        columns as released by their authors; ``"spectral"`` re-differentiates
        position and torque over one cycle with the FFT (consistent with eq. 9's
        periodicity; a cycle whose end misses its start by more than 1 % of its
        range is closed by removing a linear drift, with an
        :class:`~seadesign.trajectories.OpenCycleWarning`); ``"periodic"`` is
        the periodic reading of a cycle (:mod:`seadesign.cycles`): ``"spectral"``
        with a 10-harmonic fit (or ``max_harmonic``), closing the cycle on
        purpose, so without the warning.
    allow_open : bool, default True
        With ``"spectral"``: close an open cycle (warn) rather than refuse.
        With ``"published"`` the file's derivatives are used as they are (a
        real cycle may be slightly open, and sit-to-stand is a transfer, not a
        cycle: :func:`seadesign.atlas.derivative_comparison` reports the gaps);
        ``allow_open=False`` then refuses a file whose position or torque does
        not close in value and slope, with the tolerances of
        :meth:`~seadesign.trajectories.LoadTrajectory.from_samples`.
    label : str, optional
        Name shown in plots (default: file, joint and mass).
    max_harmonic : int, optional
        With ``"spectral"``: keep harmonics up to this order (a Fourier fit, e.g. 10 as the authors' toolbox).

    Raises
    ------
    FileNotFoundError
        ``path`` is not a file (missing, or a directory).
    SchemaError
        The file cannot be parsed (the message names the file and the line),
        a column is missing, a value is not a finite number or is above
        ``seadesign._checks.MAX_MAGNITUDE``, the time column is not
        uniform and increasing, or (``allow_open=False``) the cycle is open.
    ValueError
        A bad ``joint``, ``derivatives`` or ``body_mass_kg`` (also one that
        takes a torque above ``seadesign._checks.MAX_MAGNITUDE``).
    """
    if joint not in ("knee", "ankle"):
        raise ValueError(f"joint must be 'knee' or 'ankle', got {joint!r}")
    if derivatives not in ("published", "periodic", "spectral"):
        raise ValueError(f"derivatives must be 'published', 'periodic' or 'spectral', got {derivatives!r}")
    m = as_positive("body_mass_kg", body_mass_kg)
    allow_open = as_bool("allow_open", allow_open)
    if label is not None and not isinstance(label, str):
        raise TypeError(f"label must be a str, got {label!r}")
    if max_harmonic is not None:
        max_harmonic = as_int("max_harmonic", max_harmonic, minimum=1)
        if derivatives == "published":
            raise ValueError(f"max_harmonic={max_harmonic} needs derivatives='spectral' or 'periodic', got "
                             f"{derivatives!r}")
    path = _as_folder(path)
    if not path.is_file():
        raise FileNotFoundError(f"gait CSV {path} does not exist or is not a file")
    try:
        df = pd.read_csv(path)
    except Exception as exc:  # pandas raises many kinds; its message names the line
        raise SchemaError(f"{path}: not a readable CSV ({type(exc).__name__}: {exc})") from None
    cols = [f"{joint}_{s}" for s in GAIT_SUFFIXES]
    missing = [c for c in cols if c not in df.columns]
    if missing:
        raise SchemaError(f"{path.name}: missing gait column(s) {missing}; expected {cols}; found {list(df.columns)[:20]}"
                          " (other names, delimiter or decimal comma? read it with seadesign.importer.import_gait)")
    if len(df) < 8:
        raise SchemaError(f"{path.name}: only {len(df)} data rows")
    for c in cols:
        v = pd.to_numeric(df[c], errors="coerce").to_numpy(dtype=float)
        bad = ~(np.abs(v) <= MAX_MAGNITUDE)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SchemaError(f"{path.name}: column {c!r} has a non-finite, non-numeric or huge (above "
                              f"{MAX_MAGNITUDE:g}) value at line {i + 2} (data row {i}): {df[c].iloc[i]!r}")
    g = {s: df[f"{joint}_{s}"].to_numpy(dtype=float) for s in GAIT_SUFFIXES}
    check_body_mass(m, stacklevel=3)  # unit mistakes: warnings naming the likely cause (and the file checks)
    check_gait_columns(*(g[k] for k in ("time", "position", "torque", "velocity")), where=path.name, stacklevel=3)
    peak = max(float(np.max(np.abs(g[s]))) for s in ("torque", "torqueFirstDerivative", "torqueSecondDerivative"))
    if m * peak > MAX_MAGNITUDE:
        raise ValueError(f"body_mass_kg={m!r} scales the torques of {path.name} (peak {peak:g} per kg) above "
                         f"{MAX_MAGNITUDE:g} (they would overflow in the model)")
    name = label or f"{path.stem} {joint} ({m:g} kg)"
    try:
        if derivatives == "periodic":
            from .cycles import PERIODIC_HARMONICS
            from .trajectories import OpenCycleWarning

            with warnings.catch_warnings():  # the fit closes the published cycle on purpose
                warnings.simplefilter("ignore", OpenCycleWarning)
                return LoadTrajectory.from_samples(g["time"], g["position"], m * g["torque"], periodic=True,
                                                   allow_open=allow_open, label=name,
                                                   max_harmonic=PERIODIC_HARMONICS if max_harmonic is None
                                                   else max_harmonic)
        if derivatives == "spectral":
            return LoadTrajectory.from_samples(g["time"], g["position"], m * g["torque"], periodic=True,
                                               allow_open=allow_open, max_harmonic=max_harmonic, label=name)
        if not allow_open:  # the closure check of from_samples (value and slope), on the file's samples
            LoadTrajectory.from_samples(g["time"], g["position"], m * g["torque"], periodic=True, allow_open=False)
        return LoadTrajectory(g["time"], g["position"], g["velocity"], g["acceleration"], m * g["torque"],
                              m * g["torqueFirstDerivative"], m * g["torqueSecondDerivative"], periodic=True, label=name)
    except (TypeError, ValueError) as exc:
        raise SchemaError(f"{path.name} ({joint}_* columns): {exc}") from None

