"""results/provenance.json: what built the results."""
import json
import platform
import sys

import studylib

studylib.redirect_log(snakemake)
info = {
    "git_describe": snakemake.params.git,
    "engine_source_hash": snakemake.params.engine,
    "package_versions": studylib.package_versions(),
    "python": sys.version,
    "platform": platform.platform(),
    "machine": platform.machine(),
    "processor_count": __import__("os").cpu_count(),
}
studylib.write_text(snakemake.output[0], json.dumps(info, indent=2, sort_keys=True) + "\n")
