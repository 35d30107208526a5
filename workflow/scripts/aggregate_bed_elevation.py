"""Figs. 4-5 dataset: heights of the irregular bed's grains against N(0, sigma_d).

The beds are built with the engine's own bed builder (the one every irregular run uses), many
times over, so the histogram rests on far more grains than the few beds of the simulations.

What is histogrammed is a reading of the paper's Fig. 4 (``measure`` of analysis.bed_elevation,
docs/model.md §17): the grain-centre heights (the default), the bed surface (the top envelope of the
grains, sampled evenly along the bed, as a profiler measures a bed), or the increments from one grain
to the next (what eq. (1) draws). Heights are referred to the bed's mean, increments to zero. The
grain tops alone are the centres shifted by d/2: about their mean, the same histogram as the centres.
"""

import logging

import numpy as np
import xarray as xr
from scipy.stats import norm

import studylib
from saltation.beds import build_bed
from saltation.beds.bed_height_readings.absolute_redrawn import stationary_height_density
from saltation.parameters import RunParameters
from saltation.provenance import engine_source_hash

logger = logging.getLogger(__name__)

TITLE = "Irregular bed: grain-height distribution (Figs. 4-5)"


MEASURES = ("centre", "surface", "increment")
SURFACE_SAMPLES_PER_D = 10


def bed_grain_heights(bed, seed, measure="centre"):
    """What Fig. 4 histograms of one irregular bed built by the engine with this seed (``measure``)."""
    params = RunParameters.from_dict({**bed, "bed_model": "irregular", "seed": seed, "group_stage": False})
    grains = build_bed(params, np.random.default_rng(seed))
    x, y = np.asarray(grains.grains_x), np.asarray(grains.grains_y)
    if measure == "increment":
        return np.diff(np.append(y, y[0]))  # the period closes on the first grain
    if measure == "surface":
        top = bed_surface(x, y, grains.diameter, grains.period)
        return top - top.mean()
    return y


def bed_surface(x, y, diameter, period):
    """The top envelope of the grains (circles of diameter d), sampled evenly along one period."""
    r = 0.5 * diameter
    xs = np.arange(0.0, period, diameter / SURFACE_SAMPLES_PER_D)
    dx = (xs[:, None] - x[None, :] + 0.5 * period) % period - 0.5 * period
    cap = np.where(np.abs(dx) <= r, y[None, :] + np.sqrt(np.clip(r**2 - dx**2, 0.0, None)), -np.inf)
    return cap.max(axis=1)


