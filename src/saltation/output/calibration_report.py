"""The report of a calibration (calibration.py): the fitted (e, f) with their intervals, physical
bounds and identifiability, whether the fit is one at all (the chi^2 test, the worst target), the physics
the fit ran with, how long its runs were against the study's and what they fell short of, the model's
predictions beside the targets, as fit.json, report.md, misfit.png, residuals.png and identifiability.png
in a folder. Every file is written to a temporary name first (output/atomic.py: a full disk is raised as
DiskFullError) and renamed only once all of them are written; a failed write leaves none of the
report's files in the folder, never a report made of an old and a new half."""

from __future__ import annotations

import contextlib
import json
import math
import textwrap
from pathlib import Path

import numpy as np

from ..calibration import COEFFICIENTS, IDENTIFIED_HALF_WIDTH, MISFIT_SIGNIFICANCE
from .atomic import DiskFullError, atomic_path

# the physics a reader needs to judge a fit: grain, fluid, slope, bed and the options beyond the paper
PHYSICS_KEYS = (
    "bed_model",
    "grain_diameter",
    "specific_gravity",
    "kinematic_viscosity",
    "fluid_density",
    "energy_slope",
    "roughness_over_d",
    "drag_coefficient_inf",
    "added_mass_coefficient",
    "turbulence",
    "lift_coefficient",
    "wet_restitution_coefficient",
    "repose_angle_deg",
    "domain_length_over_d",
    "dt",
    "pilot_saltations",
    "group_target_saltations",
    "group_max_time",
)
# the physics that decide what a target means (grain, fluid, slope, bed): printed before a fit's first
# candidate, and warned about when they are the engine's defaults
FITTED_PHYSICS = (
    ("bed_model", "bed", ""),
    ("grain_diameter", "grain diameter", "m"),
    ("specific_gravity", "specific gravity", ""),
    ("energy_slope", "energy slope", ""),
    ("kinematic_viscosity", "kinematic viscosity", "m2 s-1"),
    ("fluid_density", "fluid density", "kg m-3"),
    ("roughness_over_d", "roughness k_s", "d"),
)
SYMBOL = {"bed_restitution_tangential": "e (tangential)", "bed_restitution_normal": "f (normal)"}
REPORT_FILES = ("fit.json", "report.md", "misfit.png", "residuals.png", "identifiability.png")


def physics_lines(base, targets) -> list[str]:
    """What the fit simulates, before its first candidate: grain, fluid, slope and bed, the options,
    and the Shields numbers of the targets with the flow each makes."""
    values = ", ".join(
        f"{label} {getattr(base, key):g}{' ' + units if units else ''}"
        if not isinstance(getattr(base, key), str)
        else f"{label} {getattr(base, key)}"
        for key, label, units in FITTED_PHYSICS
    )
    lines = [
        f"physics of the fit: {values}; turbulence {base.turbulence}, lift coefficient {base.lift_coefficient:g}, "
        f"wet restitution {base.wet_restitution_coefficient:g}"
    ]
    for tau in sorted({t.shields for t in targets}):
        run = base.replace(shields=tau)
        count = sum(t.shields == tau for t in targets)
        lines.append(
            f"  Shields number {tau:g} ({count} target(s)): u* = {run.friction_velocity:.4g} m/s, "
            f"flow depth {run.flow_depth:.4g} m"
        )
    lines.append(
        f"  each candidate's group stage runs at most {base.group_max_time:g} s simulated, or until "
        f"{base.group_target_saltations} saltations and its convergence criterion"
    )
    return lines


def _finite(x):
    return float(x) if x is not None and math.isfinite(float(x)) else None


def _point(point) -> str:
    return f"(e, f) = ({point[0]:.3f}, {point[1]:.3f})" if len(point) == 2 else "an unknown point"


def _g(x) -> str:
    return "n/a" if x is None else f"{x:.3g}"


