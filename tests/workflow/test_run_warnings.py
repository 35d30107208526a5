"""The runs' warnings gathered from the run files (workflow/scripts/run_warnings.py): what one file says,
the summary over many (counts, the worst cases, where to look), the few lines printed at the end of a
study and the section of the claims report; on run files written here with what the engine records."""

import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

SCRIPTS = Path(__file__).resolve().parents[2] / "workflow" / "scripts"
sys.path.insert(0, str(SCRIPTS))

import run_warnings  # noqa: E402
from claims.report import run_warnings_section, warnings_summary  # noqa: E402

from saltation import assumptions, run_quality  # noqa: E402
from saltation.parameters import RunParameters  # noqa: E402

# the user's flume of issue 31: 2 mm sand on a slope of 0.01 at tau* 0.05 has h = 8.25 d
SHALLOW = dict(shields=0.05, energy_slope=0.01, grain_diameter=0.002, specific_gravity=2.65)


def write_run(path, params=None, flags=(0, 0), saltations=(2000, 20000), micro=(0.1, 0.2), coupling=None):
    """A run file as the engine writes the parts this module reads: per stage (pilot, group) the quality
    flags, saltations and micro-hop fraction; the broken assumptions of ``params``; for a coupled run
    (``coupling``: converged, changes per iteration) its convergence."""
    params = params or RunParameters()
    ds = xr.Dataset(
        {
            "quality_flags": ("stage", np.array(flags, dtype=np.int8)),
            "saltations": ("stage", np.array(saltations)),
            "micro_hop_fraction": ("stage", np.array(micro, dtype=float)),
        },
        coords={"stage": ["pilot", "group"]},
        attrs={
            "parameters_json": json.dumps(params.to_dict()),
            "physics_warnings": "\n".join(a.message for a in assumptions.broken_assumptions(params)),
            "param_pilot_saltations": params.pilot_saltations,
            "param_group_target_saltations": params.group_target_saltations,
        },
    )
    if coupling is not None:
        converged, changes, *more = coupling
        ds["coupling_converged"] = ((), np.int8(converged))
        ds["coupling_change"] = ("coupling_iteration", np.array(changes, dtype=float))
        if more:  # the balance of the count per iteration, the tolerances and the engine's stop reason
            balances, tolerance, balance_tolerance, reason = more
            ds["coupling_balance_ratio"] = ("coupling_iteration", np.array(balances, dtype=float))
            ds.attrs.update(
                param_coupling_tolerance=tolerance,
                param_coupling_balance_tolerance=balance_tolerance,
                coupling_stop_reason=reason,
            )
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path)
    return path


def run_path(tmp_path, case="sweep", bed="irregular", tau="0.05", seed=1):
    return tmp_path / "results" / "runs" / case / bed / f"tau-{tau}" / f"seed-{seed}.nc"


def test_a_run_file_gives_its_broken_assumptions_and_stage_flags_with_their_numbers(tmp_path):
    params = RunParameters(**SHALLOW)
    flags = run_quality.UNCONVERGED | run_quality.SHORT_OF_TARGET | run_quality.MOSTLY_MICRO_HOPS
    path = write_run(run_path(tmp_path), params, flags=(0, flags), saltations=(2000, 5000), micro=(0.1, 0.976))

    found = run_warnings.read_run(path)

    by_kind = {w["kind"]: w for w in found}
    assert list(by_kind) == ["shallow_flow", "group_short_of_target", "group_unconverged", "group_mostly_micro_hops"]
    assert by_kind["shallow_flow"]["value"] == pytest.approx(params.flow_depth / params.grain_diameter)
    assert by_kind["shallow_flow"]["message"].startswith("shallow flow: h = 8.25 d is below 10 d")
    assert by_kind["group_short_of_target"]["value"] == pytest.approx(5000 / params.group_target_saltations)
    assert by_kind["group_mostly_micro_hops"]["value"] == pytest.approx(0.976)


