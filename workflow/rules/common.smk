# Shared definitions: the run list, the per-rule slices of the config and the early checks.
# No rules here; every rule file includes nothing itself and relies on these names.
import json
import os
import re
import subprocess
import sys

# The simulation jobs run in this process (see simulation_job.py); importing it first also fixes
# numba to one thread before anything imports numba.
sys.path.insert(0, os.path.join(workflow.basedir, "workflow", "scripts"))
import simulation_job  # noqa: E402
import fitted_coefficients  # noqa: E402

from snakemake.logging import logger

from snakemake.exceptions import WorkflowError

from saltation.parameter_schema import CONFIG_SECTIONS
from saltation.parameters import (BED_MODELS, GRAIN_COUNT_CLOSURES, IRREGULAR_BED_READINGS, ParameterError,
                                  RunParameters, parameters_of_section)
from saltation.provenance import engine_source_hash
from saltation.warmup import options_in_use, options_label

SWEEP_CASE = "sweep"
EQ1_CASE_PREFIX = "eq1-"  # runs of the irregular bed under another reading of eq. (1) (readings.smk)
MIXED_CASE = "mixed"  # two-way coupled runs (docs/model.md §15) over the sweep's Shields numbers
# Every output lives under the study's results folder (config key results_dir): the paper's study
# in results/, a variant such as the extended model (config/extended.yaml) in a folder of its own.
RESULTS = str(config["results_dir"]).rstrip("/")
RUN_PATTERN = f"{RESULTS}/runs/{{case}}/{{bed}}/tau-{{tau}}/seed-{{seed}}.nc"
DATASETS = {
    "bed_elevation": f"{RESULTS}/datasets/bed_elevation.nc",
    "existence_density": f"{RESULTS}/datasets/existence_density_calibration.nc",
    "saltation_statistics": f"{RESULTS}/datasets/saltation_statistics.nc",
    "velocity_pdfs": f"{RESULTS}/datasets/contact_velocity_pdfs.nc",
    "mixed_flow_correction": f"{RESULTS}/datasets/mixed_flow_correction.nc",
    "grain_velocity_transport": f"{RESULTS}/datasets/grain_velocity_transport.nc",
    "validation": f"{RESULTS}/datasets/validation.nc",
}
FIGURES = {
    "fig04_bed_elevation": "Fig. 4",
    "fig05_normal_deviation": "Fig. 5",
    "fig07_existence_temporarily_regular": "Fig. 7",
    "fig08_existence_regular_irregular": "Fig. 8",
    "fig09_contact_velocities": "Fig. 9",
    "fig10_saltation_length": "Fig. 10",
    "fig11_saltation_height": "Fig. 11",
    "fig13_vertical_velocity_pdfs": "Fig. 13",
    "fig13_vertical_velocity_pdfs_collision_free": "Fig. 13 (collision-free saltations)",
    "fig12_correction_ratio": "Fig. 12",
    "fig10_saltation_length_corrected": "Fig. 10 (corrected)",
    "fig11_saltation_height_corrected": "Fig. 11 (corrected)",
    "fig_grain_velocity_transport": "grain velocity and transport rate",
    "fig_validation": "validation against flume data",
    "fig_momentum_budget": "where the grains' momentum goes",
}
# The study's model variant and the studies it is compared with (workflow/rules/validation.smk).
VALIDATION = config["validation"]

# The engine is imported, not an input file, so Snakemake cannot see it change: its hash is a
# param of the simulation rule instead.
ENGINE_HASH = engine_source_hash()
# The flag names the engine it warmed: a new engine is a new flag, so the simulations see a new
# input. (An ancient() flag with the hash as a param would be simpler, but Snakemake then drops
# every downstream job from the DAG while the flag's job is pending.) numba compiles the kernels
# once per combination of the options beyond the paper that are on, so there is a flag for each
# combination a run uses ("paper" for none): switching an option on compiles for it, changing an
# option's value does not.
COMPILE_FLAG_PATTERN = f"{RESULTS}/.numba-cache/engine-{ENGINE_HASH[:16]}-{{options}}.flag"


