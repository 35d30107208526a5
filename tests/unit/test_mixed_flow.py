"""Mixed flow (docs/model.md §15): the particle-free limit, the momentum balance, the coupling iteration."""

import math

import numpy as np
import pytest
import xarray as xr
from support import quick_params

from saltation import run_simulation
from saltation.coupling import run_coupled
from saltation.flow.fluid_closures.prandtl_wall import solve_mixed_flow
from saltation.flow.mixed_flow import drag_above
from saltation.flow.profile import clear_water_profile
from saltation.output.netcdf import write_netcdf
from saltation.parameters import RunParameters
from saltation.physics.pickup_rate import threshold_shear_stress
from saltation.simulation import simulate

EDGES = np.arange(241) * 0.05 * 0.005  # the existence-density bins, 0 to 12 d


@pytest.mark.parametrize("shields", [0.06, 0.23, 0.5])
def test_without_particles_the_solver_returns_the_log_law(shields):
    params = RunParameters(shields=shields)
    solution = solve_mixed_flow(params, EDGES, np.zeros(240))
    clear = clear_water_profile(params)
    assert np.max(np.abs(solution.profile.velocity - clear.velocity)) < 1e-12 * params.friction_velocity + 1e-12
    assert solution.fluid_share_at_bed == pytest.approx(1.0)


def test_drag_above_integrates_a_piecewise_constant_density_exactly():
    edges = np.array([0.0, 1.0, 2.0, 4.0])
    density = np.array([3.0, 1.0, 0.5])
    assert drag_above(np.array([-1.0, 0.0, 0.5, 2.0, 3.0, 5.0]), edges, density) == pytest.approx(
        [5.0, 5.0, 3.5, 1.0, 0.5, 0.0]
    )


def test_momentum_balance_closes_and_the_grains_slow_the_flow_near_the_bed():
    # arrange: a drag layer of 30 N/m³ between 0.5 d and 3 d
    params = RunParameters(shields=0.23)
    d = params.grain_diameter
    drag = np.where((EDGES[:-1] >= 0.5 * d) & (EDGES[:-1] < 3 * d), 30.0, 0.0)
    # act
    solution = solve_mixed_flow(params, EDGES, drag)
    # assert: fluid shear at the bed + integrated drag = total shear, to round-off
    layer = 30.0 * 2.5 * d
    assert solution.particle_shear_at_bed == pytest.approx(layer, rel=1e-12)
    y = solution.profile.y
    fluid_at_bed = np.interp(solution.bed_height, y, solution.fluid_shear)  # from the τ_f(y) profile
    assert fluid_at_bed + layer == pytest.approx(solution.total_shear_at_bed, rel=1e-9)
    assert solution.fluid_shear_at_bed == pytest.approx(fluid_at_bed, rel=1e-9)
    # the total is ρ g I_e (h − y_bed) = ρ u*² (1 − y_bed / h)
    assert solution.total_shear_at_bed == pytest.approx(
        params.fluid_density * params.friction_velocity**2 * (1 - solution.bed_height / params.flow_depth), rel=1e-12
    )
    # the stress profile is the integral of the balance dτ/dy = −ρ g I_e + F_p
    slope = np.gradient(solution.fluid_shear, y)
    expected = -params.fluid_density * params.gravity * params.energy_slope + solution.particle_drag
    interior = (
        (np.abs(y - 0.5 * d) > 2 * (y[1] - y[0]))
        & (np.abs(y - 3 * d) > 2 * (y[1] - y[0]))
        & (y < params.flow_depth * 0.99)
    )
    assert np.allclose(slope[interior], expected[interior], rtol=1e-6, atol=1e-6)
    clear = clear_water_profile(params)
    assert np.all(solution.profile.velocity <= clear.velocity + 1e-12)
    assert solution.profile.velocity[np.searchsorted(y, 2 * d)] < clear.velocity[np.searchsorted(y, 2 * d)]


