"""results/archive/<name>.tar.gz: datasets, figures, claims, resolved config, provenance, the
deposit metadata (datacite.json) and a SHA256SUMS file, under one top-level folder <name>/, ready
to deposit, verified (saltation.verify) before it is renamed into place. The deposit metadata is also
written beside the archive (<name>.datacite.json), to
paste into the repository's deposit form or send to its API (deposit.py, docs/metadata.md).

The netCDF files are packed as copies that carry the config's current `metadata:` section (the
rule's `metadata` param): a run file written before it changed is not rerun for it, its copy here
is brought up to date (attributes only, saltation.output.metadata.stamp_project)."""

import datetime as _dt
import hashlib
import io
import json
import logging
import shutil
import tarfile
import tempfile
import time
from pathlib import Path

import yaml

import deposit
import studylib
from saltation.output.metadata import stamp_project
from saltation.verify import verify

logger = logging.getLogger(__name__)


DATACITE = "datacite.json"
RESOLVED_CONFIG = "config.resolved.yaml"


def main(snakemake):
    name = snakemake.params.name
    results = Path(snakemake.params.results)
    files = [Path(p) for p in snakemake.input]
    archive, datacite_json = snakemake.output.archive, snakemake.output.datacite
    scratch = Path(tempfile.mkdtemp(prefix="archive-", dir=Path(archive).parent))
    try:
        now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
        packed = {
            path.relative_to(results).as_posix(): current_copy(path, results, scratch, snakemake.params.metadata, now)
            for path in files
        }
        provenance = json.loads((results / "provenance.json").read_text())
        # the flume and design the record describes: the config as the study used it (an input of the rule)
        config = yaml.safe_load((results / RESOLVED_CONFIG).read_text())
        record = deposit.datacite(
            snakemake.params.metadata, provenance, packed, name=name, config=config, packed_at=now
        )
        missing = deposit.placeholders(record)
        if missing:
            logger.warning(f"{DATACITE}: {len(missing)} placeholder value(s) left to fill: {', '.join(missing)}")
        studylib.write_text(datacite_json, deposit.dumps(record))
        pack(name, {**packed, DATACITE: Path(datacite_json)}, archive)
    finally:
        shutil.rmtree(scratch)
    logger.info(f"archived {len(files)} files and {DATACITE} into {archive}")


def current_copy(path, results, scratch, project, now=None):
    """``path`` itself, or for a netCDF file whose metadata attributes differ from ``project`` a
    copy in ``scratch`` that carries them (``now``, the time it says it was updated, is now if None)."""
    if path.suffix != ".nc":
        return path
    copy = scratch / path.relative_to(results)
    copy.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(path, copy)
    now = now or _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    if stamp_project(copy, project, now):
        logger.info(f"{path}: metadata attributes brought up to date in the archive's copy")
        return copy
    return path


def pack(name, packed, output):
    """The archive: each file (``packed``: its path inside the archive's folder -> where to read it)
    under <name>/, SHA256SUMS of them all, README.txt."""
    sums = [f"{hashlib.sha256(source.read_bytes()).hexdigest()}  {rel}" for rel, source in packed.items()]
    sums_text = ("\n".join(sums) + "\n").encode()
    readme = (
        f"{name}: results of the saltation study pipeline (Gotoh, Watanabe, Tsujimoto & Nakagawa).\n"
        "datasets/  aggregated netCDF datasets (CF-1.10, ACDD-1.3), figures/  Figs. 4-13 as PNG and PDF,\n"
        "claims.md/claims.json  the paper's claims evaluated, config.resolved.yaml  the configuration,\n"
        "provenance.json  git describe, package versions, Snakemake version, platform, engine hash,\n"
        f"{DATACITE}  the deposit metadata (DataCite 4.5 fields; every file, every netCDF variable's units).\n"
        "Check with: sha256sum -c SHA256SUMS (inside this folder).\n"
    ).encode()
    needed = sum(source.stat().st_size for source in packed.values())  # gzip of mostly compressed files
    with studylib.atomic_path(output, suffix=".tar.gz", needed=needed) as tmp:
        with tarfile.open(tmp, "w:gz") as tar:
            for rel, source in packed.items():
                tar.add(source, arcname=f"{name}/{rel}")
            for arcname, payload in (("SHA256SUMS", sums_text), ("README.txt", readme)):
                info = tarfile.TarInfo(f"{name}/{arcname}")
                info.size, info.mtime, info.mode = len(payload), int(time.time()), 0o644
                tar.addfile(info, io.BytesIO(payload))
        # `saltation verify` on what was just built, before it takes the archive's name
        problems = verify(tmp)
        if problems:
            raise RuntimeError(f"{output}: the archive fails its own verification:\n  " + "\n  ".join(problems))


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
