"""Each claim of the paper (workflow/scripts/claims/) alone, on a small dataset built here; the
"not evaluable" path of a check; the claims under each reading (claims.readings) and the readings
matrix (readings_matrix.py)."""

import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

SCRIPTS = Path(__file__).resolve().parents[2] / "workflow" / "scripts"
sys.path.insert(0, str(SCRIPTS))

import aggregate_bed_elevation  # noqa: E402
import readings_matrix  # noqa: E402
from claims import checks, readings  # noqa: E402
from claims.claim1_bed_heights import bed_heights_claim  # noqa: E402
from claims.claim2_sharp_drop import sharp_drop_claim  # noqa: E402
from claims.claim3_irregular_centroid import irregular_centroid_claim  # noqa: E402
from claims.claim4_contact_velocities import contact_velocity_claim  # noqa: E402
from claims.claim5_saltation_length import saltation_length_claim  # noqa: E402
from claims.claim6_saltation_height import saltation_height_claim  # noqa: E402
from claims.claim7_velocity_pdfs import velocity_pdf_claim  # noqa: E402

D = 0.002
BEDS = ["temporarily_set", "regular", "irregular"]
THR = dict(
    min_saltations=10,
    similar_relative=0.1,
    marked_difference_relative=0.2,
    sharp_drop_ratio=0.5,
    trend_rank_correlation=0.7,
    unchanged_relative=0.1,
)
CASES = ["temporarily_set-e0.70-f0.40", "regular-e0.70-f0.40", "irregular-e0.70-f0.40", "irregular-e0.55-f0.40"]


def sweep(shields, **per_bed):
    """A clear-water sweep dataset: each keyword a (bed, tau*) array of means (SE 1 % of them), and its
    collision-free twin at half the value."""
    ds = xr.Dataset(coords=dict(bed_model=BEDS, shields=shields), attrs=dict(grain_diameter=D))
    for name, values in per_bed.items():
        values = np.broadcast_to(np.asarray(values, float), (len(BEDS), len(shields)))
        for suffix, factor in (("", 1.0), ("_collision_free", 0.5)):
            ds[name + suffix] = (("bed_model", "shields"), factor * values)
            ds[name + suffix + "_se"] = (("bed_model", "shields"), 0.01 * factor * np.abs(values))
    return ds


def pdfs(shields, peak, mode):
    """Fig. 13's dataset: peak density and mode per (bed, tau*), the same for both contacts."""
    shape = (len(BEDS), len(shields), 2)
    peak = np.broadcast_to(np.asarray(peak, float)[:, :, None], shape)
    mode = np.broadcast_to(np.asarray(mode, float)[:, :, None], shape)
    return xr.Dataset(
        {
            "peak_density": (("bed_model", "shields", "contact"), peak),
            "mode": (("bed_model", "shields", "contact"), mode),
        }
        | {"mean_speed": (("bed_model", "shields", "contact"), mode)},
        coords=dict(bed_model=BEDS, shields=shields, contact=["impact", "rebound"]),
        attrs=dict(mode_smoothing_bins=1.5),
    )


def bed_heights(deviation_at):
    """Fig. 4-5's dataset with the deviation from N(0, d/3) a function of y / sigma."""
    sigma = D / 3
    y = np.linspace(-3, 3, 25) * sigma
    return xr.Dataset(
        {
            "normal_std": ((), sigma),
            "elevation_std": ((), sigma),
            "deviation_from_normal": ("elevation", deviation_at(y / sigma) / D),
            "deviation_from_normal_se": ("elevation", np.full(y.size, 0.001 / D)),
            "grains_per_bed": ("bed_sample", [100, 100]),
        },
        coords=dict(elevation=y, bed_sample=[1, 2]),
    )


def calibration(centroid, near_bed_ratio, virtual_grain_mean_height=-0.1 * D):
    """Figs. 7-8's shape numbers per calibration case (temporarily set, regular, irregular 0.7, 0.55)."""
    n = len(CASES)
    density = np.tile([0.0, 1.0, 2.0, 1.0], (n, 1)) / D
    return xr.Dataset(
        {
            "existence_density": (("calibration_case", "height"), density),
            "centroid": ("calibration_case", np.asarray(centroid, float) * D),
            "centroid_se": ("calibration_case", np.full(n, 0.01 * D)),
            "near_bed_ratio": ("calibration_case", np.asarray(near_bed_ratio, float)),
            "peak_height": ("calibration_case", np.full(n, 2 * D)),
            "rise_width": ("calibration_case", np.full(n, D)),
            "virtual_grain_mean_height": ("calibration_case", [virtual_grain_mean_height, np.nan, np.nan, np.nan]),
        },
        coords=dict(calibration_case=CASES, height=("height", np.arange(4) * D, {"bin_width": D})),
    )