def compile_flag(values):
    """The cache flag the run with engine parameters ``values`` needs."""
    return COMPILE_FLAG_PATTERN.format(options=options_label(options_in_use(values)))


wildcard_constraints:
    case=r"sweep|mixed|calib-e[0-9.]+-f[0-9.]+|eq1-[a-z_]+-(sweep|calib-e[0-9.]+-f[0-9.]+)|mixed-[a-z_]+",
    bed="|".join(BED_MODELS),
    tau=r"[0-9.]+",
    seed=r"[0-9]+",
    options=r"paper|[a-z_]+(\+[a-z_]+)*",


def canonical(value):
    """Params as plain values with sorted keys: Snakemake compares params by their text, so the
    same config read from a differently ordered file must give the same params."""
    if isinstance(value, dict):
        return {str(k): canonical(value[k]) for k in sorted(value)}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return value.item()
    return value


def tau_label(value):
    return f"{float(value):g}"


# The config's `metadata:` section (creator, licence, project: ACDD attributes, docs/metadata.md): a
# param of the rules that write datasets and of the archive, so they follow a change of it; the
# simulation jobs read it without a param, so that it reruns no simulation.
PROJECT_METADATA = canonical(config["metadata"])

SWEEP_TAU = {tau_label(t): float(t) for t in config["sweep"]["shields"]}
SWEEP_SEEDS = list(range(1, int(config["sweep"]["seeds"]) + 1))
# Fig. 13's Shields numbers: the paper's three where the sweep has them all, otherwise the sweep's
# lowest, middle and highest ("auto", the default; a list selects).
PAPER_FIG13_SHIELDS = (0.1, 0.23, 0.5)


