"""Two-way coupling of the grains and the flow (docs/model.md §15): iterate flow → grains → F_p → flow,
with under-relaxation, and let a closure (closures.py) set the number of moving grains, until the
flow the grains ran in solves the momentum balance of their own drag and the closure balances.

Each iteration is a whole run (pilot and group stage) with the same seed, so that the iterates
differ by the flow and the grain count and not by the draw of random numbers (common random numbers
keep the iteration from wandering on noise). The first iteration is the paper's clear-water run with
the Meyer-Peter & Müller count; its statistics are the clear-water reference of the correction
ratios (the total effect of the mixed flow and its grain count). Two cheaper schemes were tried and
dropped: a warm start from the previous iteration's grains loses the common random numbers, and
reusing the clear-water pilot re-entrains grains with clear-water rebounds in the slower mixed flow;
both leave the iteration oscillating between a rattling and a saltating state.

When the closure changed the count, one more run in clear water with the final count and the same
seed gives the reference of the ratios at the same count, which isolate the flow's effect (docs/model.md
§15 gives both).
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass

import numpy as np

from .analysis.momentum_budget import momentum_budget
from .closures import CountSearch, closure_balance, imbalance
from .flow.mixed_flow import MixedFlowSolution, solve_mixed_flow_of_run
from .flow.profile import FlowProfile, clear_water_profile
from .impl import layout
from .simulation import SimulationResult, simulate

# the statistics whose mixed-flow / clear-water ratio the study reports (Fig. 12)
HISTORY_MEANS = {
    "mean_length": layout.H_LENGTH,
    "mean_height": layout.H_HEIGHT,
    "mean_u_in": layout.H_U_IN,
    "mean_v_in": layout.H_V_IN,
    "mean_u_out": layout.H_U_OUT,
    "mean_v_out": layout.H_V_OUT,
}


@dataclass
class CoupledResult:
    simulation: SimulationResult  # the run in the converged (last) flow
    solution: MixedFlowSolution  # the mixed-flow solution for that run's F_p
    flow: FlowProfile  # the flow the last run used
    history: list
    converged: bool
    wall_time: float
    mpm_grains: int  # the clear-water Meyer-Peter & Mueller count of the first iteration
    same_count_reference: dict | None = None  # means of a clear-water stage with the final count


def drag_of(result: SimulationResult):
    """F_p of the run's estimation window, each grain's drag spread over its height."""
    edges, _, spread = result.group.drag_profile(result.params)
    return edges, spread


def window_means(result: SimulationResult) -> dict:
    salt = result.group.window_saltations(result.params)
    return {key: float(salt[:, column].mean()) if len(salt) else float("nan") for key, column in HISTORY_MEANS.items()}


def iteration_record(iteration, result, flow, solution, balance, params) -> dict:
    ustar = params.friction_velocity
    budget = momentum_budget(result.group.statistics, params)
    return dict(
        iteration=iteration,
        change=float(np.max(np.abs(solution.profile.velocity - flow.velocity)) / ustar),
        bed_shear_fraction=solution.fluid_share_at_bed,
        fluid_bed_shear_fraction=solution.fluid_shear_at_bed / (params.fluid_density * ustar**2),
        min_fluid_shear=float(np.min(solution.fluid_shear)),
        saltations=len(result.group.window_saltations(params)),
        n_grains=result.n_grains,
        grains_per_area=result.grains_per_area,
        balance_ratio=balance["ratio"],
        pickup_rate=balance["pickup_rate"],
        deposition_rate=balance["deposition_rate"],
        fluid_bed_shields=balance["fluid_bed_shields"],
        grain_shear_fraction=budget["grain_shear_fraction"],
        particle_velocity_over_ustar=budget["particle_velocity_over_ustar"],
        transport_rate_over_mpm=budget["transport_rate_over_mpm"],
        wall_time=result.group.wall_time if iteration > 1 else result.wall_time,
        **window_means(result),
    )


def shortened(params):
    """The parameters of the iterations before the flow has settled: a fraction
    ``coupling_short_fraction`` of the group stage's target and time limit (``params`` itself at 1)."""
    fraction = params.coupling_short_fraction
    if fraction >= 1.0:
        return params
    return params.replace(
        group_target_saltations=max(1, math.ceil(fraction * params.group_target_saltations)),
        group_max_time=max(fraction * params.group_max_time, 5 * params.checkpoint_interval),
    )


