"""One calibration fit of (e, f) (src/saltation/calibration.py) as a Snakemake job: the report of
`saltation calibrate` in the fit's folder."""

import logging
from pathlib import Path

import studylib
from saltation import RunParameters
from saltation.calibration import calibrate, check_out_of_sample, read_target_files
from saltation.output.calibration_report import fit_summary, physics_lines, trust_lines, write_report

logger = logging.getLogger(__name__)


def as_paths(files) -> list[str]:
    """A named input of one file comes as a string, of several as a list."""
    return [files] if isinstance(files, str) else [str(f) for f in files]


def main(snakemake):
    base = RunParameters.from_dict(dict(snakemake.params.parameters))
    paths = as_paths(snakemake.input.targets)
    targets = read_target_files(paths)
    seeds = list(range(1, snakemake.params.seeds + 1))
    for line in physics_lines(base, targets):
        logger.info(line)

    def progress(count, candidate, misfit, phase):
        logger.info(
            f"[{phase}] candidate {count}: e = {candidate[0]:.3f}, f = {candidate[1]:.3f}, "
            f"mean squared residual {misfit:.3g}"
        )

    result = calibrate(base, targets, seeds, snakemake.params.grid, snakemake.threads, progress)
    checks = as_paths(snakemake.input.check)
    held_out = read_target_files(checks) if checks else []
    out_of_sample = check_out_of_sample(base, result, held_out, seeds, snakemake.threads) if held_out else []
    provenance = dict(
        engine_source_hash=snakemake.params.engine,
        targets=[str(path) for path in paths],
        check=checks,
        seeds=seeds,
        parameters=base.to_dict(),
        package_versions=studylib.package_versions(),
        # the run the candidates' (shorter) group stages are set against in the report: the study's.
        # Read from the config, not a param: it changes one line of the report, and a param would
        # rerun every fit when the study's run length changes
        reference_run=dict(
            group_max_time=float(snakemake.config["numerics"]["group_max_time"]),
            group_target_saltations=int(snakemake.config["numerics"]["group_target_saltations"]),
            source="the study's runs (config numerics)",
        ),
    )
    write_report(result, Path(snakemake.output.fit).parent, provenance, out_of_sample)
    for warning in result.warnings:
        logger.warning(warning)
    logger.info(
        f"{result.bed_model}: e = {result.e:.3f} ± {result.e_se:.3f}, f = {result.f:.3f} ± {result.f_se:.3f} "
        f"(candidate {result.best_candidate}, the best of {result.evaluations})"
    )
    for line in trust_lines(fit_summary(result, provenance)):
        logger.info(line)


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
