"""The validation figure: this study's model beside the models it is compared with, against flume data."""

import numpy as np


def test_the_validation_dataset_holds_this_study_s_model_with_finite_numbers(study_dataset, figure_exists, tiny):
    ds = study_dataset("validation")
    assert figure_exists("fig_validation")
    assert list(ds["model"].values) == [tiny["validation"]["label"], *tiny["validation"]["compare_with"]]
    for name in ("particle_velocity_over_ustar", "micro_hop_fraction", "deposition_per_contact"):
        assert ds[name].dims == ("model", "bed_model", "shields"), name
        assert np.all(np.isfinite(ds[name].values)), name
    assert np.all((ds["micro_hop_fraction"].values >= 0) & (ds["micro_hop_fraction"].values <= 1))


def test_the_validation_dataset_holds_the_coupled_state_beside_its_references(study_dataset):
    ds = study_dataset("validation")
    mixed = study_dataset("mixed_flow_correction")
    for name in (
        "particle_velocity_over_ustar_mixed",
        "particle_velocity_over_fernandez_luque_van_beek_mixed",
        "transport_rate_star_mixed",
        "transport_rate_over_wong_parker_mixed",
        "flow_velocity_ratio_1d",
    ):
        assert ds[name].dims == ("model", "bed_model", "shields"), name
        assert np.all(np.isfinite(ds[name].values)) and np.all(ds[name].values > 0), name
    assert ds["flow_velocity_ratio"].dims == ("model", "bed_model", "profile_shields", "height_over_d")
    assert list(ds["profile_shields"].values) == [ds["shields"].values.min(), ds["shields"].values.max()]
    # the profiles are the mixed-flow dataset's, at the smallest and largest Shields number
    this = ds.sel(model=ds.attrs["this_model"])
    for k, tau in enumerate(ds["profile_shields"].values):
        np.testing.assert_allclose(
            this["flow_velocity_mixed"].isel(profile_shields=k).values,
            mixed["flow_velocity_mixed"].sel(shields=tau).transpose("bed_model", "height").values,
        )
