"""A study always stops, and says only what is true when it starts again: SIGTERM while Snakemake's
scheduler holds its lock, the lock record a clean finish leaves behind, a results folder that refuses
writes (workflow/rules/resume.smk, workflow/scripts/graceful_stop.py, stale_lock.py, results_lock.py)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from support import REPO, SNAKEMAKE, TINY, copy_workflow, default_sigint, snakemake

sys.path.insert(0, str(REPO / "workflow" / "scripts"))
import stale_lock  # noqa: E402

pytestmark = pytest.mark.workflow  # the full suite's lane (pyproject.toml, README "Tests")

PREEMPTED_STUDY = textwrap.dedent(
    """
    import os, signal, sys, time
    sys.path.insert(0, {scripts!r})
    import graceful_stop

    rule all:
        input: expand("out/{{i}}.txt", i=range(6))

    rule one:
        output: "out/{{i}}.txt"
        run:
            time.sleep(0.5)
            open(output[0], "w").write("done")

    onstart:
        scheduler = signal.getsignal(signal.SIGTERM).__self__  # Snakemake's JobScheduler
        if {defer}:
            graceful_stop.defer_sigterm_handler()
            graceful_stop.backstop_sigint()
        select = scheduler._job_selector
        stopped = []

        def preempted_while_selecting(*args, **kwargs):
            # the scheduler holds its lock here, as it does while cbc solves the ILP of a real study
            if not stopped:
                stopped.append(True)
                try:
                    os.kill(os.getpid(), signal.{signal})
                    time.sleep(0.2)  # the handler runs now, inside the lock
                except KeyboardInterrupt:
                    if not {swallow}:
                        raise
                    # swallowed, as Snakemake's log handler swallows one raised while it writes a record
            return select(*args, **kwargs)

        scheduler._job_selector = preempted_while_selecting
    """
)


def preempted_study(
    workdir: Path, defer: bool, timeout: float, signal_name="SIGTERM", swallow=False
) -> subprocess.CompletedProcess | None:
    """A small workflow that receives ``signal_name`` while its scheduler selects jobs (a KeyboardInterrupt
    swallowed there with ``swallow``); None if it hung."""
    workdir.mkdir()
    snakefile = PREEMPTED_STUDY.format(
        scripts=str(REPO / "workflow" / "scripts"), defer=defer, signal=signal_name, swallow=swallow
    )
    (workdir / "Snakefile").write_text(snakefile)
    proc = subprocess.Popen(
        SNAKEMAKE + ["-j2"],
        cwd=workdir,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=default_sigint,
    )
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return None
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, "")


def test_sigterm_while_the_scheduler_holds_its_lock_stops_the_study(tmp_path):
    # act: SIGTERM arrives inside the scheduler's lock, with the study's deferred handler
    stopped = preempted_study(tmp_path / "deferred", defer=True, timeout=120)
    # assert: it stopped as Snakemake means a SIGTERM to stop: the running jobs finished, no new one
    assert stopped is not None, "the study hung after SIGTERM"
    assert stopped.returncode != 0, stopped.stdout
    assert "Will exit after finishing currently running jobs" in stopped.stdout, stopped.stdout
    assert len(list((tmp_path / "deferred" / "out").glob("*.txt"))) < 6


def test_without_the_deferred_handler_snakemake_deadlocks_on_that_sigterm(tmp_path):
    """The hang graceful_stop.py guards against, reproduced with this Snakemake's own handler."""
    stopped = preempted_study(tmp_path / "plain", defer=False, timeout=20)
    if stopped is not None:
        pytest.skip(
            "this Snakemake's SIGTERM handler no longer deadlocks inside the scheduler's lock: "
            "workflow/scripts/graceful_stop.py may be dropped"
        )


def test_a_ctrl_c_that_snakemake_swallows_still_stops_the_study(tmp_path):
    # act: SIGINT, its KeyboardInterrupt swallowed where it is raised, with the study's handlers
    stopped = preempted_study(tmp_path / "backstop", defer=True, timeout=120, signal_name="SIGINT", swallow=True)
    # assert: stopped by the SIGTERM stop SIGINT asked for, not run on to the end with exit code 0
    assert stopped is not None, "the study hung after SIGINT"
    assert stopped.returncode != 0, stopped.stdout
    assert len(list((tmp_path / "backstop" / "out").glob("*.txt"))) < 6


