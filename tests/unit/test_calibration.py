"""The calibration of (e, f) (calibration.py, `saltation calibrate`): targets read and checked,
known coefficients recovered from targets the engine made itself, the best candidate reported, a
misfit rejected, the report written (all of it or none)."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from saltation import ParameterError, RunParameters, calibration
from saltation.calibration import (
    Target,
    calibrate,
    check_identifiable,
    identifiability,
    physical_bounds,
    read_targets,
    sklar_dietrich_hop_height,
    sklar_dietrich_hop_velocity,
    sklar_dietrich_targets,
    synthetic_targets,
    write_targets,
)
from saltation.output.calibration_report import write_report

CALIBRATION_DIR = Path(__file__).parents[2] / "workflow" / "calibration"

# short runs: the test is about the fit, not about converged statistics
QUICK = dict(
    bed_model="regular",
    pilot_spinup_hops=5,
    pilot_saltations=100,
    pilot_max_time=30.0,
    group_target_saltations=2000,
    group_max_time=4.0,
    checkpoint_interval=0.25,
    domain_length_over_d=60,
)


HEADER = "quantity,shields,height_over_d,value,uncertainty\n"


def test_targets_are_read_with_their_uncertainties(tmp_path):
    path = tmp_path / "targets.csv"
    path.write_text(
        "# a comment line\n" + HEADER + "mean_length,0.2,,12.0,1.2\n"
        "mean_hop_velocity,0.2,,5.0,0.1\n"
        "existence_density,0.2,1.5,0.8,0.04\n"
    )
    targets = read_targets(path)
    assert [t.quantity for t in targets] == ["mean_length", "mean_hop_velocity", "existence_density"]
    assert [t.uncertainty for t in targets] == [1.2, 0.1, 0.04]
    assert targets[2].height_over_d == 1.5


@pytest.mark.parametrize(
    "row, fragment",
    [
        ("mean_speed,0.2,,1.0,0.1", "quantity 'mean_speed'"),
        ("mean_length,abc,,1.0,0.1", "shields 'abc' is not a number"),
        ("mean_length,0.2,,x1,0.1", "value 'x1' is not a number"),
        ("existence_density,0.2,,1.0,0.1", "needs height_over_d"),
        ("mean_length,-0.2,,1.0,0.1", "outside the model's range (allowed: 0 < shields <= 1)"),
        ("mean_length,1.5,,1.0,0.1", "outside the model's range"),
        ("mean_length,0.2,,-3.0,0.1", "a mean_length must be > 0"),
        ("mean_length,0.2,,3.0,0", "uncertainty must be > 0"),
        ("mean_length,0.2,,3.0,-0.1", "uncertainty must be > 0"),
        ("mean_length,0.2,,3.0,", "there is no default"),
        ("mean_length,0.2,,3.0", "4 fields, the header has 5"),
    ],
)
def test_a_bad_target_row_is_refused_with_file_line_and_reason(tmp_path, row, fragment):
    # arrange: the bad row is line 3 (a comment first)
    path = tmp_path / "targets.csv"
    path.write_text("# source\n" + HEADER + row + "\n")
    # act
    with pytest.raises(ParameterError) as err:
        read_targets(path)
    # assert
    assert err.value.name == "targets" and fragment in str(err.value)
    assert f"{path} line 3" in str(err.value)


@pytest.mark.parametrize(
    "header, fragment",
    [
        ("quantity,shields,height_over_d,value,uncertanity", "unknown column(s) ['uncertanity']"),
        ("quantity,shields,height_over_d,value", "missing column(s) ['uncertainty']"),
    ],
)
def test_a_misspelt_or_missing_column_is_refused(tmp_path, header, fragment):
    path = tmp_path / "targets.csv"
    path.write_text(header + "\nmean_length,0.2,,3.0,0.3\n")
    with pytest.raises(ParameterError) as err:
        read_targets(path)
    assert fragment in str(err.value) and "line 1" in str(err.value)


def test_a_single_target_is_refused_before_any_run(tmp_path):
    # the new user's case: one row cannot identify two coefficients; refused, not run for minutes
    path = tmp_path / "one.csv"
    path.write_text(HEADER + "mean_grain_velocity,0.1,,5.0,0.5\n")
    with pytest.raises(ParameterError, match="cannot identify the 2 coefficients"):
        calibrate(RunParameters.from_dict(QUICK), read_targets(path), [1])


def test_one_kind_of_target_is_warned_about():
    targets = [Target("mean_grain_velocity", tau, 5.0, 0.5) for tau in (0.06, 0.1)]
    assert "only one kind of target" in check_identifiable(targets)[0]


def test_the_sklar_dietrich_relations_at_known_transport_stages():
    # T = tau*/0.03 - 1 = 1 at tau* = 0.06: H_s/d = 1.44, u_s/sqrt(Rgd) = 1.56, u* / sqrt(Rgd) = sqrt(tau*)
    assert sklar_dietrich_hop_height(0.06) == pytest.approx(1.44)
    assert sklar_dietrich_hop_velocity(0.06) == pytest.approx(1.56 / 0.06**0.5)
    assert sklar_dietrich_hop_height(0.15) == pytest.approx(1.44 * 4**0.5)
    rise, centre = (sklar_dietrich_targets([0.06], datum) for datum in ("rise", "centre_above_bed"))
    assert rise[0].value - centre[0].value == pytest.approx(0.5)  # half a diameter between the datums
    assert rise[0].uncertainty == pytest.approx(0.3 * rise[0].value)


def test_the_sklar_dietrich_files_are_what_their_script_writes(tmp_path):
    # arrange: the script of workflow/calibration/ writes its files again into tmp_path
    spec = importlib.util.spec_from_file_location("sd", CALIBRATION_DIR / "sklar_dietrich_2004.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    # act
    script.write_all(tmp_path)
    # assert: the committed files are the script's output, and every one reads as targets
    for name in script.FILES:
        assert (tmp_path / name).read_text() == (CALIBRATION_DIR / name).read_text(), name
        assert len(read_targets(CALIBRATION_DIR / name)) == 6


def test_the_bounds_are_of_the_dry_coefficient_with_the_wet_option():
    wet_off = physical_bounds(RunParameters.from_dict(QUICK))
    wet_on = physical_bounds(RunParameters.from_dict(dict(QUICK, wet_restitution_coefficient=35.0)))
    assert wet_off["bed_restitution_normal"].high < wet_on["bed_restitution_normal"].high
    for bounds in (wet_off, wet_on):
        for bound in bounds.values():
            assert 0 < bound.low < bound.high < 1 and bound.reason


# --- the fit's machinery on a model with a known answer (no simulation) -----------------------------
def linear_model(base, e, f, shields, seeds, jobs=1):
    """A stand-in for the engine: height and hop velocity linear in (e, f), independent directions."""
    return {
        tau: dict(mean_height=1.0 + 3.0 * e, mean_hop_velocity=4.0 + 5.0 * f + 2.0 * e, mean_length=float("nan"))
        for tau in shields
    }


def linear_targets(e, f, relative=0.01):
    model = linear_model(None, e, f, [0.1], [1])[0.1]
    return [Target(q, 0.1, model[q], relative * model[q]) for q in ("mean_height", "mean_hop_velocity")]


def test_a_model_with_a_known_answer_is_fitted_and_identified(monkeypatch):
    # arrange
    monkeypatch.setattr(calibration, "predictions", linear_model)
    # act
    result = calibrate(RunParameters.from_dict(QUICK), linear_targets(0.6, 0.5), [1], grid_points=3)
    # assert: the truth, tight intervals, the two singular values of a well-posed problem
    assert result.e == pytest.approx(0.6, abs=1e-3) and result.f == pytest.approx(0.5, abs=1e-3)
    assert result.calibrated and not any(result.on_bound.values()) and result.warnings == []
    ident = result.identifiability
    assert all(ident.identified.values()) and ident.condition_number < 100
    assert result.model_values == pytest.approx([t.value for t in result.targets], rel=1e-3)


def test_a_fit_on_a_bound_is_reported_as_such(tmp_path, monkeypatch):
    # arrange: the truth e = 1.2 lies beyond the tangential restitution's physical bound
    monkeypatch.setattr(calibration, "predictions", linear_model)
    # act
    result = calibrate(RunParameters.from_dict(QUICK), linear_targets(1.2, 0.5), [1], grid_points=3)
    write_report(result, tmp_path, {"parameters": RunParameters.from_dict(QUICK).to_dict()})
    # assert
    assert result.on_bound == {"bed_restitution_tangential": "high", "bed_restitution_normal": ""}
    assert not result.calibrated
    fit = json.loads((tmp_path / "fit.json").read_text())
    assert fit["calibrated"] is False and fit["coefficients"]["bed_restitution_tangential"]["on_bound"] == "high"
    report = (tmp_path / "report.md").read_text()
    assert "NOT a calibration" in report and "ends on its high bound" in report
    assert "grain_diameter: 0.005" in report  # the physics of the fit
    assert all(t["model"] is not None for t in fit["targets"])  # predictions beside the residuals
    for name in ("misfit.png", "residuals.png", "identifiability.png"):
        assert (tmp_path / name).stat().st_size > 0


def test_identifiability_of_a_degenerate_jacobian():
    # arrange: residuals that depend on e + f only (a valley), chi^2 = 100 (e + f - 1)^2
    jacobian = np.array([[10.0, 10.0], [10.0, 10.0 + 1e-6]])
    grid = np.linspace(0.3, 0.7, 5)
    candidates = np.array([(e, f, 100 * (e + f - 1) ** 2) for e in grid for f in grid])
    # act
    ident = identifiability(jacobian, (float("inf"), float("inf")), candidates, 0.0, 1.0)
    # assert: the profile is flat along the valley, so neither coefficient is identified
    assert ident.condition_number > 1e5
    assert not any(ident.identified.values())
    assert max(ident.profile_delta_chi2["bed_restitution_tangential"]) == pytest.approx(0.0)
    assert any("condition number" in w for w in ident.warnings)


def test_progress_lines_carry_misfit_and_phase(monkeypatch):
    monkeypatch.setattr(calibration, "predictions", linear_model)
    seen = []
    calibrate(RunParameters.from_dict(QUICK), linear_targets(0.6, 0.5), [1], 3, progress=lambda *a: seen.append(a))
    phases = {phase for _, _, _, phase in seen}
    assert "grid" in phases and any(p.startswith("gauss-newton") for p in phases)
    assert all(misfit >= 0 for _, _, misfit, _ in seen)


@pytest.mark.slow
def test_known_coefficients_are_recovered_from_targets_the_engine_made():
    # arrange: targets at (e, f) = (0.6, 0.5) from seed 2; the fit runs with seed 1 (other trajectories)
    base = RunParameters.from_dict(QUICK)
    targets = synthetic_targets(base, 0.6, 0.5, [0.2], [2], relative_error=0.02, jobs=2)
    # act
    result = calibrate(base, targets, [1], grid_points=4, jobs=2)
    # assert: within two standard errors and 0.1 of the truth
    for fitted, se, truth in ((result.e, result.e_se, 0.6), (result.f, result.f_se, 0.5)):
        assert abs(fitted - truth) <= max(2 * se, 0.02)
        assert abs(fitted - truth) < 0.1
        assert 0 < se < 0.2
    assert result.misfit < 4  # residuals of about two target uncertainties or less
    assert result.grid_misfit.shape == (4, 4)


@pytest.mark.slow
def test_the_command_writes_the_report(tmp_path):
    # arrange: targets from the engine at (0.7, 0.4) and a quick parameter file
    base = RunParameters.from_dict(QUICK)
    targets = tmp_path / "targets.csv"
    write_targets(targets, synthetic_targets(base, 0.7, 0.4, [0.2], [1], relative_error=0.03))
    config = tmp_path / "run.yaml"
    config.write_text(yaml.safe_dump({k: v for k, v in QUICK.items() if k != "bed_model"}))
    out = tmp_path / "fit"
    # act
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "saltation.cli",
            "calibrate",
            "--bed",
            "regular",
            "--targets",
            str(targets),
            "--config",
            str(config),
            "--seeds",
            "1",
            "--grid",
            "3",
            "--jobs",
            "2",
            "--quiet",
            "-o",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    # assert
    assert proc.returncode == 0, proc.stderr
    fit = json.loads((out / "fit.json").read_text())
    assert fit["bed_model"] == "regular" and len(fit["targets"]) == 3
    assert 0 < fit["bed_restitution_tangential"] <= 1 and 0 < fit["bed_restitution_normal"] <= 1
    assert len(fit["provenance"]["engine_source_hash"]) == 64
    assert (out / "misfit.png").stat().st_size > 0 and (out / "residuals.png").stat().st_size > 0
    assert "e (tangential)" in (out / "report.md").read_text()


def test_the_command_refuses_a_missing_targets_file(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "saltation.cli",
            "calibrate",
            "--targets",
            str(tmp_path / "none.csv"),
            "-o",
            str(tmp_path / "fit"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and "targets" in proc.stderr
    assert not (tmp_path / "fit").exists()


def test_the_same_candidate_twice_gives_the_same_prediction():
    # common random numbers: a candidate's runs use the fit's seeds, so a fit is a deterministic function
    # of its targets and seeds, and the same fit run twice lands on the same coefficients
    base = RunParameters.from_dict(
        dict(QUICK, group_target_saltations=300, group_max_time=1.0, domain_length_over_d=40)
    )
    first, second = (calibration.predictions(base, 0.6, 0.5, [0.2], [3], jobs=2) for _ in range(2))
    assert first[0.2]["mean_length"] == second[0.2]["mean_length"]
    assert first[0.2]["mean_hop_velocity"] == second[0.2]["mean_hop_velocity"]
    assert np.array_equal(first[0.2]["existence_density"], second[0.2]["existence_density"])


def test_the_fit_of_a_deterministic_model_is_repeatable(monkeypatch):
    monkeypatch.setattr(calibration, "predictions", linear_model)
    runs = [calibrate(RunParameters.from_dict(QUICK), linear_targets(0.7, 0.3, 0.1), [1], 3) for _ in range(2)]
    assert (runs[0].e, runs[0].f, runs[0].e_se) == (runs[1].e, runs[1].f, runs[1].e_se)


# --- the reported point, the fit's trust, the run length (issue 31) ----------------------------------
SPIKE = (0.5167, 0.85)  # a grid point of a 4 x 4 grid (e 0.3-0.95, f 0.1-0.85) on f's upper bound
LENGTH_OFFSET = 6.7  # sigma: how far off the length target is everywhere but at SPIKE


def spiked_model(base, e, f, shields, seeds, jobs=1):
    """Height and hop velocity linear in (e, f) with their optimum at (0.6, 0.5), and a length target
    that only SPIKE meets (elsewhere LENGTH_OFFSET sigma short): the best candidate is a grid point on
    f's upper bound, and the Gauss-Newton steps, led by the linear part, end elsewhere, higher."""
    out = linear_model(base, e, f, shields, seeds)
    for tau in shields:
        exact = (round(e, 4), round(f, 4)) == SPIKE
        out[tau] = dict(out[tau], mean_length=10.0 if exact else 10.0 - LENGTH_OFFSET)
        if exact:
            out[tau].update(linear_targets_values(0.6, 0.5))
    return out


