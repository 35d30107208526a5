"""``coupling_closure: pahtz_duran`` (Pähtz & Durán 2018, "the granular-friction count"; docs/model.md §15;
one of the grain counts of docs/model.md §17.24): the moving grains' submerged weight per unit bed area is
(tau_b - tau_c) / mu_b, mu_b the granular friction at the base of the transport layer and
tau_b = rho g I_e (h - y_bed) the total shear at the mixed flow's bed, as the Owen-Bagnold count takes
it (a little less than rho u*^2: 6 % at tau* 0.06, 1 % at 0.5). Needs nothing of the model's flow: the
count follows from the total shear."""

import math

from ..physics.pickup_rate import transport_load_pahtz_duran_2018


def granular_friction_count(params, total_shear: float, threshold: float) -> float:
    """Moving grains in the domain whose submerged weight per unit bed area is Pähtz & Durán's
    transport load (tau - tau_t) / mu_b (not rounded)."""
    load = transport_load_pahtz_duran_2018(total_shear, threshold, params.granular_friction_coefficient)
    submerged_weight = (
        params.submerged_specific_gravity
        * params.fluid_density
        * params.gravity
        * params.shape_factor_3d
        * params.grain_diameter**3
    )
    return load * params.domain_length * params.slice_width / submerged_weight


FIXED_COUNT = False  # the coupling moves the count until the ratio is 1


def balance_ratio(params, stage, sides, solution) -> float:
    wanted = granular_friction_count(params, solution.total_shear_at_bed, sides.threshold_shear)
    found = stage.statistics.mean_grains()
    return wanted / found if found > 0 else math.inf
