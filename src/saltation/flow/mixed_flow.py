"""Mixed flow: the fluid velocity profile with the particle drag as a momentum sink (docs/model.md §15),
after the PSI-cell model of Gotoh, Tsujimoto & Nakagawa (1992).

Steady, uniform, 1-D in y. Momentum: dτ_f/dy = −ρ g I_e + F_p(y), τ_f(h) = 0, so

    τ_f(y) = ρ g I_e (h − y) − ∫_y^h F_p dy'.

Closure: a mixing length. **Reading** (docs/model.md §17.20): one would take Prandtl's l = κ (y − y_r) and want the
solution without particles to be the log law of §4; with the linearly decreasing stress both cannot
hold away from the bed (the pure Prandtl closure gives U' ∝ sqrt(1 − y/h) / (y − y_r)). We use
l = κ (y − y_r) sqrt(1 − y/h), which is Prandtl's length where the grains move (y ≪ h) and makes the
particle-free solution exactly the clear-water log law over the whole depth, so that the correction
ratio mixed / clear water measures the effect of the grains only. Then

    dU/dy = sqrt(τ_f / ρ) / l = (u*/κ) r(y) / (y − y_r),   r(y) = sqrt(max(τ_f, 0) / τ_0(y)),

with τ_0(y) = ρ g I_e (h − y) the clear-water stress and u*² = g h I_e, and U = 0 at y_r + k_s/30.
Integrated in ln(y − y_r) with the trapezoidal rule, which is exact for r ≡ 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.solid_fraction import bed_top_layer_centres, moving_grain_solid_fraction, spheres_solid_fraction_at
from . import fluid_closures as fc
from .profile import FlowProfile, profile_grid


@dataclass(frozen=True)
class MixedFlowSolution:
    profile: FlowProfile
    fluid_shear: np.ndarray  # τ_f(y) on the profile grid [Pa]
    particle_drag: np.ndarray  # F_p(y) on the profile grid [N m-3]
    bed_height: float  # y_r + k_s/30, where U = 0
    fluid_shear_at_bed: float  # τ_f at bed_height [Pa]
    particle_shear_at_bed: float  # ∫_bed^h F_p dy [Pa]
    total_shear_at_bed: float  # ρ g I_e (h − bed_height) [Pa]
    fluid_closure: str = "prandtl_wall"  # parameters.fluid_closure
    # the grain-aware closures only (flow/fluid_closures.py): the drag on the bed's resting grains per
    # unit bed area [Pa], the largest |tau_f + tau_p - rho u*^2 (1 - y/h)| / rho u*^2 over the heights
    # above the dense bed, the solid fractions on the profile grid and the solver's own solution
    bed_grain_shear: float = 0.0
    stress_balance_error: float = float("nan")
    solid_fraction_moving: np.ndarray | None = None
    solid_fraction_bed: np.ndarray | None = None
    volume_averaged: object | None = None

    @property
    def fluid_share_at_bed(self) -> float:
        """Fluid shear at the bed relative to the total shear there, ρ g I_e (h − y_bed); the
        output's ``fluid_bed_shear_fraction`` is relative to ρ u*² instead (1.5 % larger)."""
        return self.fluid_shear_at_bed / self.total_shear_at_bed


def drag_above(y, edges, drag_density):
    """∫_y^∞ F_p dy' for F_p piecewise constant on the bins ``edges`` (exact: the running integral of
    a piecewise-constant function is piecewise linear between the edges)."""
    running = np.concatenate([[0.0], np.cumsum(drag_density * np.diff(edges))])
    return running[-1] - np.interp(np.asarray(y, dtype=float), edges, running)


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

    return MixedFlowSolution(**_common_solution(params, y, velocity, ratio, fluid_stress, edges, drag_density))


