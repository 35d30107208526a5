"""Fig. 7: existence density, temporarily-set vs regular bed at the same (e, f)."""
from existence_plot import plot_existence

plot_existence(snakemake, "Fig. 7  Temporarily set vs regular")
