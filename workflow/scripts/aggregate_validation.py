"""The validation dataset: what the study says against flume measurements and DEM-RANS simulations,
beside the same numbers of the studies it is compared with (config key validation.compare_with, e.g.
the extended model against the paper's), per model, bed model and Shields number (docs/validation.md):

- from the clear-water sweep: the mean grain velocity over u* against Fernandez Luque & van Beek
  (1976), the micro-hop fraction, the depositions per bed contact and the mean saltation length and
  height;
- from the coupled (mixed-flow) runs, with the clear-water values beside them: the mean grain velocity
  against Fernandez Luque & van Beek, the dimensionless transport rate q* = q / sqrt(R g d^3) against
  Wong & Parker (2006), and the flow profile U(y) against the clear-water log law U_clear(y), with its
  ratio 1, 2 and 3 d above the bed datum against the DEM-RANS band of Maurin et al. (2015, 2016).

Each study's numbers come from its own datasets (grain_velocity_transport, mixed_flow_correction:
the means over seeds of its run files, checked by run_check before they were read)."""

import logging

import numpy as np
import xarray as xr

import studylib
from saltation.physics.transport_rate import WONG_PARKER_CRITICAL_SHIELDS, wong_parker_2006

logger = logging.getLogger(__name__)

TITLE = (
    "Validation: grain velocity, transport rate, micro-hops, deposition and the coupled flow against flume data and "
    "DEM-RANS, per model variant"
)
SUMMARY = (
    "Per model variant (the paper's model, the extended model), bed model and Shields number, from the clear-water "
    "sweep: the mean grain velocity over u* against the relation of Fernandez Luque & van Beek (1976), the fraction "
    "of micro-hops, the depositions per bed contact and the mean saltation length and height over d; from the "
    "coupled (mixed-flow) runs beside clear water: the mean grain velocity against Fernandez Luque & van Beek, the "
    "dimensionless transport rate against Wong & Parker (2006), and the flow velocity over the clear-water log law, "
    "as profiles at the smallest and largest Shields number and 1, 2 and 3 d above the bed datum at every one, "
    "against the DEM-RANS band of Maurin et al. (2015, 2016)."
)
# Fernandez Luque & van Beek (1976) fitted their relation at tau* up to about 0.15 (docs/validation.md)
FERNANDEZ_LUQUE_VAN_BEEK_MAX_SHIELDS = 0.15
# Maurin et al. (2015, 2016), DEM-RANS of bedload (docs/mixed_flow.md): the fluid velocity inside the
# transport layer 1-3 d above the bed is 0.55-0.65 of the clear-water one at tau* about 0.5
DEM_RANS_VELOCITY_RATIO = (0.55, 0.65)
DEM_RANS_HEIGHTS_OVER_D = (1.0, 3.0)
DEM_RANS_SHIELDS = 0.5
# Near its threshold a relation q* = a (tau* - tau*c)^1.5 says little: a shift delta of tau*c moves q* by
# a relative 1.5 delta / (tau* - tau*c), which grows without bound as tau* comes down to tau*c, and a ratio
# to it then measures the two thresholds rather than the transport (at tau* = 0.05 the study's MPM count,
# tau*c = 0.047, over Wong & Parker's 0.0495 is about 2 (0.003 / 0.0005)^1.5 = 29, whatever the grains do).
# Wong & Parker's own two fits of the same data put tau*c at 0.0495 (exponent 1.5) and 0.047 (exponent
# 1.6): their threshold is uncertain by at least the difference, 0.0025. A ratio is taken as evaluable
# where that uncertainty moves their q* by at most half (so the reference is known to within a factor of
# about 1.5): tau* - tau*c >= 1.5 x 0.0025 / 0.5 = 0.0075, i.e. tau* >= 0.057.
WONG_PARKER_THRESHOLD_UNCERTAINTY = round(0.0495 - 0.047, 6)
WONG_PARKER_MAX_RELATIVE_CHANGE = 0.5
WONG_PARKER_MARGIN = 1.5 * WONG_PARKER_THRESHOLD_UNCERTAINTY / WONG_PARKER_MAX_RELATIVE_CHANGE
# transport_rate_over_wong_parker_status: whether a ratio to Wong & Parker can be read, per Shields number
WONG_PARKER_STATUS = ("evaluable", "near_threshold", "below_threshold")
# the heights above the bed datum, in d, of the variables flow_velocity_ratio_<k>d
FLOW_RATIO_LEVELS_OVER_D = (1, 2, 3)
# the coupled quantities per flow (clear_water: the coupled runs' sweep counterpart; mixed_flow: coupled)
FLOWS = {"clear_water": "", "mixed_flow": "_mixed"}
WHERE = {"clear_water": "clear water (the sweep)", "mixed_flow": "converged mixed flow (the coupled runs)"}
# variable: (how to read it from a study's datasets, units, long name)
QUANTITIES = {
    "particle_velocity_over_ustar": ("velocity", "1", "mean streamwise grain velocity over u*"),
    "micro_hop_fraction": ("statistics", "1", "fraction of group-stage hops lower than h_min"),
    "deposition_per_contact": ("statistics", "1", "depositions per bed contact"),
    "saltation_length_over_d": ("statistics", "1", "mean saltation length over d"),
    "saltation_height_over_d": ("statistics", "1", "mean saltation height over d"),
}


