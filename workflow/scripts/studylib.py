"""Helpers shared by the workflow scripts: logging to the job log, atomic output, seed statistics,
provenance, and the common look of the figures.

Snakemake does not track this module; a change here that should redo outputs needs
`snakemake --forcerun <rule>` (docs/study.md says so).
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import importlib.metadata
import json
import logging
import platform
import sys
from pathlib import Path

import numpy as np

from saltation.impl.records import STAGE_GROUP  # hop_stage code of the group stage; the module imports no numba

BED_LABELS = {"temporarily_set": "temporarily set", "regular": "regular", "irregular": "irregular"}
BED_STYLE = {  # one colour and marker per bed model in every figure
    "temporarily_set": dict(color="#1b9e77", marker="o"),
    "regular": dict(color="#d95f02", marker="s"),
    "irregular": dict(color="#7570b3", marker="^"),
}


LOG_FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


def configure_logging(snakemake, level=logging.INFO):
    """Send the `logging` records of this process, and its warnings, to the job's log file
    (snakemake.log[0]). An uncaught exception is logged there too before Python prints it, so the
    log of a failed job explains itself."""
    handler = logging.FileHandler(snakemake.log[0], mode="w")
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    logging.basicConfig(level=level, handlers=[handler], force=True)
    logging.captureWarnings(True)
    previous_hook = sys.excepthook

    def log_uncaught(exc_type, exc_value, exc_traceback):
        logging.getLogger("uncaught").critical("the job failed", exc_info=(exc_type, exc_value, exc_traceback))
        previous_hook(exc_type, exc_value, exc_traceback)

    sys.excepthook = log_uncaught
    stop_cleanly_on_sigterm()


def stop_cleanly_on_sigterm():
    """SIGTERM (a cluster's pre-emption, Snakemake cancelling the job) raised as SystemExit, as
    SIGINT raises KeyboardInterrupt: the job's writer then removes its temporary file on the way out
    instead of the process dying mid-write (Python's default for SIGTERM runs no clean-up)."""
    import signal

    def stop(signum, frame):
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, stop)


# --- atomic output ---------------------------------------------------------------------------
@contextlib.contextmanager
def atomic_path(path, suffix="", needed=0):
    """Yield a temporary path next to `path` and rename it over `path` only on success, so an
    interrupted job never leaves a half-written file that looks finished; a full disk is raised as
    an error naming the file and the space it needs (saltation.output.atomic, `needed` bytes)."""
    from saltation.output.atomic import atomic_path as engine_atomic_path

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with engine_atomic_path(path, suffix=suffix, needed=needed) as tmp:
        yield tmp


def write_dataset(ds, path):
    from saltation.output.netcdf import write_netcdf

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    write_netcdf(ds, path)


def write_text(path, text):
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)


def study_stamp(study):
    """The study, its flume (grain, specific gravity, slope) and model variant a figure was made with,
    as its corner shows them: the study by its name (config archive.name, key "name"), so that a
    user's own flume is not taken for the paper's; the variant (validation.label) names the model."""
    flume = (
        f"d = {study['grain_diameter'] * 1e3:g} mm, s = {study['specific_gravity']:g}, slope {study['energy_slope']:g}"
    )
    named = f"{study['name']}: {flume}" if study.get("name") else flume
    return f"{named} (model variant: {study['variant']})"


def save_figure(fig, png, pdf, dpi, study=None):
    """PNG and PDF, atomically; ``study`` (figure params "study", common.smk) stamps the grain and the
    variant in the top right corner, so that a figure copied out of its study still says what it shows."""
    if study:
        fig.text(0.99, 1.0, study_stamp(study), fontsize=7, color="0.25", ha="right", va="bottom")
    # No creation date in the PDF, so that an unchanged figure is byte-identical between runs.
    for target, kw in ((png, dict(dpi=dpi)), (pdf, dict(metadata={"CreationDate": None}))):
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=Path(target).suffix[1:], bbox_inches="tight", **kw)


