"""Fig. 13: PDFs of the vertical contact velocity, before (impact) and after (rebound) a contact,
for each bed model at the selected Shields numbers; every saltation (the paper's hop), or as its
companion figure the saltations that no grain collision relayed (params.figure["selection"])."""

import matplotlib
import numpy as np
import xarray as xr

import studylib

SPEED_MARGIN = 0.05  # of the plotted speed range, on either side of it


def speed_limits(speeds, densities, margin=SPEED_MARGIN):
    """The speed axis of the PDFs: from zero (or the slowest speed with any density, if below zero) to the
    fastest one, widened by ``margin`` of that range and at least one bin on either side. The histogram's
    bins reach far beyond the grains' speeds, so the bins' range left most of each panel empty."""
    speeds = np.asarray(speeds, dtype=float)
    occupied = np.any(np.nan_to_num(np.asarray(densities, dtype=float)) > 0, axis=0)
    if not occupied.any():
        return float(speeds[0]), float(speeds[-1])
    low, high = min(0.0, float(speeds[occupied].min())), float(speeds[occupied].max())
    pad = max(margin * (high - low), float(np.diff(speeds).max(initial=0.0)))
    return low - pad, high + pad


def main(snakemake):
    plt = studylib.setup_matplotlib()
    opts = snakemake.params.figure
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.sel(flow="clear_water").load()
    suffix = "" if opts.get("selection", "all") == "all" else "_" + opts["selection"]
    taus = [t for t in opts["shields"]]
    colours = matplotlib.colormaps["viridis"](np.linspace(0, 0.85, len(taus)))
    beds = list(ds["bed_model"].values)
    fig, axes = plt.subplots(2, len(beds), figsize=(3.0 * len(beds), 5.4), sharex=True, sharey="row")
    v = ds["vertical_speed"].values
    plotted = []  # every curve and its band's top, for the speed axis that all panels share
    for j, bed in enumerate(beds):
        for i, (contact, label) in enumerate((("impact", r"before: $-v_{g,in}$"), ("rebound", r"after: $v_{g,out}$"))):
            ax = axes[i, j]
            for tau, colour in zip(taus, colours, strict=False):
                sel = ds.sel(bed_model=bed, contact=contact).sel(shields=tau, method="nearest")
                p, se = sel[f"pdf{suffix}"].values, np.nan_to_num(sel[f"pdf{suffix}_se"].values)
                n = int(sel[f"n_contacts{suffix}"])
                ax.plot(v, p, color=colour, lw=1.2, label=f"$\\tau_*$ = {tau:g} (n = {n})")
                ax.fill_between(v, p - se, p + se, color=colour, alpha=0.25, lw=0)
                plotted += [p, p + se]
            if i == 0:
                ax.set_title(studylib.BED_LABELS[bed])
            if i == 1:
                ax.set_xlabel(r"vertical speed (m s$^{-1}$)")
            if j == 0:
                ax.set_ylabel(f"{label}\nprobability density (s m$^{{-1}}$)")
            ax.legend(fontsize=6)
    axes[0, 0].set_xlim(*speed_limits(v, plotted))
    for ax in axes[:, 0]:  # once every panel of the row is drawn: the top stays the row's autoscaled one
        ax.set_ylim(bottom=0)  # a density: a band's lower edge below zero is noise
    which = "" if not suffix else " (collision-free saltations)"
    fig.suptitle(f"Fig. 13  PDFs of the vertical grain velocity just before and after a bed contact{which}", fontsize=9)
    studylib.figure_note(
        fig,
        f"group-stage saltations{which or ' (every saltation, the paper hop)'}; band: ±1 seed-to-seed standard "
        "error; n = contacts over all seeds",
    )
    fig.tight_layout()
    studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"], opts.get("study"))


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