# --- a check, the verdict ---------------------------------------------------------------------------
def test_a_check_with_a_reason_is_not_evaluable_and_neither_passes_nor_fails():
    entry = checks.check("trend", False, reason="two Shields numbers", rho=float("nan"))
    assert entry["passed"] is None and entry["status"] == "not evaluable"
    assert entry["reason"] == "two Shields numbers" and entry["numbers"] == {"rho": None}


def test_the_verdict_counts_a_check_not_evaluated_as_not_evaluated():
    ok, missing = checks.check("a", True), checks.check("b", None, reason="why")
    assert checks.verdict([ok, ok]) == "reproduced"
    assert checks.verdict([ok, missing]) == "partly reproduced"  # not all of it was shown
    assert checks.verdict([checks.check("c", False), missing]) == "not reproduced"
    assert checks.verdict([missing, missing]) == "not evaluable"
    assert checks.counts([ok, missing, checks.check("c", False)]) == (1, 2, 1)


# --- each claim alone -------------------------------------------------------------------------------
def test_claim_1_is_reproduced_by_heights_a_little_below_the_normal_at_the_peak_and_above_on_the_sides():
    bed = bed_heights(lambda z: np.where(np.abs(z) <= 0.5, -0.05, np.where(np.abs(z) <= 2, 0.03, 0.0)))

    claim = bed_heights_claim(bed, THR, D)

    assert [c["status"] for c in claim["checks"]] == ["pass", "pass", "pass"]
    assert claim["verdict"] == "reproduced"


def test_claim_1_fails_on_the_engine_s_default_bed_which_is_higher_than_the_normal_at_the_peak():
    bed = dict(grain_diameter=D, domain_length_over_d=200.0, repose_angle_deg=30.0, bed_height_std_over_d=1 / 3)
    ds = aggregate_bed_elevation.bed_elevation(bed, dict(beds=10, first_seed=1001, bin_over_d=0.1, range_over_d=1.5))

    claim = bed_heights_claim(ds, THR, D)

    assert claim["checks"][0]["numbers"]["sample_std_over_d"] == pytest.approx(0.27, abs=0.01)
    assert claim["checks"][1]["numbers"]["mean_deviation_times_d"] > 0  # higher at the peak, not lower
    assert claim["verdict"] == "not reproduced"


def test_claim_2_compares_the_near_bed_drop_and_the_centroids_of_the_temporarily_set_and_regular_beds():
    ex = calibration(centroid=[1.8, 2.1, 2.7, 2.2], near_bed_ratio=[0.8, 0.2, 0.2, 0.2])

    claim = sharp_drop_claim(ex, THR, D)

    assert [c["passed"] for c in claim["checks"]] == [True, True, True]
    assert claim["checks"][2]["numbers"]["centroid_difference_over_d"] == pytest.approx(0.3)


def test_claim_2_from_the_virtual_grain_datum_raises_the_temporarily_set_centroid_by_the_grains_depth():
    # the virtual grains sit 0.4 d below the pocket plane: measured from them, the centroid is 2.2 d > 2.1 d
    ex = calibration(
        centroid=[1.8, 2.1, 2.7, 2.2], near_bed_ratio=[0.8, 0.2, 0.2, 0.2], virtual_grain_mean_height=-0.4 * D
    )

    claim = sharp_drop_claim(readings.virtual_grain_datum_view(ex), THR, D)

    assert claim["checks"][2]["passed"] is False
    assert claim["verdict"] == "partly reproduced"


def test_claim_3_wants_the_irregular_centroid_higher_and_the_lowered_e_within_ten_percent():
    ex = calibration(centroid=[1.8, 2.0, 2.6, 2.1], near_bed_ratio=[0.8, 0.2, 0.2, 0.2])

    claim = irregular_centroid_claim(ex, THR, D)

    assert [c["passed"] for c in claim["checks"]] == [True, True]
    assert claim["checks"][1]["numbers"]["relative_centroid_gap_e055"] == pytest.approx(0.05)


