"""Datasets a data repository accepts: every netCDF file the tiny study writes (runs, datasets) and
the archive's copies pass the IOOS compliance checker, CF-1.10 without a single message and
ACDD-1.3 with none outside the lists of saltation.output.metadata that docs/metadata.md explains."""

from __future__ import annotations

import tarfile

import netCDF4
import pytest
from compliance import check_all, check_both, unexpected
from support import snakemake

from saltation.output import metadata

pytestmark = pytest.mark.workflow  # the full suite's lane (pyproject.toml, README "Tests")


@pytest.fixture(scope="module")
def netcdf_files(tiny_study, tmp_path_factory):
    """Every netCDF file under results/ and every one in the archive (built here)."""
    snakemake(tiny_study, "-j2", "archive", "--configfile", "tiny.yaml")
    (archive,) = (tiny_study / "results/archive").glob("*.tar.gz")
    unpacked = tmp_path_factory.mktemp("archive")
    with tarfile.open(archive) as tar:
        tar.extractall(unpacked, filter="data")
    results = sorted((tiny_study / "results").rglob("*.nc"))
    assert any("runs" in p.parts for p in results) and any("datasets" in p.parts for p in results)
    copies = sorted(unpacked.glob("*/**/*.nc"))
    assert len(copies) == len(list((tiny_study / "results").glob("datasets/*.nc"))), copies
    return results + copies


def test_every_file_passes_cf_and_acdd_but_for_the_documented_exceptions(netcdf_files):
    reports = check_all(netcdf_files)
    problems = [p for cf, acdd in reports for p in unexpected(cf, acdd)]
    assert not problems, "\n".join(problems[:50])
    for cf, _acdd in reports:
        assert cf.scored == cf.possible, cf.path


def test_the_cache_changes_no_result(netcdf_files, tmp_path):
    # tests/compliance.py caches the checker's variable-listing helpers; the reports must be the
    # checker's own (a run file: the most variables; a dataset; and one the checker faults).
    run = next(p for p in netcdf_files if "runs" in p.parts)
    dataset = next(p for p in netcdf_files if "datasets" in p.parts)
    faulty = tmp_path / "faulty.nc"
    faulty.write_bytes(dataset.read_bytes())
    with netCDF4.Dataset(faulty, "a") as nc:
        nc.delncattr("keywords")
        first = next(v for v in nc.variables.values() if v.dimensions and v.dimensions[0] in nc.variables)
        first.setncattr("standard_name", "not_a_standard_name")
    for path in (run, dataset, faulty):
        for cached, plain in zip(check_both(path), check_both(path, cache=False), strict=True):
            assert (cached.scored, cached.possible, sorted(cached.messages), cached.exceptions) == (
                plain.scored,
                plain.possible,
                sorted(plain.messages),
                plain.exceptions,
            ), path
    assert unexpected(*check_both(faulty))


def test_every_variable_has_a_coverage_content_type_and_a_standard_name_or_a_documented_reason(netcdf_files):
    # The checker asks only of the variables it takes for geophysical ones; this asks of all.
    problems = []
    for path in netcdf_files:
        with netCDF4.Dataset(path) as nc:
            for name, var in nc.variables.items():
                attrs = var.ncattrs()
                if getattr(var, "coverage_content_type", None) not in metadata.COVERAGE_CONTENT_TYPE_VALUES:
                    problems.append(f"{path}: {name} has no valid coverage_content_type")
                if "standard_name" not in attrs and not metadata.lacks_standard_name(name):
                    problems.append(f"{path}: {name} has no standard_name and is not in NO_STANDARD_NAME")
                if "standard_name" in attrs and metadata.lacks_standard_name(name):
                    problems.append(f"{path}: {name} has a standard_name but is listed in NO_STANDARD_NAME")
    assert not problems, "\n".join(problems[:50])


def test_every_file_carries_the_config_metadata_and_an_id_of_its_own(netcdf_files, tiny):
    ids = set()
    for path in netcdf_files:
        with netCDF4.Dataset(path) as nc:
            for key in metadata.PROJECT_FIELDS:
                if key != "id_prefix":
                    assert nc.getncattr(key) == tiny["metadata"][key], (path, key)
            assert nc.getncattr("id").startswith(tiny["metadata"]["id_prefix"] + "/")
            assert " " not in nc.getncattr("id")
            if "results" in path.parts:
                ids.add(nc.getncattr("id"))
    assert len(ids) == len([p for p in netcdf_files if "results" in p.parts])
