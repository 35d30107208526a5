"""How the mixed flow sets the number of moving grains (docs/model.md §15, "The grain
count"). Each closure compares what a coupled iteration measured with what the closure asks for and
returns the ratio wanted / found of the quantity that the count controls; the coupling rescales the
count by that ratio (damped) until it is 1 within ``coupling_balance_tolerance``.

* ``fixed_mpm`` (the paper's reading): the clear-water Meyer-Peter & Müller count, never changed.
  Nothing balances it; where its grains take more than rho u*^2 the run is flagged over budget.
* ``owen_bagnold`` (Owen 1964, Bagnold): the grains take what makes the fluid shear at the bed equal
  to its threshold tau_c = tau*_c rho R g d. Needs nothing of the model but its drag.
* ``pickup_deposition`` (Nakagawa & Tsujimoto 1980): bed grains are picked up at the rate their
  pick-up function gives for the fluid shear at the bed, and the moving grains deposit at the rate the
  model's trapping gives; the count is the one at which the two balance.
* ``pahtz_duran`` (Pähtz & Durán 2018, "the granular-friction count"): the moving grains' submerged
  weight per unit bed area is (tau_b - tau_c) / mu_b, mu_b the granular friction at the base of the
  transport layer and tau_b = rho g I_e (h - y_bed) the total shear at the mixed flow's bed, as the
  Owen-Bagnold count takes it (a little less than rho u*^2: 6 % at tau* 0.06, 1 % at 0.5). Needs nothing
  of the model's flow: the count follows from the total shear.
"""

from __future__ import annotations

import math

from .physics.pickup_rate import pickups_per_area_and_time, threshold_shear_stress, transport_load_pahtz_duran_2018

LARGEST_STEP = 2.0  # the count changes by at most this factor per iteration (before the damping)
MIN_STEP = 0.25  # the damped step of the count stays at least this (a count that can still move)


def fluid_bed_shields(params, solution) -> float:
    """Shields number of the fluid shear at the mixed flow's bed (what is left for the bed grains)."""
    rho = params.fluid_density
    return solution.fluid_shear_at_bed / (
        rho * params.submerged_specific_gravity * params.gravity * params.grain_diameter
    )


def granular_friction_count(params, total_shear: float, threshold: float) -> float:
    """Moving grains in the domain whose submerged weight per unit bed area is Pähtz & Durán's
    transport load (tau - tau_t) / mu_b (not rounded)."""
    load = transport_load_pahtz_duran_2018(total_shear, threshold, params.granular_friction_coefficient)
    submerged_weight = (
        params.submerged_specific_gravity
        * params.fluid_density
        * params.gravity
        * params.shape_factor_3d
        * params.grain_diameter**3
    )
    return load * params.domain_length * params.slice_width / submerged_weight


def closure_balance(params, stage, solution) -> dict:
    """The closure's two sides for one coupled iteration: ``ratio`` = wanted / found (1 at balance),
    and the quantities behind it (SI, per the whole domain where rates)."""
    closure = params.coupling_closure
    bed_area = params.domain_length * params.slice_width
    fluid_shields = fluid_bed_shields(params, solution)
    pickups = bed_area * pickups_per_area_and_time(
        fluid_shields,
        params.critical_shields,
        params.pickup_coefficient,
        params.pickup_threshold_factor,
        params.grain_diameter,
        params.submerged_specific_gravity,
        params.gravity,
        params.shape_factor_2d,
    )
    depositions = stage.statistics.deposition_rate()
    threshold = threshold_shear_stress(
        params.critical_shields,
        params.fluid_density,
        params.submerged_specific_gravity,
        params.gravity,
        params.grain_diameter,
    )
    out = dict(
        fluid_bed_shields=fluid_shields, pickup_rate=pickups, deposition_rate=depositions, threshold_shear=threshold
    )
    if closure == "fixed_mpm":
        out["ratio"] = 1.0
    elif closure == "owen_bagnold":
        # the grains should take all but tau_c of the shear at the bed
        wanted = solution.total_shear_at_bed - threshold
        out["ratio"] = wanted / solution.particle_shear_at_bed if solution.particle_shear_at_bed > 0 else math.inf
    elif closure == "pahtz_duran":
        wanted = granular_friction_count(params, solution.total_shear_at_bed, threshold)
        found = stage.statistics.mean_grains()
        out["ratio"] = wanted / found if found > 0 else math.inf
    elif closure == "pickup_deposition":
        out["ratio"] = pickups / depositions if depositions > 0 else math.inf
    else:
        raise ValueError(f"unknown grain-count closure {closure!r}")
    return out


def imbalance(ratio: float) -> float:
    """|log(wanted / found)|: 0 at balance, about the relative imbalance when small, the same for
    too many grains as for too few."""
    if not math.isfinite(ratio) or ratio <= 0:
        return math.inf
    return abs(math.log(ratio))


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