def fig13_shields_from(selection, sweep):
    if selection not in (None, "auto"):
        return [float(t) for t in selection]
    if all(tau_label(t) in {tau_label(s) for s in sweep} for t in PAPER_FIG13_SHIELDS):
        return list(PAPER_FIG13_SHIELDS)
    ordered = sorted(float(t) for t in sweep)
    return sorted({ordered[0], ordered[len(ordered) // 2], ordered[-1]})


FIG13_SHIELDS = fig13_shields_from(config["figures"].get("fig13_shields"), config["sweep"]["shields"])
# Figs. 7-8's calibration runs: at the paper's tau* = 0.23 where the sweep has it, otherwise at the
# sweep's Shields number nearest to it ("auto", the default; a number selects), so that the figures
# show a flow of this study's (their titles give the paper's value beside it).
PAPER_CALIBRATION_SHIELDS = 0.23


def calibration_shields_from(selection, sweep):
    if selection not in (None, "auto"):
        return float(selection)
    return min((float(t) for t in sweep), key=lambda t: (abs(t - PAPER_CALIBRATION_SHIELDS), t))


CALIB_TAU = calibration_shields_from(config["calibration"].get("shields"), config["sweep"]["shields"])
# the number, not "auto", for everything that reads the config itself (the report's captions, the
# resolved config and the deposit record of the archive)
config["calibration"]["shields"] = CALIB_TAU
CALIB_SEEDS = list(range(1, int(config["calibration"]["seeds"]) + 1))
MIXED_SEEDS = list(range(1, int(config["mixed_flow"]["seeds"]) + 1))
# the engine parameters of the coupling (the rest of the section is workflow layout)
MIXED_ENGINE_KEYS = tuple(parameters_of_section("mixed_flow"))
ENGINE_SECTIONS = CONFIG_SECTIONS  # the config sections that hold engine parameters for every run


def calibration_case_name(entry):
    return f"calib-e{entry['bed_restitution_tangential']:.2f}-f{entry['bed_restitution_normal']:.2f}"


def calibration_id(entry):
    """Label of one calibration curve: bed and coefficients, e.g. irregular-e0.55-f0.40."""
    return f"{entry['bed_model']}-e{entry['bed_restitution_tangential']:.2f}-f{entry['bed_restitution_normal']:.2f}"


CALIBRATION = {calibration_id(c): c for c in config["calibration"]["cases"]}


# --- run parameters --------------------------------------------------------------------------
# Which config key every engine parameter comes from, so that errors can name it.
def _engine_key_sources(case, bed, calib_index=None):
    sources = {"bed_model": "(bed model)", "shields": "sweep.shields", "seed": "sweep.seeds",
               "labels": "(labels)"}
    for section in ENGINE_SECTIONS:
        for key in config[section]:
            sources[key] = f"{section}.{key}"
    for key in config["bed_models"][bed]:
        sources[key] = f"bed_models.{bed}.{key}"
    if calib_index is not None:
        sources["shields"] = "calibration.shields"
        sources["seed"] = "calibration.seeds"
        for key in ("bed_restitution_tangential", "bed_restitution_normal"):
            sources[key] = f"calibration.cases[{calib_index}].{key}"
    return sources


def study_engine_values(bed):
    """The engine parameters every run of ``bed`` shares, sweep, coupled, calibration, fit and
    sensitivity alike: the engine sections of the config, the bed model's coefficients and the fluid.
    The fluid density is every run's (the clear-water runs' momentum budget in Pa), though its key sits
    with the coupling; each dataset records it and refuses runs of different fluids (studylib.py)."""
    values = {}
    for section in ENGINE_SECTIONS:
        values.update(config[section])
    values.update(config["bed_models"][bed])
    values["fluid_density"] = float(config["mixed_flow"]["fluid_density"])
    return values


def run_parameters(case, bed, tau, seed):
    """The flat engine parameters of one run: exactly the config keys this run depends on, so that
    changing another bed model's coefficient or another Shields number leaves it alone."""
    if case.startswith(f"{MIXED_CASE}-"):  # a coupled run under another grain-count closure (Fig. 12's source)
        closure = case[len(MIXED_CASE) + 1:]
        if closure not in GRAIN_COUNT_CLOSURES:
            raise WorkflowError(f"no run {case}: {closure} is not one of the closures {', '.join(GRAIN_COUNT_CLOSURES)}")
        values = dict(run_parameters(MIXED_CASE, bed, tau, seed))
        values["coupling_closure"] = closure
        values["labels"] = {**values["labels"], "case": case}
        return canonical(values)
    if case.startswith(EQ1_CASE_PREFIX):
        reading, base = case[len(EQ1_CASE_PREFIX):].split("-", 1)
        if bed != "irregular" or reading not in IRREGULAR_BED_READINGS:
            raise WorkflowError(f"no run {case} for bed {bed}: the eq. (1) readings are runs of the irregular bed")
        values = dict(run_parameters(base, bed, tau, seed))
        values["bed_height_reading"] = reading
        values["labels"] = {**values["labels"], "case": case}
        return canonical(values)
    values = study_engine_values(bed)
    if case == SWEEP_CASE:
        shields = SWEEP_TAU[tau]
    elif case == MIXED_CASE:
        shields = SWEEP_TAU[tau]
        values.update({k: config["mixed_flow"][k] for k in MIXED_ENGINE_KEYS})
        values.update(config["mixed_flow"]["numerics"])
        values["mixed_flow"] = True
    else:
        matches = [c for c in config["calibration"]["cases"]
                   if calibration_case_name(c) == case and c["bed_model"] == bed]
        if not matches or tau != tau_label(CALIB_TAU):
            raise WorkflowError(f"no calibration case {case} for bed {bed} at tau* = {tau}")
        values["bed_restitution_tangential"] = float(matches[0]["bed_restitution_tangential"])
        values["bed_restitution_normal"] = float(matches[0]["bed_restitution_normal"])
        shields = CALIB_TAU
    values.update(bed_model=bed, shields=float(shields), seed=int(seed), group_stage=True,
                  labels={"case": case, "workflow": "gotoh-saltation-study"})
    return canonical(values)


def mixed_runs():
    return [RUN_PATTERN.format(case=MIXED_CASE, bed=b, tau=t, seed=s)
            for b in BED_MODELS for t in SWEEP_TAU for s in MIXED_SEEDS]


def mixed_layout():
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in SWEEP_TAU],
                      "seeds": list(MIXED_SEEDS)})


