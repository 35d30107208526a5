"""Fig. 12: mixed-flow / clear-water correction ratios of the mean saltation length and height
against the Shields number, one series per bed model."""

import xarray as xr

import studylib
from sweep_plot import errorbar_series


def main(snakemake):
    plt = studylib.setup_matplotlib()
    opts = snakemake.params.figure
    with xr.open_dataset(snakemake.input[0]) as ds:
        # the layout engine spaces the panels by their labels: with fixed spacing the third panel's two-storey
        # y-label ran into the middle panel
        fig, axes = plt.subplots(1, 3, figsize=(11, 3.6), layout="constrained")
        panels = (
            ("ratio_saltation_length", r"$R_L = L_{mixed} / L_{clear}$"),
            ("ratio_saltation_height", r"$R_H = H_{mixed} / H_{clear}$"),
            ("fluid_bed_shear_fraction", r"fluid bed shear $\tau_{f,b} / \rho u_*^2$"),
        )
        for ax, (name, label) in zip(axes, panels, strict=False):
            for k, bed in enumerate(ds["bed_model"].values):
                errorbar_series(
                    ax, ds, name, 1.0, bed, label=studylib.BED_LABELS[bed], offset=0.01 * (k - 1), flow=None
                )
            ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
            ax.set_xlabel(r"Shields number $\tau_*$")
            ax.set_ylabel(label)
            ax.set_ylim(bottom=0)
        axes[0].legend(fontsize=7)
        fig.suptitle("Fig. 12  Clear-water / mixed-flow correction (two-way coupled PSI-cell model)")
        seeds = ds.sizes["seed"]
        studylib.figure_note(
            fig,
            f"ratio paired within each coupled run (first iteration = clear water, same seed); "
            f"mean over {seeds} seed(s), error bars: seed-to-seed standard error",
        )
    studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"], opts.get("study"))


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
