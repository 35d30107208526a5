# The study of Gotoh, Watanabe, Tsujimoto & Nakagawa: simulations over bed model x Shields
# number x seed, datasets, Figures 4-13, the claims report and an archive (docs/study.md).
# Everything lives in workflow/; this file only wires it up.
import os
import sys

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "config.yaml"


# Fail before any job runs, naming the offending key in one line (config_check.py; see common.smk for
# the engine-level check).
sys.path.insert(0, os.path.join(workflow.basedir, "workflow", "scripts"))
import config_check  # noqa: E402

try:
    validate(config, "workflow/schemas/config.schema.yaml")
except WorkflowError as err:
    raise config_check.short_error(err) from None


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/resume.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/warnings.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/mixed_flow.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/readings.smk"
# before archive.smk, whose provenance records the fitted coefficients and whether they are stale
include: "workflow/rules/calibration_fit.smk"
include: "workflow/rules/archive.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/report.smk"


# The default target lives here because Snakemake never takes a default target from an
# included file. The archive is its own target (`snakemake -j2 archive`).
rule all:
    input:
        list(DATASETS.values()),
        expand(f"{RESULTS}/figures/{{fig}}.{{ext}}", fig=FIGURES, ext=["png", "pdf"]),
        f"{RESULTS}/claims.md",
        f"{RESULTS}/claims.json",
        f"{RESULTS}/provenance.json",
        list(REPORT_PAGES.values()),
