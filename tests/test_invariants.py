"""Invariants over long runs on every bed model: no grain inside the bed after any step, no NaN,
hops well formed; and the same seed gives the same numbers (MODEL.md §6, §10)."""

import numpy as np
import pytest

from saltation.impl import layout
from saltation.simulation import run_simulation, simulate

from conftest import quick_params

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


@pytest.fixture(scope="module", params=BEDS)
def finished_run(request):
    return simulate(quick_params(bed_model=request.param, shields=0.3, seed=2, group_max_time=2.0))


def test_no_grain_inside_the_bed_after_any_step(finished_run):
    tracker = finished_run.group.tracker
    worst = -np.inf
    for _ in range(1500):  # one step at a time, checking after each
        tracker.run(1, layout.STAGE_GROUP)
        worst = max(worst, deepest_overlap(tracker))
    assert worst <= 1e-9
    assert tracker.counter("bed_contacts") > 100


def test_no_nan_anywhere_and_hops_are_well_formed(finished_run):
    for stage in (finished_run.pilot, finished_run.group):
        state = stage.tracker.state
        hops = stage.tracker.hop_records()
        assert np.isfinite(state).all()
        assert np.isfinite(hops).all()
        assert len(hops) > 50
        assert (hops[:, layout.H_HEIGHT] >= 0).all()
        assert (hops[:, layout.H_DURATION] > 0).all()
        assert (np.abs(hops[:, layout.H_ALPHA_LANDING]) < np.pi / 2).all()
        # the landing velocity points into the bed at the contact, the rebound out of it
        assert (hops[:, layout.H_V_OUT] > -np.abs(hops[:, layout.H_U_OUT])).all()
    density = finished_run.group.tracker.existence_density()
    assert np.isfinite(density).all()
    assert np.sum(density * np.diff(finished_run.group.tracker.height_edges)) == pytest.approx(1.0)


def _numbers(ds):
    """Everything but the wall-clock timings and the creation timestamps."""
    ds = ds.drop_vars(["wall_time"])
    for key in ("history", "date_created"):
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