def test_a_coupled_flow_unconverged_on_its_count_balance_is_ranked_by_that_balance(tmp_path):
    # arrange: the flow settled (0.001 u* against 0.05) but the count's balance is 0.784 against 10 %,
    # as in the gravel flume's regular bed at tau* 0.05
    reason = "not converged in 20 iterations: last change 0.001 u*, closure balance 0.784"
    coupling = (0, [0.3, 0.001], [0.7, 0.784], 0.05, 0.1, reason)
    path = write_run(run_path(tmp_path, case="mixed"), coupling=coupling)
    # act
    (found,) = run_warnings.read_run(path)
    # assert: the distance from convergence is the balance's, in its tolerance; the engine's reason is said
    assert found["kind"] == "coupling_unconverged"
    assert found["value"] == pytest.approx(abs(0.784 - 1) / 0.1)
    assert found["message"] == f"coupled flow {reason}"


def test_an_unconverged_coupled_flow_is_read_with_its_last_change(tmp_path):
    path = write_run(run_path(tmp_path, case="mixed"), coupling=(0, [9.4, 2.2, 0.49]))

    (found,) = run_warnings.read_run(path)

    assert found["kind"] == "coupling_unconverged" and found["value"] == pytest.approx(0.49)


def test_a_clean_run_has_no_warnings(tmp_path):
    assert run_warnings.read_run(write_run(run_path(tmp_path), coupling=(1, [0.01]))) == []


def test_the_summary_counts_each_kind_and_names_the_worst_run_its_value_and_its_log(tmp_path):
    results = tmp_path / "results"
    paths = []
    for seed, fraction in enumerate((0.6, 0.976, 0.7), start=1):
        paths.append(
            write_run(run_path(tmp_path, seed=seed), flags=(0, run_quality.MOSTLY_MICRO_HOPS), micro=(0.1, fraction))
        )
    paths.append(write_run(run_path(tmp_path, seed=4)))

    summary = run_warnings.collect(paths, results)

    assert (summary["runs_read"], summary["runs_with_warnings"]) == (4, 3)
    entry = summary["kinds"]["group_mostly_micro_hops"]
    assert entry["runs"] == 3
    assert [w["value"] for w in entry["worst"]] == pytest.approx([0.976, 0.7, 0.6])
    assert entry["worst"][0]["run"] == str(paths[1])
    assert (
        entry["worst"][0]["log"]
        == (results / "logs" / "simulate" / "sweep" / "irregular" / "tau-0.05" / "seed-2.log").as_posix()
    )
    assert str(paths[3]) not in summary["runs"]  # the clean run is counted, not listed


def test_the_console_summary_stays_a_few_lines_for_many_warned_runs(tmp_path):
    params = RunParameters(**SHALLOW)
    paths = [
        write_run(run_path(tmp_path, seed=s), params, flags=(0, run_quality.UNCONVERGED), coupling=(0, [0.5]))
        for s in range(1, 41)
    ]
    summary = run_warnings.collect(paths, tmp_path / "results")

    lines = run_warnings.console_lines(summary, "results/run_warnings.md")

    assert len(lines) == 2 + len(summary["kinds"])  # the headline, one line per kind, where the logs are
    assert lines[0] == "run warnings: 40 of 40 run files carry warnings (details: results/run_warnings.md)"
    assert "40 x shallow flow" in lines[1] and "h / d 8.25" in lines[1]


def test_the_end_of_a_study_reads_the_summary_file_when_it_is_newer_than_every_run(tmp_path):
    path = write_run(run_path(tmp_path), flags=(0, run_quality.UNCONVERGED))
    summary = run_warnings.collect([path], tmp_path / "results")
    json_path = tmp_path / "results" / "run_warnings.json"
    json_path.write_text(json.dumps(summary))
    os.utime(path, (1, 1))  # the run is older than its summary

    lines, loud = run_warnings.end_of_study(tmp_path / "results", [str(path)], json_path, "run_warnings.md")

    assert loud and lines[0].endswith("(details: run_warnings.md)")


