"""The warnings of the study's runs, gathered in one place: results/run_warnings.json and .md.

A run that falls short of what the study asks of it (a stage short of its saltation target, unconverged
or mostly micro-hops; a coupled flow that never met its tolerance) or that leaves the model's
assumptions (a smooth bed, a shallow flow, a partly suspended load) says so in its own file
(``quality_flags``, ``physics_warnings``, ``coupling_converged``; saltation.run_quality,
saltation.assumptions) and in its job log (``warning: ...`` lines, results/logs/simulate/...). Hundreds
of job logs are read by nobody, so this module reads the files, which record how they were made, and
sums them up: how many runs carry each kind of warning, the worst of them (which run, what value) and
where to look. The claims report, the report pages and the archive carry the summary; the study prints
a few lines of it when it ends (workflow/rules/warnings.smk).
"""

# no `from __future__` import: Snakemake runs this file as a script behind a preamble of its own
import json
import logging
import math
import os
from dataclasses import dataclass
from pathlib import Path

import netCDF4

import run_check
import studylib
from saltation import assumptions, run_quality
from saltation.parameters import RunParameters

logger = logging.getLogger(__name__)

STAGES = ("pilot", "group")
# the worst cases kept per kind, in the summary and in claims.md
WORST_KEPT = 5


@dataclass(frozen=True)
class Kind:
    """One kind of warning: what it says, the number that measures it and which end of it is worse."""

    label: str
    value_name: str
    worse: str  # "low" or "high": the worst case has the smallest or the largest value


def stage_kinds():
    kinds = {}
    for stage in STAGES:
        kinds[f"{stage}_short_of_target"] = Kind(
            f"{stage} stage short of its saltation target", "saltations / target", "low"
        )
        kinds[f"{stage}_unconverged"] = Kind(
            f"{stage} stage unconverged (stopped at its time limit)", "saltations / target", "low"
        )
        kinds[f"{stage}_mostly_micro_hops"] = Kind(
            f"{stage} stage mostly micro-hops (above {run_quality.MICRO_HOP_MAJORITY:.0%})",
            "micro-hop fraction",
            "high",
        )
    return kinds


def assumption_kinds():
    return {
        "smooth_bed": Kind(
            f"hydraulically smooth or transitional bed (u* k_s / nu below {assumptions.ROUGH_BED_REYNOLDS:g})",
            "u* k_s / nu",
            "low",
        ),
        "shallow_flow": Kind(f"shallow flow (h below {assumptions.MIN_LOG_LAW_SUBMERGENCE:g} d)", "h / d", "low"),
        "suspension": Kind(
            f"partly suspended load (Rouse number below {assumptions.BEDLOAD_ROUSE_NUMBER:g})",
            "Rouse number",
            "low",
        ),
    }


# A coupled run stops unconverged on either of its two criteria (the flow's change between iterations,
# the count's closure balance); its distance from convergence is the larger of the two in units of
# its own tolerance, so that the worst case is the one furthest from either.
COUPLING_KIND = Kind(
    "coupled flow unconverged (iteration limit reached)",
    "residual / tolerance (flow change or count balance, the larger)",
    "high",
)


def kinds():
    """Every kind, in the order the summary lists them: the physics first (it questions the whole run),
    then the stages, then the coupling."""
    return {**assumption_kinds(), **stage_kinds(), "coupling_unconverged": COUPLING_KIND}


def log_path(run, results):
    """The job log of the run file ``run`` (simulate.smk: results/runs/X.nc -> results/logs/simulate/X.log)."""
    run, results = Path(run), Path(results)
    try:
        rel = run.relative_to(results / "runs")
    except ValueError:
        return None
    return (results / "logs" / "simulate" / rel.with_suffix(".log")).as_posix()


def _finite(value):
    value = float(value)
    return value if math.isfinite(value) else None


