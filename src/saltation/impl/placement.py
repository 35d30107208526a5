"""The overlap test of the group stage's initial placement (simulation.initial_group_state): which
candidate centres keep one diameter from every grain placed before them, the x distance taken
periodically. The numpy version built a candidates × placed matrix per batch and was a third of a
coupled run's time; this loop stops at the first overlap. Compiled without fastmath, so that it
decides exactly as the numpy expression did (the same operations, none fused or reordered)."""

import numpy as np

from ..jit import kernel_exact


@kernel_exact
def clear_of_placed(ok, x, y, placed_x, placed_y, k, period, diameter):
    """Set ok[c] False for each candidate c (with ok[c] True) within one diameter of one of the
    first ``k`` placed grains."""
    d2 = diameter * diameter
    for c in range(x.shape[0]):
        if not ok[c]:
            continue
        for j in range(k):
            dx = placed_x[j] - x[c]
            dx -= period * np.floor(dx / period + 0.5)
            dy = placed_y[j] - y[c]
            if dx * dx + dy * dy < d2:
                ok[c] = False
                break
