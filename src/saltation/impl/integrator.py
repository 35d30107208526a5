"""The classical 4th-order Runge–Kutta step of a grain's equation of motion (docs/model.md §5) in a
tabulated flow: the physics of ``physics/`` evaluated where the grain is. The fluid velocity it sees
is U(y) plus the fluctuation (eddy_u, eddy_v) of its current eddy (zero without the turbulence
option), and with the lift option the lift from U at its top and bottom. ``lift`` (layout.Lift) is
None without the option: numba then compiles these kernels without its branch.

The fixed step takes ``rk4_step``; the adaptive one ``rk4_step_with_error``, the same step from the
same stages (``rk4_stages``) with the midpoint method's step beside it as its error estimate. The
stages and their combination are inlined by numba (jit.kernel_inlined): as ordinary callees,
fastmath rounded the step differently from the step written out, whose bits the stored digests hold."""

import math

from ..jit import kernel, kernel_inlined
from ..physics.equation_of_motion import acceleration_eq4
from ..physics.lift import lift_acceleration_wiberg_smith_1985
from .flow_lookup import flow_velocity


@kernel
def acceleration_at(y, u, v, flow, consts, eddy_u, eddy_v, lift):
    ax, ay = acceleration_eq4(flow_velocity(y, flow) + eddy_u, eddy_v, u, v, consts)
    if lift is not None:
        radius = 0.5 * consts.diameter
        top = flow_velocity(y + radius, flow) + eddy_u
        bottom = flow_velocity(y - radius, flow) + eddy_u
        ay += lift_acceleration_wiberg_smith_1985(top, bottom, u, lift.coefficient, consts)
    return ax, ay


@kernel_inlined
def rk4_stages(y, u, v, dt, flow, consts, eddy_u, eddy_v, lift):
    """RK4's stages 2 to 4 (velocities) and 1 to 4 (accelerations) from (y, u, v) over ``dt``; stage
    1's velocity is (u, v) itself. x does not enter: the flow depends on the height only."""
    k1y = v
    k1u, k1v = acceleration_at(y, u, v, flow, consts, eddy_u, eddy_v, lift)
    h = 0.5 * dt
    u2, v2 = u + h * k1u, v + h * k1v
    k2u, k2v = acceleration_at(y + h * k1y, u2, v2, flow, consts, eddy_u, eddy_v, lift)
    u3, v3 = u + h * k2u, v + h * k2v
    k3u, k3v = acceleration_at(y + h * v2, u3, v3, flow, consts, eddy_u, eddy_v, lift)
    u4, v4 = u + dt * k3u, v + dt * k3v
    k4u, k4v = acceleration_at(y + dt * v3, u4, v4, flow, consts, eddy_u, eddy_v, lift)
    return (u2, v2, u3, v3, u4, v4), (k1u, k1v, k2u, k2v, k3u, k3v, k4u, k4v)


@kernel_inlined
def rk4_combination(x, y, u, v, dt, velocities, accelerations):
    """The RK4 step from its stages: the weights 1, 2, 2, 1 over six."""
    u2, v2, u3, v3, u4, v4 = velocities
    k1u, k1v, k2u, k2v, k3u, k3v, k4u, k4v = accelerations
    k1x, k1y = u, v
    sixth = dt / 6.0
    x_new = x + sixth * (k1x + 2.0 * u2 + 2.0 * u3 + u4)
    y_new = y + sixth * (k1y + 2.0 * v2 + 2.0 * v3 + v4)
    u_new = u + sixth * (k1u + 2.0 * k2u + 2.0 * k3u + k4u)
    v_new = v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return x_new, y_new, u_new, v_new


@kernel
def rk4_step(x, y, u, v, dt, flow, consts, eddy_u, eddy_v, lift):
    """One RK4 step of (x, y, u, v) over ``dt`` in ``flow``, the eddy's fluctuation held over the step."""
    velocities, accelerations = rk4_stages(y, u, v, dt, flow, consts, eddy_u, eddy_v, lift)
    return rk4_combination(x, y, u, v, dt, velocities, accelerations)


@kernel
def rk4_step_with_error(x, y, u, v, dt, flow, consts, eddy_u, eddy_v, lift):
    """``rk4_step`` and an estimate of its error [m]: the distance to the midpoint method's step
    from the same stages (2nd order, so the estimate bounds RK4's own error from above), position
    plus the velocity difference times dt."""
    velocities, accelerations = rk4_stages(y, u, v, dt, flow, consts, eddy_u, eddy_v, lift)
    x_new, y_new, u_new, v_new = rk4_combination(x, y, u, v, dt, velocities, accelerations)
    u2, v2 = velocities[0], velocities[1]
    k2u, k2v = accelerations[2], accelerations[3]
    ex = x_new - (x + dt * u2)
    ey = y_new - (y + dt * v2)
    eu = u_new - (u + dt * k2u)
    ev = v_new - (v + dt * k2v)
    error = math.sqrt(ex * ex + ey * ey) + dt * math.sqrt(eu * eu + ev * ev)
    return x_new, y_new, u_new, v_new, error