def relaxed_flow(flow: FlowProfile, solution: FlowProfile, relaxation: float, params) -> FlowProfile:
    """The next iteration's flow: U and the fluid friction velocity (which scales the turbulence of
    the turbulence option) moved by ``relaxation`` from the last flow towards the solved one."""
    ustar = np.full_like(flow.y, params.friction_velocity)
    before = flow.fluid_friction_velocity if flow.fluid_friction_velocity is not None else ustar
    return FlowProfile(
        y=flow.y,
        velocity=(1 - relaxation) * flow.velocity + relaxation * solution.velocity,
        name="mixed_flow",
        fluid_friction_velocity=(1 - relaxation) * before + relaxation * solution.fluid_friction_velocity,
    )


# a closure may ask for up to this many times the clear-water Meyer-Peter & Mueller count
LARGEST_COUNT_FACTOR = 8
# The count moves by (wanted / found)^COUNT_STEP per iteration (the grains' drag is about proportional
# to their number); the step halves whenever the balance overshoots (closures.CountSearch).
COUNT_STEP = 1.0
# An iteration whose change grew over the last one's halves the relaxation (down to MIN_RELAXATION):
# the grains' response to the flow can overshoot (a rattling and a saltating state taking turns), and a
# smaller step damps the two-cycle.
STALL = 1.0
MIN_RELAXATION = 0.2
# Short iterations until the change is below SETTLED times the tolerance; then full-length ones.
SETTLED = 3.0


def run_coupled(params, progress=None) -> CoupledResult:
    started = wallclock.perf_counter()
    clear = clear_water_profile(params)
    flow = clear
    result = simulate(params, clear, progress)  # iteration 1: the paper's clear water, the MPM count
    mpm_grains = result.n_grains
    search = CountSearch(mpm_grains, COUNT_STEP, min(params.max_grains, LARGEST_COUNT_FACTOR * mpm_grains))
    history = []
    converged = False
    relaxation = params.coupling_relaxation
    short = shortened(params)
    settled = short is params  # short iterations until the flow has nearly settled, then full-length ones
    for iteration in range(1, params.coupling_max_iterations + 1):
        if iteration > 1:
            result = simulate(params if settled else short, flow, progress, n_grains=search.n)
        solution = solve_mixed_flow_of_run(params, result)  # with the fluid closure params.fluid_closure
        balance = closure_balance(params, result.group, solution)
        record = iteration_record(iteration, result, flow, solution, balance, params)
        record["count_bracketed"] = int(search.bracketed)
        record["relaxation"] = relaxation
        record["full_length"] = int(iteration == 1 or settled)
        history.append(record)
        # converged when the flow the grains ran in solves the momentum balance of their own drag and
        # the closure balances (or, where its balance jumps with the count, is bracketed to a grain)
        balanced = imbalance(balance["ratio"]) < params.coupling_balance_tolerance or search.bracketed
        if iteration > 1 and settled and record["change"] < params.coupling_tolerance and balanced:
            converged = True
            break
        if iteration > 1 and not settled and record["change"] < SETTLED * params.coupling_tolerance and balanced:
            settled = True  # the rest at full length: the statistics of the last iteration are the result's
        if len(history) > 2 and record["change"] > STALL * history[-2]["change"]:
            relaxation = max(MIN_RELAXATION, 0.5 * relaxation)  # no progress: the grains' response overshoots
        flow = relaxed_flow(flow, solution.profile, relaxation, params)
        if params.coupling_closure != "fixed_mpm" and not balanced:
            # a count that balances within the tolerance is kept, so that the flow can settle on it (the
            # grains' drag saturates as they crowd: a flat balance would otherwise let the count drift)
            search.update(
                balance["ratio"], settled=iteration > 1 and record["change"] < SETTLED * params.coupling_tolerance
            )
    reference = None
    if result.n_grains != mpm_grains:
        reference = window_means(simulate(params, clear, progress, n_grains=result.n_grains))
    return CoupledResult(
        result, solution, flow, history, converged, wallclock.perf_counter() - started, mpm_grains, reference
    )