def test_claim_4_wants_horizontal_momentum_turned_vertical_at_every_point():
    st = sweep([0.1, 0.2], impact_velocity_u=2.0, rebound_velocity_u=[[1.0], [1.2], [1.4]], impact_velocity_v=-1.0)
    st["rebound_velocity_v"] = st["impact_velocity_u"] * 0 + np.array([[1.5], [1.7], [2.1]])

    claim = contact_velocity_claim(st)

    assert claim["checks"][0]["numbers"]["points_passing"] == 6
    assert claim["verdict"] == "reproduced"


def test_claim_5_fails_where_the_bed_models_differ_by_more_than_the_marked_difference():
    st = sweep([0.1, 0.2], saltation_length=[[8 * D, 10 * D], [10 * D, 10 * D], [12 * D, 10 * D]])

    claim = saltation_length_claim(st, THR, D)

    assert claim["checks"][0]["numbers"]["relative_spread"] == pytest.approx([0.4, 0.0])
    assert claim["verdict"] == "not reproduced"


HEIGHTS_TWO_TAU = [[1.0, 1.2], [1.0, 1.5], [0.8, 1.4]]  # temporarily set, regular, irregular over tau* (in d)


def test_claim_6_with_two_shields_numbers_says_the_trend_is_not_evaluable_instead_of_failing_it():
    st = sweep([0.1, 0.3], saltation_height=np.array(HEIGHTS_TWO_TAU) * D)

    claim = saltation_height_claim(st, THR, D)

    trend = claim["checks"][1]
    assert trend["status"] == "not evaluable" and trend["passed"] is None
    assert "at least 3 Shields numbers" in trend["reason"] and "has 2" in trend["reason"]
    assert trend["numbers"]["spearman_rho"] is None
    assert [c["status"] for c in claim["checks"]] == ["pass", "not evaluable", "pass", "fail"]
    assert claim["verdict"] == "partly reproduced"


def test_claim_6_with_three_shields_numbers_judges_the_trend():
    st = sweep([0.1, 0.2, 0.3], saltation_height=np.array([[1.0, 1.1, 1.2], [1.0, 1.3, 1.5], [0.8, 1.2, 1.4]]) * D)

    trend = saltation_height_claim(st, THR, D)["checks"][1]

    assert trend["status"] == "pass" and trend["numbers"]["spearman_rho"] == pytest.approx(1.0)


def test_claim_7_with_two_shields_numbers_never_fails_a_trend_on_nan():
    shields = [0.1, 0.3]
    peak = [[1.0, 1.0], [3.0, 2.0], [3.0, 2.0]]
    mode = [[0.3, 0.3], [0.1, 0.2], [0.1, 0.2]]

    claim = velocity_pdf_claim(pdfs(shields, peak, mode), THR)

    statuses = [c["status"] for c in claim["checks"]]
    assert statuses == ["not evaluable"] * 4 + ["pass", "pass"]  # the unchanged bed needs no trend
    assert all(c["passed"] is None for c in claim["checks"][:4])
    assert claim["verdict"] == "partly reproduced"


# --- the readings -----------------------------------------------------------------------------------
def study(shields=(0.1, 0.2, 0.3)):
    shields = list(shields)
    h = np.array([[1.0, 1.1, 1.2], [1.0, 1.3, 1.5], [0.8, 1.2, 1.4]])[:, : len(shields)] * D
    st = sweep(
        shields,
        saltation_length=10 * D,
        saltation_height=h,
        impact_velocity_u=2.0,
        rebound_velocity_u=1.0,
        impact_velocity_v=-1.0,
        rebound_velocity_v=1.5,
    )
    mx = xr.Dataset(coords=dict(bed_model=BEDS, shields=shields))
    for name in ("saltation_length", "saltation_height"):
        mx[f"ratio_{name}"] = (("bed_model", "shields"), np.full((3, len(shields)), 0.6))
        mx[f"{name}_corrected"] = 0.6 * st[name]
        mx[f"{name}_corrected_se"] = 0.6 * st[name + "_se"]
    peak = np.array([[1.0, 1.0, 1.0], [3.0, 2.0, 1.0], [3.0, 2.0, 1.0]])[:, : len(shields)]
    pdf = pdfs(shields, peak, 0.4 - 0.1 * peak)
    ex = calibration(centroid=[1.8, 2.1, 2.7, 2.2], near_bed_ratio=[0.8, 0.2, 0.2, 0.2])
    bed = bed_heights(lambda z: np.where(np.abs(z) <= 0.5, -0.05, np.where(np.abs(z) <= 2, 0.03, 0.0)))
    return bed, ex, st, pdf, mx


