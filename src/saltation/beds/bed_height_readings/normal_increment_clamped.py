"""``bed_height_reading: normal_increment_clamped``, a reading of the irregular bed's garbled eq. (1)
(docs/model.md §17.5, §7): the increment from N(0, sigma_d), clamped to the repose condition."""


def next_height(rng, yp, diameter, height_std, max_rise):
    """An increment from N(0, sigma_d), clamped to just inside the repose condition (eq. 3 is strict)."""
    limit = max_rise * (1.0 - 1e-9)
    return yp + min(max(rng.normal(0.0, height_std), -limit), limit)
