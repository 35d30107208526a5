"""Collisions between moving grains within a step (docs/model.md §12), taken one after another in time
(the reading of docs/model.md §17.16).

After every grain has made its step, the pairs that overlap at the step's end are found with the
cell list. Each grain's path in the step is a chain of straight segments: from the step's start, or
from its last bed contact or grain collision in the step (``layout.X_START``, ``SEGMENT_T``), to
its end position. A pair's contact instant is the first time their segments come one diameter
apart (linear interpolation of both positions, as the specification asks). The earliest contact of
all pairs is resolved first:

* both grains are taken to the contact instant along their real path (RK4 from the segment start,
  so position *and* velocity are those of that instant, not the end-of-step velocity);
* the hard-sphere rule is applied with those velocities and the normal between those positions;
* both carry on from the contact for the rest of the step (RK4, then the bed-contact routine, so a
  collision never pushes a grain into the bed), and their new segment starts at the contact.

Then the next earliest contact is found with the updated segments, so a second collision of the
same grain in the step follows the path it really took after the first. A grain re-entrained in the
step has no path: its segment is the point where it was placed, and a collision with it acts at the
step's end. So does a grain's collision after ``MAX_CARRIED_COLLISIONS`` carried ones in the step.

The adaptive step's long steps would let a pair pass through each other between the step's ends: it
finds its pairs on the swept segments instead (``swept_pairs``, ``swept_contact_time``). Both steps
share the event loop (``resolve_grain_collisions``), compiled once for each.
"""

import math

import numpy as np

from ..jit import kernel
from ..physics.grain_collision import grain_collision
from .bed_contact import move_with_bed_contacts
from .bed_geometry import is_outside_bed
from .eddies import eddy_fluctuation
from .integrator import rk4_step
from .layout import (
    C_DROPPED,
    C_GRAIN_COLLISIONS,
    COLLISIONS_IN_HOP,
    COLLISIONS_IN_STEP,
    JUMP_U,
    M_GRAIN_IN,
    M_GRAIN_OUT,
    M_REMAINDER_IN,
    M_REMAINDER_OUT,
    MAX_CARRIED_COLLISIONS,
    SEGMENT_T,
    U_START,
    V_START,
    X_START,
    Y_START,
    U,
    V,
    X,
    Y,
)
from .neighbours import bin_grains_in, number_of_cells, overlapping_pairs

NOT_IN_CONTACT = -1.0


@kernel
def minimum_image(dx, period):
    return dx - period * math.floor(dx / period + 0.5)


@kernel
def position_on_segment(state, g, time, t_end):
    """Grain g's position at ``time`` on its straight segment (start at SEGMENT_T, end at t_end)."""
    t0 = state[g, SEGMENT_T]
    if t_end - t0 <= 0.0:
        return state[g, X], state[g, Y]
    w = (time - t0) / (t_end - t0)
    return (
        state[g, X_START] + w * (state[g, X] - state[g, X_START]),
        state[g, Y_START] + w * (state[g, Y] - state[g, Y_START]),
    )


@kernel
def contact_time(state, i, j, t_end, period, diameter):
    """First instant in the pair's common segment time at which their centres are one diameter
    apart; NOT_IN_CONTACT when they do not overlap at the step's end."""
    t_lo = max(state[i, SEGMENT_T], state[j, SEGMENT_T])
    xi, yi = position_on_segment(state, i, t_lo, t_end)
    xj, yj = position_on_segment(state, j, t_lo, t_end)
    x0 = minimum_image(xj - xi, period)
    y0 = yj - yi
    x1 = minimum_image(state[j, X] - state[i, X], period)
    y1 = state[j, Y] - state[i, Y]
    limit = diameter * diameter
    if x1 * x1 + y1 * y1 >= limit:
        return NOT_IN_CONTACT
    c = x0 * x0 + y0 * y0 - limit
    if c <= 0.0 or t_end <= t_lo:
        return t_lo
    ddx = x1 - x0
    ddy = y1 - y0
    a = ddx * ddx + ddy * ddy
    b = ddx * x0 + ddy * y0
    disc = max(b * b - a * c, 0.0)
    s = min(max((-b - math.sqrt(disc)) / a, 0.0), 1.0)
    return t_lo + s * (t_end - t_lo)


