"""Fig. 9: mean velocity components just before (in) and just after (out) a bed contact, against tau*
(the reading of docs/model.md §17.28).

Impact ("in") = the velocity just before the landing contact of a saltation, rebound ("out") = just
after its take-off contact, both averaged over group-stage saltations, in units of u*.
"""

import xarray as xr

import studylib
from sweep_plot import errorbar_series


def main(snakemake):
    plt = studylib.setup_matplotlib()
    opts = snakemake.params.figure
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    ustar = ds["friction_velocity"]
    for name in ("impact_velocity_u", "impact_velocity_v", "rebound_velocity_u", "rebound_velocity_v"):
        sign = -1.0 if name == "impact_velocity_v" else 1.0
        ds[name] = sign * ds[name] / ustar
        ds[name + "_se"] = ds[name + "_se"] / ustar
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 4.4))
    for ax, comp, ylabel in ((axes[0], "u", r"horizontal $u_g / u_*$"), (axes[1], "v", r"vertical $|v_g| / u_*$")):
        for k, bed in enumerate(ds["bed_model"].values):
            errorbar_series(
                ax,
                ds,
                f"impact_velocity_{comp}",
                1.0,
                bed,
                filled=False,
                offset=-0.01 * (k - 1),
                label=f"{studylib.BED_LABELS[bed]}, in",
            )
            errorbar_series(
                ax,
                ds,
                f"rebound_velocity_{comp}",
                1.0,
                bed,
                filled=True,
                offset=0.01 * (k - 1),
                label=f"{studylib.BED_LABELS[bed]}, out",
            )
        ax.set_xlabel(r"Shields number $\tau_*$")
        ax.set_ylabel(ylabel)
    axes[0].set_title("(a) horizontal component")
    axes[1].set_title("(b) vertical component")
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, bbox_to_anchor=(0.5, 0.03))
    fig.suptitle("Fig. 9  Grain velocity just before (in, open) and after (out, filled) a bed contact", fontsize=9)
    studylib.figure_note(fig, "means over group-stage saltations; error bars: seed-to-seed standard error")
    fig.tight_layout(rect=(0, 0.17, 1, 0.97))
    studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"], opts.get("study"))


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
