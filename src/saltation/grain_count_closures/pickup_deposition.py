"""``coupling_closure: pickup_deposition`` (Nakagawa & Tsujimoto 1980; docs/model.md §17.24-25): bed
grains are picked up at the rate their pick-up function gives for the fluid shear at the bed, and the
moving grains deposit at the rate the model's own trapping gives (the paper's model has no other way
for a grain to stop); the count is the one at which the two balance."""

import math

FIXED_COUNT = False  # the coupling moves the count until the ratio is 1


def balance_ratio(params, stage, sides, solution) -> float:
    return sides.pickup_rate / sides.deposition_rate if sides.deposition_rate > 0 else math.inf
