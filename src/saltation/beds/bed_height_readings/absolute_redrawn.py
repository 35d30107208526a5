"""``bed_height_reading: absolute_redrawn``, the default reading of the irregular bed's garbled eq. (1)
(docs/model.md §17.5, §7): the candidate height is drawn from N(0, sigma_d) about the mean bed and
redrawn until the repose condition with grain i-1 holds."""

import numpy as np

from .redraws import MAX_REJECTIONS


def next_height(rng, yp, diameter, height_std, max_rise):
    """A height from N(0, sigma_d) about the mean bed, redrawn until |y - y_(i-1)| < d sin theta_b;
    None when the repose condition hardly admits a height from here."""
    for _ in range(MAX_REJECTIONS):
        candidate = rng.normal(0.0, height_std)
        if abs(candidate - yp) < max_rise:
            return candidate
    return None


def stationary_height_density(y, height_std, max_rise):
    """Stationary density of the grain heights that this reading produces.

    The chain draws y' ~ N(0, σ) and accepts it when |y' − y| < a (a = d sin θ_b). Its kernel
    K(y'|y) = φ(y') 1{|y' − y| < a} / Z(y), Z(y) = Φ(y + a) − Φ(y − a), is reversible with
    π(y) ∝ φ(y) Z(y): narrower than N(0, σ) (std 0.271 d for σ = d/3, θ_b = 30°), because the repose
    condition pulls each grain towards its neighbour. Used as the reference curve of Fig. 4 and by
    the bed-statistics tests.
    """
    from scipy.integrate import quad
    from scipy.stats import norm

    def unnormalised(v):
        return norm.pdf(v, 0.0, height_std) * (
            norm.cdf(v + max_rise, 0.0, height_std) - norm.cdf(v - max_rise, 0.0, height_std)
        )

    total = quad(unnormalised, -12 * height_std, 12 * height_std)[0]
    return unnormalised(np.asarray(y, dtype=float)) / total