def coefficient_summary(result) -> dict:
    """Per coefficient: value, standard error, 95 % half width, bounds and their reason, the bound it
    sits on ("low", "high" or ""), and whether it is identified."""
    ident = result.identifiability
    values = {"bed_restitution_tangential": (result.e, result.e_se), "bed_restitution_normal": (result.f, result.f_se)}
    out = {}
    for name in COEFFICIENTS:
        value, se = values[name]
        bound = result.bounds.get(name)
        out[name] = dict(
            value=value,
            standard_error=_finite(se),
            half_width_95=_finite(ident.half_width[name]) if ident else None,
            identified=bool(ident.identified[name]) if ident else False,
            bounds=[bound.low, bound.high] if bound else None,
            bound_reason=bound.reason if bound else "",
            on_bound=result.on_bound.get(name, ""),
        )
    if result.fits_dry_normal:
        out["bed_restitution_normal"]["note"] = (
            "the dry coefficient: the wet-restitution option applies the fluid's exp(-beta/St)"
        )
    return out


def goodness_summary(result) -> dict | None:
    fit = result.goodness
    if fit is None:
        return None
    worst = result.targets[fit.worst_target]
    return {
        "test": f"chi^2 on n - 2 degrees of freedom, rejected below p = {MISFIT_SIGNIFICANCE:g}",
        "chi2": fit.chi2,
        "degrees_of_freedom": fit.degrees_of_freedom,
        "p_value": _finite(fit.p_value),
        "misfit": fit.misfit,
        "worst_target": {
            "quantity": worst.quantity,
            "shields": worst.shields,
            "height_over_d": None if math.isnan(worst.height_over_d) else worst.height_over_d,
            "residual": fit.worst_residual,
        },
    }


def run_length_summary(result, parameters: dict, reference: dict | None) -> dict:
    """How long the candidates' group stages ran (simulated time) against the fit's limits and the
    reference run (the study's, or the engine's default), and how many runs each quality flag marks,
    over every candidate and at the reported point."""
    runs = [run for candidate in result.candidate_runs for run in candidate["runs"]]
    times = [run["group_simulated_time"] for run in runs]
    best = next((c for c in result.candidate_runs if c["candidate"] == result.best_candidate), {"runs": []})

    def flag_counts(these):
        counts: dict = {}
        for run in these:
            for flag in run["quality_flags"]:
                counts[flag] = counts.get(flag, 0) + 1
        return dict(sorted(counts.items()))

    return {
        "group_simulated_time_min": min(times) if times else None,
        "group_simulated_time_median": float(np.median(times)) if times else None,
        "group_simulated_time_max": max(times) if times else None,
        "group_max_time": parameters.get("group_max_time"),
        "group_target_saltations": parameters.get("group_target_saltations"),
        "reference": reference,
        "runs": len(runs),
        "runs_flagged": sum(bool(run["quality_flags"]) for run in runs),
        "flag_counts": flag_counts(runs),
        "at_the_fit": {
            "runs": len(best["runs"]),
            "runs_flagged": sum(bool(run["quality_flags"]) for run in best["runs"]),
            "flag_counts": flag_counts(best["runs"]),
        },
    }


