"""The fitted bed coefficients a study reads (config key calibration_fits.coefficients,
workflow/scripts/fitted_coefficients.py): the extended variant types none and its committed file is what
today's fits would write; on the tiny study, a fit run twice writes the same file, the file's values act on
the runs exactly as typed coefficients would, and a target file change reruns the fit and the file only."""

from __future__ import annotations

import copy
import json
import os
import shutil
import sys

import pytest
import yaml
from support import REPO, TINY, copy_workflow, snakemake
from test_workflow_pipeline import planned_jobs, simulate_outputs

sys.path.insert(0, str(REPO / "workflow" / "scripts"))
import fitted_coefficients  # noqa: E402

EXTENDED = REPO / "workflow" / "variants" / "extended.yaml"
TARGETS = "workflow/calibration/synthetic_regular_e065_f045.csv"
FIT = "tiny-regular"  # a fit of its own name: the tiny study's synthetic-example is left alone


def fit_json(bed="regular", e=0.6, f=0.5, identified=(True, False), on_bound=("", "high"), engine="abc", seeds=(1,)):
    """A fit.json as output/calibration_report.fit_summary writes it (the keys the file takes)."""
    coefficients = {}
    for name, value, ident, bound in zip(fitted_coefficients.COEFFICIENTS, (e, f), identified, on_bound, strict=True):
        coefficients[name] = dict(
            value=value,
            standard_error=0.01,
            half_width_95=0.02 if ident else 0.4,
            bounds=[0.1, 0.85],
            on_bound=bound,
            identified=ident,
        )
    return dict(
        bed_model=bed,
        coefficients=coefficients,
        calibrated=False,
        mean_squared_residual=0.5,
        seeds=list(seeds),
        provenance=dict(engine_source_hash=engine),
    )


def inputs_of(tmp_path, bed="regular", engine="abc", text="quantity,shields,value,uncertainty\n"):
    target = tmp_path / "targets.csv"
    if not target.exists():
        target.write_text(text)
    return fitted_coefficients.fit_inputs(f"fit-{bed}", bed, {"dt": 1e-4}, [1], 4, [str(target)], [], engine)


# --- the file's content ---------------------------------------------------------------------------------
def test_a_coefficient_on_its_bound_or_not_identified_is_flagged(tmp_path):
    document = fitted_coefficients.coefficients_document([(fit_json(), inputs_of(tmp_path))], "test")
    flags = document["beds"]["regular"]["flags"]
    assert len(flags) == 2, flags  # f: on its high bound, and not identified; e: neither
    assert all(flag.startswith("regular bed: f = 0.500") for flag in flags)
    assert any("high bound" in flag for flag in flags) and any("NOT IDENTIFIED" in flag for flag in flags)


def test_a_changed_target_file_or_engine_makes_the_file_stale(tmp_path):
    inputs = inputs_of(tmp_path)
    entry = fitted_coefficients.coefficients_document([(fit_json(), inputs)], "test")["beds"]["regular"]
    assert fitted_coefficients.stale_reasons(entry, inputs) == []
    (tmp_path / "targets.csv").write_text("quantity,shields,value,uncertainty\nmean_height,0.1,1,0.1\n")
    changed = fitted_coefficients.stale_reasons(entry, inputs_of(tmp_path))
    assert changed == [f"a target file changed (targets.{tmp_path / 'targets.csv'})"], changed
    other_engine = fitted_coefficients.stale_reasons(entry, dict(inputs, engine_source_hash="def"))
    assert other_engine == ["the engine's source changed (engine_source_hash)"]


def test_a_fit_made_by_another_engine_or_two_fits_of_one_bed_are_refused(tmp_path):
    inputs = inputs_of(tmp_path)
    with pytest.raises(fitted_coefficients.CoefficientsError, match="re-run the fit"):
        fitted_coefficients.coefficients_document([(fit_json(engine="old"), inputs)], "test")
    with pytest.raises(fitted_coefficients.CoefficientsError, match="one per bed"):
        fitted_coefficients.coefficients_document([(fit_json(), inputs), (fit_json(), inputs)], "test")


def test_a_file_that_is_not_a_coefficients_file_is_refused(tmp_path):
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"beds": {"regular": {}}}))
    with pytest.raises(fitted_coefficients.CoefficientsError, match="not a coefficients file"):
        fitted_coefficients.read_coefficients(path)


# --- the extended variant ----------------------------------------------------------------------------
def test_the_extended_variant_types_no_bed_coefficient_and_names_its_fits_file():
    variant = yaml.safe_load(EXTENDED.read_text())
    typed = [
        (bed, key)
        for bed, values in variant.get("bed_models", {}).items()
        for key in values
        if key in fitted_coefficients.COEFFICIENTS
    ]
    assert typed == []
    path = REPO / variant["calibration_fits"]["coefficients"]
    beds = fitted_coefficients.read_coefficients(path)["beds"]
    assert sorted(beds) == sorted(fit["bed_model"] for fit in variant["calibration_fits"]["fits"])


