"""Fig. 6 of the paper: in the temporarily-set model, virtual grains of contacts close in space and
time can overlap, an arrangement no real 2-D bed can have. Counted after the run from the records
of the virtual grains; what counts as an overlap is the reading of docs/model.md §17.18."""

import numpy as np

from ..jit import kernel


@kernel
def count_virtual_grain_overlaps(times, xs, ys, memory, diameter, period):
    """Pairs of virtual grains placed within ``memory`` seconds of each other whose centres are
    closer than one diameter: an arrangement no real 2-D bed can have (Fig. 6).

    ``times`` must be sorted. Returns (overlapping pairs, grains overlapping at least one other).
    """
    n = times.shape[0]
    pairs = 0
    overlapping = np.zeros(n, dtype=np.bool_)
    limit = diameter * diameter * (1.0 - 1e-9)
    for i in range(n):
        j = i + 1
        while j < n and times[j] - times[i] <= memory:
            dx = xs[j] - xs[i]
            dx -= period * np.floor(dx / period + 0.5)
            dy = ys[j] - ys[i]
            if dx * dx + dy * dy < limit:
                pairs += 1
                overlapping[i] = True
                overlapping[j] = True
            j += 1
    return pairs, int(overlapping.sum())
