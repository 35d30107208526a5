"""Engine benchmark (issue #2): prints the figures quoted in docs/performance.md.

    python scripts/benchmark.py            # about two minutes on one core
    python scripts/benchmark.py --json benchmark.json
    python scripts/benchmark.py --only free,group,options   # just these parts

Measured on one core (NUMBA_NUM_THREADS=1; the engine is single-threaded anyway):
1. particle-steps per second in free flight (grains far above the bed, no contacts);
2. the same for a full group-stage run at τ* = 0.23 on the regular bed (the MPM number of grains),
   and the issue's figure of merit: simulated grain-seconds per CPU-second of the group stage
   (n_grains × simulated time / wall time; independent of the step length, so it compares a
   fixed-step engine with an adaptive one);
3. the cost per particle-step of the group stage at N = 100, 500 and 2000 grains at the same areal
   density (the domain grows with N), to show the O(N) neighbour search;
4. the start-up time of a run with a warm numba cache (a whole `saltation run` process);
5. the peak memory and wall time of a default run (pilot + group stage, τ* = 0.23, regular bed);
6. the cost of each option beyond the paper (turbulence, lift, wet restitution) in particle-steps per
   second of a group stage, against the paper's model.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

try:
    from saltation import RunParameters, simulate  # noqa: E402
except ImportError:  # an engine from before the public API (comparisons against an old commit)
    from saltation.parameters import RunParameters  # noqa: E402
    from saltation.simulation import simulate  # noqa: E402
from saltation.beds import build_bed  # noqa: E402
from saltation.flow.profile import clear_water_profile  # noqa: E402
from saltation.impl import records  # noqa: E402
from saltation.measurements import saltation_mask  # noqa: E402
from saltation.simulation import initial_group_state  # noqa: E402
from saltation.tracker import Tracker  # noqa: E402
from saltation.warmup import compile_kernels  # noqa: E402


def best_of(repeats, measure):
    """The best of ``repeats`` measurements: a shared 2-core machine only ever slows a run down."""
    results = [measure() for _ in range(repeats)]
    return max(results, key=lambda r: r[0] if isinstance(r, tuple) else r)


def free_flight_rate(n_grains=1000, steps=8000) -> float:
    params = RunParameters(group_stage=False, domain_length_over_d=4 * n_grains)
    bed = build_bed(params, np.random.default_rng(0))
    init = np.zeros((n_grains, 4))
    init[:, 0] = np.arange(n_grains) * 4 * params.grain_diameter
    init[:, 1] = 1e3  # far above the bed: drag and gravity only
    tracker = Tracker(params, bed, clear_water_profile(params), init)
    tracker.run(10, records.STAGE_PILOT)
    started = time.perf_counter()
    tracker.run(steps, records.STAGE_PILOT)
    return n_grains * steps / (time.perf_counter() - started)


def group_rate(params, pilot, n_grains, duration) -> tuple[float, dict]:
    """Particle-steps per second of a group stage of ``n_grains`` at the MPM areal density."""
    grains_per_area = pilot["grains_per_area"]
    length_over_d = max(20, round(n_grains / (grains_per_area * params.slice_width) / params.grain_diameter))
    p = params.replace(domain_length_over_d=length_over_d)
    rng = np.random.default_rng(1)
    bed = build_bed(p, rng)
    state = initial_group_state(p, bed, pilot["placement"], n_grains, rng)
    tracker = Tracker(p, bed, clear_water_profile(p), state)
    tracker.set_launch_sample(pilot["u_out"], pilot["v_out"])
    tracker.run(tracker.steps_for(0.2), records.STAGE_GROUP)  # let the initial placement settle
    steps = tracker.steps_for(duration)
    started = time.perf_counter()
    cpu_started = time.process_time()
    tracker.run(steps, records.STAGE_GROUP)
    elapsed = time.perf_counter() - started
    cpu = time.process_time() - cpu_started
    return n_grains * steps / elapsed, dict(
        grain_seconds_per_cpu_second=n_grains * steps * params.dt / cpu,
        domain_length_over_d=length_over_d,
        grain_collisions=tracker.counter("grain_collisions"),
        bed_contacts=tracker.counter("bed_contacts"),
    )


# the options beyond the paper (each off by default), one at a time and together
OPTIONS = {
    "none (the paper)": {},
    "turbulence": dict(turbulence="eddy_interaction"),
    "lift": dict(lift_coefficient=0.2),
    "wet restitution": dict(wet_restitution_coefficient=35.0),
    "turbulence + lift": dict(turbulence="eddy_interaction", lift_coefficient=0.2),
}


def option_costs(args) -> dict:
    """Particle-steps per second of a whole group stage (regular bed, tau* = 0.23) with each option;
    skipped for an engine without them."""
    known = {f.name for f in dataclasses.fields(RunParameters)}
    rates = {}
    grain_seconds = {}
    for name, options in OPTIONS.items():
        if not set(options) <= known:
            continue
        params = RunParameters.from_dict(
            dict(
                bed_model="regular",
                shields=0.23,
                group_max_time=args.duration,
                group_target_saltations=10**8,
                **options,
                **INTEGRATOR,
            )
        )
        runs = [simulate(params).group for _ in range(args.repeats)]
        rates[name] = max(g.tracker.n_grains * g.tracker.steps / g.wall_time for g in runs)
        merit = max(grain_seconds_per_second(g) for g in runs)
        grain_seconds[name] = merit
        print(
            f"option {name:18s}: {rates[name] / 1e6:6.2f} M particle-steps/s "
            f"({rates[name] / rates['none (the paper)']:.2f} of the paper's), "
            f"{merit:7.0f} grain-s per CPU-s",
            flush=True,
        )
    return rates, grain_seconds


def grain_seconds_per_second(group) -> float:
    """Simulated grain-seconds per CPU-second of a group stage: n_grains × simulated time / wall."""
    return group.tracker.n_grains * group.tracker.time / group.wall_time


def warm_start_seconds(repeats=3) -> float:
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            started = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "saltation.cli",
                    "run",
                    "--quiet",
                    "-o",
                    os.path.join(tmp, "a.nc"),
                    "--group-stage",
                    "false",
                    "--pilot-max-time",
                    "1",
                    "--pilot-saltations",
                    "5",
                    "--pilot-spinup-hops",
                    "2",
                    "--checkpoint-interval",
                    "0.05",
                ],
                check=True,
            )
            times.append(time.perf_counter() - started)
    return min(times)


def default_run() -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        subprocess.run(
            [
                sys.executable,
                "-m",
                "saltation.cli",
                "run",
                "--quiet",
                "--bed",
                "regular",
                "--shields",
                "0.23",
                "-o",
                os.path.join(tmp, "run.nc"),
            ],
            check=True,
        )
        wall = time.perf_counter() - started
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return dict(wall_seconds=wall, peak_memory_mb=peak_kib / 1024)


PARTS = ("free", "group", "scaling", "options", "startup", "default")
INTEGRATOR: dict = {}  # numerics.integrator of the measurements (empty: the engine's only one)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", help="also write the figures to this JSON file")
    parser.add_argument("--duration", type=float, default=2.0, help="simulated seconds per group-stage measurement")
    parser.add_argument("--repeats", type=int, default=3, help="repeats of each rate measurement (the best is kept)")
    parser.add_argument(
        "--integrator",
        default="fixed_rk4",
        help="numerics.integrator of the group-stage and option measurements (an engine without it: fixed_rk4)",
    )
    parser.add_argument(
        "--only",
        default=",".join(PARTS),
        help=f"comma-separated parts to run (of {','.join(PARTS)}); the default runs all",
    )
    args = parser.parse_args()
    only = set(args.only.split(","))
    if not only <= set(PARTS):
        parser.error(f"--only: unknown part(s) {sorted(only - set(PARTS))}; allowed: {','.join(PARTS)}")

    compile_kernels()
    global INTEGRATOR
    known = {f.name for f in dataclasses.fields(RunParameters)}
    INTEGRATOR = dict(integrator=args.integrator) if "integrator" in known else {}
    if args.integrator != "fixed_rk4" and not INTEGRATOR:
        parser.error("--integrator: this engine has only the fixed step")
    figures: dict = {"integrator": args.integrator}
    if "free" in only:
        figures["free_flight_particle_steps_per_s"] = best_of(args.repeats, free_flight_rate)
        rate = figures["free_flight_particle_steps_per_s"]
        print(f"free flight:                {rate / 1e6:8.2f} M particle-steps/s")
    if only & {"group", "scaling"}:
        group_and_scaling(args, only, figures)
    if "options" in only:
        figures["options_particle_steps_per_s"], figures["options_grain_seconds_per_cpu_second"] = option_costs(args)
    if "startup" in only:
        figures["warm_start_seconds"] = warm_start_seconds()
        print(f"warm start (whole 'saltation run' process, trivial run): {figures['warm_start_seconds']:.2f} s")
    if "default" in only:
        figures["default_run"] = default_run()
        print(
            f"default run (tau*=0.23, regular, pilot + group): {figures['default_run']['wall_seconds']:.1f} s wall, "
            f"peak memory {figures['default_run']['peak_memory_mb']:.0f} MB"
        )
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(figures, fh, indent=2, default=float)


def group_and_scaling(args, only, figures) -> None:
    # full group-stage run at τ* = 0.23 on the regular bed, the MPM number of grains on L = 200 d
    params = RunParameters(
        bed_model="regular", shields=0.23, group_max_time=args.duration, group_target_saltations=10**8, **INTEGRATOR
    )
    runs = [simulate(params) for _ in range(args.repeats)]
    result = max(runs, key=lambda r: grain_seconds_per_second(r.group))
    group = result.group
    rate = group.tracker.n_grains * group.tracker.steps / group.wall_time
    figures["group_stage_particle_steps_per_s"] = rate
    figures["group_stage_grains"] = group.tracker.n_grains
    figures["group_stage_grain_seconds_per_cpu_second"] = grain_seconds_per_second(group)
    print(
        f"group stage, tau*=0.23, regular, {group.tracker.n_grains} grains: {rate / 1e6:8.2f} M particle-steps/s "
        f"({group.tracker.counter('grain_collisions')} grain collisions, {group.tracker.counter('bed_contacts')} bed "
        f"contacts in {group.tracker.time:.1f} s simulated); "
        f"{figures['group_stage_grain_seconds_per_cpu_second']:.0f} grain-s per CPU-s"
    )
    hops = result.pilot.tracker.hop_records()
    salt = hops[(records.hop_stage(hops) == records.STAGE_PILOT) & saltation_mask(hops, params)]
    u_out, v_out = records.rebound_velocity(salt)
    pilot = dict(
        # what the placement of the grains reads: the pilot's statistics (an older engine: its tracker)
        placement=getattr(result.pilot, "statistics", result.pilot.tracker),
        grains_per_area=result.grains_per_area,
        u_out=u_out,
        v_out=v_out,
    )
    # the same group stage in CPU time (a shared machine's load does not enter): the figure
    cpu_runs = [group_rate(params, pilot, group.tracker.n_grains, args.duration)[1] for _ in range(args.repeats)]
    merit = max(r["grain_seconds_per_cpu_second"] for r in cpu_runs)
    figures["group_stage_grain_seconds_per_cpu_second_cpu_time"] = merit
    print(f"group stage in CPU time ({group.tracker.n_grains} grains, {args.duration} s): {merit:.0f} grain-s/CPU-s")
    if "scaling" not in only:
        return
    costs = {}
    for n in (100, 500, 2000):
        rate_n, info = best_of(args.repeats, lambda n=n: group_rate(params, pilot, n, args.duration))
        costs[n] = 1e9 / rate_n
        print(
            f"group stage N = {n:5d} (L = {info['domain_length_over_d']} d): {costs[n]:7.1f} ns per particle-step "
            f"({rate_n / 1e6:.2f} M/s, {info['grain_collisions']} grain collisions)"
        )
    figures["ns_per_particle_step"] = costs
    figures["cost_ratio_2000_vs_100"] = costs[2000] / costs[100]
    print(f"cost per particle-step, N = 2000 / N = 100: {figures['cost_ratio_2000_vs_100']:.2f}")


if __name__ == "__main__":
    main()
