"""Figs. 9-12 share the sweep layout: a quantity against the Shields number, one series per bed."""

import numpy as np

import studylib


def errorbar_series(ax, ds, name, scale, bed, filled=True, label=None, offset=0.0, flow="clear_water", ls="-"):
    """`name` and `name_se` of one bed against the Shields number; `flow=None` for datasets
    without a flow dimension."""
    style = studylib.BED_STYLE[bed]
    where = dict(bed_model=bed) if flow is None else dict(flow=flow, bed_model=bed)
    x = ds["shields"].values * (1 + offset)
    y = ds[name].sel(**where).values * scale
    e = ds[name + "_se"].sel(**where).values * scale
    ax.errorbar(
        x,
        y,
        yerr=np.nan_to_num(e),
        marker=style["marker"],
        color=style["color"],
        ms=4.5,
        lw=1,
        capsize=2,
        mfc=style["color"] if filled else "white",
        ls=ls,
        label=label,
    )


def mean_against_shields(snakemake, name, figure, symbol, word):
    """Figs. 10 and 11: a clear-water mean saltation statistic per bed against the Shields number."""
    import xarray as xr

    plt = studylib.setup_matplotlib()
    with xr.open_dataset(snakemake.input[0]) as ds:
        d = float(ds.attrs["grain_diameter"])
        # the legend beside the panel, where it covers no data point; the layout engine sizes the panel around it
        fig, ax = plt.subplots(figsize=(6.4, 3.6), layout="constrained")
        for k, bed in enumerate(ds["bed_model"].values):
            errorbar_series(ax, ds, name, 1 / d, bed, label=studylib.BED_LABELS[bed], offset=0.01 * (k - 1))
            errorbar_series(
                ax,
                ds,
                f"{name}_collision_free",
                1 / d,
                bed,
                filled=False,
                ls="--",
                offset=0.01 * (k - 1),
                label=f"{studylib.BED_LABELS[bed]}, collision-free",
            )
        ax.set_xlabel(r"Shields number $\tau_*$")
        ax.set_ylabel(rf"mean saltation {word} ${symbol} / d$")
        ax.set_title(f"Fig. {figure}  Mean saltation {word} (clear water)")
        fig.legend(loc="outside right center", fontsize=7)
        studylib.figure_note(
            fig,
            "filled, solid: every saltation from contact to contact (the paper's hop); open, dashed: the saltations "
            "no grain collision relayed.\nerror bars: seed-to-seed standard error; mixed-flow correction (Fig. 12) "
            "not applied",
        )
    studylib.save_figure(
        fig,
        snakemake.output.png,
        snakemake.output.pdf,
        snakemake.params.figure["dpi"],
        snakemake.params.figure.get("study"),
    )
