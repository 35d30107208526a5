"""The grain velocity over u* against the Shields number with Fernandez Luque & van Beek's relation,
and beside it the transport rate over Meyer-Peter & Mueller: clear water (filled) and mixed flow
(open), three bed models."""

import xarray as xr

import studylib
from sweep_plot import errorbar_series


def main(snakemake):
    plt = studylib.setup_matplotlib()
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    # one legend for both panels, beside them: in a panel it covered the data of that panel
    fig, (left, right) = plt.subplots(1, 2, figsize=(10.0, 3.8), layout="constrained")
    tau = ds["shields"].values
    for k, bed in enumerate(ds["bed_model"].values):
        for flow, filled, ls in (("clear_water", True, "-"), ("mixed_flow", False, "--")):
            label = f"{studylib.BED_LABELS[bed]}, {flow.replace('_', ' ')}"
            errorbar_series(left, ds, "particle_velocity_over_ustar", 1.0, bed, filled, label, 0.01 * (k - 1), flow, ls)
            errorbar_series(right, ds, "transport_rate_over_mpm", 1.0, bed, filled, None, 0.01 * (k - 1), flow, ls)
    left.plot(tau, ds["fernandez_luque_van_beek"].values, color="k", lw=1.2, label="Fernandez Luque & van Beek (1976)")
    left.fill_between(
        tau,
        0.75 * ds["fernandez_luque_van_beek"].values,
        1.25 * ds["fernandez_luque_van_beek"].values,
        color="0.85",
        lw=0,
        label="±25 %",
    )
    right.axhline(1.0, color="k", lw=1.0, label="Meyer-Peter & Mueller")
    left.set_xlabel(r"Shields number $\tau_*$")
    right.set_xlabel(r"Shields number $\tau_*$")
    left.set_ylabel(r"mean grain velocity $\bar u_p / u_*$")
    right.set_ylabel(r"transport rate $q / q_{MPM}$")
    left.set_title("Grain velocity", fontsize=9)
    right.set_title("Transport rate", fontsize=9)
    handles, labels = left.get_legend_handles_labels()
    more, names = right.get_legend_handles_labels()
    fig.legend(handles + more, labels + names, loc="outside right center", fontsize=7)
    closure = ds.attrs.get("coupling_closure", "")
    studylib.figure_note(
        fig,
        "filled, solid: clear water with the Meyer-Peter & Mueller grain count; open, dashed: the converged mixed "
        f"flow with the grain-count closure {closure}. Error bars: seed-to-seed standard error. Fernandez Luque & "
        "van Beek fitted their relation at tau* up to about 0.1.",
    )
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
