"""Does a mean depend on how long the run was? Runs that stop at 6000 group-stage saltations (as the
coupled iterations do) against runs of 60 000, a few seeds each, at three (bed, Shields) points:
the estimation window of analysis/windows.py against the count of every group-stage saltation
from t = 0 to the stop (the estimator before the window).

    python scripts/window_bias.py                  # about ten minutes on one core
    python scripts/window_bias.py --seeds 4 --json window_bias.json
    python scripts/window_bias.py --short 2000 5     # the coupled iterations' length (mixed_flow.numerics)

Agreement means within 2 combined seed-to-seed standard errors or 1 % (docs/statistics.md).
"""

from __future__ import annotations

import argparse
import json
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from saltation import RunParameters, simulate  # noqa: E402
from saltation.impl import records  # noqa: E402
from saltation.measurements import saltation_mask  # noqa: E402

POINTS = [("regular", 0.5), ("irregular", 0.23), ("temporarily_set", 0.1)]
LENGTHS = {
    "short": dict(group_target_saltations=6000, group_max_time=120.0),
    "long": dict(group_target_saltations=60000, group_max_time=600.0),
}


def run_means(bed, shields, seed, numerics):
    params = RunParameters.from_dict(dict(bed_model=bed, shields=shields, seed=seed, **numerics))
    group = simulate(params).group
    window = group.measurements(params).saltations
    every = group.tracker.hop_records()
    every = every[saltation_mask(every, params)]
    d = params.grain_diameter
    return {
        "window": (records.hop_length(window).mean() / d, records.hop_height(window).mean() / d, len(window)),
        "from_zero": (records.hop_length(every).mean() / d, records.hop_height(every).mean() / d, len(every)),
        "window_start": group.window_start,
        "window_end": group.window_end,
        "censored": group.censored_hops,
    }


def mean_se(values):
    values = np.asarray(values, dtype=float)
    return values.mean(), values.std(ddof=1) / np.sqrt(len(values))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--json", help="also write the table to this JSON file")
    parser.add_argument(
        "--short",
        nargs=2,
        type=float,
        metavar=("SALTATIONS", "MAX_TIME"),
        default=(6000, 120.0),
        help="target saltations and time limit [s] of the short runs",
    )
    args = parser.parse_args()
    LENGTHS["short"] = dict(group_target_saltations=int(args.short[0]), group_max_time=float(args.short[1]))
    rows = []
    print(
        f"| bed, tau* | estimator | quantity | {int(args.short[0])} saltations or {args.short[1]:g} s | "
        "60 000 saltations | difference | agree |"
    )
    print("|---|---|---|---|---|---|---|")
    for bed, shields in POINTS:
        runs = {
            name: [run_means(bed, shields, seed, numerics) for seed in range(1, args.seeds + 1)]
            for name, numerics in LENGTHS.items()
        }
        for estimator in ("window", "from_zero"):
            for k, quantity in enumerate(("length", "height")):
                (ms, ss), (ml, sl) = (mean_se([r[estimator][k] for r in runs[n]]) for n in ("short", "long"))
                diff = ms - ml
                z = diff / np.hypot(ss, sl)
                agree = abs(z) <= 2 or abs(diff / ml) <= 0.01
                rows.append(
                    dict(
                        bed=bed,
                        shields=shields,
                        estimator=estimator,
                        quantity=quantity,
                        short=ms,
                        short_se=ss,
                        long=ml,
                        long_se=sl,
                        relative_difference=diff / ml,
                        z=z,
                        agree=agree,
                    )
                )
                print(
                    f"| {bed}, {shields:g} | {estimator} | {quantity} [d] | {ms:.3f} ± {ss:.3f} | "
                    f"{ml:.3f} ± {sl:.3f} | "
                    f"{diff / ml:+.2%} ({z:+.1f} SE) | {'yes' if agree else 'NO'} |",
                    flush=True,
                )
        starts = [r["window_start"] for n in runs for r in runs[n]]
        censored = sum(r["censored"] for n in runs for r in runs[n])
        print(f"|   | burn-in {min(starts):.1f}-{max(starts):.1f} s, censored hops {censored} | | | | | |", flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=2, default=float)


if __name__ == "__main__":
    main()
