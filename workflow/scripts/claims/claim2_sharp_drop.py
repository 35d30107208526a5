"""Claim 2 (Fig. 7): the regular bed reproduces the sharp drop of the existence density near the bed,
the temporarily-set bed does not, and its centroid is lower (its datum: docs/model.md §17.4).

The datum of the temporarily-set heights is a reading (``temporarily_set_datum``): the plane whose
pocket level is the collision level (the default), or the mean centre of its virtual grains."""

from .checks import check, claim, significant
from .existence import calibration_case_ids, existence_numbers


def sharp_drop_claim(ex, thr, d):
    ids = calibration_case_ids(ex)
    ts, rg = ex.sel(calibration_case=ids["ts7"]), ex.sel(calibration_case=ids["rg7"])
    r_ts, r_rg = float(ts["near_bed_ratio"]), float(rg["near_bed_ratio"])
    dc = float(rg["centroid"] - ts["centroid"])
    return claim(
        id=2,
        figures="7",
        statement="tau* = 0.23, e = 0.7, f = 0.4: the regular bed reproduces the sharp drop of the existence density "
        "near the bed; the temporarily-set bed does not; the temporarily-set density's centroid is lower.",
        checks=[
            check(
                f"regular bed: sharp drop, density {thr['sharp_drop_ratio']:g} x peak or less just above its lowest "
                "level",
                r_rg < thr["sharp_drop_ratio"],
                **{f"regular_{k}": v for k, v in existence_numbers(ex, ids["rg7"], d).items()},
            ),
            check(
                "temporarily-set bed: no sharp drop (near-bed density at least that fraction of its peak)",
                r_ts >= thr["sharp_drop_ratio"],
                **{f"temporarily_set_{k}": v for k, v in existence_numbers(ex, ids["ts7"], d).items()},
            ),
            check(
                "temporarily-set centroid lower than the regular one by more than 2 combined SE",
                significant(dc, float(rg["centroid_se"]), float(ts["centroid_se"])),
                centroid_difference_over_d=dc / d,
                **virtual_datum_numbers(ts, rg, d),
            ),
        ],
        note=(
            "'Sharp drop' is read as: below an elevated peak the density falls to a small fraction of the peak at "
            "the lowest heights the grains reach (near_bed_ratio = mean density in the band just above the 1 % "
            "height quantile over the peak density). The experimental profile of the paper is not available, so "
            "only the shapes are compared. The datum: heights are measured from the plane whose pocket level is the "
            "collision level y_c (the regular bed's grain-centre plane). The temporarily-set bed's virtual grains "
            "sit lower on average (virtual_grain_mean_height); measured from their mean centre instead, its "
            "centroid would be higher by that much (centroid_over_d_from_virtual_grain_datum)."
        ),
    )


def virtual_datum_numbers(ts, rg, d):
    """Claim 2 with the temporarily-set heights measured from the mean virtual-grain centre."""
    datum = float(ts["virtual_grain_mean_height"])
    shifted = float(ts["centroid"]) - datum
    return dict(
        virtual_grain_mean_height_over_d=datum / d,
        temporarily_set_centroid_over_d_from_virtual_grain_datum=shifted / d,
        still_lower_than_regular_from_that_datum=bool(shifted < float(rg["centroid"])),
    )
