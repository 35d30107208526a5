"""Stop the tiny study with SIGTERM (or SIGINT) many times, at different moments, and count the stops
that hang or that end with exit code 0 (a stop lost: the study ran on to its end).

Each stop starts the study (`snakemake -j2 --configfile tiny.yaml`) in one scratch folder, waits for
its moment — every other stop a random time after the start (parsing, planning, compiling), the others
until a random number (1 to 10) of new run files exist (the runs, each followed by an ILP solve of the
next jobs) — sends SIGTERM to its process group as a cluster's pre-emption does, and times how long
the study takes to exit. A stop
that has not ended after --hang seconds is counted as a hang and killed. The next stop resumes the same
folder (a study that finished before its signal is started again from nothing), so the stops fall on
every phase of the study. docs/study.md ("Faults") quotes its figures.

    .venv/bin/python scripts/sigterm_stops.py --stops 25 --seed 1
    .venv/bin/python scripts/sigterm_stops.py --signal SIGINT --stops 16 --seed 5
"""

from __future__ import annotations

import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "workflow" / "config" / "tiny.yaml"


def fresh_study(folder: Path, checkout: Path = REPO) -> None:
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(checkout / name, folder)
    for name in ("workflow", "profiles"):
        shutil.copytree(checkout / name, folder / name, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(checkout / TINY.relative_to(REPO), folder / "tiny.yaml")


def run_files(folder: Path) -> int:
    return len(list((folder / "results" / "runs").glob("**/*.nc")))


def one_stop(
    folder: Path, delay: float | None, new_runs: int | None, hang: float, signum: int = signal.SIGTERM
) -> tuple[str, float, int]:
    """(outcome, seconds from SIGTERM to exit, run files at the signal) of a stop ``delay`` seconds after
    the start or once ``new_runs`` more run files exist; outcome is 'stopped', 'finished' (done before
    the signal) or 'HUNG'."""
    wanted = run_files(folder) + (new_runs or 0)
    started = time.monotonic()
    proc = subprocess.Popen(
        [sys.executable, "-m", "snakemake", "-j2", "--configfile", "tiny.yaml"],
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        # a process started in a shell's background inherits SIGINT ignored: give the study the default
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    while proc.poll() is None:
        if delay is not None and time.monotonic() - started >= delay:
            break
        if new_runs is not None and run_files(folder) >= wanted:
            break
        time.sleep(0.05)
    else:
        return "finished", time.monotonic() - started, run_files(folder)
    files = run_files(folder)
    signalled = time.monotonic()
    os.killpg(proc.pid, signum)
    try:
        code = proc.wait(timeout=hang)
        # a stop must say it stopped: exit code 0 would tell a cluster or a script that the study is done
        return ("stopped" if code != 0 else "EXIT 0"), time.monotonic() - signalled, files
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        return "HUNG", time.monotonic() - signalled, files


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--stops", type=int, default=20, help="how many SIGTERM stops (default 20)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the random moments (default 1)")
    parser.add_argument("--earliest", type=float, default=0.5, help="earliest signal after a start, s (0.5)")
    parser.add_argument("--latest", type=float, default=12.0, help="latest signal after a start, s (12)")
    parser.add_argument("--hang", type=float, default=60.0, help="seconds after which a stop is a hang (60)")
    parser.add_argument("--signal", default="SIGTERM", choices=["SIGTERM", "SIGINT"], help="the signal (SIGTERM)")
    parser.add_argument(
        "--checkout",
        type=Path,
        default=REPO,
        help="the checkout whose workflow is stopped (default: this one; another commit's worktree, with its "
        "src/ first on PYTHONPATH, for a comparison)",
    )
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory(prefix="sigterm-stops-") as scratch:
        folder = Path(scratch) / "study"
        fresh_study(folder, args.checkout)
        stops, hung, zero, times = 0, 0, 0, []
        print("stop  signalled                 run files  outcome  exit after the signal (s)")
        while stops < args.stops:
            if stops % 2 == 0:
                delay, new_runs = rng.uniform(args.earliest, args.latest), None
                moment = f"{delay:.1f} s after the start"
            else:
                delay, new_runs = None, rng.randint(1, 10)
                moment = f"after {new_runs} new run files"
            outcome, seconds, files = one_stop(folder, delay, new_runs, args.hang, getattr(signal, args.signal))
            if outcome == "finished":
                fresh_study(folder, args.checkout)  # nothing left to stop: start the study again from nothing
                continue
            stops += 1
            hung += outcome == "HUNG"
            zero += outcome == "EXIT 0"
            times.append(seconds)
            print(f"{stops:4d}  {moment:24s}  {files:9d}  {outcome:7s}  {seconds:22.1f}", flush=True)
    times.sort()
    print(
        f"{stops} stops by {args.signal}, {hung} hung (> {args.hang:g} s), {zero} exited with 0; exit after the "
        f"signal: median {times[len(times) // 2]:.1f} s, longest {times[-1]:.1f} s"
    )
    return 1 if hung or zero else 0


if __name__ == "__main__":
    sys.exit(main())
