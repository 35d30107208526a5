"""The global sensitivity analysis (sensitivity.py): on a stand-in model with a known answer, Morris
finds the parameters an output depends on and Sobol shares the variance as the model does; the
design's ranges and size; the dataset."""

import numpy as np
import pytest

from saltation import ParameterError, RunParameters, sensitivity

BASE = RunParameters.from_dict(dict(bed_model="irregular", turbulence="eddy_interaction", lift_coefficient=0.2))
NAMES = ["bed_restitution_tangential", "bed_restitution_normal", "lift_coefficient"]


def additive_model(params):
    """Outputs additive in e and f, independent of the lift: S_T(e) = 1 for the grain velocity."""
    e, f = params.bed_restitution_tangential, params.bed_restitution_normal
    return dict(
        grain_velocity=10.0 * e,
        mean_length=5.0 * f,
        mean_height=e + f,
        micro_hop_fraction=0.5,
        transport_rate=params.shields * e,
    )


@pytest.fixture
def stand_in(monkeypatch):
    monkeypatch.setattr(sensitivity, "run_outputs", additive_model)


def test_morris_finds_what_each_output_depends_on(stand_in):
    # act
    result = sensitivity.morris(BASE, NAMES, [0.1], [1], trajectories=6)
    # assert: mu* is the effect over the range in units of the range (SALib's scaled design)
    mu = result["mu_star"][:, 0, :]  # [parameter, output]
    e_range = sensitivity.RANGES["bed_restitution_tangential"]
    assert mu[0, 0] == pytest.approx(10.0 * (e_range.high - e_range.low))
    assert mu[2].max() == pytest.approx(0.0)  # the lift moves nothing here
    assert mu[1, 0] == pytest.approx(0.0) and mu[1, 1] > 0
    assert sensitivity.screen(result["mu_star"], 0.1, 4) == [0, 1]


def test_sobol_shares_the_variance_as_the_model_does(stand_in):
    # act
    result = sensitivity.sobol(BASE, NAMES[:2], [0.1, 0.3], [1], base_samples=256)
    # assert: the grain velocity is all e, the length all f
    st, st_conf = result["ST"], result["ST_conf"]
    assert st[0, 0, 0] == pytest.approx(1.0, abs=0.1) and st[1, 0, 0] == pytest.approx(0.0, abs=0.05)
    assert st[1, 1, 1] == pytest.approx(1.0, abs=0.1)
    assert st_conf[0, 0, 0] > 0 and st_conf[1, 0, 1] > 0  # intervals, not bare numbers
    assert np.all(result["S1"][:, :, 3] == 0)  # a constant output has no variance to share


def test_screen_keeps_at_least_two_and_at_most_the_limit():
    mu = np.zeros((5, 1, 2))
    mu[:, 0, 0] = [1.0, 0.5, 0.05, 0.2, 0.0]
    assert sensitivity.screen(mu, 0.1, 2) == [0, 1]
    assert sensitivity.screen(mu, 0.1, 4) == [0, 1, 3]
    assert len(sensitivity.screen(mu, 0.99, 4)) == 2


def test_a_parameter_without_a_range_is_named():
    with pytest.raises(ParameterError, match="'gravity' has no range"):
        sensitivity.problem(["gravity"])
    with pytest.raises(ParameterError, match="lift_coefficient: low 0.4 must be < high 0.1"):
        sensitivity.problem(["lift_coefficient"], {"lift_coefficient": (0.4, 0.1)})


def test_every_range_lies_inside_the_parameters_own_limits():
    for name, r in sensitivity.RANGES.items():
        for value in (r.low, r.high):
            BASE.replace(**{name: value})  # raises ParameterError outside the allowed range
        assert r.reason


def test_the_design_size_of_the_reduced_and_the_full_design():
    # Morris r (k + 1) and Sobol N (k_s + 2) samples, per tau* and seed
    assert sensitivity.design_size(11, 4, 4, 16, 2, 1) == (4 * 12 + 16 * 6) * 2
    assert sensitivity.design_size(11, 20, 4, 256, 2, 3) == (20 * 12 + 256 * 6) * 6


def test_the_dataset_holds_the_tables(stand_in):
    screening = sensitivity.morris(BASE, NAMES, [0.1], [1], trajectories=2)
    indices = sensitivity.sobol(BASE, NAMES[:2], [0.1], [1], base_samples=8)
    ds = sensitivity.dataset(NAMES, NAMES[:2], [0.1], screening, indices)
    assert ds.morris_mu_star.dims == ("parameter", "shields", "output")
    assert ds.sobol_ST.sizes["sobol_parameter"] == 2
    assert list(ds.output.values) == list(sensitivity.OUTPUTS)


def test_a_run_without_saltations_gives_the_design_zero_lengths_and_its_own_transport(monkeypatch):
    # arrange: a stand-in run whose group stage has no hop in its window, 10 grains at 0.2 m/s
    from types import SimpleNamespace

    from saltation.impl import records
    from saltation.measurements import WindowMeasurements

    params = RunParameters.from_dict(dict(shape_factor_3d=0.4))
    group = SimpleNamespace(
        measurements=lambda p: WindowMeasurements.of_hops(records.no_hops(), p),
        statistics=SimpleNamespace(mean_particle_velocity=lambda: 0.2),
    )
    monkeypatch.setattr(sensitivity, "simulate", lambda p: SimpleNamespace(group=group, n_grains=10))
    # act
    out = sensitivity.run_outputs(params)
    # assert: no saltation is no hop (0, not the NaN of an empty window), and V = A3 d^3 (not a sphere's)
    assert out["mean_length"] == 0.0 and out["mean_height"] == 0.0
    assert out["micro_hop_fraction"] == 1.0
    d = params.grain_diameter
    q = 10 * 0.4 * d**3 * 0.2 / (params.domain_length * params.slice_width)
    R = params.specific_gravity - 1
    assert out["transport_rate"] == pytest.approx(q / np.sqrt(R * params.gravity * d**3), rel=1e-12)
