"""The engine part of the study's config.yaml: which of its sections hold engine parameters, and how
they flatten into the parameters of one run.

The workflow (``workflow/rules/common.smk``) and ``saltation run --config config.yaml`` (``cli.py``)
both flatten a study config here, so that the same config means the same run to both. The sections
come from the parameters' own declarations (``parameters.SECTIONS``), so a new section is declared
once.
"""

from __future__ import annotations

from .parameters import SECTIONS, ParameterError, parameters_of_section

# The declared sections that are no whole section of config.yaml: "run" parameters are set per job by
# the workflow, "bed_model" parameters sit in the bed model's block of BED_SECTION, and the coupling's
# ("mixed_flow") share their section with keys of the workflow's own (seeds, numerics overrides).
_NOT_WHOLE_SECTIONS = ("run", "bed_model", "mixed_flow")
ENGINE_SECTIONS = tuple(s for s in SECTIONS if s not in _NOT_WHOLE_SECTIONS)
BED_SECTION = "bed_models"
COUPLING_SECTION = "mixed_flow"
# The fluid is every run's (the clear-water runs' momentum budget in Pa), though its key sits with the
# coupling: each dataset records it and refuses runs of different fluids (workflow/scripts/studylib.py).
FLUID_KEY = "fluid_density"


def is_study_config(loaded: dict) -> bool:
    """The study's config.yaml (sections of parameters) rather than a flat file of parameters."""
    return any(isinstance(loaded.get(k), dict) for k in (*ENGINE_SECTIONS, BED_SECTION))


def _mapping(config: dict, key: str, source, section: str | None = None) -> dict:
    block = config.get(key, {})
    if not isinstance(block, dict):
        raise ParameterError("config", f"{source}: section '{section or key}' must be a mapping of parameters")
    return block


def study_engine_values(config: dict, bed: str, source="config") -> dict:
    """The engine parameters every run of ``bed`` shares in the study ``config``: its engine sections
    flattened, the block of the bed model and the fluid. The study's own keys (sweep, figures, the
    coupling's workflow keys, ...) are left out; a missing section is an empty one (a user's flume file
    may hold a few keys), one that is no mapping is refused naming ``source``."""
    values: dict = {}
    for section in ENGINE_SECTIONS:
        values.update(_mapping(config, section, source))
    beds = config.get(BED_SECTION, {})
    values.update(_mapping(beds, bed, source, f"{BED_SECTION}.{bed}") if isinstance(beds, dict) else {})
    coupling = config.get(COUPLING_SECTION, {})
    if isinstance(coupling, dict) and FLUID_KEY in coupling:
        values[FLUID_KEY] = coupling[FLUID_KEY]
    return values


def coupled_engine_values(config: dict) -> dict:
    """What a two-way coupled run of the study ``config`` adds to ``study_engine_values``: the coupling
    section's engine parameters, its numerics overrides (coupled runs may step differently) and
    ``mixed_flow`` on."""
    coupling = config[COUPLING_SECTION]
    values = {k: coupling[k] for k in parameters_of_section(COUPLING_SECTION) if k in coupling}
    values.update(coupling.get("numerics", {}))
    values["mixed_flow"] = True
    return values
