"""Bed contacts located inside the step (docs/model.md §6, §8; the readings of docs/model.md §17.3, 7, 8, 12).

A particle's step is taken as a straight path between its positions at the start and end of the
step. For a stored bed, the first root of |p(s) − b| = d over the grains in reach is the contact;
for the temporarily-set bed, it is the crossing of the collision level, against a virtual grain
drawn at that instant. The particle is moved to the contact, E0 is applied, and it carries on
from there with the new velocity for the rest of the step — integrated with RK4 over the remaining
fraction, not as a straight line, so that a contact costs no order of accuracy (a straight
carry-on leaves an O(dt) error per contact, which shows in the existence density at small τ*,
where contacts are frequent); further contacts in the same step (pockets) are resolved the same way.
"""

import math

import numpy as np

from ..beds.bed import STORED_GRAINS
from ..jit import kernel
from ..physics.bed_restitution import contact_angle, rebound_velocity_eq6, wet_restitution_factor_legendre_2005
from .bed_geometry import NO_CONTACT, first_stored_contact
from .eddies import eddy_fluctuation
from .hermite import contact_on_curve, crossing_on_curve, hermite_apex, hermite_point
from .hops import finish_hop, reentrain, start_hop
from .integrator import rk4_step
from .layout import (
    C_BED_CONTACTS,
    C_CONTACT_EVENTS,
    C_DEP_CONTACTS,
    C_DEP_POCKET,
    C_DEP_SPEED,
    C_DROPPED,
    C_VIRTUAL,
    CONTACTS_SINCE_SALTATION,
    HAS_TAKEOFF,
    JUMP_U,
    M_BED_IMPACT_IN,
    M_BED_IMPACT_OUT,
    M_BED_ROLLING_IN,
    M_BED_ROLLING_OUT,
    MAX_CONTACTS_PER_STEP,
    TAKEOFF_T,
    TAKEOFF_Y,
    VG_PARTICLE,
    VG_STAGE,
    VG_T,
    VG_X,
    VG_Y,
    Y_MAX,
    U,
    V,
    X,
    Y,
)

MAX_VIRTUAL_DRAWS = 64


@kernel
def normal_restitution(f, impact_speed, wet):
    """The bed's normal restitution for an impact at ``impact_speed`` (normal to the bed): the
    paper's f, times Legendre's factor with the wet-restitution option (``wet`` not None)."""
    if wet is None:
        return f
    return f * wet_restitution_factor_legendre_2005(impact_speed * wet.stokes_number_per_speed, wet.beta)


