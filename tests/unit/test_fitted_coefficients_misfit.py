"""The coefficients file a study reads (workflow/scripts/fitted_coefficients.py) flags a fit whose chi^2
test rejected it (fit.json's goodness_of_fit), as it flags a coefficient on its bound."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[2] / "workflow" / "scripts"))
import fitted_coefficients  # noqa: E402


def fit_json(misfit: bool) -> dict:
    coefficient = dict(value=0.6, standard_error=0.01, half_width_95=0.02, bounds=[0.1, 0.85], on_bound="")
    return dict(
        bed_model="regular",
        coefficients={name: dict(coefficient, identified=True) for name in fitted_coefficients.COEFFICIENTS},
        calibrated=not misfit,
        mean_squared_residual=8.26 if misfit else 0.5,
        seeds=[1],
        provenance=dict(engine_source_hash="abc"),
        goodness_of_fit=dict(
            chi2=74.3,
            degrees_of_freedom=7,
            p_value=2e-13,
            misfit=misfit,
            worst_target=dict(quantity="mean_length", shields=0.06, height_over_d=None, residual=-6.7),
        ),
    )


def test_a_fit_rejected_by_its_chi2_test_is_flagged_with_its_worst_target(tmp_path):
    target = tmp_path / "targets.csv"
    target.write_text("quantity,shields,value,uncertainty\n")
    inputs = fitted_coefficients.fit_inputs("fit-regular", "regular", {}, [1], 4, [str(target)], [], "abc")
    rejected, accepted = (
        fitted_coefficients.coefficients_document([(fit_json(misfit), inputs)], "test")["beds"]["regular"]
        for misfit in (True, False)
    )
    assert rejected["flags"] == [
        "regular bed: no (e, f) fits its targets (chi^2 = 74.3 on 7 degrees of freedom, p = 2e-13); the worst, "
        "mean_length at tau* 0.06, is missed by -6.7 sigma"
    ]
    assert rejected["calibrated"] is False
    assert accepted["flags"] == [] and accepted["calibrated"] is True