@kernel
def certainly_apart(state, i, j, period, diameter):
    """True when the segments of i and j cannot come within one diameter: their end positions are
    farther apart along x or y than one diameter plus both segments' extent (a cheap rejection
    before ``swept_contact_time``)."""
    dx = abs(minimum_image(state[j, X] - state[i, X], period))
    reach_x = abs(state[i, X] - state[i, X_START]) + abs(state[j, X] - state[j, X_START])
    if dx - reach_x >= diameter:
        return True
    dy = abs(state[j, Y] - state[i, Y])
    reach_y = abs(state[i, Y] - state[i, Y_START]) + abs(state[j, Y] - state[j, Y_START])
    return dy - reach_y >= diameter


@kernel
def swept_contact_time(state, i, j, t_end, period, diameter):
    """First instant in the pair's common segment time at which their centres come one diameter
    apart, wherever they are at the step's end; NOT_IN_CONTACT when their segments stay farther
    apart (or they are approaching nowhere within the step)."""
    t_lo = max(state[i, SEGMENT_T], state[j, SEGMENT_T])
    xi, yi = position_on_segment(state, i, t_lo, t_end)
    xj, yj = position_on_segment(state, j, t_lo, t_end)
    x0 = minimum_image(xj - xi, period)
    y0 = yj - yi
    # the end separation from the start one and the displacements, so that a wrap cannot break it
    ddx = (state[j, X] - xj) - (state[i, X] - xi)
    ddy = (state[j, Y] - yj) - (state[i, Y] - yi)
    c = x0 * x0 + y0 * y0 - diameter * diameter
    if c <= 0.0:
        return t_lo
    b = ddx * x0 + ddy * y0
    if b >= 0.0 or t_end <= t_lo:
        return NOT_IN_CONTACT  # separating (or no time left)
    a = ddx * ddx + ddy * ddy
    disc = b * b - a * c
    if disc < 0.0:
        return NOT_IN_CONTACT  # the closest approach stays beyond one diameter
    s = (-b - math.sqrt(disc)) / a
    if s > 1.0:
        return NOT_IN_CONTACT  # they would touch only after the step
    return t_lo + s * (t_end - t_lo)


@kernel
def swept_pairs(state, t_end, period, diameter, cells):
    """Write the pairs whose straight segments in the step (layout.X_START to X) come within one
    diameter into ``cells.pairs`` and return how many there are, as ``overlapping_pairs``."""
    n = state.shape[0]
    reach = 0.0
    for i in range(n):
        dx = state[i, X] - state[i, X_START]
        dy = state[i, Y] - state[i, Y_START]
        reach = max(reach, math.sqrt(dx * dx + dy * dy))
    n_cells = min(cells.n_cells, number_of_cells(period, diameter + 2.0 * reach))
    bin_grains_in(state, period, cells, n_cells)
    cell_start, order, pairs = cells.cell_start, cells.order, cells.pairs
    count = 0
    for c in range(n_cells):
        nxt = c + 1 if c + 1 < n_cells else 0
        for a in range(cell_start[c], cell_start[c + 1]):
            i = order[a]
            for b in range(a + 1, cell_start[c + 1]):
                j = order[b]
                if not certainly_apart(state, i, j, period, diameter) and (
                    swept_contact_time(state, i, j, t_end, period, diameter) != NOT_IN_CONTACT
                ):
                    if count < pairs.shape[0]:
                        pairs[count, 0] = i
                        pairs[count, 1] = j
                    count += 1
            for b in range(cell_start[nxt], cell_start[nxt + 1]):
                j = order[b]
                if not certainly_apart(state, i, j, period, diameter) and (
                    swept_contact_time(state, i, j, t_end, period, diameter) != NOT_IN_CONTACT
                ):
                    if count < pairs.shape[0]:
                        pairs[count, 0] = i
                        pairs[count, 1] = j
                    count += 1
    return count


