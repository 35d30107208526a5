"""One netCDF file per run (docs/study.md): every field, CF/ACDD attributes, provenance, atomic write."""

import json
import os

import numpy as np
import pytest
import xarray as xr
from support import quick_params

from saltation import run_simulation
from saltation.output.netcdf import (
    OutputAttributeError,
    OutputPathError,
    check_attributes,
    check_output,
    check_writable,
    write_netcdf,
)
from saltation.output.variables import RUN_VARIABLES
from saltation.parameters import LARGEST_SEED
from saltation.provenance import engine_source_hash


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "temporarily_set.nc"
    params = quick_params(bed_model="temporarily_set", shields=0.25, group_max_time=0.5)
    write_netcdf(run_simulation(params), path)
    return path, params


REQUIRED = [
    "existence_density",
    "mean_particle_velocity_by_height",
    "hop_length",
    "hop_height",
    "hop_max_centre_height",
    "hop_duration",
    "takeoff_x",
    "takeoff_y",
    "landing_x",
    "landing_y",
    "u_in",
    "v_in",
    "u_out",
    "v_out",
    "alpha_takeoff",
    "alpha_landing",
    "hop_stage",
    "is_saltation",
    "bed_contacts",
    "grain_collisions",
    "depositions",
    "virtual_grain_overlaps",
    "n_grains",
    "simulated_time",
    "steps",
    "wall_time",
    "bed_grain_x",
    "bed_grain_y",
    "virtual_grain_time",
    "virtual_grain_x",
    "virtual_grain_y",
    "checkpoint_time",
    "checkpoint_mean_length",
    "checkpoint_mean_height",
    "micro_hop_fraction",
    "flow_velocity",
]


def test_the_run_file_passes_the_compliance_checker(written):
    # CF-1.10 without a message, ACDD-1.3 but for the exceptions of docs/metadata.md; the CLI's
    # placeholders for the config's metadata section.
    from compliance import check_both, unexpected

    path, _ = written
    cf, acdd = check_both(path)
    assert not unexpected(cf, acdd)
    with xr.open_dataset(path) as ds:
        assert ds.attrs["creator_name"].startswith("PLACEHOLDER") and ds.attrs["id"].startswith("saltation/run-")


def test_every_field_of_model_section_10_is_in_the_file(written):
    path, params = written
    with xr.open_dataset(path) as ds:
        missing = [name for name in REQUIRED if name not in ds.variables]
        assert not missing
        for name in REQUIRED:
            assert "long_name" in ds[name].attrs, name
        for coord in ("bed_model", "shields", "seed", "bed_restitution_tangential", "bed_restitution_normal"):
            assert coord in ds.coords
        assert ds.bed_model.item() == "temporarily_set"
        assert float(ds.shields) == pytest.approx(0.25)
        assert ds.hop_length.attrs["units"] == "m"
        assert ds.height.size == 240  # 0.05 d bins from 0 to 12 d
        assert ds.virtual_grain_time.size > 0
        assert int(ds.virtual_grain_overlaps.sel(stage="group")) >= 0


def test_every_variable_of_the_file_is_labelled_from_the_table_of_output_variables(written):
    # arrange
    path, _ = written
    # act
    with xr.open_dataset(path, decode_cf=False) as ds:
        labels = {str(name): dict(var.attrs) for name, var in ds.variables.items()}
    # assert: one row per variable, and the file says what the row says
    assert set(labels) <= set(RUN_VARIABLES), sorted(set(labels) - set(RUN_VARIABLES))
    for name, attrs in labels.items():
        row = RUN_VARIABLES[name]
        assert attrs.get("units") == row.units or name in ("seed",), name  # seed: realization brings units 1
        if name != "flow_velocity":  # its long name names the flow
            assert attrs["long_name"] == row.long_name, name
        assert attrs["coverage_content_type"] == row.coverage, name
        assert attrs.get("standard_name") == row.standard_name, name


