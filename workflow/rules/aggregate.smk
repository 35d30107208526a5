# Datasets under results/datasets/: one rule per dataset, each given only its slice of the config.


def sweep_layout():
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in SWEEP_TAU],
                      "shields_labels": list(SWEEP_TAU), "seeds": list(SWEEP_SEEDS)})


def calibration_layout():
    return canonical({"shields": CALIB_TAU, "seeds": list(CALIB_SEEDS),
                      "cases": [dict(id=calibration_id(c), case=calibration_case_name(c), **c)
                                for c in config["calibration"]["cases"]]})


rule bed_elevation:
    """Figs. 4-5: the irregular bed's grain heights, from many beds built by the engine."""
    output:
        DATASETS["bed_elevation"],
    params:
        metadata=PROJECT_METADATA,
        bed=irregular_bed_slice(),
        analysis=config_slice("analysis", "bed_elevation"),
        engine=ENGINE_HASH,
    log:
        f"{RESULTS}/logs/datasets/bed_elevation.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/aggregate_bed_elevation.py"


rule existence_density:
    """Figs. 7-8: existence densities of the calibration cases."""
    input:
        run_files(calibration_keys()),
    output:
        DATASETS["existence_density"],
    params:
        expected=expected_runs(calibration_keys()),
        metadata=PROJECT_METADATA,
        layout=calibration_layout(),
        analysis=config_slice("analysis", "existence_density"),
    log:
        f"{RESULTS}/logs/datasets/existence_density.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/aggregate_existence_density.py"


rule saltation_statistics:
    """Figs. 9-11: means over saltations with seed-to-seed standard errors."""
    input:
        run_files(sweep_keys()),
    output:
        DATASETS["saltation_statistics"],
    params:
        expected=expected_runs(sweep_keys()),
        metadata=PROJECT_METADATA,
        layout=sweep_layout(),
    log:
        f"{RESULTS}/logs/datasets/saltation_statistics.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    script:
        "../scripts/aggregate_saltation_statistics.py"


rule velocity_pdfs:
    """Fig. 13: PDFs of the vertical impact and rebound velocities."""
    input:
        run_files(sweep_keys()),
    output:
        DATASETS["velocity_pdfs"],
    params:
        expected=expected_runs(sweep_keys()),
        metadata=PROJECT_METADATA,
        layout=sweep_layout(),
        analysis=config_slice("analysis", "velocity_pdf"),
    log:
        f"{RESULTS}/logs/datasets/velocity_pdfs.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    script:
        "../scripts/aggregate_velocity_pdfs.py"
