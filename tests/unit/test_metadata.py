"""saltation.output.metadata: the ACDD global attributes, the per-variable standard names and
coverage content types, the coordinate encodings, the archive's restamp, and docs/metadata.md
naming every documented exception."""

from __future__ import annotations

import re
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

from saltation.output import metadata, variables
from saltation.output.netcdf import encoding_for, write_netcdf

DOCS = Path(__file__).resolve().parents[2] / "docs" / "metadata.md"


def small_dataset():
    ds = xr.Dataset(
        {
            "saltation_length": (("bed_model", "seed"), np.array([[1.0, np.nan], [2.0, 3.0]])),
            "saltation_length_se": (("bed_model",), np.array([0.1, 0.2])),
            "saltation_length_n_seeds": (("bed_model",), np.array([1, 2])),
            "existence_density": (("height",), np.array([0.5, 0.5])),
            "wall_time": (("bed_model",), np.array([1.0, 2.0])),
            "is_saltation": (("bed_model",), np.array([0, 1], np.int8), {"flag_meanings": "micro_hop saltation"}),
        },
        coords={
            "bed_model": ("bed_model", np.array(["regular", "irregular"], dtype=object)),
            "seed": ("seed", np.array([1, 2])),
            "height": ("height", np.array([0.1, 0.2]), {"units": "m"}),
        },
    )
    return metadata.apply_variable_metadata(ds)


def test_standard_names_and_coverage_content_types():
    ds = small_dataset()
    assert ds["height"].attrs["standard_name"] == "height" and ds["height"].attrs["positive"] == "up"
    assert ds["seed"].attrs["standard_name"] == "realization"
    assert ds["saltation_length_n_seeds"].attrs["standard_name"] == "number_of_observations"
    assert ds["saltation_length_n_seeds"].attrs["units"] == "1"
    assert "standard_name" not in ds["saltation_length"].attrs
    types = {name: var.attrs["coverage_content_type"] for name, var in ds.variables.items()}
    assert types == {
        "saltation_length": "modelResult",
        "saltation_length_se": "qualityInformation",
        "saltation_length_n_seeds": "qualityInformation",
        "existence_density": "modelResult",
        "wall_time": "auxiliaryInformation",
        "is_saltation": "thematicClassification",
        "bed_model": "coordinate",
        "seed": "coordinate",
        "height": "coordinate",
    }
    assert set(types.values()) <= set(metadata.COVERAGE_CONTENT_TYPE_VALUES)
    assert ds["saltation_length"].attrs["ancillary_variables"] == "saltation_length_se saltation_length_n_seeds"


def test_the_standard_names_are_in_the_cf_table():
    pytest.importorskip("compliance_checker")
    from compliance_checker.cf.util import StandardNameTable

    table = StandardNameTable()
    for attrs in metadata.STANDARD_NAMES.values():
        assert attrs["standard_name"] in table, attrs


def test_no_pattern_has_both_a_standard_name_and_a_reason_for_lacking_one():
    for name in ("height", "drag_height", "flow_height", "elevation", "seed", "bed_sample", "n_seeds", "n_contacts"):
        assert metadata.standard_name_attributes(name)
        assert not metadata.lacks_standard_name(name)
    for name in ("hop_length", "saltation_length_se", "shields", "coupling_change", "stage", "pdf_per_seed"):
        assert metadata.lacks_standard_name(name)
    assert not metadata.lacks_standard_name("a_new_variable")  # unlisted: the compliance test flags it


def test_the_run_files_table_has_a_valid_coverage_and_a_standard_name_or_a_documented_reason():
    for name, row in variables.RUN_VARIABLES.items():
        assert row.coverage in metadata.COVERAGE_CONTENT_TYPE_VALUES, name
        if row.standard_name is None:
            assert metadata.lacks_standard_name(name), f"{name}: no standard name and no reason in NO_STANDARD_NAME"
        else:
            assert row.standard_name in {a["standard_name"] for a in metadata.STANDARD_NAMES.values()}, name


def test_a_run_variable_takes_its_standard_name_and_coverage_from_its_row_of_the_table():
    # arrange: the table's height coordinate and a run variable; the patterns would call "steps" auxiliary
    ds = xr.Dataset({"steps": (("stage",), np.array([1, 2]))}, coords={"height": ("height", np.array([0.1]))})
    table = {
        "steps": variables.Variable("steps", "1", "time steps", coverage="modelResult"),
        "height": variables.RUN_VARIABLES["height"],
    }
    # act
    metadata.apply_variable_metadata(ds, table)
    # assert
    assert ds["steps"].attrs["coverage_content_type"] == "modelResult"
    assert ds["height"].attrs == {"standard_name": "height", "positive": "up", "coverage_content_type": "coordinate"}


def test_a_long_name_with_a_placeholder_is_filled_by_the_builder():
    attrs = variables.attributes("flow_velocity", flow="mixed_flow")
    assert attrs == {"units": "m s-1", "long_name": "fluid velocity U(y) (mixed_flow)"}
    assert variables.attributes("hop_stage")["flag_meanings"] == "pilot_spinup pilot group"