def fluid_share_of_stress(y, fluid_stress, clear_stress, h):
    """r(y) = sqrt(max(tau_f, 0) / tau_0): the fluid friction velocity over u* at each height (1 at
    and above the surface), which scales the turbulence option's intensities."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(clear_stress > 0, np.sqrt(np.clip(fluid_stress, 0.0, None) / clear_stress), 1.0)
    return np.where(y >= h, 1.0, ratio)


def _common_solution(params, y, velocity, ratio, fluid_stress, edges, drag_density) -> dict:
    """The fields every closure's solution shares, the shears at the paper's bed height y_r + k_s/30
    included (the grain-count closures balance there whatever the fluid closure)."""
    rho = params.fluid_density
    g_slope = params.gravity * params.energy_slope
    bed = params.theoretical_bed + params.roughness_height / 30.0
    particle_at_bed = float(drag_above(np.array([bed]), edges, drag_density)[0])
    total_at_bed = rho * g_slope * (params.flow_depth - bed)
    return dict(
        profile=FlowProfile(
            y=y, velocity=velocity, name="mixed_flow", fluid_friction_velocity=params.friction_velocity * ratio
        ),
        fluid_shear=fluid_stress,
        particle_drag=_bins_on_grid(y, edges, drag_density),
        bed_height=float(bed),
        fluid_shear_at_bed=float(total_at_bed - particle_at_bed),
        particle_shear_at_bed=particle_at_bed,
        total_shear_at_bed=float(total_at_bed),
    )


def _bins_on_grid(y, edges, values):
    k = np.searchsorted(edges, y, side="right") - 1
    inside = (k >= 0) & (k < len(values))
    return np.where(inside, values[np.clip(k, 0, len(values) - 1)], 0.0)


def solve_mixed_flow_of_run(params, result) -> MixedFlowSolution:
    """The mixed flow a run's grains imply, with the fluid closure ``params.fluid_closure``: the paper's
    (``prandtl_wall``, from the run's drag alone) or a grain-aware one (flow/fluid_closures.py), which
    also needs the moving grains' solid fraction (from the run's occupancy) and the bed's top layer."""
    edges, _, spread = result.group.drag_profile(params)
    closure = params.fluid_closure
    if closure == "prandtl_wall":
        return solve_mixed_flow(params, edges, spread)
    st = result.group.statistics
    bed_area = params.domain_length * params.slice_width
    phi_edges, phi_moving = moving_grain_solid_fraction(
        st.height_edges, st.time_in_bin, st.duration, params.grain_diameter, bed_area
    )
    return solve_grain_aware_mixed_flow(
        params, edges, spread, phi_edges, phi_moving, bed_top_layer_centres(result.bed, params), closure
    )


def solve_grain_aware_mixed_flow(
    params, edges, drag_density, phi_edges, phi_moving, bed_centres, closure
) -> MixedFlowSolution:
    """The mixed flow of a grain-aware closure: the volume-averaged momentum balance solved implicitly
    from half a diameter inside the dense bed (below the bed's top layer's mean centre height) to the
    surface (flow/fluid_closures.py), returned on the engine's profile grid."""
    edges = np.asarray(edges, dtype=float)
    drag_density = np.nan_to_num(np.asarray(drag_density, dtype=float))
    rho = params.fluid_density
    g_slope = params.gravity * params.energy_slope
    h = params.flow_depth
    d = params.grain_diameter
    ustar = params.friction_velocity
    bed_area = params.domain_length * params.slice_width
    bed_centres = np.asarray(bed_centres, dtype=float)
    dense_top = float(np.mean(bed_centres)) if bed_centres.size else 0.0
    # no bed grains: a bed of no porosity, a no-slip wall at the datum
    depth_into_bed = fc.DEPTH_INTO_BED_OVER_D * d if bed_centres.size else 0.0
    nodes = fc.solver_grid(dense_top - depth_into_bed, dense_top, h, d, params.kinematic_viscosity / ustar)
    phi_bed = spheres_solid_fraction_at(nodes, bed_centres, d, bed_area) if bed_centres.size else np.zeros_like(nodes)
    # the dense bed below the top layer's mean centre height, and no part of the top layer denser than it
    phi_bed = np.where(nodes < dense_top, fc.PHI_MAX, np.minimum(phi_bed, fc.PHI_MAX))
    phi_mov = _bins_on_grid(nodes, np.asarray(phi_edges, float), np.asarray(phi_moving, float))
    bounds = np.concatenate([[nodes[0]], 0.5 * (nodes[1:] + nodes[:-1]), [nodes[-1]]])
    drag_cells = -np.diff(drag_above(bounds, edges, drag_density))
    flow = fc.solve_volume_averaged_flow(
        nodes,
        closure,
        phi_bed,
        phi_mov,
        drag_cells,
        rho=rho,
        g_slope=g_slope,
        depth=h,
        viscosity=params.kinematic_viscosity,
        diameter=d,
        drag_coefficient_inf=params.drag_coefficient_inf,
        dense_bed_top=dense_top,
        friction_velocity=ustar,
    )
    y = profile_grid(params)
    velocity = np.interp(y, flow.y, flow.velocity)
    fluid_stress = np.interp(y, np.concatenate([flow.faces, [h]]), np.concatenate([flow.fluid_shear, [0.0]]))
    clear_stress = rho * g_slope * np.clip(h - y, 0.0, None)
    ratio = fluid_share_of_stress(y, fluid_stress, clear_stress, h)
    # the bed height of the grain-count closures stays the paper's, y_r + k_s/30: the shear the fluid
    # delivers to the bed there is its stress plus the drag on the bed grains above it
    return MixedFlowSolution(
        **_common_solution(params, y, velocity, ratio, fluid_stress, edges, drag_density),
        fluid_closure=closure,
        bed_grain_shear=float(flow.bed_drag_above[0]),
        stress_balance_error=fc.stress_balance_error(flow, rho, g_slope, h, ustar, above=dense_top),
        solid_fraction_moving=_bins_on_grid(y, np.asarray(phi_edges, float), np.asarray(phi_moving, float)),
        solid_fraction_bed=spheres_solid_fraction_at(y, bed_centres, d, bed_area),
        volume_averaged=flow,
    )
