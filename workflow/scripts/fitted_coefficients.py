"""The fitted bed coefficients a study reads (config key calibration_fits.coefficients): one small JSON
file in the repository, written by the rule calibration_coefficients from the fits' fit.json and read by
common.smk at parse time for the (e, f) of each bed it holds.

Per bed it records the fitted values with their 95 % half widths, bounds and flags (on a bound, not
identified, rejected by the fit's chi^2 test), and the inputs of the fit that made them (its settings,
the SHA-256 of every target file, the engine's source hash): a fit with the same inputs gives the same
coefficients (common random numbers), so a file whose inputs differ from today's is stale, and the
workflow says so on every run.
"""

import hashlib
import json
import logging
import math
import os
from pathlib import Path

logger = logging.getLogger(__name__)

COEFFICIENTS = ("bed_restitution_tangential", "bed_restitution_normal")
SYMBOL = {"bed_restitution_tangential": "e", "bed_restitution_normal": "f"}
KEPT = ("value", "standard_error", "half_width_95", "bounds", "on_bound", "identified")
FORMAT = "gotoh-saltation fitted bed coefficients 1"


class CoefficientsError(ValueError):
    """A coefficients file that cannot be read, or fits that cannot make one."""


def file_sha256(path) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as err:
        raise CoefficientsError(f"cannot read {path}: {err}") from None


def fit_inputs(name, bed_model, parameters, seeds, grid, targets, check, engine) -> dict:
    """What a fit's coefficients depend on: its settings, its target files' contents and the engine."""
    return {
        "fit": str(name),
        "bed_model": str(bed_model),
        "parameters": parameters,
        "seeds": [int(s) for s in seeds],
        "grid": int(grid),
        "targets": {str(p): file_sha256(p) for p in targets},
        "check": {str(p): file_sha256(p) for p in check},
        "engine_source_hash": str(engine),
    }


def flags_of(bed_model: str, entry: dict) -> list[str]:
    """The warnings a study using this bed's coefficients prints: a coefficient on its bound or not
    identified (its 95 % interval wider than ±0.1)."""
    out = []
    for name in COEFFICIENTS:
        c = entry[name]
        where = f"{bed_model} bed: {SYMBOL[name]} = {c['value']:.3f}"
        if c["on_bound"]:
            out.append(f"{where} is on its {c['on_bound']} bound {c['bounds']}: a bound, not a calibration")
        if not c["identified"]:
            half = "unbounded" if c["half_width_95"] is None else f"±{c['half_width_95']:.3f}"
            out.append(f"{where} is NOT IDENTIFIED by its targets (95 % interval {half}, wider than ±0.1)")
    return out


def misfit_flags(bed_model: str, fit: dict) -> list[str]:
    """The warning for a fit its chi^2 test rejects (fit.json's goodness_of_fit; older files have none)."""
    goodness = fit.get("goodness_of_fit") or {}
    if not goodness.get("misfit"):
        return []
    worst = goodness["worst_target"]
    return [
        f"{bed_model} bed: no (e, f) fits its targets (chi^2 = {goodness['chi2']:.3g} on "
        f"{goodness['degrees_of_freedom']} degrees of freedom, p = {goodness['p_value']:.2g}); the worst, "
        f"{worst['quantity']} at tau* {worst['shields']:g}, is missed by {worst['residual']:+.1f} sigma"
    ]


def bed_entry(fit: dict, inputs: dict) -> dict:
    """One bed's entry from its fit.json (output/calibration_report.fit_summary) and the fit's inputs."""
    provenance = fit.get("provenance", {})
    if provenance.get("engine_source_hash") != inputs["engine_source_hash"]:
        raise CoefficientsError(
            f"fit {inputs['fit']}: its fit.json was made by engine {str(provenance.get('engine_source_hash'))[:12]}, "
            f"not today's {inputs['engine_source_hash'][:12]}; re-run the fit (`snakemake calibration_fits`)"
        )
    if [int(s) for s in fit["seeds"]] != inputs["seeds"]:
        raise CoefficientsError(
            f"fit {inputs['fit']}: its fit.json ran seeds {fit['seeds']}, the config {inputs['seeds']}"
        )
    entry = {"fit": inputs["fit"]}
    for name in COEFFICIENTS:
        entry[name] = {key: fit["coefficients"][name][key] for key in KEPT}
    entry["calibrated"] = bool(fit["calibrated"])
    entry["flags"] = flags_of(inputs["bed_model"], entry) + misfit_flags(inputs["bed_model"], fit)
    entry["mean_squared_residual"] = fit["mean_squared_residual"]
    entry["inputs"] = inputs
    return entry


