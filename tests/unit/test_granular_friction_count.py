"""The granular-friction count of Pähtz & Durán (2018): coupling_closure pahtz_duran."""

import math

import pytest
from support import quick_params

from saltation.coupling import run_coupled
from saltation.grain_count_closures import closure_balance
from saltation.grain_count_closures.pahtz_duran import granular_friction_count
from saltation.parameters import RunParameters
from saltation.physics.pickup_rate import (
    GRANULAR_FRICTION_PAHTZ_DURAN_2018,
    threshold_shear_stress,
    transport_load_pahtz_duran_2018,
)


def test_the_transport_load_is_the_excess_shear_over_the_friction_coefficient():
    # arrange: twice the threshold shear
    tau_t = 0.3
    # act
    load = transport_load_pahtz_duran_2018(2 * tau_t, tau_t, 0.5)
    # assert: (tau - tau_t) / mu_b
    assert load == pytest.approx(tau_t / 0.5, rel=1e-15)


def test_the_transport_load_vanishes_below_the_threshold():
    assert transport_load_pahtz_duran_2018(0.1, 0.3, GRANULAR_FRICTION_PAHTZ_DURAN_2018) == 0.0


def test_a_friction_coefficient_that_is_not_positive_is_refused_by_name():
    with pytest.raises(ValueError, match="granular friction coefficient"):
        transport_load_pahtz_duran_2018(1.0, 0.3, 0.0)
    with pytest.raises(ValueError, match="granular_friction_coefficient"):
        RunParameters(granular_friction_coefficient=-0.1)


def test_the_count_carries_the_load_as_submerged_weight_per_bed_area():
    # arrange
    params = RunParameters(shields=0.3, coupling_closure="pahtz_duran")
    rho = params.fluid_density
    total = rho * params.friction_velocity**2
    tau_t = threshold_shear_stress(
        params.critical_shields, rho, params.submerged_specific_gravity, params.gravity, params.grain_diameter
    )
    # act
    n = granular_friction_count(params, total, tau_t)
    # assert: N grains' submerged weight over the bed area is (tau - tau_t) / mu_b
    volume = params.shape_factor_3d * params.grain_diameter**3
    weight = params.submerged_specific_gravity * rho * params.gravity * volume
    area = params.domain_length * params.slice_width
    assert n * weight / area == pytest.approx((total - tau_t) / params.granular_friction_coefficient, rel=1e-12)
    # a Shields number of the excess over the threshold in units of mu_b: (tau* - tau*c) / mu_b
    unit = rho * params.submerged_specific_gravity * params.gravity * params.grain_diameter
    shields_load = n * weight / area / unit
    assert shields_load == pytest.approx(
        (params.shields - params.critical_shields) / params.granular_friction_coefficient, rel=1e-9
    )


def test_a_coupled_run_under_the_granular_friction_count_ends_at_its_count():
    # arrange: a small coupled run
    params = quick_params(
        shields=0.3,
        mixed_flow=True,
        group_max_time=2.0,
        group_target_saltations=400,
        coupling_max_iterations=8,
        coupling_closure="pahtz_duran",
    )
    # act
    coupled = run_coupled(params)
    # assert: the last run's count is the closure's, within the balance tolerance (or to a grain)
    solution = coupled.solution
    tau_t = threshold_shear_stress(
        params.critical_shields,
        params.fluid_density,
        params.submerged_specific_gravity,
        params.gravity,
        params.grain_diameter,
    )
    wanted = granular_friction_count(params, solution.total_shear_at_bed, tau_t)
    balance = closure_balance(params, coupled.simulation.group, solution)
    assert balance["ratio"] == pytest.approx(wanted / coupled.simulation.n_grains, rel=1e-9)
    assert abs(math.log(wanted / coupled.simulation.n_grains)) < max(
        params.coupling_balance_tolerance, 1.0 / coupled.simulation.n_grains
    )


def test_the_parameters_default_is_the_papers_friction_coefficient():
    assert RunParameters().granular_friction_coefficient == GRANULAR_FRICTION_PAHTZ_DURAN_2018