def linear_targets_values(e, f):
    model = linear_model(None, e, f, [0.1], [1])[0.1]
    return {q: model[q] for q in ("mean_height", "mean_hop_velocity")}


def spiked_targets():
    return linear_targets(0.6, 0.5) + [Target("mean_length", 0.1, 10.0, 1.0)]


def test_the_reported_point_is_the_best_candidate_evaluated_and_its_bound_flag_is_its_own(monkeypatch):
    # arrange: an objective whose last Gauss-Newton point is not its best candidate
    monkeypatch.setattr(calibration, "predictions", spiked_model)
    # act
    result = calibrate(RunParameters.from_dict(QUICK), spiked_targets(), [1], grid_points=4)
    # assert: the case the test is about happened (the last step landed elsewhere, higher)
    candidates = result.candidates
    best = int(np.argmin(candidates[:, 2]))
    assert tuple(result.last_step_point) != SPIKE
    last = [k for k, (e, f, _) in enumerate(candidates) if (e, f) == tuple(round(v, 4) for v in result.last_step_point)]
    assert candidates[last[0], 2] > candidates[best, 2]
    # the reported point is the best evaluated, with its own misfit and its own bound flag
    assert (result.e, result.f) == tuple(candidates[best, :2]) == SPIKE
    assert result.misfit == pytest.approx(candidates[best, 2]) == pytest.approx(float(np.mean(result.residuals**2)))
    assert result.best_candidate == best + 1
    assert result.on_bound == {"bed_restitution_tangential": "", "bed_restitution_normal": "high"}
    assert not result.calibrated
    assert any("bed_restitution_normal = 0.850 ends on its high bound" in w for w in result.warnings)