def read_run(path):
    """The warnings recorded in one run file: a list of {kind, value, message}, in kinds() order."""
    found = []
    with netCDF4.Dataset(path) as nc:
        attrs = {name: nc.getncattr(name) for name in nc.ncattrs()}
        stages = [str(s) for s in nc["stage"][:]]
        flags = [int(v) for v in nc["quality_flags"][:]]
        saltations = [int(v) for v in nc["saltations"][:]]
        micro = [float(v) for v in nc["micro_hop_fraction"][:]]
        coupling_converged = int(nc["coupling_converged"][...]) if "coupling_converged" in nc.variables else None
        changes = [float(v) for v in nc["coupling_change"][:]] if "coupling_change" in nc.variables else []
        balances = (
            [float(v) for v in nc["coupling_balance_ratio"][:]] if "coupling_balance_ratio" in nc.variables else []
        )
    recorded = [line for line in str(attrs.get("physics_warnings", "")).split("\n") if line]
    if recorded:
        # the number behind each recorded line: the same check on the parameters the file records
        try:
            params = RunParameters.from_dict(json.loads(attrs["parameters_json"]))
            by_message = {a.message: a for a in assumptions.broken_assumptions(params)}
        except (KeyError, ValueError, TypeError):
            by_message = {}
        for line in recorded:
            broken = by_message.get(line)
            kind = broken.name if broken is not None else "physics_" + line.split(":")[0].strip().replace(" ", "_")
            found.append(dict(kind=kind, value=_finite(broken.value) if broken else None, message=line))
    targets = {"pilot": attrs.get("param_pilot_saltations"), "group": attrs.get("param_group_target_saltations")}
    for i, stage in enumerate(stages):
        target = int(targets[stage]) if targets.get(stage) else 0
        for mask, meaning in zip(run_quality.FLAG_MASKS, run_quality.FLAG_MEANINGS, strict=True):
            if not flags[i] & mask:
                continue
            value = micro[i] if meaning == "mostly_micro_hops" else (saltations[i] / target if target else None)
            (message,) = run_quality.stage_warnings(stage, mask, saltations[i], max(target, 1), micro[i])
            found.append(
                dict(kind=f"{stage}_{meaning}", value=_finite(value) if value is not None else None, message=message)
            )
    if coupling_converged == 0:
        change = changes[-1] if changes else float("nan")
        tolerance = attrs.get("param_coupling_tolerance")
        distances = []
        if tolerance:
            distances.append(change / float(tolerance))
        balance_tolerance = attrs.get("param_coupling_balance_tolerance")
        if balances and balance_tolerance:
            distances.append(abs(balances[-1] - 1.0) / float(balance_tolerance))
        finite = [d for d in distances if math.isfinite(d)]
        message = attrs.get("coupling_stop_reason") or (
            f"not converged: the last iteration changed the flow by {change:.3g} u*"
            + (f" (tolerance {float(tolerance):g} u*)" if tolerance is not None else "")
        )
        found.append(
            dict(
                kind="coupling_unconverged",
                value=max(finite) if finite else (_finite(change) if not tolerance else None),
                message=f"coupled flow {message}",
            )
        )
    order = list(kinds())
    found.sort(key=lambda w: order.index(w["kind"]) if w["kind"] in order else len(order))
    return found


def collect(paths, results):
    """The summary of the run files ``paths`` (results: the study's results folder, for the log paths);
    a file that cannot be read raises, naming it."""
    per_run = {}
    for path in sorted(str(p) for p in paths):
        try:
            per_run[path] = read_run(path)
        except (OSError, KeyError, IndexError, ValueError) as err:
            raise RuntimeError(
                f"{path}: not a readable run file ({err}); remake it with: rm {path} && snakemake -j2"
            ) from err
    return summarise(per_run, results)


def summarise(per_run, results):
    """``per_run``: run path -> its warnings (read_run). Counts per kind, the worst cases, where to look."""
    known = kinds()
    by_kind = {}
    for run, found in per_run.items():
        for w in found:
            by_kind.setdefault(w["kind"], []).append((run, w))
    summary_kinds = {}
    for kind in [k for k in known if k in by_kind] + sorted(k for k in by_kind if k not in known):
        spec = known.get(kind, Kind(kind.replace("_", " "), "value", "high"))
        cases = by_kind[kind]
        # the worst first; a case without a number after every case with one; ties by run path
        sign = 1.0 if spec.worse == "low" else -1.0
        cases.sort(key=lambda c: (c[1]["value"] is None, sign * (c[1]["value"] or 0.0), c[0]))
        summary_kinds[kind] = {
            "label": spec.label,
            "value_name": spec.value_name,
            "worse": spec.worse,
            "runs": len({run for run, _ in cases}),
            "worst": [
                {"run": run, "log": log_path(run, results), "value": w["value"], "message": w["message"]}
                for run, w in cases[:WORST_KEPT]
            ],
        }
    return {
        "results": str(results),
        "runs_read": len(per_run),
        "runs_with_warnings": sum(1 for found in per_run.values() if found),
        "logs": f"{Path(results).as_posix()}/logs/simulate/<case>/<bed>/tau-<tau>/seed-<seed>.log",
        "kinds": summary_kinds,
        "runs": {run: found for run, found in per_run.items() if found},
    }


def short(summary):
    """The summary without its per-run listing: what claims.json carries."""
    return {k: v for k, v in summary.items() if k != "runs"}


def value_text(value):
    if value is None:
        return "-"
    return f"{value:.3g}"


def kinds_table(summary):
    """Markdown lines: one row per kind, with its worst case."""
    lines = [
        "| warning | runs | measure | worst value | worst run |",
        "|---|---|---|---|---|",
    ]
    for entry in summary["kinds"].values():
        worst = entry["worst"][0]
        lines.append(
            f"| {entry['label']} | {entry['runs']} | {entry['value_name']} | {value_text(worst['value'])} | "
            f"`{worst['run']}` |"
        )
    return lines


