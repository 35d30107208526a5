# The readings matrix (docs/model.md §17): `snakemake -j2 readings`. Only what a reading changes is
# made again: the bed-elevation dataset per reading of eq. (1) and of Fig. 4, and the irregular bed's
# runs of a reduced sweep and calibration (readings.matrix) per other reading of eq. (1), beside the
# study's own runs of the other beds; the readings of the report read the study's datasets.
from saltation.parameters import GRAIN_COUNT_CLOSURES, IRREGULAR_BED_READINGS
import study_runs  # workflow/scripts/ (on the path from common.smk)


wildcard_constraints:
    reading="|".join(IRREGULAR_BED_READINGS),
    measure="centre|surface|increment",
    closure="|".join(GRAIN_COUNT_CLOSURES),


READINGS_MATRIX = config["readings"]["matrix"]
READING_BED_PATTERN = f"{RESULTS}/datasets/readings/bed_elevation-{{reading}}-{{measure}}.nc"
READING_DATASET_PATTERN = f"{RESULTS}/datasets/readings/{{dataset}}-{{reading}}.nc"
READING_CLOSURE_PATTERN = f"{RESULTS}/datasets/readings/mixed_flow_correction-{{closure}}.nc"


def checked_readings_matrix(wildcards=None):
    """Nothing, once the reduced sweep of the readings matrix is part of the study's sweep. Checked when
    the `readings` target is planned (an input function of its rule), not at parse time: the matrix is
    not part of `all`, and only what the requested targets need may refuse a config."""
    for tau in READINGS_MATRIX["sweep"]["shields"]:
        if tau_label(tau) not in SWEEP_TAU:
            raise WorkflowError(f"config key 'readings.matrix.sweep.shields': {tau:g} is not one of sweep.shields "
                                f"[{', '.join(SWEEP_TAU)}] (the other beds' runs are the study's)")
    if READINGS_MATRIX["sweep"]["seeds"] > len(SWEEP_SEEDS) or READINGS_MATRIX["calibration_seeds"] > len(CALIB_SEEDS) \
            or READINGS_MATRIX["fig12_seeds"] > len(MIXED_SEEDS):
        raise WorkflowError("config keys 'readings.matrix.sweep.seeds', 'calibration_seeds' and 'fig12_seeds': at "
                            f"most the study's {len(SWEEP_SEEDS)}, {len(CALIB_SEEDS)} and {len(MIXED_SEEDS)} seeds "
                            "(its runs are reused)")
    return []


def configured_bed_reading():
    return config["bed_models"]["irregular"]["bed_height_reading"]


def reading_bed_keys():
    """(bed_height_reading, measure) of every bed-elevation dataset of the matrix, the configured one first."""
    base = (configured_bed_reading(), config["analysis"]["bed_elevation"].get("measure", "centre"))
    measures = list(dict.fromkeys([base[1], *READINGS_MATRIX["measures"]]))  # the reduced sweeps' claim 1
    keys = [(r, m) for r in READINGS_MATRIX["bed_height_readings"] for m in measures]
    return [base] + [k for k in keys if k != base]


def reading_bed_files():
    """The bed-elevation datasets of reading_bed_keys(); the configured one is the study's own, so that the
    matrix's first row is the claims report's."""
    return [DATASETS["bed_elevation"], *(READING_BED_PATTERN.format(reading=r, measure=m)
                                         for r, m in reading_bed_keys()[1:])]


def reading_case(reading, bed, case):
    """The case of a run of the reduced sweep or calibration under eq. (1) reading ``reading``: only the
    irregular bed's runs change with it (and none under the configured reading: the study's own)."""
    return case if bed != study_runs.READINGS_BED or reading == configured_bed_reading() else study_runs.eq1_case_name(reading, case)


REDUCED_TAUS = [tau_label(t) for t in READINGS_MATRIX["sweep"]["shields"]]
REDUCED_SEEDS = seed_list(READINGS_MATRIX["sweep"]["seeds"])
CLOSURE_SEEDS = seed_list(READINGS_MATRIX["fig12_seeds"])
READING_CALIBRATION_SEEDS = seed_list(READINGS_MATRIX["calibration_seeds"])


def reading_sweep_keys(reading):
    return [(reading_case(reading, b, SWEEP_CASE), b, t, s) for b in BED_MODELS for t in REDUCED_TAUS for s in REDUCED_SEEDS]


def reading_sweep_layout():
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in REDUCED_TAUS],
                      "shields_labels": REDUCED_TAUS, "seeds": REDUCED_SEEDS})


def reading_closures():
    """The grain-count closures of the readings matrix's Fig. 12 rows, the configured one first."""
    return list(dict.fromkeys([config["mixed_flow"]["coupling_closure"], *READINGS_MATRIX["fig12_closures"]]))


def reading_closure_keys(closure):
    """The coupled runs of the reduced sweep under ``closure``: the study's own under the configured one."""
    case = study_runs.closure_case_name(closure, config["mixed_flow"]["coupling_closure"])
    return [(case, b, t, s) for b in BED_MODELS for t in REDUCED_TAUS for s in CLOSURE_SEEDS]


def reading_closure_layout():
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in REDUCED_TAUS],
                      "seeds": CLOSURE_SEEDS})


def reading_calibration_keys(reading):
    return [(reading_case(reading, c["bed_model"], calibration_case_name(c)), c["bed_model"], tau_label(CALIB_TAU), s)
            for c in config["calibration"]["cases"] for s in READING_CALIBRATION_SEEDS]


