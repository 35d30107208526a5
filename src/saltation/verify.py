"""`saltation verify ARCHIVE`: whether a study's archive (workflow/scripts/archive.py) is whole and says
what it holds, for anyone who downloads it (docs/metadata.md, "Verifying an archive").

Checked, and every failure listed (not only the first):
- SHA256SUMS: every file it lists is in the archive with that SHA-256, and every file of the archive
  (SHA256SUMS itself and README.txt apart) is listed;
- every netCDF file opens and each of its variables reads completely;
- the compliance checks of the project's metadata (saltation.output.metadata): the CF/ACDD global
  attributes every file of the study carries, Conventions, and each variable's long_name and
  coverage_content_type (the IOOS checker itself, slow and a test dependency, runs in the tests);
- datacite.json against the contents: each file it lists present with its size and SHA-256, every
  data file listed, each netCDF file's variables and coordinates with the file's own units and
  long_name, the file count and total size.
"""

from __future__ import annotations

import hashlib
import json
import tarfile
import tempfile
from collections.abc import Mapping
from pathlib import Path

from .output import metadata
from .output.checksum import parse_sums

SUMS, README, DATACITE = "SHA256SUMS", "README.txt", "datacite.json"
UNLISTED = (SUMS, README)  # files of the archive that SHA256SUMS does not list
# The global attributes every netCDF file of the study carries (metadata.global_attributes).
REQUIRED_GLOBAL_ATTRIBUTES = tuple(
    metadata.global_attributes(
        None, kind="dataset", name="x", title="", summary="", source="", history="", created="", version=""
    )
)


def verify(archive) -> list[str]:
    """Every problem of ``archive`` (a .tar.gz), each naming its file; empty when all checks hold."""
    archive = Path(archive)
    try:
        with tarfile.open(archive, "r:gz") as tar:
            members = {m.name: m for m in tar.getmembers() if m.isfile()}
            payload = {name: tar.extractfile(m).read() for name, m in members.items()}
    except (OSError, EOFError, tarfile.TarError) as err:
        return [f"{archive}: cannot be read as a .tar.gz archive ({err})"]
    folders = {name.split("/", 1)[0] for name in payload}
    if len(folders) != 1:
        return [f"{archive}: expected one top-level folder, found {sorted(folders)}"]
    top = folders.pop()
    files = {name.split("/", 1)[1]: data for name, data in payload.items() if "/" in name}
    problems = check_sums(files)
    with tempfile.TemporaryDirectory(prefix="saltation-verify-") as scratch:
        for rel in sorted(r for r in files if r.endswith(".nc")):
            path = Path(scratch) / rel.replace("/", "_")
            path.write_bytes(files[rel])
            problems += [f"{rel}: {p}" for p in check_netcdf(path)]
        if DATACITE in files:
            problems += check_datacite(files, scratch)
        else:
            problems.append(f"{DATACITE}: missing from the archive")
    return [f"{top}/{p}" for p in problems]


def check_sums(files: Mapping[str, bytes]) -> list[str]:
    if SUMS not in files:
        return [f"{SUMS}: missing from the archive"]
    try:
        sums = parse_sums(files[SUMS].decode())
    except (ValueError, UnicodeDecodeError) as err:
        return [f"{SUMS}: {err}"]
    problems = []
    for rel, digest in sorted(sums.items()):
        if rel not in files:
            problems.append(f"{rel}: listed in {SUMS} but missing from the archive")
        elif hashlib.sha256(files[rel]).hexdigest() != digest:
            problems.append(f"{rel}: its SHA-256 differs from the one in {SUMS} (altered or damaged)")
    for rel in sorted(set(files) - set(sums) - set(UNLISTED)):
        problems.append(f"{rel}: in the archive but not listed in {SUMS}")
    return problems


