"""The parameters of one run: a frozen, validated object built from a plain dict.

The keys are the ones `config.yaml` uses (flat, snake_case). Lengths that scale with the grain are
given as ratios to the diameter (suffix ``_over_d``); everything else is SI. Defaults are those of
``shared/MODEL.md`` §2 and the Readings it fixes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any, Mapping

BED_MODELS = ("temporarily_set", "regular", "irregular")

# MODEL.md §5, Table 2 of the paper: (tangential e, normal f) per bed model.
TABLE2_RESTITUTION = {
    "temporarily_set": (0.75, 0.75),
    "regular": (0.70, 0.40),
    "irregular": (0.55, 0.40),
}


class ParameterError(ValueError):
    """A parameter is missing, of the wrong type or out of its allowed range."""

    def __init__(self, name: str, message: str):
        super().__init__(f"parameter '{name}': {message}")
        self.name = name


def _positive(value: float) -> bool:
    return value > 0


@dataclass(frozen=True)
class RunParameters:
    # --- what to run -------------------------------------------------------------------------
    bed_model: str = "regular"
    shields: float = 0.23
    seed: int = 1
    group_stage: bool = True
    mixed_flow: bool = False
    # --- physics (MODEL.md §2) -------------------------------------------------------------
    grain_diameter: float = 0.005
    specific_gravity: float = 2.60
    gravity: float = 9.81
    kinematic_viscosity: float = 1.0e-6
    drag_coefficient_inf: float = 0.4
    added_mass_coefficient: float = 0.5
    shape_factor_2d: float = math.pi / 4
    shape_factor_3d: float = math.pi / 6
    energy_slope: float = 0.02
    von_karman: float = 0.4
    roughness_over_d: float = 1.0
    theoretical_bed_over_d: float = 0.25
    critical_shields: float = 0.047
    particle_restitution_tangential: float = 0.8
    particle_restitution_normal: float = 0.8
    # None means "Table 2 value of this bed model".
    bed_restitution_tangential: float | None = None
    bed_restitution_normal: float | None = None
    # --- geometry and bed models (MODEL.md §1, §6) --------------------------------------
    domain_length_over_d: float = 200.0
    slice_width_over_d: float = 1.0
    collision_level_over_d: float = 0.87
    repose_angle_deg: float = 30.0
    bed_height_std_over_d: float = 1.0 / 3.0
    virtual_grain_memory: float = 0.1
    # --- hops, trapping (MODEL.md §6) ----------------------------------------------------
    min_hop_height_over_d: float = 0.1
    deposition_speed_factor: float = 0.05
    max_contacts_without_saltation: int = 50
    launch_speed_over_ustar: float = 2.0
    # --- numerics and procedure (MODEL.md §7, §10) -----------------------------------------
    dt: float = 1.5e-4
    pilot_spinup_hops: int = 50
    pilot_saltations: int = 2000
    pilot_max_time: float = 600.0
    group_target_saltations: int = 20000
    group_max_time: float = 120.0
    checkpoint_interval: float = 0.5
    convergence_tolerance: float = 0.01
    convergence_checkpoints: int = 3
    max_grains: int = 5000
    height_bin_over_d: float = 0.05
    height_max_over_d: float = 12.0
    flow_table_points: int = 4001
    # --- mixed flow (MODEL.md §8) --------------------------------------------------------------
    fluid_density: float = 1000.0
    coupling_relaxation: float = 0.5
    coupling_tolerance: float = 0.02
    coupling_max_iterations: int = 12
    # Extra keys a caller attached (e.g. the workflow's case name); recorded, never used.
    labels: Mapping[str, str] = field(default_factory=dict)

    # ------------------------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> "RunParameters":
        """Build and validate from a plain dict; unknown keys are an error naming the key."""
        known = {f.name: f for f in fields(cls)}
        kwargs: dict[str, Any] = {}
        for key, raw in values.items():
            if key not in known:
                raise ParameterError(key, f"unknown parameter; allowed: {', '.join(sorted(known))}")
            kwargs[key] = _coerce(key, raw, known[key])
        params = cls(**kwargs)
        params.validate()
        return params

    def to_dict(self) -> dict[str, Any]:
        out = dataclasses.asdict(self)
        out["labels"] = dict(self.labels)
        return out

    def replace(self, **changes: Any) -> "RunParameters":
        merged = self.to_dict()
        merged.update(changes)
        return RunParameters.from_dict(merged)

    # --- validation --------------------------------------------------------------------------
    def validate(self) -> None:
        if self.bed_model not in BED_MODELS:
            raise ParameterError("bed_model", f"'{self.bed_model}' is not one of {', '.join(BED_MODELS)}")
        strictly_positive = [
            "shields", "grain_diameter", "gravity", "kinematic_viscosity", "drag_coefficient_inf",
            "shape_factor_2d", "shape_factor_3d", "energy_slope", "von_karman", "roughness_over_d",
            "slice_width_over_d", "collision_level_over_d", "bed_height_std_over_d", "dt",
            "pilot_max_time", "group_max_time", "checkpoint_interval", "convergence_tolerance",
            "height_bin_over_d", "height_max_over_d", "deposition_speed_factor", "launch_speed_over_ustar",
            "fluid_density", "coupling_tolerance",
        ]
        for name in strictly_positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ParameterError(name, f"must be a finite number > 0, got {value!r}")
        non_negative = ["added_mass_coefficient", "theoretical_bed_over_d", "critical_shields",
                        "min_hop_height_over_d", "virtual_grain_memory"]
        for name in non_negative:
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ParameterError(name, f"must be a finite number >= 0, got {value!r}")
        if not self.specific_gravity > 1:
            raise ParameterError("specific_gravity", f"must be > 1 (grains heavier than water), got {self.specific_gravity}")
        for name in ["particle_restitution_tangential", "particle_restitution_normal",
                     "bed_restitution_tangential", "bed_restitution_normal"]:
            value = getattr(self, name)
            if value is not None and not (0 <= value <= 1):
                raise ParameterError(name, f"must be in [0, 1], got {value}")
        if not (0 < self.repose_angle_deg < 90):
            raise ParameterError("repose_angle_deg", f"must be in (0, 90) degrees, got {self.repose_angle_deg}")
        L = self.domain_length_over_d
        if not (L >= 10 and float(L).is_integer()):
            raise ParameterError("domain_length_over_d",
                                 f"must be a whole number of diameters >= 10 (the regular bed must close on the period), got {L}")
        for name in ["pilot_spinup_hops", "pilot_saltations", "group_target_saltations",
                     "max_contacts_without_saltation", "convergence_checkpoints", "max_grains"]:
            value = getattr(self, name)
            if value < 1:
                raise ParameterError(name, f"must be a whole number >= 1, got {value}")
        if not (0 < self.coupling_relaxation <= 1):
            raise ParameterError("coupling_relaxation", f"must be in (0, 1], got {self.coupling_relaxation}")
        if self.coupling_max_iterations < 1:
            raise ParameterError("coupling_max_iterations", f"must be a whole number >= 1, got {self.coupling_max_iterations}")
        if self.flow_table_points < 100:
            raise ParameterError("flow_table_points", f"must be >= 100, got {self.flow_table_points}")
        if self.seed < 0:
            raise ParameterError("seed", f"must be a whole number >= 0, got {self.seed}")
        if self.theoretical_bed_over_d >= 0.5:
            raise ParameterError("theoretical_bed_over_d", f"must lie below the mean crest level (0.5 d), got {self.theoretical_bed_over_d}")
        # A grain may not cross more than a tenth of a diameter per step (the in-step contact
        # search and the neighbour cells assume it).
        top_speed = self.max_flow_speed
        if top_speed * self.dt > 0.1 * self.grain_diameter:
            limit = 0.1 * self.grain_diameter / top_speed
            raise ParameterError("dt", f"{self.dt} s lets a grain move {top_speed * self.dt / self.grain_diameter:.3f} d "
                                       f"per step at the flow speed {top_speed:.3f} m/s at the top of the tracked layer; allowed range 0 < dt <= {limit:.3g} s")
        if self.group_stage and self.shields <= self.critical_shields:
            raise ParameterError("shields", f"{self.shields} is at or below the critical Shields number "
                                            f"{self.critical_shields}: the group stage needs a transport rate "
                                            f"(allowed: shields > {self.critical_shields}, or group_stage: false)")
        if self.checkpoint_interval < 10 * self.dt:
            raise ParameterError("checkpoint_interval", f"must be at least 10 time steps ({10 * self.dt} s)")

    # --- derived quantities (SI) -----------------------------------------------------------
    @property
    def submerged_specific_gravity(self) -> float:  # R = s - 1
        return self.specific_gravity - 1.0

    @property
    def friction_velocity(self) -> float:  # u* = sqrt(tau* R g d)
        return math.sqrt(self.shields * self.submerged_specific_gravity * self.gravity * self.grain_diameter)

    @property
    def flow_depth(self) -> float:  # h = u*^2 / (g I_e)
        return self.friction_velocity ** 2 / (self.gravity * self.energy_slope)

    @property
    def slope_angle(self) -> float:
        return math.atan(self.energy_slope)

    @property
    def roughness_height(self) -> float:
        return self.roughness_over_d * self.grain_diameter

    @property
    def theoretical_bed(self) -> float:  # y_r
        return self.theoretical_bed_over_d * self.grain_diameter

    @property
    def domain_length(self) -> float:
        return self.domain_length_over_d * self.grain_diameter

    @property
    def slice_width(self) -> float:
        return self.slice_width_over_d * self.grain_diameter

    @property
    def max_flow_speed(self) -> float:
        """The fastest a grain can move: the fluid speed at the top of the tracked layer (grains are
        driven by drag towards U and never overtake it by much)."""
        top = min(self.flow_depth, self.height_max_over_d * self.grain_diameter)
        z = top - self.theoretical_bed
        if z <= self.roughness_height / 30:
            return self.friction_velocity
        return self.friction_velocity / self.von_karman * math.log(30 * z / self.roughness_height)

    @property
    def bed_restitution(self) -> tuple[float, float]:
        """(e, f): tangential and normal coefficient at bed contacts."""
        e0, f0 = TABLE2_RESTITUTION[self.bed_model]
        e = e0 if self.bed_restitution_tangential is None else self.bed_restitution_tangential
        f = f0 if self.bed_restitution_normal is None else self.bed_restitution_normal
        return float(e), float(f)

    @property
    def deposition_speed(self) -> float:  # v_dep = factor * sqrt(R g d)
        return self.deposition_speed_factor * math.sqrt(self.submerged_specific_gravity * self.gravity * self.grain_diameter)


def _coerce(name: str, raw: Any, spec: dataclasses.Field) -> Any:
    """Turn YAML/CLI values into the field's type, with an error that names the parameter."""
    default = spec.default if spec.default is not dataclasses.MISSING else None
    if name == "labels":
        if not isinstance(raw, Mapping):
            raise ParameterError(name, "must be a mapping of strings")
        return {str(k): str(v) for k, v in raw.items()}
    if name == "bed_model":
        if not isinstance(raw, str):
            raise ParameterError(name, f"must be one of {', '.join(BED_MODELS)}, got {raw!r}")
        return raw.strip().replace("-", "_")
    if isinstance(default, bool):
        if isinstance(raw, bool):
            return raw
        if isinstance(raw, str) and raw.lower() in ("true", "false", "yes", "no", "1", "0"):
            return raw.lower() in ("true", "yes", "1")
        raise ParameterError(name, f"must be true or false, got {raw!r}")
    if raw is None and name.startswith("bed_restitution"):
        return None
    if isinstance(default, int) and not isinstance(default, bool):
        try:
            value = float(raw)
        except (TypeError, ValueError):
            raise ParameterError(name, f"must be a whole number, got {raw!r}") from None
        if not value.is_integer():
            raise ParameterError(name, f"must be a whole number, got {raw!r}")
        return int(value)
    if isinstance(raw, bool):
        raise ParameterError(name, f"must be a number, got {raw!r}")
    try:
        value = float(raw)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a number, got {raw!r}") from None
    if math.isnan(value):
        raise ParameterError(name, "must be a number, got NaN")
    return value