def sweep_run_path(bed, tau, seed):
    return RUN_PATTERN.format(case=SWEEP_CASE, bed=bed, tau=tau, seed=seed)


def sweep_runs():
    return [sweep_run_path(b, t, s) for b in BED_MODELS for t in SWEEP_TAU for s in SWEEP_SEEDS]


def calibration_runs():
    return [RUN_PATTERN.format(case=calibration_case_name(c), bed=c["bed_model"], tau=tau_label(CALIB_TAU), seed=s)
            for c in config["calibration"]["cases"] for s in CALIB_SEEDS]


_RUN_PATH = re.compile(rf"{re.escape(RESULTS)}/runs/([^/]+)/([^/]+)/tau-([^/]+)/seed-([0-9]+)\.nc")


def expected_runs(paths):
    """What the aggregation of ``paths`` checks each run file against before it reads it
    (workflow/scripts/run_check.py): the engine hash and each run's parameters from the config."""
    return {"engine": ENGINE_HASH,
            "runs": {path: run_parameters(*_RUN_PATH.fullmatch(path).groups()) for path in paths}}


def study_runs():
    """Every run file of the study (sweep, coupled, calibration): those of study_run_keys()."""
    return [RUN_PATTERN.format(case=c, bed=b, tau=t, seed=s) for c, b, t, s in study_run_keys()]


def study_run_keys():
    """(case, bed, tau label, seed) of every simulation of the study."""
    keys = [(SWEEP_CASE, b, t, s) for b in BED_MODELS for t in SWEEP_TAU for s in SWEEP_SEEDS]
    keys += [(MIXED_CASE, b, t, s) for b in BED_MODELS for t in SWEEP_TAU for s in MIXED_SEEDS]
    keys += [(calibration_case_name(c), c["bed_model"], tau_label(CALIB_TAU), s)
             for c in config["calibration"]["cases"] for s in CALIB_SEEDS]
    return keys


def checked_readings_matrix(wildcards=None):
    """Nothing, once the reduced sweep of the readings matrix is part of the study's sweep. Checked when
    the `readings` target is planned (an input function of its rule), not at parse time: the matrix is
    not part of `all`, and only what the requested targets need may refuse a config."""
    matrix = config["readings"]["matrix"]
    for tau in matrix["sweep"]["shields"]:
        if tau_label(tau) not in SWEEP_TAU:
            raise WorkflowError(f"config key 'readings.matrix.sweep.shields': {tau:g} is not one of sweep.shields "
                                f"[{', '.join(SWEEP_TAU)}] (the other beds' runs are the study's)")
    if matrix["sweep"]["seeds"] > len(SWEEP_SEEDS) or matrix["calibration_seeds"] > len(CALIB_SEEDS) or \
            matrix["fig12_seeds"] > len(MIXED_SEEDS):
        raise WorkflowError("config keys 'readings.matrix.sweep.seeds', 'calibration_seeds' and 'fig12_seeds': at "
                            f"most the study's {len(SWEEP_SEEDS)}, {len(CALIB_SEEDS)} and {len(MIXED_SEEDS)} seeds "
                            "(its runs are reused)")
    return []


