# The study held against flume measurements, beside the studies named in validation.compare_with
# (the extended variant compares itself with the paper's study): docs/validation.md.


def compared_studies():
    """validation.compare_with: each compared study's label and its results directory."""
    return {str(k): str(v).rstrip(os.sep) for k, v in VALIDATION["compare_with"].items()}


def compared_inputs(w):
    """The compared studies' datasets: made by their own `snakemake -j2`, never by this one."""
    paths = []
    for label, results in compared_studies().items():
        for name in ("saltation_statistics", "grain_velocity_transport", "mixed_flow_correction"):
            path = f"{results}/datasets/{name}.nc"
            if not os.path.exists(path):
                raise WorkflowError(
                    f"config key 'validation.compare_with.{label}': {path} does not exist; run that study first "
                    f"(e.g. `snakemake -j2` for the paper's study in results/), then this one"
                )
            paths.append(path)
    return paths


rule validation:
    input:
        statistics=DATASETS["saltation_statistics"],
        velocity=DATASETS["grain_velocity_transport"],
        correction=DATASETS["mixed_flow_correction"],  # the coupled flow profiles, means over seeds of the run files
        compared=compared_inputs,
    output:
        DATASETS["validation"],
    params:
        metadata=PROJECT_METADATA,
        label=str(VALIDATION["label"]),
        compare_with=compared_studies(),
        critical_shields=float(config["physics"]["critical_shields"]),
    log:
        f"{RESULTS}/logs/datasets/validation.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/aggregate_validation.py"


rule fig_validation:
    input:
        DATASETS["validation"],
    output:
        png=report(f"{RESULTS}/figures/fig_validation.png", caption="../report/fig_validation.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig_validation.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig_validation.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig_validation.py"