def test_a_fit_no_coefficients_can_make_is_reported_as_a_misfit_naming_the_worst_target(tmp_path, monkeypatch):
    # arrange: the length target is LENGTH_OFFSET sigma off wherever the fit looks (no spike on the grid)
    def model(base, e, f, shields, seeds, jobs=1):
        out = linear_model(base, e, f, shields, seeds)
        return {tau: dict(p, mean_length=10.0 - LENGTH_OFFSET) for tau, p in out.items()}

    monkeypatch.setattr(calibration, "predictions", model)
    targets = spiked_targets()
    # act
    result = calibrate(RunParameters.from_dict(QUICK), targets, [1], grid_points=3)
    write_report(result, tmp_path, {"parameters": RunParameters.from_dict(QUICK).to_dict()})
    # assert: the chi^2 test on n - 2 degrees of freedom rejects it, naming the length and its residual
    fit = json.loads((tmp_path / "fit.json").read_text())
    goodness = fit["goodness_of_fit"]
    assert goodness["misfit"] is True and goodness["degrees_of_freedom"] == len(targets) - 2
    assert goodness["p_value"] < calibration.MISFIT_SIGNIFICANCE
    assert goodness["worst_target"]["quantity"] == "mean_length"
    assert goodness["worst_target"]["residual"] == pytest.approx(-LENGTH_OFFSET)
    assert fit["calibrated"] is False and any("misfit" in why for why in fit["not_a_calibration_because"])
    report = (tmp_path / "report.md").read_text()
    assert "no (e, f) fits these targets" in report
    assert f"mean_length at tau* 0.1, is missed by {-LENGTH_OFFSET:+.1f} sigma" in report