def test_the_hop_reading_judges_figs_10_11_on_the_collision_free_means_corrected_the_same_way():
    bed, ex, st, pdf, mx = study()

    every = readings.judge(bed, ex, st, pdf, mx, THR, D)
    free = readings.judge(bed, ex, st, pdf, mx, THR, D, {"hop": "collision_free"})
    clear = readings.judge(bed, ex, st, pdf, mx, THR, D, {"fig10_11": "clear_water"})

    key = "length_over_d_regular"
    assert every[4]["checks"][0]["numbers"][key] == pytest.approx([6.0] * 3)  # 10 d x R_L = 0.6
    assert free[4]["checks"][0]["numbers"][key] == pytest.approx([3.0] * 3)  # collision-free 5 d x 0.6
    assert clear[4]["checks"][0]["numbers"][key] == pytest.approx([10.0] * 3)


def test_an_unknown_reading_is_refused_naming_it_and_its_values():
    with pytest.raises(ValueError, match=r"readings\.hop: 'camera' is not one of bed_contact, collision_free"):
        readings.validate_readings({"hop": "camera"})
    with pytest.raises(ValueError, match=r"readings\.datum: not a reading"):
        readings.validate_readings({"datum": "x"})


def test_the_matrix_has_the_configured_row_then_one_row_per_reading_one_switch_away():
    bed, ex, st, pdf, mx = study()
    other_bed = bed_heights(lambda z: np.where(np.abs(z) <= 0.5, 0.2, -0.05))
    beds = {("absolute_redrawn", "centre"): bed, ("uniform_increment", "centre"): other_bed}

    rows = readings.matrix(beds, ex, st, pdf, mx, THR, D)

    assert [(r["switch"], r["value"]) for r in rows[1:]] == [
        ("temporarily_set_datum", "virtual_grain_mean"),
        ("hop", "collision_free"),
        ("fig10_11", "clear_water"),
        ("bed_height_reading, bed_elevation.measure", "uniform_increment, centre"),
    ]
    assert sorted(rows[0]["claims"]) == [1, 2, 3, 4, 5, 6, 7]
    assert sorted(rows[2]["claims"]) == [4, 5, 6, 7]  # the hop bears on claims 4-7 only
    assert rows[0]["claims"][1]["verdict"] == "reproduced"
    assert rows[4]["claims"][1]["verdict"] == "not reproduced"


def test_the_matrix_dataset_codes_each_verdict_and_marks_the_claims_a_reading_does_not_bear_on():
    bed, ex, st, pdf, mx = study(shields=(0.1, 0.3))  # two Shields numbers: some trends not evaluable
    rows = readings.matrix({("absolute_redrawn", "centre"): bed}, ex, st, pdf, mx, THR, D)

    ds = readings_matrix.matrix_dataset(rows)
    markdown = readings_matrix.render_markdown(rows)

    attrs = ds["claim_verdict"].attrs
    codes = dict(zip(attrs["flag_meanings"].split(), attrs["flag_values"], strict=True))
    assert int(ds["claim_verdict"].sel(reading=1, claim=2)) == codes["reproduced"]
    assert int(ds["claim_verdict"].sel(reading=1, claim=1)) == codes["reading_does_not_bear_on_claim"]
    assert int(ds["claim_checks_not_evaluable"].sel(reading=0, claim=7)) == 4
    assert "| configured | reproduced (3/3) |" in markdown
    assert "4 n/e" in markdown


# --- what Fig. 4 histograms -------------------------------------------------------------------------
def test_the_bed_surface_of_a_row_of_touching_grains_runs_from_their_tops_to_their_contacts():
    x, y = np.arange(10.0), np.zeros(10)

    top = aggregate_bed_elevation.bed_surface(x, y, 1.0, 10.0)

    assert top.max() == pytest.approx(0.5)  # the top of a grain
    assert top.min() == pytest.approx(0.0, abs=1e-9)  # where two grains touch
    assert top.size == 10 * aggregate_bed_elevation.SURFACE_SAMPLES_PER_D