def coefficients_document(fits: list[tuple[dict, dict]], commit: str) -> dict:
    """The file's content from (fit.json, inputs) of every fit: one fit per bed."""
    beds = {}
    for fit, inputs in fits:
        bed = inputs["bed_model"]
        if bed in beds:
            raise CoefficientsError(
                f"fits {beds[bed]['fit']} and {inputs['fit']} are both of the {bed} bed: one per bed"
            )
        beds[bed] = bed_entry(fit, inputs)
    return {
        "format": FORMAT,
        "description": "the bed coefficients (e, f) the study uses, fitted by `snakemake calibration_fits` (which "
        "writes this file; do not edit it by hand); per coefficient its value, standard error, 95 % half width, "
        "physical bounds, the bound it sits on and whether it is identified; the value used is the fit's "
        "(docs/beyond_the_paper.md)",
        "commit": commit,
        "beds": {bed: beds[bed] for bed in sorted(beds)},
    }


def read_coefficients(path) -> dict:
    """The document of a coefficients file, checked: every bed with both coefficients, finite values."""
    try:
        document = json.loads(Path(path).read_text())
    except OSError as err:
        raise CoefficientsError(f"cannot read {path}: {err}") from None
    except json.JSONDecodeError as err:
        raise CoefficientsError(f"{path} is not JSON: {err}") from None
    if not isinstance(document, dict) or document.get("format") != FORMAT or not isinstance(document.get("beds"), dict):
        raise CoefficientsError(
            f"{path} is not a coefficients file (format '{FORMAT}'); `snakemake calibration_fits` writes one"
        )
    for bed, entry in document["beds"].items():
        for name in COEFFICIENTS:
            value = entry.get(name, {}).get("value")
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise CoefficientsError(f"{path}: beds.{bed}.{name}.value is {value!r}, not a number")
    return document


def bed_values(document: dict) -> dict:
    """bed -> {coefficient: value}: what the study's bed_models take."""
    return {
        bed: {name: float(entry[name]["value"]) for name in COEFFICIENTS} for bed, entry in document["beds"].items()
    }


def apply_to_config(config: dict, path, beds, log) -> dict | None:
    """The document of the coefficients file ``path`` with its beds' (e, f) put into config bed_models
    (``beds``: the bed models there are), its flags warned of on ``log``; None when there is no file yet.
    Every run then follows the file's values through its parameters."""
    if not os.path.exists(path):
        log.warning(
            f"config key 'calibration_fits.coefficients': {path} does not exist: the study "
            "uses the coefficients of its bed_models until `snakemake calibration_fits` writes it"
        )
        return None
    document = read_coefficients(path)
    for bed, values in bed_values(document).items():
        if bed not in beds:
            raise CoefficientsError(f"{path} holds a bed '{bed}', not one of {', '.join(beds)}")
        config["bed_models"][bed].update(values)
    for entry in document["beds"].values():
        for flag in entry["flags"]:
            log.warning(f"fitted coefficients ({path}): {flag}")
    return document


def _differences(recorded, today, prefix=""):
    if isinstance(recorded, dict) and isinstance(today, dict):
        out = []
        for key in sorted(set(recorded) | set(today)):
            out += _differences(recorded.get(key), today.get(key), f"{prefix}.{key}" if prefix else str(key))
        return out
    return [] if recorded == today else [prefix]


def stale_reasons(entry: dict | None, inputs: dict) -> list[str]:
    """Why this bed's coefficients are not what a fresh fit with today's inputs would give (empty: current)."""
    if entry is None:
        return [f"no coefficients for the {inputs['bed_model']} bed (fit {inputs['fit']})"]
    changed = _differences(entry.get("inputs", {}), inputs)
    names = {"engine_source_hash": "the engine's source", "targets": "a target file", "check": "a check file"}
    out = []
    for key in changed:
        what = names.get(key.split(".")[0])
        out.append(f"{what} changed ({key})" if what else f"{key} changed")
    return out


def git_describe() -> str:
    """The commit checked out when the file was written (not a param of the rule: a new commit must not
    rewrite the file). Without --dirty: Snakemake deletes the file before the job, which would always
    mark the tree dirty; what the fit depended on is in each bed's inputs."""
    import subprocess

    try:
        out = subprocess.run(["git", "describe", "--always"], capture_output=True, text=True, timeout=10)
        return out.stdout.strip() or "not a git checkout"
    except (OSError, subprocess.SubprocessError):
        return "git unavailable"


def main(snakemake):
    import studylib

    fits = []
    for path, inputs in zip(snakemake.input.fits, snakemake.params.inputs, strict=True):
        fits.append((json.loads(Path(path).read_text()), inputs))
    document = coefficients_document(fits, git_describe())
    studylib.write_text(snakemake.output[0], json.dumps(document, indent=2, ensure_ascii=False) + "\n")
    for entry in document["beds"].values():
        for flag in entry["flags"]:
            logger.warning(flag)


if __name__ == "__main__":
    import studylib

    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
