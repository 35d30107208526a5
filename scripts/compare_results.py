"""Compare two studies' results folders value by value: every netCDF file (run files and datasets)
variable by variable, bit for bit (NaN equal to NaN), and the claims' JSON key by key. What a
study cannot repeat is left out: wall times, creation times, provenance (source hash, package
versions, the commit, any SHA-256 in an attribute) and file paths.

    python scripts/compare_results.py <checkout A>/results <checkout B>/results

Prints one line per file that differs (and what differs in it) and a count; exits 1 when anything
differs, 0 when the two studies hold the same numbers.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np
import xarray as xr

UNREPEATABLE = (
    "wall",
    "seconds",
    "date_",
    "history",
    "version",
    "source_hash",
    "created",
    "uuid",
    "commit",
    "describe",
    "elapsed",
)


# the engine's source hash, inside attributes such as 'source' and 'config_slice': any edit changes it
SOURCE_HASH = re.compile(r"[0-9a-f]{64}")


def attribute(attrs: dict, key: str) -> str:
    return SOURCE_HASH.sub("<sha256>", repr(attrs.get(key)))


def unrepeatable(name: str) -> bool:
    return any(word in name for word in UNREPEATABLE)


def same_values(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    if a.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def netcdf_differences(a: Path, b: Path) -> list[str]:
    with xr.open_dataset(a, decode_times=False) as da, xr.open_dataset(b, decode_times=False) as db:
        names_a = {*da.data_vars, *da.coords}
        names_b = {*db.data_vars, *db.coords}
        out = [f"only in one: {sorted(names_a ^ names_b)}"] if names_a ^ names_b else []
        for name in sorted(names_a & names_b):
            if not unrepeatable(name) and not same_values(da[name].values, db[name].values):
                out.append(name)
        for key in sorted(set(da.attrs) | set(db.attrs)):
            if not unrepeatable(key) and attribute(da.attrs, key) != attribute(db.attrs, key):
                out.append(f"attr {key}")
    return out


def json_differences(a, b, where: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for key in sorted(set(a) | set(b)):
            if not unrepeatable(str(key)):
                out += json_differences(a.get(key), b.get(key), f"{where}/{key}")
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True)) for d in json_differences(x, y, f"{where}[{i}]")]
    return [] if a == b or (a != a and b != b) else [where or "/"]


def compare(root_a: Path, root_b: Path) -> dict[str, list[str]]:
    files = sorted({p.relative_to(root_a) for p in root_a.rglob("*") if p.suffix in (".nc", ".json")})
    files_b = {p.relative_to(root_b) for p in root_b.rglob("*") if p.suffix in (".nc", ".json")}
    report = {str(f): ["missing in B"] for f in files if f not in files_b}
    report |= {str(f): ["missing in A"] for f in sorted(files_b - set(files))}
    for rel in files:
        if rel not in files_b:
            continue
        if rel.suffix == ".nc":
            diffs = netcdf_differences(root_a / rel, root_b / rel)
        else:
            diffs = json_differences(json.loads((root_a / rel).read_text()), json.loads((root_b / rel).read_text()))
        if diffs:
            report[str(rel)] = diffs
    return report


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path)
    parser.add_argument("b", type=Path)
    args = parser.parse_args(argv)
    report = compare(args.a, args.b)
    n = len([p for p in args.a.rglob("*") if p.suffix in (".nc", ".json")])
    for name, diffs in report.items():
        print(f"{name}: {', '.join(diffs[:12])}{' ...' if len(diffs) > 12 else ''}")
    print(f"{len(report)} of {n} files differ")
    return 1 if report else 0


if __name__ == "__main__":
    sys.exit(main())
