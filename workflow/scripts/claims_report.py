"""The claims of the paper (docs/validation.md), each evaluated from the datasets: results/claims.md and claims.json.

Every claim is one module of the package ``claims`` (its checks, its thresholds from config.yaml's
analysis.claims, its text); ``claims.report`` assembles them. This script only reads and writes.
"""

import json
import logging
from pathlib import Path

import xarray as xr
from claims import evaluate_claims, render_markdown

import studylib

logger = logging.getLogger(__name__)


def main(snakemake):
    datasets = {}
    for name in (
        "bed_elevation",
        "existence_density",
        "saltation_statistics",
        "velocity_pdfs",
        "mixed_flow_correction",
        "grain_velocity_transport",
        "validation",
    ):
        with xr.open_dataset(snakemake.input[name]) as ds:
            datasets[name] = ds.load()
    # the runs' warnings (run_warnings.py), so that the report says on which runs its verdicts stand
    run_warnings = (
        json.loads(Path(snakemake.input.run_warnings).read_text()) if "run_warnings" in snakemake.input.keys() else None
    )
    report = evaluate_claims(
        **datasets,
        thresholds=snakemake.params.thresholds,
        readings=snakemake.params.readings,
        run_warnings=run_warnings,
    )
    studylib.write_text(snakemake.output.json, json.dumps(report, indent=2) + "\n")
    markdown = render_markdown(
        report, datasets["saltation_statistics"], datasets["velocity_pdfs"], datasets["mixed_flow_correction"]
    )
    studylib.write_text(snakemake.output.md, markdown)
    for c in report["claims"]:
        logger.info(f"claim {c['id']}: {c['verdict']}")
    if run_warnings is not None:
        logger.info(f"run warnings: {run_warnings['runs_with_warnings']} of {run_warnings['runs_read']} runs")


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
