"""The checks of a deposit record (workflow/scripts/deposit.py) against the files it describes,
shared by its unit test and the workflow's archive test. The files are read here with netCDF4,
not with xarray as the record was made, so that a reader's quirk does not check itself."""

from __future__ import annotations

import hashlib
import re
from collections.abc import Callable, Mapping
from pathlib import Path

import netCDF4

REQUIRED = (  # DataCite's mandatory properties and those the deposit needs
    "creators",
    "titles",
    "publisher",
    "publicationYear",
    "types",
    "version",
    "rightsList",
    "relatedIdentifiers",
)


def check_datacite_fields(record: Mapping) -> None:
    for key in REQUIRED:
        assert record.get(key), key
    assert record["types"]["resourceTypeGeneral"] == "Dataset"
    assert all(c["name"] for c in record["creators"]) and all(t["title"] for t in record["titles"])
    assert record["publisher"]["name"]
    assert re.fullmatch(r"\d{4}", record["publicationYear"])
    assert all(r["rights"] for r in record["rightsList"])
    for related in record["relatedIdentifiers"]:
        assert related["relatedIdentifier"] and related["relatedIdentifierType"] and related["relationType"]
    relations = {r["relationType"]: r for r in record["relatedIdentifiers"]}
    assert relations["References"]["resourceTypeGeneral"] == "JournalArticle"  # the paper
    assert relations["IsCompiledBy"]["resourceTypeGeneral"] == "Software"  # the engine
    assert all(d["descriptionType"] and d["description"] for d in record["descriptions"])


def check_files(record: Mapping, locate: Callable[[str], Path]) -> list[dict]:
    """Every file entry against the file ``locate(entry["path"])``: size, SHA-256 and, for a netCDF
    file, each variable listed with the file's own units and long_name, and none left out. Returns
    the netCDF entries."""
    datasets = []
    for entry in record["files"]:
        path = locate(entry["path"])
        payload = path.read_bytes()
        assert entry["size"] == len(payload) and entry["sha256"] == hashlib.sha256(payload).hexdigest(), entry["path"]
        if path.suffix != ".nc":
            assert "variables" not in entry
            continue
        datasets.append(entry)
        listed = entry["variables"] + entry["coordinates"]
        with netCDF4.Dataset(path) as nc:
            assert entry["title"] == nc.getncattr("title")
            for var in listed:
                assert var["name"] in nc.variables, (entry["path"], var["name"])
                attrs = nc.variables[var["name"]].__dict__
                for key in ("units", "long_name"):
                    expected = attrs.get(key)
                    assert var[key] == (None if expected is None else str(expected)), (entry["path"], var["name"], key)
            assert sorted(v["name"] for v in listed) == sorted(nc.variables), entry["path"]
        assert entry["variables"], entry["path"]
    return datasets


def check_describes_flume(record: Mapping, config: Mapping) -> None:
    """The title and abstract state the study's own flume and design (``config``, its resolved
    config): grain diameter, specific gravity, slope, viscosity, fluid density, each bed model's
    (e, f), the Shields numbers, the seeds and the model variant."""
    physics, mixed = config["physics"], config["mixed_flow"]
    title = record["titles"][0]["title"]
    (abstract,) = [d["description"] for d in record["descriptions"] if d["descriptionType"] == "Abstract"]
    assert f"{physics['grain_diameter'] * 1e3:g} mm" in title, title
    for number in (physics["specific_gravity"], physics["energy_slope"]):
        assert f"{number:g}" in title, (title, number)
    assert config["validation"]["label"] in title and config["validation"]["label"] in abstract
    for number in (physics["kinematic_viscosity"], mixed["fluid_density"], *config["sweep"]["shields"]):
        assert f"{float(number):g}" in abstract, number
    for values in config["bed_models"].values():
        assert f"({values['bed_restitution_tangential']:g}, {values['bed_restitution_normal']:g})" in abstract
    assert f"seeds 1-{config['sweep']['seeds']}" in abstract or config["sweep"]["seeds"] == 1
