# The claims of the paper (docs/validation.md), each evaluated from the datasets, honest about what is not reproduced.


rule claims:
    input:
        **DATASETS,
        run_warnings=RUN_WARNINGS["json"],  # warnings.smk: the summary of the runs' warnings
    output:
        md=f"{RESULTS}/claims.md",
        json=f"{RESULTS}/claims.json",
    params:
        thresholds=config_slice("analysis", "claims"),
        readings=report_readings(),
    log:
        f"{RESULTS}/logs/claims.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/claims_report.py"
