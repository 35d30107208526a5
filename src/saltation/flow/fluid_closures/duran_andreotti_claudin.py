"""``fluid_closure: duran_andreotti_claudin`` (docs/model.md §15, "Grain-aware fluid closures"; a
reading of the mixing length, docs/model.md §17.20): the mixing length of Duran, Andreotti & Claudin
(2012, Phys. Fluids 24, 103306),

    dl/dy = kappa [1 - exp(-sqrt(U l / (R_c nu)))],   R_c = 7,

from l = 0 at the top of the dense bed (l = 0 inside it, as in Li & Sawamoto's): a van Driest-like
damping by the local Reynolds number U l / nu, so that the hydrodynamic roughness emerges from the flow
through the grains of the top layer instead of being set. Solved by the volume-averaged balance
(flow/volume_averaged_flow.py, flow/grain_aware_mixed_flow.py), with Picard iteration on l(U).
"""

import math

import numpy as np

from ..grain_aware_mixed_flow import grain_aware_mixed_flow_of_run
from ..volume_averaged_flow import KAPPA

# the run file's account of this closure (its "coupling" attribute)
DESCRIPTION = (
    "volume-averaged mixed flow into the bed's top layer: Duran, Andreotti & Claudin "
    "(2012) mixing length, hindered bed drag"
)
GRAIN_AWARE = True  # the bed's top layer is in the flow (bed_grain_shear, stress_balance_error)

NAME = "duran_andreotti_claudin"
# R_c of Duran, Andreotti & Claudin's (2012) mixing length: the van Driest-like damping, R_c = 7.
DURAN_RC = 7.0


def duran_andreotti_claudin_mixing_length(y, velocity, viscosity, rc=DURAN_RC, kappa=KAPPA):
    """l(y) from dl/dy = kappa [1 - exp(-sqrt(U l / (R_c nu)))], l(y_0) = 0, on the nodes ``y``.

    l = 0 solves it too (the right side vanishes there); the physical branch grows as
    l = (kappa a y / 2)^2 with a = sqrt(U / (R_c nu)). It is integrated in s = sqrt(l),
    ds/dy = kappa [1 - exp(-a s)] / (2 s), whose right side tends to kappa a / 2 at s = 0, with
    Heun's method."""
    y = np.asarray(y, dtype=float)
    a = np.sqrt(np.clip(np.asarray(velocity, dtype=float), 0.0, None) / (rc * viscosity))

    def slope(s, a_here):
        x = a_here * s
        return 0.5 * kappa * a_here if x < 1e-8 else kappa * -math.expm1(-x) / (2 * s)

    a = a.tolist()
    steps = np.diff(y).tolist()
    s = [0.0]
    for i, dy in enumerate(steps):
        k1 = slope(s[i], a[i])
        k2 = slope(s[i] + dy * k1, a[i + 1])
        s.append(s[i] + 0.5 * dy * (k1 + k2))
    return np.square(s)


def mixing_length_law(y, phi, *, dense_bed_top, viscosity, phi_max, kappa):
    """l at the faces between the nodes ``y`` as a function of U, 0 inside the dense bed."""
    n = len(y)
    start = int(np.searchsorted(y, dense_bed_top))  # l = 0 inside the dense bed, as Li & Sawamoto's

    def faces(velocity):
        nodes = np.zeros(n)
        nodes[start:] = duran_andreotti_claudin_mixing_length(y[start:], velocity[start:], viscosity, DURAN_RC, kappa)
        return 0.5 * (nodes[1:] + nodes[:-1])

    return faces


def solve(params, result):
    return grain_aware_mixed_flow_of_run(params, result, NAME, mixing_length_law)