def reading_calibration_layout(reading):
    return canonical({"shields": CALIB_TAU, "seeds": READING_CALIBRATION_SEEDS,
                      "cases": [dict(id=calibration_id(c), case=reading_case(reading, c["bed_model"],
                                                                             calibration_case_name(c)), **c)
                                for c in config["calibration"]["cases"]]})


rule reading_bed_elevation:
    """Fig. 4's dataset under one reading of eq. (1) and of what Fig. 4 histograms."""
    output:
        READING_BED_PATTERN,
    params:
        metadata=PROJECT_METADATA,
        bed=lambda w: canonical({**irregular_bed_slice(), "bed_height_reading": w.reading}),
        analysis=lambda w: canonical({**config["analysis"]["bed_elevation"], "measure": w.measure,
                                      "beds": READINGS_MATRIX["bed_elevation_beds"]}),
        engine=ENGINE_HASH,
    log:
        f"{RESULTS}/logs/datasets/readings/bed_elevation-{{reading}}-{{measure}}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/aggregate_bed_elevation.py"


rule reading_saltation_statistics:
    """Figs. 9-11's dataset over the reduced sweep, the irregular bed under eq. (1) reading `reading`."""
    input:
        lambda w: run_files(reading_sweep_keys(w.reading)),
    output:
        READING_DATASET_PATTERN.format(dataset="saltation_statistics", reading="{reading}"),
    params:
        expected=lambda w: expected_runs(reading_sweep_keys(w.reading)),
        metadata=PROJECT_METADATA,
        layout=lambda w: reading_sweep_layout(),
    log:
        f"{RESULTS}/logs/datasets/readings/saltation_statistics-{{reading}}.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    script:
        "../scripts/aggregate_saltation_statistics.py"


rule reading_velocity_pdfs:
    """Fig. 13's dataset over the reduced sweep, the irregular bed under eq. (1) reading `reading`."""
    input:
        lambda w: run_files(reading_sweep_keys(w.reading)),
    output:
        READING_DATASET_PATTERN.format(dataset="velocity_pdfs", reading="{reading}"),
    params:
        expected=lambda w: expected_runs(reading_sweep_keys(w.reading)),
        metadata=PROJECT_METADATA,
        layout=lambda w: reading_sweep_layout(),
        analysis=config_slice("analysis", "velocity_pdf"),
    log:
        f"{RESULTS}/logs/datasets/readings/velocity_pdfs-{{reading}}.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    script:
        "../scripts/aggregate_velocity_pdfs.py"


rule reading_existence_density:
    """Figs. 7-8's dataset, the irregular calibration cases under eq. (1) reading `reading`."""
    input:
        lambda w: run_files(reading_calibration_keys(w.reading)),
    output:
        READING_DATASET_PATTERN.format(dataset="existence_density", reading="{reading}"),
    params:
        expected=lambda w: expected_runs(reading_calibration_keys(w.reading)),
        metadata=PROJECT_METADATA,
        layout=lambda w: reading_calibration_layout(w.reading),
        analysis=config_slice("analysis", "existence_density"),
    log:
        f"{RESULTS}/logs/datasets/readings/existence_density-{{reading}}.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/aggregate_existence_density.py"


rule reading_mixed_flow_correction:
    """Fig. 12's dataset over the reduced sweep with the grain count of closure `closure`."""
    input:
        runs=lambda w: run_files(reading_closure_keys(w.closure)),
        clear_water=DATASETS["saltation_statistics"],
    output:
        READING_CLOSURE_PATTERN,
    params:
        expected=lambda w: expected_runs(reading_closure_keys(w.closure)),
        metadata=PROJECT_METADATA,
        layout=lambda w: reading_closure_layout(),
    log:
        f"{RESULTS}/logs/datasets/readings/mixed_flow_correction-{{closure}}.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/aggregate_mixed_flow_correction.py"


rule readings:
    """Every claim under each reading one switch away: table, dataset and figure."""
    input:
        checked=checked_readings_matrix,
        beds=reading_bed_files(),
        existence_density=DATASETS["existence_density"],
        saltation_statistics=DATASETS["saltation_statistics"],
        velocity_pdfs=DATASETS["velocity_pdfs"],
        mixed_flow_correction=DATASETS["mixed_flow_correction"],
        reduced=[READING_DATASET_PATTERN.format(dataset=n, reading=r) for r in READINGS_MATRIX["bed_height_readings"]
                 for n in ("saltation_statistics", "velocity_pdfs", "existence_density")],
        closures=[READING_CLOSURE_PATTERN.format(closure=c) for c in reading_closures()],
    output:
        md=f"{RESULTS}/readings.md",
        json=f"{RESULTS}/readings.json",
        nc=f"{RESULTS}/datasets/readings_matrix.nc",
        png=f"{RESULTS}/figures/readings_matrix.png",
        pdf=f"{RESULTS}/figures/readings_matrix.pdf",
        bed_png=f"{RESULTS}/figures/readings_fig04_05.png",
        bed_pdf=f"{RESULTS}/figures/readings_fig04_05.pdf",
    params:
        metadata=PROJECT_METADATA,
        bed_keys=[list(k) for k in reading_bed_keys()],
        reduced_readings=list(READINGS_MATRIX["bed_height_readings"]),
        configured_bed_reading=configured_bed_reading(),
        closures=reading_closures(),
        thresholds=config_slice("analysis", "claims"),
        readings=report_readings(),
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/readings.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/readings_matrix.py"
