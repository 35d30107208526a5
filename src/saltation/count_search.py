"""The coupling's search for the grain count (docs/model.md §15, "The count search"): the next count
from the grain-count closure's balance (grain_count_closures/), bracketed between the counts seen
on either side of the balance."""

from __future__ import annotations

import math

LARGEST_STEP = 2.0  # the count changes by at most this factor per iteration (before the damping)
MIN_STEP = 0.25  # the damped step of the count stays at least this (a count that can still move)


class CountSearch:
    """The grain count of the coming iterations: n (wanted / found)^step, the factor bounded by
    LARGEST_STEP, with the step halved whenever the balance changes side (an overshoot), so that a
    balance that jumps with the count (the deposition rate of the model does) ends bracketed between
    two counts one grain apart instead of oscillating. Kept within [1, ``largest``]."""

    def __init__(self, n_grains: int, step: float, largest: int):
        self.n = int(n_grains)
        self.step = float(step)
        self.largest = int(largest)
        self.low = None  # largest count seen with too few grains (wanted / found > 1)
        self.high = None  # smallest count seen with too many
        # halve the step whenever the balance changes side between two updates, settled or not
        # (coupling_stopping_rule noise_aware): a count and a flow that overshoot each other in turn
        # otherwise take turns for the whole iteration limit
        self.damp_overshoots = False
        self.last_too_few = None

    def update(self, ratio: float, settled: bool = True) -> int:
        """The next count after a balance ``ratio`` at the current one. Only a balance measured in a
        nearly settled flow (``settled``) bounds the bracket: one measured in a flow still far from
        its grains' (the first, clear-water iteration above all) says little about the mixed flow."""
        if ratio == 1.0:
            return self.n
        too_few = ratio > 1.0
        if self.damp_overshoots and self.last_too_few is not None and too_few != self.last_too_few:
            # halved, down to MIN_STEP; a step the bracket already took below it is kept, never raised
            self.step = max(min(self.step, MIN_STEP), 0.5 * self.step)
        self.last_too_few = too_few
        if settled and too_few:
            self.low = self.n if self.low is None else max(self.low, self.n)
        elif settled:
            self.high = self.n if self.high is None else min(self.high, self.n)
        factor = LARGEST_STEP if not math.isfinite(ratio) else min(max(ratio, 1.0 / LARGEST_STEP), LARGEST_STEP)
        proposal = self.n * factor**self.step
        if self.low is not None and self.high is not None and self.low < self.high:
            # inside the bracket: its geometric middle, whenever the proposal would leave it
            if not self.low < proposal < self.high:
                proposal = math.sqrt(self.low * self.high)
                self.step *= 0.5
        self.n = int(min(max(1, round(proposal)), self.largest))
        return self.n

    @property
    def bracketed(self) -> bool:
        """Two counts one grain (or 2 %) apart with the balance on either side: as close as a count gets."""
        if self.low is None or self.high is None or self.low >= self.high:
            return False
        return self.high - self.low <= max(1, round(0.02 * self.high))

    @property
    def at_limit(self) -> bool:
        return self.n >= self.largest and self.low == self.largest
