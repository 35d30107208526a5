"""The archive's deposit metadata: a DataCite Metadata Schema 4.5 record (the field names of the
DataCite REST API's JSON; Zenodo and the other repositories that register DOIs with DataCite
describe a deposit by these properties) made from what the study knows:

* who made the data, the publisher and the licence: the config's ``metadata:`` section (the same
  values as the netCDF files' ACDD attributes, saltation.output.metadata);
* the title and abstract: the study's flume and design from the resolved config (config.resolved.yaml):
  grain diameter, specific gravity, energy slope, viscosity, fluid density, each bed model's (e, f),
  Shields numbers, seeds, clear water and coupled flow, the model variant; held against the
  ``physics_*`` attributes of every netCDF file (studylib.physics_attrs: what the runs were made with)
  and refused (StudyMismatch) where they differ;
* the version: the package version and the ``git describe`` that provenance.json records;
* the keywords: the ACDD ``keywords`` of every netCDF file (``metadata.FIXED_ATTRIBUTES``);
* every file of the archive (path, format, size, SHA-256) and, for each netCDF file, its title and
  every variable's name, units and long_name, read from the file.

The paper and the software's repository are not in the config; ``PAPER`` and ``SOFTWARE`` below
hold what the repository knows of them (CITATION.cff says the same, tests/unit/test_citation.py
checks), with placeholders where it knows nothing yet (the paper's DOI, the repository's URL).

The module lives with the workflow scripts rather than in the engine package: a module of
src/saltation enters the engine source hash, and a change to the deposit record must not rerun
every simulation. The archive rule takes this file's hash as a param instead, so an edit here
rebuilds the archive (workflow/rules/archive.smk).
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import re
from collections.abc import Mapping
from pathlib import Path

from saltation.output.metadata import FIXED_ATTRIBUTES, project_attributes
from saltation.parameters import parameter_specs

SCHEMA_VERSION = "http://datacite.org/schema/kernel-4"  # the 4.x namespace; the fields are of 4.5
RESOURCE_TYPE = "Numerical simulation results: netCDF datasets, figures, claims report"
PLACEHOLDER = "PLACEHOLDER"

# What every study's abstract says after its flume (study_abstract).
ABSTRACT = (
    "Results of the saltation study pipeline, a numerical reproduction and extension of Gotoh, Watanabe, "
    "Tsujimoto & Nakagawa, 'Effect of the geometric arrangement of bed material on bedload motion'. "
    "A Lagrangian model tracks saltating grains in a turbulent open-channel flow over three bed models; "
    "each run has a pilot stage with one grain and a group stage with the Meyer-Peter & Mueller number of "
    "grains. The netCDF datasets (CF-1.10, ACDD-1.3) hold the statistics over bed model, Shields number and "
    "seed; the figures redraw the paper's Figs. 4-13 from them and claims.md/claims.json evaluate the "
    "paper's claims. config.resolved.yaml is the configuration and provenance.json what built the results; "
    "SHA256SUMS checks every file."
)

# The paper the study reproduces. The repository knows its authors (family names) and title, not
# its journal, year or DOI: ``doi`` None makes the related identifier a placeholder.
PAPER = {
    "authors": ("Gotoh", "Watanabe", "Tsujimoto", "Nakagawa"),
    "title": "Effect of the geometric arrangement of bed material on bedload motion",
    "doi": None,
}
# The software that made the data. No remote is recorded anywhere in the repository, so its URL is
# a placeholder (the same as CITATION.cff's repository-code) until it has one.
SOFTWARE = {
    "title": "saltation: Lagrangian simulation of bedload saltation over three bed models",
    "repository_code": "https://example.org/PLACEHOLDER/saltation",
}

# ACDD creator_type -> DataCite nameType; an ACDD "position" (a role, e.g. "data manager") is
# neither a person nor an organisation, so it gets no nameType (optional in DataCite).
NAME_TYPES = {"person": "Personal", "group": "Organizational", "institution": "Organizational"}
CONTRIBUTOR_TYPES = (
    "ContactPerson",
    "DataCollector",
    "DataCurator",
    "DataManager",
    "Distributor",
    "Editor",
    "HostingInstitution",
    "Producer",
    "ProjectLeader",
    "ProjectManager",
    "ProjectMember",
    "RegistrationAgency",
    "RegistrationAuthority",
    "RelatedPerson",
    "Researcher",
    "ResearchGroup",
    "RightsHolder",
    "Sponsor",
    "Supervisor",
    "WorkPackageLeader",
    "Other",
)
# ISO 19115 role codes (the usual values of ACDD contributor_role) that have a DataCite type
ISO_ROLES = {
    "pointofcontact": "ContactPerson",
    "custodian": "DataManager",
    "distributor": "Distributor",
    "editor": "Editor",
    "rightsholder": "RightsHolder",
    "sponsor": "Sponsor",
    "funder": "Sponsor",
    "principalinvestigator": "ProjectLeader",
    "collaborator": "ProjectMember",
    "processor": "DataCurator",
}
FORMATS = {  # media types by file suffix
    ".nc": "application/x-netcdf",
    ".png": "image/png",
    ".pdf": "application/pdf",
    ".md": "text/markdown",
    ".json": "application/json",
    ".yaml": "application/yaml",
    ".txt": "text/plain",
}
SPDX_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9.+-]*")
BED_NAMES = {"temporarily_set": "temporarily set", "regular": "regular", "irregular": "irregular"}
PHYSICS = "physics_"  # the prefix of the physics attributes of the netCDF files (studylib.physics_attrs)


def config_section(name: str) -> str:
    """The section of the study's config that sets the engine parameter ``name`` (its declaration)."""
    return parameter_specs()[name].section


