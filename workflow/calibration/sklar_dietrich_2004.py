"""Writes the Sklar & Dietrich (2004) target files of this folder from their published relations
(saltation.calibration.sklar_dietrich_targets); tests/unit/test_calibration.py checks that the files
are what this script writes. Run from the repository root:

    python workflow/calibration/sklar_dietrich_2004.py
"""

from pathlib import Path

from saltation.calibration import (
    SKLAR_DIETRICH_CRITICAL_SHIELDS,
    SKLAR_DIETRICH_SCATTER,
    sklar_dietrich_targets,
    write_targets,
)

HERE = Path(__file__).parent
IN_SAMPLE = [0.06, 0.1, 0.15]  # the fit: tau* <= 0.15
OUT_OF_SAMPLE = [0.2, 0.3, 0.5]  # the check of the fitted model
GRAVEL_FLUME = [0.08, 0.12, 0.2]  # docs/examples/gravel_flume_8mm.yaml's Shields numbers above 0.05

SOURCE = f"""Sklar, L. S. and Dietrich, W. E. (2004), A mechanistic model for river incision into bedrock by saltating
bed load, Water Resour. Res. 40, W06301, doi:10.1029/2003WR002496: their fits to flume data compiled from several
laboratories, with T = tau*/tau*c - 1 and their tau*c = {SKLAR_DIETRICH_CRITICAL_SHIELDS}:
  hop height    H_s / d = 1.44 T^0.50                      -> quantity mean_height [d]
  hop velocity  u_s / sqrt(R g d) = 1.56 T^0.56            -> quantity mean_hop_velocity [u*] (divided by sqrt(tau*))
Computed from the relations, not raw data. Uncertainty: {SKLAR_DIETRICH_SCATTER:.0%} of the value, OUR ESTIMATE of
the scatter of the compiled data about the relations (not a statistic they quote, and not recomputed from their data,
which this repository does not hold: replace it by the data's standard deviation). tau*c and the height datum are
taken from our reading of the paper, not re-checked against its text here."""

DATUM = {
    "rise": "Height datum: H_s read as the rise of the grain above its take-off (the engine's hop height; for a grain\n"
    "leaving from rest on the bed the rise of its lowest point, i.e. the bed to the grain's lowest point).",
    "centre_above_bed": "Height datum: H_s read as the height of the grain CENTRE above the top of the bed; the\n"
    "engine's hop height (rise of the centre above take-off) is then H_s - 0.5 d. The other reading, one switch away.",
}

FILES = {
    "sklar_dietrich_2004.csv": (IN_SAMPLE, "rise", "In sample: the fit's targets (tau* <= 0.15)."),
    "sklar_dietrich_2004_centre_datum.csv": (IN_SAMPLE, "centre_above_bed", "In sample, other datum."),
    "sklar_dietrich_2004_out_of_sample.csv": (OUT_OF_SAMPLE, "rise", "Out of sample: the check at tau* 0.2-0.5."),
    # the worked example of a user's gravel flume (docs/study.md, "A user's flume, end to end"): its
    # measured hop heights and velocities would go here; the relations stand in for them
    "sklar_dietrich_2004_gravel_flume.csv": (
        GRAVEL_FLUME,
        "rise",
        "A stand-in for a gravel flume's own measurements at its tau* 0.08, 0.12, 0.2 (docs/examples/).",
    ),
}


def write_all(folder: Path = HERE) -> None:
    for name, (shields, datum, role) in FILES.items():
        write_targets(folder / name, sklar_dietrich_targets(shields, datum), f"{SOURCE}\n{DATUM[datum]}\n{role}")


if __name__ == "__main__":
    write_all()
