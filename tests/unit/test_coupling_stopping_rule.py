"""The coupling's noise-aware stopping rule (docs/model.md §15, "The coupling iteration", 5a): the mean
residual of the last full-length iterations tells a flow at its fixed point (residuals scattered about
zero) from one still moving (residuals of one sign), and the count's step is damped at overshoots."""

import math

import numpy as np
import pytest
from support import quick_params

from saltation.count_search import MIN_STEP, CountSearch
from saltation.coupling import AVERAGED_MAX, NOISE_LIMIT, ResidualWindow, run_coupled


def test_residuals_scattered_about_zero_have_a_small_mean():
    # arrange: a flow at its fixed point, one iteration's residual the noise of its run (sigma 0.1 u*)
    rng = np.random.default_rng(1)
    window = ResidualWindow()
    # act
    for _ in range(AVERAGED_MAX):
        window.add(50, rng.normal(0.0, 0.1, 200), 1.0)
    # assert: one residual exceeds 0.2 u* at some height; their mean falls as 1 / sqrt(5) (0.45)
    largest = np.max(np.abs(window.residuals[-1]))
    assert largest > 0.2
    assert 0.1 < window.noise() < 0.3  # the largest of 200 standard deviations of 5 draws
    assert window.mean_change() < 0.6 * largest


def test_residuals_of_one_sign_keep_their_mean():
    # arrange: a flow still moving towards its fixed point by relaxation 0.5, no noise
    window = ResidualWindow()
    profile = np.linspace(0.0, 1.0, 50)
    # act
    for k in range(4):
        window.add(50, 0.4 * 0.5**k * profile, 1.0)
    # assert: the mean residual is the mean of the geometric series, not its small last term
    assert window.mean_change() == pytest.approx(0.4 * (1 + 0.5 + 0.25 + 0.125) / 4)
    assert window.mean_change() > np.max(np.abs(window.residuals[-1]))


def test_a_new_grain_count_starts_a_new_window():
    window = ResidualWindow()
    window.add(50, np.zeros(3), 1.0)
    window.add(50, np.zeros(3), 1.0)
    window.add(51, np.ones(3), 1.2)
    assert len(window) == 1
    assert window.mean_change() == 1.0
    assert window.mean_imbalance() == pytest.approx(math.log(1.2))


def test_the_window_keeps_only_the_last_iterations():
    window = ResidualWindow()
    for k in range(AVERAGED_MAX + 3):
        window.add(7, np.full(2, float(k)), 1.0)
    assert len(window) == AVERAGED_MAX
    assert window.mean_change() == pytest.approx(np.mean(np.arange(3, AVERAGED_MAX + 3)))


def test_an_alternating_balance_halves_the_count_step_when_damped():
    # arrange: a balance that overshoots at every update (too few, too many, ...)
    damped, plain = CountSearch(100, 1.0, 1000), CountSearch(100, 1.0, 1000)
    damped.damp_overshoots = True
    # act
    for ratio in (1.5, 0.7, 1.4, 0.75, 1.3):
        damped.update(ratio, settled=False)
        plain.update(ratio, settled=False)
    # assert: four changes of side halve the step to its floor; undamped it stays 1
    assert damped.step == pytest.approx(max(MIN_STEP, 0.5**4))
    assert plain.step == 1.0


def test_the_noise_aware_rule_converges_a_small_coupled_run_and_records_why():
    # arrange: a small coupled run with a tolerance below one iteration's noise
    params = quick_params(
        shields=0.3,
        mixed_flow=True,
        group_max_time=2.0,
        group_target_saltations=600,
        coupling_max_iterations=20,
        coupling_tolerance=0.05,
        coupling_closure="owen_bagnold",
        coupling_stopping_rule="noise_aware",
    )
    # act
    coupled = run_coupled(params)
    # assert: converged, and the reason names the criterion met
    assert coupled.converged, coupled.stop_reason
    assert coupled.stop_reason.startswith("converged")
    last = coupled.history[-1]
    if "on average" in coupled.stop_reason:
        assert last["averaged_iterations"] >= 3
        assert last["mean_residual"] < params.coupling_tolerance
    else:
        assert last["change"] < params.coupling_tolerance


def test_a_two_cycle_averages_to_nothing_but_is_too_noisy_to_count_as_converged():
    # arrange: a flow taking turns between two states, its residual +-0.12 u* at every height
    window = ResidualWindow()
    tolerance = 0.05
    # act
    for k in range(4):
        window.add(50, np.full(20, 0.12 * (-1) ** k), 1.0)
    # assert: the mean alone would pass; the scatter of one iteration keeps the rule from it
    assert window.mean_change() < tolerance
    assert window.noise() > NOISE_LIMIT * tolerance


def test_a_damped_step_below_the_floor_is_never_raised():
    # arrange: a count search whose step the bracket already halved below MIN_STEP
    search = CountSearch(100, 1.0, 1000)
    search.damp_overshoots = True
    search.step = MIN_STEP / 2
    # act: overshoots
    for ratio in (1.3, 0.8, 1.2):
        search.update(ratio, settled=False)
    # assert
    assert search.step == MIN_STEP / 2
