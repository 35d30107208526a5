"""The grain placement's two tests, made fast, decide as the brute-force numpy expressions did: the
bed surface from the grains within one diameter only, and the overlap test with the placed grains in
a kernel that stops at the first overlap (both bit for bit, so the placement is unchanged)."""

import numpy as np
import pytest

from saltation import RunParameters
from saltation.beds import build_bed
from saltation.impl.placement import clear_of_placed


def brute_force_surface(bed, x):
    x = np.mod(x, bed.period)
    dx = x[:, None] - bed.lookup_x
    reach = np.abs(dx) < bed.diameter
    return np.where(reach, bed.lookup_y + np.sqrt(np.clip(bed.diameter**2 - dx**2, 0, None)), -np.inf).max(axis=-1)


@pytest.mark.parametrize("bed_model", ["regular", "irregular"])
@pytest.mark.parametrize("seed", [1, 2])
def test_the_surface_from_the_near_grains_is_the_surface_from_all(bed_model, seed):
    # arrange
    params = RunParameters(bed_model=bed_model, shields=0.2, seed=seed, domain_length_over_d=80)
    bed = build_bed(params, np.random.default_rng(seed))
    x = np.random.default_rng(seed + 10).uniform(-params.domain_length, 2 * params.domain_length, 5000)
    # act / assert: the same bits, grain ends and the periodic wrap included
    assert np.array_equal(bed.surface_height(x), brute_force_surface(bed, x))
    at_grains = bed.grains_x.copy()
    assert np.array_equal(bed.surface_height(at_grains), brute_force_surface(bed, at_grains))


def test_the_overlap_kernel_decides_as_the_numpy_expression():
    # arrange: candidates and placed grains crowded into a 20 d periodic strip
    rng = np.random.default_rng(3)
    d, period = 0.005, 0.1
    placed = np.column_stack([rng.uniform(0, period, 40), rng.uniform(0, 0.02, 40)])
    x, y = rng.uniform(0, period, 500), rng.uniform(0, 0.02, 500)
    ok = rng.random(500) < 0.8  # some candidates already refused by the bed
    dx = placed[:, 0][None, :] - x[:, None]
    dx -= period * np.floor(dx / period + 0.5)
    expected = ok & ~np.any(dx * dx + (placed[:, 1][None, :] - y[:, None]) ** 2 < d * d, axis=1)
    # act
    clear_of_placed(ok, x, y, placed[:, 0], placed[:, 1], 40, period, d)
    # assert
    assert np.array_equal(ok, expected)
    assert 0 < ok.sum() < 500
