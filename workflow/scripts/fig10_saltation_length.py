"""Fig. 10: mean saltation length against the Shields number (clear water)."""
import studylib
from sweep_plot import mean_against_shields

studylib.redirect_log(snakemake)
mean_against_shields(snakemake, "saltation_length", "10", "L_s", "length")