def test_attributes_record_how_the_file_was_made(written):
    path, params = written
    with xr.open_dataset(path) as ds:
        attrs = ds.attrs
        for key in ("Conventions", "title", "summary", "source", "history", "date_created"):
            assert attrs[key]
        assert "CF-" in attrs["Conventions"] and "ACDD" in attrs["Conventions"]
        assert attrs["engine_source_hash"] == engine_source_hash()
        assert "numba" in json.loads(attrs["package_versions"])
        assert attrs["param_shields"] == pytest.approx(0.25)
        assert attrs["param_bed_restitution_tangential"] == pytest.approx(0.75)  # Table 2
        assert json.loads(attrs["parameters_json"])["seed"] == params.seed


def test_write_is_atomic_and_leaves_no_temporary_file(tmp_path):
    ds = xr.Dataset({"a": ("x", np.arange(3.0))})
    target = tmp_path / "out.nc"
    write_netcdf(ds, target)
    assert sorted(os.listdir(tmp_path)) == ["out.nc"]
    broken = xr.Dataset({"a": ("x", np.array([object()], dtype=object))})  # cannot be encoded
    with pytest.raises((TypeError, ValueError)):
        write_netcdf(broken, tmp_path / "broken.nc")
    assert sorted(os.listdir(tmp_path)) == ["out.nc"]


# --- the writer cannot fail after a run: what it writes is checked before ---------------------------
@pytest.mark.parametrize(
    "attrs",
    [
        {"flag": True},
        {"nothing": None},
        {"nested": {"a": 1}},
        {"huge": 2**64},
        {"a/b": "x"},
        {"trailing ": "x"},
        {"ctrl\x01": "x"},
        {"": "x"},
        {"text": "a\x00b"},
        {"text": "\ud800"},
        {"n" * 300: 1},
    ],
)
def test_attributes_netcdf_cannot_hold_are_refused_before_a_file_is_made(tmp_path, attrs):
    ds = xr.Dataset({"a": ("x", np.arange(3.0))}, attrs=attrs)
    with pytest.raises(OutputAttributeError):
        check_attributes(attrs)
    with pytest.raises(OutputAttributeError):
        write_netcdf(ds, tmp_path / "out.nc")
    assert os.listdir(tmp_path) == []


def test_attributes_netcdf_holds_pass_the_check(tmp_path):
    attrs = {"t": "é✓ text", "i": 2**63 - 1, "neg": -(2**63), "f": float("nan"), "np": np.float32(1.5), "v": [1, 2]}
    check_attributes(attrs)
    write_netcdf(xr.Dataset({"a": ("x", np.arange(3.0))}, attrs=attrs), tmp_path / "out.nc")


@pytest.mark.parametrize(
    "name, fragment",
    [("x\x00y.nc", "cannot be a file"), ("n" * 250 + ".nc", "too long"), ("file.txt/out.nc", "not a directory")],
)
def test_output_paths_that_cannot_be_written_are_refused_before(tmp_path, name, fragment):
    (tmp_path / "file.txt").write_text("")
    with pytest.raises(OutputPathError, match=fragment):
        check_writable(os.path.join(tmp_path, name))


def test_an_absurd_but_accepted_run_is_written(tmp_path):
    """The largest seed, labels of every allowed kind, limits at their maximum: checked up front, written after."""
    params = quick_params(
        bed_model="regular",
        group_stage=False,
        seed=LARGEST_SEED,
        labels={"x.y-z+1": "é✓ \t" * 1000, "n": 3, "_": "", "case": "true"},
        max_memory_mb=1e7,
        max_particle_steps=1e18,
        pilot_saltations=20,
    )
    target = tmp_path / "absurd.nc"
    check_output(params, target)
    write_netcdf(run_simulation(params), target)
    with xr.open_dataset(target) as ds:
        assert int(ds.seed) == LARGEST_SEED and ds.attrs["seed"] == LARGEST_SEED
        assert ds.attrs["label_x.y-z+1"] == "é✓ \t" * 1000 and ds.attrs["label_n"] == "3"
        assert json.loads(ds.attrs["parameters_json"])["max_particle_steps"] == 1e18
