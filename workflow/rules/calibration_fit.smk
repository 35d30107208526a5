# Fits of the bed restitution (e, f) to measured targets (`saltation calibrate` as a Snakemake target):
#   snakemake -j2 calibration_fits                       # every fit of config key calibration_fits
# One job per fit; its report (fit.json, report.md, misfit.png, residuals.png, identifiability.png) goes to
# <results>/calibration_fits/<name>/. Not part of `all`: a fit runs many simulations. A study that
# names a coefficients file (config key calibration_fits.coefficients, the extended variant's
# workflow/variants/extended_coefficients.json, committed) takes its beds' (e, f) from it, and
# `calibration_fits` rewrites that file from the fits (rule calibration_coefficients): a target file
# change reruns the fits that use it and the file; the study's runs then follow the file's values.


rule calibration_fit:
    """Fit (e, f) of one bed model to the targets of one entry of calibration_fits."""
    input:
        targets=lambda w: checked_fit_targets(w.fit),
        check=lambda w: checked_fit_targets(w.fit, "check"),
        compiled=lambda w: compile_flag(fit_parameters(w.fit)),
    output:
        fit=f"{RESULTS}/calibration_fits/{{fit}}/fit.json",
        report=f"{RESULTS}/calibration_fits/{{fit}}/report.md",
    params:
        parameters=lambda w: fit_parameters(w.fit),
        seeds=lambda w: int(config["calibration_fits"]["seeds"]),
        grid=lambda w: int(config["calibration_fits"]["grid"]),
        engine=ENGINE_HASH,
    log:
        f"{RESULTS}/logs/calibration_fits/{{fit}}.log",
    threads: 2
    resources:
        mem_mb=2000,
        runtime=120,
    script:
        "../scripts/calibration_fit.py"


if COEFFICIENTS_FILE:

    rule calibration_coefficients:
        """The coefficients file the study reads: every fit's (e, f) with its flags and inputs."""
        input:
            fits=expand(f"{RESULTS}/calibration_fits/{{fit}}/fit.json", fit=list(FITS)),
        output:
            COEFFICIENTS_FILE,
        params:
            inputs=lambda w: [fit_inputs(name) for name in FITS],
        log:
            f"{RESULTS}/logs/calibration_fits/coefficients.log",
        threads: 1
        resources:
            mem_mb=500,
            runtime=2,
        script:
            "../scripts/fitted_coefficients.py"


rule calibration_fits:
    input:
        expand(f"{RESULTS}/calibration_fits/{{fit}}/fit.json", fit=list(FITS)),
        [COEFFICIENTS_FILE] if COEFFICIENTS_FILE else [],