# name: (units, explanation) — used by the CLI's --help and as the long names of the attributes.
PARAMETER_DOCS = {
    "bed_model": ("", "bed model: temporarily_set, regular or irregular"),
    "shields": ("1", "Shields number tau* = u*^2 / (R g d)"),
    "seed": ("1", "random seed (bed, placement, virtual grains, re-entrainment)"),
    "group_stage": ("", "run the group stage after the pilot stage (needs shields > critical_shields)"),
    "mixed_flow": ("", "couple grains and flow (PSI-cell mixed flow, MODEL.md §8) instead of the clear-water log law"),
    "grain_diameter": ("m", "grain diameter d"),
    "specific_gravity": ("1", "specific gravity s of the grains"),
    "gravity": ("m s-2", "gravitational acceleration g"),
    "kinematic_viscosity": ("m2 s-1", "kinematic viscosity of water"),
    "drag_coefficient_inf": ("1", "C_D at infinite Reynolds number, eq. (5)"),
    "added_mass_coefficient": ("1", "added-mass coefficient C_M"),
    "shape_factor_2d": ("1", "2-D shape factor A2 (pi/4 for a sphere)"),
    "shape_factor_3d": ("1", "3-D shape factor A3 (pi/6 for a sphere)"),
    "energy_slope": ("1", "energy slope I_e; bed slope angle atan(I_e)"),
    "von_karman": ("1", "von Karman constant"),
    "roughness_over_d": ("d", "equivalent roughness k_s in diameters"),
    "theoretical_bed_over_d": ("d", "origin y_r of the log law above the bed datum, in diameters"),
    "critical_shields": ("1", "critical Shields number in Meyer-Peter & Mueller"),
    "particle_restitution_tangential": ("1", "e_p, tangential coefficient of grain-grain collisions"),
    "particle_restitution_normal": ("1", "f_p, normal coefficient of grain-grain collisions"),
    "bed_restitution_tangential": ("1", "e at bed contacts (default: Table 2 value of the bed model)"),
    "bed_restitution_normal": ("1", "f at bed contacts (default: Table 2 value of the bed model)"),
    "domain_length_over_d": ("d", "length L of the periodic domain, whole diameters"),
    "slice_width_over_d": ("d", "width B of the slice the moving grains occupy"),
    "collision_level_over_d": ("d", "collision level y_c of the temporarily-set bed"),
    "repose_angle_deg": ("degree", "repose angle theta_b of the irregular bed"),
    "bed_height_std_over_d": ("d", "standard deviation sigma_d of the irregular bed heights"),
    "virtual_grain_memory": ("s", "time window in which two overlapping virtual grains count as an overlap"),
    "min_hop_height_over_d": ("d", "h_min: lower hops are micro-hops, not saltations"),
    "deposition_speed_factor": ("1", "v_dep / sqrt(R g d): slower grains after a contact are deposited"),
    "max_contacts_without_saltation": ("1", "contacts in a row without a saltation before deposition"),
    "launch_speed_over_ustar": ("u*", "vertical launch speed before any rebound sample exists"),
    "dt": ("s", "time step of RK4"),
    "pilot_spinup_hops": ("1", "hops of pilot spin-up discarded from the statistics"),
    "pilot_saltations": ("1", "saltations the pilot stage collects"),
    "pilot_max_time": ("s", "simulated-time limit of the pilot stage"),
    "group_target_saltations": ("1", "saltations the group stage needs before it may stop"),
    "group_max_time": ("s", "simulated-time limit of the group stage"),
    "checkpoint_interval": ("s", "simulated time between checkpoints"),
    "convergence_tolerance": ("1", "relative change of the running means allowed per checkpoint"),
    "convergence_checkpoints": ("1", "checkpoints in a row that must meet the tolerance"),
    "max_grains": ("1", "largest group the run may create"),
    "height_bin_over_d": ("d", "bin width of the existence density"),
    "height_max_over_d": ("d", "top of the existence-density bins"),
    "flow_table_points": ("1", "points of the tabulated flow profile"),
    "fluid_density": ("kg m-3", "density of water (the particle drag per unit volume of the mixed flow)"),
    "coupling_relaxation": ("1", "under-relaxation of the mixed-flow velocity profile per iteration"),
    "coupling_tolerance": ("u*", "largest change of U(y) between iterations at which the coupling has converged"),
    "coupling_max_iterations": ("1", "iteration limit of the flow-particle coupling"),
    "labels": ("", "free-form labels recorded in the output"),
}
