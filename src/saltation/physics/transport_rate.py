"""Number of moving grains from the bedload transport rate (docs/model.md §11).

Meyer-Peter & Müller ("Swiss formula"): q* = 8 (τ* − τ*c)^1.5, q_B = q* sqrt(R g d³); Einstein-type
relation q_B = ν_b A3 d³ ū_p gives the grains per unit bed area ν_b. Wong & Parker (2006) refitted
Meyer-Peter & Müller's data: q* = 3.97 (τ* − 0.0495)^1.5, the evidence the coupled transport rate is
held against (docs/validation.md).
"""

import math

import numpy as np


def meyer_peter_muller(shields, critical_shields):
    excess = shields - critical_shields
    if excess <= 0:
        return 0.0
    return 8.0 * excess**1.5


# Wong, M. & Parker, G. (2006), Reanalysis and correction of bed-load relation of Meyer-Peter and Müller
# using their own database, J. Hydraul. Eng. 132(11), 1159-1168: their relation with the exponent
# held at Meyer-Peter & Müller's 1.5 (plane bed, no form-drag correction).
WONG_PARKER_COEFFICIENT = 3.97
WONG_PARKER_CRITICAL_SHIELDS = 0.0495


def wong_parker_2006(shields):
    """q* = 3.97 (τ* − 0.0495)^1.5 at Shields number ``shields`` (array or scalar), 0 below 0.0495."""
    excess = np.clip(np.asarray(shields, dtype=float) - WONG_PARKER_CRITICAL_SHIELDS, 0.0, None)
    return WONG_PARKER_COEFFICIENT * excess**1.5


def grains_per_unit_area(
    shields, critical_shields, submerged_specific_gravity, gravity, diameter, shape_factor_3d, mean_particle_velocity
):
    q_star = meyer_peter_muller(shields, critical_shields)
    q_b = q_star * math.sqrt(submerged_specific_gravity * gravity * diameter**3)
    return q_b / (shape_factor_3d * diameter**3 * mean_particle_velocity)


def number_of_moving_grains(grains_per_area, domain_length, slice_width):
    return max(1, int(round(grains_per_area * domain_length * slice_width)))
