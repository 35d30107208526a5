"""The command line: a run writes its file and prints a summary; bad input names the parameter,
exits with 2 and leaves no output."""

import os
import subprocess
import sys

import pytest
import xarray as xr

from saltation.cli import main

QUICK = [
    "--pilot-spinup-hops",
    "5",
    "--pilot-saltations",
    "40",
    "--group-max-time",
    "0.3",
    "--checkpoint-interval",
    "0.1",
    "--domain-length-over-d",
    "40",
]


def saltation(*args):
    return subprocess.run([sys.executable, "-m", "saltation.cli", *args], capture_output=True, text=True, timeout=300)


def test_run_writes_the_file_and_prints_a_summary(tmp_path):
    out = tmp_path / "regular.nc"
    result = saltation("run", "--bed", "regular", "--shields", "0.23", "--seed", "1", "-o", str(out), *QUICK)
    assert result.returncode == 0, result.stderr
    assert "saltations" in result.stdout and "mean length" in result.stdout and "wall time" in result.stdout
    with xr.open_dataset(out) as ds:
        assert ds.bed_model.item() == "regular"
        assert int(ds.seed) == 1


def test_yaml_config_is_read_and_the_command_line_overrides_it(tmp_path):
    config = tmp_path / "run.yaml"
    config.write_text("bed_model: irregular\nshields: 0.3\nseed: 4\n")
    out = tmp_path / "irregular.nc"
    result = saltation("run", "--config", str(config), "--seed", "5", "-o", str(out), *QUICK)
    assert result.returncode == 0, result.stderr
    with xr.open_dataset(out) as ds:
        assert ds.bed_model.item() == "irregular"
        assert float(ds.shields) == pytest.approx(0.3)
        assert int(ds.seed) == 5


def test_help_explains_every_option_with_units():
    result = saltation("run", "--help")
    assert result.returncode == 0
    assert "--grain-diameter" in result.stdout and "[m]" in result.stdout
    assert "--dt" in result.stdout and "[s]" in result.stdout
    text = " ".join(result.stdout.split())  # argparse wraps the lines
    assert "range (0, 0.1]: uniform open-channel flow" in text and "debris flow" in text  # energy_slope's
    assert "(default: None)" not in text


@pytest.mark.parametrize(
    "args, named",
    [
        (["--bed", "sandy"], "--bed"),
        (["--shields", "-0.2"], "shields"),
        (["--grain-diameter", "abc"], "grain_diameter"),
        (["--dt", "0.01"], "dt"),
        (["--shields", "0.04"], "shields"),
        (["--seed", "1.5"], "seed"),
        (["--bed-restitution-normal", "1.5"], "bed_restitution_normal"),
    ],
)
def test_bad_input_names_the_parameter_exits_2_and_writes_nothing(tmp_path, args, named):
    out = tmp_path / "out.nc"
    result = saltation("run", "-o", str(out), *args, *QUICK)
    assert result.returncode == 2
    assert named in result.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_unwritable_output_is_refused_before_the_run(tmp_path):
    result = saltation("run", "-o", str(tmp_path / "missing-folder" / "out.nc"), *QUICK)
    assert result.returncode == 2
    assert "output" in result.stderr


def test_unknown_key_in_the_config_file_is_named(tmp_path):
    config = tmp_path / "run.yaml"
    config.write_text("shield: 0.3\n")
    result = saltation("run", "--config", str(config), "-o", str(tmp_path / "out.nc"))
    assert result.returncode == 2
    assert "'shield'" in result.stderr


def test_check_validates_prints_the_estimate_and_writes_nothing(tmp_path, capsys):
    code = main(["run", "--check", "--bed", "temporarily_set", "-o", str(tmp_path / "out.nc")])
    out = capsys.readouterr().out
    assert code == 0
    assert "check passed, nothing run" in out and "memory estimate" in out and "particle-steps estimate" in out
    assert "max_memory_mb = 4096" in out
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "args, named",
    [
        (["--seed", "99999999999999999999"], "parameter 'seed'"),
        (["--domain-length-over-d", "1e9"], "parameter 'domain_length_over_d'"),
        (["--energy-slope", "2"], "parameter 'energy_slope'"),
        (["--mixed-flow", "true", "--group-stage", "false"], "parameter 'mixed_flow'"),
        (["-o", "/proc/nonexistent/out.nc"], "parameter 'output'"),
    ],
)
def test_check_refuses_what_a_run_would_refuse(tmp_path, capsys, args, named):
    code = main(["run", "--check", "-o", str(tmp_path / "out.nc"), *args])
    assert code == 2
    assert named in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_config_file_that_is_not_text_is_refused(tmp_path, capsys):
    config = tmp_path / "run.yaml"
    config.write_bytes(b"\xff\xfe\x00shields")
    assert main(["run", "--check", "--config", str(config), "-o", str(tmp_path / "out.nc")]) == 2
    assert "parameter 'config'" in capsys.readouterr().err


