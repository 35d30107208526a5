"""The time-weighted statistics by height that each grain's step adds (docs/model.md §8, §15): the
existence density, the particle velocity and the fluid drag on the grains, whose time average is the
particle source term of the mixed-flow model.

The fixed step adds its whole step at the height where it ends, with the drag there; the adaptive
step, long enough to cross several bins, spreads its time along its chord, with the drag impulse of
its own path (impl/adaptive_step.py). The time loop (impl/time_loop.py) works out either impulse.
"""

import math

from ..jit import kernel
from .layout import T_ABOVE, T_BELOW, T_DRAG_TIME, T_TIME, T_U_TIME


@kernel
def spread_along_chord(y0, y1, u0, u1, h, drag, stats, consts):
    """Add a step of h from height y0 to y1 (u from u0 to u1, drag impulse ``drag``) to the
    time-weighted statistics, each bin getting the share of the step spent in it along the chord."""
    totals = stats.totals
    width = consts.height_bin
    totals[T_TIME] += h
    totals[T_U_TIME] += 0.5 * (u0 + u1) * h
    totals[T_DRAG_TIME] += drag
    rise = y1 - y0
    if abs(rise) < 1e-9 * width:  # level: the whole step in the bin of its end, as the fixed step
        add_to_bins(y1, 0.5 * (u0 + u1) * h, h, drag, stats, consts)
        return
    lo = min(y0, y1)
    hi = max(y0, y1)
    origin = consts.drag_bins_origin
    k = math.floor((lo - origin) / width)
    k_end = math.floor((hi - origin) / width)
    while k <= k_end:
        a = max(lo, origin + k * width)
        b = min(hi, origin + (k + 1) * width)
        if b > a:
            fraction = (b - a) / (hi - lo)
            s_mid = (0.5 * (a + b) - y0) / rise  # where along the step the piece's middle is
            u_mid = u0 + s_mid * (u1 - u0)
            add_to_bins(0.5 * (a + b), u_mid * fraction * h, fraction * h, fraction * drag, stats, consts)
        k += 1


@kernel
def add_to_bins(y, u_time, time, drag, stats, consts):
    """A piece of a step spent at height y: its time, ∫u dt and drag impulse into their bins."""
    totals, time_in_bin = stats.totals, stats.time_in_bin
    n_bins = time_in_bin.shape[0]
    n_drag_bins = stats.drag_time_in_bin.shape[0]
    inverse_bin_width = 1.0 / consts.height_bin
    above_origin = (y - consts.drag_bins_origin) * inverse_bin_width
    if 0.0 <= above_origin < n_drag_bins:
        stats.drag_time_in_bin[int(above_origin)] += drag
    if y < 0.0:
        totals[T_BELOW] += time
    else:
        b = int(y * inverse_bin_width)
        if b < n_bins:
            time_in_bin[b] += time
            stats.u_time_in_bin[b] += u_time
        else:
            totals[T_ABOVE] += time