def meyer_peter_muller_star(shields, critical_shields):
    """q* = 8 (tau* - tau*c)^1.5 of Meyer-Peter & Mueller, 0 below tau*c: what transport_rate_over_mpm is over."""
    return 8.0 * np.clip(np.asarray(shields, dtype=float) - critical_shields, 0.0, None) ** 1.5


def on_grid(da, beds, shields):
    """``da`` (bed_model, shields, ...) on this study's beds and Shields numbers, NaN where it has none."""
    return da.reindex(bed_model=beds).reindex(shields=shields, method="nearest", tolerance=1e-9)


def coupled_values(velocity, correction, d, beds, shields, profile_shields, heights_over_d):
    """The coupled-flow quantities of one study: the grain velocity and q* per flow, the flow velocity
    over clear water at FLOW_RATIO_LEVELS_OVER_D and its profiles at ``profile_shields``."""
    critical_shields = float(velocity.attrs["critical_shields"])
    out = {}
    for flow, suffix in FLOWS.items():
        v = velocity.sel(flow=flow)
        mpm = xr.DataArray(meyer_peter_muller_star(v["shields"].values, critical_shields), coords=[v["shields"]])
        source = {
            "particle_velocity_over_ustar" + suffix: v["particle_velocity_over_ustar"],
            "particle_velocity_over_ustar" + suffix + "_se": v["particle_velocity_over_ustar_se"],
            "transport_rate_star" + suffix: v["transport_rate_over_mpm"] * mpm,
            "transport_rate_star" + suffix + "_se": v["transport_rate_over_mpm_se"] * mpm,
        }
        for name, da in source.items():
            if flow == "clear_water" and name.startswith("particle_velocity_over_ustar"):
                continue  # the sweep's, read with the other clear-water quantities
            out[name] = np.asarray(on_grid(da, beds, shields).transpose("bed_model", "shields").values, dtype=float)
    mixed, clear = correction["flow_velocity_mixed"], correction["flow_velocity_clear"]
    for k in FLOW_RATIO_LEVELS_OVER_D:
        ratio = mixed.interp(height=k * d) / clear.interp(height=k * d)
        out[f"flow_velocity_ratio_{k}d"] = np.asarray(
            on_grid(ratio, beds, shields).transpose("bed_model", "shields").values, dtype=float
        )
    for name, da in (("flow_velocity_mixed", mixed), ("flow_velocity_clear", clear)):
        da = da.reindex(bed_model=beds).reindex(shields=profile_shields, method="nearest", tolerance=1e-9)
        da = da.interp(height=heights_over_d * d)
        out[name] = np.asarray(da.transpose("bed_model", "shields", "height").values, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        out["flow_velocity_ratio"] = out["flow_velocity_mixed"] / out["flow_velocity_clear"]
    return out


def study_values(statistics, velocity, beds, shields):
    """The clear-water quantities of one study on (bed_model, shields), NaN where it has no such point."""
    d = float(statistics.attrs["grain_diameter"])
    clear_statistics = statistics.sel(flow="clear_water")
    clear_velocity = velocity.sel(flow="clear_water")
    source = {
        "particle_velocity_over_ustar": clear_velocity["particle_velocity_over_ustar"],
        "particle_velocity_over_ustar_se": clear_velocity["particle_velocity_over_ustar_se"],
        "micro_hop_fraction": statistics["micro_hop_fraction"],
        "deposition_per_contact": statistics["deposition_per_contact"],
        "saltation_length_over_d": clear_statistics["saltation_length"] / d,
        "saltation_length_over_d_se": clear_statistics["saltation_length_se"] / d,
        "saltation_height_over_d": clear_statistics["saltation_height"] / d,
        "saltation_height_over_d_se": clear_statistics["saltation_height_se"] / d,
    }
    out = {}
    for name, da in source.items():
        da = da.reindex(bed_model=beds).reindex(shields=shields, method="nearest", tolerance=1e-9)
        out[name] = np.asarray(da.transpose("bed_model", "shields").values, dtype=float)
    return out


COUPLED = {  # variable (and its _mixed twin): units, long name
    "particle_velocity_over_ustar": ("1", "mean streamwise grain velocity over u*"),
    "transport_rate_star": ("1", "dimensionless transport rate q* = q / sqrt(R g d^3)"),
}


def validation_dataset(studies, critical_shields):
    """``studies``: label -> (saltation statistics, grain velocity transport, mixed-flow correction)
    datasets; the first is this study's, whose beds, Shields numbers and profile heights the others are
    put on (NaN where a compared study has no such point)."""
    first_statistics, _, first_correction = next(iter(studies.values()))
    beds = [str(b) for b in first_statistics["bed_model"].values]
    shields = first_statistics["shields"].values.astype(float)
    profile_shields = np.array([shields.min(), shields.max()])
    heights_over_d = first_correction["height"].values / float(first_statistics.attrs["grain_diameter"])
    labels = list(studies)
    ds = xr.Dataset(
        coords=dict(
            model=("model", np.array(labels, dtype=object), {"long_name": "model variant (study)"}),
            bed_model=("bed_model", np.array(beds, dtype=object), {"long_name": "bed model"}),
            shields=("shields", shields, {"units": "1", "long_name": "Shields number"}),
            profile_shields=(
                "profile_shields",
                profile_shields,
                {"units": "1", "long_name": "Shields number of the flow profiles (the smallest and the largest)"},
            ),
            height_over_d=(
                "height_over_d",
                heights_over_d,
                {"units": "1", "long_name": "height above the bed datum over the grain diameter d", "positive": "up"},
            ),
        )
    )
    per_study = []
    for st, gv, mx in studies.values():
        values = study_values(st, gv, beds, shields)
        d = float(st.attrs["grain_diameter"])
        values.update(coupled_values(gv, mx, d, beds, shields, profile_shields, heights_over_d))
        per_study.append(values)
    dims = ("model", "bed_model", "shields")
    for name, (_, units, long_name) in QUANTITIES.items():
        ds[name] = (dims, np.stack([v[name] for v in per_study]), {"units": units, "long_name": long_name})
        if name + "_se" in per_study[0]:
            ds[name + "_se"] = (
                dims,
                np.stack([v[name + "_se"] for v in per_study]),
                {"units": units, "long_name": "seed-to-seed standard error of " + name},
            )
    studylib.add_fernandez_luque_van_beek(ds, shields, critical_shields, dims)
    add_coupled(ds, per_study, shields, dims)
    ds.attrs["critical_shields"] = float(critical_shields)
    ds.attrs["this_model"] = labels[0]
    ds.attrs["grain_diameter"] = first_statistics.attrs["grain_diameter"]
    hashes = []
    for statistics, velocity, correction in studies.values():
        for source in (statistics, velocity, correction):
            hashes += studylib.engine_hashes(source.attrs.get("engine_source_hash", ""))
    ds.attrs["engine_source_hash"] = studylib.engine_hash_attr(hashes)
    return ds


def wong_parker_status(shields):
    """Per Shields number, the index into WONG_PARKER_STATUS: below Wong & Parker's threshold, within
    WONG_PARKER_MARGIN above it, or evaluable."""
    excess = np.asarray(shields, dtype=float) - WONG_PARKER_CRITICAL_SHIELDS
    status = np.where(excess < WONG_PARKER_MARGIN - 1e-12, 1, 0)  # 1e-12: tau* = 0.057 is evaluable
    return np.where(excess <= 0, 2, status).astype(np.int8)


def add_coupled(ds, per_study, shields, dims):
    """``ds`` with the coupled quantities and their ratios to the references (Fernandez Luque & van
    Beek, Wong & Parker, the DEM-RANS band), clear water beside the mixed flow."""
    flvb = ds["fernandez_luque_van_beek"].values
    ds["fernandez_luque_van_beek_max_shields"] = (
        (),
        FERNANDEZ_LUQUE_VAN_BEEK_MAX_SHIELDS,
        {"units": "1", "long_name": "largest Shields number of Fernandez Luque & van Beek's fit (their range)"},
    )
    wong_parker = wong_parker_2006(shields)
    ds["wong_parker"] = (
        "shields",
        wong_parker,
        {"units": "1", "long_name": "q* of Wong & Parker (2006): 3.97 (tau* - 0.0495)^1.5"},
    )
    ds["transport_rate_over_wong_parker_status"] = (
        "shields",
        wong_parker_status(shields),
        {
            "long_name": "whether a q* ratio to Wong & Parker (2006) is evaluable at this Shields number: not within "
            f"{WONG_PARKER_MARGIN:g} of their threshold {WONG_PARKER_CRITICAL_SHIELDS:g} (where their threshold's "
            f"uncertainty of {WONG_PARKER_THRESHOLD_UNCERTAINTY:.4f} moves their q* by more than "
            f"{WONG_PARKER_MAX_RELATIVE_CHANGE:.0%}), nor below it (their q* is 0)",
            "flag_values": np.arange(len(WONG_PARKER_STATUS), dtype=np.int8),
            "flag_meanings": " ".join(WONG_PARKER_STATUS),
            "margin": WONG_PARKER_MARGIN,
        },
    )
    for flow, suffix in FLOWS.items():
        for name, (units, long_name) in COUPLED.items():
            full = name + suffix
            if full not in ds:
                ds[full] = (
                    dims,
                    np.stack([v[full] for v in per_study]),
                    {"units": units, "long_name": f"{long_name}, {WHERE[flow]}, mean over seeds"},
                )
                ds[full + "_se"] = (
                    dims,
                    np.stack([v[full + "_se"] for v in per_study]),
                    {"units": units, "long_name": "seed-to-seed standard error of " + full},
                )
        with np.errstate(invalid="ignore", divide="ignore"):
            ds["particle_velocity_over_fernandez_luque_van_beek" + suffix] = (
                dims,
                ds["particle_velocity_over_ustar" + suffix].values / flvb,
                {"units": "1", "long_name": f"mean grain velocity over Fernandez Luque & van Beek's, {WHERE[flow]}"},
            )
            ds["transport_rate_over_wong_parker" + suffix] = (
                dims,
                ds["transport_rate_star" + suffix].values / wong_parker,
                {
                    "units": "1",
                    "long_name": f"q* over Wong & Parker's, {WHERE[flow]} (not evaluable where "
                    "transport_rate_over_wong_parker_status is not 0: near or below their threshold)",
                    "ancillary_variables": "transport_rate_over_wong_parker_status",
                },
            )
    for k in FLOW_RATIO_LEVELS_OVER_D:
        ds[f"flow_velocity_ratio_{k}d"] = (
            dims,
            np.stack([v[f"flow_velocity_ratio_{k}d"] for v in per_study]),
            {
                "units": "1",
                "long_name": f"converged mixed-flow velocity over the clear-water log law {k} d above the bed datum "
                "(the mixed flow's mean over seeds)",
            },
        )
    profile_dims = ("model", "bed_model", "profile_shields", "height_over_d")
    for name, units, long_name in (
        ("flow_velocity_mixed", "m s-1", "converged mixed-flow velocity U(y), mean over seeds"),
        ("flow_velocity_clear", "m s-1", "clear-water log-law velocity U_clear(y)"),
        ("flow_velocity_ratio", "1", "converged mixed-flow velocity over the clear-water log law U(y) / U_clear(y)"),
    ):
        ds[name] = (profile_dims, np.stack([v[name] for v in per_study]), {"units": units, "long_name": long_name})
    for bound, value in zip(("lower", "upper"), DEM_RANS_VELOCITY_RATIO, strict=True):
        ds[f"dem_rans_velocity_ratio_{bound}"] = (
            (),
            value,
            {
                "units": "1",
                "long_name": f"{bound} bound of the fluid velocity over the clear-water one inside the transport "
                f"layer, {DEM_RANS_HEIGHTS_OVER_D[0]:g}-{DEM_RANS_HEIGHTS_OVER_D[1]:g} d above the bed at tau* about "
                f"{DEM_RANS_SHIELDS:g}, in the DEM-RANS simulations of Maurin et al. (2015, 2016)",
                "heights_over_d": np.array(DEM_RANS_HEIGHTS_OVER_D),
                "shields": DEM_RANS_SHIELDS,
            },
        )


def main(snakemake):
    paths = {snakemake.params.label: (snakemake.input.statistics, snakemake.input.velocity, snakemake.input.correction)}
    for label, results in snakemake.params.compare_with.items():
        paths[label] = tuple(
            f"{results}/datasets/{name}.nc"
            for name in ("saltation_statistics", "grain_velocity_transport", "mixed_flow_correction")
        )
    studies = {}
    for label, files in paths.items():
        loaded = []
        for path in files:
            with xr.open_dataset(path) as source:
                loaded.append(source.load())
        studies[label] = tuple(loaded)
    ds = validation_dataset(studies, snakemake.params.critical_shields)
    studylib.write_dataset(studylib.with_provenance(ds, snakemake, TITLE, SUMMARY), snakemake.output[0])
    logger.info(f"grain velocity / FLvB - 1: {np.round(ds['grain_velocity_deviation'].values, 2).tolist()}")
    for name in ("particle_velocity_over_fernandez_luque_van_beek_mixed", "transport_rate_over_wong_parker_mixed"):
        logger.info(f"{name}: {np.round(ds[name].values, 2).tolist()}")
    status = ds["transport_rate_over_wong_parker_status"].values
    for t, code in zip(ds["shields"].values, status, strict=True):
        if code:
            logger.warning(f"q* over Wong & Parker at tau* {t:g}: not evaluable ({WONG_PARKER_STATUS[code]})")
    logger.info(f"U / U_clear 1 d above the bed datum: {np.round(ds['flow_velocity_ratio_1d'].values, 2).tolist()}")


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
