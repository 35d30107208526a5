"""Figs. 7-8 dataset: vertical existence density of the calibration cases (tau* = 0.23), group stage,
mean over seeds with its standard error, and the shape measures the claims use."""

import logging

import numpy as np
import xarray as xr

import run_check
import studylib
from run_reader import open_run
from saltation.impl.records import STAGE_GROUP

logger = logging.getLogger(__name__)

COUNTERS = (
    "saltations",
    "n_grains",
    "simulated_time",
    "micro_hop_fraction",
    "time_fraction_below_bins",
    "time_fraction_above_bins",
    "stage_converged",
)
TITLE = "Vertical existence density of the calibration cases (Figs. 7-8)"


def density_shape(p, height, d, analysis):
    """Peak height, the height of the 1st percentile, and the density there relative to the peak:
    small when the density drops sharply towards the bed below an elevated peak."""
    if not np.isfinite(p).all() or p.sum() <= 0:
        return np.nan, np.nan, np.nan, np.nan
    cdf = np.cumsum(p) / p.sum()
    k_low = int(np.searchsorted(cdf, float(analysis["low_quantile"])))
    k_peak = int(np.argmax(p))
    band = max(1, int(round(float(analysis["near_bed_band_over_d"]) * d / (height[1] - height[0]))))
    near = p[k_low : k_low + band].mean()
    # 10 %-90 % rise distance below the peak
    below = p[: k_peak + 1] / p[k_peak]
    k10 = int(np.argmax(below >= 0.1))
    k90 = int(np.argmax(below >= 0.9))
    return height[k_peak], height[k_low], near / p[k_peak], height[k90] - height[k10]


