"""results/config.resolved.yaml: the config exactly as the workflow used it."""
import yaml

import studylib

studylib.redirect_log(snakemake)
text = "# Resolved configuration of the saltation study (config.yaml plus command-line overrides)\n"
text += yaml.safe_dump(studylib._plain(dict(snakemake.params.config)), sort_keys=False)
studylib.write_text(snakemake.output[0], text)