def bed_elevation(bed, analysis, grain_heights=bed_grain_heights):
    """The dataset of Figs. 4-5: the histogram of `grain_heights(bed, seed)` over the bed seeds that
    `analysis` names, against N(0, sigma_d) of the `bed` parameters."""
    bed, opts = dict(bed), dict(analysis)
    n_beds, first_seed = int(opts["beds"]), int(opts["first_seed"])
    measure = opts.get("measure", "centre")
    if measure not in MEASURES:
        raise ValueError(f"analysis.bed_elevation.measure: {measure!r} is not one of {', '.join(MEASURES)}")
    d = float(bed["grain_diameter"])
    width, top = float(opts["bin_over_d"]) * d, float(opts["range_over_d"]) * d
    edges = np.arange(-top, top + 0.5 * width, width)
    centres = 0.5 * (edges[:-1] + edges[1:])

    density = np.zeros((n_beds, centres.size))
    std = np.zeros(n_beds)
    count = np.zeros(n_beds, dtype=np.int64)
    outside = np.zeros(n_beds)
    for k in range(n_beds):
        y = grain_heights(bed, first_seed + k, measure) if measure != "centre" else grain_heights(bed, first_seed + k)
        hist, _ = np.histogram(y, bins=edges)
        density[k] = hist / (y.size * width)
        std[k] = y.std()
        count[k] = y.size
        outside[k] = np.mean((y < edges[0]) | (y >= edges[-1]))

    sigma = float(bed["bed_height_std_over_d"]) * d
    max_rise = d * np.sin(np.radians(float(bed["repose_angle_deg"])))
    mean, se, n = studylib.seed_mean_se(density, axis=0)
    normal = norm.pdf(centres, 0.0, sigma)
    # Reference from the same bins (bin average), so that the deviation is not a binning artefact.
    normal_binned = np.diff(norm.cdf(edges, 0.0, sigma)) / width
    # The stationary density is that of the default reading's grain centres; the other readings have none
    # (the increment readings are random walks) or histogram something else.
    reading = bed.get("bed_height_reading", "absolute_redrawn")
    if reading == "absolute_redrawn" and measure == "centre":
        stationary = stationary_height_density(centres, sigma, max_rise)
    else:
        stationary = np.full(centres.size, np.nan)
    std_mean, std_se, _ = studylib.seed_mean_se(std, axis=0)

    ds = xr.Dataset(
        coords=dict(
            elevation=(
                "elevation",
                centres,
                {"units": "m", "long_name": "bed grain centre height above the mean bed", "bin_width": width},
            ),
            elevation_over_d=(
                "elevation",
                centres / d,
                {"units": "1", "long_name": "bed grain centre height in grain diameters"},
            ),
            bed_sample=(
                "bed_sample",
                np.arange(first_seed, first_seed + n_beds),
                {"long_name": "seed of the irregular bed realisation"},
            ),
        )
    )
    ds["elevation_density_per_bed"] = (
        ("bed_sample", "elevation"),
        density,
        {"units": "m-1", "long_name": "histogram density of bed grain heights, one bed"},
    )
    ds["elevation_density"] = (
        "elevation",
        mean,
        {"units": "m-1", "long_name": "mean histogram density of bed grain heights"},
    )
    ds["elevation_density_se"] = (
        "elevation",
        se,
        {"units": "m-1", "long_name": "standard error of elevation_density over bed realisations"},
    )
    ds["normal_density"] = (
        "elevation",
        normal,
        {"units": "m-1", "long_name": "N(0, sigma_d) density at the bin centres"},
    )
    ds["normal_density_binned"] = (
        "elevation",
        normal_binned,
        {"units": "m-1", "long_name": "N(0, sigma_d) probability of each bin divided by its width"},
    )
    ds["deviation_from_normal"] = (
        "elevation",
        mean - normal_binned,
        {"units": "m-1", "long_name": "elevation_density minus N(0, sigma_d) (Fig. 5)"},
    )
    ds["deviation_from_normal_se"] = (
        "elevation",
        se,
        {"units": "m-1", "long_name": "standard error of deviation_from_normal"},
    )
    ds["stationary_density"] = (
        "elevation",
        stationary,
        {"units": "m-1", "long_name": "stationary density of the chain rule of docs/model.md §7 (engine reading)"},
    )
    ds["elevation_std_per_bed"] = (
        "bed_sample",
        std,
        {"units": "m", "long_name": "standard deviation of grain heights, one bed"},
    )
    ds["elevation_std"] = (
        (),
        float(std_mean),
        {"units": "m", "long_name": "mean over beds of the grain-height standard deviation"},
    )
    ds["elevation_std_se"] = ((), float(std_se), {"units": "m", "long_name": "standard error of elevation_std"})
    ds["normal_std"] = ((), sigma, {"units": "m", "long_name": "sigma_d of the reference normal distribution"})
    ds["grains_per_bed"] = ("bed_sample", count, {"units": "1", "long_name": "bed grains in one period"})
    ds["fraction_outside_bins"] = (
        "bed_sample",
        outside,
        {"units": "1", "long_name": "fraction of grains outside the histogram range"},
    )
    ds.attrs["engine_source_hash"] = engine_source_hash()
    ds.attrs["measure"] = measure
    ds.attrs["bed_height_reading"] = reading
    ds.attrs["grain_diameter"] = d
    # the physics of the bed's geometry: the grain only (no fluid moves it); studylib.physics_attrs
    ds.attrs[studylib.PHYSICS + "grain_diameter"] = d
    return ds


def main(snakemake):
    ds = bed_elevation(snakemake.params.bed, snakemake.params.analysis)
    n_beds, grains = ds.sizes["bed_sample"], int(ds["grains_per_bed"].sum())
    summary = (
        f"Histogram of the centre heights of the irregular bed grains over {n_beds} bed realisations "
        f"({grains} grains), with its standard error over realisations and the N(0, sigma_d) reference."
    )
    studylib.write_dataset(studylib.with_provenance(ds, snakemake, TITLE, summary), snakemake.output[0])
    d = ds.attrs["grain_diameter"]
    logger.info(
        f"{n_beds} beds, {grains} grains; std {float(ds['elevation_std']) / d:.4f} d "
        f"(normal {float(ds['normal_std']) / d:.4f} d)"
    )


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