@kernel
def move_with_bed_contacts(state, i, start, end, t0, duration, stage, world, records, adaptive):
    """Carry grain i along the path from ``start`` to ``end`` (each (x, y, u, v)) over ``duration``
    seconds from t0, resolving every bed contact on the way; writes the final position and velocity
    to ``state``. The adaptive step (``adaptive``, layout.AdaptiveControl; None with the fixed step,
    whose kernel numba compiles without these branches) places each contact found on the chord on
    the step's cubic Hermite curve instead, with the curve's velocity there."""
    consts = world.consts
    bed = world.bed
    virtual = records.virtual
    counters = records.counters
    xa, ya, ua, va = start
    xb, yb, ub, vb = end
    stored = consts.bed_kind == STORED_GRAINS
    d = consts.diameter
    contacts = 0
    rebound_speed2 = 0.0
    exhausted = True
    for _ in range(MAX_CONTACTS_PER_STEP):
        if duration <= 0.0:
            exhausted = False
            break
        # the mean velocity along the straight path: it approaches whatever the path runs into
        chord_u = (xb - xa) / duration
        chord_v = (yb - ya) / duration
        # --- where along the path is the first contact? ---
        nx = 0.0
        ny = 0.0
        if stored:
            s, j = first_stored_contact(xa, ya, xb, yb, bed, consts)
            if s == NO_CONTACT:
                exhausted = False
                break
            if adaptive is not None:
                s = contact_on_curve(s, (xa, ya, ua, va), (xb, yb, ub, vb), duration, bed.x[j], bed.y[j], d)
                xc, uc = hermite_point(xa, ua, xb, ub, duration, s)
                yc, vc = hermite_point(ya, va, yb, vb, duration, s)
            else:
                xc = xa + s * (xb - xa)
                yc = ya + s * (yb - ya)
                uc = ua + s * (ub - ua)
                vc = va + s * (vb - va)
            nx = xc - bed.x[j]
            ny = yc - bed.y[j]
            norm = math.sqrt(nx * nx + ny * ny)
            nx /= norm
            ny /= norm
        else:
            level = consts.collision_level
            if not (yb < level and yb < ya):
                exhausted = False
                break
            s = (ya - level) / (ya - yb)
            if s < 0.0:
                s = 0.0
            if adaptive is not None:
                s = crossing_on_curve(s, ya, va, yb, vb, duration, level)
                xc, uc = hermite_point(xa, ua, xb, ub, duration, s)
                yc, vc = hermite_point(ya, va, yb, vb, duration, s)
            else:
                xc = xa + s * (xb - xa)
                yc = ya + s * (yb - ya)
                uc = ua + s * (ub - ua)
                vc = va + s * (vb - va)
        tc = t0 + s * duration
        remaining = (1.0 - s) * duration
        u_on_path = uc
        if stored:
            normal_in = uc * nx + vc * ny
            if normal_in >= 0.0:
                # Grazing: the step's path runs into the grain but the velocity interpolated at the
                # contact already leaves it (the path curves back in within the step). The path's
                # own normal velocity is the approach: use it, keep the tangential velocity.
                chord_normal = chord_u * nx + chord_v * ny
                if chord_normal >= 0.0:
                    exhausted = False
                    break
                uc += (chord_normal - normal_in) * nx
                vc += (chord_normal - normal_in) * ny
        else:
            # Virtual grain touching the particle, centre at offset ξ d (docs/model.md §7, §17.3):
            # redraw ξ until the particle approaches it. The path descends through the level, so
            # a grazing velocity is replaced by the path's own descent as above.
            if vc >= 0.0:
                vc = chord_v
            found = False
            for _draw in range(MAX_VIRTUAL_DRAWS):
                xi = np.random.random() - 0.5
                nx = -xi
                ny = math.sqrt(1.0 - xi * xi)
                if uc * nx + vc * ny < 0.0:
                    found = True
                    break
            if not found:  # only when u is huge against v: fall back to a flat contact
                nx = 0.0
                ny = 1.0
            k = counters[C_VIRTUAL]
            if k < virtual.shape[0]:
                virtual[k, VG_T] = tc
                gx = xc - nx * d
                virtual[k, VG_X] = gx - consts.period * math.floor(gx / consts.period)
                virtual[k, VG_Y] = yc - ny * d
                virtual[k, VG_PARTICLE] = i
                virtual[k, VG_STAGE] = stage
                counters[C_VIRTUAL] = k + 1
            else:
                counters[C_DROPPED] += 1
        normal_f = normal_restitution(consts.bed_f, -(uc * nx + vc * ny), world.wet_restitution)
        uo, vo = rebound_velocity_eq6(uc, vc, nx, ny, consts.bed_e, normal_f)
        state[i, JUMP_U] += uo - u_on_path
        alpha = contact_angle(nx, ny)
        # A move's first contact ends the grain's hop, unless it comes at the very instant the hop
        # began: a grain collision resolved at a bed contact's instant carries the grain on from
        # that contact, and touching the bed again there is the same contact event.
        # The adaptive step is long enough to hold whole micro-hops: a later contact in
        # the move ends a hop too when its flight lasted longer than the fixed step (within one fixed
        # step, as there, the rattle is one contact event), and the apex of the flight inside the move
        # is taken from the curve (the fixed step records the apex at its steps' ends).
        if adaptive is not None and va > 0.0 >= vc and s > 0.0:
            apex = hermite_apex(ya, va, yc, vc, s * duration)
            if apex > state[i, Y_MAX]:
                state[i, Y_MAX] = apex
        new_event = contacts == 0
        if adaptive is not None and tc - state[i, TAKEOFF_T] > consts.contact_event_gap:
            new_event = True
        # the momentum budget: an impact ends a flight at least a saltation high (above its take-off,
        # or above the landing after a placement); every other contact is a rolling contact
        base = state[i, TAKEOFF_Y] if state[i, HAS_TAKEOFF] != 0.0 else yc
        if new_event and max(state[i, Y_MAX], yc) - base >= consts.min_hop_height:
            records.momentum[M_BED_IMPACT_IN] += u_on_path
            records.momentum[M_BED_IMPACT_OUT] += uo
        else:
            records.momentum[M_BED_ROLLING_IN] += u_on_path
            records.momentum[M_BED_ROLLING_OUT] += uo
        if new_event and (state[i, HAS_TAKEOFF] == 0.0 or tc > state[i, TAKEOFF_T]):
            finish_hop(state, i, (xc, yc, tc, uc, vc, alpha), stage, consts, records)
            counters[C_CONTACT_EVENTS] += 1
        contacts += 1
        counters[C_BED_CONTACTS] += 1
        state[i, CONTACTS_SINCE_SALTATION] += 1.0
        start_hop(state, i, (xc, yc, tc, uo, vo, alpha), consts.period)
        rebound_speed2 = uo * uo + vo * vo
        xa, ya = xc, yc
        ua, va = uo, vo
        eddy_u, eddy_v = eddy_fluctuation(state, i, world.eddies)
        xb, yb, ub, vb = rk4_step(xc, yc, uo, vo, remaining, world.flow, consts, eddy_u, eddy_v, world.lift)
        t0 = tc
        duration = remaining
    state[i, X] = xb
    state[i, Y] = yb
    state[i, U] = ub
    state[i, V] = vb
    if contacts > 0:
        # Trapping (docs/model.md §10): too slow after the contact, too long without a saltation, or
        # caught in a pocket that keeps it bouncing MAX_CONTACTS_PER_STEP times within one step.
        if rebound_speed2 < consts.deposition_speed * consts.deposition_speed:
            counters[C_DEP_SPEED] += 1
            reentrain(state, i, t0 + duration, world, records)
        elif state[i, CONTACTS_SINCE_SALTATION] >= consts.max_contacts_without_saltation:
            counters[C_DEP_CONTACTS] += 1
            reentrain(state, i, t0 + duration, world, records)
        elif exhausted:
            counters[C_DEP_POCKET] += 1
            reentrain(state, i, t0 + duration, world, records)
