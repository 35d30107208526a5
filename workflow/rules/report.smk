# The study's pages of the Snakemake report (`snakemake --report report.html`), beside the figures:
# the claims report, the validation tables, the resolved config, the datasets' summaries and the
# provenance. Part of `all`, so that the report of a finished study has them.
# Snakemake lists the --configfile files first and the Snakefile's config.yaml after them, but loads
# config.yaml first and merges the others over it: listed here in the order they were merged.
_OVERRIDES = [os.path.relpath(str(f)) for f in workflow.overwrite_configfiles or ()]
REPORT_CONFIGFILES = [f for f in (os.path.relpath(str(f)) for f in workflow.configfiles) if f not in _OVERRIDES] + _OVERRIDES
REPORT_PAGES = {name: f"{RESULTS}/report/{name}.html" for name in ("claims", "validation", "datasets", "config", "provenance")}


rule report_pages:
    input:
        claims=f"{RESULTS}/claims.md",
        resolved_config=f"{RESULTS}/config.resolved.yaml",
        provenance=f"{RESULTS}/provenance.json",
        run_warnings=RUN_WARNINGS["json"],  # warnings.smk: the runs' warnings, atop the datasets page
        **DATASETS,
    output:
        claims=report(REPORT_PAGES["claims"], caption="../report/page_claims.rst", category="Study"),
        validation=report(REPORT_PAGES["validation"], caption="../report/page_validation.rst", category="Study"),
        datasets=report(REPORT_PAGES["datasets"], caption="../report/page_datasets.rst", category="Study"),
        config=report(REPORT_PAGES["config"], caption="../report/page_config.rst", category="Study"),
        provenance=report(REPORT_PAGES["provenance"], caption="../report/page_provenance.rst", category="Study"),
    params:
        datasets=list(DATASETS),
        # which files the config came from (config.yaml, then each --configfile): not a file's content,
        # so a param; the content is the resolved config, an input
        configfiles=REPORT_CONFIGFILES,
    log:
        f"{RESULTS}/logs/report_pages.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/report_pages.py"