class StudyMismatch(ValueError):
    """A netCDF file of the archive was made with other physics than the resolved config describes."""


# --- the study's flume: title and abstract ------------------------------------------------------------
def _num(value) -> str:
    """A number as the config gives it; a selection word (calibration.shields: auto, which the study
    resolves before it writes config.resolved.yaml) as it is."""
    return value if isinstance(value, str) else f"{float(value):g}"


def _coefficients(entry: Mapping, bed: str) -> tuple[float, float]:
    """(e, f) of a bed_models entry or calibration case; one left out is the bed model's Table-2 value,
    as the engine reads it."""
    from saltation.parameters import TABLE2_RESTITUTION

    keys = ("bed_restitution_tangential", "bed_restitution_normal")
    return tuple(float(TABLE2_RESTITUTION[bed][i] if entry.get(k) is None else entry[k]) for i, k in enumerate(keys))


def _pair(entry: Mapping, bed: str) -> str:
    e, f = _coefficients(entry, bed)
    return f"({_num(e)}, {_num(f)})"


def _seeds(count) -> str:
    return "seed 1" if int(count) == 1 else f"seeds 1-{int(count)}"


def _beds(config: Mapping) -> list[str]:
    # in the order of the paper and the datasets (config.resolved.yaml sorts its keys)
    return [bed for bed in BED_NAMES if bed in config["bed_models"]]


def model_options(config: Mapping) -> str:
    """The options beyond the paper the study switches on, as the run files' physics_model_options."""
    from saltation.warmup import options_in_use, options_label

    return options_label(options_in_use({**config["physics"], **config["extensions"]}))


def study_title(config: Mapping) -> str:
    """The deposit's title: the flume (grain, specific gravity, slope), the bed models, the Shields
    numbers, the flows and the model variant of the study."""
    phys, shields = config["physics"], [float(t) for t in config["sweep"]["shields"]]
    span = _num(shields[0]) if len(shields) == 1 else f"{_num(min(shields))}-{_num(max(shields))}"
    beds = ", ".join(BED_NAMES[b] for b in _beds(config))
    return (
        f"Simulated bedload saltation of {_num(phys['grain_diameter'] * 1e3)} mm grains "
        f"(specific gravity {_num(phys['specific_gravity'])}) in a flume of energy slope "
        f"{_num(phys['energy_slope'])} over {beds} beds at Shields numbers {span}, clear water and "
        f"two-way coupled ({config['validation']['label']} model variant, study {config['archive']['name']})"
    )


