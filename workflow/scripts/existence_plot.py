"""Figs. 7 and 8 share one layout: existence density against height, one curve per case."""

import xarray as xr

import studylib

LINES = ["-", "--", "-.", ":"]
PAPER_SHIELDS = 0.23  # the Shields number of the paper's Figs. 7 and 8


def same_shields(a, b):
    # as the study names its Shields numbers (study_runs.tau_label): two that print alike are one
    return f"{float(a):g}" == f"{float(b):g}"


def shields_title(shields, paper=PAPER_SHIELDS):
    """The figure's Shields number, with the paper's beside it where the study's differs."""
    title = f"$\\tau_*$ = {float(shields):g}"
    return title if same_shields(shields, paper) else f"{title} (paper: {paper:g})"


def off_sweep_note(shields, sweep_shields):
    """A sentence for the note when the calibration runs are at a Shields number the sweep does not have."""
    if not sweep_shields or any(same_shields(shields, t) for t in sweep_shields):
        return ""
    listed = ", ".join(f"{float(t):g}" for t in sweep_shields)
    return f"\ntau* = {float(shields):g} is calibration.shields, not one of the sweep's Shields numbers ({listed})"


def plot_existence(snakemake, title):
    plt = studylib.setup_matplotlib()
    opts = snakemake.params.figure
    with xr.open_dataset(snakemake.input[0]) as ds:
        d = float(ds.attrs["grain_diameter"])
        h = ds["height_over_d"].values
        fig, ax = plt.subplots(figsize=(4.2, 4.6))
        for k, cid in enumerate(opts["cases"]):
            c = ds.sel(calibration_case=cid)
            bed = str(c["bed_model"].values)
            p, se = c["existence_density"].values * d, c["existence_density_se"].values * d
            style = studylib.BED_STYLE[bed]
            label = (
                f"{studylib.BED_LABELS[bed]}, e = {float(c['bed_restitution_tangential']):.2f}, "
                f"f = {float(c['bed_restitution_normal']):.2f}"
            )
            ax.plot(p, h, LINES[k % len(LINES)], color=style["color"], lw=1.3, label=label)
            ax.fill_betweenx(h, p - se, p + se, color=style["color"], alpha=0.25, lw=0)
            cy = float(c["centroid"]) / d
            ax.plot([0], [cy], marker="<", color=style["color"], ms=7, clip_on=False)
        ax.set_ylim(0, opts["height_max_over_d"])
        ax.set_xlim(left=0)
        ax.set_xlabel(r"existence probability density $p(y)\,d$")
        ax.set_ylabel(r"height of the grain centre $y / d$")
        ax.set_title(f"{title}\n{shields_title(ds['shields'])}")
        ax.legend(fontsize=7, loc="upper right")
        studylib.figure_note(
            fig,
            f"band: ±1 standard error over {ds.sizes['seed']} seeds; triangles: centroid of each density"
            + off_sweep_note(ds["shields"], opts.get("sweep_shields")),
        )
    studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"], opts.get("study"))
