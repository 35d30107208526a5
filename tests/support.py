"""Helpers shared by the tests (on the path through pytest's ``pythonpath``): small runs, a tracker
over a short bed, a single bed-contact move, and the tiny study's workflow in a scratch folder."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from saltation import RunParameters
from saltation.beds import build_bed
from saltation.flow.profile import still_water_profile
from saltation.impl import layout
from saltation.impl.bed_contact import move_with_bed_contacts
from saltation.tracker import Tracker

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "workflow" / "config" / "tiny.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
BEDS = ["temporarily_set", "regular", "irregular"]

D = 0.005
DT = 1e-4


def quick_params(**overrides):
    """A run small enough for a unit test: a short pilot and a short group stage."""
    values = dict(
        pilot_spinup_hops=5,
        pilot_saltations=60,
        pilot_max_time=30.0,
        group_max_time=1.0,
        group_target_saltations=200,
        checkpoint_interval=0.25,
        domain_length_over_d=60,
    )
    values.update(overrides)
    return RunParameters.from_dict(values)


def tracker_for(bed_model, positions, **overrides):
    params = RunParameters(bed_model=bed_model, domain_length_over_d=40, group_stage=False, **overrides)
    bed = build_bed(params, np.random.default_rng(0))
    return Tracker(params, bed, still_water_profile(params), np.asarray(positions, dtype=float))


def move(tracker, i, start, end, u_start, u_end, stage=layout.STAGE_PILOT, t0=0.0):
    """One move of grain i from ``start`` to ``end`` over DT from t0, with its bed contacts."""
    t = tracker
    move_with_bed_contacts(t.state, i, (*start, *u_start), (*end, *u_end), t0, DT, stage, t.world, t.records, None)


def default_sigint() -> None:
    """preexec_fn of a study that a test interrupts with SIGINT: a process started in the background of a
    shell (a CI runner's, `cmd &`) inherits SIGINT ignored, and Python then installs no KeyboardInterrupt
    handler, so the Ctrl-C the test sends would do nothing; this gives the study the terminal's default."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def copy_workflow(target: Path) -> Path:
    """The workflow's files in ``target``, so that a test's results never touch the checkout's."""
    target.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "Snakefile", target)
    shutil.copy(REPO / "config.yaml", target)
    shutil.copytree(REPO / "workflow", target / "workflow", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(REPO / "profiles", target / "profiles")
    return target


def snakemake(workdir: Path, *args: str, env: dict | None = None, check: bool = True) -> subprocess.CompletedProcess:
    run_env = dict(os.environ, **(env or {}))
    proc = subprocess.run(SNAKEMAKE + list(args), cwd=workdir, capture_output=True, text=True, env=run_env, timeout=900)
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}"
        )
    return proc
