"""The momentum-budget figure (beyond the paper's figures): where the moving grains' momentum goes in
the converged mixed flow, each term over rho u*^2, beside the fluid shear at the bed and the line at 1.

The terms are read through the figure's own ``mixed_terms``, so the test sees what the figure draws."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "workflow" / "scripts"))
import fig_momentum_budget  # noqa: E402

# what the figure leaves out of its lines: the collision remainder (the drag of a step's rest that a
# collision at the step's end drops), 1e-4 rho u*^2 at most on the tiny study
UNDRAWN = 1e-3


def test_the_figure_s_terms_close_the_grains_budget_and_with_the_fluid_shear_make_up_rho_ustar2(
    study_dataset, figure_exists, tiny
):
    mixed = study_dataset("mixed_flow_correction")
    sweep = study_dataset("saltation_statistics")
    assert figure_exists("fig_momentum_budget")
    assert mixed["total_shear"].dims == ("shields",)
    assert mixed.sizes["shields"] == len(tiny["sweep"]["shields"])
    for name, *_ in fig_momentum_budget.TERMS:
        if name != "momentum_net_deposition":
            assert mixed[f"{name}_mixed"].dims == ("bed_model", "shields"), name
    # the clear-water sweep's dashed lines are drawn at the mixed flow's Shields numbers
    assert sweep["momentum_drag"].dims == ("flow", "bed_model", "shields")
    assert set(mixed["shields"].values) <= set(sweep["shields"].values)
    for bed in mixed["bed_model"].values:
        terms = fig_momentum_budget.mixed_terms(mixed, bed)
        drawn = {name: terms[name] for name, *_ in fig_momentum_budget.TERMS}
        # what the grains receive (drag, the slope's pull) they lose at the bed, by deposition and as storage
        received = drawn.pop("momentum_drag") + terms["momentum_gravity"]
        np.testing.assert_allclose(received, sum(drawn.values()), rtol=0, atol=UNDRAWN, err_msg=bed)
        # equal grains conserve momentum when they collide: the line at 0
        np.testing.assert_allclose(drawn["momentum_grain_collision_loss"], 0.0, rtol=0, atol=1e-12, err_msg=bed)
        # the converged flow supplies the drag: it and the fluid shear left at the bed share the total
        # shear at the bed, rho g I_e (h - y_bed), a few per cent under the line at 1 (rho u*^2 = rho g I_e h)
        assert np.all((terms["momentum_drag"] > 0) & (terms["momentum_drag"] < 1)), bed
        together = terms["momentum_drag"] + terms["fluid_bed_shear"]
        assert np.all((together > 0.95) & (together <= 1.0 + 1e-9)), (bed, together)
