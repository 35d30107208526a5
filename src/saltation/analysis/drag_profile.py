"""The particle drag profile F_p(y) spread over the height each grain occupies (docs/model.md §15; the
reading of docs/model.md §17.21).

The kernel bins each grain's drag at its centre. A grain of diameter d spans [y_c - d/2, y_c + d/2],
and the fluid it exchanges momentum with is the fluid around all of it: binning at the centre puts a
step into the fluid stress tau_f within half a diameter. Spreading the drag over the slabs the grain
occupies, in proportion to the sphere's volume in each (pi (r^2 - z^2) dz / (4/3 pi r^3)), removes it.
It is a convolution of the centre-binned profile with that kernel, so it keeps the total exactly.
"""

from __future__ import annotations

import numpy as np


def sphere_volume_below(z, radius):
    """Fraction of a sphere's volume below height z relative to its centre (0 at -r, 1 at +r)."""
    z = np.clip(np.asarray(z, dtype=float), -radius, radius)
    return 0.5 + (3 * radius**2 * z - z**3) / (4 * radius**3)


def spread_over_grain_height(edges, centre_density, diameter):
    """F_p on ``edges`` extended by d/2 on both sides, from the drag density binned at the grain
    centres on ``edges`` (each bin's drag taken at its centre height). Returns (new_edges, density)."""
    edges = np.asarray(edges, dtype=float)
    width = edges[1] - edges[0]
    pad = int(np.ceil(0.5 * diameter / width))
    new_edges = edges[0] + width * np.arange(-pad, len(edges) + pad)
    centres = 0.5 * (edges[:-1] + edges[1:])
    amount = np.asarray(centre_density, dtype=float) * np.diff(edges)  # drag per bin (density x width)
    below = sphere_volume_below(new_edges[None, :] - centres[:, None], 0.5 * diameter)
    shares = np.diff(below, axis=1)  # each source bin's share of every new bin; rows sum to 1
    spread = amount @ shares
    return new_edges, spread / np.diff(new_edges)