def test_coordinates_have_no_fill_value_and_string_coordinates_are_character_arrays(tmp_path):
    ds = small_dataset()
    enc = encoding_for(ds)
    assert enc["height"]["_FillValue"] is None
    assert enc["saltation_length"]["_FillValue"] is not None and np.isnan(enc["saltation_length"]["_FillValue"])
    assert enc["bed_model"]["dtype"] == "S1"
    path = write_netcdf(ds, tmp_path / "small.nc")
    with netCDF4.Dataset(path) as nc:
        assert "_FillValue" not in nc["height"].ncattrs()
        assert nc["bed_model"].dimensions[0] == "bed_model" and nc["bed_model"].dtype == np.dtype("S1")
    with xr.open_dataset(path) as back:
        assert list(back["bed_model"].values) == ["regular", "irregular"]
        np.testing.assert_array_equal(back["saltation_length"].values, ds["saltation_length"].values)
        assert back.sel(bed_model="irregular")["saltation_length_se"].item() == 0.2


def test_global_attributes_take_the_config_and_placeholders_otherwise():
    common = dict(kind="dataset", name="datasets/x", title="t", summary="s", source="src", history="h", version="v")
    plain = metadata.global_attributes(None, created="2025-01-01T00:00:00+00:00", **common)
    assert plain["creator_name"] == metadata.PROJECT_PLACEHOLDERS["creator_name"]
    assert plain["id"] == f"{metadata.PROJECT_PLACEHOLDERS['id_prefix']}/datasets/x"
    assert plain["Conventions"] == "CF-1.10, ACDD-1.3"
    assert "id_prefix" not in plain
    own = metadata.global_attributes(
        {"creator_name": "A. Person", "id_prefix": "study"}, created="2025-01-01T00:00:00+00:00", **common
    )
    assert own["creator_name"] == "A. Person" and own["id"] == "study/datasets/x"
    assert own["license"] == metadata.PROJECT_PLACEHOLDERS["license"]
    for key in metadata.ACDD_EXCEPTIONS:
        assert key not in own
    with pytest.raises(ValueError, match="unknown metadata keys: creater_name"):
        metadata.project_attributes({"creater_name": "typo"})


def test_stamp_project_rewrites_only_the_project_attributes(tmp_path):
    ds = small_dataset()
    ds.attrs.update(metadata.project_attributes(None), history="2025-01-01 made")
    path = write_netcdf(ds, tmp_path / "run.nc")
    project = {"creator_name": "A. Person", "license": "CC-BY-4.0"}
    assert metadata.stamp_project(path, project, "2025-02-02T00:00:00+00:00")
    assert not metadata.stamp_project(path, project, "2025-03-03T00:00:00+00:00")  # already current
    with xr.open_dataset(path) as back:
        assert back.attrs["creator_name"] == "A. Person" and back.attrs["license"] == "CC-BY-4.0"
        assert back.attrs["date_metadata_modified"] == "2025-02-02T00:00:00+00:00"
        assert back.attrs["history"].splitlines()[-1].endswith("metadata attributes updated by the archive")
        for name, var in ds.variables.items():
            np.testing.assert_array_equal(back[name].values, var.values, err_msg=name)


def test_the_docs_page_names_every_exception_and_every_variable_without_a_standard_name():
    text = DOCS.read_text()
    named = set(re.findall(r"`([^`]+)`", text))
    for attr in metadata.ACDD_EXCEPTIONS:
        assert attr in named, f"docs/metadata.md does not name the ACDD exception {attr}"
    for pattern in metadata.NO_STANDARD_NAME_PATTERNS:
        assert pattern in named, f"docs/metadata.md does not name {pattern} (no CF standard name)"
    for pattern in metadata.STANDARD_NAMES:
        assert pattern in named, f"docs/metadata.md does not name {pattern} (standard name)"
    for key in metadata.PROJECT_FIELDS:
        assert key in named, f"docs/metadata.md does not name the config key metadata.{key}"


def test_the_name_patterns_of_the_study_datasets_agree_with_the_run_file_table_where_both_speak():
    # arrange: a run-file variable takes its labels from output/variables.py; a dataset variable of the
    # same name (the aggregations carry many over) from metadata.py's patterns
    import fnmatch

    from saltation.output import metadata, variables

    disagree = []
    for name, row in variables.RUN_VARIABLES.items():
        # act
        kinds = [
            kind for kind, patterns in metadata.COVERAGE_CONTENT_TYPES for p in patterns if fnmatch.fnmatchcase(name, p)
        ]
        standard_name = metadata.standard_name_attributes(name).get("standard_name")
        # assert (collected, so that one failure lists them all)
        if kinds and kinds[0] != row.coverage:
            disagree.append((name, row.coverage, kinds[0]))
        if standard_name is not None and standard_name != row.standard_name:
            disagree.append((name, row.standard_name, standard_name))
    assert disagree == []
