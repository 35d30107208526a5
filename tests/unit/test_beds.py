"""Bed models (docs/model.md §7): the regular row, the irregular chain (eqs. 1-3), the virtual level."""

import math

import numpy as np
import pytest

from saltation.beds import BED_BUILDERS, build_bed
from saltation.beds.bed_height_readings.absolute_redrawn import stationary_height_density
from saltation.beds.irregular import draw_irregular_chain
from saltation.parameters import RunParameters


def test_every_bed_model_has_a_builder():
    from saltation.parameters import BED_MODELS

    assert set(BED_BUILDERS) == set(BED_MODELS)


def test_regular_bed_is_one_row_of_touching_grains(rng):
    bed = build_bed(RunParameters(bed_model="regular", domain_length_over_d=50), rng)
    d = bed.diameter
    np.testing.assert_allclose(bed.grains_x, d * np.arange(50))
    np.testing.assert_array_equal(bed.grains_y, 0.0)


def test_temporarily_set_bed_stores_no_grains_only_the_collision_level(rng):
    bed = build_bed(RunParameters(bed_model="temporarily_set"), rng)
    assert bed.grains_x.size == 0
    assert bed.collision_level == pytest.approx(0.87 * 0.005)


@pytest.fixture(scope="module")
def long_irregular_bed():
    """Many grains: 20 periods of 2000 d, drawn with d = 1 to keep the numbers readable."""
    rng = np.random.default_rng(7)
    chains = [draw_irregular_chain(rng, 1.0, 2000.0, 1.0 / 3.0, math.radians(30.0)) for _ in range(20)]
    return chains


def test_irregular_heights_have_zero_mean_and_the_readings_spread(long_irregular_bed):
    heights = np.concatenate([y for _, y in long_irregular_bed])
    expected_std = math.sqrt(
        np.trapezoid(
            np.linspace(-3, 3, 6001) ** 2 * stationary_height_density(np.linspace(-3, 3, 6001), 1.0 / 3.0, 0.5),
            np.linspace(-3, 3, 6001),
        )
    )
    print(
        f"irregular bed: {heights.size} grains, mean {heights.mean():+.4f} d, std {heights.std():.4f} d "
        f"(stationary density of the reading: {expected_std:.4f} d; N(0, d/3): 0.3333 d)"
    )
    assert abs(heights.mean()) < 0.02
    assert heights.std() == pytest.approx(expected_std, rel=0.03)
    assert expected_std == pytest.approx(0.271, abs=1e-3)


def test_irregular_height_histogram_follows_the_stationary_density(long_irregular_bed):
    heights = np.concatenate([y for _, y in long_irregular_bed])
    edges = np.linspace(-1.0, 1.0, 21)
    counts, _ = np.histogram(heights, edges)
    centres = 0.5 * (edges[1:] + edges[:-1])
    expected = stationary_height_density(centres, 1.0 / 3.0, 0.5) * np.diff(edges) * heights.size
    # Pearson residuals of a correlated chain: allow a loose but meaningful bound
    assert np.max(np.abs(counts - expected) / np.sqrt(expected + 1)) < 6


def test_every_link_touches_below_the_repose_angle_and_the_period_is_seamless(long_irregular_bed):
    for x, y in long_irregular_bed:
        # eq. (2): consecutive grains touch; the last touches the first shifted by the period
        xs = np.append(x, x[0] + 2000.0)
        ys = np.append(y, y[0])
        links = np.hypot(np.diff(xs), np.diff(ys))
        np.testing.assert_allclose(links, 1.0, rtol=1e-12)
        # eq. (3): line of centres inclined less than θ_b = 30°
        inclination = np.degrees(np.arctan2(np.abs(np.diff(ys)), np.diff(xs)))
        assert inclination.max() < 30.0
        assert np.all(np.diff(xs) > 0)
        # no two grains overlap (next-but-one neighbours are further than d apart)
        assert np.all(np.hypot(xs[2:] - xs[:-2], ys[2:] - ys[:-2]) >= 1.0)
        assert x[0] == 0.0 and y[0] == 0.0


def test_irregular_bed_seen_through_the_period_boundary(rng):
    params = RunParameters(bed_model="irregular", domain_length_over_d=40)
    bed = build_bed(params, rng)
    # a particle resting at x just below L and just above 0 sees the same surface
    L = params.domain_length
    eps = 1e-9
    left, right = bed.surface_height(np.array([eps, L - eps]))
    assert bed.surface_height(np.array([L + eps]))[0] == pytest.approx(left)
    assert bed.surface_height(np.array([-eps]))[0] == pytest.approx(right)


# --- the other readings of eqs. (1)-(3) (docs/model.md §7, §17) -------------------------------------
INCREMENT_READINGS = ("uniform_increment", "normal_increment_redrawn", "normal_increment_clamped")


def _chains(reading, n=10, period=200.0, seed=3):
    rng = np.random.default_rng(seed)
    return [draw_irregular_chain(rng, 1.0, period, 1.0 / 3.0, math.radians(30.0), reading=reading) for _ in range(n)]


def _increments(chains, period):
    return np.concatenate([np.diff(np.append(y, y[0])) for _, y in chains])


@pytest.mark.parametrize("reading", INCREMENT_READINGS)
def test_every_reading_builds_a_seamless_chain_of_touching_grains_below_the_repose_angle(reading):
    for x, y in _chains(reading, n=3):
        xs, ys = np.append(x, x[0] + 200.0), np.append(y, y[0])
        np.testing.assert_allclose(np.hypot(np.diff(xs), np.diff(ys)), 1.0, rtol=1e-12)
        assert np.degrees(np.arctan2(np.abs(np.diff(ys)), np.diff(xs))).max() < 30.0
        assert np.all(np.hypot(xs[2:] - xs[:-2], ys[2:] - ys[:-2]) >= 1.0)


