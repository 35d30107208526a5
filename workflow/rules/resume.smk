# Resuming a study that was killed mid-way (SIGKILL, a closed terminal, a rebooted machine) or stopped
# by SIGTERM / SIGINT (a cluster's pre-emption, Ctrl-C) with the same plain `snakemake -j2`. The
# default profile reruns the jobs recorded as incomplete (rerun-incomplete). A killed process cannot
# remove Snakemake's directory lock, which then stops every later run ("Directory cannot be locked").
# Each run records who holds the lock (host, process id and the process's start time); a later run on
# the same host that finds the lock held by a process that no longer exists removes the stale lock
# before Snakemake checks it. A lock whose owner is alive, or on another host, or unknown, is left
# alone: then Snakemake refuses as it always does, and `snakemake --unlock` is the user's decision.
#
# When the jobs start, the study takes the results directory's own lock (results_lock.py: a second
# study on the same results, from this folder or another one, is refused before its first job), and
# then removes the temporary files that jobs of an earlier, killed study left (no study can be
# writing them while this one holds the lock).
#
# Snakemake's SIGTERM handler can deadlock the study when the signal arrives while the scheduler holds
# its lock, and its log handler can swallow a Ctrl-C (graceful_stop.py explains both): the SIGTERM
# handler runs in a thread of its own, and SIGINT also asks for that stop, so every stop stops.
import graceful_stop  # workflow/scripts/ (on the path from common.smk)
import results_lock
import stale_lock

if workflow.is_main_process:
    stale_lock.remove_stale_lock(RESULTS)


onstart:
    graceful_stop.defer_sigterm_handler()
    graceful_stop.backstop_sigint()
    # when jobs are to run, not at parse time: a dry run, --report or --unlock of a read-only (archived)
    # study writes nothing into its results and is not refused
    try:
        results_lock.check_writable(RESULTS)
    except results_lock.ResultsNotWritableError as err:
        raise WorkflowError(str(err)) from None
    results_lock.acquire(RESULTS)
    stale_lock.remove_leftovers(RESULTS)
    stale_lock.record_owner()
