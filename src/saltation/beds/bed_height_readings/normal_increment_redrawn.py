"""``bed_height_reading: normal_increment_redrawn``, a reading of the irregular bed's garbled eq. (1)
(docs/model.md §17.5, §7): the increment from N(0, sigma_d), redrawn until it meets the repose
condition."""

from .redraws import MAX_REJECTIONS


def next_height(rng, yp, diameter, height_std, max_rise):
    """An increment from N(0, sigma_d), redrawn until it meets the repose condition."""
    for _ in range(MAX_REJECTIONS):
        step = rng.normal(0.0, height_std)
        if abs(step) < max_rise:
            return yp + step
    return None
