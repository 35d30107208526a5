"""Claim 7 (Fig. 13): the vertical contact-velocity PDFs of the irregular and regular beds lower their
peak and move to larger speeds as tau* grows; the temporarily-set bed's hardly change."""

from .checks import bed_models, check, claim, rel_range, rho, trend_reason
from .views import CONTACTS


def velocity_pdf_claim(pdf, thr):
    """`pdf`: the contact-velocity PDFs of the clear-water flow (no flow dimension). Each check carries
    the numbers it is judged on (and, for the temporarily-set bed, the irregular bed's to compare), no
    other: a rank correlation beside a check of ranges reads as if it were used."""
    beds, tau = bed_models(pdf), pdf["shields"].values
    checks = []
    trend = {}
    for bed in beds:
        for contact in CONTACTS:
            s = pdf.sel(bed_model=bed, contact=contact)
            trend[(bed, contact)] = dict(
                peak=s["peak_density"].values,
                mode=s["mode"].values,
                rho_peak=rho(tau, s["peak_density"].values),
                rho_mode=rho(tau, s["mode"].values),
            )
    for bed in ("irregular", "regular"):
        for contact in CONTACTS:
            t = trend[(bed, contact)]
            checks.append(
                check(
                    f"{bed}, {contact}: peak lowers (rho <= -{thr['trend_rank_correlation']}) and moves to "
                    f"larger speeds (rho of the mode >= {thr['trend_rank_correlation']}) as tau* grows",
                    t["rho_peak"] <= -thr["trend_rank_correlation"] and t["rho_mode"] >= thr["trend_rank_correlation"],
                    reason=trend_reason(tau, t["peak"], t["mode"]),
                    rho_peak=t["rho_peak"],
                    rho_mode=t["rho_mode"],
                    peak_density=t["peak"],
                    mode_m_per_s=t["mode"],
                )
            )
    for contact in CONTACTS:
        t = trend[("temporarily_set", contact)]
        ti = trend[("irregular", contact)]
        unchanged = thr["unchanged_relative"]
        checks.append(
            check(
                f"temporarily set, {contact}: hardly changes with tau* (relative range of peak and mode <= "
                f"{unchanged:.0%})",
                rel_range(t["peak"]) <= unchanged and rel_range(t["mode"]) <= unchanged,
                reason="a change over tau* needs at least two Shields numbers" if len(tau) < 2 else None,
                relative_range_peak=rel_range(t["peak"]),
                relative_range_mode=rel_range(t["mode"]),
                irregular_relative_range_peak=rel_range(ti["peak"]),
                irregular_relative_range_mode=rel_range(ti["mode"]),
            )
        )
    return claim(
        id=7,
        figures="13",
        statement="PDFs of the vertical velocity before and after contact: for the irregular and regular beds the peak "
        "lowers and moves to larger speeds as tau* grows; the temporarily-set bed hardly changes with tau*.",
        checks=checks,
        note=(
            "Speeds in m/s (not scaled by u*); peak and mode of the contact-pooled PDF smoothed with a Gaussian of "
            f"{float(pdf.attrs['mode_smoothing_bins']):g} bins; trends over all Shields numbers "
            + ", ".join(f"{t:g}" for t in tau)
            + "."
        ),
    )