# --- statistics ------------------------------------------------------------------------------
def seed_mean_se(values, axis=-1):
    """Mean over seeds, its standard error (sample std / sqrt(n), ddof=1) and the number of seeds
    with a finite value. NaN where no seed (mean) or fewer than two seeds (SE) have a value, so
    runs without saltations do not poison the others."""
    values = np.asarray(values, dtype=float)
    n = np.sum(np.isfinite(values), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        total = np.nansum(values, axis=axis)
        mean = np.where(n > 0, total / np.maximum(n, 1), np.nan)
        dev = np.where(np.isfinite(values), values - np.expand_dims(mean, axis), 0.0)
        var = np.sum(dev * dev, axis=axis) / np.maximum(n - 1, 1)
        se = np.where(n > 1, np.sqrt(var / np.maximum(n, 1)), np.nan)
    return mean, se, n


def sweep_inputs(files, beds, shields, seeds):
    """(ib, it, js, bed, tau, seed, path) over inputs ordered bed x shields x seed, as the rules
    list them."""
    files = list(files)
    assert len(files) == len(beds) * len(shields) * len(seeds), "inputs must be ordered bed x shields x seed"
    for ib, bed in enumerate(beds):
        for it, tau in enumerate(shields):
            for js, seed in enumerate(seeds):
                yield ib, it, js, bed, tau, seed, files[(ib * len(shields) + it) * len(seeds) + js]


# The two readings of a saltation in the group stage: the paper's hop from contact to contact, and
# the hops that no grain collision relayed (what a flume camera would record as one hop).
HOP_SELECTIONS = {
    "all": "every saltation, contact to contact (the paper's hop)",
    "collision_free": "saltations without a grain collision during the flight",
}


def group_saltation_mask(ds, selection="all"):
    """Saltations (height >= h_min) of the group stage that took off in its estimation window: the
    sample of the figures; ``selection`` "collision_free" keeps those no grain collision relayed."""
    mask = (
        (ds["hop_stage"].values == STAGE_GROUP) & (ds["is_saltation"].values == 1) & (ds["hop_in_window"].values == 1)
    )
    if selection == "collision_free":
        mask &= ds["hop_grain_collisions"].values == 0
    elif selection != "all":
        raise ValueError(f"unknown hop selection {selection!r}; known: {', '.join(HOP_SELECTIONS)}")
    return mask


def add_selection(ds, other, selection, names):
    """``ds`` with the variables ``names`` of ``other`` (the same dataset for another hop selection)
    added as ``<name>_<selection>`` (``<name>_<selection>_se`` for a standard error), their long names
    saying which hops they count."""
    for name in names:
        var = other[name].copy()
        var.attrs["long_name"] = f"{var.attrs.get('long_name', name)} ({HOP_SELECTIONS[selection]})"
        base, se = (name[:-3], "_se") if name.endswith("_se") else (name, "")
        ds[f"{base}_{selection}{se}"] = var
    return ds


# --- provenance ------------------------------------------------------------------------------
def package_versions():
    from saltation.provenance import package_versions as engine_packages

    versions = dict(engine_packages())
    for name in ("snakemake", "matplotlib", "saltation"):
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def provenance_attrs(snakemake, title, summary, engine_hashes=()):
    """The CF/ACDD global attributes of a dataset (saltation.output.metadata, with the config's
    `metadata:` section, the rule's `metadata` param) plus what made the file: rule, config slice
    (the rule's other params), engine hashes of the runs it reads, package versions."""
    from saltation.output import metadata
    from saltation.provenance import engine_version

    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    hashes = sorted(set(engine_hashes))
    # not `expected`, what the input checks compared each run with: every run file records its own
    params = {k: _plain(v) for k, v in snakemake.params.items() if k not in ("metadata", "expected")}
    return {
        **metadata.global_attributes(
            _plain(getattr(snakemake.params, "metadata", None)),
            kind="dataset",
            name=f"datasets/{Path(snakemake.output[0]).stem}",
            title=title,
            summary=summary,
            source="saltation study pipeline (Snakemake), engine source sha256 " + (", ".join(hashes) or "n/a"),
            history=f"{now} rule {snakemake.rule} from {len(snakemake.input)} input file(s)",
            created=now,
            version=f"saltation {engine_version()}",
        ),
        "workflow_rule": snakemake.rule,
        "engine_source_hash": ", ".join(hashes) if hashes else "n/a",
        "package_versions": json.dumps(package_versions(), sort_keys=True),
        "computing_platform": platform.platform(),
        "config_slice": json.dumps(params, sort_keys=True),
    }


def engine_hash_attr(hashes):
    """The `engine_source_hash` attribute of a dataset made from runs with these engine hashes."""
    return ", ".join(sorted(set(hashes)))


def engine_hashes(attr):
    """The engine hashes an `engine_source_hash` attribute names (the inverse of engine_hash_attr)."""
    return [h.strip() for h in str(attr).split(",") if h.strip()]


def with_provenance(ds, snakemake, title, summary):
    """`ds` with the provenance attributes of this job first (provenance_attrs, from the engine
    hashes its aggregation recorded in `engine_source_hash`), then the dataset's own attributes, the
    physics it was made with (physics_attrs: from the run files and datasets it reads, and from its
    own ``physics_*`` attributes, which must all agree), and every variable's standard name and
    coverage_content_type (saltation.output.metadata)."""
    from saltation.output.metadata import apply_variable_metadata

    own = dict(ds.attrs)
    hashes = engine_hashes(own.pop("engine_source_hash", ""))
    made_by = {f"the dataset {Path(snakemake.output[0]).name} itself": _pop_physics(own)}
    physics = physics_attrs({**made_by, **{path: physics_of_file(path) for path in own_inputs(snakemake)}})
    ds.attrs = {**provenance_attrs(snakemake, title, summary, hashes), **own, **physics}
    return apply_variable_metadata(ds)


# --- the physics a dataset was made with -----------------------------------------------------------
# What every run of a dataset shares and a reader needs to know which flume and model it describes, as
# the global attributes physics_<name> (the run files' param_<name>), with their units (None: a name).
RUN_PHYSICS = {
    "grain_diameter": "m",
    "specific_gravity": "1",
    "energy_slope": "1",
    "kinematic_viscosity": "m2 s-1",
    "fluid_density": "kg m-3",
    "gravity": "m s-2",
    # the options beyond the paper (saltation.warmup.OPTION_SWITCHES), off in the paper's model
    "turbulence": None,
    "lift_coefficient": "1",
    "wet_restitution_coefficient": "1",
}
PHYSICS = "physics_"
# The (e, f) of each bed model, one value or one per calibration case (paired by position).
RESTITUTION = {"tangential": "bed_restitution_tangential", "normal": "bed_restitution_normal"}
FLOWS = {0: "clear water", 1: "two-way coupled (mixed flow)"}
FLOW_SEPARATOR = "; "
# The input of a rule that holds other studies' datasets, compared with this one (validation.smk): they
# carry their own physics, which is not this dataset's.
COMPARED_INPUT = "compared"


class PhysicsMismatch(ValueError):
    """The inputs of a dataset were made with different physics: the dataset would mix two flumes."""


def own_inputs(snakemake):
    """The netCDF inputs of this job made by its own study (not those of COMPARED_INPUT)."""
    compared = getattr(snakemake.input, COMPARED_INPUT, None) or []
    compared = {str(compared)} if isinstance(compared, (str, Path)) else set(map(str, compared))
    return [str(p) for p in snakemake.input if str(p).endswith(".nc") and str(p) not in compared]


def physics_of_file(path):
    """The physics of one netCDF input: a run file's from its parameters (param_*), a dataset's from
    its physics_* attributes (none in a dataset written before them)."""
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        attrs = nc.__dict__
    if "parameters_json" in attrs:
        return physics_of_run(json.loads(attrs["parameters_json"]))
    return _pop_physics(dict(attrs))


def physics_of_run(params):
    """{name: value} of one run's parameters (a run file's parameters_json), the flow and the bed
    model's (e, f) as {"bed_restitution": {bed: {(e, f)}}, "flow": {...}}."""
    from saltation.parameters import TABLE2_RESTITUTION
    from saltation.warmup import options_in_use, options_label

    physics = {name: _plain(params[name]) for name in RUN_PHYSICS if name in params}
    physics["model_options"] = options_label(options_in_use(params))
    physics["flow"] = {FLOWS[int(bool(params.get("mixed_flow", False)))]}
    bed = str(params["bed_model"])
    # a coefficient left unset (None) is the bed model's Table-2 value, as the engine reads it
    pair = tuple(
        float(TABLE2_RESTITUTION[bed][i] if params.get(key) is None else params[key])
        for i, key in enumerate(RESTITUTION.values())
    )
    physics["bed_restitution"] = {bed: {pair}}
    return physics


def _pop_physics(attrs):
    """The physics_* attributes of ``attrs`` (removed from it), in the form of physics_of_run."""
    physics, original = {}, dict(attrs)
    for key in [k for k in attrs if k.startswith(PHYSICS)]:
        value = attrs.pop(key)
        name = key[len(PHYSICS) :]
        if name == "flow":
            physics["flow"] = set(str(value).split(FLOW_SEPARATOR))
        elif name.startswith(RESTITUTION["tangential"] + "_"):
            bed = name[len(RESTITUTION["tangential"]) + 1 :]
            normal = np.atleast_1d(original[f"{PHYSICS}{RESTITUTION['normal']}_{bed}"])
            pairs = zip(np.atleast_1d(value).tolist(), normal.tolist(), strict=True)
            physics.setdefault("bed_restitution", {})[bed] = {(float(e), float(f)) for e, f in pairs}
        elif name.startswith(RESTITUTION["normal"] + "_") or name == "units":
            continue  # read with its tangential partner; the units are RUN_PHYSICS's
        else:
            physics[name] = _plain(value.item() if hasattr(value, "item") and np.ndim(value) == 0 else value)
    return physics


def physics_attrs(sources):
    """The physics_* global attributes of a dataset made from ``sources`` ({where: physics_of_file or
    physics_of_run}): each flume parameter and the model options as the sources agree on them (a
    PhysicsMismatch naming the parameter and two sources that differ otherwise), the flows and every
    bed model's (e, f) pairs they hold together."""
    seen, flows, pairs = {}, set(), {}
    for where, physics in sources.items():
        for name, value in physics.items():
            if name == "flow":
                flows |= value
            elif name == "bed_restitution":
                for bed, found in value.items():
                    pairs.setdefault(bed, set()).update(found)
            else:
                seen.setdefault(name, {}).setdefault(_comparable(value), (value, where))
    attrs = {}
    for name, values in seen.items():
        if len(values) > 1:
            (a, where_a), (b, where_b) = list(values.values())[:2]
            raise PhysicsMismatch(
                f"{PHYSICS}{name}: the inputs of this dataset were made with different values, {a!r} ({where_a}) "
                f"and {b!r} ({where_b}); one dataset describes one flume: make the inputs again with one config"
            )
        attrs[PHYSICS + name] = next(iter(values.values()))[0]
    if flows:
        attrs[PHYSICS + "flow"] = FLOW_SEPARATOR.join(sorted(flows))
    for bed in sorted(pairs):
        ordered = sorted(pairs[bed])
        for index, kind in enumerate(RESTITUTION.values()):
            values = [pair[index] for pair in ordered]
            attrs[f"{PHYSICS}{kind}_{bed}"] = values[0] if len(values) == 1 else np.array(values)
    units = [f"{PHYSICS}{name} {unit}" for name, unit in RUN_PHYSICS.items() if unit and PHYSICS + name in attrs]
    if units:
        attrs[PHYSICS + "units"] = ", ".join(units + (["bed restitution coefficients 1"] if pairs else []))
    return attrs


def _comparable(value):
    # a float to 12 significant digits, so that the same value read back from two files compares equal
    return f"{float(value):.12g}" if isinstance(value, (int, float)) and not isinstance(value, bool) else str(value)


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


# --- figures ---------------------------------------------------------------------------------
def setup_matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {"figure.dpi": 100, "font.size": 9, "axes.grid": True, "grid.alpha": 0.3, "legend.frameon": False}
    )
    return plt


