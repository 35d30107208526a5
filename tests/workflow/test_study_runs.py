"""The study's runs as data (workflow/scripts/study_runs.py): the table of cases common.smk builds
from the config and the flat parameters of one run, without Snakemake."""

from __future__ import annotations

import sys

import pytest
import yaml
from snakemake.exceptions import WorkflowError
from support import REPO, TINY

from saltation.parameters import BED_MODELS, GRAIN_COUNT_CLOSURES, IRREGULAR_BED_READINGS
from saltation.study_config import study_engine_values

sys.path.insert(0, str(REPO / "workflow" / "scripts"))

import study_runs  # noqa: E402


@pytest.fixture(scope="module")
def tiny():
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    for key, value in yaml.safe_load(TINY.read_text()).items():
        config[key] = value
    sweep = {study_runs.tau_label(t): float(t) for t in config["sweep"]["shields"]}
    calib = float(config["sweep"]["shields"][0])
    return config, sweep, calib, study_runs.run_kinds(config, BED_MODELS, sweep, calib)


def parameters(tiny, case, bed, tau, seed=1):
    config, _, _, kinds = tiny
    return study_runs.run_parameters(kinds, lambda b: study_engine_values(config, b), case, bed, tau, seed)


def test_the_table_holds_every_case_of_the_config_and_no_other(tiny):
    # arrange
    config, sweep, calib, kinds = tiny
    calibration = {(study_runs.calibration_case_name(c), c["bed_model"]) for c in config["calibration"]["cases"]}
    # act
    cases = set(kinds)
    # assert: sweep, coupled and each closure's coupled runs on every bed; the calibration cases on
    # their own bed; the eq. (1) readings of the irregular bed's sweep and calibration only
    for bed in BED_MODELS:
        assert {("sweep", bed), ("mixed", bed)} | {(f"mixed-{c}", bed) for c in GRAIN_COUNT_CLOSURES} <= cases
    assert calibration <= cases
    readings = {(c, b) for c, b in cases if c.startswith("eq1-")}
    bases = ["sweep"] + [c for c, b in calibration if b == "irregular"]
    assert readings == {(study_runs.eq1_case_name(r, c), "irregular") for r in IRREGULAR_BED_READINGS for c in bases}
    assert kinds["sweep", "regular"].shields == sweep
    assert all(kinds[k].shields == {study_runs.tau_label(calib): calib} for k in calibration)


def test_a_sweep_run_is_the_study_sections_the_bed_and_the_run(tiny):
    # arrange
    config, sweep, _, _ = tiny
    tau = next(iter(sweep))
    # act
    values = parameters(tiny, "sweep", "regular", tau, seed="2")
    # assert
    expected = study_engine_values(config, "regular")
    assert {k: values[k] for k in expected} == study_runs.canonical(expected)
    run = (values["bed_model"], values["shields"], values["seed"], values["group_stage"])
    assert run == ("regular", sweep[tau], 2, True)
    assert values["labels"] == {"case": "sweep", "workflow": study_runs.WORKFLOW_LABEL}


def test_a_variant_is_its_base_run_with_its_override_and_its_own_case(tiny):
    # arrange
    _, sweep, _, _ = tiny
    tau, reading = next(iter(sweep)), IRREGULAR_BED_READINGS[-1]
    case = study_runs.eq1_case_name(reading, "sweep")
    # act
    base, variant = parameters(tiny, "sweep", "irregular", tau), parameters(tiny, case, "irregular", tau)
    # assert
    assert variant == {**base, "bed_height_reading": reading, "labels": {**base["labels"], "case": case}}


def test_a_coupled_run_sets_the_coupling_over_the_study(tiny):
    # arrange
    config, sweep, _, _ = tiny
    tau = next(iter(sweep))
    # act
    values = parameters(tiny, "mixed", "temporarily_set", tau)
    # assert
    assert values["mixed_flow"] is True
    assert values["coupling_closure"] == config["mixed_flow"]["coupling_closure"]
    assert all(values[k] == v for k, v in config["mixed_flow"]["numerics"].items())


def test_a_run_the_config_does_not_make_is_refused(tiny):
    # arrange: the eq. (1) readings are runs of the irregular bed only
    _, sweep, _, _ = tiny
    case = study_runs.eq1_case_name(IRREGULAR_BED_READINGS[0], "sweep")
    # act, assert
    with pytest.raises(WorkflowError, match="no run"):
        parameters(tiny, case, "regular", next(iter(sweep)))
    with pytest.raises(WorkflowError, match="no run"):
        parameters(tiny, "sweep", "regular", "99")


def test_the_coupled_case_of_the_configured_closure_is_the_study_own():
    # act, assert
    assert study_runs.closure_case_name("a", "a") == "mixed"
    assert study_runs.closure_case_name("b", "a") == "mixed-b"