def test_eq1_as_printed_draws_uniform_increments_in_half_a_diameter():
    increments = _increments(_chains("uniform_increment"), 200.0)[:-1]
    # U(-1/2, 1/2): std 1/sqrt(12) = 0.289 d, flat (a quarter of the increments in each quarter of the range)
    assert increments.std() == pytest.approx(1 / math.sqrt(12), rel=0.05)
    quarters, _ = np.histogram(increments, np.linspace(-0.5, 0.5, 5))
    np.testing.assert_allclose(quarters / increments.size, 0.25, atol=0.03)


def test_the_normal_increment_redrawn_is_the_normal_truncated_at_the_repose_condition():
    increments = _increments(_chains("normal_increment_redrawn"), 200.0)
    z = 1.5  # d sin 30 / (d/3)
    from scipy.stats import norm

    truncated_std = (1 / 3) * math.sqrt(1 - 2 * z * norm.pdf(z) / (2 * norm.cdf(z) - 1))  # 0.248 d
    assert increments.std() == pytest.approx(truncated_std, rel=0.05)


def test_the_normal_increment_clamped_piles_the_tails_at_the_repose_limit():
    increments = _increments(_chains("normal_increment_clamped"), 200.0)
    at_limit = np.mean(np.abs(increments) > 0.5 - 1e-6)
    from scipy.stats import norm

    assert at_limit == pytest.approx(2 * norm.sf(1.5), abs=0.02)  # 13 % of N(0, d/3) lies beyond d/2


@pytest.mark.parametrize("reading", INCREMENT_READINGS)
def test_an_increment_reading_is_a_random_walk_whose_spread_grows_with_the_period(reading):
    """Pinned to the period, a random walk is a bridge: its spread about the mean grows as sqrt(L),
    unlike the default reading's, which settles about the mean bed."""
    short = np.mean([y.std() for _, y in _chains(reading, n=20, period=40.0)])
    long = np.mean([y.std() for _, y in _chains(reading, n=20, period=400.0)])
    default_short = np.mean([y.std() for _, y in _chains("absolute_redrawn", n=20, period=40.0)])
    default_long = np.mean([y.std() for _, y in _chains("absolute_redrawn", n=20, period=400.0)])
    print(f"{reading}: std {short:.3f} d over 40 d, {long:.3f} d over 400 d")
    assert long / short == pytest.approx(math.sqrt(10), rel=0.3)
    assert default_long / default_short == pytest.approx(1.0, abs=0.1)


def test_the_reading_is_one_config_value_of_the_irregular_bed(rng):
    params = RunParameters(bed_model="irregular", domain_length_over_d=40, bed_height_reading="uniform_increment")
    bed = build_bed(params, rng)
    d = bed.diameter
    steps = np.diff(bed.grains_y) / d
    assert np.abs(steps).max() < 0.5
    assert abs(bed.grains_y.mean()) < 1e-12 * d  # referred to the period's mean, as every reading


def test_an_unknown_reading_is_refused_naming_the_parameter_and_the_readings():
    from saltation.parameters import ParameterError

    with pytest.raises(ParameterError, match="bed_height_reading.*absolute_redrawn"):
        RunParameters(bed_model="irregular", bed_height_reading="centre_of_mass").validate()


def test_eq3_read_from_the_vertical_gives_a_staircase_of_near_vertical_steps_not_a_bed():
    """|atan(-dx/dy)| < theta_b read as printed: every line of centres steeper than 60 degrees. The
    chain climbs and falls by almost a diameter per grain, advancing less than d/2, so that grains
    two apart overlap: not the surface of the paper's Fig. 3, and set aside."""
    from saltation.beds.literal_eq3 import literal_eq3_chain

    x, y = literal_eq3_chain(np.random.default_rng(1), 1.0, 400, 1.0 / 3.0, math.radians(30.0))
    inclination = np.degrees(np.arctan2(np.abs(np.diff(y)), np.diff(x)))
    overlapping = np.hypot(x[2:] - x[:-2], y[2:] - y[:-2]) < 1.0
    print(
        f"eq. (3) from the vertical: steepest {inclination.max():.1f}, flattest {inclination.min():.1f} degrees; "
        f"advance {np.diff(x).mean():.3f} d per grain; {overlapping.mean():.0%} of next-but-one grains overlap"
    )
    assert inclination.min() > 60.0
    assert np.diff(x).max() < 0.5
    assert overlapping.mean() > 0.5


def test_every_reading_of_the_parameter_is_a_module_whose_next_height_meets_the_repose_condition():
    # arrange: the parameter's choices, the registry, a grain at 0.2 d and the paper's 30 degrees
    from saltation.beds.bed_height_readings import READINGS
    from saltation.parameters import IRREGULAR_BED_READINGS

    rng = np.random.default_rng(5)
    max_rise = math.sin(math.radians(30.0))
    # act
    heights = {
        name: [module.next_height(rng, 0.2, 1.0, 1.0 / 3.0, max_rise) for _ in range(200)]
        for name, module in READINGS.items()
    }
    # assert: one module per choice, named for it, in the parameter's order; every next height admitted
    assert tuple(READINGS) == IRREGULAR_BED_READINGS
    assert [m.__name__.rpartition(".")[2] for m in READINGS.values()] == list(IRREGULAR_BED_READINGS)
    for name, drawn in heights.items():
        assert np.all(np.abs(np.array(drawn) - 0.2) < max_rise), name
