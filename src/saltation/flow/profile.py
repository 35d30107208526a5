"""A flow profile is U(y) tabulated on a uniform grid in y: the one form the engine understands.

The clear-water log law (docs/model.md §4) is one such profile; the mixed-flow profile of the two-way
coupling (docs/model.md §15) is another, built on the same grid. The turbulence option's intensities
are scaled by the fluid friction velocity of each height (the reading of docs/model.md §17.27).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..impl.layout import EddyTable, FlowTable
from ..physics.log_law import log_law_velocity
from ..physics.turbulence import lagrangian_time_scale, nezu_nakagawa_intensities, reynolds_stress_correlation


@dataclass(frozen=True)
class FlowProfile:
    y: np.ndarray  # uniform grid of heights above the bed datum [m]
    velocity: np.ndarray  # U(y) [m/s]
    name: str
    # u_f(y) = sqrt(tau_f / (rho (1 - y/h))): the friction velocity of the fluid shear at each height,
    # which scales the turbulence (u* everywhere in clear water; None means that)
    fluid_friction_velocity: np.ndarray | None = None

    def __post_init__(self):
        y = np.asarray(self.y, dtype=np.float64)
        u = np.asarray(self.velocity, dtype=np.float64)
        if y.ndim != 1 or y.shape != u.shape or y.size < 2:
            raise ValueError("a flow profile needs matching 1-D arrays y and U with at least two points")
        steps = np.diff(y)
        if not np.allclose(steps, steps[0], rtol=1e-9, atol=0):
            raise ValueError("a flow profile must be tabulated on a uniform grid in y")
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "velocity", u)
        if self.fluid_friction_velocity is not None:
            object.__setattr__(self, "fluid_friction_velocity", np.asarray(self.fluid_friction_velocity, float))

    @property
    def y0(self) -> float:
        return float(self.y[0])

    @property
    def dy(self) -> float:
        return float(self.y[1] - self.y[0])

    def __call__(self, y):
        return np.interp(y, self.y, self.velocity)


def kernel_tables(profile: FlowProfile, params) -> tuple[FlowTable, EddyTable | None]:
    """The tables the kernels interpolate: U(y), and on the same grid the eddies' statistics of the
    turbulence option (physics/turbulence.py), None without it; zero intensities where U = 0."""
    y = profile.y
    flow = FlowTable(profile.y0, 1.0 / profile.dy, profile.velocity)
    if params.turbulence == "none":
        return flow, None
    h = params.flow_depth
    u_f = profile.fluid_friction_velocity
    if u_f is None:
        u_f = np.full_like(y, params.friction_velocity)
    intensities = params.turbulence_intensity_u, params.turbulence_intensity_v
    sigma_u, sigma_v = nezu_nakagawa_intensities(y / h, u_f, *intensities)
    wet = profile.velocity > 0  # no eddies below the roughness origin, where the log law's U is 0
    sigma_u, sigma_v = np.where(wet, sigma_u, 0.0), np.where(wet, sigma_v, 0.0)
    correlation = reynolds_stress_correlation(y / h, *intensities)
    above_origin = np.clip(y - params.theoretical_bed, 0.0, None)
    eddy_size = params.von_karman * above_origin
    lifetime = lagrangian_time_scale(above_origin, sigma_v, params.von_karman, params.eddy_lifetime_coefficient)
    return flow, EddyTable(sigma_u, sigma_v, correlation, lifetime, eddy_size)


def profile_grid(params) -> np.ndarray:
    """From the theoretical bed to the flow depth (at least a few diameters above the bed)."""
    top = max(params.flow_depth, params.theoretical_bed + 4 * params.grain_diameter)
    return np.linspace(params.theoretical_bed, top, params.flow_table_points)


def clear_water_profile(params) -> FlowProfile:
    y = profile_grid(params)
    u = log_law_velocity(
        y,
        params.friction_velocity,
        params.von_karman,
        params.roughness_height,
        params.theoretical_bed,
        params.flow_depth,
    )
    return FlowProfile(y=y, velocity=u, name="clear_water_log_law")


def still_water_profile(params) -> FlowProfile:
    y = profile_grid(params)
    return FlowProfile(y=y, velocity=np.zeros_like(y), name="still_water")
