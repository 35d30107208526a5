# Provenance, the resolved config and the archive to deposit with a paper (`snakemake -j2 archive`).
import hashlib
import subprocess

ARCHIVE = f"{RESULTS}/archive/{config['archive']['name']}.tar.gz"
# The deposit metadata (DataCite fields), packed into the archive as datacite.json and kept beside it.
DATACITE = f"{RESULTS}/archive/{config['archive']['name']}.datacite.json"
# The archive script imports deposit.py, which Snakemake does not track: its hash is a param, so
# an edit to the deposit record rebuilds the archive (and nothing else).
with open(os.path.join(workflow.basedir, "workflow", "scripts", "deposit.py"), "rb") as _deposit_code:
    DEPOSIT_CODE = hashlib.sha256(_deposit_code.read()).hexdigest()


def git_describe():
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=workflow.basedir,
                             capture_output=True, text=True, timeout=10)
        return out.stdout.strip() or "not a git checkout"
    except (OSError, subprocess.SubprocessError):
        return "git unavailable"


rule provenance:
    """What built the results: git describe, package versions, Snakemake, platform, engine hash."""
    output:
        f"{RESULTS}/provenance.json",
    params:
        git=git_describe(),
        engine=ENGINE_HASH,
        bed_coefficients=fitted_summary(),  # the fitted (e, f) the study used, with their flags (or None)
    log:
        f"{RESULTS}/logs/provenance.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=2,
    script:
        "../scripts/provenance.py"


rule resolved_config:
    """The whole config as this workflow used it (after --config / --configfile overrides)."""
    output:
        f"{RESULTS}/config.resolved.yaml",
    params:
        config=canonical(config),
    log:
        f"{RESULTS}/logs/resolved_config.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=2,
    script:
        "../scripts/resolved_config.py"


rule build_archive:
    input:
        datasets=list(DATASETS.values()),
        figures=expand(f"{RESULTS}/figures/{{fig}}.{{ext}}", fig=FIGURES, ext=["png", "pdf"]),
        claims=[f"{RESULTS}/claims.md", f"{RESULTS}/claims.json"],
        meta=[f"{RESULTS}/provenance.json", f"{RESULTS}/config.resolved.yaml"],
        warnings=[RUN_WARNINGS["json"], RUN_WARNINGS["md"]],  # warnings.smk: what the runs fell short of
        runs=run_files(sweep_keys() + calibration_keys()) if config["archive"]["include_runs"] else [],
    output:
        archive=ARCHIVE,
        datacite=DATACITE,
    params:
        name=config["archive"]["name"],
        metadata=PROJECT_METADATA,
        results=lambda w, output: os.path.dirname(os.path.dirname(output.archive)),  # the results directory
        deposit_code=DEPOSIT_CODE,
    log:
        f"{RESULTS}/logs/archive.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/archive.py"


rule archive:
    input:
        ARCHIVE,
        DATACITE,


rule verify_archive:
    """Target: `saltation verify` on the archive (SHA256SUMS, every netCDF file, the metadata checks,
    datacite.json against the contents); build_archive already runs it before the archive takes its name."""
    input:
        ARCHIVE,
    log:
        f"{RESULTS}/logs/verify_archive.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/verify_archive.py"
