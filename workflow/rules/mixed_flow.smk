# docs/model.md §15: the two-way coupled (mixed-flow) runs, the correction ratios of Fig. 12 and the
# corrected Figs. 10-11. The coupled runs themselves are `simulate` jobs of the case "mixed".


def mixed_layout():
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in SWEEP_TAU],
                      "seeds": list(MIXED_SEEDS)})


rule mixed_flow_correction:
    """Fig. 12 dataset: mixed-flow / clear-water ratios per (bed model, Shields number), each paired
    within one coupled run (its first iteration runs in clear water with the same seed), and the
    clear-water means of the sweep multiplied by them (the corrected Figs. 10-11)."""
    input:
        runs=run_files(mixed_keys()),
        clear_water=DATASETS["saltation_statistics"],
    output:
        DATASETS["mixed_flow_correction"],
    params:
        expected=expected_runs(mixed_keys()),
        metadata=PROJECT_METADATA,
        layout=mixed_layout(),
    log:
        f"{RESULTS}/logs/datasets/mixed_flow_correction.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/aggregate_mixed_flow_correction.py"


rule fig12_correction_ratio:
    input:
        DATASETS["mixed_flow_correction"],
    output:
        png=report(f"{RESULTS}/figures/fig12_correction_ratio.png", caption="../report/fig12_correction_ratio.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig12_correction_ratio.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig12_correction_ratio.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig12_correction_ratio.py"


rule fig10_saltation_length_corrected:
    input:
        DATASETS["mixed_flow_correction"],
    output:
        png=report(f"{RESULTS}/figures/fig10_saltation_length_corrected.png", caption="../report/fig10_saltation_length_corrected.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig10_saltation_length_corrected.pdf",
    params:
        figure=figure_params(quantity="saltation_length"),
    log:
        f"{RESULTS}/logs/figures/fig10_saltation_length_corrected.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig10_11_corrected.py"


rule fig11_saltation_height_corrected:
    input:
        DATASETS["mixed_flow_correction"],
    output:
        png=report(f"{RESULTS}/figures/fig11_saltation_height_corrected.png", caption="../report/fig11_saltation_height_corrected.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig11_saltation_height_corrected.pdf",
    params:
        figure=figure_params(quantity="saltation_height"),
    log:
        f"{RESULTS}/logs/figures/fig11_saltation_height_corrected.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig10_11_corrected.py"


rule grain_velocity_transport:
    """The grain velocity against Fernandez Luque & van Beek and the transport rate against MPM,
    clear water and mixed flow (docs/model.md §15)."""
    input:
        statistics=DATASETS["saltation_statistics"],
        correction=DATASETS["mixed_flow_correction"],
    output:
        DATASETS["grain_velocity_transport"],
    params:
        metadata=PROJECT_METADATA,
        critical_shields=float(config["physics"]["critical_shields"]),
    log:
        f"{RESULTS}/logs/datasets/grain_velocity_transport.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/aggregate_grain_velocity_transport.py"


rule fig_grain_velocity_transport:
    input:
        DATASETS["grain_velocity_transport"],
    output:
        png=report(f"{RESULTS}/figures/fig_grain_velocity_transport.png", caption="../report/fig_grain_velocity_transport.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig_grain_velocity_transport.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig_grain_velocity_transport.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig_grain_velocity_transport.py"


rule fig_momentum_budget:
    """Where the moving grains' momentum goes (drag, bed impacts and rolling contacts, grain
    collisions, deposition, storage) beside the fluid shear at the bed and rho u*^2."""
    input:
        mixed=DATASETS["mixed_flow_correction"],
        sweep=DATASETS["saltation_statistics"],
    output:
        png=report(f"{RESULTS}/figures/fig_momentum_budget.png", caption="../report/fig_momentum_budget.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig_momentum_budget.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig_momentum_budget.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig_momentum_budget.py"
