"""Fig. 11: mean saltation height against the Shields number (clear water)."""
import studylib
from sweep_plot import mean_against_shields

studylib.redirect_log(snakemake)
mean_against_shields(snakemake, "saltation_height", "11", "H_s", "height")
