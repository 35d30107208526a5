"""Validation figure, three bed models, this study's model (filled, solid) beside each model it is
compared with (open, other line styles):

- top row, clear water: the mean grain velocity over u* against Fernandez Luque & van Beek (1976),
  the micro-hop fraction and the depositions per bed contact against the Shields number;
- middle row, the coupled (mixed-flow) runs with the clear-water values beside them (faint): the mean
  grain velocity against Fernandez Luque & van Beek (their fit's range tau* <= 0.15 shaded), the
  dimensionless transport rate q* against Wong & Parker (2006), and the mixed-flow velocity over the
  clear-water one 1 and 3 d above the bed datum against the DEM-RANS band;
- bottom row: the coupled flow profile over the clear-water log law, U(y) / U_clear(y), at the
  smallest and the largest Shields number, with the DEM-RANS band 1-3 d above the bed marked on the
  profile whose Shields number is theirs (tau* about 0.5, within DEM_RANS_SHIELDS_TOLERANCE); a profile
  without one says so."""

import numpy as np
import xarray as xr

import studylib

LINE_STYLES = ("-", "--", ":", "-.")
CLEAR_ALPHA = 0.3  # the clear-water values beside the coupled ones
# Relative: the DEM-RANS band is the flow at its own Shields number; a profile further from it than this
# is another flow (the band is a function of tau*), so it gets no band.
DEM_RANS_SHIELDS_TOLERANCE = 0.1


def series(ax, ds, name, model, bed, filled, ls, label, alpha=1.0, errors=True):
    style = studylib.BED_STYLE[bed]
    y = ds[name].sel(model=model, bed_model=bed).values
    e = ds[name + "_se"].sel(model=model, bed_model=bed).values if errors and name + "_se" in ds else np.zeros_like(y)
    ax.errorbar(
        ds["shields"].values,
        y,
        yerr=np.nan_to_num(e),
        marker=style["marker"],
        color=style["color"],
        mfc=style["color"] if filled else "white",
        ms=4,
        lw=1,
        capsize=2,
        ls=ls,
        label=label,
        alpha=alpha,
    )


def fernandez_luque_van_beek(ax, ds):
    tau = ds["shields"].values
    reference = ds["fernandez_luque_van_beek"].values
    ax.plot(tau, reference, color="k", lw=1.2, label="Fernandez Luque & van Beek (1976)")
    ax.fill_between(tau, 0.75 * reference, 1.25 * reference, color="0.85", lw=0, label="±25 %")
    ax.set_ylabel(r"mean grain velocity $\bar u_p / u_*$")


def fit_range(ax, ds):
    """Shade the Shields numbers of Fernandez Luque & van Beek's fit."""
    tau = ds["shields"].values
    top = float(ds["fernandez_luque_van_beek_max_shields"])
    if tau.min() <= top:
        ax.axvspan(tau.min(), min(top, tau.max()), color="#fff2cc", lw=0, zorder=0, label="their fit's range")


def dem_rans_band(ax, ds, vertical):
    """The DEM-RANS band of U / U_clear: a box over 1-3 d (profiles, ``vertical``) or a bar at its tau*."""
    lower, upper = ds["dem_rans_velocity_ratio_lower"], ds["dem_rans_velocity_ratio_upper"]
    low, high = float(lower), float(upper)
    heights = np.asarray(lower.attrs["heights_over_d"], dtype=float)
    tau = float(lower.attrs["shields"])
    label = f"DEM-RANS (Maurin et al.), {heights[0]:g}-{heights[-1]:g} d, τ* ≈ {tau:g}"
    if vertical:
        ax.fill_between([low, high], heights[0], heights[-1], color="0.8", lw=0, zorder=0, label=label)
    else:
        ax.errorbar([tau], [0.5 * (low + high)], yerr=[[0.5 * (high - low)]], color="k", lw=2.5, capsize=4, label=label)


def dem_rans_applies(profile_shields, reference_shields, tolerance=DEM_RANS_SHIELDS_TOLERANCE):
    """Whether a flow profile at ``profile_shields`` is at the DEM-RANS reference's Shields number."""
    return abs(float(profile_shields) - float(reference_shields)) <= tolerance * float(reference_shields)


def profile_title(ds, profile_shields, with_reference):
    """A profile panel's title; one without the DEM-RANS band says whose Shields number the band is at
    (in the title, where no curve runs under it)."""
    title = f"Coupled flow profile, τ* = {profile_shields:g}"
    if with_reference:
        return title
    lower = ds["dem_rans_velocity_ratio_lower"]
    return f"{title}\nno DEM-RANS reference: theirs is at τ* ≈ {float(lower.attrs['shields']):g}"