def study_abstract(config: Mapping) -> str:
    """The deposit's abstract: the study's flume and design, every number the runs were made with
    that a reader needs to place the data, then what the archive holds."""
    phys, mixed, calib = config["physics"], config["mixed_flow"], config["calibration"]
    options = model_options(config)
    beds = "; ".join(f"{BED_NAMES[b]} {_pair(config['bed_models'][b], b)}" for b in _beds(config))
    cases = "; ".join(f"{BED_NAMES[c['bed_model']]} {_pair(c, c['bed_model'])}" for c in calib["cases"])
    shields = ", ".join(_num(t) for t in config["sweep"]["shields"])
    return (
        f"Study {config['archive']['name']}, model variant {config['validation']['label']} (options beyond the "
        f"paper: {'none' if options == 'paper' else options}). The flume: grains of diameter "
        f"{_num(phys['grain_diameter'] * 1e3)} mm and specific gravity {_num(phys['specific_gravity'])} in a fluid "
        f"of kinematic viscosity {_num(phys['kinematic_viscosity'])} m2 s-1 and density "
        f"{_num(mixed['fluid_density'])} kg m-3, energy slope {_num(phys['energy_slope'])}, gravity "
        f"{_num(phys['gravity'])} m s-2. Bed models with their restitution coefficients (e tangential, f normal): "
        f"{beds}. Clear water: Shields numbers {shields}, {_seeds(config['sweep']['seeds'])} per bed model and "
        f"Shields number. Two-way coupled (mixed flow; grain count {mixed['coupling_closure']}, fluid closure "
        f"{mixed['fluid_closure']}): the same Shields numbers, {_seeds(mixed['seeds'])}. Calibration cases "
        f"(Figs. 7-8) at Shields number {_num(calib['shields'])}, {_seeds(calib['seeds'])}: {cases}. " + ABSTRACT
    )


def check_physics(config: Mapping, datasets: list[dict]) -> None:
    """Raise StudyMismatch where a netCDF file's physics (its ``physics`` entry) is not the config's:
    the record would describe another flume than its data."""
    allowed = {b: {_exact_pair(_coefficients(v, b))} for b, v in config["bed_models"].items()}
    for case in config["calibration"]["cases"]:
        allowed.setdefault(case["bed_model"], set()).add(_exact_pair(_coefficients(case, case["bed_model"])))
    problems = []
    for entry in datasets:
        physics = entry.get("physics", {})
        for key, value in physics.items():
            name = key[len(PHYSICS) :]
            if name in ("units", "flow") or name.startswith("bed_restitution_normal_"):
                continue
            if name.startswith("bed_restitution_tangential_"):
                bed = name[len("bed_restitution_tangential_") :]
                normal = physics[f"{PHYSICS}bed_restitution_normal_{bed}"]
                pairs = zip(_listed(value), _listed(normal), strict=True)
                found = {_exact_pair(pair) for pair in pairs}
                if not found <= allowed.get(bed, set()):
                    problems.append(
                        f"{entry['path']}: the {bed} bed's (e, f) {sorted(found)}, the config's "
                        f"{sorted(allowed.get(bed, set()))}"
                    )
                continue
            configured = model_options(config) if name == "model_options" else config[config_section(name)].get(name)
            if configured is None or _text(configured) != _text(value):
                problems.append(f"{entry['path']}: {key} = {value!r}, the config's {configured!r}")
    if problems:
        raise StudyMismatch(
            "the archive's netCDF files were made with other physics than config.resolved.yaml gives, so its "
            "record would describe another flume (make them again with this config):\n  " + "\n  ".join(problems)
        )


def _listed(value) -> list:
    return list(value) if isinstance(value, (list, tuple)) else [value]


def _text(value) -> str:
    # a float to 12 significant digits: the config's value and the same value read back from a file agree
    return f"{float(value):.12g}" if isinstance(value, (int, float)) and not isinstance(value, bool) else str(value)


def _exact_pair(pair) -> tuple[str, str]:
    return _text(float(pair[0])), _text(float(pair[1]))


def datacite(
    project: Mapping | None,
    provenance: Mapping,
    files: Mapping[str, str | Path],
    *,
    name: str,
    config: Mapping,
    packed_at: str | None = None,
) -> dict:
    """The DataCite record of an archive.

    ``config`` is the study's resolved config (config.resolved.yaml), whose flume and design the title
    and abstract describe, ``project`` the config's ``metadata:`` section (placeholders for missing keys),
    ``provenance`` the content of provenance.json, ``files`` every data file of the archive by its
    path inside the archive's folder (e.g. ``datasets/bed_elevation.nc``) -> where to read it
    (the archive's packed copy), ``name`` the archive's name, ``packed_at`` when it is packed (an
    ISO 8601 UTC time; now if None)."""
    meta = project_attributes(project)
    packed_at = packed_at or _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    entries = [describe_file(rel, Path(path)) for rel, path in sorted(files.items())]
    datasets = [e for e in entries if "variables" in e]
    check_physics(config, datasets)
    creator = _party(meta["creator_name"], meta["creator_type"], meta["creator_institution"])
    contributor = _party(meta["contributor_name"], None, None)
    return {
        "schemaVersion": SCHEMA_VERSION,
        "types": {"resourceTypeGeneral": "Dataset", "resourceType": RESOURCE_TYPE},
        "titles": [{"title": study_title(config)}, {"title": name, "titleType": "AlternativeTitle"}],
        "creators": [creator],
        "contributors": [{**contributor, "contributorType": contributor_type(meta["contributor_role"])}],
        "publisher": {"name": meta["publisher_name"]},
        "publicationYear": packed_at[:4],  # a string YYYY, as the DataCite 4.5 JSON schema has it
        "dates": dates(datasets, packed_at),
        "language": "en",
        "subjects": subjects(FIXED_ATTRIBUTES["keywords"], FIXED_ATTRIBUTES["keywords_vocabulary"]),
        "version": version(provenance),
        "rightsList": [rights(meta["license"])],
        "descriptions": [
            {"description": study_abstract(config), "descriptionType": "Abstract"},
            {"description": technical_info(provenance, datasets), "descriptionType": "TechnicalInfo"},
            {"description": project_info(meta), "descriptionType": "Other"},
        ],
        "relatedIdentifiers": related_identifiers(),
        "relatedItems": [paper_item()],
        "formats": sorted({e["format"] for e in entries}),
        "sizes": [
            f"{len(entries)} {'file' if len(entries) == 1 else 'files'}",
            f"{sum(e['size'] for e in entries)} bytes",
        ],
        # not a DataCite property: the archive's files and the variables of its netCDF files
        "files": entries,
    }


