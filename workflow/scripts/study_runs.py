"""The study's runs as data: every case a config can run, on which bed model, at which Shields numbers,
and what it sets over the study's engine parameters; and the flat engine parameters of one run.

common.smk builds the table once at parse time (``run_kinds``); the simulation rule's wildcard
constraint, its params and every aggregation's check of its run files (run_check.py) read it. A case is
named once, by the functions below; nothing reads a case's kind back from its name.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from snakemake.exceptions import WorkflowError

from saltation.parameters import GRAIN_COUNT_CLOSURES, IRREGULAR_BED_READINGS
from saltation.study_config import coupled_engine_values

SWEEP_CASE = "sweep"
MIXED_CASE = "mixed"  # two-way coupled runs (docs/model.md §15) over the sweep's Shields numbers
READINGS_BED = "irregular"  # the bed whose eq. (1) has several readings (docs/model.md §17)
WORKFLOW_LABEL = "gotoh-saltation-study"


@dataclass(frozen=True)
class RunKind:
    """One case of runs of one bed model: its Shields numbers (label -> value) and the engine parameters
    it sets over the study's; a variant (``base``) is another case's runs with ``overrides`` on top."""

    shields: dict
    overrides: dict = field(default_factory=dict)
    base: str | None = None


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


def tau_label(value) -> str:
    return f"{float(value):g}"


def calibration_case_name(entry) -> str:
    return f"calib-e{entry['bed_restitution_tangential']:.2f}-f{entry['bed_restitution_normal']:.2f}"


def calibration_id(entry) -> str:
    """Label of one calibration curve: bed and coefficients, e.g. irregular-e0.55-f0.40."""
    return f"{entry['bed_model']}-e{entry['bed_restitution_tangential']:.2f}-f{entry['bed_restitution_normal']:.2f}"


def eq1_case_name(reading, case) -> str:
    """The runs of ``case`` under another reading of eq. (1) (workflow/rules/readings.smk)."""
    return f"eq1-{reading}-{case}"


def closure_case_name(closure, configured) -> str:
    """The coupled runs under a grain-count closure: the study's own under the ``configured`` one."""
    return MIXED_CASE if closure == configured else f"{MIXED_CASE}-{closure}"


def run_kinds(config, beds, sweep_tau, calib_tau) -> dict:
    """(case, bed) -> RunKind of every run ``config`` can make: the sweep and the coupled runs on every
    bed of ``beds`` at ``sweep_tau`` (label -> value), the coupled runs under every grain-count closure,
    the calibration cases at ``calib_tau`` and, of the irregular bed, the sweep and the calibration under
    every reading of eq. (1)."""
    coupled = coupled_engine_values(config)
    kinds = {}
    for bed in beds:
        kinds[SWEEP_CASE, bed] = RunKind(sweep_tau)
        kinds[MIXED_CASE, bed] = RunKind(sweep_tau, coupled)
        for closure in GRAIN_COUNT_CLOSURES:
            # the configured closure's too, as before: readings.smk asks for it as MIXED_CASE (closure_case_name)
            case = f"{MIXED_CASE}-{closure}"
            kinds[case, bed] = RunKind(sweep_tau, {"coupling_closure": closure}, MIXED_CASE)
    for entry in config["calibration"]["cases"]:  # the first of two cases that print alike
        coefficients = {k: float(entry[k]) for k in ("bed_restitution_tangential", "bed_restitution_normal")}
        kind = RunKind({tau_label(calib_tau): calib_tau}, coefficients)
        kinds.setdefault((calibration_case_name(entry), entry["bed_model"]), kind)
    for (case, bed), kind in list(kinds.items()):
        if bed == READINGS_BED and kind.base is None and case != MIXED_CASE:
            for reading in IRREGULAR_BED_READINGS:
                kinds[eq1_case_name(reading, case), bed] = RunKind(kind.shields, {"bed_height_reading": reading}, case)
    return kinds


def run_parameters(kinds, engine_values, case, bed, tau, seed) -> dict:
    """The flat engine parameters of one run of the table ``kinds``: ``engine_values(bed)`` (the study's
    sections and the bed model's), the case's own and the run's. Exactly the config keys this run
    depends on, so that changing another bed model's coefficient or another Shields number leaves it
    alone."""
    kind = kinds.get((case, bed))
    if kind is None or tau not in kind.shields:
        raise WorkflowError(f"no run {case}/{bed}/tau-{tau} in this study's config")
    if kind.base is not None:
        values = dict(run_parameters(kinds, engine_values, kind.base, bed, tau, seed))
        values.update(kind.overrides)
        values["labels"] = {**values["labels"], "case": case}
        return canonical(values)
    values = engine_values(bed)
    values.update(kind.overrides)
    values.update(
        bed_model=bed,
        shields=float(kind.shields[tau]),
        seed=int(seed),
        group_stage=True,
        labels={"case": case, "workflow": WORKFLOW_LABEL},
    )
    return canonical(values)