def add_flagged_runs(ds, flags, what="group stage"):
    """The runs' quality flags (saltation.run_quality; bed model x Shields number x seed, integers) as
    ``quality_flags_per_seed`` and, per (bed model, Shields number), the count of flagged seeds
    ``flagged_runs_<meaning>`` for each flag."""
    from saltation import run_quality

    flags = np.nan_to_num(np.asarray(flags, dtype=float)).astype(np.int64)
    ds["quality_flags_per_seed"] = (
        ("bed_model", "shields", "seed"),
        flags.astype(np.int8),
        {
            "long_name": f"what the run's {what} fell short of, one seed",
            "flag_masks": np.array(run_quality.FLAG_MASKS, dtype=np.int8),
            "flag_meanings": " ".join(run_quality.FLAG_MEANINGS),
        },
    )
    for mask, meaning in zip(run_quality.FLAG_MASKS, run_quality.FLAG_MEANINGS, strict=True):
        ds[f"flagged_runs_{meaning}"] = (
            ("bed_model", "shields"),
            np.sum((flags & mask) != 0, axis=-1).astype(np.int64),
            {"units": "1", "long_name": f"seeds whose {what} is flagged {meaning} (saltation.run_quality)"},
        )
    return ds


NOTE_POINTS = 6.5  # the font size of a figure's note
# A character of the note's font is about 0.55 of its size wide on average (DejaVu Sans, lower case and digits).
NOTE_CHARACTER_EM = 0.55


