"""results/provenance.json: what built the results."""

import json
import os
import platform
import sys

import studylib


def provenance(git_describe, engine_source_hash):
    return {
        "git_describe": git_describe,
        "engine_source_hash": engine_source_hash,
        "package_versions": studylib.package_versions(),
        "python": sys.version,
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor_count": os.cpu_count(),
    }


def main(snakemake):
    info = provenance(snakemake.params.git, snakemake.params.engine)
    if snakemake.params.bed_coefficients is not None:  # a study reading fitted (e, f): which, and their flags
        info["fitted_bed_coefficients"] = snakemake.params.bed_coefficients
    studylib.write_text(snakemake.output[0], json.dumps(info, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