def test_a_finished_target_short_of_the_study_gets_one_line_without_reading_the_runs(tmp_path):
    # arrange: a run newer than any summary, and a file that would fail if it were read
    good = write_run(run_path(tmp_path, seed=1), flags=(0, run_quality.UNCONVERGED))
    broken = run_path(tmp_path, seed=2)
    broken.write_bytes(b"not a netCDF file")
    # act
    lines, loud = run_warnings.end_of_study(
        tmp_path / "results", [str(good), str(broken)], tmp_path / "none.json", "run_warnings.md", read_runs=False
    )
    # assert
    assert not loud and len(lines) == 1 and lines[0].startswith("run warnings: not summarised for this target")


def test_the_end_of_a_study_never_fails_on_a_file_it_cannot_read(tmp_path):
    good = write_run(run_path(tmp_path, seed=1), flags=(0, run_quality.UNCONVERGED))
    broken = run_path(tmp_path, seed=2)
    broken.write_bytes(b"not a netCDF file")

    lines, loud = run_warnings.end_of_study(
        tmp_path / "results", [str(good), str(broken)], tmp_path / "none.json", "run_warnings.md"
    )

    assert loud
    assert lines[0] == "run warnings: 1 of 1 run files carry warnings"
    assert lines[-1] == "  1 run file(s) could not be read"


def test_the_rule_refuses_a_run_file_it_cannot_read_naming_it(tmp_path):
    broken = run_path(tmp_path)
    broken.parent.mkdir(parents=True)
    broken.write_bytes(b"not a netCDF file")

    with pytest.raises(RuntimeError, match=f"{broken}: not a readable run file"):
        run_warnings.collect([broken], tmp_path / "results")


def test_the_claims_report_lists_each_kind_with_its_worst_run_and_keeps_no_per_run_listing(tmp_path):
    params = RunParameters(**SHALLOW)
    path = write_run(run_path(tmp_path), params, flags=(0, run_quality.UNCONVERGED))
    summary = run_warnings.collect([path], tmp_path / "results")

    kept = warnings_summary(summary)
    section = "\n".join(run_warnings_section(kept))

    assert "runs" not in kept and kept["kinds"] == summary["kinds"]
    assert "## Warnings of the runs" in section
    assert f"| {summary['kinds']['shallow_flow']['label']} | 1 | h / d | 8.25 | `{path}` |" in section


def test_the_summary_files_are_written_with_every_warned_run(tmp_path):
    path = write_run(run_path(tmp_path), flags=(0, run_quality.UNCONVERGED))
    summary = run_warnings.collect([path], tmp_path / "results")

    text = run_warnings.markdown(summary)

    assert text.startswith("# Warnings of the runs\n")
    assert f"| `{path}` | group stage unconverged: it stopped at its time limit, not on its criterion |" in text


def study_warnings_outputs(workdir):
    """What the tiny study says of its runs' warnings: the summary files, the section of claims.md and
    claims.json, the datasets page and the lines Snakemake logged at its end (its log under .snakemake/log)."""
    results = Path(workdir) / "results"
    summary = json.loads((results / "run_warnings.json").read_text())
    report = json.loads((results / "claims.json").read_text())
    logs = sorted((Path(workdir) / ".snakemake" / "log").glob("*.snakemake.log"), key=os.path.getmtime)
    return dict(
        summary=summary,
        markdown=(results / "run_warnings.md").read_text(),
        claims_md=(results / "claims.md").read_text(),
        claims_json=report.get("run_warnings"),
        datasets_page=(results / "report" / "datasets.html").read_text(),
        end_of_study=[line for log in logs for line in log.read_text().splitlines() if "run warnings:" in line],
    )


@pytest.mark.workflow
def test_the_tiny_study_carries_its_runs_warnings_to_the_claims_report_the_pages_and_the_console(tiny_study):
    out = study_warnings_outputs(tiny_study)

    summary = out["summary"]
    runs = list((tiny_study / "results" / "runs").rglob("*.nc"))
    assert summary["runs_read"] == len(runs)
    assert out["claims_json"] == warnings_summary(summary)
    assert "\n## Warnings of the runs\n" in out["claims_md"] and "\n# Warnings of the runs\n" in "\n" + out["markdown"]
    assert "<h2>Warnings of the runs</h2>" in out["datasets_page"]
    assert out["end_of_study"] and out["end_of_study"][-1].startswith("run warnings: ")
