"""A wrong config stops the workflow before any job runs, with a message that names the key."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

pytestmark = pytest.mark.workflow  # the full suite's lane (pyproject.toml, README "Tests")

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture()
def workdir(tmp_path):
    shutil.copy(REPO / "Snakefile", tmp_path)
    shutil.copy(REPO / "config.yaml", tmp_path)
    shutil.copytree(REPO / "workflow", tmp_path / "workflow", ignore=shutil.ignore_patterns("__pycache__"))
    return tmp_path


def run_with(workdir: Path, change) -> subprocess.CompletedProcess:
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    change(cfg)
    (workdir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    # -j1, not -n: if validation let the config through, jobs would really start.
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-j1", "engine_cache"],
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ),
    )


def assert_rejected(proc, workdir, *fragments):
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0, text
    for fragment in fragments:
        assert fragment in text, f"{fragment!r} not in:\n{text[-3000:]}"
    assert not (workdir / "results").exists(), "a job ran despite the bad config"


def test_the_default_config_is_valid(workdir):
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-q"], cwd=workdir, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_misspelled_top_level_key(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c.update(sweeps=c["sweep"])),
        workdir,
        "config key 'sweeps' is not a key of the top level; did you mean 'sweep'?",
    )


def test_misspelled_nested_key(workdir):
    def change(c):
        c["numerics"]["group_target_saltation"] = c["numerics"].pop("group_target_saltations")

    assert_rejected(
        run_with(workdir, change),
        workdir,
        "config key 'numerics.group_target_saltation' is not a key of section 'numerics'; "
        "did you mean 'group_target_saltations'?",
    )


def test_a_misspelled_key_is_said_in_a_few_lines_not_a_schema_dump(workdir):
    def change(c):
        c["physics"]["grain_diamter"] = c["physics"].pop("grain_diameter")

    proc = run_with(workdir, change)
    text = proc.stdout + proc.stderr
    assert_rejected(proc, workdir, "config key 'physics.grain_diamter'", "did you mean 'grain_diameter'?")
    assert "Failed validating" not in text and len(text.splitlines()) < 10, text


def test_missing_key(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["bed_models"]["regular"].pop("bed_restitution_normal")),
        workdir,
        "'bed_restitution_normal' is a required property",
        "config key 'bed_models.regular'",
    )


def test_wrong_type(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["sweep"].update(seeds="three")),
        workdir,
        "'three' is not of type 'integer'",
        "config key 'sweep.seeds'",
    )


def test_out_of_range(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["bed_models"]["irregular"].update(bed_restitution_tangential=1.2)),
        workdir,
        "greater than the maximum",
        "config key 'bed_models.irregular.bed_restitution_tangential'",
    )


def test_shields_at_or_below_critical(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["sweep"]["shields"].append(0.04)),
        workdir,
        "config key 'sweep.shields'",
        "critical",
    )


def test_time_step_too_large_for_the_flow(workdir):
    assert_rejected(run_with(workdir, lambda c: c["numerics"].update(dt=0.01)), workdir, "config key 'numerics.dt'")


def test_unknown_figure_selection(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["figures"].update(fig13_shields=[0.7])),
        workdir,
        "config key 'figures.fig13_shields'",
    )


def test_unknown_calibration_case_in_a_figure(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["figures"].update(fig07_cases=["regular-e0.90-f0.40"])),
        workdir,
        "config key 'figures.fig07_cases'",
    )


def test_bad_mixed_flow_value(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["mixed_flow"].update(coupling_relaxation=0)),
        workdir,
        "config key 'mixed_flow.coupling_relaxation'",
    )


def test_misspelled_metadata_key(workdir):
    def change(c):
        c["metadata"]["creater_name"] = c["metadata"].pop("creator_name")

    assert_rejected(
        run_with(workdir, change),
        workdir,
        "config key 'metadata.creater_name' is not a key of section 'metadata'; did you mean 'creator_name'?",
    )


def test_metadata_party_type_is_one_of_acdd_s(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["metadata"].update(creator_type="robot")),
        workdir,
        "config key 'metadata.creator_type'",
    )


def test_the_metadata_section_has_the_engine_s_keys_everywhere():
    from saltation.output.metadata import PARTY_TYPES, PROJECT_FIELDS

    schema = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())["properties"]["metadata"]
    assert list(schema["properties"]) == list(PROJECT_FIELDS) == schema["required"]
    assert schema["properties"]["creator_type"]["enum"] == list(PARTY_TYPES)
    for path in (REPO / "config.yaml", REPO / "tests/workflow/config/tiny.yaml"):
        assert list(yaml.safe_load(path.read_text())["metadata"]) == list(PROJECT_FIELDS), path


def dry_run(workdir: Path, change, *targets) -> subprocess.CompletedProcess:
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    change(cfg)
    (workdir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", *targets],
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_an_invalid_calibration_fit_refuses_only_its_own_target(workdir):
    def bad_fit(c):
        c["calibration_fits"]["fits"][0]["parameters"]["dt"] = 0.005

    assert dry_run(workdir, bad_fit).returncode == 0  # `all` does not need the fit
    proc = dry_run(workdir, bad_fit, "calibration_fits")
    assert proc.returncode != 0
    assert "config key 'calibration_fits.fits[0].parameters.dt' (fit synthetic-example)" in proc.stdout + proc.stderr


def test_fig13_follows_a_changed_sweep_and_its_error_prints_numbers(workdir):
    assert dry_run(workdir, lambda c: c["sweep"].update(shields=[0.08, 0.15])).returncode == 0
    proc = run_with(workdir, lambda c: c["figures"].update(fig13_shields=[0.7]))
    assert_rejected(proc, workdir, "0.7 is not one of sweep.shields [0.06, 0.08, 0.1, 0.15, 0.2, 0.23, 0.3, 0.4, 0.5]")


def test_figs_7_8_runs_move_to_the_sweeps_shields_number_nearest_the_papers_023(workdir):
    # arrange: a sweep without the paper's 0.23, calibration.shields left at auto
    def sweep_without_023(c):
        c["sweep"].update(shields=[0.08, 0.2, 0.3])

    # act
    auto = dry_run(workdir, sweep_without_023, "existence_density")
    chosen = dry_run(
        workdir, lambda c: (sweep_without_023(c), c["calibration"].update(shields=0.3)), "existence_density"
    )
    # assert: auto takes 0.2 (nearest 0.23), a number is taken as it is
    assert auto.returncode == 0 and chosen.returncode == 0, auto.stderr + chosen.stderr
    assert "results/runs/calib-e0.70-f0.40/regular/tau-0.2/seed-1.nc" in auto.stdout, auto.stdout[-3000:]
    assert "tau-0.23" not in auto.stdout
    assert "results/runs/calib-e0.70-f0.40/regular/tau-0.3/seed-1.nc" in chosen.stdout


def test_a_value_of_neither_allowed_kind_is_told_what_is_allowed(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["calibration"].update(shields=-1)),
        workdir,
        "config key 'calibration.shields': -1 is not valid under any of the given schemas; allowed: ",
        "or auto",
    )


def test_unknown_reading_of_the_report(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["readings"].update(hop="camera")), workdir, "'camera' is not one of", "hop"
    )


def test_unknown_reading_of_eq1(workdir):
    assert_rejected(
        run_with(workdir, lambda c: c["bed_models"]["irregular"].update(bed_height_reading="centre_of_mass")),
        workdir,
        "'centre_of_mass' is not one of",
        "bed_height_reading",
    )


def test_reduced_sweep_of_the_readings_outside_the_sweep_refuses_only_the_readings_target(workdir):
    def outside(c):
        c["readings"]["matrix"]["sweep"].update(shields=[0.7])

    assert dry_run(workdir, outside).returncode == 0  # `all` does not need the readings matrix
    proc = dry_run(workdir, outside, "readings")
    assert proc.returncode != 0
    assert "config key 'readings.matrix.sweep.shields': 0.7 is not one of sweep.shields" in proc.stdout + proc.stderr