def fit_summary(result, provenance: dict | None = None) -> dict:
    ident = result.identifiability
    provenance = provenance or {}
    return {
        "bed_model": result.bed_model,
        "bed_restitution_tangential": result.e,
        "bed_restitution_tangential_se": result.e_se,
        "bed_restitution_normal": result.f,
        "bed_restitution_normal_se": result.f_se,
        "calibrated": result.calibrated,
        "not_a_calibration_because": result.not_a_calibration_because(),
        "coefficients": coefficient_summary(result),
        "best_candidate": result.best_candidate,
        "last_step_point": list(result.last_step_point),
        "goodness_of_fit": goodness_summary(result),
        "run_length": run_length_summary(result, provenance.get("parameters", {}), provenance.get("reference_run")),
        "warnings": list(result.warnings),
        "mean_squared_residual": result.misfit,
        "evaluations": result.evaluations,
        "seeds": result.seeds,
        "identifiability": None
        if ident is None
        else {
            "jacobian_singular_values": ident.singular_values,
            "condition_number": _finite(ident.condition_number),
            "correlation_e_f": _finite(ident.correlation),
            "profiles": {
                name: {"values": ident.profile_values[name], "delta_chi2": ident.profile_delta_chi2[name]}
                for name in COEFFICIENTS
            },
        },
        "targets": [
            {
                "quantity": t.quantity,
                "shields": t.shields,
                "height_over_d": None if math.isnan(t.height_over_d) else t.height_over_d,
                "value": t.value,
                "uncertainty": t.uncertainty,
                "model": _finite(m),
                "relative_deviation": _finite((m - t.value) / t.value) if t.value else None,
                "residual": float(r),
            }
            for t, m, r in zip(result.targets, result.model_values, result.residuals, strict=True)
        ],
        "grid_e": result.grid_e.tolist(),
        "grid_f": result.grid_f.tolist(),
        "grid_mean_squared_residual": result.grid_misfit.tolist(),
        "candidates_e_f_mean_squared_residual": result.candidates.tolist(),
        "candidates_runs": result.candidate_runs,
    }


def write_report(result, folder: str | Path, provenance: dict | None = None, out_of_sample=None) -> Path:
    """The report's files; ``out_of_sample`` (calibration.check_out_of_sample) adds the check of the
    fitted model against targets it was not fitted to. ``provenance["reference_run"]`` (group_max_time,
    group_target_saltations, source) is the run the candidates' run length is set against. All or
    nothing: every file is written to its temporary name before any is renamed, and a failure removes
    every file of the report (a DiskFullError names the file whose write failed)."""
    folder = Path(folder)
    created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    summary = fit_summary(result, provenance)
    summary["provenance"] = provenance or {}
    summary["out_of_sample"] = out_of_sample or []
    try:
        with contextlib.ExitStack() as renames:  # the renames run when the stack closes, after every write

            def stage(name, write):
                write(renames.enter_context(atomic_path(folder / name)))

            stage("fit.json", lambda tmp: Path(tmp).write_text(json.dumps(summary, indent=2) + "\n"))
            stage("report.md", lambda tmp: Path(tmp).write_text(report_text(result, summary)))
            _figures(result, stage)
    except BaseException as err:
        for name in REPORT_FILES:
            (folder / name).unlink(missing_ok=True)
        if created:
            with contextlib.suppress(OSError):
                folder.rmdir()
        # each write still open when one failed reports the full disk for itself: name the first that failed
        first = err
        while isinstance(first.__cause__, DiskFullError):
            first = first.__cause__
        if first is not err:
            raise first from None
        raise
    return folder


