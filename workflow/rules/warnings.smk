# The warnings of the study's runs in one place (workflow/scripts/run_warnings.py): results/run_warnings.json
# and .md, read from the run files, which the claims report, the report pages and the archive carry; and
# a few lines of it on the console when the study ends. The rule only reads the run files: it reruns when
# a run does, and no change that touches no run reruns a simulation for it.
import run_warnings  # workflow/scripts/ (on the path from common.smk)

RUN_WARNINGS = {"json": f"{RESULTS}/run_warnings.json", "md": f"{RESULTS}/run_warnings.md"}


rule run_warnings:
    input:
        runs=run_files(study_run_keys()),
    output:
        json=RUN_WARNINGS["json"],
        md=RUN_WARNINGS["md"],
    params:
        expected=expected_runs(study_run_keys()),  # checked as every aggregation checks its runs (run_check.py)
    log:
        f"{RESULTS}/logs/run_warnings.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/run_warnings.py"


# A finished whole study has its summary fresh; a finished smaller target does not, and gets one line. A
# failed study has none: the run files it made are read, so that the user hears what went wrong in them.
onsuccess:
    run_warnings.log_end_of_study(logger, RESULTS, run_files(study_run_keys()), RUN_WARNINGS["json"], RUN_WARNINGS["md"],
                                  read_runs=False)


onerror:
    run_warnings.log_end_of_study(logger, RESULTS, run_files(study_run_keys()), RUN_WARNINGS["json"], RUN_WARNINGS["md"])
