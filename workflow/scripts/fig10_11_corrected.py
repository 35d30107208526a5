"""Figs. 10 and 11 corrected to the mixed flow: clear-water mean saltation length (Fig. 10) or
height (Fig. 11) times the ratio of Fig. 12, with the uncorrected values as open symbols (the reading
of docs/model.md §17.30)."""

import xarray as xr

import studylib
from sweep_plot import errorbar_series


def main(snakemake):
    plt = studylib.setup_matplotlib()
    opts = snakemake.params.figure
    name = opts["quantity"]
    number, symbol, word = {"saltation_length": ("10", "L_s", "length"), "saltation_height": ("11", "H_s", "height")}[
        name
    ]
    with xr.open_dataset(snakemake.input[0]) as ds:
        d = float(ds.attrs["grain_diameter"])
        fig, ax = plt.subplots(figsize=(4.6, 3.6))
        for k, bed in enumerate(ds["bed_model"].values):
            series = (("_corrected", True, studylib.BED_LABELS[bed]), ("_clear_water", False, None))
            for suffix, filled, label in series:
                errorbar_series(
                    ax,
                    ds,
                    name + suffix,
                    1 / d,
                    bed,
                    filled=filled,
                    label=label,
                    offset=0.01 * (k - 1),
                    flow=None,
                    ls="-" if filled else ":",
                )
        ax.set_xlabel(r"Shields number $\tau_*$")
        ax.set_ylabel(rf"mean saltation {word} ${symbol} / d$")
        ax.set_title(f"Fig. {number}  Mean saltation {word} (mixed-flow corrected)")
        ax.legend(fontsize=7)
        studylib.figure_note(
            fig, "filled: clear water x ratio of Fig. 12; open: clear water (uncorrected); error bars: standard errors"
        )
    studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"], opts.get("study"))


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
