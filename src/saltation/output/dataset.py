"""The xarray Dataset of one run (docs/study.md): CF units and long names, the ACDD global attributes
and per-variable metadata of metadata.py, every parameter, the engine version and source hash."""

from __future__ import annotations

import datetime as _dt
import hashlib
import json

import numpy as np
import xarray as xr

from .. import assumptions, provenance, run_quality
from ..analysis.momentum_budget import BUDGET_ATTRIBUTES, momentum_budget
from ..analysis.virtual_grain_overlaps import count_virtual_grain_overlaps
from ..analysis.windows import STANDARD_ERROR_BATCHES, batch_means_standard_error
from ..impl import layout
from ..simulation import SimulationResult, StageResult, hop_takeoff_times, saltation_mask
from . import metadata
from .netcdf import parameter_attributes

STAGES = ("pilot", "group")

HOP_VARIABLES = {
    # field: (variable name, units, long name)
    "length": ("hop_length", "m", "hop length, landing minus take-off x (unwrapped)"),
    "height": ("hop_height", "m", "hop height, maximum centre height minus take-off centre height"),
    "max_height": ("hop_max_centre_height", "m", "maximum centre height during the hop"),
    "duration": ("hop_duration", "s", "hop duration"),
    "takeoff_x": ("takeoff_x", "m", "take-off contact x within the period"),
    "takeoff_y": ("takeoff_y", "m", "take-off contact centre height"),
    "landing_x": ("landing_x", "m", "landing contact x within the period"),
    "landing_y": ("landing_y", "m", "landing contact centre height"),
    "u_in": ("u_in", "m s-1", "streamwise velocity just before the landing contact"),
    "v_in": ("v_in", "m s-1", "bed-normal velocity just before the landing contact"),
    "u_out": ("u_out", "m s-1", "streamwise velocity just after the take-off contact"),
    "v_out": ("v_out", "m s-1", "bed-normal velocity just after the take-off contact"),
    "alpha_takeoff": ("alpha_takeoff", "rad", "contact angle alpha of the take-off contact (eq. 6)"),
    "alpha_landing": ("alpha_landing", "rad", "contact angle alpha of the landing contact (eq. 6)"),
    "particle": ("hop_particle", "1", "index of the grain within its stage"),
    "landing_time": ("landing_time", "s", "simulated time of the landing contact within its stage"),
    "grain_collisions": ("hop_grain_collisions", "1", "grain-grain collisions of the grain during the hop"),
}

COUNTERS = {
    "bed_contacts": "bed contacts",
    "contact_events": "bed-contact events: a grain's contacts within one move (a step or the carry-on after a "
    "grain collision) count once; each ends a hop",
    "grain_collisions": "grain-grain collisions",
    "depositions": "depositions (trapped grains re-entrained)",
    "deposited_by_speed": "depositions: speed after contact below v_dep",
    "deposited_by_contacts": "depositions: too many contacts without a saltation",
    "deposited_in_pocket": "depositions: kept bouncing in a pocket within one step",
    "steps": "time steps",
}


def _stage_list(result: SimulationResult) -> list[StageResult | None]:
    return [result.pilot, result.group]


