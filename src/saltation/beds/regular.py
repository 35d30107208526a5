"""(ii) Regular bed: one row of touching grains, centres at x = i d, y = 0, set before the run."""

import numpy as np

from .bed import Bed


def build(params, rng) -> Bed:
    d = params.grain_diameter
    n = int(round(params.domain_length_over_d))
    return Bed.stored("regular", d, params.domain_length, d * np.arange(n, dtype=np.float64), np.zeros(n))
