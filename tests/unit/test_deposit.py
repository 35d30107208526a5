"""workflow/scripts/deposit.py: the archive's DataCite record, made here from a tiny netCDF file
written in the test, a config `metadata:` section and a provenance record."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from deposit_checks import check_datacite_fields, check_describes_flume, check_files

from saltation.output import metadata
from saltation.output.netcdf import write_netcdf

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "workflow" / "scripts"
sys.path.insert(0, str(SCRIPTS))

import deposit  # noqa: E402

PROVENANCE = {
    "git_describe": "v0.1.0-3-gabc1234-dirty",
    "engine_source_hash": "0123456789abcdef",
    "package_versions": {"saltation": "0.1.0", "numpy": "2.0.0", "snakemake": "9.0.0"},
    "platform": "Linux-test",
}
# The study's config: the paper's, with a user's own flume over it (docs/examples/flume_2mm.yaml).
PAPER = yaml.safe_load((REPO / "config.yaml").read_text())
USER_FLUME = yaml.safe_load((REPO / "docs" / "examples" / "flume_2mm.yaml").read_text())


def merged(base, over):
    """``over`` merged into ``base`` as Snakemake merges a --configfile: mappings merge, the rest replaces."""
    out = dict(base)
    for key, value in over.items():
        out[key] = merged(base[key], value) if isinstance(value, dict) and isinstance(base.get(key), dict) else value
    return out


CONFIG = merged(PAPER, USER_FLUME)
FILLED = {
    "creator_name": "Doe, Jane",
    "creator_type": "person",
    "creator_institution": "A University",
    "contributor_name": "Roe, Richard",
    "contributor_role": "pointOfContact",
    "publisher_name": "A Data Repository",
    "license": "CC-BY-4.0",
    "project": "A project",
    "program": "A program",
    "institution": "A University",
    "acknowledgement": "A grant",
    "metadata_link": "https://data.a-university.edu/saltation",
    "creator_url": "https://a-university.edu/doe",
    "publisher_url": "https://repository.a-university.edu",
    "creator_email": "doe@a-university.edu",
    "publisher_email": "data@a-university.edu",
}


def tiny_dataset(path: Path) -> Path:
    """A netCDF file like the study's datasets: a string coordinate, a height coordinate with units,
    a variable with units and long_name, a count without units, durations in seconds (which
    xarray's default decoding would turn into timedeltas and strip of their units)."""
    ds = xr.Dataset(
        {
            "saltation_length": (
                ("bed_model", "height"),
                np.array([[1.0, 2.0], [3.0, np.nan]]),
                {"units": "m", "long_name": "mean saltation length"},
            ),
            "n_seeds": (("bed_model",), np.array([2, 1], np.int32), {"long_name": "seeds with a value"}),
            "simulated_time": (("bed_model",), np.array([10.0, 12.0]), {"units": "seconds", "long_name": "time"}),
        },
        coords={
            "bed_model": ("bed_model", np.array(["regular", "irregular"], dtype=object), {"long_name": "bed model"}),
            "height": ("height", np.array([0.001, 0.002]), {"units": "m", "long_name": "height above the datum"}),
        },
        attrs={"title": "A tiny dataset", "date_created": "2026-01-02T03:04:05+00:00"},
    )
    metadata.apply_variable_metadata(ds)
    write_netcdf(ds, path)  # as the study writes its files: string coordinates as character arrays
    return path


def test_the_record_has_the_datacite_fields_and_every_variable_of_its_file(tmp_path):
    # arrange
    nc = tiny_dataset(tmp_path / "tiny.nc")
    claims = tmp_path / "claims.json"
    claims.write_text("{}\n")
    files = {"datasets/tiny.nc": nc, "claims.json": claims}

    # act
    record = deposit.datacite(
        FILLED, PROVENANCE, files, name="tiny-study", config=CONFIG, packed_at="2026-12-14T13:00:00+00:00"
    )

    # assert
    check_datacite_fields(record)
    json.loads(deposit.dumps(record))  # plain JSON
    (entry,) = check_files(record, lambda rel: files[rel])
    by_name = {v["name"]: v for v in entry["variables"] + entry["coordinates"]}
    assert by_name["saltation_length"] == {
        "name": "saltation_length",
        "units": "m",
        "long_name": "mean saltation length",
    }
    assert by_name["simulated_time"]["units"] == "seconds"  # read from the attributes, not decoded away
    assert by_name["n_seeds"]["units"] == "1"  # number_of_observations: apply_variable_metadata sets it
    assert {v["name"] for v in entry["coordinates"]} == {"bed_model", "height"}
    assert entry["format"] == "application/x-netcdf" and entry["title"] == "A tiny dataset"
    assert {f["path"] for f in record["files"]} == set(files)


def test_the_record_takes_who_and_which_licence_from_the_config_and_the_version_from_provenance(tmp_path):
    nc = tiny_dataset(tmp_path / "tiny.nc")

    record = deposit.datacite(
        FILLED, PROVENANCE, {"datasets/tiny.nc": nc}, name="tiny-study", config=CONFIG, packed_at="2026-12-14"
    )

    assert record["creators"] == [
        {"name": "Doe, Jane", "nameType": "Personal", "affiliation": [{"name": "A University"}]}
    ]
    assert record["contributors"] == [{"name": "Roe, Richard", "contributorType": "ContactPerson"}]
    assert record["publisher"] == {"name": "A Data Repository"}
    assert record["publicationYear"] == "2026"
    assert record["version"] == "0.1.0 (git v0.1.0-3-gabc1234-dirty)"
    (rights,) = record["rightsList"]
    assert rights["rightsIdentifier"] == "CC-BY-4.0" and rights["rightsIdentifierScheme"] == "SPDX"
    assert rights["rightsUri"] == "https://spdx.org/licenses/CC-BY-4.0.html"
    assert "@" not in json.dumps({k: v for k, v in record.items() if k != "files"})  # no e-mail address is published
    created = [d for d in record["dates"] if d["dateType"] == "Created"]
    assert created == [
        {"date": "2026-01-02T03:04:05+00:00", "dateType": "Created", "dateInformation": created[0]["dateInformation"]}
    ]
    technical = next(d["description"] for d in record["descriptions"] if d["descriptionType"] == "TechnicalInfo")
    assert "0123456789abcdef" in technical and "datasets/tiny.nc: A tiny dataset" in technical
    gcmd = record["subjects"][0]
    assert gcmd["subject"].startswith("EARTH SCIENCE > ") and "GCMD" in gcmd["subjectScheme"]
    assert {"subject": "bedload"} in record["subjects"]
    # a filled config leaves only what the repository itself does not know: the paper's DOI, the URL
    assert deposit.placeholders(record) == [
        "relatedIdentifiers[0].relatedIdentifier",
        "relatedIdentifiers[1].relatedIdentifier",
    ]


def test_without_a_config_every_party_and_the_licence_are_placeholders(tmp_path):
    nc = tiny_dataset(tmp_path / "tiny.nc")

    record = deposit.datacite(None, PROVENANCE, {"datasets/tiny.nc": nc}, name="tiny-study", config=CONFIG)

    found = set(deposit.placeholders(record))
    for where in ("creators[0].name", "contributors[0].name", "publisher.name", "rightsList[0].rights"):
        assert where in found, where
    assert record["rightsList"] == [{"rights": metadata.PROJECT_PLACEHOLDERS["license"]}]  # no SPDX id made up
    assert record["contributors"][0]["contributorType"] == "Other"  # the placeholder role is no DataCite type


@pytest.mark.parametrize(
    ("role", "expected"),
    [("DataCurator", "DataCurator"), ("data curator", "DataCurator"), ("custodian", "DataManager"), ("x", "Other")],
)
def test_contributor_roles_map_to_datacite_types(role, expected):
    assert deposit.contributor_type(role) == expected


def test_the_paper_is_the_one_the_netcdf_files_reference():
    references = metadata.FIXED_ATTRIBUTES["references"]
    assert deposit.PAPER["title"] in references
    assert all(author in references for author in deposit.PAPER["authors"])


# --- the study's flume in the title and abstract ------------------------------------------------------
def physics_dataset(path: Path, config, **changed) -> Path:
    """A tiny dataset with the physics_* attributes of a study made with ``config`` (``changed`` apart)."""
    tiny_dataset(path)
    physics = {f"physics_{k}": config["physics"][k] for k in ("grain_diameter", "specific_gravity", "energy_slope")}
    irregular = config["bed_models"]["irregular"]
    physics.update(
        physics_fluid_density=config["mixed_flow"]["fluid_density"],
        physics_model_options="paper",
        physics_bed_restitution_tangential_irregular=irregular["bed_restitution_tangential"],
        physics_bed_restitution_normal_irregular=irregular["bed_restitution_normal"],
    )
    physics.update({f"physics_{k}": v for k, v in changed.items()})
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    ds.attrs.update(physics)
    write_netcdf(ds, path)
    return path


def descriptions(record, kind):
    return [d["description"] for d in record["descriptions"] if d["descriptionType"] == kind]


def test_the_title_and_abstract_describe_the_studys_own_flume(tmp_path):
    nc = physics_dataset(tmp_path / "tiny.nc", CONFIG)

    record = deposit.datacite(FILLED, PROVENANCE, {"datasets/tiny.nc": nc}, name="flume-2mm-study", config=CONFIG)

    phys = CONFIG["physics"]
    title = record["titles"][0]["title"]
    (abstract,) = descriptions(record, "Abstract")
    shields = [float(t) for t in CONFIG["sweep"]["shields"]]
    assert f"{phys['grain_diameter'] * 1e3:g} mm grains" in title
    assert f"specific gravity {phys['specific_gravity']:g}" in title and f"slope {phys['energy_slope']:g}" in title
    assert f"Shields numbers {min(shields):g}-{max(shields):g}" in title
    assert CONFIG["validation"]["label"] in title and CONFIG["archive"]["name"] in title
    assert f"kinematic viscosity {phys['kinematic_viscosity']:g} m2 s-1" in abstract
    assert f"density {CONFIG['mixed_flow']['fluid_density']:g} kg m-3" in abstract
    assert "Shields numbers " + ", ".join(f"{t:g}" for t in shields) in abstract
    assert f"seeds 1-{CONFIG['sweep']['seeds']} per bed model" in abstract
    assert f"Two-way coupled (mixed flow; grain count {CONFIG['mixed_flow']['coupling_closure']}" in abstract
    for bed, values in CONFIG["bed_models"].items():
        pair = f"({values['bed_restitution_tangential']:g}, {values['bed_restitution_normal']:g})"
        assert f"{deposit.BED_NAMES[bed]} {pair}" in abstract, bed
    assert "options beyond the paper: none" in abstract
    # ... the paper's flume is not the user's: its title differs
    assert deposit.study_title(PAPER) != title and f"{PAPER['physics']['grain_diameter'] * 1e3:g} mm" in (
        deposit.study_title(PAPER)
    )
    (entry,) = record["files"]
    assert entry["physics"]["physics_grain_diameter"] == phys["grain_diameter"]  # each file's own, listed
    check_datacite_fields(record)
    check_describes_flume(record, CONFIG)


def test_an_extended_study_names_its_options_beyond_the_paper():
    extended = merged(PAPER, yaml.safe_load((REPO / "workflow" / "variants" / "extended.yaml").read_text()))

    abstract = deposit.study_abstract(extended)

    assert f"model variant {extended['validation']['label']}" in abstract
    assert f"options beyond the paper: {deposit.model_options(extended)}" in abstract
    assert deposit.model_options(extended) != "paper"


@pytest.mark.parametrize(
    ("changed", "named"),
    [
        ({"grain_diameter": 0.005}, "physics_grain_diameter"),
        ({"fluid_density": 1100.0}, "physics_fluid_density"),  # set in the config's mixed_flow section
        ({"model_options": "lift"}, "physics_model_options"),
        ({"bed_restitution_tangential_irregular": 0.9}, "the irregular bed's (e, f)"),
    ],
)
def test_a_dataset_made_with_other_physics_than_the_config_is_refused(tmp_path, changed, named):
    nc = physics_dataset(tmp_path / "tiny.nc", CONFIG, **changed)

    with pytest.raises(deposit.StudyMismatch) as err:
        deposit.datacite(FILLED, PROVENANCE, {"datasets/tiny.nc": nc}, name="flume-2mm-study", config=CONFIG)

    assert named in str(err.value) and "datasets/tiny.nc" in str(err.value)