def build_dataset(result: SimulationResult) -> xr.Dataset:
    params = result.params
    d = params.grain_diameter
    edges = result.pilot.statistics.height_edges
    centres = 0.5 * (edges[:-1] + edges[1:])
    stages = _stage_list(result)

    ds = xr.Dataset()
    ds = ds.assign_coords(
        height=(
            "height",
            centres,
            {
                "units": "m",
                "long_name": "height of the grain centre above the bed datum",
                "bin_width": float(edges[1] - edges[0]),
            },
        ),
        stage=("stage", np.array(STAGES, dtype=object), {"long_name": "run stage"}),
    )
    e, f = params.bed_restitution
    scalar_coords = {
        "bed_model": (params.bed_model, None, "bed model"),
        "shields": (params.shields, "1", "Shields number"),
        "seed": (params.seed, "1", "random seed"),
        "bed_restitution_tangential": (e, "1", "tangential coefficient e at bed contacts"),
        "bed_restitution_normal": (f, "1", "normal coefficient f at bed contacts"),
    }
    for name, (value, units, long_name) in scalar_coords.items():
        attrs = {"long_name": long_name}
        if units:
            attrs["units"] = units
        ds = ds.assign_coords({name: ((), value, attrs)})

    # --- existence density and velocity by height, per stage, over its estimation window ---
    dens = np.full((2, centres.size), np.nan)
    umean = np.full((2, centres.size), np.nan)
    drag_edges = None
    for k, st in enumerate(stages):
        if st is not None:
            dens[k] = st.statistics.existence_density()
            umean[k] = st.statistics.mean_velocity_by_height()
            edges_k, at_centres, spread = st.drag_profile(params)
            if drag_edges is None:
                drag_edges = edges_k
                drag_at_centres = np.full((2, len(edges_k) - 1), np.nan)
                drag = np.full((2, len(edges_k) - 1), np.nan)
            drag_at_centres[k], drag[k] = at_centres, spread
    ds["existence_density"] = (
        ("stage", "height"),
        dens,
        {
            "units": "m-1",
            "long_name": "vertical existence probability density of the grain centre "
            "(time-weighted over all grains, integral 1 over the bins)",
        },
    )
    ds["mean_particle_velocity_by_height"] = (
        ("stage", "height"),
        umean,
        {"units": "m s-1", "long_name": "mean streamwise particle velocity at each height"},
    )
    ds = ds.assign_coords(
        drag_height=(
            "drag_height",
            0.5 * (drag_edges[:-1] + drag_edges[1:]),
            {
                "units": "m",
                "long_name": "height above the bed datum of the particle-drag cells",
                "bin_width": float(drag_edges[1] - drag_edges[0]),
            },
        )
    )
    ds["particle_drag_density"] = (
        ("stage", "drag_height"),
        drag,
        {
            "units": "N m-3",
            "long_name": "time-averaged streamwise fluid drag on the grains per unit "
            "volume, each grain's drag spread over the height it occupies "
            "(F_p of the mixed flow)",
        },
    )
    ds["particle_drag_density_at_centres"] = (
        ("stage", "drag_height"),
        drag_at_centres,
        {"units": "N m-3", "long_name": "the same drag binned at the grain centres"},
    )

    # --- hops ---
    hop_blocks, window_flags = [], []
    for st in stages:
        if st is not None:
            block = st.tracker.hop_records()
            hop_blocks.append(block)
            takeoff = hop_takeoff_times(block)
            window_flags.append(
                (block[:, layout.H_STAGE] == st.code) & (takeoff >= st.window_start) & (takeoff < st.window_end)
            )
    hops = np.concatenate(hop_blocks) if hop_blocks else np.zeros((0, layout.N_HOP))
    for fld, (name, units, long_name) in HOP_VARIABLES.items():
        column = layout.HOP_FIELDS.index(fld)
        ds[name] = (
            ("hop",),
            hops[:, column].astype(np.int32 if fld in ("particle", "grain_collisions") else np.float64),
            {"units": units, "long_name": long_name},
        )
    ds["hop_stage"] = (
        ("hop",),
        hops[:, layout.H_STAGE].astype(np.int8),
        {
            "long_name": "run stage of the hop",
            "flag_values": np.array([0, 1, 2], dtype=np.int8),
            "flag_meanings": " ".join(layout.STAGE_NAMES),
        },
    )
    ds["is_saltation"] = (
        ("hop",),
        saltation_mask(hops, params).astype(np.int8),
        {
            "long_name": "hop height >= min_hop_height (a saltation, not a micro-hop)",
            "flag_values": np.array([0, 1], dtype=np.int8),
            "flag_meanings": "micro_hop saltation",
        },
    )
    ds["hop_in_window"] = (
        ("hop",),
        (np.concatenate(window_flags) if window_flags else np.zeros(0, bool)).astype(np.int8),
        {
            "long_name": "the hop took off inside its stage's estimation window (the sample of every "
            "statistic of the stage)",
            "flag_values": np.array([0, 1], dtype=np.int8),
            "flag_meanings": "outside_window in_window",
        },
    )
    ds["hop_is_relayed"] = (
        ("hop",),
        (hops[:, layout.H_GRAIN_COLLISIONS] > 0).astype(np.int8),
        {
            "long_name": "grain collisions relayed the hop (at least one during the flight)",
            "flag_values": np.array([0, 1], dtype=np.int8),
            "flag_meanings": "collision_free relayed",
        },
    )

    # --- per-stage summaries over the window, and counters ---
    def per_stage(fn, default=np.nan):
        return np.array([fn(st) if st is not None else default for st in stages])

    def mean_of(st, column, collision_free=False):
        salt = st.window_saltations(params)
        if collision_free:
            salt = salt[salt[:, layout.H_GRAIN_COLLISIONS] == 0]
        return salt[:, column].mean() if len(salt) else np.nan

    def batch_se(st, column):
        salt = st.window_saltations(params)
        return batch_means_standard_error(salt[:, column], hop_takeoff_times(salt))

    ds["saltations"] = (
        "stage",
        per_stage(lambda st: len(st.window_saltations(params)), 0).astype(np.int64),
        {"units": "1", "long_name": "number of saltations in the estimation window"},
    )
    ds["micro_hop_fraction"] = (
        "stage",
        per_stage(lambda st: 1 - len(st.window_saltations(params)) / max(1, len(st.window_hops()))),
        {"units": "1", "long_name": "fraction of the window's hops lower than min_hop_height"},
    )
    ds["relayed_saltation_fraction"] = (
        "stage",
        per_stage(
            lambda st: (
                float(np.mean(st.window_saltations(params)[:, layout.H_GRAIN_COLLISIONS] > 0))
                if len(st.window_saltations(params))
                else np.nan
            )
        ),
        {"units": "1", "long_name": "fraction of the window's saltations relayed by at least one grain collision"},
    )
    for word, column in (("length", layout.H_LENGTH), ("height", layout.H_HEIGHT)):
        ds[f"mean_saltation_{word}"] = (
            "stage",
            per_stage(lambda st, c=column: mean_of(st, c)),
            {"units": "m", "long_name": f"mean saltation {word} over the estimation window"},
        )
        ds[f"mean_saltation_{word}_batch_se"] = (
            "stage",
            per_stage(lambda st, c=column: batch_se(st, c)),
            {
                "units": "m",
                "long_name": f"batch-means standard error of mean_saltation_{word} "
                f"({STANDARD_ERROR_BATCHES} batches in take-off order)",
            },
        )
        ds[f"mean_saltation_{word}_collision_free"] = (
            "stage",
            per_stage(lambda st, c=column: mean_of(st, c, True)),
            {"units": "m", "long_name": f"mean {word} of the window's saltations without a grain collision"},
        )
    for name, long_name in COUNTERS.items():
        ds[name] = (
            "stage",
            per_stage(lambda st, n=name: st.tracker.counter(n), 0).astype(np.int64),
            {"units": "1", "long_name": long_name},
        )
    ds["n_grains"] = (
        "stage",
        per_stage(lambda st: st.tracker.n_grains, 0).astype(np.int64),
        {"units": "1", "long_name": "number of moving grains"},
    )
    ds["simulated_time"] = (
        "stage",
        per_stage(lambda st: st.tracker.time),
        {"units": "s", "long_name": "simulated time"},
    )
    ds["window_start"] = (
        "stage",
        per_stage(lambda st: st.window_start),
        {"units": "s", "long_name": "start of the estimation window (end of the burn-in, MSER on the trace)"},
    )
    ds["window_end"] = (
        "stage",
        per_stage(lambda st: min(st.window_end, st.tracker.time)),
        {"units": "s", "long_name": "end of the estimation window (the stage's stopping instant)"},
    )
    ds["window_drain_time"] = (
        "stage",
        per_stage(lambda st: st.drain_time, 0.0),
        {"units": "s", "long_name": "simulated time after the window closed, for its hops to land"},
    )
    ds["censored_window_hops"] = (
        "stage",
        per_stage(lambda st: st.censored_hops, 0).astype(np.int64),
        {"units": "1", "long_name": "hops that took off in the window and were still in flight at the end"},
    )
    ds["wall_time"] = (
        "stage",
        per_stage(lambda st: st.wall_time),
        {"units": "s", "long_name": "wall-clock time of the stage"},
    )
    ds["mean_particle_velocity"] = (
        "stage",
        per_stage(lambda st: st.statistics.mean_particle_velocity()),
        {"units": "m s-1", "long_name": "time-weighted mean streamwise particle velocity"},
    )
    ds["time_fraction_below_bins"] = (
        "stage",
        per_stage(lambda st: st.statistics.fraction_outside_bins()[0]),
        {"units": "1", "long_name": "fraction of grain time with the centre below y = 0"},
    )
    ds["time_fraction_above_bins"] = (
        "stage",
        per_stage(lambda st: st.statistics.fraction_outside_bins()[1]),
        {"units": "1", "long_name": "fraction of grain time with the centre above the top bin"},
    )
    budgets = [momentum_budget(st.statistics, params) if st is not None else None for st in stages]
    for name, (units, long_name) in BUDGET_ATTRIBUTES.items():
        values = np.array([b[name] if b is not None else np.nan for b in budgets])
        ds[name] = (
            "stage",
            np.nan_to_num(values).astype(np.int8) if name == "over_budget" else values,
            {"units": units, "long_name": long_name},
        )
    ds["stage_converged"] = (
        "stage",
        per_stage(lambda st: int(st.converged), 0).astype(np.int8),
        {
            "long_name": "stage stopped on its criterion (1) or at its time limit (0)",
            "flag_values": np.array([0, 1], dtype=np.int8),
            "flag_meanings": "time_limit criterion_met",
        },
    )
    targets = {"pilot": params.pilot_saltations, "group": params.group_target_saltations}
    ds["quality_flags"] = (
        "stage",
        np.array(
            [
                run_quality.stage_flags(
                    int(ds.saltations[i]), targets[name], bool(ds.stage_converged[i]), float(ds.micro_hop_fraction[i])
                )
                if stages[i] is not None
                else 0
                for i, name in enumerate(STAGES)
            ],
            dtype=np.int8,
        ),
        {
            "long_name": "what the stage fell short of (bits; 0: nothing): its saltation target, its stopping "
            "criterion, a majority of saltations among its hops "
            f"(micro-hop fraction > {run_quality.MICRO_HOP_MAJORITY})",
            "flag_masks": np.array(run_quality.FLAG_MASKS, dtype=np.int8),
            "flag_meanings": " ".join(run_quality.FLAG_MEANINGS),
        },
    )
    ds["grains_per_unit_area"] = (
        (),
        float(result.grains_per_area),
        {"units": "m-2", "long_name": "moving grains per unit bed area from Meyer-Peter & Mueller"},
    )
    ds["pilot_spinup_time"] = (
        (),
        float(result.pilot.spinup_time),
        {"units": "s", "long_name": "simulated time of the pilot spin-up"},
    )

    # --- virtual grains (temporarily-set bed) and their overlaps (Fig. 6) ---
    vg_blocks = [st.tracker.virtual_records() for st in stages if st is not None]
    vg = np.concatenate(vg_blocks) if vg_blocks else np.zeros((0, layout.N_VIRTUAL))
    vst = vg[:, layout.VG_STAGE].astype(np.int8)
    ds["virtual_grain_time"] = (
        ("virtual_grain",),
        vg[:, layout.VG_T],
        {"units": "s", "long_name": "time a virtual bed grain was placed"},
    )
    ds["virtual_grain_x"] = (
        ("virtual_grain",),
        vg[:, layout.VG_X],
        {"units": "m", "long_name": "virtual bed grain centre x"},
    )
    ds["virtual_grain_y"] = (
        ("virtual_grain",),
        vg[:, layout.VG_Y],
        {"units": "m", "long_name": "virtual bed grain centre height"},
    )
    ds["virtual_grain_stage"] = (
        ("virtual_grain",),
        vst,
        {
            "long_name": "run stage of the contact",
            "flag_values": np.array([0, 1, 2], dtype=np.int8),
            "flag_meanings": " ".join(layout.STAGE_NAMES),
        },
    )
    overlaps = np.zeros(2, dtype=np.int64)
    overlapping = np.zeros(2, dtype=np.int64)
    for k, code in enumerate((layout.STAGE_PILOT, layout.STAGE_GROUP)):
        sel = vg[vst == code]
        if len(sel):
            order = np.argsort(sel[:, layout.VG_T], kind="stable")
            sel = sel[order]
            overlaps[k], overlapping[k] = count_virtual_grain_overlaps(
                np.ascontiguousarray(sel[:, layout.VG_T]),
                np.ascontiguousarray(sel[:, layout.VG_X]),
                np.ascontiguousarray(sel[:, layout.VG_Y]),
                params.virtual_grain_memory,
                d,
                params.domain_length,
            )
    ds["virtual_grain_overlaps"] = (
        "stage",
        overlaps,
        {
            "units": "1",
            "long_name": "pairs of virtual bed grains placed within "
            "virtual_grain_memory of each other that overlap (Fig. 6)",
        },
    )
    ds["virtual_grains_overlapping"] = (
        "stage",
        overlapping,
        {"units": "1", "long_name": "virtual bed grains that overlap at least one other"},
    )

    # --- the bed ---
    ds["bed_grain_x"] = (("bed_grain",), result.bed.grains_x, {"units": "m", "long_name": "bed grain centre x"})
    ds["bed_grain_y"] = (("bed_grain",), result.bed.grains_y, {"units": "m", "long_name": "bed grain centre height"})

    # --- the flow ---
    ds["flow_velocity"] = (
        ("flow_height",),
        result.flow.velocity,
        {"units": "m s-1", "long_name": f"fluid velocity U(y) ({result.flow.name})"},
    )
    ds = ds.assign_coords(
        flow_height=("flow_height", result.flow.y, {"units": "m", "long_name": "height of the flow-profile grid"})
    )

    # --- convergence trace ---
    trace = result.group.trace if result.group is not None else []
    for key, units, long_name in (
        ("time", "s", "simulated time at the checkpoint"),
        ("hops", "1", "hops recorded"),
        ("saltations", "1", "saltations landed that took off after the burn-in judged so far"),
        ("mean_length", "m", "running mean saltation length after the burn-in judged so far"),
        ("mean_height", "m", "running mean saltation height after the burn-in judged so far"),
        ("window_start", "s", "end of the burn-in judged from the trace so far (MSER)"),
    ):
        ds[f"checkpoint_{key}"] = (
            ("checkpoint",),
            np.array([row[key] for row in trace], dtype=float),
            {"units": units, "long_name": long_name + " (group stage)"},
        )

    ds.attrs.update(global_attributes(result))
    return metadata.apply_variable_metadata(ds)


