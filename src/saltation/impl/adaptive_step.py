"""The length of the adaptive step (docs/model.md §5; the reasons for the design in
docs/performance.md): the time loop's other specialisation beside the fixed step (impl/time_loop.py),
with the fixed step's algorithm (RK4, bed contacts on the step's chord, grain collisions at their
contact instant) and a step that the error control, the largest displacement of any grain and the
longest step allowed choose afresh at every step.

What a long step needs beyond the fixed one, each in the kernel it concerns:

* grain collisions are found on the swept segments (grain_contacts.swept_pairs), so no pair tunnels;
* the time-weighted statistics are spread along the step's chord over the height bins it crosses
  (time, ∫u dt and the drag impulse shared by the time spent in each bin; impl/step_statistics.py);
* the drag impulse is that of the integrator itself over the path taken: (s + C_M) V times the
  step's change of u without its jumps (layout.JUMP_U), minus the gravity's part, so the budget
  still closes to round-off;
* bed contacts are placed on the cubic Hermite curve of the step (impl/hermite.py), not on its
  chord, whose O(h^2) sag would bias the micro-hops at long steps;
* the hop apex in a step where v changes sign is refined with the same interpolant, so that long
  steps do not undersample Y_MAX (hops.raise_apex_on_curve).

The step is not rejected: every grain's error estimate sets the next step (growth at most
``GROWTH`` per step), since a step once taken has resolved contacts and written records.
"""

import math

from ..jit import kernel
from .layout import U, V

GROWTH = 2.0  # largest growth of the step from one step to the next
SHRINK = 0.2  # largest cut
SAFETY = 0.9


@kernel
def next_step(h, error, tolerance):
    """The step the error estimate of a step of h asks for next (the midpoint estimate is O(h^3))."""
    if error <= 0.0:
        return GROWTH * h
    factor = SAFETY * (tolerance / error) ** (1.0 / 3.0)
    return h * min(GROWTH, max(SHRINK, factor))


@kernel
def step_length(state, t, t_end, h, control):
    """The step to take at t: h within the control's shortest and longest step, no grain moving
    more than its largest displacement, and landing on t_end exactly when that is near."""
    n = state.shape[0]
    fastest = 0.0
    for i in range(n):
        fastest = max(fastest, state[i, U] * state[i, U] + state[i, V] * state[i, V])
    h = min(max(h, control.min_step), control.max_step)
    if fastest > 0.0:
        h = min(h, max(control.max_displacement / math.sqrt(fastest), control.min_step))
    if t + 1.01 * h >= t_end:
        h = t_end - t  # land on the driver's checkpoint exactly
    return h