def check_netcdf(path: Path) -> list[str]:
    """The file opens, every variable reads, and the project's metadata checks hold."""
    import netCDF4

    problems = []
    try:
        with netCDF4.Dataset(path) as nc:
            for name, var in nc.variables.items():
                try:
                    var[...]
                except Exception as err:  # HDF5 reports a damaged chunk in many ways
                    problems.append(f"variable {name} cannot be read ({err})")
            problems += compliance(nc)
    except OSError as err:
        return [f"cannot be opened as netCDF ({err})"]
    return problems


def compliance(nc) -> list[str]:
    problems = []
    attrs = nc.__dict__
    missing = [k for k in REQUIRED_GLOBAL_ATTRIBUTES if str(attrs.get(k, "")).strip() == ""]
    if missing:
        problems.append(f"global attribute(s) missing or empty: {', '.join(missing)}")
    if attrs.get("Conventions") != metadata.CONVENTIONS:
        problems.append(f"Conventions is {attrs.get('Conventions')!r}, not {metadata.CONVENTIONS!r}")
    for name, var in nc.variables.items():
        var_attrs = var.__dict__
        if not var_attrs.get("long_name"):
            problems.append(f"variable {name} has no long_name")
        kind = var_attrs.get("coverage_content_type")
        if kind not in metadata.COVERAGE_CONTENT_TYPE_VALUES:
            problems.append(f"variable {name}: coverage_content_type {kind!r} is not an ISO 19115-1 value")
    return problems


def check_datacite(files: Mapping[str, bytes], scratch) -> list[str]:
    import netCDF4

    try:
        record = json.loads(files[DATACITE])
        entries = {e["path"]: e for e in record["files"]}
    except (ValueError, KeyError, TypeError) as err:
        return [f"{DATACITE}: not a deposit record with a file list ({err})"]
    problems = []
    data_files = set(files) - {DATACITE, *UNLISTED}
    for rel in sorted(data_files - set(entries)):
        problems.append(f"{DATACITE}: does not list {rel}")
    for rel, entry in sorted(entries.items()):
        if rel not in files:
            problems.append(f"{DATACITE}: lists {rel}, which the archive does not hold")
            continue
        data = files[rel]
        if entry.get("size") != len(data):
            problems.append(f"{DATACITE}: {rel} has size {entry.get('size')} there, {len(data)} bytes in the archive")
        if entry.get("sha256") != hashlib.sha256(data).hexdigest():
            problems.append(f"{DATACITE}: the SHA-256 of {rel} there is not the file's")
        if rel.endswith(".nc"):
            try:
                nc = netCDF4.Dataset(Path(scratch) / rel.replace("/", "_"))
            except OSError as err:  # a damaged file: its checksum says so too, and verify goes on
                problems.append(f"{DATACITE}: {rel} cannot be read as netCDF ({err}); its variables were not checked")
                continue
            with nc:
                problems += [f"{DATACITE}: {rel}: {p}" for p in _listed_variables(entry, nc)]
    sizes = record.get("sizes", [])
    expected = [
        f"{len(entries)} {'file' if len(entries) == 1 else 'files'}",
        f"{sum(len(files[r]) for r in entries if r in files)} bytes",
    ]
    if sizes != expected:
        problems.append(f"{DATACITE}: sizes {sizes} but the listed files make {expected}")
    return problems


def _listed_variables(entry: Mapping, nc) -> list[str]:
    problems = []
    listed = list(entry.get("variables", [])) + list(entry.get("coordinates", []))
    if entry.get("title") != nc.__dict__.get("title"):
        problems.append(f"title {entry.get('title')!r} is not the file's {nc.__dict__.get('title')!r}")
    for var in listed:
        name = var.get("name")
        if name not in nc.variables:
            problems.append(f"variable {name} is not in the file")
            continue
        attrs = nc.variables[name].__dict__
        for key in ("units", "long_name"):
            own = None if attrs.get(key) is None else str(attrs.get(key))
            if var.get(key) != own:
                problems.append(f"variable {name}: {key} {var.get(key)!r} there, {own!r} in the file")
    for name in sorted(set(nc.variables) - {v.get("name") for v in listed}):
        problems.append(f"variable {name} of the file is not listed")
    return problems
