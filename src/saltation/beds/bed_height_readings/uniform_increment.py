"""``bed_height_reading: uniform_increment``, eq. (1) of the irregular bed as printed (docs/model.md
§17.5, §7): y_i = y_(i-1) + (r_b - 0.5) d with r_b uniform on [0, 1): the increment lies in
(-d/2, d/2), which is the repose condition itself for theta_b = 30 degrees."""

from .redraws import MAX_REJECTIONS


def next_height(rng, yp, diameter, height_std, max_rise):
    """Eq. (1) as printed: y_i = y_(i-1) + (r_b - 0.5) d, r_b uniform on [0, 1), redrawn only where a
    repose angle below 30 degrees makes (-d/2, d/2) wider than the repose condition."""
    for _ in range(MAX_REJECTIONS):
        step = (rng.random() - 0.5) * diameter
        if abs(step) < max_rise:
            return yp + step
    return None