def figure_note(fig, text):
    """``text`` below everything, each line wrapped to the figure's width: the figure is saved with
    bbox_inches="tight", so it grows to hold the note, and a note wider than the figure would widen the
    canvas, leaving a blank strip beside the panels."""
    import textwrap

    width = max(20, int(fig.get_figwidth() * 72 / (NOTE_POINTS * NOTE_CHARACTER_EM)))
    wrapped = "\n".join(textwrap.fill(line, width) for line in text.split("\n"))
    fig.text(0.01, -0.01, wrapped, fontsize=NOTE_POINTS, color="0.35", ha="left", va="top")


def add_fernandez_luque_van_beek(ds, shields, critical_shields, dims):
    """``ds`` with the grain velocity of Fernandez Luque & van Beek (1976) over ``shields`` and the
    relative deviation of ``ds.particle_velocity_over_ustar`` (over ``dims``) from it."""
    from saltation.physics.grain_velocity import grain_velocity_fernandez_luque_van_beek_1976

    reference = grain_velocity_fernandez_luque_van_beek_1976(shields, critical_shields)
    ds["fernandez_luque_van_beek"] = (
        "shields",
        reference,
        {"units": "1", "long_name": "u_p / u* of Fernandez Luque & van Beek (1976): 11.5 (1 - 0.7 sqrt(tau*c / tau*))"},
    )
    ds["grain_velocity_deviation"] = (
        dims,
        ds["particle_velocity_over_ustar"].values / reference - 1.0,
        {"units": "1", "long_name": "relative deviation of the grain velocity from Fernandez Luque & van Beek"},
    )
    return ds
