"""The cubic Hermite interpolant of a grain's path over one step, from its position and velocity at
both ends: the adaptive step's curve between them (O(h^4) off the RK4 path, where the straight
chord is O(h^2) off: about 1e-3 d at a 2.4 ms step, as large as 1 % of a micro-hop's height). It
places bed contacts on the curve instead of the chord and finds the apex of a hop inside a step.

Compiled without fastmath (``kernel_exact``): with it, the machine code numba builds when it compiles
these kernels afresh and the code it loads from its cache round the polynomials differently, so the
first run after a compilation and every later run of the same seed gave different hops (measured on
the pilot of a regular-bed run at tau* 0.4; tests/unit/test_kernel_cache.py). Without it the two
agree, at no measurable cost (benchmark.py's group stage within its noise)."""

import math

from ..jit import kernel_exact as kernel

NEWTON_ITERATIONS = 4


@kernel
def hermite_point(pa, va, pb, vb, duration, s):
    """Position and velocity along one coordinate at path fraction s."""
    ma = va * duration
    mb = vb * duration
    s2 = s * s
    s3 = s2 * s
    p = (2.0 * s3 - 3.0 * s2 + 1.0) * pa + (s3 - 2.0 * s2 + s) * ma + (-2.0 * s3 + 3.0 * s2) * pb + (s3 - s2) * mb
    dp = (
        (6.0 * s2 - 6.0 * s) * pa
        + (3.0 * s2 - 4.0 * s + 1.0) * ma
        + (-6.0 * s2 + 6.0 * s) * pb
        + (3.0 * s2 - 2.0 * s) * mb
    )
    return p, dp / duration


@kernel
def contact_on_curve(s, start, end, duration, gx, gy, distance):
    """Refine the chord's contact fraction s with a grain at (gx, gy) to the curve's: Newton on
    |p(s) - g|^2 = distance^2 from the chord's root. Returns the chord's s when Newton leaves [0, 1]
    or does not settle (the curve grazes past where the chord cuts in)."""
    xa, ya, ua, va = start
    xb, yb, ub, vb = end
    s_new = s
    for _ in range(NEWTON_ITERATIONS):
        x, u = hermite_point(xa, ua, xb, ub, duration, s_new)
        y, v = hermite_point(ya, va, yb, vb, duration, s_new)
        rx = x - gx
        ry = y - gy
        f = rx * rx + ry * ry - distance * distance
        df = 2.0 * (rx * u + ry * v) * duration
        if df >= 0.0:  # not approaching there: keep the chord's contact
            return s
        s_new -= f / df
        if not 0.0 <= s_new <= 1.0:
            return s
    return s_new


@kernel
def crossing_on_curve(s, ya, va, yb, vb, duration, level):
    """Refine the chord's crossing fraction s of a level to the curve's (Newton on y(s) = level)."""
    s_new = s
    for _ in range(NEWTON_ITERATIONS):
        y, v = hermite_point(ya, va, yb, vb, duration, s_new)
        dy = v * duration
        if dy >= 0.0:
            return s
        s_new -= (y - level) / dy
        if not 0.0 <= s_new <= 1.0:
            return s
    return s_new


@kernel
def hermite_apex(y0, v0, y1, v1, duration):
    """The largest height of the interpolant of (y0, v0) -> (y1, v1) over ``duration`` when
    v0 > 0 >= v1 (the apex is inside)."""
    m0 = v0 * duration
    m1 = v1 * duration
    a = 6.0 * y0 + 3.0 * m0 - 6.0 * y1 + 3.0 * m1
    b = -6.0 * y0 - 4.0 * m0 + 6.0 * y1 - 2.0 * m1
    c = m0
    # the root of a s^2 + b s + c in [0, 1], in the form that stays accurate when a is nearly 0 (a
    # parabola, which the interpolant reproduces exactly)
    disc = max(b * b - 4.0 * a * c, 0.0)
    q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    s = 1.0
    if q != 0.0:
        s = c / q
        if not 0.0 <= s <= 1.0 and a != 0.0:
            s = q / a
    s = min(max(s, 0.0), 1.0)
    y, _ = hermite_point(y0, v0, y1, v1, duration, s)
    return y