def main(snakemake):
    plt = studylib.setup_matplotlib()
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    fig, axes = plt.subplots(3, 3, figsize=(11.0, 10.8))
    models = [str(m) for m in ds["model"].values]
    tau_profiles = ds["profile_shields"].values
    for m, model in enumerate(models):
        ls = LINE_STYLES[m % len(LINE_STYLES)]
        filled = m == 0
        for bed in ds["bed_model"].values:
            label = f"{studylib.BED_LABELS[bed]}, {model}"
            series(axes[0, 0], ds, "particle_velocity_over_ustar", model, bed, filled, ls, label)
            series(axes[0, 1], ds, "micro_hop_fraction", model, bed, filled, ls, None)
            series(axes[0, 2], ds, "deposition_per_contact", model, bed, filled, ls, None)
            for name, ax in (("particle_velocity_over_ustar", axes[1, 0]), ("transport_rate_star", axes[1, 1])):
                series(ax, ds, name, model, bed, filled, ls, None, alpha=CLEAR_ALPHA, errors=False)
                series(ax, ds, name + "_mixed", model, bed, filled, ls, None)
            series(axes[1, 2], ds, "flow_velocity_ratio_1d", model, bed, filled, ls, None, errors=False)
            series(axes[1, 2], ds, "flow_velocity_ratio_3d", model, bed, filled, ls, None, alpha=CLEAR_ALPHA)
            style = studylib.BED_STYLE[bed]
            for k, ax in enumerate(axes[2, :2]):
                ax.plot(
                    ds["flow_velocity_ratio"].sel(model=model, bed_model=bed).isel(profile_shields=k).values,
                    ds["height_over_d"].values,
                    color=style["color"],
                    ls=ls,
                    lw=1.2,
                    label=label if k == 0 else None,
                )
    for ax in (axes[0, 0], axes[1, 0]):
        fernandez_luque_van_beek(ax, ds)
    fit_range(axes[1, 0], ds)
    tau = ds["shields"].values
    axes[1, 1].plot(tau, ds["wong_parker"].values, color="k", lw=1.2, label="Wong & Parker (2006)")
    axes[1, 1].set_yscale("log")
    axes[1, 1].set_ylabel(r"transport rate $q_* = q / \sqrt{R g d^3}$")
    dem_rans_band(axes[1, 2], ds, vertical=False)
    axes[1, 2].axhline(1.0, color="0.5", lw=0.8)
    axes[1, 2].set_ylabel(r"$U / U_{clear}$ at 1 d (bold) and 3 d (faint)")
    axes[0, 1].set_ylabel("micro-hop fraction of the hops")
    axes[0, 2].set_ylabel("depositions per bed contact")
    axes[0, 2].set_yscale("symlog", linthresh=1e-3)
    titles = (
        "Grain velocity, clear water",
        "Micro-hops, clear water",
        "Deposition, clear water",
        "Grain velocity, coupled (clear water faint)",
        "Transport rate, coupled (clear water faint)",
        "Coupled flow over clear water",
    )
    for ax, title in zip(axes[:2].ravel(), titles, strict=True):
        ax.set_xlabel(r"Shields number $\tau_*$")
        ax.set_title(title, fontsize=9)
    reference_shields = float(ds["dem_rans_velocity_ratio_lower"].attrs["shields"])
    for ax, profile_shields in zip(axes[2, :2], tau_profiles, strict=True):
        ax.axvline(1.0, color="0.5", lw=0.8)
        ax.set_xlabel(r"$U(y) / U_{clear}(y)$, coupled")
        ax.set_ylabel("height above the bed datum / d")
        ax.set_xlim(0.0, 1.2)
        with_reference = dem_rans_applies(profile_shields, reference_shields)
        if with_reference:
            dem_rans_band(ax, ds, vertical=True)
        ax.set_title(profile_title(ds, profile_shields, with_reference), fontsize=9)
    axes[2, 2].axis("off")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    for ax in (axes[1, 0], axes[1, 1], axes[1, 2], axes[2, 0], axes[2, 1]):
        more, names = ax.get_legend_handles_labels()
        keep = [i for i, n in enumerate(names) if n not in labels]
        handles += [more[i] for i in keep]
        labels += [names[i] for i in keep]
    axes[2, 2].legend(handles, labels, fontsize=6.5, loc="upper left", frameon=False)
    studylib.figure_note(
        fig,
        f"filled, solid: {models[0]}"
        + "".join(f"; open, {LINE_STYLES[m % 4]}: {model}" for m, model in enumerate(models) if m)
        + ". Error bars: seed-to-seed standard error. Coupled: the converged mixed flow of the coupled runs (mean over "
        "seeds); faint: the same quantity in clear water. Fernandez Luque & van Beek fitted their relation at tau* up "
        "to about 0.15 (shaded).",
    )
    fig.tight_layout()
    studylib.save_figure(
        fig,
        snakemake.output.png,
        snakemake.output.pdf,
        snakemake.params.figure["dpi"],
        snakemake.params.figure.get("study"),
    )


if __name__ == "__main__":
    studylib.configure_logging(snakemake)  # noqa: F821 - Snakemake injects `snakemake`
    main(snakemake)  # noqa: F821