def _check_config():
    """What a JSON schema cannot say: unique Shields labels and cases, figure selections that
    exist, and every run's parameters accepted by the engine (ranges that depend on each other,
    e.g. dt against the flow speed). Raised at parse time, so no job starts."""
    if len(SWEEP_TAU) != len(config["sweep"]["shields"]):
        raise WorkflowError("config key 'sweep.shields': two values print the same; make them distinct")
    ids = [calibration_id(c) for c in config["calibration"]["cases"]]
    if len(set(ids)) != len(ids):
        raise WorkflowError(f"config key 'calibration.cases': duplicate case in {ids}")
    for tau in FIG13_SHIELDS:
        if tau_label(tau) not in SWEEP_TAU:
            raise WorkflowError(f"config key 'figures.fig13_shields': {tau:g} is not one of sweep.shields "
                                f"[{', '.join(SWEEP_TAU)}]; leave out the key (or set it to auto) for a "
                                "selection from the sweep")
    for name in ("fig07", "fig08"):
        for cid in config["figures"][f"{name}_cases"]:
            if cid not in CALIBRATION:
                raise WorkflowError(f"config key 'figures.{name}_cases': '{cid}' is not a calibration case; "
                                    f"known: {sorted(CALIBRATION)}")
    _check_histogram("analysis.velocity_pdf", config["analysis"]["velocity_pdf"]["min"],
                     config["analysis"]["velocity_pdf"]["max"], config["analysis"]["velocity_pdf"]["bin_width"])
    _check_histogram("analysis.bed_elevation", 0.0, config["analysis"]["bed_elevation"]["range_over_d"],
                     config["analysis"]["bed_elevation"]["bin_over_d"], width_key="bin_over_d", top_key="range_over_d")
    checks = [(SWEEP_CASE, b, t, SWEEP_SEEDS[0], None) for b in BED_MODELS for t in SWEEP_TAU]
    checks += [(calibration_case_name(c), c["bed_model"], tau_label(CALIB_TAU), CALIB_SEEDS[0], i)
               for i, c in enumerate(config["calibration"]["cases"])]
    for case, bed, tau, seed, index in checks:
        try:
            RunParameters.from_dict(run_parameters(case, bed, tau, seed))
        except ParameterError as err:
            raise _config_error(err, _engine_key_sources(case, bed, index), f"{case}/{bed}/tau-{tau}") from None
    for bed in BED_MODELS:
        for tau in SWEEP_TAU:
            try:
                RunParameters.from_dict(run_parameters(MIXED_CASE, bed, tau, MIXED_SEEDS[0]))
            except ParameterError as err:
                sources = _engine_key_sources(SWEEP_CASE, bed)
                sources.update({key: f"mixed_flow.{key}" for key in MIXED_ENGINE_KEYS})
                sources.update({key: f"mixed_flow.numerics.{key}" for key in config["mixed_flow"]["numerics"]})
                sources["seed"] = "mixed_flow.seeds"
                raise _config_error(err, sources, f"{MIXED_CASE}/{bed}/tau-{tau}") from None


MAX_HISTOGRAM_BINS = 100_000


def _check_histogram(section, low, high, width, width_key="bin_width", top_key="max"):
    """The bins of an aggregation job: a range and a width that give between 2 and MAX_HISTOGRAM_BINS
    bins (an empty range or a huge array would fail the job after every run)."""
    if not float(low) < float(high):
        raise WorkflowError(f"config key '{section}.{top_key}': {high} must be above {low}")
    bins = (float(high) - float(low)) / float(width)
    if not 2 <= bins <= MAX_HISTOGRAM_BINS:
        raise WorkflowError(f"config key '{section}.{width_key}': {width} gives {bins:.3g} bins over "
                            f"[{low}, {high}]; allowed: 2 to {MAX_HISTOGRAM_BINS}")


def _config_error(err, sources, run):
    """The engine's refusal as the config keys behind it: the one to change first, then the others a
    check between several parameters involves."""
    keys = [sources.get(name, name) for name in err.names]
    others = f"; the check involves {', '.join(keys[1:])}" if len(keys) > 1 else ""
    return WorkflowError(f"config key '{keys[0]}' (run {run}{others}): {err}")


