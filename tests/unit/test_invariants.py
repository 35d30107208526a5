"""Invariants over long runs on every bed model: no grain inside the bed after any step, no NaN,
hops well formed; and the same seed gives the same numbers (docs/model.md §8, §9, §11)."""

import numpy as np
import pytest
from support import quick_params

from saltation import run_simulation, simulate
from saltation.impl import layout, records

BEDS = ["temporarily_set", "regular", "irregular"]


def deepest_overlap(tracker):
    """Largest penetration of any moving grain into the bed, in diameters (≤ 0 means none)."""
    bed = tracker.bed
    d = bed.diameter
    x = np.mod(tracker.state[:, layout.X], bed.period)
    y = tracker.state[:, layout.Y]
    if not bed.is_stored:
        return float(np.max(bed.collision_level - y) / d)
    dx = x[:, None] - bed.lookup_x[None, :]
    dy = y[:, None] - bed.lookup_y[None, :]
    return float(np.max(1.0 - np.hypot(dx, dy) / d))


def deepest_grain_overlap(tracker):
    """Largest overlap between two moving grains, in diameters (≤ 0 means none)."""
    d = tracker.bed.diameter
    x = tracker.state[:, layout.X]
    y = tracker.state[:, layout.Y]
    dx = x[:, None] - x[None, :]
    dx -= tracker.bed.period * np.floor(dx / tracker.bed.period + 0.5)
    gap = np.hypot(dx, y[:, None] - y[None, :]) + np.eye(len(x)) * 1e9
    return float(np.max(1.0 - gap / d))


# Low Shields numbers rattle in pockets and deposit often (the hard cases for contacts and
# re-entrainment); high ones are crowded with grain collisions.
CASES = [(bed, tau) for bed in BEDS for tau in (0.1, 0.3)]


@pytest.fixture(scope="module", params=CASES, ids=[f"{b}-{t}" for b, t in CASES])
def finished_run(request):
    bed, tau = request.param
    return simulate(quick_params(bed_model=bed, shields=tau, seed=2, group_max_time=2.0))


def test_no_grain_inside_the_bed_after_any_step(finished_run):
    tracker = finished_run.group.tracker
    worst = -np.inf
    for _ in range(1500):  # one step at a time, checking after each
        tracker.run(1, layout.STAGE_GROUP)
        worst = max(worst, deepest_overlap(tracker))
    assert worst <= 1e-9
    assert tracker.counter("bed_contacts") > 100


def test_moving_grains_do_not_stay_overlapped(finished_run):
    """Collisions are resolved at their contact instant, and re-entrained grains are placed clear
    of the others: an overlap may appear within a crowded step but must not persist."""
    tracker = finished_run.group.tracker
    overlapped_steps = 0
    worst = -np.inf
    for _ in range(1000):
        tracker.run(1, layout.STAGE_GROUP)
        depth = deepest_grain_overlap(tracker)
        worst = max(worst, depth)
        overlapped_steps += depth > 1e-3
    assert overlapped_steps <= 20
    assert worst < 0.1


def test_no_nan_anywhere_and_hops_are_well_formed(finished_run):
    for stage in (finished_run.pilot, finished_run.group):
        state = stage.tracker.state
        hops = stage.tracker.hop_records()
        assert np.isfinite(state).all()
        assert np.isfinite(hops).all()
        assert len(hops) > 50
        alpha_takeoff, alpha_landing = records.contact_angles(hops)
        assert (records.hop_height(hops) >= 0).all()
        assert (records.hop_duration(hops) > 0).all()
        assert (np.abs(alpha_landing) < np.pi / 2).all()

        # at each contact the incoming velocity approaches the touched grain and the rebound leaves
        # it; the normal follows from α = atan2(−n_x, n_y)
        def normal_speed(u, v, alpha):
            return -u * np.sin(alpha) + v * np.cos(alpha)

        assert (normal_speed(*records.impact_velocity(hops), alpha_landing) < 0).all()
        assert (normal_speed(*records.rebound_velocity(hops), alpha_takeoff) >= 0).all()
    density = finished_run.group.statistics.existence_density()
    assert np.isfinite(density).all()
    assert np.sum(density * np.diff(finished_run.group.statistics.height_edges)) == pytest.approx(1.0)


def _numbers(ds):
    """Everything but the wall-clock timings and the creation timestamps."""
    ds = ds.drop_vars(["wall_time"])
    for key in [k for k in ds.attrs if k == "history" or k.startswith("date_")]:
        ds.attrs.pop(key)
    return ds


@pytest.mark.parametrize("bed_model", BEDS)
def test_same_seed_same_numbers_different_seed_different_numbers(bed_model):
    params = quick_params(bed_model=bed_model, group_max_time=0.5, pilot_saltations=30)
    first = run_simulation(params)
    again = run_simulation(params)
    other = run_simulation(params.replace(seed=params.seed + 1))
    assert _numbers(first).identical(_numbers(again))
    assert not np.array_equal(first.hop_length.values[:50], other.hop_length.values[:50])
