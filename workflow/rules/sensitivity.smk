# Global sensitivity analysis with SALib (src/saltation/sensitivity.py), not part of `all`:
#   snakemake -j2 sensitivity                     # the reduced design of config key sensitivity
# Morris screening of every parameter of sensitivity.parameters, then Sobol indices on the ones that
# matter, at every Shields number of sensitivity.shields; the full design is a config change
# (workflow/variants/sensitivity_full.yaml, for a cluster).


def sensitivity_parameters():
    """The engine parameters of the design's runs: the study's sections, the bed model's, then the
    design's own overrides (the sampled parameters, the Shields number and the seed come per run)."""
    design = config["sensitivity"]
    values = study_engine_values(design["bed_model"])
    values.update(design.get("run", {}))
    values.update(bed_model=design["bed_model"], group_stage=True)
    for key in ("shields", "seed"):  # the sampled parameters stay: their options decide the compiled kernels
        values.pop(key, None)
    return canonical(values)


def sensitivity_design():
    return canonical({k: v for k, v in config["sensitivity"].items() if k not in ("run", "bed_model")})


rule sensitivity_analysis:
    """Morris screening, then Sobol indices with confidence intervals, as one CF/ACDD dataset."""
    input:
        compiled=compile_flag(sensitivity_parameters()),
    output:
        f"{RESULTS}/datasets/sensitivity.nc",
    params:
        parameters=sensitivity_parameters(),
        design=sensitivity_design(),
        engine=ENGINE_HASH,
        metadata=PROJECT_METADATA,
    log:
        f"{RESULTS}/logs/sensitivity/sensitivity_analysis.log",
    threads: 2
    resources:
        mem_mb=2000,
        runtime=60,
    script:
        "../scripts/sensitivity_analysis.py"


rule sensitivity_figure:
    input:
        f"{RESULTS}/datasets/sensitivity.nc",
    output:
        png=f"{RESULTS}/figures/sensitivity.png",
        pdf=f"{RESULTS}/figures/sensitivity.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/sensitivity.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig_sensitivity.py"


rule sensitivity:
    input:
        f"{RESULTS}/datasets/sensitivity.nc",
        f"{RESULTS}/figures/sensitivity.png",
