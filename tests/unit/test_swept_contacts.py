"""Swept grain-grain contact detection: pairs whose straight paths in a long step come within one
diameter collide at the first such instant, even when they have passed each other by the step's end
(the fixed step's end-of-step overlap test misses them)."""

import math

import numpy as np
import pytest
from support import D, tracker_for

from saltation.impl import layout
from saltation.impl.grain_contacts import resolve_grain_collisions

STEP = 0.02  # s: each grain below moves 4 d in one step, far beyond the fixed step's 0.1 d


def straight_line_tracker(starts, velocities):
    """Two grains high above the bed with neither drag nor gravity: straight paths at constant
    velocity, so the contact instant and the outcome are known in closed form. Their step from
    t = 0 to STEP has been taken (state holds the end of the step, X_START.. its start)."""
    tracker = tracker_for("regular", [[0.0, 0.0, 0.0, 0.0]] * len(starts))
    consts = tracker.consts._replace(drag_factor=0.0, gravity_x=0.0, gravity_y=0.0)
    tracker.world = tracker.world._replace(consts=consts)
    s = tracker.state
    for k, (start, velocity) in enumerate(zip(starts, velocities, strict=True)):
        s[k, [layout.X_START, layout.Y_START]] = start
        s[k, [layout.U_START, layout.V_START]] = velocity
        s[k, [layout.X, layout.Y]] = np.asarray(start) + STEP * np.asarray(velocity)
        s[k, [layout.U, layout.V]] = velocity
        s[k, layout.SEGMENT_T] = 0.0
    return tracker


# the adaptive step's control, which selects the swept detection (its values do not enter it)
ADAPTIVE = layout.AdaptiveControl(tolerance=1e-4, max_step=STEP, max_displacement=4 * D, min_step=1e-4)


def resolve(tracker, swept):
    """The step's grain collisions: the adaptive step's swept detection, or the fixed step's."""
    t = tracker
    adaptive = ADAPTIVE if swept else None
    resolve_grain_collisions(t.state, 0.0, STEP, layout.STAGE_GROUP, t.world, t.records, t.cells, adaptive)


def collided(u_i, u_j, normal, e_p=0.8, f_p=0.8):
    """The hard-sphere rule of the specification: w_n' = -f_p w_n, w_t' = e_p w_t."""
    w = u_i - u_j
    w_n = (w @ normal) * normal
    w_new = -f_p * w_n + e_p * (w - w_n)
    return u_i + (w_new - w) / 2, u_j - (w_new - w) / 2


@pytest.mark.parametrize("offset_over_d", [0.0, 0.6, 0.999])
def test_head_on_and_grazing_pairs_that_would_pass_through_each_other_collide(offset_over_d):
    # arrange: 4 d apart, closing at 2 m/s, lines offset by b; unhindered they end 4 d apart the
    # other way round, so no overlap at the step's end
    b = offset_over_d * D
    u_i, u_j = np.array([1.0, 0.0]), np.array([-1.0, 0.0])
    start_i, start_j = np.array([10 * D, 40 * D]), np.array([14 * D, 40 * D + b])
    tracker = straight_line_tracker([start_i, start_j], [u_i, u_j])
    # act
    resolve(tracker, swept=True)
    # assert: contact when the x separation is sqrt(d^2 - b^2), the rule along that normal, then
    # straight on to the step's end
    t_contact = (4 * D - math.sqrt(D * D - b * b)) / 2.0
    at_i, at_j = start_i + u_i * t_contact, start_j + u_j * t_contact
    normal = (at_j - at_i) / D
    after_i, after_j = collided(u_i, u_j, normal)
    assert tracker.counter("grain_collisions") == 1
    for k, (position, velocity) in enumerate(((at_i, after_i), (at_j, after_j))):
        np.testing.assert_allclose(tracker.state[k, 2:4], velocity, rtol=0, atol=1e-12)
        np.testing.assert_allclose(tracker.state[k, :2], position + velocity * (STEP - t_contact), rtol=0, atol=1e-12)


def test_the_end_of_step_overlap_test_misses_them():
    # arrange: the head-on pair of the test above
    tracker = straight_line_tracker([[10 * D, 40 * D], [14 * D, 40 * D]], [[1.0, 0.0], [-1.0, 0.0]])
    # act: the fixed step's detection
    resolve(tracker, swept=False)
    # assert: they tunnel through each other
    assert tracker.counter("grain_collisions") == 0
    np.testing.assert_allclose(tracker.state[:, 0], [14 * D, 10 * D])


def test_a_miss_by_a_hair_stays_a_miss():
    # arrange: the lines of the centres a hair more than one diameter apart
    b = D * (1.0 + 1e-9)
    tracker = straight_line_tracker([[10 * D, 40 * D], [14 * D, 40 * D + b]], [[1.0, 0.0], [-1.0, 0.0]])
    # act
    resolve(tracker, swept=True)
    # assert
    assert tracker.counter("grain_collisions") == 0
    np.testing.assert_allclose(tracker.state[:, 2], [1.0, -1.0])


def test_a_pair_across_the_periodic_boundary_collides():
    # arrange: the head-on pair straddling x = 0 of the 40 d domain
    period = tracker_for("regular", [[0.0, 0.0, 0.0, 0.0]]).consts.period
    tracker = straight_line_tracker([[period - 2 * D, 40 * D], [2 * D, 40 * D]], [[1.0, 0.0], [-1.0, 0.0]])
    # act
    resolve(tracker, swept=True)
    # assert: the same collision as in the middle of the domain
    assert tracker.counter("grain_collisions") == 1
    np.testing.assert_allclose(tracker.state[:, 2], [-0.8, 0.8], atol=1e-12)