def headline(summary):
    n, total = summary["runs_with_warnings"], summary["runs_read"]
    return f"{n} of {total} run files carry warnings" if n else f"none of the {total} run files carries a warning"


def markdown(summary):
    """results/run_warnings.md: the table of kinds, the worst cases of each and every warned run."""
    lines = [
        "# Warnings of the runs",
        "",
        f"{headline(summary)}, read from the files themselves (their `quality_flags`, `physics_warnings` and "
        "`coupling_converged`; docs/api.md). Each run's job log holds the same lines: "
        f"`{summary['logs']}`.",
    ]
    if not summary["kinds"]:
        return "\n".join(lines) + "\n"
    lines += ["", *kinds_table(summary)]
    for entry in summary["kinds"].values():
        lines += ["", f"## {entry['label']}: {entry['runs']} run(s)", ""]
        lines += [f"| run | {entry['value_name']} | log |", "|---|---|---|"]
        lines += [f"| `{w['run']}` | {value_text(w['value'])} | `{w['log']}` |" for w in entry["worst"]]
        if entry["runs"] > len(entry["worst"]):
            lines.append(f"\nthe {len(entry['worst'])} worst of {entry['runs']}; every run is listed below.")
    lines += ["", "## Every run with a warning", "", "| run | warnings |", "|---|---|"]
    for run, found in summary["runs"].items():
        lines.append(f"| `{run}` | " + "; ".join(w["message"] for w in found) + " |")
    return "\n".join(lines) + "\n"


def console_lines(summary, details=None):
    """A few lines for the end of the study: the headline, one line per kind with its worst case."""
    lines = [f"run warnings: {headline(summary)}" + (f" (details: {details})" if details else "")]
    for entry in summary["kinds"].values():
        worst = entry["worst"][0]
        at = f"worst {entry['value_name']} {value_text(worst['value'])} in " if worst["value"] is not None else "e.g. "
        lines.append(f"  {entry['runs']:4d} x {entry['label']}: {at}{worst['run']}")
    if summary["kinds"]:
        lines.append(f"  each run's log: {summary['logs']}")
    return lines


def existing_summary(json_path, runs):
    """The summary of ``json_path`` if it covers exactly the existing files of ``runs`` and is newer than
    each of them; else None."""
    json_path = Path(json_path)
    if not json_path.exists():
        return None
    summary = json.loads(json_path.read_text())
    newest = max((os.path.getmtime(r) for r in runs), default=0.0)
    if summary.get("runs_read") != len(runs) or json_path.stat().st_mtime < newest:
        return None
    return summary


def end_of_study(results, runs, json_path, md_path, read_runs=True):
    """(lines, loud) for the console at the end of a study (warnings.smk's onsuccess and onerror): from
    run_warnings.json when it is up to date, else, with ``read_runs``, from the run files there are (a
    study that failed), else one line saying how to get it (a target short of the whole study, such as
    one figure or the calibration fits, which should not wait for hundreds of files to be opened);
    loud when some run carries a warning or the summary failed. Never raises: a summary that cannot be
    built is one line saying so."""
    try:
        present = [r for r in runs if os.path.exists(r)]
        if not present:
            return [], False
        summary = existing_summary(json_path, present)
        if summary is not None:
            return console_lines(summary, md_path), bool(summary["kinds"])
        if not read_runs:
            return [f"run warnings: not summarised for this target ({json_path} is made by the whole study)"], False
        per_run, unreadable = {}, 0
        for run in sorted(present):
            try:
                per_run[run] = read_run(run)
            except Exception:  # noqa: BLE001 - a half-made study: count it, do not fail the hook
                unreadable += 1
        summary = summarise(per_run, results)
        lines = console_lines(summary) + ([f"  {unreadable} run file(s) could not be read"] if unreadable else [])
        return lines, bool(summary["kinds"] or unreadable)
    except Exception as err:  # noqa: BLE001 - the study's end must not fail on its summary
        return [f"run warnings: no summary ({type(err).__name__}: {err})"], True


def log_end_of_study(log, results, runs, json_path, md_path, read_runs=True) -> None:
    """The summary's few lines on Snakemake's ``log``: a warning when a run carries one, else info."""
    lines, loud = end_of_study(results, runs, json_path, md_path, read_runs)
    if lines:
        (log.warning if loud else log.info)("\n".join(lines))


def main(snakemake):
    run_check.check_runs(snakemake.input.runs, snakemake.params.expected)  # before a file is read
    results = os.path.dirname(snakemake.output.json)  # the summary sits at the top of the results folder
    summary = collect(snakemake.input.runs, results)
    studylib.write_text(snakemake.output.json, json.dumps(summary, indent=2, sort_keys=False) + "\n")
    studylib.write_text(snakemake.output.md, markdown(summary))
    for line in console_lines(summary):
        logger.info(line)


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