def run_name(params) -> str:
    """The run's name in the ACDD ``id`` when no workflow names it: its parameters' hash, so the
    same parameters give the same id."""
    text = json.dumps(params.to_dict(), sort_keys=True)
    return "run-" + hashlib.sha256(text.encode()).hexdigest()[:16]


def run_summary(result: SimulationResult) -> str:
    """What the run is, in a sentence: the flow, the grain count and the options beyond the paper."""
    params = result.params
    flow = (
        "the two-way coupled mixed flow (grain count: " + params.coupling_closure + ")"
        if params.mixed_flow
        else "the clear-water log-law flow"
        if result.flow.name == "clear_water_log_law"
        else result.flow.name
    )
    options = [
        name
        for name, on in (
            ("eddy-interaction turbulence", params.turbulence != "none"),
            (f"Wiberg & Smith lift (C_L = {params.lift_coefficient:g})", params.lift_coefficient > 0),
            ("wet restitution", params.wet_restitution_coefficient > 0),
        )
        if on
    ]
    return (
        f"Lagrangian 2-D tracking of saltating grains in {flow} (RK4, E0 bed contacts, hard-sphere grain collisions) "
        "after Gotoh, Watanabe, Tsujimoto & Nakagawa; pilot stage with one grain and group stage with the Meyer-Peter "
        "& Mueller number of grains"
        + ("; beyond the paper: " + ", ".join(options) if options else " (the paper's model)")
        + "."
    )