def describe_file(rel: str, path: Path) -> dict:
    """Path inside the archive, media type, size and SHA-256 of one file; for a netCDF file also its
    title, date_created and every variable (data variables and coordinates apart) with the units
    and long_name its attributes give (None where it has none)."""
    entry = {
        "path": rel,
        "format": FORMATS.get(path.suffix, "application/octet-stream"),
        "size": path.stat().st_size,
        "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
    }
    if path.suffix == ".nc":
        entry.update(netcdf_contents(path))
    return entry


def netcdf_contents(path: Path) -> dict:
    import xarray as xr

    # no decoding of times or durations: their units would move from the attributes to the encoding
    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:

        def listing(names):
            return [_variable(str(n), ds[n].attrs) for n in sorted(names, key=str)]

        physics = {k: _json_value(v) for k, v in ds.attrs.items() if k.startswith(PHYSICS)}
        return {
            "title": ds.attrs.get("title"),
            "date_created": ds.attrs.get("date_created"),
            **({"physics": physics} if physics else {}),
            "variables": listing(ds.data_vars),
            "coordinates": listing(ds.coords),
        }


def _json_value(value):
    return value.tolist() if hasattr(value, "tolist") else value


def _variable(name: str, attrs: Mapping) -> dict:
    return {"name": name, "units": _plain(attrs.get("units")), "long_name": _plain(attrs.get("long_name"))}


def _plain(value):
    return None if value is None else str(value)


def _party(name: str, acdd_type: str | None, affiliation: str | None) -> dict:
    party = {"name": name}
    if acdd_type in NAME_TYPES:
        party["nameType"] = NAME_TYPES[acdd_type]
    if affiliation:
        party["affiliation"] = [{"name": affiliation}]
    return party


def contributor_type(role: str) -> str:
    """The DataCite contributorType of an ACDD contributor_role: a DataCite type itself (any case,
    blanks ignored), an ISO 19115 role code with a DataCite counterpart, else "Other"."""
    key = re.sub(r"[\s_-]", "", role).lower()
    by_key = {t.lower(): t for t in CONTRIBUTOR_TYPES}
    return by_key.get(key) or ISO_ROLES.get(key) or "Other"


def rights(license: str) -> dict:
    """A rightsList entry: the licence as given; an SPDX identifier (one word such as CC-BY-4.0)
    gets its SPDX URI, a URL becomes the rightsUri."""
    entry = {"rights": license}
    if license.startswith(("http://", "https://")):
        entry["rightsUri"] = license
    elif SPDX_ID.fullmatch(license):
        entry.update(
            rightsUri=f"https://spdx.org/licenses/{license}.html",
            rightsIdentifier=license,
            rightsIdentifierScheme="SPDX",
            schemeUri="https://spdx.org/licenses/",
        )
    return entry


def subjects(keywords: str, vocabulary: str) -> list[dict]:
    """ACDD keywords (comma separated, ``PREFIX:`` naming a vocabulary of ``keywords_vocabulary``)
    as DataCite subjects with their subjectScheme."""
    schemes = dict(part.strip().split(":", 1) for part in vocabulary.split(";") if ":" in part)
    out = []
    for keyword in (k.strip() for k in keywords.split(",")):
        prefix, sep, rest = keyword.partition(":")
        if sep and prefix in schemes:
            out.append({"subject": rest.strip(), "subjectScheme": schemes[prefix].strip()})
        elif keyword:
            out.append({"subject": keyword})
    return out