def test_a_fit_within_its_uncertainties_passes_the_chi2_test(monkeypatch):
    monkeypatch.setattr(calibration, "predictions", linear_model)
    result = calibrate(RunParameters.from_dict(QUICK), linear_targets(0.6, 0.5), [1], grid_points=3)
    # two targets for two coefficients: no degree of freedom, so no test and no rejection
    assert result.goodness.degrees_of_freedom == 0 and not result.goodness.misfit and result.calibrated


def flagged_model(base, e, f, shields, seeds, jobs=1):
    """The linear model with the run records the engine's predictions carry: 6 s group stages, the
    second seed unconverged and short of its target."""
    out = linear_model(base, e, f, shields, seeds)
    for tau in shields:
        out[tau]["runs"] = [
            dict(
                shields=tau,
                seed=seed,
                group_simulated_time=6.0,
                saltations=900,
                quality_flags=["short_of_target", "unconverged"] if seed == 2 else [],
            )
            for seed in seeds
        ]
    return out


def test_the_report_sets_the_run_length_against_the_studys_and_records_every_candidates_flags(tmp_path, monkeypatch):
    # arrange
    monkeypatch.setattr(calibration, "predictions", flagged_model)
    base = RunParameters.from_dict(dict(QUICK, group_max_time=6.0))
    reference = dict(group_max_time=240.0, group_target_saltations=20000, source="the study's runs (config numerics)")
    result = calibrate(base, linear_targets(0.6, 0.5), [1, 2], grid_points=3)
    # act
    write_report(result, tmp_path, {"parameters": base.to_dict(), "reference_run": reference})
    # assert: per candidate its runs with their flags, and the length against the study's in the report
    fit = json.loads((tmp_path / "fit.json").read_text())
    assert len(fit["candidates_runs"]) == result.evaluations
    assert all(len(c["runs"]) == 2 for c in fit["candidates_runs"])
    length = fit["run_length"]
    assert length["runs"] == 2 * result.evaluations and length["runs_flagged"] == result.evaluations
    assert length["flag_counts"] == {"short_of_target": result.evaluations, "unconverged": result.evaluations}
    assert length["reference"] == reference and length["group_max_time"] == 6.0
    report = " ".join((tmp_path / "report.md").read_text().split())
    assert "ran 6-6 s simulated" in report and "against 240 s (20000 saltations) of the study's runs" in report
    assert f"{result.evaluations} of {2 * result.evaluations} candidate runs flagged" in report


