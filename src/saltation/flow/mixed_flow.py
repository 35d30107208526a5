"""The mixed flow: the fluid velocity profile with the particle drag as a momentum sink (docs/model.md
§15), after the PSI-cell model of Gotoh, Tsujimoto & Nakagawa (1992). What every fluid closure's
solution holds and the pieces they share; each closure is one module of flow/fluid_closures/.

Steady, uniform, 1-D in y. Momentum: dτ_f/dy = −ρ g I_e + F_p(y), τ_f(h) = 0, so

    τ_f(y) = ρ g I_e (h − y) − ∫_y^h F_p dy'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .profile import FlowProfile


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
    # the grain-aware closures only (flow/fluid_closures/): the drag on the bed's resting grains per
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


def fluid_share_of_stress(y, fluid_stress, clear_stress, h):
    """r(y) = sqrt(max(tau_f, 0) / tau_0): the fluid friction velocity over u* at each height (1 at
    and above the surface), which scales the turbulence option's intensities."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(clear_stress > 0, np.sqrt(np.clip(fluid_stress, 0.0, None) / clear_stress), 1.0)
    return np.where(y >= h, 1.0, ratio)


def common_solution_fields(params, y, velocity, ratio, fluid_stress, edges, drag_density) -> dict:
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
        particle_drag=bins_on_grid(y, edges, drag_density),
        bed_height=float(bed),
        fluid_shear_at_bed=float(total_at_bed - particle_at_bed),
        particle_shear_at_bed=particle_at_bed,
        total_shear_at_bed=float(total_at_bed),
    )


def bins_on_grid(y, edges, values):
    k = np.searchsorted(edges, y, side="right") - 1
    inside = (k >= 0) & (k < len(values))
    return np.where(inside, values[np.clip(k, 0, len(values) - 1)], 0.0)
