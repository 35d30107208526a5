"""(i) Temporarily set bed (Tsujimoto & Nakagawa 1984): no stored grains; a contact happens where the
particle centre descends through the collision level y_c = 0.87 d, against a virtual grain placed at
that instant (MODEL.md §6). The virtual grain is drawn in the engine (impl/bed_contact.py); here are
the model's construction and the count of overlapping virtual grains (Fig. 6 of the paper).
"""

import numpy as np

from ..impl.jit import kernel
from .bed import Bed


def build(params, rng) -> Bed:
    d = params.grain_diameter
    return Bed.virtual("temporarily_set", d, params.domain_length, params.collision_level_over_d * d)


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