def trust_lines(summary: dict) -> list[str]:
    """How far to trust the fit, for the report and the console: a calibration or not and why, the chi^2
    test with the worst target, the candidates' run length against the reference run, their flags."""
    lines = []
    reasons = summary.get("not_a_calibration_because") or []
    lines.append("a calibration" if summary["calibrated"] else "NOT a calibration: " + "; ".join(reasons))
    fit = summary.get("goodness_of_fit")
    if fit:
        worst = fit["worst_target"]
        height = "" if worst["height_over_d"] is None else f", {worst['height_over_d']:g} d up"
        name = f"{worst['quantity']} at tau* {worst['shields']:g}{height}"
        p = "n/a (no degree of freedom)" if fit["p_value"] is None else f"{fit['p_value']:.2g}"
        verdict = (
            "no (e, f) fits these targets"
            if fit["misfit"]
            else "the residuals are within what the uncertainties allow"
            if fit["p_value"] is not None
            else "two targets for two coefficients: no test of the fit"
        )
        lines.append(
            f"goodness of fit: chi^2 = {fit['chi2']:.3g} on {fit['degrees_of_freedom']} degrees of freedom, "
            f"p = {p} (rejected below {MISFIT_SIGNIFICANCE:g}): {verdict}; the worst target, {name}, is missed by "
            f"{worst['residual']:+.1f} sigma"
        )
    length = summary.get("run_length")
    if length and length["runs"]:
        limit = "" if length["group_max_time"] is None else f"; limit {length['group_max_time']:g} s"
        target = length["group_target_saltations"]
        target = "" if target is None else f", {target} saltations"
        text = (
            f"run length: each candidate's group stage ran {length['group_simulated_time_min']:.3g}-"
            f"{length['group_simulated_time_max']:.3g} s simulated "
            f"(median {length['group_simulated_time_median']:.3g} s{limit}{target})"
        )
        reference = length.get("reference")
        if reference:
            text += (
                f", against {reference['group_max_time']:g} s ({reference['group_target_saltations']} saltations) "
                f"of {reference['source']}"
            )
            if length["group_max_time"] and reference["group_max_time"] > length["group_max_time"]:
                text += ": the calibration's runs are shorter, its statistics noisier than the study's"
        lines.append(text)
        counts = ", ".join(f"{flag} {n}" for flag, n in length["flag_counts"].items()) or "none"
        best = length["at_the_fit"]
        best_counts = ", ".join(f"{flag} {n}" for flag, n in best["flag_counts"].items()) or "none"
        lines.append(
            f"run quality: {length['runs_flagged']} of {length['runs']} candidate runs flagged ({counts}); at the "
            f"fit {best['runs_flagged']} of {best['runs']} ({best_counts})"
        )
    return lines


