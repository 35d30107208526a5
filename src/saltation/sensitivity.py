"""Global sensitivity of the model's bedload statistics to its uncertain parameters (SALib): Morris
screening of every parameter a modeller would ask about, then Sobol indices with confidence
intervals on the few that matter (docs/beyond_the_paper.md, "Global sensitivity").

Every sample runs at every Shields number of the design with the same seeds (common random numbers),
so that the differences between samples are the parameters' and not the seeds'. The outputs per run:
the mean grain velocity over u*, the mean saltation length and height [d], the micro-hop fraction and
the clear-water transport rate q* = N V u_p / (L B sqrt(R g d^3)).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from .analysis.momentum_budget import transport_rate
from .calibration import BOUNDS_WET
from .parameters import ParameterError, RunParameters
from .simulation import simulate

OUTPUTS = ("grain_velocity", "mean_length", "mean_height", "micro_hop_fraction", "transport_rate")
OUTPUT_UNITS = {
    "grain_velocity": ("1", "mean streamwise grain velocity over u*"),
    "mean_length": ("1", "mean saltation length over d"),
    "mean_height": ("1", "mean saltation height over d"),
    "micro_hop_fraction": ("1", "fraction of hops lower than min_hop_height"),
    "transport_rate": ("1", "clear-water transport rate q* = q / sqrt(R g d^3)"),
}


@dataclass(frozen=True)
class Range:
    low: float
    high: float
    reason: str


# The ranges a modeller would ask about (the design's defaults; config key sensitivity.ranges
# narrows or widens them inside RunParameters' own limits).
RANGES = {
    "bed_restitution_tangential": Range(
        BOUNDS_WET["bed_restitution_tangential"].low,
        BOUNDS_WET["bed_restitution_tangential"].high,
        "the calibration's physical bounds",
    ),
    "bed_restitution_normal": Range(
        BOUNDS_WET["bed_restitution_normal"].low,
        BOUNDS_WET["bed_restitution_normal"].high,
        "the calibration's physical bounds (fluid included)",
    ),
    "drag_coefficient_inf": Range(0.3, 0.6, "C_D at large Re of natural sand grains"),
    "roughness_over_d": Range(1.0, 3.0, "k_s of a plane gravel or sand bed, 1-3 d (docs/model.md §3: about 2.5 d)"),
    "added_mass_coefficient": Range(0.3, 0.7, "0.5 for a sphere in unbounded fluid, more near a wall"),
    "lift_coefficient": Range(0.0, 0.4, "Wiberg & Smith's 0.2 and the spread of measured lift on bed grains"),
    "turbulence_intensity_u": Range(1.8, 2.6, "the scatter of sigma_u/u* near the bed about Nezu & Nakagawa's 2.30"),
    "turbulence_intensity_v": Range(1.0, 1.5, "the scatter of sigma_v/u* about Nezu & Nakagawa's 1.27"),
    "eddy_lifetime_coefficient": Range(0.5, 2.0, "the eddy lifetime's order-one constant"),
    "von_karman": Range(0.36, 0.42, "measured kappa in open channels"),
    "repose_angle_deg": Range(25.0, 40.0, "the repose angle of natural sand and gravel (irregular bed)"),
}


def problem(names: list[str], ranges: dict | None = None) -> dict:
    """SALib's problem: the parameters and their ranges (``ranges`` overrides RANGES: name -> [low, high])."""
    ranges = ranges or {}
    bounds = []
    for name in names:
        if name in ranges:
            low, high = ranges[name]
        elif name in RANGES:
            low, high = RANGES[name].low, RANGES[name].high
        else:
            raise ParameterError("sensitivity.parameters", f"'{name}' has no range; known: {', '.join(RANGES)}")
        if not low < high:
            raise ParameterError("sensitivity.ranges", f"{name}: low {low} must be < high {high}")
        bounds.append([float(low), float(high)])
    return {"num_vars": len(names), "names": list(names), "bounds": bounds}


def run_outputs(params: RunParameters) -> dict:
    """The design's outputs of one run."""
    result = simulate(params)
    group = result.group
    measured = group.measurements(params)
    d = params.grain_diameter
    u_p = group.statistics.mean_particle_velocity()
    q = transport_rate(result.n_grains, u_p, params)  # the group's own count, not its time average
    # A run without saltations measured no length or height (NaN), but SALib's indices need a number
    # from every sample: such a run counts as hops of length and height 0 (no saltation, no hop).
    mean_length = measured.mean("length") if measured.n_saltations else 0.0
    mean_height = measured.mean("height") if measured.n_saltations else 0.0
    return dict(
        grain_velocity=u_p / params.friction_velocity,
        mean_length=mean_length / d,
        mean_height=mean_height / d,
        micro_hop_fraction=measured.micro_hop_fraction,
        transport_rate=q / math.sqrt((params.specific_gravity - 1) * params.gravity * d**3),
    )


def evaluate(base: RunParameters, names: list[str], samples: np.ndarray, shields, seeds, jobs: int = 1) -> np.ndarray:
    """Outputs [sample, shields, output], averaged over ``seeds`` (the same seeds for every sample)."""
    cases = [(i, k, s) for i in range(len(samples)) for k in range(len(shields)) for s in seeds]

    def one(case):
        i, k, seed = case
        values = {name: float(v) for name, v in zip(names, samples[i], strict=True)}
        params = base.replace(shields=float(shields[k]), seed=int(seed), **values)
        out = run_outputs(params)
        return [out[name] for name in OUTPUTS]

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:  # the kernels release the GIL
        rows = list(pool.map(one, cases))
    y = np.zeros((len(samples), len(shields), len(OUTPUTS)))
    for (i, k, _), row in zip(cases, rows, strict=True):
        y[i, k] += np.asarray(row) / len(seeds)
    return y