def global_attributes(result: SimulationResult) -> dict:
    """The run's global attributes, with the placeholders of the config's ``metadata:`` section (as
    from the CLI; the workflow puts in its own with metadata.set_project, simulation_job.py)."""
    params = result.params
    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    from_parameters = parameter_attributes(params)  # checked before the run (netcdf.check_output)
    attrs = {
        **metadata.global_attributes(
            None,
            kind="run",
            name=run_name(params),
            title=f"Bedload saltation over the {params.bed_model.replace('_', '-')} bed "
            f"at Shields number {params.shields:g}",
            summary=run_summary(result),
            source=f"saltation engine {provenance.engine_version()} (source sha256 {provenance.engine_source_hash()})",
            history=f"{now} created by saltation {provenance.engine_version()}",
            created=now,
            version=f"saltation {provenance.engine_version()}",
        ),
        "engine_version": provenance.engine_version(),
        "engine_source_hash": provenance.engine_source_hash(),
        "package_versions": json.dumps(provenance.package_versions(), sort_keys=True),
        "flow_profile": result.flow.name,
        "seed": from_parameters.pop("seed"),
        "pilot_stop_reason": result.pilot.stop_reason,
        "group_stop_reason": result.group.stop_reason if result.group else "no group stage",
        "parameters_json": from_parameters.pop("parameters_json"),
        # the physical assumptions of the model the run breaks (assumptions.py), one per line
        "physics_warnings": "\n".join(a.message for a in assumptions.broken_assumptions(params)),
    }
    attrs.update(from_parameters)
    return attrs


