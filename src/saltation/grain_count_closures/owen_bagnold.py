"""``coupling_closure: owen_bagnold`` (Owen 1964, Bagnold), the default (docs/model.md §17.24): the
grains take what makes the fluid shear at the bed equal to its threshold tau_c = tau*_c rho R g d.
Needs nothing of the model but its drag."""

import math

FIXED_COUNT = False  # the coupling moves the count until the ratio is 1


def balance_ratio(params, stage, sides, solution) -> float:
    # the grains should take all but tau_c of the shear at the bed
    wanted = solution.total_shear_at_bed - sides.threshold_shear
    return wanted / solution.particle_shear_at_bed if solution.particle_shear_at_bed > 0 else math.inf
