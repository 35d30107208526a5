"""The engine part of a study config (study_config.py): its sections come from the parameters'
declarations, and one flattening serves the workflow and ``saltation run --config``."""

from __future__ import annotations

import pytest
import yaml
from support import REPO

from saltation import ParameterError
from saltation.parameter_schema import engine_schema
from saltation.parameters import SECTIONS, parameters_of_section
from saltation.study_config import ENGINE_SECTIONS, is_study_config, study_engine_values


def test_the_engine_sections_are_the_declared_ones_that_are_whole_config_sections():
    # arrange: the sections the parameters declare
    declared = SECTIONS
    # act
    sections = ENGINE_SECTIONS
    # assert: every declared section but the per-job, per-bed and coupling ones, in declaration order
    assert sections == tuple(s for s in declared if s not in ("run", "bed_model", "mixed_flow"))
    assert sections == ("physics", "extensions", "geometry", "hops", "numerics")


def test_the_config_schema_closes_each_engine_section_on_its_declared_parameters():
    # act
    defs = engine_schema()["$defs"]
    # assert
    for section in ENGINE_SECTIONS:
        assert defs[section]["required"] == parameters_of_section(section)


def test_the_study_config_flattens_into_its_sections_the_bed_block_and_the_fluid():
    # arrange
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    # act
    values = study_engine_values(config, "regular")
    # assert: each engine section's keys, the regular bed's block, the fluid, and no workflow key
    for section in ENGINE_SECTIONS:
        assert {k: values[k] for k in config[section]} == config[section]
    assert {k: values[k] for k in config["bed_models"]["regular"]} == config["bed_models"]["regular"]
    assert values["fluid_density"] == config["mixed_flow"]["fluid_density"]
    assert "seeds" not in values and "shields" not in values


def test_a_partial_study_config_flattens_what_it_has():
    # arrange: a user's flume file with one section and one bed block
    loaded = {"physics": {"grain_diameter": 0.008}, "bed_models": {"irregular": {"repose_angle_deg": 30.0}}}
    # act
    values = study_engine_values(loaded, "irregular")
    # assert
    assert is_study_config(loaded)
    assert values == {"grain_diameter": 0.008, "repose_angle_deg": 30.0}


def test_a_section_that_is_no_mapping_is_refused_by_name():
    # arrange
    loaded = {"physics": {"grain_diameter": 0.008}, "bed_models": {"regular": 0.7}}
    # act
    with pytest.raises(ParameterError) as caught:
        study_engine_values(loaded, "regular", "flume.yaml")
    # assert
    assert "flume.yaml: section 'bed_models.regular' must be a mapping" in str(caught.value)


def test_a_flat_parameter_file_is_no_study_config():
    assert not is_study_config({"grain_diameter": 0.008, "shields": 0.1})
