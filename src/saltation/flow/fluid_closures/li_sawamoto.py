"""``fluid_closure: li_sawamoto`` (docs/model.md §15, "Grain-aware fluid closures"; a reading of the
mixing length, docs/model.md §17.20): the mixing length of Li & Sawamoto (1995) as YADE's
HydroForceEngine uses it (Maurin et al. 2015, Phys. Fluids 27, 113302),

    l(y) = kappa int_bottom^y (phi_max - phi)/phi_max dy',

phi clamped to phi_max below the top of the dense bed, so l = 0 inside it: the mixing length grows
only through the fluid's share of the volume. Solved by the volume-averaged balance
(flow/volume_averaged_flow.py, flow/grain_aware_mixed_flow.py).
"""

import numpy as np

from ..grain_aware_mixed_flow import grain_aware_mixed_flow_of_run
from ..volume_averaged_flow import KAPPA, PHI_MAX

# the run file's account of this closure (its "coupling" attribute)
DESCRIPTION = (
    "volume-averaged mixed flow into the bed's top layer: Li & Sawamoto mixing length, hindered bed "
    "drag (Maurin et al. 2015)"
)
GRAIN_AWARE = True  # the bed's top layer is in the flow (bed_grain_shear, stress_balance_error)

NAME = "li_sawamoto"


def li_sawamoto_mixing_length(y, phi, phi_max=PHI_MAX, kappa=KAPPA):
    """l(y) = kappa int_{y_0}^y (phi_max - min(phi, phi_max)) / phi_max dy' on the nodes ``y`` (trapezoidal
    rule, exact for piecewise-linear phi); ``phi`` clamped to phi_max by the caller below the dense bed."""
    y = np.asarray(y, dtype=float)
    free = (phi_max - np.minimum(np.asarray(phi, dtype=float), phi_max)) / phi_max
    return kappa * np.concatenate([[0.0], np.cumsum(0.5 * (free[1:] + free[:-1]) * np.diff(y))])


def mixing_length_law(y, phi, *, dense_bed_top, viscosity, phi_max, kappa):
    """l at the faces between the nodes ``y``, whatever U: it depends on the solid fraction alone."""
    nodes = li_sawamoto_mixing_length(y, phi, phi_max, kappa)
    faces = 0.5 * (nodes[1:] + nodes[:-1])
    return lambda velocity: faces


def solve(params, result):
    return grain_aware_mixed_flow_of_run(params, result, NAME, mixing_length_law)