def test_the_residuals_figure_is_stamped_when_the_fit_is_not_a_calibration(monkeypatch):
    import matplotlib.text

    from saltation.output.calibration_report import residuals_figure

    monkeypatch.setattr(calibration, "predictions", linear_model)
    good = calibrate(RunParameters.from_dict(QUICK), linear_targets(0.6, 0.5), [1], grid_points=3)
    on_bound = calibrate(RunParameters.from_dict(QUICK), linear_targets(1.2, 0.5), [1], grid_points=3)

    def texts(result):
        return " ".join(t.get_text() for t in residuals_figure(result).findobj(matplotlib.text.Text))

    assert good.calibrated and "NOT a calibration" not in texts(good)
    assert not on_bound.calibrated and "NOT a calibration: bed_restitution_tangential on its high bound" in texts(
        on_bound
    )


def test_the_same_fit_writes_the_same_fit_json_bit_for_bit(tmp_path, monkeypatch):
    monkeypatch.setattr(calibration, "predictions", flagged_model)
    base = RunParameters.from_dict(QUICK)
    for name in ("first", "second"):
        result = calibrate(base, spiked_targets(), [1, 2], grid_points=3)
        write_report(result, tmp_path / name, {"parameters": base.to_dict()})
    assert (tmp_path / "first/fit.json").read_bytes() == (tmp_path / "second/fit.json").read_bytes()


