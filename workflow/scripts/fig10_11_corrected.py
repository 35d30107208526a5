"""Figs. 10 and 11 corrected to the mixed flow: clear-water mean saltation length (Fig. 10) or
height (Fig. 11) times the ratio of Fig. 12, with the uncorrected values as open symbols."""
import numpy as np
import xarray as xr

import studylib

studylib.redirect_log(snakemake)
plt = studylib.setup_matplotlib()
opts = snakemake.params.figure
name = opts["quantity"]
number, symbol, word = {"saltation_length": ("10", "L_s", "length"),
                        "saltation_height": ("11", "H_s", "height")}[name]
with xr.open_dataset(snakemake.input[0]) as ds:
    d = float(ds.attrs["grain_diameter"])
    fig, ax = plt.subplots(figsize=(4.6, 3.6))
    for k, bed in enumerate(ds["bed_model"].values):
        style = studylib.BED_STYLE[bed]
        x = ds["shields"].values * (1 + 0.01 * (k - 1))
        for suffix, filled, label in (("_corrected", True, studylib.BED_LABELS[bed]), ("_clear_water", False, None)):
            y = ds[name + suffix].sel(bed_model=bed).values / d
            e = ds[name + suffix + "_se"].sel(bed_model=bed).values / d
            ax.errorbar(x, y, yerr=np.nan_to_num(e), marker=style["marker"], color=style["color"], ms=4.5, lw=1,
                        capsize=2, mfc=style["color"] if filled else "white", ls="-" if filled else ":", label=label)
    ax.set_xlabel(r"Shields number $\tau_*$")
    ax.set_ylabel(rf"mean saltation {word} ${symbol} / d$")
    ax.set_title(f"Fig. {number}  Mean saltation {word} (mixed-flow corrected)")
    ax.legend(fontsize=7)
    studylib.figure_note(fig, "filled: clear water x ratio of Fig. 12; open: clear water (uncorrected); "
                              "error bars: standard errors")
studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"])
