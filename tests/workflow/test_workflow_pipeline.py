"""The study pipeline end to end on a tiny configuration, then dry runs that prove which jobs each
kind of change reruns (bed coefficient, new Shields number, figure code, engine source).

The workflow runs in a temporary copy of the repository's workflow files, so the checkout's own
results/ is never touched. One full run (about a minute on 2 cores) serves every test here.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from deposit_checks import check_datacite_fields, check_files
from support import BEDS, TINY, snakemake

pytestmark = pytest.mark.workflow  # the full suite's lane (pyproject.toml, README "Tests")

FIGURES = [
    "fig04_bed_elevation",
    "fig05_normal_deviation",
    "fig07_existence_temporarily_regular",
    "fig08_existence_regular_irregular",
    "fig09_contact_velocities",
    "fig10_saltation_length",
    "fig11_saltation_height",
    "fig13_vertical_velocity_pdfs",
    "fig13_vertical_velocity_pdfs_collision_free",
    "fig12_correction_ratio",
    "fig10_saltation_length_corrected",
    "fig11_saltation_height_corrected",
    "fig_grain_velocity_transport",
    "fig_validation",
    "fig_momentum_budget",
]


@pytest.fixture(scope="module")
def study(tiny_study):
    return tiny_study


def planned_jobs(workdir: Path, *args: str, env: dict | None = None) -> dict[str, list[str]]:
    """rule -> outputs of the jobs a dry run would execute, sorted: Snakemake's plan order varies between
    runs of the same plan, so only the set of jobs of each rule is compared."""
    proc = snakemake(workdir, "-n", *args, env=env)
    text = proc.stdout + proc.stderr
    jobs: dict[str, list[str]] = {}
    for block in re.split(r"\n\s*\n|\n(?=\[)", text):
        m = re.search(r"^(?:local)?rule (\w+):", block, re.M)
        if not m:
            continue
        out = re.search(r"^\s+output: (.*)$", block, re.M)
        jobs.setdefault(m.group(1), []).append(out.group(1) if out else "")
    return {rule: sorted(outputs) for rule, outputs in jobs.items()}


def variant(workdir: Path, name: str, change) -> str:
    """A config file: the tiny config with one change applied; returns its path."""
    cfg = yaml.safe_load(TINY.read_text())
    change(cfg)
    path = workdir / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return str(path)


# --- the run itself --------------------------------------------------------------------------
def test_every_run_file_exists(study, tiny):
    taus = [f"{t:g}" for t in tiny["sweep"]["shields"]]
    for bed in BEDS:
        for tau in taus:
            for seed in range(1, tiny["sweep"]["seeds"] + 1):
                path = study / f"results/runs/sweep/{bed}/tau-{tau}/seed-{seed}.nc"
                assert path.stat().st_size > 0
                assert (study / f"results/logs/simulate/sweep/{bed}/tau-{tau}/seed-{seed}.log").exists()
                assert (study / f"results/benchmarks/simulate/sweep/{bed}/tau-{tau}/seed-{seed}.tsv").exists()
    calib = sorted(
        p.relative_to(study / "results/runs").as_posix()
        for p in (study / "results/runs").glob("calib-*/*/tau-0.23/seed-*.nc")
    )
    assert len(calib) == len(tiny["calibration"]["cases"]) * tiny["calibration"]["seeds"]
    assert "calib-e0.55-f0.40/irregular/tau-0.23/seed-1.nc" in calib


def test_run_files_carry_their_parameters(study):
    with xr.open_dataset(study / "results/runs/calib-e0.70-f0.40/temporarily_set/tau-0.23/seed-2.nc") as ds:
        assert float(ds.attrs["param_bed_restitution_tangential"]) == 0.7
        assert float(ds.attrs["param_bed_restitution_normal"]) == 0.4
        assert ds.attrs["label_case"] == "calib-e0.70-f0.40"
        assert int(ds["seed"]) == 2
    with xr.open_dataset(study / "results/runs/sweep/irregular/tau-0.3/seed-1.nc") as ds:
        assert float(ds.attrs["param_bed_restitution_tangential"]) == 0.55
        assert float(ds.attrs["param_shields"]) == 0.3


def test_saltation_statistics_dataset(study, tiny):
    with xr.open_dataset(study / "results/datasets/saltation_statistics.nc") as ds:
        assert list(ds["bed_model"].values) == BEDS
        np.testing.assert_allclose(ds["shields"].values, tiny["sweep"]["shields"])
        assert list(ds["flow"].values) == ["clear_water"]
        for name in (
            "saltation_length",
            "saltation_height",
            "impact_velocity_u",
            "impact_velocity_v",
            "rebound_velocity_u",
            "rebound_velocity_v",
        ):
            assert ds[name].dims == ("flow", "bed_model", "shields")
            assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
            assert np.isfinite(ds[name]).all()
            se = ds[name + "_se"].values
            assert np.isfinite(se).all() and (se >= 0).all()
            assert ds[name + "_per_seed"].shape == (3, len(tiny["sweep"]["shields"]), tiny["sweep"]["seeds"])
            mean_of_seeds = ds[name + "_per_seed"].mean("seed").values
            np.testing.assert_allclose(ds[name].values[0], mean_of_seeds)
        assert (ds["saltation_length"] > 0).all() and (ds["saltation_height"] > 0).all()
        assert (ds["impact_velocity_v"] < 0).all() and (ds["rebound_velocity_v"] > 0).all()
        assert ds.attrs["Conventions"].startswith("CF-")
        assert len(ds.attrs["engine_source_hash"]) == 64
        assert "numpy" in json.loads(ds.attrs["package_versions"])
        assert json.loads(ds.attrs["config_slice"])["layout"]["seeds"] == [1, 2]


def test_velocity_pdf_dataset(study):
    with xr.open_dataset(study / "results/datasets/contact_velocity_pdfs.nc") as ds:
        assert ds["pdf"].dims == ("flow", "bed_model", "shields", "contact", "vertical_speed")
        assert list(ds["contact"].values) == ["impact", "rebound"]
        width = float(ds["vertical_speed"].attrs["bin_width"])
        integral = ds["pdf_pooled"].sum("vertical_speed") * width
        n = ds["n_contacts_per_seed"]
        inside = 1 - (ds["fraction_outside_bins"] * n).sum("seed") / n.sum("seed")
        np.testing.assert_allclose(integral.values[0], inside.values, atol=1e-9)
        per_seed = ds["n_contacts_per_seed"].sum("seed").values
        np.testing.assert_array_equal(ds["n_contacts"].values[0], per_seed)
        assert (ds["n_contacts"] > 0).all()
        assert ds["pdf"].attrs["units"] == "s m-1"


def test_existence_density_dataset(study, tiny):
    with xr.open_dataset(study / "results/datasets/existence_density_calibration.nc") as ds:
        assert ds.sizes["calibration_case"] == len(tiny["calibration"]["cases"])
        assert list(ds["bed_model"].values) == [c["bed_model"] for c in tiny["calibration"]["cases"]]
        width = float(ds["height"].attrs["bin_width"])
        total = (ds["existence_density_per_seed"] * width).sum("height")
        below = ds["time_fraction_below_bins"] + ds["time_fraction_above_bins"]
        assert np.all(np.abs(total.values - 1) <= below.values + 1e-6)
        assert np.isfinite(ds["centroid"]).all() and np.isfinite(ds["centroid_se"]).all()
        assert (ds["centroid"] > 0).all()


def test_bed_elevation_dataset(study, tiny):
    with xr.open_dataset(study / "results/datasets/bed_elevation.nc") as ds:
        assert ds.sizes["bed_sample"] == tiny["analysis"]["bed_elevation"]["beds"]
        width = float(ds["elevation"].attrs["bin_width"])
        np.testing.assert_allclose(
            (ds["elevation_density"] * width).sum(), 1 - ds["fraction_outside_bins"].mean(), atol=1e-9
        )
        d = tiny["physics"]["grain_diameter"]
        assert 0.15 * d < float(ds["elevation_std"]) < 0.4 * d
        assert ds["deviation_from_normal"].attrs["units"] == "m-1"


def test_every_figure_exists_and_is_not_empty(study):
    for fig in FIGURES:
        for ext in ("png", "pdf"):
            path = study / f"results/figures/{fig}.{ext}"
            assert path.stat().st_size > 5000, path
        assert (study / f"results/figures/{fig}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (study / f"results/figures/{fig}.pdf").read_bytes()[:5] == b"%PDF-"


def test_claims_report_covers_every_claim(study):
    report = json.loads((study / "results/claims.json").read_text())
    assert [c["id"] for c in report["claims"]] == [1, 2, 3, 4, 5, 6, 7]
    for c in report["claims"]:
        assert c["verdict"] in ("reproduced", "partly reproduced", "not reproduced", "not evaluable")
        assert c["checks"] and all("numbers" in k for k in c["checks"])
        # a check passes, fails, or (a trend over the tiny study's two Shields numbers) is not evaluable, with why
        evaluated = [k for k in c["checks"] if k["status"] != "not evaluable"]
        assert all(isinstance(k["passed"], bool) for k in evaluated)
        assert all(k["passed"] is None and k["reason"] for k in c["checks"] if k not in evaluated)
        n_pass = sum(k["passed"] for k in evaluated)
        expected = (
            "not evaluable"
            if not evaluated
            else "reproduced"
            if n_pass == len(c["checks"])
            else "not reproduced"
            if n_pass == 0
            else "partly reproduced"
        )
        assert c["verdict"] == expected
    md = (study / "results/claims.md").read_text()
    for k in range(1, 8):
        assert f"## Claim {k} " in md
    assert "low-Shields regime" in md and "Contacts behind each PDF" in md


def test_nothing_to_do_after_a_complete_run(study):
    jobs = planned_jobs(study, "--configfile", "tiny.yaml")
    assert jobs == {}, jobs


def test_report_has_every_figure(study):
    snakemake(study, "--configfile", "tiny.yaml", "--report", "results/report.html")
    html = (study / "results/report.html").read_text(errors="replace")
    assert len(html) > 10000
    for fig in FIGURES:
        assert fig in html


def test_report_carries_the_study_pages_and_captions_with_the_values_used(study):
    snakemake(study, "--configfile", "tiny.yaml", "--report", "results/report.html")
    html = (study / "results/report.html").read_text(errors="replace")
    tiny = yaml.safe_load(TINY.read_text())
    for page in ("claims", "validation", "datasets", "config", "provenance"):
        assert f"{page}.html" in html
    d_mm = tiny["physics"]["grain_diameter"] * 1e3
    assert f"d = {d_mm:g} mm, s = {tiny['physics']['specific_gravity']:g}" in html  # every figure's caption
    assert "calibration cases " + ", ".join(tiny["figures"]["fig07_cases"]) in html  # not a static e, f
    config_page = (study / "results/report/config.html").read_text()
    assert "config.yaml, tiny.yaml" in config_page and f"{tiny['physics']['grain_diameter']:g} m" in config_page
    datasets_page = (study / "results/report/datasets.html").read_text()
    assert "flagged_runs_short_of_target" in datasets_page
    assert "<table>" in (study / "results/report/claims.html").read_text()


def test_the_datasets_count_the_flagged_runs_of_the_run_files(study):
    for case, dataset in (("sweep", "saltation_statistics"), ("mixed", "mixed_flow_correction")):
        flagged = 0
        for path in (study / "results/runs" / case).glob("*/*/*.nc"):
            with xr.open_dataset(path) as run:
                flagged += (int(run.quality_flags.sel(stage="group")) & 2) != 0  # unconverged
        with xr.open_dataset(study / f"results/datasets/{dataset}.nc") as ds:
            assert int(ds.flagged_runs_unconverged.sum()) == flagged, dataset


def test_archive(study, tmp_path):
    snakemake(study, "archive", "-j2", "--configfile", "tiny.yaml")
    tiny = yaml.safe_load(TINY.read_text())
    name = tiny["archive"]["name"]
    path = study / f"results/archive/{name}.tar.gz"
    with tarfile.open(path) as tar:
        names = tar.getnames()
        members = {n.split("/", 1)[1]: tar.extractfile(n).read() for n in names if tar.getmember(n).isfile()}
    assert all(n.startswith(name + "/") for n in names)
    for required in (
        "SHA256SUMS",
        "claims.md",
        "claims.json",
        "provenance.json",
        "config.resolved.yaml",
        "run_warnings.json",
        "run_warnings.md",
        "datasets/saltation_statistics.nc",
        "datasets/bed_elevation.nc",
    ):
        assert required in members, required
    for fig in FIGURES:
        assert f"figures/{fig}.png" in members and f"figures/{fig}.pdf" in members
    sums = [line.split("  ", 1) for line in members["SHA256SUMS"].decode().splitlines()]
    assert len(sums) >= 5 + 2 * len(FIGURES) + 4
    for digest, rel in sums:
        assert hashlib.sha256(members[rel]).hexdigest() == digest, rel
    prov = json.loads(members["provenance.json"])
    for key in ("git_describe", "package_versions", "platform", "engine_source_hash"):
        assert prov[key]
    assert prov["package_versions"]["snakemake"] != "not installed"
    resolved = yaml.safe_load(members["config.resolved.yaml"])
    assert resolved["sweep"] == tiny["sweep"]
    # the deposit metadata: DataCite fields from the config and provenance, every file it packs
    # described, every netCDF variable with the units and long_name of the archive's own copy
    assert "datacite.json" in {rel for _, rel in sums}
    record = json.loads(members["datacite.json"])
    assert record == json.loads((study / f"results/archive/{name}.datacite.json").read_text())  # the copy beside it
    check_datacite_fields(record)
    with tarfile.open(path) as tar:
        tar.extractall(tmp_path, filter="data")
    datasets = check_files(record, lambda rel: tmp_path / name / rel)
    assert {f["path"] for f in record["files"]} == {rel for _, rel in sums} - {"datacite.json"}
    assert {d["path"] for d in datasets} == {rel for rel in members if rel.endswith(".nc")}
    assert {"datasets/saltation_statistics.nc", "datasets/bed_elevation.nc"} <= {d["path"] for d in datasets}
    assert record["version"] == f"{prov['package_versions']['saltation']} (git {prov['git_describe']})"
    assert record["creators"][0]["name"] == tiny["metadata"]["creator_name"]
    assert record["rightsList"][0]["rights"] == tiny["metadata"]["license"]


def test_deposit_code_change_rebuilds_only_the_archive(study):
    snakemake(study, "archive", "-j2", "--configfile", "tiny.yaml")  # built (nothing to do after test_archive)
    module = study / "workflow/scripts/deposit.py"
    original, stat = module.read_text(), module.stat()
    try:
        module.write_text(original + "\n# a change to the deposit record\n")
        jobs = planned_jobs(study, "archive", "--configfile", "tiny.yaml")
    finally:
        module.write_text(original)
        os.utime(module, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert set(jobs) - {"archive"} == {"build_archive"}, jobs


# --- what reruns after each kind of change ------------------------------------------------------
def simulate_outputs(jobs):
    """The run files of the planned simulation jobs (each job also writes the file's .sha256 sidecar)."""
    return sorted(out.split(", ")[0] for out in jobs.get("simulate", []))


def test_bed_coefficient_change_reruns_only_that_bed(study, tiny):
    cfg = variant(study, "irregular_e", lambda c: c["bed_models"]["irregular"].update(bed_restitution_tangential=0.5))
    jobs = planned_jobs(study, "--configfile", cfg)
    sims = simulate_outputs(jobs)
    n_tau = len(tiny["sweep"]["shields"])
    assert len(sims) == n_tau * (tiny["sweep"]["seeds"] + tiny["mixed_flow"]["seeds"])
    assert all(s.startswith(("results/runs/sweep/irregular/", "results/runs/mixed/irregular/")) for s in sims), sims
    # the calibration runs set their own (e, f); the bed geometry does not depend on e
    assert "existence_density" not in jobs and "bed_elevation" not in jobs
    assert {
        "saltation_statistics",
        "velocity_pdfs",
        "fig10_saltation_length",
        "fig13_vertical_velocity_pdfs",
        "claims",
    } <= set(jobs)
    for fig in (
        "fig04_bed_elevation",
        "fig05_normal_deviation",
        "fig07_existence_temporarily_regular",
        "fig08_existence_regular_irregular",
    ):
        assert fig not in jobs


def test_bed_geometry_change_reruns_the_irregular_runs_and_figs_4_5(study, tiny):
    cfg = variant(study, "repose", lambda c: c["bed_models"]["irregular"].update(repose_angle_deg=28.0))
    jobs = planned_jobs(study, "--configfile", cfg)
    sims = simulate_outputs(jobs)
    assert sims and all("/irregular/" in s for s in sims)
    n_calib_irregular = sum(c["bed_model"] == "irregular" for c in tiny["calibration"]["cases"])
    n_tau = len(tiny["sweep"]["shields"])
    assert len(sims) == (n_tau + n_calib_irregular) * tiny["sweep"]["seeds"] + n_tau * tiny["mixed_flow"]["seeds"]
    assert {"bed_elevation", "fig04_bed_elevation", "fig05_normal_deviation", "existence_density"} <= set(jobs)


def test_new_shields_number_adds_only_its_jobs(study, tiny):
    cfg = variant(study, "more_tau", lambda c: c["sweep"]["shields"].append(0.2))
    jobs = planned_jobs(study, "--configfile", cfg)
    sims = simulate_outputs(jobs)
    expected = sorted(
        [f"results/runs/sweep/{b}/tau-0.2/seed-{s}.nc" for b in BEDS for s in range(1, tiny["sweep"]["seeds"] + 1)]
        + [
            f"results/runs/mixed/{b}/tau-0.2/seed-{s}.nc"
            for b in BEDS
            for s in range(1, tiny["mixed_flow"]["seeds"] + 1)
        ]
    )
    assert sims == expected
    assert "existence_density" not in jobs and "bed_elevation" not in jobs


def test_metadata_change_reruns_datasets_and_archive_but_no_simulation(study):
    cfg = variant(study, "creator", lambda c: c["metadata"].update(creator_name="A. Person", license="CC-BY-4.0"))
    jobs = planned_jobs(study, "all", "archive", "--configfile", cfg)
    assert "simulate" not in jobs and "compile_engine" not in jobs, jobs
    assert {
        "bed_elevation",
        "existence_density",
        "saltation_statistics",
        "velocity_pdfs",
        "mixed_flow_correction",
        "build_archive",
    } <= set(jobs), jobs


def test_figure_code_change_reruns_only_that_figure(study):
    script = study / "workflow/scripts/fig10_saltation_length.py"
    original, stat = script.read_text(), script.stat()
    try:
        script.write_text(original + "\n# a change to the figure code\n")
        jobs = planned_jobs(study, "--configfile", "tiny.yaml")
    finally:
        # Snakemake judges a script by its modification time: restore that too.
        script.write_text(original)
        os.utime(script, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert set(jobs) - {"all"} == {"fig10_saltation_length"}, jobs


# The resolved config is the whole config, and the report's pages show it: both follow every change of it.
EVERY_CONFIG_CHANGE = {"resolved_config", "report_pages"}


def test_figure_option_change_reruns_only_figures(study):
    cfg = variant(study, "dpi", lambda c: c["figures"].update(dpi=72))
    jobs = planned_jobs(study, "--configfile", cfg)
    assert set(jobs) - {"all"} - EVERY_CONFIG_CHANGE == {f for f in FIGURES}, jobs


def test_engine_change_reruns_every_simulation(study, tiny, tmp_path):
    import saltation

    # A copy of the engine with one comment more, found first on the path: its source hash differs.
    engine = tmp_path / "engine"
    shutil.copytree(Path(saltation.__file__).parent, engine / "saltation", ignore=shutil.ignore_patterns("__pycache__"))
    with open(engine / "saltation" / "simulation.py", "a") as fh:
        fh.write("\n# an engine change\n")
    env = {"PYTHONPATH": str(engine) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    jobs = planned_jobs(study, "--configfile", "tiny.yaml", env=env)
    n_runs = (
        3 * len(tiny["sweep"]["shields"]) * (tiny["sweep"]["seeds"] + tiny["mixed_flow"]["seeds"])
        + len(tiny["calibration"]["cases"]) * tiny["calibration"]["seeds"]
    )
    assert len(simulate_outputs(jobs)) == n_runs
    assert "compile_engine" in jobs and "bed_elevation" in jobs


# --- the simulation jobs run in threads of the Snakemake process: same result as the CLI ------------
def test_a_workflow_run_equals_the_same_run_from_the_cli(study, tmp_path):
    run_file = study / "results/runs/sweep/temporarily_set/tau-0.3/seed-2.nc"
    with xr.open_dataset(run_file) as ds:
        params = json.loads(ds.attrs["parameters_json"])
        expected = {k: ds[k].values.copy() for k in ("hop_length", "hop_height", "u_in", "v_out", "existence_density")}
    (tmp_path / "run.yaml").write_text(yaml.safe_dump(params))
    subprocess.run(
        [
            sys.executable,
            "-m",
            "saltation.cli",
            "run",
            "--config",
            str(tmp_path / "run.yaml"),
            "-o",
            str(tmp_path / "cli.nc"),
            "--quiet",
        ],
        check=True,
        timeout=300,
    )
    with xr.open_dataset(tmp_path / "cli.nc") as ds:
        for name, values in expected.items():
            np.testing.assert_array_equal(ds[name].values, values, err_msg=name)


def test_lint_suggests_nothing_but_software_environments(study):
    proc = snakemake(study, "--configfile", "tiny.yaml", "--lint", check=False)
    lints = set(re.findall(r"^\s+\* (.+?):\s*$", proc.stdout + proc.stderr, re.M))
    # The software is this repository's package and its pinned extras (pip install -e '.[workflow]'),
    # not a per-rule conda environment. The helpers of one rule family stand beside its rules on purpose
    # (docs/study.md, "How the study is tested"): the lint's advice to collect every function in common.smk is
    # what made it 670 lines that no rule file could be read without.
    assert lints <= {
        "Specify a conda environment or container for each rule.",
        "Mixed rules and functions in same snakefile.",
    }, lints


def test_engine_kernels_release_the_gil():
    """The simulation jobs share the Snakemake process (threads); without nogil they would run one
    at a time."""
    from saltation.jit import JIT_FLAGS

    assert JIT_FLAGS.get("nogil") is True


@pytest.mark.parametrize("change", [dict(coupling_tolerance=0.01), dict(coupling_closure="owen_bagnold")])
def test_coupling_keys_rerun_only_the_mixed_flow_runs_and_what_reads_them(study, tiny, change):
    cfg = variant(study, "coupling", lambda c: c["mixed_flow"].update(change))
    jobs = planned_jobs(study, "--configfile", cfg)
    sims = simulate_outputs(jobs)
    assert len(sims) == 3 * len(tiny["sweep"]["shields"]) * tiny["mixed_flow"]["seeds"]
    assert all(s.startswith("results/runs/mixed/") for s in sims), sims
    assert set(jobs) - {"all", "provenance"} - EVERY_CONFIG_CHANGE == {
        "simulate",
        "run_warnings",
        "mixed_flow_correction",
        "fig12_correction_ratio",
        "fig10_saltation_length_corrected",
        "fig11_saltation_height_corrected",
        "grain_velocity_transport",
        "fig_grain_velocity_transport",
        "validation",
        "fig_validation",
        "fig_momentum_budget",
        "claims",
    }, jobs


def test_mixed_flow_runs_and_correction_dataset(study, tiny):
    with xr.open_dataset(study / "results/runs/mixed/regular/tau-0.3/seed-1.nc") as run:
        assert run.attrs["flow_profile"] == "mixed_flow"
        assert run.attrs["param_mixed_flow"] == 1
        assert run.sizes["coupling_iteration"] >= 1
        for name in (
            "clear_water_flow_velocity",
            "fluid_shear_stress",
            "particle_drag_on_flow_grid",
            "fluid_bed_shear_fraction",
            "coupling_change",
            "coupling_mean_length",
        ):
            assert name in run.variables, name
    with xr.open_dataset(study / "results/datasets/mixed_flow_correction.nc") as ds:
        assert ds.sizes["bed_model"] == 3 and ds.sizes["shields"] == len(tiny["sweep"]["shields"])
        for name in (
            "ratio_saltation_length",
            "ratio_saltation_height",
            "ratio_impact_velocity_u",
            "ratio_rebound_velocity_v",
            "fluid_bed_shear_fraction",
        ):
            values = ds[name].values
            assert np.isfinite(values).all() and (values > 0).all(), name
            assert ds[name].attrs["units"] == "1"
        # the grains take momentum from the flow: less fluid shear at the bed, slower flow near it
        assert (ds["fluid_bed_shear_fraction"].values < 1).all()
        near = ds["height"].values <= 2 * float(ds.attrs["grain_diameter"])
        assert (ds["flow_velocity_mixed"].values[..., near] <= ds["flow_velocity_clear"].values[..., near] + 1e-9).all()
        # the corrected values are the clear-water means times the ratio
        np.testing.assert_allclose(
            ds["saltation_length_corrected"], ds["saltation_length_clear_water"] * ds["ratio_saltation_length"]
        )
        with xr.open_dataset(study / "results/datasets/saltation_statistics.nc") as clear:
            np.testing.assert_allclose(
                ds["saltation_length_clear_water"],
                clear["saltation_length"].sel(flow="clear_water").transpose("bed_model", "shields"),
            )


# --- the readings matrix (docs/model.md §17) -----------------------------------------------------------
READING_RULES = {
    "simulate",
    "reading_bed_elevation",
    "reading_saltation_statistics",
    "reading_velocity_pdfs",
    "reading_existence_density",
    "reading_mixed_flow_correction",
    "readings",
}


@pytest.fixture(scope="module")
def readings_study(study, tmp_path_factory):
    """A copy of the finished tiny study (times kept, so it stays complete) for the readings target,
    so that its outputs never reach the other tests' results."""
    workdir = tmp_path_factory.mktemp("readings") / "study"
    shutil.copytree(study, workdir, symlinks=True)
    return workdir


def test_the_readings_target_runs_only_what_the_other_readings_change(readings_study, tiny):
    """The irregular bed under the other readings of eq. (1), the coupled runs under the other closures."""
    matrix = tiny["readings"]["matrix"]
    configured = tiny["bed_models"]["irregular"]["bed_height_reading"]
    others = [r for r in matrix["bed_height_readings"] if r != configured]
    closures = [c for c in matrix["fig12_closures"] if c != tiny["mixed_flow"]["coupling_closure"]]
    n_calib = sum(c["bed_model"] == "irregular" for c in tiny["calibration"]["cases"])
    n_tau = len(matrix["sweep"]["shields"])

    jobs = planned_jobs(readings_study, "readings", "--configfile", "tiny.yaml")

    sims = simulate_outputs(jobs)
    eq1 = [s for s in sims if s.startswith("results/runs/eq1-")]
    coupled = [s for s in sims if s.startswith("results/runs/mixed-")]
    assert len(eq1) == len(others) * (n_tau * matrix["sweep"]["seeds"] + n_calib * matrix["calibration_seeds"])
    assert all("/irregular/" in s for s in eq1), eq1
    assert len(coupled) == len(closures) * len(BEDS) * n_tau * matrix["fig12_seeds"]
    assert len(sims) == len(eq1) + len(coupled), sims
    assert set(jobs) <= READING_RULES, set(jobs) - READING_RULES


def test_the_readings_matrix_starts_from_the_claims_report_and_judges_each_reading(readings_study, tiny):
    snakemake(readings_study, "readings", "-j2", "--configfile", "tiny.yaml")
    results = readings_study / "results"
    report = json.loads((results / "claims.json").read_text())
    rows = json.loads((results / "readings.json").read_text())
    matrix = tiny["readings"]["matrix"]

    # the first row is the claims report itself
    assert {int(k): v["verdict"] for k, v in rows[0]["claims"].items()} == {
        c["id"]: c["verdict"] for c in report["claims"]
    }
    switches = [r["switch"] for r in rows]
    assert switches.count("bed_height_reading, reduced sweep") == len(matrix["bed_height_readings"])
    assert {"temporarily_set_datum", "hop", "fig10_11"} <= set(switches)
    assert switches.count("mixed_flow.coupling_closure, reduced sweep") == len(
        {tiny["mixed_flow"]["coupling_closure"], *matrix["fig12_closures"]}
    )
    with xr.open_dataset(results / "datasets/readings_matrix.nc") as ds:
        assert ds["claim_verdict"].dims == ("reading", "claim") and ds.sizes["claim"] == 7
        assert ds.sizes["reading"] == len(rows)
        assert ds.attrs["Conventions"].startswith("CF-") and "readings" in ds.attrs["config_slice"]
    assert "| configured |" in (results / "readings.md").read_text()
    for fig in ("readings_matrix", "readings_fig04_05"):
        assert (results / f"figures/{fig}.png").stat().st_size > 1000
    # done once, nothing is left to do
    assert planned_jobs(readings_study, "readings", "--configfile", "tiny.yaml") == {}