# --- issue 22 ----------------------------------------------------------------------------------
def test_version_prints_the_engine_version():
    from saltation import __version__

    result = saltation("--version")
    assert result.returncode == 0 and result.stdout.strip() == f"saltation {__version__}"


def test_an_abbreviated_option_is_refused(tmp_path):
    result = saltation("run", "--check", "--grain", "0.002", "-o", str(tmp_path / "out.nc"))
    assert result.returncode == 2 and "--grain" in result.stderr


def test_the_study_config_gives_its_engine_part(tmp_path):
    config = tmp_path / "study.yaml"
    config.write_text(
        "results_dir: results\nphysics: {grain_diameter: 0.002, specific_gravity: 2.65, energy_slope: 0.005}\n"
        "bed_models: {irregular: {bed_restitution_tangential: 0.6}}\nsweep: {shields: [0.08]}\n"
    )
    from saltation.cli import build_parser, load_parameters

    args = build_parser().parse_args(["run", "--config", str(config), "--bed", "irregular", "-o", "x.nc"])
    params = load_parameters(args)
    assert (params.grain_diameter, params.specific_gravity, params.energy_slope) == (0.002, 2.65, 0.005)
    assert params.bed_restitution_tangential == 0.6


def test_check_prints_the_hydraulics_and_the_broken_assumptions(tmp_path):
    result = saltation("run", "--check", "--shields", "0.06", "-o", str(tmp_path / "out.nc"))
    assert result.returncode == 0, result.stderr
    ustar = (0.06 * 1.6 * 9.81 * 0.005) ** 0.5  # u* = sqrt(tau* R g d) of the default grain
    assert f"u* = {ustar:.4g} m/s" in result.stdout
    assert f"h/d = {0.06 * 1.6 / 0.02:.3g}," in result.stdout  # h/d = tau* R / I_e
    assert f"Re* = u* d / nu = {ustar * 0.005 / 1e-6:.3g}," in result.stdout and "Rouse number" in result.stdout
    assert "group grains (Meyer-Peter & Mueller)" in result.stdout
    assert "warning: shallow flow: h = 4.8 d" in result.stdout
    assert not (tmp_path / "out.nc").exists()


def test_an_error_names_the_option_to_change(tmp_path):
    result = saltation("run", "--check", "--grain-diameter", "0.0005", "--shields", "0.5", "-o", str(tmp_path / "o.nc"))
    assert result.returncode == 2
    assert "parameter 'dt'" in result.stderr and "(option --dt)" in result.stderr


def test_calibrate_help_states_each_default_once():
    text = " ".join(saltation("calibrate", "--help").stdout.split())
    assert "(default: None)" not in text
    assert text.count("(default: 2)") == 1  # --seeds


def test_a_run_short_of_its_target_warns_in_the_summary(tmp_path):
    out = tmp_path / "short.nc"
    result = saltation("run", "-o", str(out), *QUICK, "--group-target-saltations", "100000")
    assert result.returncode == 0, result.stderr
    assert "saltation: warning: group stage short of its target" in result.stderr
    with xr.open_dataset(out) as ds:
        assert int(ds.quality_flags.sel(stage="group")) & 1


def test_no_parser_abbreviates_options():
    import argparse

    from saltation.cli import build_parser

    parser = build_parser()
    subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert parser.allow_abbrev is False
    for name, sub in subparsers.choices.items():
        assert sub.allow_abbrev is False, name


# --- issue 31 ----------------------------------------------------------------------------------
FAULT_ENOSPC = "SALTATION_FAULT_ENOSPC"  # output/atomic.py's fault injection


