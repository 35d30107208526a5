"""Time-step convergence study (docs/model.md §5, docs/performance.md; issue #2).

For the regular bed at τ* = 0.1 and 0.5, runs the pilot and group stages at a ladder of time steps
and compares each dt with dt/2: the mean saltation length and height must change by less than 1 %,
or, where the statistical noise is larger, by less than two combined standard errors with at least
30 000 saltations per run (single-grain paths over a stored bed are chaotic, so only statistics can
be compared); the existence density must change by less than 0.01 in L1 norm.

    python scripts/timestep_convergence.py                 # the table of docs/performance.md
    python scripts/timestep_convergence.py --markdown out.md
    python scripts/timestep_convergence.py --options all --ladder 1.2e-4 --shields 0.06 0.5   # options on
    python scripts/timestep_convergence.py --adaptive --bed regular irregular temporarily_set \
        --options paper extended --shields 0.06 0.23 0.5 --saltations 20000   # the adaptive step

``--adaptive`` compares the adaptive integrator (numerics.integrator: adaptive, its defaults) with
the fixed-step reference at dt/4 instead: the mean length, height and impact velocities (u_in,
v_in) within 1 % or two combined standard errors, the existence density within 0.01 in L1, and
the CPU time of each run.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from saltation import RunParameters, simulate  # noqa: E402
from saltation.analysis.windows import batch_means_standard_error  # noqa: E402
from saltation.impl import records  # noqa: E402
from saltation.measurements import hop_takeoff_times  # noqa: E402
from saltation.parameters import ParameterError  # noqa: E402

LADDER = (2.0e-4, 1.5e-4, 1.0e-4)
# the options beyond the paper (docs/beyond_the_paper.md) the runs may switch on
OPTIONS = {
    "paper": {},
    "turbulence": dict(turbulence="eddy_interaction"),
    "lift": dict(lift_coefficient=0.2),
    "wet_restitution": dict(wet_restitution_coefficient=35.0),
    "extended": dict(turbulence="eddy_interaction", lift_coefficient=0.2),
    "all": dict(turbulence="eddy_interaction", lift_coefficient=0.2, wet_restitution_coefficient=35.0),
}


def group_statistics(params):
    started = time.perf_counter()
    cpu_started = time.process_time()
    result = simulate(params)
    cpu = time.process_time() - cpu_started
    group = result.group
    salt = group.measurements(params).saltations  # the estimation window (analysis/windows.py)
    takeoff = hop_takeoff_times(salt)
    length = records.hop_length(salt)
    height = records.hop_height(salt)
    u_in, v_in = records.impact_velocity(salt)
    return dict(
        u_in=u_in.mean(),
        u_in_se=batch_means_standard_error(u_in, takeoff),
        v_in=v_in.mean(),
        v_in_se=batch_means_standard_error(v_in, takeoff),
        cpu=cpu,
        dt=params.dt,
        saltations=len(salt),
        grains=group.tracker.n_grains,
        length=length.mean(),
        length_se=batch_means_standard_error(length, takeoff),
        height=height.mean(),
        height_se=batch_means_standard_error(height, takeoff),
        density=group.statistics.existence_density(),
        bin=np.diff(group.statistics.height_edges),
        wall=time.perf_counter() - started,
    )


def compare(coarse, fine, keys=("length", "height"), min_saltations=30_000):
    out = {}
    for key in keys:
        diff = coarse[key] - fine[key]
        se = np.hypot(coarse[f"{key}_se"], fine[f"{key}_se"])
        out[f"{key}_rel"] = diff / fine[key]
        out[f"{key}_z"] = diff / se
        out[f"{key}_ok"] = abs(diff / fine[key]) < 0.01 or (
            abs(diff) < 2 * se and min(coarse["saltations"], fine["saltations"]) >= min_saltations
        )
    out["density_l1"] = float(np.sum(np.abs(coarse["density"] - fine["density"]) * fine["bin"]))
    out["density_ok"] = out["density_l1"] < 0.01
    out["ok"] = all(out[f"{key}_ok"] for key in keys) and out["density_ok"]
    return out


ADAPTIVE_KEYS = ("length", "height", "u_in", "v_in")
ADAPTIVE_REFERENCE_DT = (1.5e-4, 1.2e-4, 1.0e-4)  # the fixed step of the comparison, its dt/4 the reference


def adaptive_table(args) -> list[str]:
    """The adaptive integrator against the fixed step at dt/4, for every bed, option set and τ*."""
    lines = [
        "| bed | options | τ* | dt [s] | saltations (adaptive, dt/4) | Δ length | Δ height | Δ u_in | Δ v_in "
        "| L1 Δ density | the fixed dt against dt/4: Δ length, Δ height, L1 Δ density | CPU s (adaptive, dt, dt/4) "
        "| meets the criterion |"
        + (" L1 noise floor (dt/4, seed + 1 against seed) | density within the floor |" if args.noise_floor else ""),
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|" + ("---|---|" if args.noise_floor else ""),
    ]
    for bed in args.bed:
        for options in args.options:
            for shields in args.shields:
                base = None
                for dt in ADAPTIVE_REFERENCE_DT:  # the first valid here (1.2e-4 s: the options at tau* 0.5)
                    try:
                        base = RunParameters.from_dict(
                            dict(
                                bed_model=bed,
                                shields=shields,
                                **OPTIONS[options],
                                seed=args.seed,
                                group_target_saltations=args.saltations,
                                group_max_time=3600.0,
                                max_particle_steps=1e13,
                                dt=dt,
                            )
                        )
                        break
                    except ParameterError:
                        continue
                adaptive = group_statistics(base.replace(integrator="adaptive"))
                fixed = group_statistics(base)
                reference = group_statistics(base.replace(dt=dt / 4))
                # with fewer saltations than the fixed-step study's 30 000 the 2-SE rule is taken as is
                c = compare(adaptive, reference, ADAPTIVE_KEYS, min_saltations=0)
                cells = " | ".join(f"{c[f'{k}_rel']:+.2%} ({c[f'{k}_z']:+.1f} SE)" for k in ADAPTIVE_KEYS)
                # the paper's own step against the same reference: the scale of what dt and the noise give
                f = compare(fixed, reference, ADAPTIVE_KEYS, min_saltations=0)
                cells += (
                    f" | {c['density_l1']:.4f} | {f['length_rel']:+.2%}, {f['height_rel']:+.2%}, {f['density_l1']:.4f}"
                )
                counts = f"{adaptive['saltations']}, {reference['saltations']}"
                lines.append(
                    f"| {bed} | {options} | {shields} | {dt:.3g} | {counts} | {cells} | "
                    f"{adaptive['cpu']:.1f}, {fixed['cpu']:.1f}, {reference['cpu']:.1f} | "
                    f"{'yes' if c['ok'] else 'no'} |"
                )
                if args.noise_floor:
                    # a chaotic path: two seeds of the reference differ by the density's sampling noise,
                    # the smallest L1 difference any integrator could show with this many saltations
                    other = group_statistics(base.replace(dt=dt / 4, seed=args.seed + 1))
                    floor = compare(other, reference, ADAPTIVE_KEYS, min_saltations=0)["density_l1"]
                    within = c["density_l1"] < max(0.01, floor)
                    lines[-1] += f" {floor:.4f} | {'yes' if within else 'no'} |"
                print(lines[-1], flush=True)
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--shields", type=float, nargs="+", default=[0.1, 0.5])
    parser.add_argument(
        "--saltations",
        type=int,
        default=200_000,
        help="group-stage saltations per run (the existence density needs many for its L1 noise to fall below 0.01)",
    )
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--bed", nargs="+", default=["regular"], help="bed model(s)")
    parser.add_argument(
        "--options", choices=list(OPTIONS), nargs="+", default=["paper"], help="options beyond the paper on"
    )
    parser.add_argument(
        "--adaptive", action="store_true", help="the adaptive integrator against the fixed step at dt/4 instead"
    )
    parser.add_argument("--ladder", type=float, nargs="+", default=list(LADDER), help="dt, each against dt/2")
    parser.add_argument(
        "--noise-floor",
        action="store_true",
        help="with --adaptive: also run the reference with the next seed (the L1 noise floor of the density)",
    )
    parser.add_argument("--markdown", help="write the table to this file too")
    args = parser.parse_args()
    if args.adaptive:
        lines = adaptive_table(args)
        print("\n".join(lines))
        if args.markdown:
            with open(args.markdown, "w") as fh:
                fh.write("\n".join(lines) + "\n")
        return
    if len(args.bed) > 1 or len(args.options) > 1:
        parser.error("the dt ladder takes one --bed and one --options (several only with --adaptive)")
    args.bed, args.options = args.bed[0], args.options[0]

    lines = [
        f"{args.bed} bed, options: {args.options}",
        "",
        "| τ* | dt [s] | dt/2 [s] | saltations (dt, dt/2) | Δ length | Δ height | L1 Δ density | meets the criterion |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for shields in args.shields:
        runs = {}
        base = RunParameters(
            bed_model=args.bed,
            shields=shields,
            **OPTIONS[args.options],
            seed=args.seed,
            group_target_saltations=args.saltations,
            group_max_time=3600.0,  # a cap only: the group stage stops at its target saltations
            max_particle_steps=1e13,  # the up-front estimate takes the cap at face value
        )
        ladder = []
        for dt in args.ladder:
            try:
                base.replace(dt=dt)
                ladder.append(dt)
            except Exception:
                continue  # larger than the validated limit at this Shields number
        for dt in ladder:
            for step in (dt, dt / 2):
                if step not in runs:
                    runs[step] = group_statistics(base.replace(dt=step))
                    r = runs[step]
                    print(
                        f"tau*={shields} dt={step:.3g}: {r['saltations']} saltations, {r['grains']} grains, "
                        f"length {r['length'] / 0.005:.3f} d ± {r['length_se'] / 0.005:.3f}, "
                        f"height {r['height'] / 0.005:.4f} d "
                        f"± {r['height_se'] / 0.005:.4f} ({r['wall']:.0f} s)",
                        flush=True,
                    )
            c = compare(runs[dt], runs[dt / 2])
            lines.append(
                f"| {shields} | {dt:.3g} | {dt / 2:.3g} | {runs[dt]['saltations']}, {runs[dt / 2]['saltations']} | "
                f"{c['length_rel']:+.2%} ({c['length_z']:+.1f} SE) | "
                f"{c['height_rel']:+.2%} ({c['height_z']:+.1f} SE) | "
                f"{c['density_l1']:.4f} | {'yes' if c['ok'] else 'no'} |"
            )
            print(lines[-1], flush=True)
        finest = min(ladder) / 2
        other = group_statistics(base.replace(dt=finest, seed=args.seed + 1))
        c = compare(other, runs[finest])
        lines.append(
            f"| {shields} | {finest:.3g} (seed {args.seed + 1}) | {finest:.3g} (seed {args.seed}) | "
            f"{other['saltations']}, {runs[finest]['saltations']} | {c['length_rel']:+.2%} ({c['length_z']:+.1f} SE) | "
            f"{c['height_rel']:+.2%} ({c['height_z']:+.1f} SE) | {c['density_l1']:.4f} | noise floor |"
        )
        print(lines[-1], flush=True)
    print("\n".join(lines))
    if args.markdown:
        with open(args.markdown, "w") as fh:
            fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
