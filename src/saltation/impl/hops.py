"""Hop bookkeeping (docs/model.md §9, §10): every flight between two bed contacts is recorded (the
readings of docs/model.md §17.9-11 and 13).

A hop's height is the maximum centre height during the flight minus the centre height at take-off.
The first flight of a grain (from its initial placement or a re-entrainment) did not start at a
bed contact and is not recorded.
"""

import math

import numpy as np

from ..jit import kernel
from .bed_geometry import surface_height
from .hermite import hermite_apex
from .layout import (
    C_DEPOSITIONS,
    C_DROPPED,
    C_HOPS,
    COLLISIONS_IN_HOP,
    CONTACTS_SINCE_SALTATION,
    H_ALPHA_LANDING,
    H_ALPHA_TAKEOFF,
    H_DURATION,
    H_GRAIN_COLLISIONS,
    H_HEIGHT,
    H_LANDING_T,
    H_LANDING_X,
    H_LANDING_Y,
    H_LENGTH,
    H_MAX_HEIGHT,
    H_PARTICLE,
    H_STAGE,
    H_TAKEOFF_X,
    H_TAKEOFF_Y,
    H_U_IN,
    H_U_OUT,
    H_V_IN,
    H_V_OUT,
    HAS_TAKEOFF,
    JUMP_U,
    M_DEPOSITED,
    M_ENTRAINED,
    SEGMENT_T,
    TAKEOFF_ALPHA,
    TAKEOFF_T,
    TAKEOFF_U,
    TAKEOFF_V,
    TAKEOFF_X,
    TAKEOFF_Y,
    U_START,
    V_START,
    WRAPS,
    X_START,
    Y_MAX,
    Y_START,
    U,
    V,
    X,
    Y,
)

REENTRAINMENT_TRIES = 100  # places tried before a re-entrained grain may touch another one


@kernel
def wrap_into_period(x, period):
    return x - period * math.floor(x / period)


@kernel
def raise_apex_on_curve(state, i, t_end):
    """The adaptive step passes over a hop's apex: raise grain i's (layout.Y_MAX) to the apex of the
    Hermite curve of its last segment in the step (ending at t_end) when v changed sign on it. The
    fixed step records the apex at its steps' ends only."""
    segment = t_end - state[i, SEGMENT_T]
    if segment > 0.0 and state[i, V_START] > 0.0 >= state[i, V]:
        apex = hermite_apex(state[i, Y_START], state[i, V_START], state[i, Y], state[i, V], segment)
        if apex > state[i, Y_MAX]:
            state[i, Y_MAX] = apex


@kernel
def finish_hop(state, i, landing, stage, consts, records):
    """Close grain i's current hop at a landing contact and record it; ``landing`` is
    (x, y, t, u_in, v_in, alpha) at the contact."""
    if state[i, HAS_TAKEOFF] == 0.0:
        return
    x_land, y_land, t_land, u_in, v_in, alpha = landing
    hops = records.hops
    counters = records.counters
    k = counters[C_HOPS]
    if k >= hops.shape[0]:
        counters[C_DROPPED] += 1  # the driver refuses a run that lost records
        return
    period = consts.period
    y_max = max(state[i, Y_MAX], y_land)
    height = y_max - state[i, TAKEOFF_Y]
    hops[k, H_LENGTH] = x_land + state[i, WRAPS] * period - state[i, TAKEOFF_X]
    hops[k, H_HEIGHT] = height
    hops[k, H_MAX_HEIGHT] = y_max
    hops[k, H_DURATION] = t_land - state[i, TAKEOFF_T]
    hops[k, H_TAKEOFF_X] = wrap_into_period(state[i, TAKEOFF_X], period)
    hops[k, H_TAKEOFF_Y] = state[i, TAKEOFF_Y]
    hops[k, H_LANDING_X] = wrap_into_period(x_land, period)
    hops[k, H_LANDING_Y] = y_land
    hops[k, H_U_IN] = u_in
    hops[k, H_V_IN] = v_in
    hops[k, H_U_OUT] = state[i, TAKEOFF_U]
    hops[k, H_V_OUT] = state[i, TAKEOFF_V]
    hops[k, H_ALPHA_TAKEOFF] = state[i, TAKEOFF_ALPHA]
    hops[k, H_ALPHA_LANDING] = alpha
    hops[k, H_STAGE] = stage
    hops[k, H_PARTICLE] = i
    hops[k, H_LANDING_T] = t_land
    hops[k, H_GRAIN_COLLISIONS] = state[i, COLLISIONS_IN_HOP]
    counters[C_HOPS] = k + 1
    if height >= consts.min_hop_height:
        state[i, CONTACTS_SINCE_SALTATION] = 0.0


@kernel
def start_hop(state, i, takeoff, period):
    """Grain i leaves a bed contact; ``takeoff`` is (x, y, t, u_out, v_out, alpha) there. Its
    straight segment in the step now starts at the contact."""
    x, y, t, u_out, v_out, alpha = takeoff
    state[i, X_START] = x
    state[i, Y_START] = y
    state[i, U_START] = u_out
    state[i, V_START] = v_out
    state[i, SEGMENT_T] = t
    state[i, TAKEOFF_X] = x + state[i, WRAPS] * period  # unwrapped, so that lengths span periods
    state[i, TAKEOFF_Y] = y
    state[i, TAKEOFF_T] = t
    state[i, TAKEOFF_U] = u_out
    state[i, TAKEOFF_V] = v_out
    state[i, TAKEOFF_ALPHA] = alpha
    state[i, Y_MAX] = y
    state[i, HAS_TAKEOFF] = 1.0
    state[i, COLLISIONS_IN_HOP] = 0.0


@kernel
def reentrain(state, i, t_end, world, records):
    """A deposited grain is re-entrained at once (docs/model.md §10): a random x, just above the bed
    there and clear of every other moving grain, launched with a rebound velocity drawn from the
    pilot's saltation rebounds. It is placed there at the end of the current move (``t_end``) and
    has no path in this step before that (its segment is that point)."""
    counters = records.counters
    counters[C_DEPOSITIONS] += 1
    consts = world.consts
    launch = world.launch
    n = state.shape[0]
    period = consts.period
    limit = consts.diameter * consts.diameter
    x = 0.0
    y = 0.0
    for _try in range(REENTRAINMENT_TRIES):
        x = np.random.random() * period
        y = surface_height(x, world.bed, consts) + consts.surface_clearance
        clear = True
        for j in range(n):  # O(N), but only at a deposition
            if j == i:
                continue
            dx = state[j, X] - x
            dx -= period * math.floor(dx / period + 0.5)
            dy = state[j, Y] - y
            if dx * dx + dy * dy < limit:
                clear = False
                break
        if clear:
            break
    if launch.n > 0:
        k = np.random.randint(0, launch.n)
        u, v = launch.u[k], launch.v[k]
    else:
        u, v = 0.0, consts.launch_speed
    state[i, JUMP_U] += u - state[i, U]
    records.momentum[M_DEPOSITED] += state[i, U]
    records.momentum[M_ENTRAINED] += u
    state[i, X] = x
    state[i, Y] = y
    state[i, U] = u
    state[i, V] = v
    state[i, WRAPS] = 0.0
    state[i, Y_MAX] = y
    state[i, HAS_TAKEOFF] = 0.0
    state[i, CONTACTS_SINCE_SALTATION] = 0.0
    state[i, COLLISIONS_IN_HOP] = 0.0
    state[i, X_START] = x
    state[i, Y_START] = y
    state[i, U_START] = u
    state[i, V_START] = v
    state[i, SEGMENT_T] = t_end
