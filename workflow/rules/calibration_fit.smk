# Fits of the bed restitution (e, f) to measured targets (`saltation calibrate` as a Snakemake target):
#   snakemake -j2 calibration_fits                       # every fit of config key calibration_fits
# One job per fit; its report (fit.json, report.md, misfit.png, residuals.png, identifiability.png) goes to
# <results>/calibration_fits/<name>/. Not part of `all`: a fit runs many simulations. A study that
# names a coefficients file (config key calibration_fits.coefficients, the extended variant's
# workflow/variants/extended_coefficients.json, committed) takes its beds' (e, f) from it, and
# `calibration_fits` rewrites that file from the fits (rule calibration_coefficients): a target file
# change reruns the fits that use it and the file; the study's runs then follow the file's values.
from saltation.parameters import ParameterError, RunParameters

# common.smk puts the file's (e, f) into the config before any run reads it; whether the file is still
# what today's fits would write is checked here, on every invocation (archive.smk's provenance records
# the answer, fitted_summary()).
FITS = {fit["name"]: fit for fit in config.get("calibration_fits", {}).get("fits", [])}


def fit_parameters(name):
    """The engine parameters of a fit's candidates: the study's sections and the bed model's, then the
    fit's own overrides (its Shields numbers, seeds and (e, f) come from the fit)."""
    fit = FITS[name]
    values = study_engine_values(fit["bed_model"])
    values.update(fit.get("parameters", {}))
    values.update(bed_model=fit["bed_model"], group_stage=True)
    for key in ("bed_restitution_tangential", "bed_restitution_normal", "shields", "seed"):
        values.pop(key, None)
    return canonical(values)


def fit_target_files(name, key="targets"):
    """The target CSVs of a fit (key targets) or of its out-of-sample check (key check), as a list
    (config: one path or a list of them)."""
    targets = FITS[name].get(key, [])
    return [targets] if isinstance(targets, str) else list(targets)


def checked_fit_targets(name, key="targets"):
    """The target CSVs (``key``) of the fit ``name``, once its targets are readable, can identify its
    coefficients and every candidate is a valid run. Checked when a fit's job is planned (the input
    function of the calibration_fit rule), not at parse time: the fits are not part of `all`, and only
    what the requested targets need may refuse a config."""
    from saltation.calibration import check_identifiable, read_target_files

    fit = FITS[name]
    key_name = f"calibration_fits.fits[{list(FITS).index(name)}]"
    try:
        targets = read_target_files(fit_target_files(name))
        check_identifiable(targets)
        targets += read_target_files(fit_target_files(name, "check"))
        for tau in sorted({t.shields for t in targets}):
            RunParameters.from_dict(dict(fit_parameters(name), shields=tau))
    except ParameterError as err:
        where = f"{key_name}.parameters.{err.name}" if err.name in fit.get("parameters", {}) else key_name
        raise WorkflowError(f"config key '{where}' (fit {name}): {err}") from None
    return fit_target_files(name, key)


def fit_inputs(name):
    """What the coefficients of fit ``name`` depend on (fitted_coefficients.fit_inputs)."""
    fit = FITS[name]
    return fitted_coefficients.fit_inputs(name, fit["bed_model"], fit_parameters(name),
                                          seed_list(config["calibration_fits"]["seeds"]),
                                          int(config["calibration_fits"]["grid"]), fit_target_files(name),
                                          fit_target_files(name, "check"), ENGINE_HASH)


def _check_fitted():
    """bed -> why the coefficients file is not what today's fits would write (empty when current), each
    reason printed: the study still runs, on the file's values."""
    if not COEFFICIENTS_FILE:
        return {}
    beds = [fit["bed_model"] for fit in FITS.values()]
    for bed in set(beds):
        if beds.count(bed) > 1:
            raise WorkflowError(f"config key 'calibration_fits.fits': {beds.count(bed)} fits of the {bed} bed; the "
                                f"coefficients file {COEFFICIENTS_FILE} holds one fit per bed")
    if FITTED is None:
        return {}
    stale = {}
    for name, fit in FITS.items():
        try:
            reasons = fitted_coefficients.stale_reasons(FITTED["beds"].get(fit["bed_model"]), fit_inputs(name))
        except fitted_coefficients.CoefficientsError as err:
            reasons = [str(err)]
        if reasons:
            stale[fit["bed_model"]] = reasons
    for bed in set(FITTED["beds"]) - set(beds):
        stale[bed] = [f"no fit of config key calibration_fits.fits makes the {bed} bed's coefficients"]
    for bed, reasons in stale.items():
        logger.warning(f"fitted coefficients ({COEFFICIENTS_FILE}) are STALE for the {bed} bed: {'; '.join(reasons)}; "
                       "the study uses them as they are, `snakemake calibration_fits` re-fits and rewrites the file")
    return stale


FITTED_STALE = _check_fitted()


def fitted_summary():
    """The provenance of the fitted coefficients a study uses: per bed (e, f), their flags, stale reasons."""
    if FITTED is None:
        return None
    return canonical({"file": COEFFICIENTS_FILE,
                      "beds": {bed: {"bed_restitution_tangential": entry["bed_restitution_tangential"]["value"],
                                     "bed_restitution_normal": entry["bed_restitution_normal"]["value"],
                                     "flags": entry["flags"], "stale": FITTED_STALE.get(bed, [])}
                               for bed, entry in FITTED["beds"].items()}})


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
