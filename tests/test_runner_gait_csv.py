"""The book's runner reads a user's gait_csv in full, for every joint a chapter uses, before any kernel starts."""

import pandas as pd
import pytest

from seadesign.book.runner import validate_parameters
from seadesign.data import gait_dir


def _write(tmp_path, frame, name="mine.csv"):
    p = tmp_path / name
    frame.to_csv(p, index=False)
    return str(p)


def test_a_complete_file_passes(tmp_path):
    src = pd.read_csv(gait_dir() / "walk_Winter.csv")
    P = validate_parameters(gait_csv=_write(tmp_path, src), joints=["knee", "ankle"], body_mass_kg=70.0)
    assert P.gait_csv.name == "mine.csv"


def test_a_file_without_a_joint_is_refused_naming_the_parameter(tmp_path):
    src = pd.read_csv(gait_dir() / "walk_Winter.csv")
    knee_only = src[[c for c in src.columns if c.startswith("knee_")]]
    with pytest.raises(ValueError, match="parameter gait_csv: .* for the ankle"):
        validate_parameters(gait_csv=_write(tmp_path, knee_only), joints=["knee", "ankle"], body_mass_kg=70.0)


def test_a_file_with_a_nan_is_refused_naming_the_parameter(tmp_path):
    src = pd.read_csv(gait_dir() / "walk_Winter.csv")
    src.loc[5, "knee_torque"] = float("nan")
    with pytest.raises(ValueError, match="parameter gait_csv: .* for the knee"):
        validate_parameters(gait_csv=_write(tmp_path, src), joints=["knee"], body_mass_kg=70.0)