def morris(base, names, shields, seeds, trajectories, levels=4, seed=1, jobs=1, ranges=None) -> dict:
    """Morris elementary effects: mu*, its 95 % bootstrap interval, mu and sigma per
    [parameter, shields, output], and the design's samples and outputs."""
    from SALib.analyze import morris as analyze
    from SALib.sample import morris as sample

    prob = problem(names, ranges)
    x = sample.sample(prob, N=trajectories, num_levels=levels, seed=seed)
    y = evaluate(base, names, x, shields, seeds, jobs)
    shape = (len(names), len(shields), len(OUTPUTS))
    out = {key: np.zeros(shape) for key in ("mu_star", "mu_star_conf", "mu", "sigma")}
    for k in range(len(shields)):
        for j in range(len(OUTPUTS)):
            si = analyze.analyze(prob, x, y[:, k, j], num_levels=levels, conf_level=0.95, seed=seed)
            for key in out:
                out[key][:, k, j] = si[key]
    out["samples"], out["outputs"] = x, y
    return out


def screen(mu_star: np.ndarray, threshold: float, max_parameters: int) -> list[int]:
    """The parameters that matter: mu* at least ``threshold`` of the largest mu* of some output at some
    Shields number, the most important first, at most ``max_parameters`` (at least two)."""
    scale = np.max(mu_star, axis=0, keepdims=True)
    relative = np.divide(mu_star, scale, out=np.zeros_like(mu_star), where=scale > 0)
    importance = relative.max(axis=(1, 2))
    order = [int(i) for i in np.argsort(-importance, kind="stable")]
    chosen = [i for i in order if importance[i] >= threshold][:max_parameters]
    return chosen if len(chosen) >= 2 else order[:2]


def sobol(base, names, shields, seeds, base_samples, seed=1, jobs=1, ranges=None) -> dict:
    """First-order and total Sobol indices with 95 % bootstrap intervals per [parameter, shields,
    output] (Saltelli's sampling, N (k + 2) runs per Shields number and seed)."""
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample

    prob = problem(names, ranges)
    x = sample.sample(prob, base_samples, calc_second_order=False, seed=seed)
    y = evaluate(base, names, x, shields, seeds, jobs)
    shape = (len(names), len(shields), len(OUTPUTS))
    out = {key: np.zeros(shape) for key in ("S1", "S1_conf", "ST", "ST_conf")}
    for k in range(len(shields)):
        for j in range(len(OUTPUTS)):
            column = y[:, k, j]
            if np.ptp(column) == 0:  # an output the parameters do not move: no variance to share
                continue
            si = analyze.analyze(prob, column, calc_second_order=False, conf_level=0.95, seed=seed)
            for key in out:
                out[key][:, k, j] = si[key]
    out["samples"], out["outputs"] = x, y
    return out


def design_size(n_parameters: int, trajectories: int, sobol_parameters: int, base_samples: int, n_shields, n_seeds):
    """Runs of a design: Morris r (k + 1), Sobol N (k_s + 2), each per Shields number and seed."""
    runs = trajectories * (n_parameters + 1) + base_samples * (sobol_parameters + 2)
    return runs * n_shields * n_seeds


def dataset(names, sobol_names, shields, screening: dict, indices: dict, attrs: dict | None = None):
    """The Morris and Sobol tables as an xarray Dataset on (parameter | sobol_parameter, shields, output)."""
    import xarray as xr

    dims = ("parameter", "shields", "output")
    sdims = ("sobol_parameter", "shields", "output")
    ds = xr.Dataset(
        coords=dict(
            parameter=("parameter", list(names), {"long_name": "parameter of the Morris screening"}),
            sobol_parameter=("sobol_parameter", list(sobol_names), {"long_name": "parameter of the Sobol analysis"}),
            shields=("shields", np.asarray(shields, float), {"units": "1", "long_name": "Shields number tau*"}),
            output=("output", list(OUTPUTS), {"long_name": "model output"}),
        )
    )
    about = "; ".join(f"{k}: {v[1]}" for k, v in OUTPUT_UNITS.items())
    for key, long_name in (
        ("mu_star", "Morris mean absolute elementary effect mu*"),
        ("mu_star_conf", "half width of the 95 % bootstrap interval of mu*"),
        ("mu", "Morris mean elementary effect mu"),
        ("sigma", "Morris standard deviation of the elementary effects"),
    ):
        ds[f"morris_{key}"] = (dims, screening[key], {"units": "1", "long_name": long_name, "comment": about})
    for key, long_name in (
        ("S1", "first-order Sobol index"),
        ("S1_conf", "half width of the 95 % bootstrap interval of the first-order Sobol index"),
        ("ST", "total Sobol index"),
        ("ST_conf", "half width of the 95 % bootstrap interval of the total Sobol index"),
    ):
        ds[f"sobol_{key}"] = (sdims, indices[key], {"units": "1", "long_name": long_name})
    ranges = np.array([[RANGES[n].low, RANGES[n].high] if n in RANGES else [np.nan, np.nan] for n in names])
    ds["sensitivity_range_low"] = ("parameter", ranges[:, 0], {"units": "1", "long_name": "low end of the range"})
    ds["sensitivity_range_high"] = ("parameter", ranges[:, 1], {"units": "1", "long_name": "high end of the range"})
    ds["sensitivity_output_mean"] = (
        ("shields", "output"),
        screening["outputs"].mean(axis=0),
        {"units": "1", "long_name": "mean of each output over the Morris design", "comment": about},
    )
    ds.attrs.update(attrs or {})
    return ds
