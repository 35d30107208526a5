"""The fluid-stress closures of the mixed flow side by side (docs/mixed_flow.md, "Fluid closures compared"):
the same coupled runs with each ``fluid_closure``, with the paper's physics and with turbulence and lift,
on every bed and Shields number, with the study's coupled numerics (config.yaml: the physics, bed-model
and numerics sections, ``mixed_flow`` and its ``numerics`` overrides; grain count by the configured
``coupling_closure``).

    python scripts/compare_fluid_closures.py --json fluid_closures.json   # ~10 min on one core

Per (closure, options, bed, tau*): the coupled grain velocity u_p/u* and its ratio to Fernandez Luque &
van Beek (1976), u_p = 11.5 (u* - 0.7 u*c); the coupled q* = q / sqrt(R g d^3) and its ratio to Wong &
Parker (2006), q* = 3.97 (tau* - 0.0495)^1.5; U / U_clear 1 d and 2 d above the bed datum; R_L (the
coupled over the clear-water mean saltation length); U over the closure's own flow over the same bed
without moving grains (what the grains do, apart from what the bed's top layer does); whether the
coupling converged; and, for the grain-aware closures, the drag on the bed's grains and the largest
error of tau_f + tau_p = rho u*^2 (1 - y/h).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from saltation import RunParameters  # noqa: E402
from saltation.analysis.solid_fraction import bed_top_layer_centres  # noqa: E402
from saltation.coupling import run_coupled  # noqa: E402
from saltation.flow.fluid_closures import solve_grain_aware_mixed_flow  # noqa: E402
from saltation.flow.profile import clear_water_profile  # noqa: E402
from saltation.parameters import FLUID_CLOSURES  # noqa: E402
from saltation.physics.transport_rate import meyer_peter_muller  # noqa: E402
from saltation.study_config import coupled_engine_values, study_engine_values  # noqa: E402

CONFIG = Path(__file__).resolve().parents[1] / "config.yaml"
# dt: the turbulent fluctuations need a shorter first step (the check of RunParameters at tau* = 0.5)
OPTIONS = {"paper": {}, "turb+lift": dict(turbulence="eddy_interaction", lift_coefficient=0.2, dt=1.2e-4)}


def fernandez_luque_van_beek(shields, critical_shields) -> float:
    """u_p / u* = 11.5 (1 - 0.7 u*c / u*) (Fernandez Luque & van Beek 1976)."""
    return 11.5 * (1 - 0.7 * math.sqrt(critical_shields / shields))


def wong_parker(shields) -> float:
    """q* = 3.97 (tau* - 0.0495)^1.5 (Wong & Parker 2006, their correction of Meyer-Peter & Mueller)."""
    return 3.97 * max(shields - 0.0495, 0.0) ** 1.5


def study_parameters(config, bed, shields, seed, fluid_closure, options) -> RunParameters:
    values = study_engine_values(config, bed)  # as the study flattens it (saltation/study_config.py)
    values.update(coupled_engine_values(config))
    values.update(OPTIONS[options])
    values.update(bed_model=bed, shields=shields, seed=seed, mixed_flow=True, fluid_closure=fluid_closure)
    return RunParameters.from_dict(values)


def one_run(config, bed, shields, seed, fluid_closure, options) -> dict:
    params = study_parameters(config, bed, shields, seed, fluid_closure, options)
    started = time.perf_counter()
    coupled = run_coupled(params)
    first, last = coupled.history[0], coupled.history[-1]
    d = params.grain_diameter
    clear = clear_water_profile(params)
    ratio = {
        k: float(np.interp(k * d, coupled.flow.y, coupled.flow.velocity) / np.interp(k * d, clear.y, clear.velocity))
        for k in (1, 2)
    }
    # the closure's own flow over the same bed without moving grains: what the bed's top layer does alone
    grain_free = clear
    if fluid_closure != "prandtl_wall":
        edges = np.arange(2) * d
        centres = bed_top_layer_centres(coupled.simulation.bed, params)
        grain_free = solve_grain_aware_mixed_flow(
            params, edges, np.zeros(1), edges, np.zeros(1), centres, fluid_closure
        ).profile
    own = {
        k: float(
            np.interp(k * d, coupled.flow.y, coupled.flow.velocity)
            / np.interp(k * d, grain_free.y, grain_free.velocity)
        )
        for k in (1, 2)
    }
    bed_alone = {
        k: float(np.interp(k * d, grain_free.y, grain_free.velocity) / np.interp(k * d, clear.y, clear.velocity))
        for k in (1, 2)
    }
    q_star = last["transport_rate_over_mpm"] * meyer_peter_muller(params.shields, params.critical_shields)
    u_p = last["particle_velocity_over_ustar"]
    flvb = fernandez_luque_van_beek(params.shields, params.critical_shields)
    sol = coupled.solution
    rho_u2 = params.fluid_density * params.friction_velocity**2
    return dict(
        fluid_closure=fluid_closure,
        options=options,
        bed=bed,
        shields=shields,
        seed=seed,
        converged=bool(coupled.converged),
        iterations=len(coupled.history),
        particle_velocity_over_ustar=u_p,
        flvb=flvb,
        up_over_flvb=u_p / flvb,
        q_star=q_star,
        wong_parker=wong_parker(shields),
        q_over_wong_parker=q_star / wong_parker(shields),
        velocity_ratio_1d=ratio[1],
        velocity_ratio_2d=ratio[2],
        velocity_over_grain_free_1d=own[1],
        velocity_over_grain_free_2d=own[2],
        grain_free_over_clear_1d=bed_alone[1],
        grain_free_over_clear_2d=bed_alone[2],
        ratio_length=last["mean_length"] / first["mean_length"],
        count_over_mpm=last["n_grains"] / coupled.mpm_grains,
        grain_shear_fraction=last["grain_shear_fraction"],
        fluid_bed_shear_fraction=last["fluid_bed_shear_fraction"],
        bed_grain_shear_fraction=sol.bed_grain_shear / rho_u2,
        stress_balance_error=sol.stress_balance_error,
        min_fluid_shear=float(np.min(sol.fluid_shear)),
        final_change=last["change"],
        wall_time=time.perf_counter() - started,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--closures", nargs="+", default=list(FLUID_CLOSURES), choices=FLUID_CLOSURES)
    parser.add_argument("--options", nargs="+", default=list(OPTIONS), choices=list(OPTIONS))
    parser.add_argument("--beds", nargs="+", default=["temporarily_set", "regular", "irregular"])
    parser.add_argument("--shields", nargs="+", type=float, default=[0.06, 0.15, 0.5])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--json", help="write every run's row to this file")
    args = parser.parse_args()
    config = yaml.safe_load(CONFIG.read_text())
    print(
        "| fluid closure | options | bed | tau* | conv. (it.) | u_p/u* (FLvB) | u_p/FLvB | q* (W&P) | q*/W&P "
        "| U/U_clear 1 d, 2 d | U/U_grain-free 1 d, 2 d | R_L | N/N_MPM | grains, bed / rho u*^2 | stress error | s |"
    )
    print("|---" * 16 + "|")
    rows = []
    for closure in args.closures:
        for options in args.options:
            for bed in args.beds:
                for shields in args.shields:
                    r = one_run(config, bed, shields, args.seed, closure, options)
                    rows.append(r)
                    print(
                        f"| {closure} | {options} | {bed} | {shields:g} | {'yes' if r['converged'] else 'no'} "
                        f"({r['iterations']}) | {r['particle_velocity_over_ustar']:.2f} ({r['flvb']:.2f}) | "
                        f"{r['up_over_flvb']:.2f} | {r['q_star']:.3f} ({r['wong_parker']:.3f}) | "
                        f"{r['q_over_wong_parker']:.2f} | {r['velocity_ratio_1d']:.2f}, {r['velocity_ratio_2d']:.2f} | "
                        f"{r['velocity_over_grain_free_1d']:.2f}, {r['velocity_over_grain_free_2d']:.2f} | "
                        f"{r['ratio_length']:.2f} | {r['count_over_mpm']:.2f} | {r['grain_shear_fraction']:.2f}, "
                        f"{r['bed_grain_shear_fraction']:.2f} | {r['stress_balance_error']:.1e} | "
                        f"{r['wall_time']:.0f} |",
                        flush=True,
                    )
                    if args.json:
                        Path(args.json).write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
