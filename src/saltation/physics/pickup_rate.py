"""Pick-up rate of bed grains, Nakagawa & Tsujimoto (1980), the threshold shear of Owen and
Bagnold's closure, and Pähtz & Durán's (2018) transport load: the ways the mixed flow may set the
number of moving grains (docs/model.md §15).

Nakagawa & Tsujimoto: p_s sqrt(d / (R g)) = F0 tau*_f (1 - k tau*_c / tau*_f)^3 with F0 ~ 0.03 and
k ~ 0.7, where tau*_f is the Shields number of the *fluid* shear at the bed; the pick-ups per unit
bed area and time are p_s / (A2 d^2).
"""

import math


def pickup_rate_nakagawa_tsujimoto_1980(fluid_shields, critical_shields, coefficient, threshold_factor):
    """Dimensionless pick-up rate p_s sqrt(d / (R g)); zero at and below k tau*_c."""
    if fluid_shields <= threshold_factor * critical_shields:
        return 0.0
    return coefficient * fluid_shields * (1.0 - threshold_factor * critical_shields / fluid_shields) ** 3


def pickups_per_area_and_time(
    fluid_shields,
    critical_shields,
    coefficient,
    threshold_factor,
    diameter,
    submerged_specific_gravity,
    gravity,
    shape_factor_2d,
):
    """Grains picked up per unit bed area and time [m-2 s-1]: p_s / (A2 d^2)."""
    p_star = pickup_rate_nakagawa_tsujimoto_1980(fluid_shields, critical_shields, coefficient, threshold_factor)
    p_s = p_star / math.sqrt(diameter / (submerged_specific_gravity * gravity))
    return p_s / (shape_factor_2d * diameter**2)


def threshold_shear_stress(critical_shields, fluid_density, submerged_specific_gravity, gravity, diameter):
    """tau_c = tau*_c rho R g d [Pa]: the fluid shear at the bed of Owen's (1964) and Bagnold's closure."""
    return critical_shields * fluid_density * submerged_specific_gravity * gravity * diameter


# Pähtz & Durán (2018, Phys. Rev. Fluids 3, 104302; arXiv:1609.06005): the transport load is
# (tau - tau_t) / mu_b with mu_b the granular friction coefficient (granular shear stress over
# normal-bed pressure) at the base of the transport layer, a near-universal constant of their
# DEM-RANS simulations; 0.63 is the value they report (and use again in Pähtz & Durán 2020, PRL 124,
# 168001).
GRANULAR_FRICTION_PAHTZ_DURAN_2018 = 0.63


def transport_load_pahtz_duran_2018(total_shear, threshold_shear, friction_coefficient):
    """The transport load M g~ = (tau - tau_t) / mu_b [Pa]: the submerged weight of the moving grains
    per unit bed area that the excess shear sustains; zero at and below the threshold."""
    if friction_coefficient <= 0.0:
        raise ValueError(f"granular friction coefficient must be > 0, got {friction_coefficient}")
    return max(total_shear - threshold_shear, 0.0) / friction_coefficient
