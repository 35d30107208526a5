"""The procedure of docs/model.md §11: placement, the rebound sample, trapping, convergence."""

import numpy as np
import pytest
from support import DT, D, move, quick_params, tracker_for

from saltation.beds import build_bed
from saltation.impl import layout, records
from saltation.parameters import RunParameters
from saltation.simulation import PLACEMENT_TRIES, has_converged, initial_group_state, simulate


@pytest.fixture(scope="module")
def run():
    return simulate(quick_params(bed_model="irregular", shields=0.3, seed=5, group_max_time=1.0))


def test_group_grains_start_clear_of_the_bed_and_of_each_other(run):
    params = run.params
    rng = np.random.default_rng(3)
    state = initial_group_state(params, run.bed, run.pilot.statistics, 40, rng)
    d = params.grain_diameter
    assert np.all(state[:, 1] > run.bed.surface_height(state[:, 0]))
    dx = state[:, None, 0] - state[None, :, 0]
    dx -= params.domain_length * np.floor(dx / params.domain_length + 0.5)
    gap = np.hypot(dx, state[:, None, 1] - state[None, :, 1]) + np.eye(40) * 1e9
    assert gap.min() >= d


def test_group_stage_launches_from_the_pilots_saltation_rebounds(run):
    # the pilot's saltations that took off after its spin-up (its estimation window)
    hops = run.pilot.tracker.hop_records()
    pilot = hops[
        (records.hop_stage(hops) == records.STAGE_PILOT)
        & (records.landing_time(hops) - records.hop_duration(hops) >= run.pilot.spinup_time)
    ]
    saltations = pilot[records.hop_height(pilot) >= 0.1 * run.params.grain_diameter]
    group = run.group.tracker
    assert group.world.launch.n == len(saltations)
    np.testing.assert_array_equal(group.world.launch.v, records.rebound_velocity(saltations)[1])


def test_the_irregular_bed_is_measured_from_its_mean_height(rng):
    bed = build_bed(RunParameters(bed_model="irregular"), rng)
    assert abs(bed.grains_y.mean()) < 1e-15


def test_a_grain_is_deposited_at_its_fiftieth_contact_without_a_saltation():

    tracker = tracker_for("regular", [[0.0, 0.0, 0.0, 0.0]])
    tracker.state[0, layout.CONTACTS_SINCE_SALTATION] = 48
    move(tracker, 0, (10 * D, D + 0.5 * DT), (10 * D, D - 0.5 * DT), (0.0, -1.0), (0.0, -1.0))
    assert tracker.counter("depositions") == 0  # the 49th contact
    tracker.state[0, layout.Y_MAX] = tracker.state[0, layout.TAKEOFF_Y]  # a micro-hop: no saltation
    move(tracker, 0, (12 * D, D + 0.5 * DT), (12 * D, D - 0.5 * DT), (0.0, -1.0), (0.0, -1.0))
    assert tracker.counter("deposited_by_contacts") == 1  # the 50th


def test_a_saltation_resets_the_contact_count():

    tracker = tracker_for("regular", [[0.0, 0.0, 0.0, 0.0]])
    move(tracker, 0, (10 * D, D + 0.5 * DT), (10 * D, D - 0.5 * DT), (0.0, -1.0), (0.0, -1.0))
    tracker.state[0, layout.CONTACTS_SINCE_SALTATION] = 48
    tracker.state[0, layout.Y_MAX] = 2 * D  # a hop of height d ≥ 0.1 d
    move(tracker, 0, (12 * D, D + 0.5 * DT), (12 * D, D - 0.5 * DT), (0.0, -1.0), (0.0, -1.0), t0=0.01)
    assert tracker.state[0, layout.CONTACTS_SINCE_SALTATION] == 1
    assert tracker.counter("depositions") == 0


def trace(*means, saltations=10**6):
    return [dict(saltations=saltations, mean_length=m, mean_height=m) for m in means]


def test_convergence_needs_the_target_and_steady_means_over_the_last_checkpoints():
    params = RunParameters(convergence_tolerance=0.01, convergence_checkpoints=3, group_target_saltations=1000)
    assert has_converged(trace(1.0, 1.001, 1.002, 1.003), params)
    assert not has_converged(trace(1.0, 1.001, 1.05, 1.051), params)  # a jump inside the window
    assert not has_converged(trace(1.0, 1.001, 1.002), params)  # too few checkpoints
    assert not has_converged(trace(1.0, 1.0, 1.0, 1.0, saltations=999), params)  # too few saltations


def place_one_by_one(params, bed, pilot, n_grains, rng):
    """The placement of initial_group_state written as plainly as possible: one candidate at a time."""
    d, L = params.grain_diameter, params.domain_length
    edges = pilot.height_edges
    density = pilot.existence_density() * np.diff(edges)
    mean_u = np.nan_to_num(pilot.mean_velocity_by_height(), nan=0.0)
    placed = np.zeros((n_grains, 4))
    for k in range(n_grains):
        for attempt in range(2 * PLACEMENT_TRIES):
            x = rng.uniform(0, L)
            if attempt < PLACEMENT_TRIES:
                b = rng.choice(density.size, p=density / density.sum())
            else:
                b = rng.integers(0, density.size)
            y = rng.uniform(edges[b], edges[b + 1])
            if y < float(bed.surface_height(np.array([x]))[0]) + 1e-3 * d:
                continue
            dx = placed[:k, 0] - x
            dx -= L * np.floor(dx / L + 0.5)
            if np.any(dx * dx + (placed[:k, 1] - y) ** 2 < d * d):
                continue
            placed[k] = (x, y, mean_u[min(b, mean_u.size - 1)], 0.0)
            break
    return placed


@pytest.mark.parametrize("bed_model, n_grains", [("regular", 30), ("irregular", 30), ("irregular", 120)])
def test_the_batched_placement_places_exactly_as_one_candidate_at_a_time(run, bed_model, n_grains):
    # arrange: the pilot of a run, two equal generators and a count that rejects many candidates; at
    # 120 grains on 40 d the pilot's layer fills and the last grains go anywhere in its bins
    params = quick_params(bed_model=bed_model, shields=0.3, domain_length_over_d=40)
    bed = build_bed(params, np.random.default_rng(3))
    pilot = run.pilot.statistics
    batched_rng, plain_rng = np.random.default_rng(7), np.random.default_rng(7)
    # act
    batched = initial_group_state(params, bed, pilot, n_grains, batched_rng)
    plain = place_one_by_one(params, bed, pilot, n_grains, plain_rng)
    # assert: the same grains, and the generators left in the same state
    np.testing.assert_array_equal(batched, plain)
    assert batched_rng.random() == plain_rng.random()


def test_a_pilot_that_does_not_move_downstream_sizes_no_group_unless_given_a_count():
    # arrange: still water, so the pilot grain falls onto the bed and stays: its mean velocity is 0
    from saltation.flow.profile import still_water_profile

    params = quick_params(bed_model="regular", shields=0.23, pilot_max_time=2.0, group_max_time=0.5)
    still = still_water_profile(params)
    # act / assert: Meyer-Peter & Müller cannot size a group from it ...
    with pytest.raises(RuntimeError, match="mean particle velocity"):
        simulate(params, still)
    # ... but a coupled iteration, which brings its own count, runs its group stage
    result = simulate(params, still, n_grains=5)
    assert result.pilot.statistics.mean_particle_velocity() <= 0
    assert result.n_grains == 5 and result.group.tracker.n_grains == 5
    assert np.isnan(result.grains_per_area)
