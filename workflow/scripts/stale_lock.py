"""The stale Snakemake lock of a killed study (workflow/rules/resume.smk explains when it is removed).

Each run records who holds the lock (host, process id and the process's start time); a later run on
the same host that finds the lock held by a process that no longer exists removes the lock. A lock
whose owner is alive, on another host or unknown is left alone. The temporary files the killed jobs
were writing are removed when the next study's jobs start (remove_leftovers)."""

from __future__ import annotations

import json
import os
import shutil
import socket
import sys
from pathlib import Path

LOCK_DIR = Path(".snakemake/locks")
LOCK_OWNER = Path(".snakemake/saltation-lock-owner.json")
PROC = Path("/proc")  # Linux's process table; elsewhere no lock is ever judged stale


def process_start_time(pid) -> int | None:
    """The start time of process ``pid`` in clock ticks since boot (Linux), None if there is none."""
    try:
        fields = (PROC / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()
        return int(fields[19])  # field 22 of stat, counted after the command name
    except (OSError, IndexError, ValueError):
        return None


def record_owner(lock_owner: Path = LOCK_OWNER) -> None:
    """Record this process as the holder of the directory lock."""
    lock_owner.parent.mkdir(parents=True, exist_ok=True)
    pid = os.getpid()
    lock_owner.write_text(json.dumps(dict(host=socket.gethostname(), pid=pid, start_time=process_start_time(pid))))


def remove_stale_lock(results: str, lock_dir: Path = LOCK_DIR, lock_owner: Path = LOCK_OWNER) -> bool:
    """Remove the lock of a dead Snakemake process of this host; returns whether it did. (The
    temporary files its jobs left are removed by remove_leftovers when the next study starts.)"""
    # Snakemake leaves its locks folder behind, empty, after every clean exit: only lock files in it
    # mean a study holds (or held, when killed) the lock.
    if not (lock_dir.is_dir() and any(lock_dir.iterdir()) and lock_owner.exists()):
        return False
    try:
        owner = json.loads(lock_owner.read_text())
    except (OSError, ValueError):
        return False
    if owner.get("host") != socket.gethostname() or not (PROC / "self" / "stat").exists():
        return False
    if process_start_time(owner.get("pid")) == owner.get("start_time"):
        return False  # the process that holds the lock is still running
    shutil.rmtree(lock_dir, ignore_errors=True)
    print(
        f"Removed the stale lock of a Snakemake process that no longer runs (pid {owner.get('pid')}); "
        "its unfinished jobs are rerun (rerun-incomplete).",
        file=sys.stderr,
    )
    return True


def remove_leftovers(results: str) -> int:
    """Remove the temporary files (.<name>.<random>.tmp<ext>) that jobs killed while writing left
    beside their outputs under ``results``; returns how many. Called once the results directory's
    lock (results_lock.py) is held, so no other study can be writing them."""
    leftovers = [p for p in Path(results).rglob(".*.tmp*") if p.is_file()]
    for path in leftovers:
        path.unlink()
    if leftovers:
        print(f"Removed {len(leftovers)} temporary file(s) that killed jobs left under {results}.", file=sys.stderr)
    return len(leftovers)
