"""Clear-water velocity profile over a rough bed (docs/model.md §4; its readings, the origin y_r and U held
at U(h) above h, are docs/model.md §17.1-2).

U(y) = (u*/κ) ln(30 (y − y_r) / k_s) for y − y_r > k_s/30, else 0; held at U(h) above the depth h.
"""

import numpy as np


def log_law_velocity(y, friction_velocity, von_karman, roughness_height, theoretical_bed, flow_depth):
    y = np.minimum(np.asarray(y, dtype=float), flow_depth)
    z = y - theoretical_bed
    z0 = roughness_height / 30.0
    with np.errstate(divide="ignore", invalid="ignore"):
        u = friction_velocity / von_karman * np.log(np.where(z > z0, z / z0, 1.0))
    return np.where(z > z0, u, 0.0)
