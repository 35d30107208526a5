"""Per-run reduction shared by the sweep aggregations: one pass over a run file, returning the
group-stage saltation sample and the run's counters (NaN-safe for runs with few saltations)."""
import numpy as np
import xarray as xr

import studylib

HOP_FIELDS = ("hop_length", "hop_height", "u_in", "v_in", "u_out", "v_out")


def read_run(path):
    with xr.open_dataset(path) as run:
        mask = studylib.group_saltation_mask(run)
        group_hops = run["hop_stage"].values == studylib.STAGE_GROUP
        g = run.sel(stage="group")
        out = {f: run[f].values[mask] for f in HOP_FIELDS}
        out.update(
            bed_model=str(run["bed_model"].values), shields=float(run["shields"].values), seed=int(run["seed"].values),
            grain_diameter=float(run.attrs["param_grain_diameter"]),
            friction_velocity=float(np.sqrt(float(run["shields"].values) * (float(run.attrs["param_specific_gravity"]) - 1)
                                            * float(run.attrs["param_gravity"]) * float(run.attrs["param_grain_diameter"]))),
            hops=int(group_hops.sum()), saltations=int(mask.sum()),
            micro_hop_fraction=float(g["micro_hop_fraction"]), depositions=float(g["depositions"]),
            bed_contacts=float(g["bed_contacts"]), grain_collisions=float(g["grain_collisions"]),
            n_grains=float(g["n_grains"]), simulated_time=float(g["simulated_time"]),
            wall_time=float(run["wall_time"].sum()), converged=float(g["stage_converged"]),
            engine_source_hash=run.attrs["engine_source_hash"],
        )
    return out
