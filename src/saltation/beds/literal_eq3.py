"""Eq. (3) of the irregular bed read as printed, |atan(-dx/dy)| < theta_b (docs/model.md §17.5, §7): the
line of centres within theta_b of the vertical. It gives a staircase of near-vertical steps whose
next-but-one grains overlap, not a bed: shown by a test (tests/unit/test_beds.py) and set aside; the
engine reads the repose angle from the horizontal (beds/irregular.py).
"""

import math

import numpy as np

from .bed_height_readings.redraws import MAX_REJECTIONS


def literal_eq3_chain(rng, diameter, n_grains, height_std, repose_angle):
    """Eq. (3) read as printed, |atan(-dx/dy)| < theta_b: the line of centres within theta_b of the
    vertical, |dy| > d cos theta_b, with the heights drawn as ``absolute_redrawn`` (only eq. 3 changes).
    An open chain of ``n_grains`` (it is not a bed the engine builds)."""
    min_rise = diameter * math.cos(repose_angle)
    xs, ys = [0.0], [0.0]
    for _ in range(n_grains - 1):
        yp = ys[-1]
        for _ in range(MAX_REJECTIONS):
            candidate = rng.normal(0.0, height_std)
            if min_rise < abs(candidate - yp) < diameter:
                break
        else:
            raise RuntimeError("no height meets eq. (3) read from the vertical")
        xs.append(xs[-1] + math.sqrt(diameter**2 - (candidate - yp) ** 2))
        ys.append(candidate)
    return np.array(xs), np.array(ys)