def existence_density(runs, layout, analysis):
    """The dataset of Figs. 7-8 from the calibration runs (paths or open run Datasets), ordered
    case x seed as `layout` lists them; shape measures as `analysis` defines them."""
    cases, seeds = layout["cases"], layout["seeds"]
    opts = dict(analysis)
    runs = list(runs)
    assert len(runs) == len(cases) * len(seeds), "inputs must be ordered case x seed"

    height = d = None
    hashes = []
    dens, centroid, counters = None, np.full((len(cases), len(seeds)), np.nan), {}
    counter_units = {}
    virtual_datum = np.full((len(cases), len(seeds)), np.nan)
    for i, case in enumerate(cases):
        for j in range(len(seeds)):
            with open_run(runs[i * len(seeds) + j]) as run:
                assert str(run["bed_model"].values) == case["bed_model"], runs[i * len(seeds) + j]
                if height is None:
                    height = run["height"].values
                    d = float(run.attrs["param_grain_diameter"])
                    dens = np.full((len(cases), len(seeds), height.size), np.nan)
                g = run.sel(stage="group")
                p = g["existence_density"].values
                dens[i, j] = p
                width = float(run["height"].attrs["bin_width"])
                if np.isfinite(p).all() and p.sum() > 0:
                    centroid[i, j] = np.sum(p * height) / np.sum(p)
                for name in COUNTERS:
                    counters.setdefault(name, np.zeros((len(cases), len(seeds))))[i, j] = float(g[name])
                    counter_units[name] = g[name].attrs.get("units", "1")  # CF/ACDD: every variable has units
                # the temporarily-set bed's virtual grains: where a datum "mean bed-grain centre" would be
                group_grains = run["virtual_grain_stage"].values == STAGE_GROUP
                if group_grains.any():
                    virtual_datum[i, j] = float(run["virtual_grain_y"].values[group_grains].mean())
                hashes.append(run.attrs["engine_source_hash"])

    mean, se, n = studylib.seed_mean_se(dens, axis=1)
    c_mean, c_se, _ = studylib.seed_mean_se(centroid, axis=1)
    vd_mean, vd_se, _ = studylib.seed_mean_se(virtual_datum, axis=1)
    shapes = np.array(
        [[density_shape(dens[i, j], height, d, opts) for j in range(len(seeds))] for i in range(len(cases))]
    )
    ids = [c["id"] for c in cases]
    ds = xr.Dataset(
        coords=dict(
            calibration_case=(
                "calibration_case",
                np.array(ids, dtype=object),
                {"long_name": "calibration case: bed model and (e, f)"},
            ),
            seed=("seed", np.array(seeds), {"long_name": "random seed"}),
            height=(
                "height",
                height,
                {"units": "m", "long_name": "grain centre height above the bed datum", "bin_width": width},
            ),
            height_over_d=("height", height / d, {"units": "1", "long_name": "grain centre height in grain diameters"}),
            bed_model=(
                "calibration_case",
                np.array([c["bed_model"] for c in cases], dtype=object),
                {"long_name": "bed model"},
            ),
            bed_restitution_tangential=(
                "calibration_case",
                np.array([float(c["bed_restitution_tangential"]) for c in cases]),
                {"units": "1", "long_name": "tangential coefficient e at bed contacts"},
            ),
            bed_restitution_normal=(
                "calibration_case",
                np.array([float(c["bed_restitution_normal"]) for c in cases]),
                {"units": "1", "long_name": "normal coefficient f at bed contacts"},
            ),
            shields=((), float(layout["shields"]), {"units": "1", "long_name": "Shields number"}),
        )
    )
    ds["existence_density_per_seed"] = (
        ("calibration_case", "seed", "height"),
        dens,
        {"units": "m-1", "long_name": "vertical existence probability density, group stage, one seed"},
    )
    ds["existence_density"] = (
        ("calibration_case", "height"),
        mean,
        {"units": "m-1", "long_name": "vertical existence probability density, mean over seeds"},
    )
    ds["existence_density_se"] = (
        ("calibration_case", "height"),
        se,
        {"units": "m-1", "long_name": "standard error of existence_density over seeds"},
    )
    ds["n_seeds"] = (
        ("calibration_case", "height"),
        n.astype(np.int64),
        {"units": "1", "long_name": "seeds with a finite density"},
    )
    ds["centroid_per_seed"] = (
        ("calibration_case", "seed"),
        centroid,
        {"units": "m", "long_name": "centroid (mean height) of the existence density"},
    )
    ds["virtual_grain_mean_height"] = (
        "calibration_case",
        vd_mean,
        {
            "units": "m",
            "long_name": "mean centre height of the group stage's virtual bed grains (temporarily-set bed; NaN for "
            "stored beds), mean over seeds",
        },
    )
    ds["virtual_grain_mean_height_se"] = (
        "calibration_case",
        vd_se,
        {"units": "m", "long_name": "seed-to-seed standard error of virtual_grain_mean_height"},
    )
    ds["centroid"] = (
        "calibration_case",
        c_mean,
        {"units": "m", "long_name": "centroid of the existence density, mean over seeds"},
    )
    ds["centroid_se"] = ("calibration_case", c_se, {"units": "m", "long_name": "standard error of centroid over seeds"})
    for k, (name, units, long_name) in enumerate(
        [
            ("peak_height", "m", "height of the maximum of the existence density"),
            ("low_level", "m", f"height below which a fraction {opts['low_quantile']} of the grain time is spent"),
            (
                "near_bed_ratio",
                "1",
                f"density in the {opts['near_bed_band_over_d']} d above low_level relative to the peak density",
            ),
            ("rise_width", "m", "height over which the density rises from 10 % to 90 % of its peak, below the peak"),
        ]
    ):
        m, s, _ = studylib.seed_mean_se(shapes[:, :, k], axis=1)
        ds[name] = ("calibration_case", m, {"units": units, "long_name": long_name + " (mean over seeds)"})
        ds[name + "_se"] = ("calibration_case", s, {"units": units, "long_name": "standard error of " + name})
    for name, values in counters.items():
        ds[name] = (
            ("calibration_case", "seed"),
            values,
            {"units": counter_units[name], "long_name": f"{name.replace('_', ' ')} of the group stage"},
        )
    ds.attrs["engine_source_hash"] = studylib.engine_hash_attr(hashes)
    ds.attrs["grain_diameter"] = d
    return ds


def main(snakemake):
    run_check.check_runs(snakemake.input, snakemake.params.expected)  # before a file is read
    layout = snakemake.params.layout
    ds = existence_density(snakemake.input, layout, snakemake.params.analysis)
    summary = (
        f"Time-weighted existence density of the grain centre, group stage, tau* = {layout['shields']}, "
        f"{len(layout['seeds'])} seeds per case; mean, standard error over seeds, centroid and near-bed "
        "shape measures."
    )
    studylib.write_dataset(studylib.with_provenance(ds, snakemake, TITLE, summary), snakemake.output[0])
    d = ds.attrs["grain_diameter"]
    for cid, c_mean, c_se in zip(
        ds["calibration_case"].values, ds["centroid"].values, ds["centroid_se"].values, strict=False
    ):
        logger.info(f"{cid}: centroid {c_mean / d:.3f} +- {c_se / d:.3f} d")


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