def build_coupled_dataset(coupled) -> xr.Dataset:
    """The run in the converged mixed flow, plus the coupled profiles and the iteration history."""
    from ..flow.profile import clear_water_profile

    ds = build_dataset(coupled.simulation)
    params = coupled.simulation.params
    sol = coupled.solution
    clear = clear_water_profile(params)
    ds["clear_water_flow_velocity"] = (
        ("flow_height",),
        clear.velocity,
        {"units": "m s-1", "long_name": "clear-water log-law velocity U(y) (docs/model.md §4)"},
    )
    ds["mixed_flow_solution_velocity"] = (
        ("flow_height",),
        sol.profile.velocity,
        {"units": "m s-1", "long_name": "mixed-flow velocity solved from the last run's particle drag"},
    )
    ds["fluid_shear_stress"] = (
        ("flow_height",),
        sol.fluid_shear,
        {"units": "Pa", "long_name": "fluid shear stress tau_f(y) of the mixed flow"},
    )
    ds["particle_drag_on_flow_grid"] = (
        ("flow_height",),
        sol.particle_drag,
        {"units": "N m-3", "long_name": "particle drag per unit volume F_p(y) on the flow grid"},
    )
    scalars = {
        "fluid_shear_at_bed": (sol.fluid_shear_at_bed, "Pa", "fluid shear stress at the bed (y_r + k_s/30)"),
        "particle_shear_at_bed": (sol.particle_shear_at_bed, "Pa", "integrated particle drag above the bed"),
        "total_shear_at_bed": (sol.total_shear_at_bed, "Pa", "total shear rho g I_e (h - y_bed)"),
        "fluid_bed_shear_fraction": (
            sol.fluid_shear_at_bed / (params.fluid_density * params.friction_velocity**2),
            "1",
            "fluid shear at the bed relative to rho u*^2",
        ),
        "mixed_flow_bed_height": (sol.bed_height, "m", "height where the mixed-flow velocity vanishes"),
        "coupling_converged": (
            int(coupled.converged),
            "1",
            "coupling iteration met its tolerance (1) or hit its limit (0)",
        ),
        "coupling_wall_time": (coupled.wall_time, "s", "wall-clock time of all coupling iterations"),
        "mpm_grains": (coupled.mpm_grains, "1", "the clear-water Meyer-Peter & Mueller count of the first iteration"),
        "min_fluid_shear": (float(np.min(sol.fluid_shear)), "Pa", "smallest fluid shear stress over the depth"),
    }
    if sol.fluid_closure != "prandtl_wall":
        scalars["bed_grain_shear"] = (
            sol.bed_grain_shear,
            "Pa",
            "drag of the fluid on the resting grains of the bed per unit bed area (grain-aware fluid closure)",
        )
        scalars["stress_balance_error"] = (
            sol.stress_balance_error,
            "1",
            "largest |tau_f + tau_p - rho u*^2 (1 - y/h)| / (rho u*^2) above the dense bed, tau_p the grains' "
            "drag above",
        )
        for name, values, long_name in (
            ("solid_fraction_moving", sol.solid_fraction_moving, "solid fraction of the moving grains"),
            ("solid_fraction_bed", sol.solid_fraction_bed, "solid fraction of the bed's top layer"),
        ):
            ds[name] = (("flow_height",), values, {"units": "1", "long_name": long_name})
    reference = coupled.same_count_reference or {}
    for key in ("mean_length", "mean_height", "mean_u_in", "mean_v_in", "mean_u_out", "mean_v_out"):
        value = reference.get(key, coupled.history[0][key])
        units = "m" if key in ("mean_length", "mean_height") else "m s-1"
        scalars[f"same_count_clear_water_{key}"] = (
            value,
            units,
            f"{key.replace('_', ' ')} of saltations in clear water with the final grain count "
            "(the reference of the same-count ratios; the first iteration's when the count did not change)",
        )
    for name, (value, units, long_name) in scalars.items():
        ds[name] = ((), value, {"units": units, "long_name": long_name})
    history = coupled.history
    for key, units, long_name in (
        (
            "change",
            "1",
            "largest difference between the flow of the iteration's run and the flow its drag implies, relative to u*",
        ),
        ("bed_shear_fraction", "1", "fluid shear at the bed / total shear at the bed"),
        ("fluid_bed_shear_fraction", "1", "fluid shear at the bed relative to rho u*^2"),
        ("min_fluid_shear", "Pa", "smallest fluid shear stress tau_f(y) over the depth (negative: not a steady flow)"),
        ("n_grains", "1", "moving grains of the iteration's run"),
        ("balance_ratio", "1", "the grain-count closure's wanted / found (1 at balance; closures.py)"),
        ("pickup_rate", "s-1", "pick-ups per second over the domain (Nakagawa & Tsujimoto, fluid shear at the bed)"),
        ("deposition_rate", "s-1", "depositions per second over the domain in the iteration's window"),
        ("fluid_bed_shields", "1", "Shields number of the fluid shear at the bed"),
        ("grain_shear_fraction", "1", "grains' drag per unit bed area relative to rho u*^2"),
        ("particle_velocity_over_ustar", "1", "mean streamwise grain velocity over u*"),
        ("transport_rate_over_mpm", "1", "the iteration's transport rate over Meyer-Peter & Mueller"),
        ("saltations", "1", "saltations of the iteration's run"),
        ("mean_length", "m", "mean saltation length of the iteration's run"),
        ("mean_height", "m", "mean saltation height of the iteration's run"),
        ("mean_u_in", "m s-1", "mean streamwise impact velocity of the iteration's saltations"),
        ("mean_v_in", "m s-1", "mean bed-normal impact velocity of the iteration's saltations"),
        ("mean_u_out", "m s-1", "mean streamwise rebound velocity of the iteration's saltations"),
        ("mean_v_out", "m s-1", "mean bed-normal rebound velocity of the iteration's saltations"),
        ("grains_per_area", "m-2", "grains per area Meyer-Peter & Mueller gives with the iteration's own pilot"),
        ("wall_time", "s", "wall-clock time of the iteration's run"),
        (
            "averaged_iterations",
            "1",
            "full-length iterations at the iteration's grain count whose residuals the noise-aware rule averages",
        ),
        (
            "mean_residual",
            "1",
            "largest |mean of U_solved - U_ran| over those iterations, relative to u* (noise_aware rule)",
        ),
        (
            "residual_noise",
            "1",
            "largest standard deviation of one iteration's U_solved - U_ran over those iterations, relative to u*",
        ),
    ):
        name = "coupling_iteration_wall_time" if key == "wall_time" else f"coupling_{key}"
        ds[name] = (
            ("coupling_iteration",),
            np.array([row[key] for row in history], dtype=float),
            {"units": units, "long_name": long_name},
        )
    ds = ds.assign_coords(
        coupling_iteration=(
            "coupling_iteration",
            np.array([row["iteration"] for row in history]),
            {"long_name": "coupling iteration"},
        )
    )
    ds.attrs["title"] = ds.attrs["title"] + " (mixed flow, two-way coupled)"
    ds.attrs["coupling_note"] = (
        "coupling_iteration 1 runs in the clear-water flow with the same seed and numerics: "
        "its statistics are this run's clear-water reference for the correction ratios"
    )
    fluid = {
        "prandtl_wall": "PSI-cell mixed flow: mixing length kappa (y - y_r) sqrt(1 - y/h) from a wall at y_r + k_s/30",
        "li_sawamoto": "volume-averaged mixed flow into the bed's top layer: Li & Sawamoto mixing length, hindered bed "
        "drag (Maurin et al. 2015)",
        "duran_andreotti_claudin": "volume-averaged mixed flow into the bed's top layer: Duran, Andreotti & Claudin "
        "(2012) mixing length, hindered bed drag",
    }[params.fluid_closure]
    ds.attrs["coupling"] = (
        f"{fluid}, each grain's drag spread over its "
        f"height; grain-count closure {params.coupling_closure}; every iteration a whole run (pilot and group stage) "
        "with the same seed"
    )
    ds.attrs["coupling_closure"] = params.coupling_closure
    ds.attrs["coupling_stop_reason"] = coupled.stop_reason
    ds.attrs["fluid_closure"] = params.fluid_closure
    return metadata.apply_variable_metadata(ds)
