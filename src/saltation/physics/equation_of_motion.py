"""Equation of motion of a saltating grain, eqs. (4)-(5), and its classical RK4 step.

(s + C_M) A3 d³ du/dt = ½ C_D A2 d² |U − u|(U − u) + R A3 d³ g (sin θ, −cos θ);
divided by the grain volume: du/dt = [A2 / (2 A3 d) C_D |U − u|(U − u) + R g_vec] / (s + C_M).
No lift, no Basset force, no rotation, no turbulence (MODEL.md §4).
"""

import math

from ..impl.jit import kernel
from ..impl.flow_lookup import flow_velocity


@kernel
def acceleration_eq4(fluid_u, u, v, consts):
    """Particle acceleration (ax, ay) for fluid velocity (fluid_u, 0) and particle velocity (u, v).

    With eq. (5), C_D |U − u| = C_D_inf |U − u| + 24 ν / d: the same drag as
    ``drag_coefficient_eq5(Re) * speed`` without a division in the innermost loop.
    """
    ru = fluid_u - u
    rv = -v
    speed = math.sqrt(ru * ru + rv * rv)
    drag = consts.drag_factor * (consts.drag_coefficient_inf * speed + consts.stokes_drag_speed)
    ax = (drag * ru + consts.gravity_x) * consts.inverse_mass_factor
    ay = (drag * rv + consts.gravity_y) * consts.inverse_mass_factor
    return ax, ay


@kernel
def rk4_step(x, y, u, v, dt, flow_y0, flow_inverse_dy, flow_u, consts):
    """One classical 4th-order Runge–Kutta step of (x, y, u, v); the fluid velocity is U(y)."""
    k1x, k1y = u, v
    k1u, k1v = acceleration_eq4(flow_velocity(y, flow_y0, flow_inverse_dy, flow_u), u, v, consts)
    h = 0.5 * dt
    u2, v2 = u + h * k1u, v + h * k1v
    k2u, k2v = acceleration_eq4(flow_velocity(y + h * k1y, flow_y0, flow_inverse_dy, flow_u), u2, v2, consts)
    u3, v3 = u + h * k2u, v + h * k2v
    k3u, k3v = acceleration_eq4(flow_velocity(y + h * v2, flow_y0, flow_inverse_dy, flow_u), u3, v3, consts)
    u4, v4 = u + dt * k3u, v + dt * k3v
    k4u, k4v = acceleration_eq4(flow_velocity(y + dt * v3, flow_y0, flow_inverse_dy, flow_u), u4, v4, consts)
    sixth = dt / 6.0
    x_new = x + sixth * (k1x + 2.0 * u2 + 2.0 * u3 + u4)
    y_new = y + sixth * (k1y + 2.0 * v2 + 2.0 * v3 + v4)
    u_new = u + sixth * (k1u + 2.0 * k2u + 2.0 * k3u + k4u)
    v_new = v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return x_new, y_new, u_new, v_new


@kernel
def drag_force_over_density(fluid_u, u, v, consts):
    """Streamwise drag the fluid exerts on one grain, divided by the fluid density [m⁴ s⁻²]:
    ½ C_D A2 d² |U − u| (U − u), the first term of eq. (4)."""
    ru = fluid_u - u
    speed = math.sqrt(ru * ru + v * v)
    return consts.grain_volume * consts.drag_factor * (consts.drag_coefficient_inf * speed + consts.stokes_drag_speed) * ru