def test_a_full_disk_while_the_report_is_written_leaves_none_of_its_files(tmp_path, monkeypatch):
    # arrange: an earlier report in the folder, and a "full disk" for the residuals figure only
    from saltation.output.atomic import FAULT_ENOSPC, DiskFullError
    from saltation.output.calibration_report import REPORT_FILES

    monkeypatch.setattr(calibration, "predictions", linear_model)
    result = calibrate(RunParameters.from_dict(QUICK), linear_targets(0.6, 0.5), [1], grid_points=3)
    write_report(result, tmp_path / "fit", {})
    (tmp_path / "fit" / "notes.txt").write_text("the user's own file")
    monkeypatch.setenv(FAULT_ENOSPC, "*/residuals.png")
    # act
    with pytest.raises(DiskFullError) as raised:
        write_report(result, tmp_path / "fit", {})
    # assert: the error names the file that failed; no report file, new or old, and no temporary file
    assert raised.value.path.name == "residuals.png"
    assert sorted(p.name for p in (tmp_path / "fit").iterdir()) == ["notes.txt"]
    assert not set(REPORT_FILES) & {p.name for p in (tmp_path / "fit").iterdir()}


def test_the_engines_predictions_carry_each_runs_group_stage_length_and_flags():
    # arrange: a group stage too short to converge
    base = RunParameters.from_dict(
        dict(QUICK, group_target_saltations=100000, group_max_time=0.5, domain_length_over_d=40)
    )
    # act
    runs = calibration.predictions(base, 0.6, 0.5, [0.2], [3])[0.2]["runs"]
    # assert: the stage stopped at its limit, and the run's flags say so as a run file's would
    assert [run["seed"] for run in runs] == [3]
    assert runs[0]["group_simulated_time"] == pytest.approx(0.5, abs=base.checkpoint_interval)
    assert {"unconverged", "short_of_target"} <= set(runs[0]["quality_flags"])