# --- the fitted bed coefficients (config key calibration_fits.coefficients) ---------------------
# A study that names a coefficients file takes (e, f) of every bed the file holds from it, never from
# numbers typed into its config: `snakemake calibration_fits` writes the file from the fits
# (workflow/rules/calibration_fit.smk), and the runs follow its values through their parameters (a
# re-fit that moves a bed's coefficients reruns that bed's runs and what aggregates them, nothing
# else). A coefficient on its bound or not identified is flagged on every invocation; so is a file
# whose fits' inputs (targets, settings, engine) are not today's (checked below the fits' functions).
COEFFICIENTS_FILE = config.get("calibration_fits", {}).get("coefficients")
FITTED = None
if COEFFICIENTS_FILE:
    if os.path.exists(COEFFICIENTS_FILE):
        try:
            FITTED = fitted_coefficients.read_coefficients(COEFFICIENTS_FILE)
        except fitted_coefficients.CoefficientsError as err:
            raise WorkflowError(f"config key 'calibration_fits.coefficients': {err}") from None
        for _bed, _values in fitted_coefficients.bed_values(FITTED).items():
            if _bed not in BED_MODELS:
                raise WorkflowError(f"config key 'calibration_fits.coefficients': {COEFFICIENTS_FILE} holds a bed "
                                    f"'{_bed}', not one of {', '.join(BED_MODELS)}")
            config["bed_models"][_bed].update(_values)
        for _entry in FITTED["beds"].values():
            for _flag in _entry["flags"]:
                logger.warning(f"fitted coefficients ({COEFFICIENTS_FILE}): {_flag}")
    else:
        logger.warning(f"config key 'calibration_fits.coefficients': {COEFFICIENTS_FILE} does not exist: the study "
                       "uses the coefficients of its bed_models until `snakemake calibration_fits` writes it")


_check_config()


# --- slices of the config for the other rules ---------------------------------------------------
def irregular_bed_slice():
    """What the irregular bed's geometry depends on (not e, f: a coefficient change must not
    redo Figs. 4-5)."""
    irregular = config["bed_models"]["irregular"]
    return canonical({"grain_diameter": float(config["physics"]["grain_diameter"]),
                      "domain_length_over_d": float(config["geometry"]["domain_length_over_d"]),
                      "repose_angle_deg": float(irregular["repose_angle_deg"]),
                      "bed_height_std_over_d": float(irregular["bed_height_std_over_d"]),
                      "bed_height_reading": str(irregular["bed_height_reading"])})


# The readings matrix (workflow/rules/readings.smk, docs/model.md §17).
READINGS_MATRIX = config["readings"]["matrix"]
READING_BED_PATTERN = f"{RESULTS}/datasets/readings/bed_elevation-{{reading}}-{{measure}}.nc"
READING_DATASET_PATTERN = f"{RESULTS}/datasets/readings/{{dataset}}-{{reading}}.nc"
READING_CLOSURE_PATTERN = f"{RESULTS}/datasets/readings/mixed_flow_correction-{{closure}}.nc"


def report_readings():
    """The readings the claims are judged by (config readings; not its matrix, which only the readings
    target uses, so that a change of the matrix reruns nothing of the default study)."""
    return canonical({k: v for k, v in config["readings"].items() if k != "matrix"})


def reading_bed_keys():
    """(bed_height_reading, measure) of every bed-elevation dataset of the matrix, the configured one first."""
    base = (configured_bed_reading(),
            config["analysis"]["bed_elevation"].get("measure", "centre"))
    measures = list(dict.fromkeys([base[1], *READINGS_MATRIX["measures"]]))  # the reduced sweeps' claim 1
    keys = [(r, m) for r in READINGS_MATRIX["bed_height_readings"] for m in measures]
    return [base] + [k for k in keys if k != base]


def configured_bed_reading():
    return config["bed_models"]["irregular"]["bed_height_reading"]


def reading_case(reading, bed, case):
    """The case of a run of the reduced sweep or calibration under eq. (1) reading ``reading``: only the
    irregular bed's runs change with it (and none under the configured reading: the study's own)."""
    return case if bed != "irregular" or reading == configured_bed_reading() else f"{EQ1_CASE_PREFIX}{reading}-{case}"


def reading_sweep_labels():
    seeds = list(range(1, int(READINGS_MATRIX["sweep"]["seeds"]) + 1))
    return [tau_label(t) for t in READINGS_MATRIX["sweep"]["shields"]], seeds


def reading_sweep_runs(reading):
    taus, seeds = reading_sweep_labels()
    return [RUN_PATTERN.format(case=reading_case(reading, b, SWEEP_CASE), bed=b, tau=t, seed=s)
            for b in BED_MODELS for t in taus for s in seeds]


def reading_sweep_layout():
    taus, seeds = reading_sweep_labels()
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in taus],
                      "shields_labels": taus, "seeds": seeds})


