"""(iii) Irregular ("random") bed, eqs. (1)-(3) of the paper, set before the run (docs/model.md §7; its
readings docs/model.md §17.5-6).

The first grain sits on the mean bed (y = 0). Each next grain touches the previous one from
downstream, |b_i - b_(i-1)| = d (eq. 2), with the line of centres inclined less than the repose
angle theta_b from the horizontal (eq. 3). Eq. (1) is garbled in print (y_i = y_(i-1) + (r_b - 0.5) d
with r_b "normal, mean 0, standard deviation sigma_d = d/3"); each reading of it is one value of
``bed_height_reading`` and one module of beds/bed_height_readings/ (docs/model.md §17.5 says which is
the default and why): ``absolute_redrawn`` (a height from N(0, sigma_d) about the mean bed, redrawn
until the repose condition holds), ``uniform_increment`` (eq. (1) as printed),
``normal_increment_redrawn`` and ``normal_increment_clamped``.

The increment readings are random walks: pinned to the period (the chain must close on itself) they
are random-walk bridges whose spread grows with the period (measured: about 1.2 d over 200 d) instead
of settling about the mean bed. Every reading is referred to the period's sample mean.

Eq. (3) as printed, |atan(-dx/dy)| < theta_b, is the angle from the vertical: read literally it asks
for a line of centres steeper than 90 - theta_b (beds/literal_eq3.py). It gives a staircase of
near-vertical steps whose next-but-one grains overlap, not a bed; it is shown by a test and set aside.

Seamless period and datum (the reading of docs/model.md §17.6): once the chain comes within two
diameters of the first grain shifted by L, the last grain is placed where it touches both its
predecessor and that shifted first grain, provided both links meet the repose condition; a chain
that overshoots is drawn again. The whole chain is then shifted so that its sample mean is y = 0.

How often a chain closes depends on the reading, theta_b, sigma_d and L (measured for the default: a
few attempts for the paper's 30 degrees and d/3 over L >= 30 d; hardly ever below 25 degrees or d/6,
or over 10-20 d). The parameters' declared ranges keep out what does not close; the draw is bounded
all the same (attempts, grains drawn over all attempts, and the rejections of one height in
bed_height_readings/redraws.py), so that it ends within minutes for the longest period, with a
ParameterError naming the bed's parameters.
"""

import math

import numpy as np

from ..parameters import ParameterError
from .bed import Bed
from .bed_height_readings import READINGS

MAX_ATTEMPTS = 10_000
MAX_DRAWN_GRAINS = 20_000_000  # over all attempts (a few minutes): the bound of a long period's draw


def build(params, rng) -> Bed:
    d = params.grain_diameter
    x, y = draw_irregular_chain(
        rng,
        d,
        params.domain_length,
        params.bed_height_std_over_d * d,
        math.radians(params.repose_angle_deg),
        reading=params.bed_height_reading,
    )
    # The datum y = 0 is the mean bed-grain centre height (docs/model.md §2). The chain starts on the
    # mean bed of its distribution, but one period's sample mean scatters by ~0.03 d from seed to
    # seed, which would shift every height statistic of the run: measure from the sample mean.
    return Bed.stored("irregular", d, params.domain_length, x, y - y.mean())


def draw_irregular_chain(rng, diameter, period, height_std, repose_angle, reading="absolute_redrawn"):
    next_height = READINGS[reading].next_height
    max_rise = diameter * math.sin(repose_angle)
    min_advance = diameter * math.cos(repose_angle)
    drawn = 0
    for _ in range(MAX_ATTEMPTS):
        if drawn > MAX_DRAWN_GRAINS:
            break
        xs, ys = [0.0], [0.0]
        while True:
            xp, yp = xs[-1], ys[-1]
            gap_x, gap_y = period - xp, -yp
            if math.hypot(gap_x, gap_y) <= 2 * diameter:
                closing = _closing_grain(xp, yp, period, 0.0, diameter, max_rise, height_std)
                if closing is not None:
                    xs.append(closing[0])
                    ys.append(closing[1])
                    return np.array(xs), np.array(ys)
            if gap_x < 2 * min_advance:  # the chain can no longer close on the period
                break
            candidate = next_height(rng, yp, diameter, height_std, max_rise)
            if candidate is None:
                break  # a height the repose condition hardly admits: draw the chain again
            xs.append(xp + math.sqrt(diameter**2 - (candidate - yp) ** 2))
            ys.append(candidate)
            drawn += 1
    raise ParameterError(
        "repose_angle_deg",
        f"could not close the irregular bed's chain of touching grains on its period of {period / diameter:g} d "
        f"(reading {reading}, repose angle {math.degrees(repose_angle):g} degrees, height spread "
        f"{height_std / diameter:g} d, {drawn} grains drawn); a steeper repose angle, a wider spread or a longer "
        "domain closes more easily",
        ("bed_height_std_over_d", "domain_length_over_d", "bed_height_reading"),
    )


def _closing_grain(xp, yp, xq, yq, diameter, max_rise, height_std):
    """The grain touching both P and Q (downstream of P, upstream of Q) with both links below the
    repose angle; of the two circle intersections the more probable height under N(0, σ_d)."""
    dx, dy = xq - xp, yq - yp
    dist = math.hypot(dx, dy)
    half = 0.5 * dist
    if half > diameter or dist == 0:
        return None
    h = math.sqrt(diameter**2 - half**2)
    mx, my = xp + 0.5 * dx, yp + 0.5 * dy
    px, py = -dy / dist, dx / dist
    best = None
    for sign in (1.0, -1.0):
        cx, cy = mx + sign * h * px, my + sign * h * py
        if not (xp < cx < xq):
            continue
        if abs(cy - yp) >= max_rise or abs(yq - cy) >= max_rise:
            continue
        if best is None or abs(cy) < abs(best[1]):
            best = (cx, cy)
    return best
