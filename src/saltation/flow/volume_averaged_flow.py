"""The volume-averaged momentum balance of the grain-aware fluid closures (docs/model.md §15,
"Grain-aware fluid closures"; docs/mixed_flow.md): the flow reaches into the top layer of the bed, and
the closure (flow/fluid_closures/li_sawamoto.py, duran_andreotti_claudin.py) gives only its mixing
length l, as a function of U.

All solve the same steady, uniform, 1-D momentum balance over the whole depth, bed top layer included,

    d tau_f / dy = -rho g I_e + F_p(y) + F_b(y),   tau_f = rho (nu + nu_t) dU/dy,   nu_t = l^2 |dU/dy|,

with U = 0 at the bottom of the domain (half a diameter into the dense bed) and tau_f = 0 at y = h.
F_p is the moving grains' measured, time-averaged drag (explicit); F_b the drag on the resting grains
of the bed, F_b = beta(y) U with beta = (3/4) rho phi_b (C_D_inf |U| + 24 nu / d) / d (1 - phi)^-n (the
engine's drag law, eq. (5), on grains at rest, with Richardson & Zaki's hindrance), which the solver
treats implicitly. The finite-volume scheme is conservative: the stress at every face is exactly the
weight of the fluid above less the grains' drag above, so tau_f + tau_p = rho u*^2 (1 - y/h) holds at
the converged solution to the Picard tolerance (``stress_balance_error``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_banded

# kappa of the grain-aware closures: Maurin et al. (2015) and Duran, Andreotti & Claudin (2012) both
# take von Karman's constant as 0.41 (the paper's log law of §4 uses 0.4, ``von_karman``).
KAPPA = 0.41
# phi_max: random close packing of equal spheres, 0.64 (Scott & Kilgour 1969), the value of Maurin et
# al. (2015) for their 3-D bed (0.51 in their quasi-2-D Frey case): the dense bed's solid fraction.
PHI_MAX = 0.64
# The hindrance exponent of the drag on a grain among others, (1 - phi)^-3.1: Richardson & Zaki
# (1954) as used by Maurin et al. (2015) (their n = 3.1).
HINDRANCE_EXPONENT = 3.1


# numerics of the solver (not physics): grid and Picard iteration
DEPTH_INTO_BED_OVER_D = 0.5  # the domain reaches this far below the dense bed's top
FINE_SPACING_OVER_D = 0.01  # in the bed's top layer
COARSE_SPACING_OVER_D = 0.025  # above it
FIRST_SPACING_OVER_VISCOUS = 0.2  # next to a wall: this fraction of nu / u*
GROWTH = 1.05
PICARD_TOLERANCE = 1e-9  # in u*
PICARD_MAX_ITERATIONS = 2000
PICARD_RELAXATION = 0.5


def richardson_zaki_hindrance(phi, exponent=HINDRANCE_EXPONENT):
    """(1 - phi)^-n: the drag on a grain among others over the drag on a lone grain (Richardson & Zaki 1954)."""
    return (1.0 - np.clip(np.asarray(phi, dtype=float), 0.0, 0.99)) ** (-exponent)


def resting_grain_drag_coefficient(phi_bed, phi, speed, diameter, viscosity, drag_coefficient_inf, rho):
    """beta of F_b = beta U: the drag per unit volume on resting grains of solid fraction ``phi_bed``,
    (3/4) rho phi_b C_D |U| U / d (1 - phi)^-n with the engine's C_D = C_D_inf + 24 / Re, Re = |U| d / nu, so
    C_D |U| = C_D_inf |U| + 24 nu / d exactly."""
    cd_speed = drag_coefficient_inf * np.abs(speed) + 24.0 * viscosity / diameter
    return 0.75 * rho * np.asarray(phi_bed, float) * cd_speed / diameter * richardson_zaki_hindrance(phi)


@dataclass(frozen=True)
class VolumeAveragedFlow:
    y: np.ndarray  # nodes [m]
    velocity: np.ndarray  # U at the nodes [m/s]
    faces: np.ndarray  # midpoints between nodes [m]
    fluid_shear: np.ndarray  # tau_f = rho (nu + nu_t) dU/dy at the faces [Pa]
    grain_drag_above: np.ndarray  # the moving grains' drag above each face [Pa]
    bed_drag_above: np.ndarray  # the bed grains' drag above each face [Pa]
    mixing_length: np.ndarray  # at the faces [m]
    picard_iterations: int
    picard_change: float  # last change of U over u*

    def total_above(self, rho, g_slope, depth):
        return rho * g_slope * (depth - self.faces)


def solver_grid(bottom, wall, top, diameter, viscous_length):
    """Nodes from ``bottom`` to ``top``: uniform fine spacing up to ``wall`` (the dense bed's top), then
    from a first spacing of a fraction of the viscous length, growing geometrically to the coarse
    spacing (so that a wall's viscous sublayer is resolved when the bed has no top layer)."""
    fine = FINE_SPACING_OVER_D * diameter
    coarse = COARSE_SPACING_OVER_D * diameter
    below = np.linspace(bottom, wall, max(2, int(math.ceil((wall - bottom) / fine)) + 1)) if wall > bottom else []
    nodes = list(below) if len(below) else [wall]
    step = min(fine, FIRST_SPACING_OVER_VISCOUS * viscous_length)
    y = nodes[-1]
    while y + step < top:
        y += step
        nodes.append(y)
        step = min(coarse, step * GROWTH)
    if top - nodes[-1] < 0.25 * step:
        nodes[-1] = top
    else:
        nodes.append(top)
    return np.asarray(nodes, dtype=float)


def solve_volume_averaged_flow(
    y,
    mixing_length_law,
    phi_bed,
    phi_moving,
    drag_cell_integral,
    *,
    rho,
    g_slope,
    depth,
    viscosity,
    diameter,
    drag_coefficient_inf,
    dense_bed_top,
    friction_velocity,
    phi_max=PHI_MAX,
    kappa=KAPPA,
    initial_velocity=None,
    closure_name="fluid",
) -> VolumeAveragedFlow:
    """The implicit finite-volume solution on the nodes ``y`` (y[0]: U = 0; y[-1] = h: tau_f = 0).

    ``phi_bed``, ``phi_moving``: solid fractions at the nodes; ``drag_cell_integral``: the moving grains'
    drag integrated over each node's control volume [Pa] (explicit sink); ``mixing_length_law``: the
    closure's (flow/fluid_closures/), which returns l at the faces as a function of U. Picard iteration
    on nu_t (and on the bed drag's |U| and on an l(U)) with under-relaxation of U."""
    y = np.asarray(y, dtype=float)
    n = len(y)
    faces = 0.5 * (y[1:] + y[:-1])
    gaps = np.diff(y)
    # control volumes: node i spans [face_(i-1), face_i]; the last one ends at y[-1] = h
    bounds = np.concatenate([[y[0]], faces, [y[-1]]])
    widths = np.diff(bounds)
    gravity = rho * g_slope * widths
    phi = np.clip(np.asarray(phi_bed, float) + np.asarray(phi_moving, float), 0.0, None)
    phi = np.where(y < dense_bed_top, phi_max, np.minimum(phi, phi_max))  # no layer denser than the dense bed
    face_length = mixing_length_law(
        y, phi, dense_bed_top=dense_bed_top, viscosity=viscosity, phi_max=phi_max, kappa=kappa
    )
    source = gravity - np.asarray(drag_cell_integral, float)
    u = np.zeros(n) if initial_velocity is None else np.asarray(initial_velocity, float).copy()
    if initial_velocity is None:
        # a start: the log law of kappa above the dense bed's top with a roughness of d/30
        z = np.clip(y - dense_bed_top, 0.0, None)
        u = friction_velocity / kappa * np.log1p(30 * z / diameter)
    change = math.inf
    iterations = 0
    for iterations in range(1, PICARD_MAX_ITERATIONS + 1):
        gradient = np.diff(u) / gaps
        length = face_length(u)
        conductance = rho * (viscosity + length**2 * np.abs(gradient)) / gaps  # at the faces
        beta = resting_grain_drag_coefficient(phi_bed, phi, u, diameter, viscosity, drag_coefficient_inf, rho) * widths
        # rows i = 1..n-1: -K_(i-1) U_(i-1) + (K_(i-1) + K_i + beta_i) U_i - K_i U_(i+1) = S_i, K_(n-1) = 0
        k_below = conductance  # K_(i-1) for row i = 1..n-1
        k_above = np.concatenate([conductance[1:], [0.0]])
        diagonal = k_below + k_above + beta[1:]
        bands = np.zeros((3, n - 1))
        bands[0, 1:] = -k_above[:-1]
        bands[1] = diagonal
        bands[2, :-1] = -k_below[1:]
        solved = np.concatenate([[0.0], solve_banded((1, 1), bands, source[1:])])
        change = float(np.max(np.abs(solved - u)) / friction_velocity)
        u = solved if iterations == 1 else (1 - PICARD_RELAXATION) * u + PICARD_RELAXATION * solved
        if change < PICARD_TOLERANCE:
            u = solved
            break
    else:
        # not silent: the stress balance of an unconverged profile is off, and the run file records
        # both (stress_balance_error; the warning reaches the run's log)
        warnings.warn(
            f"the {closure_name} closure's Picard iteration stopped at "
            f"{PICARD_MAX_ITERATIONS} iterations with the profile still changing by {change:.2e} u* "
            f"(tolerance {PICARD_TOLERANCE:g} u*)",
            RuntimeWarning,
            stacklevel=2,
        )
    # the stress of the converged solution and the drag above each face, as the scheme balances them
    gradient = np.diff(u) / gaps
    length = face_length(u)
    fluid_shear = rho * (viscosity + length**2 * np.abs(gradient)) * gradient
    bed_drag = resting_grain_drag_coefficient(phi_bed, phi, u, diameter, viscosity, drag_coefficient_inf, rho)
    bed_cells = bed_drag * u * widths
    above = lambda cells: np.cumsum(cells[::-1])[::-1][1:]  # noqa: E731  (sum over the nodes above each face)
    return VolumeAveragedFlow(
        y=y,
        velocity=u,
        faces=faces,
        fluid_shear=fluid_shear,
        grain_drag_above=above(np.asarray(drag_cell_integral, float)),
        bed_drag_above=above(bed_cells),
        mixing_length=length,
        picard_iterations=iterations,
        picard_change=change,
    )


def stress_balance_error(flow: VolumeAveragedFlow, rho, g_slope, depth, friction_velocity, above=None):
    """max over the faces (above ``above``) of |tau_f + tau_p - rho u*^2 (1 - y/h)| / (rho u*^2), tau_p
    the drag of all grains (moving and bed) above the face."""
    total = rho * g_slope * (depth - flow.faces)
    residual = flow.fluid_shear + flow.grain_drag_above + flow.bed_drag_above - total
    mask = np.ones_like(flow.faces, bool) if above is None else flow.faces >= above
    return float(np.max(np.abs(residual[mask])) / (rho * friction_velocity**2))
