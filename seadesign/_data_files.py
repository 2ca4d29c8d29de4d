"""Where the shipped data live and how their manifests are read: the ground floor of :mod:`seadesign.data` and :mod:`seadesign.gait_data`.

Everything here is re-exported by :mod:`seadesign.data`, where a script finds it.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path

from .parameters import load_json_file

__all__ = ["SchemaError", "DATA_PACKAGE", "data_root", "data_path", "as_folder", "manifest_object"]


class SchemaError(ValueError):
    """A log or CSV does not match the expected schema."""

    __module__ = "seadesign.data"  # where it is documented and where scripts import it from


DATA_PACKAGE = "seadesign._data"  #: the sub-package of the shipped data (the repository's ``data/`` folder)


def data_root() -> Path:
    """The folder of the shipped data (``gait/``, ``motors/``, ``bench/``, ...): the package ``seadesign._data``.

    A wheel installs ``data/`` as that package. setuptools' editable finder does not import a sub-package
    without ``__init__.py``: the folder is then read from its mapping (or, in a checkout, taken from beside
    the package) and registered, so that ``importlib.resources.files("seadesign._data")`` works everywhere.
    """
    try:
        module = sys.modules.get(DATA_PACKAGE) or importlib.import_module(DATA_PACKAGE)
    except ModuleNotFoundError:
        module = _register_data_package()
    folders = [Path(p) for p in getattr(module, "__path__", ()) if Path(p).is_dir()]
    if not folders:
        raise FileNotFoundError(f"the package data ({DATA_PACKAGE}) are not installed; reinstall seadesign")
    return folders[0]


def _register_data_package():
    """``seadesign._data`` as a package over the checkout's ``data/`` (editable install or checkout)."""
    from importlib.resources.abc import TraversableResources

    class FolderLoader(TraversableResources):  # loader and resource reader of one folder (self.folder)
        files = lambda self: self.folder  # noqa: E731
        create_module = exec_module = lambda self, arg: None  # noqa: E731
        get_resource_reader = lambda self, name: self  # noqa: E731

    mappings = [getattr(sys.modules.get(getattr(f, "__module__", "")), "MAPPING", None) for f in sys.meta_path]
    candidates = [Path(m[DATA_PACKAGE]) for m in mappings if isinstance(m, dict) and DATA_PACKAGE in m]
    candidates.append(Path(__file__).resolve().parents[1] / "data")  # a checkout on sys.path
    for folder in (c for c in candidates if c.is_dir()):
        (loader := FolderLoader()).folder = folder
        spec = importlib.util.spec_from_loader(DATA_PACKAGE, loader, is_package=True)
        spec.submodule_search_locations = [str(folder)]
        return sys.modules.setdefault(DATA_PACKAGE, importlib.util.module_from_spec(spec))
    raise FileNotFoundError(f"the package data ({DATA_PACKAGE}) are not in {[str(c) for c in candidates]}; reinstall")


def data_path(*parts: str) -> Path:
    """A file or folder of the shipped data, e.g. ``data_path("gait", "walk_Winter.csv")`` (:func:`data_root`).

    Parameters
    ----------
    *parts : str
        Relative path components inside the data folder.
    """
    if any(not isinstance(p, str) or not p or Path(p).is_absolute() or ".." in Path(p).parts for p in parts):
        raise ValueError(f"parts must be relative names inside the data folder, got {parts!r}")
    return data_root().joinpath(*parts)


def as_folder(folder) -> Path:
    """``folder`` as a Path, or ``TypeError`` naming it."""
    if not isinstance(folder, (str, Path)) and not hasattr(folder, "__fspath__"):
        raise TypeError(f"folder must be a path, got {type(folder).__name__} {folder!r:.80}")
    return Path(folder)


def manifest_object(path: Path, missing: str) -> dict:
    """The JSON object of a manifest file; every error names the file."""
    if not path.is_file():
        raise FileNotFoundError(missing)
    man = load_json_file(path, "manifest")
    if not isinstance(man, dict):
        raise SchemaError(f"{path}: the manifest must be a JSON object, got {type(man).__name__}")
    return man