def reading_closures():
    """The grain-count closures of the readings matrix's Fig. 12 rows, the configured one first."""
    configured = config["mixed_flow"]["coupling_closure"]
    return list(dict.fromkeys([configured, *READINGS_MATRIX["fig12_closures"]]))


def reading_closure_runs(closure):
    """The coupled runs of the reduced sweep under ``closure``: the study's own under the configured one."""
    taus, _ = reading_sweep_labels()
    case = MIXED_CASE if closure == config["mixed_flow"]["coupling_closure"] else f"{MIXED_CASE}-{closure}"
    return [RUN_PATTERN.format(case=case, bed=b, tau=t, seed=s) for b in BED_MODELS for t in taus
            for s in reading_closure_seeds()]


def reading_closure_seeds():
    return list(range(1, int(READINGS_MATRIX["fig12_seeds"]) + 1))


def reading_closure_layout():
    taus, _ = reading_sweep_labels()
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in taus],
                      "seeds": reading_closure_seeds()})


def reading_calibration_seeds():
    return list(range(1, int(READINGS_MATRIX["calibration_seeds"]) + 1))


def reading_calibration_runs(reading):
    return [RUN_PATTERN.format(case=reading_case(reading, c["bed_model"], calibration_case_name(c)),
                               bed=c["bed_model"], tau=tau_label(CALIB_TAU), seed=s)
            for c in config["calibration"]["cases"] for s in reading_calibration_seeds()]


def reading_calibration_layout(reading):
    return canonical({"shields": CALIB_TAU, "seeds": reading_calibration_seeds(),
                      "cases": [dict(id=calibration_id(c), case=reading_case(reading, c["bed_model"],
                                                                             calibration_case_name(c)), **c)
                                for c in config["calibration"]["cases"]]})


def reading_bed_files():
    """The bed-elevation datasets of reading_bed_keys(); the configured one is the study's own, so that the
    matrix's first row is the claims report's."""
    return [DATASETS["bed_elevation"], *(READING_BED_PATTERN.format(reading=r, measure=m)
                                         for r, m in reading_bed_keys()[1:])]


def sweep_layout():
    return canonical({"bed_models": list(BED_MODELS), "shields": [SWEEP_TAU[t] for t in SWEEP_TAU],
                      "shields_labels": list(SWEEP_TAU), "seeds": list(SWEEP_SEEDS)})


def calibration_layout():
    return canonical({"shields": CALIB_TAU, "seeds": list(CALIB_SEEDS),
                      "cases": [dict(id=calibration_id(c), case=calibration_case_name(c), **c)
                                for c in config["calibration"]["cases"]]})


def config_slice(*keys):
    """config[k1][k2]..., canonical (see canonical())."""
    value = config
    for key in keys:
        value = value[key]
    return canonical(value)


# What every figure states in its corner (studylib.save_figure): the grain, the slope and the variant.
FIGURE_STUDY = canonical({"name": str(config["archive"]["name"]),
                          "grain_diameter": float(config["physics"]["grain_diameter"]),
                          "specific_gravity": float(config["physics"]["specific_gravity"]),
                          "energy_slope": float(config["physics"]["energy_slope"]),
                          "variant": str(VALIDATION["label"])})


def figure_params(**extra):
    return canonical(dict(dpi=config["figures"]["dpi"], study=FIGURE_STUDY, **extra))


def git_describe():
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=workflow.basedir,
                             capture_output=True, text=True, timeout=10)
        return out.stdout.strip() or "not a git checkout"
    except (OSError, subprocess.SubprocessError):
        return "git unavailable"


# --- the calibration fits (workflow/rules/calibration_fit.smk) -------------------------------------
# One job per fit of config key calibration_fits.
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
    seeds = list(range(1, int(config["calibration_fits"]["seeds"]) + 1))
    return fitted_coefficients.fit_inputs(name, fit["bed_model"], fit_parameters(name), seeds,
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


# --- the global sensitivity analysis (workflow/rules/sensitivity.smk) ------------------------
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


# --- the studies the validation compares with (workflow/rules/validation.smk) ------------------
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