@pytest.fixture(scope="module")
def coupled_run(tmp_path_factory):
    params = quick_params(
        shields=0.3,
        mixed_flow=True,
        group_max_time=2.0,
        coupling_max_iterations=12,
        coupling_tolerance=0.05,
        coupling_closure="fixed_mpm",
    )
    path = tmp_path_factory.mktemp("coupled") / "coupled.nc"
    write_netcdf(run_simulation(params), path)
    return xr.open_dataset(path)


def test_the_coupling_iteration_converges_on_a_small_case(coupled_run):
    ds = coupled_run
    change = ds.coupling_change.values
    assert int(ds.coupling_converged) == 1
    assert change[-1] < 0.05
    assert change[-1] < change[0]
    assert 0 < float(ds.fluid_bed_shear_fraction) < 1


def test_the_coupled_file_has_every_field(coupled_run):
    ds = coupled_run
    for name in (
        "flow_velocity",
        "clear_water_flow_velocity",
        "mixed_flow_solution_velocity",
        "fluid_shear_stress",
        "particle_drag_on_flow_grid",
        "particle_drag_density",
        "fluid_bed_shear_fraction",
        "coupling_change",
        "coupling_mean_length",
        "hop_length",
        "existence_density",
    ):
        assert name in ds.variables, name
    assert ds.attrs["flow_profile"] == "mixed_flow"
    # the grains slow the flow where they move
    low = ds.flow_height < 3 * 0.005
    assert float((ds.flow_velocity - ds.clear_water_flow_velocity).where(low).min()) < 0


def test_the_spread_drag_profile_of_a_run_integrates_to_the_grains_total_drag():
    # arrange: a short clear-water run; its kernel sums each grain's drag once per step (the total)
    params = quick_params(shields=0.3)
    result = simulate(params)
    bed_area = params.domain_length * params.slice_width
    # act: the per-grain drag binned by height and spread over each grain's height
    edges, at_centres, spread = result.group.drag_profile(params)
    # assert: both profiles hold all of the grains' drag per unit bed area, to round-off
    total = result.group.statistics.grain_shear(params.fluid_density, bed_area)
    assert np.sum(spread * np.diff(edges)) == pytest.approx(total, rel=1e-9)
    assert np.sum(at_centres * np.diff(edges)) == pytest.approx(total, rel=1e-9)


@pytest.fixture(scope="module")
def owen_bagnold_run():
    params = quick_params(
        shields=0.3,
        mixed_flow=True,
        group_max_time=4.0,
        group_target_saltations=1000,
        coupling_max_iterations=20,
        coupling_closure="owen_bagnold",
        coupling_balance_tolerance=0.1,
    )
    return params, run_coupled(params)


def test_the_owen_bagnold_closure_balances_on_a_small_case(owen_bagnold_run):
    # arrange / act: a coupled run whose grain count the closure sets
    params, coupled = owen_bagnold_run
    last = coupled.history[-1]
    solution = coupled.solution
    threshold = threshold_shear_stress(
        params.critical_shields,
        params.fluid_density,
        params.submerged_specific_gravity,
        params.gravity,
        params.grain_diameter,
    )
    # assert: converged, and the fluid shear at the bed is its threshold within the closure's tolerance
    assert coupled.converged
    assert abs(math.log(last["balance_ratio"])) < params.coupling_balance_tolerance
    wanted = solution.total_shear_at_bed - threshold
    assert solution.particle_shear_at_bed == pytest.approx(wanted, rel=1.5 * params.coupling_balance_tolerance)
    # the budget: the grains carry less than the flow has, and the fluid shear is nowhere negative
    assert 0 < last["grain_shear_fraction"] < 1
    assert last["min_fluid_shear"] >= 0
    assert np.all(solution.fluid_shear >= -1e-9 * solution.total_shear_at_bed)


def test_the_fluid_and_grain_shear_of_a_coupled_run_add_up_to_the_total(owen_bagnold_run):
    params, coupled = owen_bagnold_run
    solution = coupled.solution
    assert solution.fluid_shear_at_bed + solution.particle_shear_at_bed == pytest.approx(
        solution.total_shear_at_bed, rel=1e-9
    )
