"""Fig. 10: mean saltation length against the Shields number (clear water)."""
import xarray as xr

import studylib
from sweep_plot import errorbar_series

studylib.redirect_log(snakemake)
plt = studylib.setup_matplotlib()
opts = snakemake.params.figure
with xr.open_dataset(snakemake.input[0]) as ds:
    d = float(ds.attrs["grain_diameter"])
    fig, ax = plt.subplots(figsize=(4.6, 3.6))
    for k, bed in enumerate(ds["bed_model"].values):
        errorbar_series(ax, ds, "saltation_length", 1 / d, bed, label=studylib.BED_LABELS[bed], offset=0.01 * (k - 1))
    ax.set_xlabel(r"Shields number $\tau_*$")
    ax.set_ylabel(r"mean saltation length $L_s / d$")
    ax.set_title("Fig. 10  Mean saltation length (clear water)")
    ax.legend(fontsize=7)
    studylib.figure_note(fig, "error bars: seed-to-seed standard error; mixed-flow correction (Fig. 12) not applied")
studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"])
