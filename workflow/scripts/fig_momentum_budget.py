"""Where the moving grains' streamwise momentum goes, per bed model against the Shields number: what
they receive from the drag and the slope, what they lose at bed impacts and rolling contacts, in
grain collisions (zero: a check) and by deposition net of re-entrainment, and the change of their
stored momentum, beside the fluid shear at the bed and the total rho u*^2 (the line at 1). The
converged mixed flow (solid) and the clear-water sweep with the Meyer-Peter & Mueller count (the
drag and the bed losses, dashed). Every term over rho u*^2."""

import numpy as np
import xarray as xr

import studylib

# term (dataset variable without the _mixed suffix), label, colour, line style
TERMS = (
    ("momentum_drag", "drag on the grains", "C0", "-"),
    ("momentum_bed_impact_loss", "lost at bed impacts", "C3", "-"),
    ("momentum_bed_rolling_loss", "lost at rolling contacts", "C1", "-"),
    ("momentum_net_deposition", "deposition - re-entrainment", "C4", "-"),
    ("momentum_grain_collision_loss", "lost in grain collisions (0)", "C2", "-"),
    ("momentum_storage_rate", "change of stored momentum", "C7", ":"),
)


def mixed_terms(ds, bed):
    """The converged mixed flow's terms of one bed over rho u*^2, the net deposition formed here."""
    total = ds["total_shear"].values
    out = {}
    for name, *_ in TERMS:
        if name == "momentum_net_deposition":
            value = (
                ds["momentum_deposition_flux_mixed"].sel(bed_model=bed).values
                - ds["momentum_entrainment_flux_mixed"].sel(bed_model=bed).values
            )
        else:
            value = ds[f"{name}_mixed"].sel(bed_model=bed).values
        out[name] = value / total
    out["momentum_gravity"] = ds["momentum_gravity_mixed"].sel(bed_model=bed).values / total
    out["fluid_bed_shear"] = ds["fluid_bed_shear_fraction"].sel(bed_model=bed).values
    return out


def main(snakemake):
    plt = studylib.setup_matplotlib()
    opts = snakemake.params.figure
    with xr.open_dataset(snakemake.input.mixed) as mx, xr.open_dataset(snakemake.input.sweep) as st:
        mx, st = mx.load(), st.load()
    beds = list(mx["bed_model"].values)
    fig, axes = plt.subplots(1, len(beds), figsize=(3.7 * len(beds), 3.6), sharey=True, squeeze=False)
    tau = mx["shields"].values
    clear = st.sel(flow="clear_water", shields=tau)
    total = mx["total_shear"].values  # rho u*^2, the same in the clear-water run at that tau*
    for ax, bed in zip(axes[0], beds, strict=True):
        terms = mixed_terms(mx, bed)
        for name, label, colour, ls in TERMS:
            ax.plot(tau, terms[name], color=colour, ls=ls, marker="o", ms=3.5, lw=1.1, label=label)
        fluid = terms["fluid_bed_shear"]
        ax.plot(tau, fluid, color="k", ls="--", marker="s", ms=3.5, lw=1.1, label="fluid shear at bed")
        if np.any(terms["momentum_gravity"] != 0):
            ax.plot(tau, terms["momentum_gravity"], color="C5", ls="-", lw=1.0, label="slope's pull")
        # the clear-water sweep (the paper's count): drag and bed losses, dashed and open
        if "momentum_drag" in clear:
            for name, colour in (("momentum_drag", "C0"), ("momentum_bed_impact_loss", "C3")):
                ax.plot(
                    tau,
                    clear[name].sel(bed_model=bed).values / total,
                    color=colour,
                    ls="--",
                    marker="o",
                    mfc="white",
                    ms=3.5,
                    lw=0.9,
                )
        ax.axhline(1.0, color="0.4", lw=0.9, label=r"$\rho u_*^2$")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_xlabel(r"Shields number $\tau_*$")
        ax.set_title(studylib.BED_LABELS[bed], fontsize=9)
    axes[0][0].set_ylabel(r"momentum flux / $\rho u_*^2$")
    axes[0][0].legend(fontsize=5.5)
    closure = mx.attrs.get("coupling_closure", "")
    studylib.figure_note(
        fig,
        f"solid: converged mixed flow (grain count {closure}), mean over seeds; dashed, open: clear water with the\n"
        "Meyer-Peter & Mueller count (drag, bed impacts). Per unit bed area and time; drag = the flow's loss, F_p.",
    )
    fig.tight_layout()
    studylib.save_figure(fig, snakemake.output.png, snakemake.output.pdf, opts["dpi"], opts.get("study"))


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
