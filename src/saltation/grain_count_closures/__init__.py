"""How the mixed flow sets the number of moving grains (docs/model.md §15, "The grain count"; the
reading of docs/model.md §17.24-25), one module per grain-count closure behind one interface:
``balance_ratio(params, stage, sides, solution) -> float``, the ratio wanted / found of the quantity
that the count controls (1 at balance; the coupling rescales the count by it, damped, until it is 1
within ``coupling_balance_tolerance``).

A new closure is one module here with a ``balance_ratio`` and ``FIXED_COUNT`` (True for a count the
coupling never changes), one line in ``CLOSURES`` and its name in ``parameters.GRAIN_COUNT_CLOSURES``
(alternatives.py checks the two against each other on import), and one test.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..alternatives import Alternatives
from ..parameters import GRAIN_COUNT_CLOSURES
from ..physics.pickup_rate import pickups_per_area_and_time, threshold_shear_stress
from . import fixed_mpm, owen_bagnold, pahtz_duran, pickup_deposition

CLOSURES = Alternatives(
    "coupling_closure",
    GRAIN_COUNT_CLOSURES,
    {
        "fixed_mpm": fixed_mpm,
        "owen_bagnold": owen_bagnold,
        "pickup_deposition": pickup_deposition,
        "pahtz_duran": pahtz_duran,
    },
    names=("balance_ratio", "FIXED_COUNT"),
)


@dataclass(frozen=True)
class ExchangeWithTheBed:
    """What one coupled iteration measured of the exchange with the bed, whatever the closure (SI;
    rates per the whole domain)."""

    fluid_bed_shields: float  # Shields number of the fluid shear at the mixed flow's bed
    pickup_rate: float  # bed grains picked up by that shear
    deposition_rate: float  # moving grains the model's trapping deposits
    threshold_shear: float  # tau_c = tau*_c rho R g d


def fluid_bed_shields(params, solution) -> float:
    """Shields number of the fluid shear at the mixed flow's bed (what is left for the bed grains)."""
    rho = params.fluid_density
    return solution.fluid_shear_at_bed / (
        rho * params.submerged_specific_gravity * params.gravity * params.grain_diameter
    )


def exchange_with_the_bed(params, stage, solution) -> ExchangeWithTheBed:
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
    return ExchangeWithTheBed(fluid_shields, pickups, depositions, threshold)


def closure_balance(params, stage, solution) -> dict:
    """The closure's two sides for one coupled iteration: ``ratio`` = wanted / found (1 at balance),
    and the quantities behind it (SI, per the whole domain where rates)."""
    closure = CLOSURES[params.coupling_closure]
    sides = exchange_with_the_bed(params, stage, solution)
    return dict(asdict(sides), ratio=closure.balance_ratio(params, stage, sides, solution))


def imbalance(ratio: float) -> float:
    """|log(wanted / found)|: 0 at balance, about the relative imbalance when small, the same for
    too many grains as for too few."""
    if not math.isfinite(ratio) or ratio <= 0:
        return math.inf
    return abs(math.log(ratio))


__all__ = ["CLOSURES", "ExchangeWithTheBed", "closure_balance", "exchange_with_the_bed", "imbalance"]