def test_run_on_a_full_disk_prints_one_line_exits_1_and_leaves_no_file(tmp_path):
    # arrange: the write of the run's file fails as on a full disk
    out = tmp_path / "full.nc"
    env = dict(os.environ, **{FAULT_ENOSPC: str(out)})
    # act
    result = subprocess.run(
        [sys.executable, "-m", "saltation.cli", "run", "--quiet", "-o", str(out), *QUICK],
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    # assert: what (no space), where (the file and its folder), what to do, on one line; no traceback
    assert result.returncode == 1, result.stderr
    errors = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and errors[0].startswith("saltation run: error: no space left on the device to write")
    assert str(out) in errors[0] and "Free some space and run the same command again" in errors[0]
    assert "Traceback" not in result.stderr
    assert list(tmp_path.iterdir()) == []


def stub_predictions(base, e, f, shields, seeds, jobs=1):
    """Height and hop velocity linear in (e, f): a fit without the engine."""
    return {
        tau: dict(mean_height=1.0 + 3.0 * e, mean_hop_velocity=4.0 + 5.0 * f + 2.0 * e, mean_length=float("nan"))
        for tau in shields
    }


@pytest.fixture
def stub_targets(tmp_path, monkeypatch):
    from saltation import calibration

    monkeypatch.setattr(calibration, "predictions", stub_predictions)
    model = stub_predictions(None, 0.6, 0.5, [0.1], [1])[0.1]
    path = tmp_path / "targets.csv"
    path.write_text(
        "quantity,shields,height_over_d,value,uncertainty\n"
        + "".join(f"{q},0.1,,{model[q]},{0.01 * model[q]}\n" for q in ("mean_height", "mean_hop_velocity"))
    )
    return path


def test_calibrate_on_a_full_disk_prints_one_line_exits_1_and_leaves_no_report(tmp_path, stub_targets, monkeypatch):
    # arrange
    out = tmp_path / "fit"
    monkeypatch.setenv(FAULT_ENOSPC, "*/report.md")
    # act
    code = main(["calibrate", "--targets", str(stub_targets), "--grid", "2", "--seeds", "1", "--quiet", "-o", str(out)])
    # assert
    assert code == 1
    assert not out.exists()


def test_calibrate_on_a_full_disk_says_so_in_one_line(tmp_path, stub_targets, monkeypatch, capsys):
    monkeypatch.setenv(FAULT_ENOSPC, "*/fit.json")
    code = main(["calibrate", "--targets", str(stub_targets), "--grid", "2", "--quiet", "-o", str(tmp_path / "fit")])
    errors = [line for line in capsys.readouterr().err.splitlines() if "error" in line]
    assert code == 1 and len(errors) == 1
    assert errors[0].startswith("saltation calibrate: error: no space left on the device to write")
    assert "fit.json" in errors[0]


def test_calibrate_without_config_prints_its_physics_and_warns_they_are_the_defaults(tmp_path, stub_targets, capsys):
    # act
    code = main(["calibrate", "--targets", str(stub_targets), "--grid", "2", "--seeds", "1", "-o", str(tmp_path / "f")])
    err = capsys.readouterr().err
    # assert: the warning, then the physics (grain, s, slope, viscosity, density, bed, tau*) before any candidate
    assert code == 0
    from saltation import RunParameters

    defaults = RunParameters()
    warning = next(line for line in err.splitlines() if line.startswith("WARNING: no --config given"))
    assert f"grain_diameter = {defaults.grain_diameter}" in warning
    assert f"specific_gravity = {defaults.specific_gravity}" in warning
    assert f"energy_slope = {defaults.energy_slope}" in warning
    physics = err.index("physics of the fit:")
    assert physics < err.index("[grid] candidate 1")
    line = err[physics:].splitlines()[0]
    for text in (
        f"bed {defaults.bed_model}",
        f"grain diameter {defaults.grain_diameter:g} m",
        f"specific gravity {defaults.specific_gravity:g}",
        f"energy slope {defaults.energy_slope:g}",
        f"kinematic viscosity {defaults.kinematic_viscosity:g}",
        f"fluid density {defaults.fluid_density:g}",
    ):
        assert text in line, text
    assert "Shields number 0.1 (2 target(s)): u* =" in err


def test_calibrate_with_a_config_prints_its_physics_and_does_not_warn(tmp_path, stub_targets, capsys):
    config = tmp_path / "flume.yaml"
    config.write_text("grain_diameter: 0.002\nspecific_gravity: 2.65\nenergy_slope: 0.005\n")
    code = main(
        ["calibrate", "--targets", str(stub_targets), "--config", str(config), "--grid", "2", "-o", str(tmp_path / "f")]
    )
    captured = capsys.readouterr()
    assert code == 0
    assert "no --config given" not in captured.err
    assert "grain diameter 0.002 m, specific gravity 2.65, energy slope 0.005" in captured.err
    # the trust lines follow the result on stdout: the verdict, the chi^2 test, the run length
    assert "candidate" in captured.out and "goodness of fit: chi^2" in captured.out


def test_a_study_config_gives_the_run_the_studys_fluid_as_the_study_gives_every_run():
    # arrange: a user's flume whose fluid density sits, as in the study config, with the coupling keys
    from saltation.cli import study_engine_parameters

    loaded = {"physics": {"grain_diameter": 0.008}, "mixed_flow": {"fluid_density": 998.2, "seeds": 2}}
    # act
    values = study_engine_parameters(loaded, "flume.yaml", "regular")
    # assert: the fluid is taken, the coupling's workflow keys are not
    assert values == {"grain_diameter": 0.008, "fluid_density": 998.2}
