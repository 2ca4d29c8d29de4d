"""The chapter 7 parameters of the fixed output stage (a belt between the catalogue gearbox and the joint):
declared by the notebook, checked by the runner with their bounds, refused before any kernel starts."""

import math

import pytest

from seadesign.book import runner
from seadesign.book.runner import OUTPUT_STAGE_RATIO_MAXIMUM, validate_parameters

CHAPTER = runner.NOTEBOOK_DIR / "07_actuator.ipynb"


def test_the_chapter_declares_both_with_the_belt_as_default():
    declared = runner.notebook_parameters(CHAPTER)  # papermill.inspect_notebook
    assert float(declared["output_stage_ratio"]["default"]) == 5.44
    assert float(declared["output_stage_efficiency"]["default"]) == 0.95
    # the defaults pass the runner's checks as the chapter passes them
    P = validate_parameters(output_stage_ratio=5.44, output_stage_efficiency=0.95)
    assert (P.output_stage_ratio, P.output_stage_efficiency) == (5.44, 0.95)


@pytest.mark.parametrize("value", [1.0, 0.5, OUTPUT_STAGE_RATIO_MAXIMUM, 12])
def test_ratio_accepted_within_its_bounds(value):
    assert validate_parameters(output_stage_ratio=value).output_stage_ratio == float(value)


@pytest.mark.parametrize("value, message", [
    (0.0, "positive"), (-5.44, "positive"), (math.nan, "finite"), (math.inf, "finite"),
    (OUTPUT_STAGE_RATIO_MAXIMUM * 1.01, "at most"), ("5.44", "number"), (True, "number"), (None, "number")])
def test_bad_ratio_refused_naming_the_parameter(value, message):
    with pytest.raises(ValueError, match=f"parameter output_stage_ratio must be .*{message}|"
                                         f"parameter output_stage_ratio must be {message}"):
        validate_parameters(output_stage_ratio=value)


@pytest.mark.parametrize("value, message", [
    (0.0, "positive"), (-0.9, "positive"), (1.0001, r"in \(0, 1\]"), (math.nan, "finite"), ("0.9", "number")])
def test_bad_efficiency_refused_naming_the_parameter(value, message):
    with pytest.raises(ValueError, match=f"parameter output_stage_efficiency must be .*{message}"):
        validate_parameters(output_stage_efficiency=value)


def test_rerun_refuses_a_bad_stage_before_any_kernel(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ValueError, match="notebook 07_actuator: parameter output_stage_efficiency"):
        runner.rerun({"notebooks": {"07_actuator": {"output_stage_efficiency": 1.5}}}, out, notebooks=["07_actuator"])
    assert not out.exists()  # nothing written
    # a notebook that does not declare the stage refuses it by name
    with pytest.raises(ValueError, match="has no parameter"):
        runner.rerun({"notebooks": {"04_optimization": {"output_stage_ratio": 2.0}}}, out, notebooks=["04_optimization"])