def engine_version(provenance: Mapping) -> str:
    from saltation import __version__

    return str(provenance.get("package_versions", {}).get("saltation") or __version__)


def version(provenance: Mapping) -> str:
    """The package version and the git describe of the checkout that built the results."""
    return f"{engine_version(provenance)} (git {provenance.get('git_describe', 'unknown')})"


def technical_info(provenance: Mapping, datasets: list[dict]) -> str:
    packages = provenance.get("package_versions", {})
    lines = [
        f"Made by the saltation package {engine_version(provenance)}, git describe "
        f"{provenance.get('git_describe', 'unknown')}, "
        f"engine source sha256 {provenance.get('engine_source_hash', 'n/a')}.",
        f"Platform: {provenance.get('platform', 'unknown')}.",
        "Packages: " + ", ".join(f"{k} {v}" for k, v in sorted(packages.items())) + ".",
        "netCDF datasets (CF-1.10, ACDD-1.3; the variables with units and long names are listed under files):",
    ]
    lines += [f"{d['path']}: {d.get('title') or 'no title'}" for d in datasets]
    return "\n".join(lines)


def related_identifiers() -> list[dict]:
    """The paper (References: the study reproduces it; a DOI placeholder while PAPER has none) and
    the software (IsCompiledBy: it made the data)."""
    doi = PAPER["doi"] or f"{PLACEHOLDER}: DOI of {paper_citation()} (set PAPER['doi'] in workflow/scripts/deposit.py)"
    return [
        {
            "relatedIdentifier": doi,
            "relatedIdentifierType": "DOI",
            "relationType": "References",
            "resourceTypeGeneral": "JournalArticle",
        },
        {
            "relatedIdentifier": SOFTWARE["repository_code"],
            "relatedIdentifierType": "URL",
            "relationType": "IsCompiledBy",
            "resourceTypeGeneral": "Software",
        },
    ]


def paper_citation() -> str:
    *first, last = PAPER["authors"]
    return f'{", ".join(first)} & {last}, "{PAPER["title"]}"'


def paper_item() -> dict:
    """The paper as a DataCite relatedItem: what the repository knows of it, an identifier only with
    a DOI."""
    item = {
        "relatedItemType": "JournalArticle",
        "relationType": "References",
        "titles": [{"title": PAPER["title"]}],
        "creators": [{"name": a, "nameType": "Personal", "familyName": a} for a in PAPER["authors"]],
    }
    if PAPER["doi"]:
        item["relatedItemIdentifier"] = {"relatedItemIdentifier": PAPER["doi"], "relatedItemIdentifierType": "DOI"}
    return item


def placeholders(record, where: str = "") -> list[str]:
    """Where in ``record`` (its DataCite part, not ``files``) a value is still a placeholder: a text
    with PLACEHOLDER or example.org, as the config's placeholders and ``PAPER``/``SOFTWARE`` have.
    JSON paths such as ``creators[0].name``."""
    if isinstance(record, Mapping):
        return [p for k, v in record.items() if k != "files" for p in placeholders(v, f"{where}.{k}" if where else k)]
    if isinstance(record, list):
        return [p for i, v in enumerate(record) for p in placeholders(v, f"{where}[{i}]")]
    if isinstance(record, str) and (PLACEHOLDER in record or "example.org" in record):
        return [where]
    return []


def dates(datasets: list[dict], packed_at: str) -> list[dict]:
    """Created: when the netCDF files were written (one date or the interval first/last, DataCite's
    form of a range); Other: when the archive was packed."""
    created = sorted(d["date_created"] for d in datasets if d.get("date_created"))
    out = []
    if created:
        span = created[0] if created[0] == created[-1] else f"{created[0]}/{created[-1]}"
        out.append({"date": span, "dateType": "Created", "dateInformation": "the netCDF files written"})
    out.append({"date": packed_at, "dateType": "Other", "dateInformation": "the archive packed"})
    return out


def project_info(meta: Mapping) -> str:
    return (
        f"Project: {meta['project']}. Program: {meta['program']}. Institution: {meta['institution']}. "
        f"Acknowledgement: {meta['acknowledgement']}. Metadata: {meta['metadata_link']}."
    )


def dumps(record: Mapping) -> str:
    return json.dumps(record, indent=2, ensure_ascii=False) + "\n"
