# The study held against flume measurements, beside the studies named in validation.compare_with
# (the extended variant compares itself with the paper's study): docs/validation.md.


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