def test_the_increments_of_a_bed_close_on_the_period():
    bed = dict(grain_diameter=D, domain_length_over_d=60.0, repose_angle_deg=30.0, bed_height_std_over_d=1 / 3)

    increments = aggregate_bed_elevation.bed_grain_heights(bed, 3, "increment")

    assert increments.sum() == pytest.approx(0.0, abs=1e-12)
    assert np.abs(increments).max() < 0.5 * D  # the repose condition


def test_the_source_of_fig_12_corrects_figs_10_11_with_each_closure_s_ratio_at_its_shields_numbers():
    bed, ex, st, pdf, mx = study()
    paper = mx.sel(shields=[0.1, 0.3]).copy()
    paper["ratio_saltation_length"] = paper["ratio_saltation_length"] * 0 + 0.3  # the paper's count slows more
    paper["saltation_length_corrected"] = 0.3 * st["saltation_length"].sel(shields=[0.1, 0.3])  # as aggregated

    rows = readings.closure_rows(
        {"owen_bagnold": mx, "fixed_mpm": paper}, bed, ex, st, pdf, THR, D, None, "owen_bagnold"
    )

    assert [r["value"] for r in rows] == ["owen_bagnold (configured)", "fixed_mpm"]
    assert all(sorted(r["claims"]) == [5, 6] for r in rows)
    claim5 = readings.judge(bed, ex, st.sel(shields=[0.1, 0.3]), pdf, paper, THR, D)[4]
    assert claim5["checks"][0]["numbers"]["length_over_d_regular"] == pytest.approx([3.0, 3.0])  # 10 d x 0.3


def test_the_low_shields_table_counts_the_flagged_runs_of_each_point():
    from claims.context import low_shields_regime

    st = sweep(
        [0.06, 0.5],
        saltations_total=1000,
        micro_hop_fraction=0.5,
        deposition_per_contact=0.01,
    )
    st["converged_per_seed"] = (("bed_model", "shields", "seed"), np.ones((3, 2, 2)))
    st["flagged_runs_mostly_micro_hops"] = (("bed_model", "shields"), [[2, 0], [1, 0], [0, 0]])

    low = low_shields_regime(st)

    assert list(low["temporarily_set"]["flagged_mostly_micro_hops"]) == [2, 0]
    assert "flagged_unconverged" not in low["regular"]  # a dataset without the count says nothing of it


def test_a_rank_correlation_over_two_shields_numbers_is_printed_as_not_evaluable():
    from claims.report import flagged_text, rho_text

    assert rho_text(float("nan")) == "not evaluable (fewer than three Shields numbers)"
    assert rho_text(0.5) == "+0.50"
    assert flagged_text({"flagged_unconverged": np.array([0, 2])}, np.array([0.08, 0.15])) == (
        "; flagged runs (last iteration): unconverged: 2 at 0.15"
    )


def test_claim_7_s_unchanged_checks_carry_only_the_ranges_they_are_judged_on():
    # the 2 mm flume of issue 31: two Shields numbers, the temporarily-set bed changes (FAIL)
    shields = [0.08, 0.15]
    peak = [[1.0, 2.0], [3.0, 2.0], [3.0, 2.0]]
    mode = [[0.3, 0.5], [0.1, 0.2], [0.1, 0.2]]

    claim = velocity_pdf_claim(pdfs(shields, peak, mode), THR)

    unchanged = [c for c in claim["checks"] if c["check"].startswith("temporarily set")]
    assert [c["status"] for c in unchanged] == ["fail", "fail"]
    for c in unchanged:
        assert sorted(c["numbers"]) == [
            "irregular_relative_range_mode",
            "irregular_relative_range_peak",
            "relative_range_mode",
            "relative_range_peak",
        ]


def test_claims_md_prints_no_nan_under_a_check_that_could_not_be_evaluated():
    from claims.report import shown_numbers

    shields = [0.08, 0.15]
    peak = [[1.0, 2.0], [3.0, 2.0], [3.0, 2.0]]
    mode = [[0.3, 0.5], [0.1, 0.2], [0.1, 0.2]]
    trend = velocity_pdf_claim(pdfs(shields, peak, mode), THR)["checks"][0]

    shown = shown_numbers(trend)

    assert trend["status"] == "not evaluable" and trend["numbers"]["rho_peak"] is None
    assert sorted(shown) == ["mode_m_per_s", "peak_density"]  # the rhos over two points are NaN: not printed
