"""The grain-count closures of the mixed flow (grain_count_closures/, docs/model.md §15): one module per
choice of ``coupling_closure`` behind ``balance_ratio(params, stage, sides, solution)``."""

import math
from types import SimpleNamespace

import pytest

from saltation.grain_count_closures import CLOSURES, ExchangeWithTheBed, imbalance
from saltation.parameters import GRAIN_COUNT_CLOSURES, RunParameters

SIDES = ExchangeWithTheBed(fluid_bed_shields=0.05, pickup_rate=30.0, deposition_rate=20.0, threshold_shear=0.5)
SOLUTION = SimpleNamespace(total_shear_at_bed=2.0, particle_shear_at_bed=1.0)
STAGE = SimpleNamespace(statistics=SimpleNamespace(mean_grains=lambda: 10.0))


def test_every_choice_of_the_parameter_is_a_closure_module_of_its_name():
    assert tuple(CLOSURES) == GRAIN_COUNT_CLOSURES
    assert [m.__name__.rpartition(".")[2] for m in CLOSURES.values()] == list(GRAIN_COUNT_CLOSURES)
    assert all(callable(m.balance_ratio) for m in CLOSURES.values())


@pytest.mark.parametrize(
    ("closure", "expected"),
    [
        ("fixed_mpm", 1.0),  # never rebalanced
        ("owen_bagnold", (2.0 - 0.5) / 1.0),  # (tau_total - tau_c) / tau_particle at the bed
        ("pickup_deposition", 30.0 / 20.0),  # pick-ups / depositions
    ],
)
def test_each_closure_gives_its_ratio_wanted_over_found(closure, expected):
    # arrange
    params = RunParameters(coupling_closure=closure)
    # act
    ratio = CLOSURES[closure].balance_ratio(params, STAGE, SIDES, SOLUTION)
    # assert
    assert ratio == pytest.approx(expected, rel=1e-15)


def test_the_granular_friction_count_is_over_the_windows_mean_count():
    # arrange
    params = RunParameters(shields=0.3, coupling_closure="pahtz_duran")
    wanted = CLOSURES["pahtz_duran"].granular_friction_count(params, 2.0, 0.5)
    # act
    ratio = CLOSURES["pahtz_duran"].balance_ratio(params, STAGE, SIDES, SOLUTION)
    # assert
    assert ratio == pytest.approx(wanted / 10.0, rel=1e-15)


def test_a_side_that_found_nothing_asks_for_more_grains_without_bound():
    # arrange: no depositions, no particle shear
    empty = ExchangeWithTheBed(0.05, 30.0, 0.0, 0.5)
    bare = SimpleNamespace(total_shear_at_bed=2.0, particle_shear_at_bed=0.0)
    params = RunParameters()
    # act
    ratios = [CLOSURES[c].balance_ratio(params, STAGE, empty, bare) for c in ("owen_bagnold", "pickup_deposition")]
    # assert: an infinite ratio, whose imbalance is infinite too
    assert ratios == [math.inf, math.inf]
    assert imbalance(ratios[0]) == math.inf