def report_text(result, summary: dict) -> str:
    bed = result.bed_model.replace("_", "-")
    verdict = "a calibration" if result.calibrated else "NOT a calibration (see the warnings)"
    lines = [f"# Calibration of (e, f) for the {bed} bed: {verdict}", ""]
    lines += ["**How far to trust it**", ""] + [f"- {line}" for line in trust_lines(summary)] + [""]
    if result.warnings:
        lines += ["**Warnings**", ""] + [f"- **{w}**" for w in result.warnings] + [""]
    lines += [
        "| coefficient | value | SE | 95 % interval | physical bounds | on a bound | identified |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, c in summary["coefficients"].items():
        half = c["half_width_95"]
        interval = f"±{half:.3f}" if half is not None else "unbounded"
        se = f"{c['standard_error']:.3f}" if c["standard_error"] is not None else "-"
        bounds = f"[{c['bounds'][0]:.2f}, {c['bounds'][1]:.2f}]" if c["bounds"] else "-"
        lines.append(
            f"| {SYMBOL[name]} | **{c['value']:.3f}** | {se} | {interval} | {bounds} | {c['on_bound'] or 'no'} | "
            f"{'yes' if c['identified'] else 'NOT IDENTIFIED'} |"
        )
    lines.append("")
    for name, c in summary["coefficients"].items():
        lines.append(f"- bounds of {SYMBOL[name]}: {c['bound_reason']}" + (f" ({c['note']})" if "note" in c else ""))
    ident = summary["identifiability"]
    lines += [
        "",
        f"A coefficient whose 95 % interval is wider than ±{IDENTIFIED_HALF_WIDTH} is not identified; the interval is "
        "the larger of 1.96 standard errors (s^2 (B^T B)^-1, B the Jacobian of the residuals regressed over the "
        "Gauss-Newton step's 3 x 3 design nearest the reported point) and the reach of the profile likelihood "
        "(identifiability.png) within Delta chi^2 = 3.84.",
        "",
        "## Identifiability",
        "",
    ]
    if ident:
        sv = ", ".join(f"{v:.3g}" for v in ident["jacobian_singular_values"])
        lines += [
            f"- Jacobian singular values (residual per unit coefficient): {sv}",
            f"- condition number: {_g(ident['condition_number'])}",
            f"- correlation of e and f: {_g(ident['correlation_e_f'])}",
        ]
    lines += [
        f"- mean squared residual (in target uncertainties): {result.misfit:.3g}; {result.evaluations} candidates, "
        f"seeds {result.seeds} (common random numbers)",
        f"- the reported point is candidate {result.best_candidate}, the best evaluated (lowest chi^2); the last "
        "Gauss-Newton step landed at "
        + ("it" if tuple(result.last_step_point) == (result.e, result.f) else _point(result.last_step_point)),
        "",
        "## Physics of the fit",
        "",
    ]
    parameters = (summary.get("provenance") or {}).get("parameters", {})
    lines += [f"- {key}: {parameters[key]}" for key in PHYSICS_KEYS if key in parameters]
    lines += [
        "",
        "## Targets and the model at the fit",
        "",
        "| quantity | tau* | height [d] | target | uncertainty | model | (model - target) / target "
        "| residual [sigma] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for t in summary["targets"]:
        height = "" if t["height_over_d"] is None else f"{t['height_over_d']:g}"
        model = "-" if t["model"] is None else f"{t['model']:.4g}"
        rel = "-" if t["relative_deviation"] is None else f"{t['relative_deviation']:+.1%}"
        lines.append(
            f"| {t['quantity']} | {t['shields']:g} | {height} | {t['value']:.4g} | {t['uncertainty']:.3g} | {model} | "
            f"{rel} | {t['residual']:+.2f} |"
        )
    if summary["out_of_sample"]:
        lines += [
            "",
            "## Out of sample (not fitted)",
            "",
            "| quantity | tau* | target | uncertainty | model | (model - target) / target |",
            "|---|---|---|---|---|---|",
        ]
        for t in summary["out_of_sample"]:
            model = "-" if t["model"] is None else f"{t['model']:.4g}"
            rel = "-" if t["relative_deviation"] is None else f"{t['relative_deviation']:+.1%}"
            lines.append(
                f"| {t['quantity']} | {t['shields']:g} | {t['value']:.4g} | {t['uncertainty']:.3g} | {model} | {rel} |"
            )
    return "\n".join(lines) + "\n"


def residuals_figure(result):
    """Targets and the model at the fit, and the residuals in sigma; stamped "NOT a calibration" across
    both panels and in its title when the fit is not one (CalibrationResult.calibrated, as the report)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(result.targets)
    fig, axes = plt.subplots(2, 1, figsize=(max(5.0, 0.55 * n + 2), 5.6), sharex=True)
    labels = [
        f"{t.quantity.replace('_', ' ')}\ntau* {t.shields:g}"
        + ("" if math.isnan(t.height_over_d) else f", y {t.height_over_d:g}")
        for t in result.targets
    ]
    x = np.arange(n)
    values = np.array([t.value for t in result.targets])
    sigma = np.array([t.uncertainty for t in result.targets])
    axes[0].errorbar(x, values / values, yerr=sigma / np.abs(values), fmt="o", color="0.2", label="target ± 1 sigma")
    axes[0].plot(x, result.model_values / values, "s", color="#d95f02", label="model at the fit")
    axes[0].axhspan(0.85, 1.15, color="0.9", label="±15 %")
    axes[0].set_ylabel("value / target")
    axes[0].legend(fontsize=8)
    axes[1].bar(x, result.residuals, color="#7570b3")
    axes[1].axhline(0, color="0.3", lw=0.8)
    for level in (-2, 2):
        axes[1].axhline(level, color="0.6", lw=0.6, ls="--")
    axes[1].set_xticks(x, labels, rotation=60, ha="right", fontsize=8)
    axes[1].set_ylabel("(model - target) / sigma")
    axes[0].set_title("Targets and the model at the fit")
    if not result.calibrated:
        # stamped, so that the figure cannot be shown without its verdict (the report's, calibrated)
        verdict = textwrap.wrap("NOT a calibration: " + "; ".join(result.not_a_calibration_because()), 70)
        # above the panel's own title (bbox_inches="tight" keeps it in the file)
        fig.suptitle("\n".join(verdict), y=1.0 + 0.02 * len(verdict), color="#b2182b", fontweight="bold", fontsize=9)
        for ax in axes:
            ax.text(
                0.5,
                0.5,
                "NOT a calibration",
                transform=ax.transAxes,
                ha="center",
                va="center",
                rotation=20,
                fontsize=26,
                fontweight="bold",
                color="#b2182b",
                alpha=0.25,
                zorder=10,
            )
    return fig


def _figures(result, stage) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 9})
    low = [result.bounds[n].low if n in result.bounds else 0.0 for n in COEFFICIENTS]
    high = [result.bounds[n].high if n in result.bounds else 1.0 for n in COEFFICIENTS]

    fig, ax = plt.subplots(figsize=(4.8, 4.0))
    cand = result.candidates
    # below 1e-3 sigma^2 the misfit is noise; a floor keeps the colour scale on what matters
    level = np.log10(np.maximum(cand[:, 2], 1e-3)) if len(cand) else np.zeros(0)
    # the surface interpolated over every candidate run (grid and Gauss-Newton designs), not blocks
    # around the grid points, which would spill over the bounds
    if len(cand) >= 6 and len(np.unique(cand[:, 0])) > 2 and len(np.unique(cand[:, 1])) > 2:
        filled = ax.tricontourf(cand[:, 0], cand[:, 1], level, levels=14, cmap="viridis")
    else:
        filled = None
    dots = ax.scatter(cand[:, 0], cand[:, 1], c=level, cmap="viridis", s=16, edgecolors="white", linewidths=0.4)
    fig.colorbar(filled or dots, ax=ax, label="log10 mean squared residual")
    ax.errorbar(
        [result.e], [result.f], xerr=[result.e_se], yerr=[result.f_se], color="red", marker="*", ms=10, capsize=3
    )
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_xlabel("e (tangential)")
    ax.set_ylabel("f (normal)")
    ax.set_title(f"Misfit over the physical bounds, {result.bed_model.replace('_', '-')} bed")
    stage("misfit.png", lambda tmp: fig.savefig(tmp, format="png", dpi=150, bbox_inches="tight"))
    plt.close(fig)

    fig = residuals_figure(result)
    stage("residuals.png", lambda tmp: fig.savefig(tmp, format="png", dpi=150, bbox_inches="tight"))
    plt.close(fig)

    ident = result.identifiability
    if ident is None:
        return
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.4))
    for k, name in enumerate(COEFFICIENTS):
        ax = axes[k]
        xs, dchi = np.array(ident.profile_values[name]), np.array(ident.profile_delta_chi2[name])
        ax.plot(xs, dchi, "o-", color="#1b9e77", label="profile (min over the other)")
        ax.axhline(3.84, color="0.5", ls="--", lw=0.8, label="95 %")
        fitted = result.e if k == 0 else result.f
        ax.axvspan(fitted - IDENTIFIED_HALF_WIDTH, fitted + IDENTIFIED_HALF_WIDTH, color="0.9", label="±0.1")
        ax.axvline(fitted, color="red", lw=0.8)
        ax.set_xlim(low[k], high[k])
        ax.set_xlabel(SYMBOL[name])
        ax.set_ylabel("Delta chi^2 / s^2")
        ax.set_title(
            ("identified" if ident.identified[name] else "NOT identified") + f", ±{ident.half_width[name]:.2g}"
        )
        ax.legend(fontsize=7)
    axes[2].bar(range(len(ident.singular_values)), ident.singular_values, color="#7570b3")
    axes[2].set_xticks(range(len(ident.singular_values)), [f"s{i + 1}" for i in range(len(ident.singular_values))])
    axes[2].set_yscale("log")
    axes[2].set_title(f"Jacobian: condition {ident.condition_number:.3g}, corr {ident.correlation:+.2f}")
    fig.tight_layout()
    stage("identifiability.png", lambda tmp: fig.savefig(tmp, format="png", dpi=150, bbox_inches="tight"))
    plt.close(fig)
