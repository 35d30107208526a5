"""The calibration fits and the sensitivity analysis as Snakemake targets on the tiny study: the
sensitivity dataset and figure, nothing to redo after them, and which jobs a change of a target file
or of the design reruns (the fits are not part of the study: a newer target file plans no study job)."""

from __future__ import annotations

import json
import os

import pytest
import xarray as xr
from support import snakemake
from test_workflow_pipeline import EVERY_CONFIG_CHANGE, planned_jobs, variant

pytestmark = pytest.mark.workflow  # the full suite's lane (pyproject.toml, README "Tests")


@pytest.fixture(scope="module")
def with_sensitivity(tiny_study):
    snakemake(tiny_study, "-j2", "sensitivity", "--configfile", "tiny.yaml")
    return tiny_study


def test_the_sensitivity_target_writes_its_dataset_and_figure(with_sensitivity, tiny):
    ds = xr.load_dataset(with_sensitivity / "results/datasets/sensitivity.nc")
    design = tiny["sensitivity"]
    assert list(ds.parameter.values) == design["parameters"]
    assert ds.sizes["sobol_parameter"] == design["sobol"]["max_parameters"]
    assert ds.morris_mu_star.notnull().all() and (ds.morris_mu_star >= 0).all()
    assert json.loads(ds.attrs["sensitivity_design"])["morris"] == design["morris"]
    assert ds.attrs["sensitivity_runs"] == (2 * 5 + 4 * 4) * 1 * 1  # r (k + 1) + N (k_s + 2)
    assert (with_sensitivity / "results/figures/sensitivity.png").stat().st_size > 0


def test_nothing_to_redo_after_the_sensitivity_target(with_sensitivity):
    assert planned_jobs(with_sensitivity, "sensitivity", "--configfile", "tiny.yaml") == {}


def test_a_design_change_reruns_the_analysis_and_its_figure_only(with_sensitivity):
    def more(cfg):
        cfg["sensitivity"]["morris"]["trajectories"] = 3

    config = variant(with_sensitivity, "more_trajectories", more)
    jobs = planned_jobs(with_sensitivity, "sensitivity", "all", "--configfile", config)
    assert set(jobs) - {"all", "sensitivity"} - EVERY_CONFIG_CHANGE == {"sensitivity_analysis", "sensitivity_figure"}, (
        jobs
    )


def test_the_fits_targets_are_no_input_of_the_study(tiny_study):
    targets = tiny_study / "workflow/calibration/synthetic_regular_e065_f045.csv"
    stat = targets.stat()
    try:
        os.utime(targets, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**10))  # a newer target file
        study = planned_jobs(tiny_study, "--configfile", "tiny.yaml")
        fits = planned_jobs(tiny_study, "calibration_fits", "--configfile", "tiny.yaml")
    finally:
        os.utime(targets, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert study == {}, study  # the study does not read the fits' targets
    assert set(fits) - {"calibration_fits"} <= {"calibration_fit"}, fits
    assert len(fits["calibration_fit"]) == 1
