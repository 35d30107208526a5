"""SHA-256 digests of every value of small runs' datasets, on every bed, with both integrators and
with and without the options beyond the paper, and of a small two-way coupled run. A refactoring
of the engine or of the dataset builder that claims no change in behaviour is held to these bit for
bit (tests/unit/test_engine_digests.py holds today's engine to the stored file).

    PYTHONPATH=<checkout>/src python scripts/engine_digests.py > tests/data/engine_digests_<commit>.json

Left out of a digest: what a run cannot repeat (wall times, the run's creation time and its
provenance attributes, which name the source hash and the package versions; the hash inside the
'source' attribute).
"""

from __future__ import annotations

import hashlib
import json
import re
import sys

import numpy as np

from saltation import RunParameters, run_simulation

SMALL = dict(
    pilot_spinup_hops=5,
    pilot_saltations=60,
    pilot_max_time=20.0,
    group_max_time=0.5,
    group_target_saltations=150,
    checkpoint_interval=0.25,
    domain_length_over_d=60,
    window_drain_max_time=0.5,
    seed=3,
)
OPTIONS = {
    "paper": {},
    "options": dict(turbulence="eddy_interaction", lift_coefficient=0.2, wet_restitution_coefficient=10.0),
}
COUPLED = dict(mixed_flow=True, coupling_max_iterations=2)
BEDS = {"temporarily_set": 0.1, "regular": 0.23, "irregular": 0.3}


def cases() -> dict[str, dict]:
    out = {}
    for bed, shields in BEDS.items():
        for integrator in ("fixed_rk4", "adaptive"):
            for name, options in OPTIONS.items():
                out[f"{bed}/{integrator}/{name}"] = dict(
                    bed_model=bed, shields=shields, integrator=integrator, **options
                )
    out["irregular/adaptive/coupled"] = dict(bed_model="irregular", shields=0.3, integrator="adaptive", **COUPLED)
    return out


SOURCE_HASH = re.compile(r"\(source sha256 [0-9a-f]+\)")  # in the 'source' attribute: any edit changes it
UNREPEATABLE_ATTRS = ("date_", "history", "version", "source_hash", "wall", "created", "uuid")


def unrepeatable(name: str) -> bool:
    return "wall" in name or name.startswith("time_per") or "elapsed" in name


def digest_dataset(ds) -> dict[str, str]:
    out = {}
    for name in sorted({*ds.data_vars, *ds.coords}):
        if unrepeatable(name):
            continue
        values = np.asarray(ds[name].values)
        if values.dtype.kind in "fc":
            raw = np.ascontiguousarray(values, dtype=np.float64).tobytes()
        else:
            raw = repr(values.tolist()).encode()
        out[name] = hashlib.sha256(raw).hexdigest()[:16]
        # the variable's labels (units, long name, standard name, coverage type, flags), in any order
        labels = repr(sorted(ds[name].attrs.items(), key=str)) + repr(ds[name].encoding.get("dtype", ""))
        out[f"labels:{name}"] = hashlib.sha256(labels.encode()).hexdigest()[:16]
    for key in sorted(ds.attrs):
        if not any(word in key for word in UNREPEATABLE_ATTRS):
            value = SOURCE_HASH.sub("(source sha256 ...)", repr(ds.attrs[key]))
            out[f"attr:{key}"] = hashlib.sha256(value.encode()).hexdigest()[:16]
    return out


def digest(overrides: dict) -> dict[str, str]:
    params = RunParameters.from_dict({**SMALL, **overrides})
    return digest_dataset(run_simulation(params))


def main(selected: list[str]) -> None:
    chosen = {k: v for k, v in cases().items() if not selected or k in selected}
    json.dump({name: digest(overrides) for name, overrides in chosen.items()}, sys.stdout, indent=1, sort_keys=True)
    print()


if __name__ == "__main__":
    main(sys.argv[1:])