@kernel
def state_at(state, g, time, world):
    """Grain g's position and velocity at ``time`` on its current segment (RK4 along its path)."""
    t0 = state[g, SEGMENT_T]
    if time - t0 <= 0.0:
        return state[g, X_START], state[g, Y_START], state[g, U_START], state[g, V_START]
    eddy_u, eddy_v = eddy_fluctuation(state, g, world.eddies)
    return rk4_step(
        state[g, X_START],
        state[g, Y_START],
        state[g, U_START],
        state[g, V_START],
        time - t0,
        world.flow,
        world.consts,
        eddy_u,
        eddy_v,
        world.lift,
    )


@kernel
def end_segment_here(state, g):
    """From now on grain g has no path left in this step: a point at its end position."""
    state[g, X_START] = state[g, X]
    state[g, Y_START] = state[g, Y]
    state[g, U_START] = state[g, U]
    state[g, V_START] = state[g, V]


@kernel
def collide_at(state, i, j, t_contact, t_end, stage, world, records, adaptive):
    """Resolve the collision of i and j at ``t_contact``; False when they are not approaching there."""
    consts = world.consts
    period = consts.period
    xi, yi, ui, vi = state_at(state, i, t_contact, world)
    xj, yj, uj, vj = state_at(state, j, t_contact, world)
    rx = minimum_image(xj - xi, period)
    ry = yj - yi
    r = math.sqrt(rx * rx + ry * ry)
    if r == 0.0:
        return False
    nx = rx / r
    ny = ry / r
    if (ui - uj) * nx + (vi - vj) * ny <= 0.0:
        return False  # already separating at the contact instant
    ui_before, uj_before = ui, uj
    ui, vi, uj, vj = grain_collision(ui, vi, uj, vj, nx, ny, consts.particle_e, consts.particle_f)
    records.counters[C_GRAIN_COLLISIONS] += 1
    remaining = t_end - t_contact
    for g, xg, yg, ug, vg, ug_before in ((i, xi, yi, ui, vi, ui_before), (j, xj, yj, uj, vj, uj_before)):
        state[g, COLLISIONS_IN_HOP] += 1.0
        carried = state[g, COLLISIONS_IN_STEP] < MAX_CARRIED_COLLISIONS
        if (
            remaining > 0.0
            and carried
            and state[g, SEGMENT_T] < t_end
            and is_outside_bed(xg, yg, world.bed, consts, 1e-9)
        ):
            state[g, COLLISIONS_IN_STEP] += 1.0
            state[g, JUMP_U] += ug - ug_before
            records.momentum[M_GRAIN_IN] += ug_before
            records.momentum[M_GRAIN_OUT] += ug
            state[g, X_START] = xg
            state[g, Y_START] = yg
            state[g, U_START] = ug
            state[g, V_START] = vg
            state[g, SEGMENT_T] = t_contact
            eddy_u, eddy_v = eddy_fluctuation(state, g, world.eddies)
            end = rk4_step(xg, yg, ug, vg, remaining, world.flow, consts, eddy_u, eddy_v, world.lift)
            move_with_bed_contacts(
                state, g, (xg, yg, ug, vg), end, t_contact, remaining, stage, world, records, adaptive
            )
        else:
            # no path to carry on along (re-entrained, out of carried collisions, or the contact would
            # sit in the bed): the collision acts at the end of the step, new velocity, same position
            state[g, JUMP_U] += ug - state[g, U]
            records.momentum[M_GRAIN_IN] += ug_before
            records.momentum[M_GRAIN_OUT] += ug
            records.momentum[M_REMAINDER_IN] += state[g, U]
            records.momentum[M_REMAINDER_OUT] += ug_before
            state[g, U] = ug
            state[g, V] = vg
            end_segment_here(state, g)
            state[g, SEGMENT_T] = t_end
    return True