def test_without_the_backstop_a_swallowed_ctrl_c_is_lost_and_the_study_ends_with_0(tmp_path):
    """What backstop_sigint guards against: the interrupt lost, the study done as if never stopped."""
    lost = preempted_study(tmp_path / "plain", defer=False, timeout=120, signal_name="SIGINT", swallow=True)
    assert lost is not None and lost.returncode == 0, lost and lost.stdout
    assert len(list((tmp_path / "plain" / "out").glob("*.txt"))) == 6


def test_the_deferred_handler_is_installed_once_and_only_over_a_handler():
    import graceful_stop

    saved = signal.getsignal(signal.SIGTERM)
    calls = []
    try:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        assert not graceful_stop.defer_sigterm_handler()  # the default action is not a handler to defer
        signal.signal(signal.SIGTERM, lambda signum, frame: calls.append(signum))
        assert graceful_stop.defer_sigterm_handler()
        assert not graceful_stop.defer_sigterm_handler()  # already deferred
        deferred = signal.getsignal(signal.SIGTERM)
        deferred(signal.SIGTERM, None)
        for thread in [t for t in __import__("threading").enumerate() if t.name == "sigterm-handler"]:
            thread.join(timeout=5)
        assert calls == [signal.SIGTERM]
    finally:
        signal.signal(signal.SIGTERM, saved)


# --- the lock record of a clean finish ---------------------------------------------------------------
def test_an_empty_locks_folder_left_by_a_clean_exit_is_not_a_stale_lock(tmp_path):
    # arrange: what a finished study leaves: Snakemake's empty locks folder, the record of a dead owner
    locks, owner = tmp_path / "locks", tmp_path / "owner.json"
    locks.mkdir()
    owner.write_text(json.dumps(dict(host=socket.gethostname(), pid=2**22 + 1, start_time=1)))
    # act, assert: nothing is removed and nothing is said
    assert not stale_lock.remove_stale_lock("results", lock_dir=locks, lock_owner=owner)
    assert locks.is_dir()
    # a lock file of that dead owner is a stale lock
    (locks / "0.input.lock").write_text("")
    assert stale_lock.remove_stale_lock("results", lock_dir=locks, lock_owner=owner)
    assert not locks.exists()


def test_after_a_clean_study_the_next_command_does_not_report_a_stale_lock(tmp_path, tiny_study):
    study = tmp_path / "finished"
    shutil.copytree(tiny_study, study, symlinks=True)
    proc = snakemake(study, "-n", "-j2", "--configfile", "tiny.yaml")
    assert "stale lock" not in proc.stdout + proc.stderr


# --- a results folder that refuses writes ------------------------------------------------------------
def test_a_read_only_results_folder_is_refused_before_any_job_in_one_line_and_a_dry_run_is_not(tmp_path):
    study = copy_workflow(tmp_path / "readonly")
    shutil.copy(TINY, study / "tiny.yaml")
    results = study / "results"
    results.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=1m", "tmpfs", str(results)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a read-only tmpfs (needs root and mount permission): {mounted.stderr}")
    try:
        proc = snakemake(study, "-j2", "--configfile", "tiny.yaml", check=False)
        dry = snakemake(study, "-n", "-j2", "--configfile", "tiny.yaml", check=False)
    finally:
        subprocess.run(["umount", "-l", str(results)], check=True)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert f"results directory '{results.name}' cannot be written" in text, text[-3000:]
    assert "Traceback" not in text and "PermissionError" not in text, text[-3000:]
    assert "Finished jobid" not in text  # refused when the jobs would start (after the plan), before any
    assert not os.listdir(results)
    # a dry run (or --report, --unlock) of a read-only, archived study writes nothing there: not refused
    assert dry.returncode == 0, dry.stdout[-2000:] + dry.stderr[-2000:]
