"""``fluid_closure: prandtl_wall``, the paper's reading and the default (docs/model.md §15, "The mixing
length, and why"; the reading of docs/model.md §17.20): a no-slip wall at y_r + k_s/30 that ignores the
grains, and a mixing length from it.

**Reading** (docs/model.md §17.20): one would take Prandtl's l = κ (y − y_r) and want the solution
without particles to be the log law of §4; with the linearly decreasing stress both cannot hold away
from the bed (the pure Prandtl closure gives U' ∝ sqrt(1 − y/h) / (y − y_r)). We use
l = κ (y − y_r) sqrt(1 − y/h), which is Prandtl's length where the grains move (y ≪ h) and makes the
particle-free solution exactly the clear-water log law over the whole depth, so that the correction
ratio mixed / clear water measures the effect of the grains only. Then

    dU/dy = sqrt(τ_f / ρ) / l = (u*/κ) r(y) / (y − y_r),   r(y) = sqrt(max(τ_f, 0) / τ_0(y)),

with τ_0(y) = ρ g I_e (h − y) the clear-water stress and u*² = g h I_e, and U = 0 at y_r + k_s/30.
Integrated in ln(y − y_r) with the trapezoidal rule, which is exact for r ≡ 1.
"""

from __future__ import annotations

import numpy as np

from ..mixed_flow import MixedFlowSolution, common_solution_fields, drag_above, fluid_share_of_stress
from ..profile import profile_grid

# the run file's account of this closure (its "coupling" attribute)
DESCRIPTION = "PSI-cell mixed flow: mixing length kappa (y - y_r) sqrt(1 - y/h) from a wall at y_r + k_s/30"
GRAIN_AWARE = False  # the bed's top layer is in the flow (bed_grain_shear, stress_balance_error)

NAME = "prandtl_wall"


def solve_mixed_flow(params, edges, drag_density) -> MixedFlowSolution:
    """U(y) of the mixed flow for the particle drag ``drag_density`` (N m⁻³) on the height bins ``edges``,
    with the paper's closure (``fluid_closure: prandtl_wall``: a no-slip wall at y_r + k_s/30)."""
    edges = np.asarray(edges, dtype=float)
    drag_density = np.nan_to_num(np.asarray(drag_density, dtype=float))
    rho = params.fluid_density
    g_slope = params.gravity * params.energy_slope
    h = params.flow_depth
    y_r = params.theoretical_bed
    z0 = params.roughness_height / 30.0
    ustar = params.friction_velocity
    y = profile_grid(params)

    clear_stress = rho * g_slope * np.clip(h - y, 0.0, None)
    particle_stress = drag_above(y, edges, drag_density)
    fluid_stress = clear_stress - particle_stress
    ratio = fluid_share_of_stress(y, fluid_stress, clear_stress, h)

    z = y - y_r
    velocity = np.zeros_like(y)
    wet = z > z0
    first = int(np.argmax(wet))
    # from the roughness origin to the first grid point above it, with r at that point
    velocity[first] = ustar / params.von_karman * ratio[first] * np.log(z[first] / z0)
    log_z = np.log(z[first:])
    increments = 0.5 * (ratio[first:-1] + ratio[first + 1 :]) * np.diff(log_z)
    velocity[first + 1 :] = velocity[first] + ustar / params.von_karman * np.cumsum(increments)

    return MixedFlowSolution(**common_solution_fields(params, y, velocity, ratio, fluid_stress, edges, drag_density))


def solve(params, result) -> MixedFlowSolution:
    """The mixed flow of a run's drag alone (each grain's drag spread over its height)."""
    edges, _, spread = result.group.drag_profile(params)
    return solve_mixed_flow(params, edges, spread)
