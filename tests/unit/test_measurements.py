"""What a stage's window measured (saltation.measurements) and the named accessors of the kernels'
records it reads them through (saltation.impl.records): one rule for an empty window, one grain
volume, the same numbers from every reader."""

import math

import numpy as np
import pytest
from support import quick_params

from saltation.analysis.momentum_budget import transport_rate
from saltation.impl import layout, records
from saltation.measurements import (
    WindowMeasurements,
    micro_hop_fraction,
    stage_window_mask,
    virtual_grain_overlaps,
    window_mean,
)
from saltation.parameters import RunParameters

D = 0.005


def hop_rows(*rows):
    """Hop records from (length, height, duration, landing time, stage, grain collisions) per hop."""
    hops = np.zeros((len(rows), layout.N_HOP))
    for k, (length, height, duration, landing, stage, collisions) in enumerate(rows):
        hops[k, [layout.H_LENGTH, layout.H_HEIGHT, layout.H_DURATION]] = length, height, duration
        hops[k, layout.H_LANDING_T] = landing
        hops[k, layout.H_STAGE] = stage
        hops[k, layout.H_GRAIN_COLLISIONS] = collisions
    return hops


def test_each_hop_accessor_is_the_view_of_its_column():
    # arrange: every column holds its own index
    hops = np.tile(np.arange(layout.N_HOP, dtype=float), (3, 1))
    # act
    columns = {
        "length": records.hop_length(hops),
        "height": records.hop_height(hops),
        "duration": records.hop_duration(hops),
        "landing_time": records.landing_time(hops),
        "stage": records.hop_stage(hops),
        "grain_collisions": records.hop_grain_collisions(hops),
        "u_in": records.impact_velocity(hops)[0],
        "v_out": records.rebound_velocity(hops)[1],
        "alpha_landing": records.contact_angles(hops)[1],
    }
    # assert: the field's own column, and no copy (a statistic through it is the column's to the bit)
    for name, column in columns.items():
        assert (column == layout.HOP_FIELDS.index(name)).all(), name
        assert np.shares_memory(column, hops), name
        np.testing.assert_array_equal(records.hop_field(hops, name), column)


def test_the_counters_and_totals_are_read_by_name():
    counters = np.arange(layout.N_COUNTERS)
    totals = np.arange(layout.N_TOTALS, dtype=float)
    momentum = np.arange(layout.N_MOMENTUM, dtype=float)
    assert records.counter(counters, "depositions") == records.depositions(counters) == layout.C_DEPOSITIONS
    assert records.grain_time(totals) == layout.T_TIME and records.drag_time(totals) == layout.T_DRAG_TIME
    assert records.momentum_sums(momentum)["entrained"] == layout.M_ENTRAINED


def test_an_empty_window_measures_nan_and_no_saltation():
    # arrange
    params = quick_params()
    # act
    empty = WindowMeasurements.of_hops(records.no_hops(), params)
    # assert: no mean of nothing, and nothing saltated
    assert empty.n_hops == empty.n_saltations == 0
    for value in (
        empty.mean("length"),
        empty.mean("height"),
        empty.collision_free_mean("length"),
        empty.relayed_fraction,
        empty.mean_hop_velocity(),
        empty.batch_standard_error("length"),
    ):
        assert math.isnan(value)
    assert empty.micro_hop_fraction == 1.0
    assert math.isnan(window_mean(np.zeros(0)))


def test_the_window_means_are_over_its_saltations_only():
    # arrange: two saltations (one relayed by a grain collision) and a micro-hop
    params = quick_params()
    hops = hop_rows(
        (10 * D, 1.0 * D, 0.02, 1.0, layout.STAGE_GROUP, 0),
        (20 * D, 2.0 * D, 0.04, 1.1, layout.STAGE_GROUP, 1),
        (0.1 * D, 0.01 * D, 0.001, 1.2, layout.STAGE_GROUP, 0),
    )
    # act
    window = WindowMeasurements.of_hops(hops, params)
    # assert
    assert (window.n_hops, window.n_saltations) == (3, 2)
    assert window.mean("length") == pytest.approx(15 * D)
    assert window.mean("height") == pytest.approx(1.5 * D)
    assert window.collision_free_mean("length") == pytest.approx(10 * D)
    assert window.relayed_fraction == 0.5
    assert window.micro_hop_fraction == pytest.approx(1 / 3)
    assert window.mean_hop_velocity() == pytest.approx(0.5 * (10 * D / 0.02 + 20 * D / 0.04))
    assert window.means({"mean_length": "length"}) == {"mean_length": window.mean("length")}


def test_the_stage_window_holds_the_stages_hops_that_took_off_inside_it():
    # arrange: take-off = landing time - duration: 0.9, 1.9, 2.9 (and a pilot hop at 1.9)
    hops = hop_rows(
        (D, D, 0.1, 1.0, layout.STAGE_GROUP, 0),
        (D, D, 0.1, 2.0, layout.STAGE_GROUP, 0),
        (D, D, 0.1, 3.0, layout.STAGE_GROUP, 0),
        (D, D, 0.1, 2.0, layout.STAGE_PILOT, 0),
    )
    # act
    mask = stage_window_mask(hops, layout.STAGE_GROUP, 1.0, 2.9)
    # assert: [start, end), the group's only
    assert mask.tolist() == [False, True, False, False]


def test_micro_hop_fraction_counts_a_window_without_hops_as_all_micro_hops():
    assert micro_hop_fraction(3, 4) == 0.25
    assert micro_hop_fraction(0, 0) == 1.0


def test_the_transport_rate_takes_the_grains_own_volume():
    # arrange: a sphere and a flatter grain of the same diameter
    sphere = RunParameters()
    flat = RunParameters(shape_factor_3d=0.4)
    # act
    q_sphere = transport_rate(10, 0.1, sphere)
    q_flat = transport_rate(10, 0.1, flat)
    # assert: V = A3 d^3 (pi/6 d^3 for the sphere, to the bit at the study's d = 5 mm)
    assert sphere.grain_volume == math.pi * sphere.grain_diameter**3 / 6
    assert flat.grain_volume == 0.4 * flat.grain_diameter**3
    area = sphere.domain_length * sphere.slice_width
    assert q_sphere == pytest.approx(10 * sphere.grain_volume * 0.1 / area, rel=1e-15)
    assert q_flat / q_sphere == pytest.approx(0.4 / (math.pi / 6), rel=1e-12)


def test_virtual_grains_overlap_only_within_their_stage():
    # arrange: two touching-through virtual grains of the group stage, a distant one of the pilot
    params = quick_params()
    virtual = np.zeros((3, layout.N_VIRTUAL))
    virtual[:, layout.VG_T] = 0.0, 0.001, 0.002
    virtual[:, layout.VG_X] = 10 * D, 10.5 * D, 30 * D
    virtual[:, layout.VG_STAGE] = layout.STAGE_GROUP, layout.STAGE_GROUP, layout.STAGE_PILOT
    # act
    overlaps, overlapping = virtual_grain_overlaps(virtual, params)
    # assert: (pilot, group)
    assert overlaps.tolist() == [0, 1]
    assert overlapping.tolist() == [0, 2]
