"""Fig. 8: existence density, regular vs irregular bed, and the irregular bed with e lowered."""
from existence_plot import plot_existence

plot_existence(snakemake, "Fig. 8  Regular vs irregular")