@kernel
def pair_contact_time(state, i, j, t_end, period, diameter, adaptive):
    """The contact instant of i and j in the step: on their swept segments with the adaptive step,
    from their overlap at the step's end with the fixed one (``contact_time``)."""
    if adaptive is None:
        return contact_time(state, i, j, t_end, period, diameter)
    return swept_contact_time(state, i, j, t_end, period, diameter)


@kernel
def candidate_pairs(state, t_end, period, diameter, cells, adaptive):
    """The pairs that may collide in the step into ``cells.pairs``; returns how many there are."""
    if adaptive is None:
        return overlapping_pairs(state, period, diameter, cells)
    return swept_pairs(state, t_end, period, diameter, cells)


@kernel
def add_overlaps_of(state, g, pairs, n_pairs, period, diameter, t_end, adaptive):
    """Append the pairs of grain g that overlap at the step's end (the adaptive step: whose segments
    come within one diameter in the step) and are not listed yet."""
    limit = diameter * diameter
    for k in range(state.shape[0]):
        if k == g:
            continue
        if adaptive is None:
            dx = minimum_image(state[k, X] - state[g, X], period)
            dy = state[k, Y] - state[g, Y]
            if dx * dx + dy * dy >= limit:
                continue
        else:
            if certainly_apart(state, g, k, period, diameter):
                continue
            if swept_contact_time(state, g, k, t_end, period, diameter) == NOT_IN_CONTACT:
                continue
        listed = False
        for p in range(n_pairs):
            a, b = pairs[p, 0], pairs[p, 1]
            if (a == g and b == k) or (a == k and b == g):
                listed = True
                break
        if not listed and n_pairs < pairs.shape[0]:
            pairs[n_pairs, 0] = min(g, k)
            pairs[n_pairs, 1] = max(g, k)
            n_pairs += 1
    return n_pairs


@kernel
def resolve_grain_collisions(state, t, dt, stage, world, records, cells, adaptive):
    """Resolve the collisions of the step from t to t + dt, earliest first (the module's account).
    ``adaptive`` (layout.AdaptiveControl) is None with the fixed step: numba compiles this kernel
    once for each, the fixed step's with the end-of-step overlap test and the adaptive one's with
    the swept segments. A pair's contact time is kept from one event to the next and recomputed
    only when a collision has changed one of its segments (it depends on the pair's state alone)."""
    consts = world.consts
    counters = records.counters
    pairs = cells.pairs
    period = consts.period
    d = consts.diameter
    t_end = t + dt
    n_pairs = candidate_pairs(state, t_end, period, d, cells, adaptive)
    if n_pairs > pairs.shape[0]:
        counters[C_DROPPED] += n_pairs - pairs.shape[0]
        n_pairs = pairs.shape[0]
    if n_pairs == 0:
        return
    times = np.empty(pairs.shape[0])
    for p in range(n_pairs):
        times[p] = pair_contact_time(state, pairs[p, 0], pairs[p, 1], t_end, period, d, adaptive)
    for _event in range(2 * n_pairs + 4 * MAX_CARRIED_COLLISIONS * state.shape[0]):
        best = -1
        best_time = t_end + dt
        for p in range(n_pairs):
            if pairs[p, 0] < 0:
                continue
            tc = times[p]
            if tc == NOT_IN_CONTACT:
                pairs[p, 0] = -1  # an earlier collision in this step separated them
            elif tc < best_time:
                best_time = tc
                best = p
        if best < 0:
            break
        i = pairs[best, 0]
        j = pairs[best, 1]
        pairs[best, 0] = -1
        if collide_at(state, i, j, best_time, t_end, stage, world, records, adaptive):
            # their end positions moved: contacts of i and j with others may have appeared
            listed = n_pairs
            n_pairs = add_overlaps_of(state, i, pairs, n_pairs, period, d, t_end, adaptive)
            n_pairs = add_overlaps_of(state, j, pairs, n_pairs, period, d, t_end, adaptive)
            for p in range(n_pairs):
                a = pairs[p, 0]
                if a < 0:
                    continue
                b = pairs[p, 1]
                if p >= listed or a == i or a == j or b == i or b == j:
                    times[p] = pair_contact_time(state, a, b, t_end, period, d, adaptive)
