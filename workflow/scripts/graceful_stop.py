"""A study stopped by SIGTERM (a cluster's pre-emption, `kill`) always stops (workflow/rules/resume.smk).

Snakemake's SIGTERM handler (`JobScheduler.exit_gracefully`) takes the scheduler's lock, a plain
`threading.Lock`. Python runs a signal handler in the main thread, between two bytecodes of whatever
that thread is doing, and the main thread itself holds that lock while it selects the next jobs, which
includes waiting for the ILP solver's `cbc` process. A SIGTERM that arrives then makes the main thread
wait for a lock that only it can release: the study hangs for ever (seen as the Snakemake process
sleeping beside a defunct `cbc`, which the same signal had killed). Running the handler in a thread of
its own instead lets the main thread go on, release the lock, and find the stop request at its next
scheduling round: Snakemake then lets the running jobs finish and exits as it means to.

SIGINT (Ctrl-C) raises KeyboardInterrupt in the main thread, which Snakemake's scheduler catches to
cancel the jobs and stop. But its log handler swallows a KeyboardInterrupt raised while it writes a
record (`except (KeyboardInterrupt, SystemExit): pass`, snakemake/logging.py), and the main thread
writes records all the time: such a Ctrl-C was lost and the study ran on to its end with exit code 0
(2 of 5 stops after 12 run files of the tiny study). The study's SIGINT handler therefore also asks
for the SIGTERM stop, in a thread as above, before it raises: if the interrupt is swallowed, the
study still stops, letting its running jobs finish."""

from __future__ import annotations

import signal
import threading


def defer_sigterm_handler() -> bool:
    """Wrap the installed SIGTERM handler so that it runs in a new thread; returns whether it did.
    Call it from the main thread after Snakemake installed its handler (in `onstart`)."""
    handler = signal.getsignal(signal.SIGTERM)
    if not callable(handler) or getattr(handler, "deferred_sigterm_handler", False):
        return False

    def run_in_a_thread(signum, frame):
        threading.Thread(target=handler, args=(signum, None), name="sigterm-handler", daemon=True).start()

    run_in_a_thread.deferred_sigterm_handler = True
    try:
        signal.signal(signal.SIGTERM, run_in_a_thread)
    except ValueError:  # not the main thread: Snakemake could not install its own handler either
        return False
    return True


def backstop_sigint() -> bool:
    """Make SIGINT request the (deferred) SIGTERM stop before it raises KeyboardInterrupt as Python's
    default handler does; returns whether it did. Call it after defer_sigterm_handler, from `onstart`."""
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return False  # someone else's handler: leave it
    stop = signal.getsignal(signal.SIGTERM)
    if not getattr(stop, "deferred_sigterm_handler", False):
        return False  # Snakemake's own would take the scheduler's lock in the main thread: the deadlock

    def interrupt(signum, frame):
        stop(signal.SIGTERM, frame)  # deferred: starts a thread and returns at once
        raise KeyboardInterrupt

    try:
        signal.signal(signal.SIGINT, interrupt)
    except ValueError:
        return False
    return True
