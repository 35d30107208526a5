"""The grain velocity and the transport rate against the Shields number, in clear water (the sweep)
and in the mixed flow (the coupled runs), held against Fernandez Luque & van Beek (1976),
u_p / u* = 11.5 (1 - 0.7 u*c / u*), and Meyer-Peter & Mueller (docs/mixed_flow.md): the dataset of the
grain-velocity figure and of the mixed flow's section of the claims report."""

import logging

import numpy as np
import xarray as xr

import studylib

logger = logging.getLogger(__name__)

QUANTITIES = {  # variable: (units, long name)
    "particle_velocity_over_ustar": ("1", "mean streamwise grain velocity over u*"),
    "transport_rate_over_mpm": ("1", "transport rate N V u_p / (L B) over Meyer-Peter & Mueller"),
    "grain_shear_fraction": ("1", "grains' drag per unit bed area relative to rho u*^2"),
}
FLOWS = ("clear_water", "mixed_flow")
TITLE = "Grain velocity and transport rate against the Shields number, clear water and mixed flow"
SUMMARY = (
    "Mean streamwise grain velocity over u* and transport rate over Meyer-Peter & Mueller per bed model and Shields "
    "number, in clear water (the sweep, Meyer-Peter & Mueller grain count) and in the converged mixed flow (the "
    "coupled runs and their grain-count closure), with the relation of Fernandez Luque & van Beek (1976)."
)


def grain_velocity_transport(statistics, correction, critical_shields):
    """The dataset from the sweep's saltation statistics and the mixed-flow correction dataset."""
    beds = [str(b) for b in statistics["bed_model"].values]
    shields = statistics["shields"].values
    clear = statistics.sel(flow="clear_water")
    ds = xr.Dataset(
        coords=dict(
            flow=("flow", np.array(FLOWS, dtype=object), {"long_name": "flow model"}),
            bed_model=("bed_model", np.array(beds, dtype=object), {"long_name": "bed model"}),
            shields=("shields", np.array(shields, dtype=float), {"units": "1", "long_name": "Shields number"}),
        )
    )
    for name, (units, long_name) in QUANTITIES.items():
        values = np.full((2, len(beds), len(shields)), np.nan)
        errors = np.full_like(values, np.nan)
        values[0] = clear[name].sel(bed_model=beds).values
        errors[0] = clear[name + "_se"].sel(bed_model=beds).values
        mixed = correction[f"{name}_mixed"].sel(bed_model=beds).interp(shields=shields)
        values[1] = mixed.values
        errors[1] = correction[f"{name}_mixed_se"].sel(bed_model=beds).interp(shields=shields).values
        ds[name] = (("flow", "bed_model", "shields"), values, {"units": units, "long_name": long_name})
        ds[name + "_se"] = (
            ("flow", "bed_model", "shields"),
            errors,
            {"units": units, "long_name": "seed-to-seed standard error of " + name},
        )
    studylib.add_fernandez_luque_van_beek(ds, shields, critical_shields, ("flow", "bed_model", "shields"))
    ds.attrs["critical_shields"] = float(critical_shields)
    ds.attrs["coupling_closure"] = correction.attrs.get("coupling_closure", "")
    ds.attrs["fluid_closure"] = correction.attrs.get("fluid_closure", "prandtl_wall")
    ds.attrs["grain_diameter"] = statistics.attrs["grain_diameter"]
    ds.attrs["engine_source_hash"] = studylib.engine_hash_attr(
        studylib.engine_hashes(statistics.attrs.get("engine_source_hash", ""))
        + studylib.engine_hashes(correction.attrs.get("engine_source_hash", ""))
    )
    return ds


def main(snakemake):
    with xr.open_dataset(snakemake.input.statistics) as statistics, xr.open_dataset(snakemake.input.correction) as mx:
        ds = grain_velocity_transport(statistics.load(), mx.load(), snakemake.params.critical_shields)
    studylib.write_dataset(studylib.with_provenance(ds, snakemake, TITLE, SUMMARY), snakemake.output[0])
    logger.info(f"grain velocity / FLvB - 1: {np.round(ds['grain_velocity_deviation'].values, 2).tolist()}")


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
