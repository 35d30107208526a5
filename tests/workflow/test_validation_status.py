"""Ratios to a relation near its threshold are marked not evaluable (aggregate_validation.py): the status
flag of Wong & Parker's q* per Shields number, and the report page that shows the ratios with it."""

import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

SCRIPTS = Path(__file__).resolve().parents[2] / "workflow" / "scripts"
sys.path.insert(0, str(SCRIPTS))

import aggregate_validation  # noqa: E402
import report_pages  # noqa: E402

from saltation.physics.transport_rate import WONG_PARKER_CRITICAL_SHIELDS  # noqa: E402

STATUS = "transport_rate_over_wong_parker_status"


def test_the_margin_is_where_the_threshold_s_uncertainty_moves_their_q_star_by_half():
    # q* = a x^1.5 with x = tau* - tau*c: a shift delta of tau*c moves q* by a relative 1.5 delta / x
    margin = aggregate_validation.WONG_PARKER_MARGIN
    relative_change = 1.5 * aggregate_validation.WONG_PARKER_THRESHOLD_UNCERTAINTY / margin

    assert relative_change == pytest.approx(aggregate_validation.WONG_PARKER_MAX_RELATIVE_CHANGE)


def test_a_shields_number_near_or_below_wong_and_parker_s_threshold_is_not_evaluable():
    margin = aggregate_validation.WONG_PARKER_MARGIN
    shields = [
        WONG_PARKER_CRITICAL_SHIELDS - 0.01,
        WONG_PARKER_CRITICAL_SHIELDS,
        0.05,  # the flume of issue 31: q* ratios of 27-37
        WONG_PARKER_CRITICAL_SHIELDS + 0.5 * margin,
        WONG_PARKER_CRITICAL_SHIELDS + margin,
        0.5,
    ]

    status = aggregate_validation.wong_parker_status(shields)

    meanings = [aggregate_validation.WONG_PARKER_STATUS[s] for s in status]
    assert meanings == [
        "below_threshold",
        "below_threshold",
        "near_threshold",
        "near_threshold",
        "evaluable",
        "evaluable",
    ]


def validation_like(shields):
    """The validation dataset's parts the page reads: a ratio to Wong & Parker with its status flag."""
    ds = xr.Dataset(coords=dict(model=["paper"], bed_model=["regular", "irregular"], shields=shields))
    status = aggregate_validation.wong_parker_status(shields)
    ds[STATUS] = (
        "shields",
        status,
        {
            "flag_values": np.arange(len(aggregate_validation.WONG_PARKER_STATUS), dtype=np.int8),
            "flag_meanings": " ".join(aggregate_validation.WONG_PARKER_STATUS),
            "long_name": "whether a ratio is evaluable",
        },
    )
    ds["transport_rate_over_wong_parker_mixed"] = (
        ("model", "bed_model", "shields"),
        np.full((1, 2, len(shields)), 30.0),
        {"units": "1", "ancillary_variables": STATUS},
    )
    ds["fernandez_luque_van_beek"] = ("shields", np.ones(len(shields)))
    ds["wong_parker"] = ("shields", np.ones(len(shields)))
    return ds


def test_the_report_page_strikes_through_a_ratio_its_flag_marks_not_evaluable(tmp_path):
    path = tmp_path / "validation.nc"
    validation_like([0.05, 0.3]).to_netcdf(path)

    html = report_pages.validation_page(path)

    assert html.count("<td><s>30</s> <i>(not evaluable: near threshold)</i></td>") == 2  # both beds at 0.05
    assert html.count("<td>30</td>") == 2  # both beds at 0.3
    assert "τ* 0.05: 1 (near threshold)" in html
