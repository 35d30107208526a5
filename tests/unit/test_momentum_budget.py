"""Where the moving grains' streamwise momentum goes (analysis/momentum_budget.py): the budget of a
stage's window closes, grain collisions conserve momentum, and the bed's share is what the contacts'
velocity changes imply."""

import numpy as np
import pytest
from support import D, quick_params, tracker_for

from saltation.analysis.momentum_budget import MOMENTUM_SINKS, grain_momentum_budget
from saltation.impl import layout, records
from saltation.simulation import simulate


def gained_and_spent(budget):
    gained = budget["momentum_drag"] + budget["momentum_gravity"] + budget["momentum_entrainment_flux"]
    spent = sum(budget[name] for name in MOMENTUM_SINKS)
    return gained, spent


@pytest.fixture(scope="module")
def low_shields_runs():
    # small runs with depositions and re-entrainments (tau* = 0.06), with both integrators
    return {
        integrator: simulate(quick_params(bed_model="regular", shields=0.06, seed=3, integrator=integrator))
        for integrator in ("adaptive", "fixed_rk4")
    }


def test_the_budget_closes_to_round_off_with_the_adaptive_step(low_shields_runs):
    # arrange
    result = low_shields_runs["adaptive"]
    # act
    budget = grain_momentum_budget(result.group.statistics, result.params)
    # assert: drag + gravity + entrainment = bed losses + collisions + deposition + storage
    gained, spent = gained_and_spent(budget)
    assert records.depositions(result.group.statistics.counters) > 0  # the run deposits and re-entrains
    assert budget["momentum_deposition_flux"] > 0 and budget["momentum_entrainment_flux"] > 0
    assert spent == pytest.approx(gained, rel=1e-10)
    assert abs(budget["momentum_budget_residual"]) < 1e-10 * budget["momentum_drag"]


def test_the_budget_closes_to_the_fixed_steps_drag_sampling(low_shields_runs):
    # arrange: the fixed step's drag statistic samples the drag at each step's end (the PSI-cell
    # source term); the grains' velocities follow RK4 along the path
    result = low_shields_runs["fixed_rk4"]
    # act
    budget = grain_momentum_budget(result.group.statistics, result.params)
    # assert: closes to the sampling's error, well under a per cent of the drag
    gained, spent = gained_and_spent(budget)
    assert records.depositions(result.group.statistics.counters) > 0
    assert spent == pytest.approx(gained, rel=1e-3)
    assert budget["momentum_bed_impact_loss"] > 0 and budget["momentum_bed_rolling_loss"] > 0


def test_grain_collisions_neither_make_nor_lose_momentum():
    # arrange: a crowded run at tau* = 0.5 on the irregular bed, with many grain collisions
    result = simulate(quick_params(bed_model="irregular", shields=0.5, seed=3, integrator="adaptive"))
    statistics = result.group.statistics
    # act
    budget = grain_momentum_budget(statistics, result.params)
    # assert: equal grains exchange momentum in pairs: zero in sum, to round-off of the drag
    assert records.counter(statistics.counters, "grain_collisions") > 0
    assert statistics.momentum_sums()["grain_collision_in"] != 0.0
    assert abs(budget["momentum_grain_collision_loss"]) < 1e-10 * budget["momentum_drag"]
    assert abs(budget["momentum_budget_residual"]) < 1e-10 * budget["momentum_drag"]


def test_a_grain_bouncing_in_still_water_loses_at_the_bed_what_its_impacts_change():
    # arrange: one grain thrown along a lively regular bed in still water, counted as in a hop from
    # the start so that every landing is recorded (a hop's u_in; the next hop's u_out is the rebound)
    x0, y0, u0, v0 = 3.3 * D, 2.0 * D, 0.4, 0.2
    tracker = tracker_for("regular", [[x0, y0, u0, v0]], bed_restitution_tangential=0.95, bed_restitution_normal=0.9)
    state = tracker.state
    state[0, layout.HAS_TAKEOFF] = 1.0
    state[0, layout.TAKEOFF_X] = x0
    state[0, layout.TAKEOFF_Y] = y0
    state[0, layout.TAKEOFF_U] = u0
    state[0, layout.TAKEOFF_V] = v0
    start = tracker.snapshot()
    # act
    tracker.run(tracker.steps_for(0.6), layout.STAGE_PILOT)
    window = tracker.snapshot() - start
    hops = tracker.hop_records()
    # assert: every contact a recorded landing, no deposition (the arrangement holds)
    contacts = int(records.counter(window.counters, "bed_contacts"))
    assert contacts > 5 and contacts == len(hops) and records.depositions(window.counters) == 0
    # the velocities into and out of the bed are those of the landings and rebounds
    m = window.momentum_sums()
    into = m["bed_impact_in"] + m["bed_rolling_in"]
    out_of = m["bed_impact_out"] + m["bed_rolling_out"]
    u_in, _ = records.impact_velocity(hops)
    rebounds = np.append(records.rebound_velocity(hops[1:])[0], state[0, layout.TAKEOFF_U])
    assert into == pytest.approx(u_in.sum(), rel=1e-12)
    assert out_of == pytest.approx(rebounds.sum(), rel=1e-12)
    # and the budget's bed loss is the grain's momentum times the sum of those changes
    params = tracker.params
    mass = (params.specific_gravity + params.added_mass_coefficient) * params.fluid_density
    mass *= params.shape_factor_3d * D**3
    per_area_time = 1.0 / (window.duration * params.domain_length * params.slice_width)
    budget = grain_momentum_budget(window, params)
    lost = budget["momentum_bed_impact_loss"] + budget["momentum_bed_rolling_loss"]
    implied = mass * np.sum(u_in - rebounds) * per_area_time
    assert lost == pytest.approx(implied, rel=1e-9)
    # in still water the drag brakes the grain: all of its losses and its slowing are accounted for
    assert budget["momentum_drag"] < 0
    assert budget["momentum_grain_collision_loss"] == 0.0
    assert budget["momentum_bed_impact_loss"] > 0 and budget["momentum_bed_rolling_loss"] > 0
    assert abs(budget["momentum_budget_residual"]) < 1e-3 * abs(budget["momentum_drag"])
