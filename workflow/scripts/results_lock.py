"""The lock of a results directory: one study at a time writes into it.

Snakemake's own lock lives in the working directory's .snakemake/ and only covers the files of its
own DAG, so a second study started from another folder (or with a config whose `results_dir` is the
same folder) would write into the first one's results unhindered. This lock is a file in the results
directory, `.study.lock`, held with flock(2) by the Snakemake process from the moment its jobs start
(the `onstart` hook of workflow/rules/resume.smk) until it exits. The kernel releases it when the
process dies, however it dies (SIGKILL included), so a lock is never left stale. A second study
finds it held and stops before its first job, naming the holder; the first is not touched.
"""

from __future__ import annotations

import fcntl
import json
import os
import socket
import tempfile
import time
from pathlib import Path

LOCK_NAME = ".study.lock"
_held = {}  # results directory -> the open file that holds its lock, for the life of this process


class ResultsLockedError(RuntimeError):
    """The results directory is in use by another study."""


class ResultsNotWritableError(RuntimeError):
    """The results directory (or the folder it would be made in) refuses new files."""


def check_writable(results) -> None:
    """Refuse, before the study plans a job, a results directory that cannot take a new file (a
    read-only folder or mount; root ignores permission bits, so only a real write tells). The probe is
    made in the directory, or in its nearest existing parent when it is still to be made, and removed."""
    results = Path(results)
    where = results
    while not where.exists() and where != where.parent:
        where = where.parent
    try:
        with tempfile.NamedTemporaryFile(dir=where, prefix=".write-probe-"):
            pass
    except OSError as err:
        what = (
            f"results directory '{results}'"
            if where == results
            else f"'{where}', where results directory '{results}' would be made,"
        )
        raise ResultsNotWritableError(
            f"{what} cannot be written ({err.strerror}): nothing was run. Make it writable, or set "
            "results_dir in the config to a folder that is."
        ) from None


def lock_path(results) -> Path:
    return Path(results) / LOCK_NAME


def _holder(fh) -> str:
    fh.seek(0)
    try:
        owner = json.loads(fh.read() or "{}")
    except ValueError:
        owner = {}
    if not owner:
        return "another study"
    return (
        f"the study of process {owner.get('pid')} on {owner.get('host')}, started {owner.get('started')} "
        f"in {owner.get('cwd')}"
    )


def acquire(results) -> None:
    """Hold the lock of ``results`` until this process exits; ResultsLockedError if another holds it."""
    results = Path(results)
    if str(results) in _held:
        return
    results.mkdir(parents=True, exist_ok=True)
    fh = open(lock_path(results), "a+")  # not truncated: a refused study must not erase the holder's record
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = _holder(fh)
        fh.close()
        raise ResultsLockedError(
            f"results directory '{results}' cannot be locked: {holder} is writing into it. This study "
            "stops before any job and leaves it alone; run it again when that study has finished "
            f"(the lock, {lock_path(results)}, is released when its process exits)."
        ) from None
    fh.seek(0)
    fh.truncate()
    owner = dict(
        pid=os.getpid(), host=socket.gethostname(), cwd=os.getcwd(), started=time.strftime("%Y-%m-%dT%H:%M:%S%z")
    )
    fh.write(json.dumps(owner) + "\n")
    fh.flush()
    _held[str(results)] = fh