@pytest.mark.workflow
def test_the_extended_coefficients_file_is_what_todays_fits_would_write(tmp_path):
    # a fit with the same inputs gives the same coefficients (the determinism test below), so the committed
    # file agrees with a fresh fit exactly when the inputs it records are today's: the workflow says STALE
    # otherwise (targets, fit settings or engine changed since the fit; `snakemake calibration_fits` re-fits)
    workdir = copy_workflow(tmp_path / "w")
    proc = snakemake(workdir, "-n", "calibration_fits", "--configfile", "workflow/variants/extended.yaml")
    text = proc.stdout + proc.stderr
    assert "STALE" not in text and "does not exist" not in text, text[-3000:]
    assert "rule calibration_fit:" in text  # a fresh copy has no fit.json: the dry run plans the fits


# --- on the tiny study ---------------------------------------------------------------------------------
def tiny_fit_config(workdir, name="tiny_fit", change=None) -> str:
    """The tiny config with one quick fit of the regular bed whose coefficients the study reads."""
    cfg = yaml.safe_load(TINY.read_text())
    cfg["calibration_fits"] = dict(
        coefficients="fitted_coefficients.json",
        seeds=1,
        grid=2,
        fits=[
            dict(
                name=FIT,
                bed_model="regular",
                targets=TARGETS,
                parameters=dict(
                    pilot_spinup_hops=5,
                    pilot_saltations=100,
                    group_target_saltations=300,
                    group_max_time=1.0,
                    checkpoint_interval=0.25,
                    domain_length_over_d=40,
                ),
            )
        ],
    )
    if change:
        change(cfg)
    path = workdir / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path.name


@pytest.fixture(scope="module")
def fitted(tiny_study):
    config = tiny_fit_config(tiny_study)
    snakemake(tiny_study, "-j2", "calibration_fits", "--configfile", config)
    yield tiny_study, config
    (tiny_study / "fitted_coefficients.json").unlink(missing_ok=True)  # the other tests' study has no such file


@pytest.mark.workflow
def test_nothing_to_redo_after_the_fits(fitted):
    workdir, config = fitted
    assert planned_jobs(workdir, "calibration_fits", "--configfile", config) == {}


@pytest.mark.workflow
def test_the_same_fit_run_twice_writes_the_same_coefficients(fitted):
    workdir, config = fitted
    first = json.loads((workdir / "fitted_coefficients.json").read_text())
    shutil.rmtree(workdir / "results" / "calibration_fits" / FIT)
    snakemake(workdir, "-j2", "calibration_fits", "--configfile", config)
    second = json.loads((workdir / "fitted_coefficients.json").read_text())
    assert second["beds"] == first["beds"]  # values, intervals, flags and the recorded inputs, bit for bit
    assert first["beds"]["regular"]["inputs"]["seeds"] == [1]  # the seeds of the common random numbers


@pytest.mark.workflow
def test_the_files_coefficients_act_on_the_runs_as_typed_ones_would(fitted):
    # the runs follow the file through their parameters: exactly the jobs that typing the same (e, f) into
    # bed_models.regular plans (that bed's runs and what aggregates them), no fit and nothing else
    workdir, config = fitted
    values = fitted_coefficients.bed_values(json.loads((workdir / "fitted_coefficients.json").read_text()))
    typed = copy.deepcopy(yaml.safe_load(TINY.read_text()))
    typed["bed_models"]["regular"].update(values["regular"])
    (workdir / "typed.yaml").write_text(yaml.safe_dump(typed, sort_keys=False))
    from_file = planned_jobs(workdir, "--configfile", config)
    by_hand = planned_jobs(workdir, "--configfile", "typed.yaml")
    sims = simulate_outputs(from_file)
    assert sims and all(s.startswith(("results/runs/sweep/regular/", "results/runs/mixed/regular/")) for s in sims)
    assert sims == simulate_outputs(by_hand)
    assert set(from_file) == set(by_hand) | {"provenance"}  # provenance.json records the file's coefficients
    assert not {"calibration_fit", "calibration_coefficients"} & set(from_file)


@pytest.mark.workflow
def test_a_target_file_change_reruns_the_fit_and_the_file_and_nothing_else(fitted):
    workdir, config = fitted
    targets = workdir / TARGETS
    text, stat = targets.read_text(), targets.stat()
    study_before = planned_jobs(workdir, "--configfile", config)
    try:
        targets.write_text(text + "mean_length,0.2,,15.0,0.3\n")  # one target more
        fits = planned_jobs(workdir, "calibration_fits", "--configfile", config)
        study_after = planned_jobs(workdir, "--configfile", config)
        proc = snakemake(workdir, "-n", "calibration_fits", "--configfile", config)
    finally:
        targets.write_text(text)
        os.utime(targets, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert {rule: len(outputs) for rule, outputs in fits.items()} == {
        "calibration_fit": 1,
        "calibration_coefficients": 1,
        "calibration_fits": 1,
    }, fits
    # the study reads the file's values, which only the re-fit changes: until then it plans what it did
    assert study_after == study_before
    assert "STALE for the regular bed: a target file changed" in proc.stdout + proc.stderr
