"""The fluid closures of the mixed flow (flow/fluid_closures/), the volume-averaged balance of the
grain-aware ones (flow/volume_averaged_flow.py) and the solid fraction they need
(analysis/solid_fraction.py), docs/model.md §15."""

import math

import numpy as np
import pytest
import xarray as xr
from support import quick_params

from saltation import run_simulation
from saltation.analysis.solid_fraction import (
    bed_top_layer_centres,
    moving_grain_solid_fraction,
    spheres_solid_fraction_at,
    spheres_solid_fraction_in_slabs,
)
from saltation.beds import build_bed
from saltation.coupling import drag_of
from saltation.flow import volume_averaged_flow as vaf
from saltation.flow.fluid_closures import (
    CLOSURES,
    fluid_closure,
    solve_grain_aware_mixed_flow,
    solve_mixed_flow_of_run,
)
from saltation.flow.fluid_closures.duran_andreotti_claudin import DURAN_RC, duran_andreotti_claudin_mixing_length
from saltation.flow.fluid_closures.li_sawamoto import li_sawamoto_mixing_length
from saltation.flow.fluid_closures.prandtl_wall import solve_mixed_flow
from saltation.output.netcdf import write_netcdf
from saltation.parameters import ParameterError, RunParameters
from saltation.simulation import simulate

D = 0.005
EDGES = np.arange(241) * 0.05 * D  # the existence-density bins, 0 to 12 d
GRAIN_AWARE = ("li_sawamoto", "duran_andreotti_claudin")


# --- the closures' formulae ------------------------------------------------------------------
def test_li_sawamoto_mixing_length_is_prandtls_in_clear_fluid_and_scaled_by_the_free_fraction():
    y = np.linspace(0.0, 3 * D, 31)
    clear = li_sawamoto_mixing_length(y, np.zeros_like(y))
    half = li_sawamoto_mixing_length(y, np.full_like(y, 0.5 * vaf.PHI_MAX))
    dense = li_sawamoto_mixing_length(y, np.full_like(y, 0.9))  # above phi_max: clamped, l = 0
    assert clear == pytest.approx(vaf.KAPPA * y, rel=1e-12)
    assert half == pytest.approx(0.5 * vaf.KAPPA * y, rel=1e-12)
    assert np.all(dense == 0)


def test_duran_mixing_length_grows_as_its_small_l_branch_then_at_kappa():
    # arrange: a uniform U, for which dl/dy = kappa [1 - exp(-a sqrt(l))], a = sqrt(U / (R_c nu)), has the
    # small-l solution l = (kappa a y / 2)^2 and tends to dl/dy = kappa once a sqrt(l) >> 1
    nu, speed = 1e-6, 1e-4
    a = math.sqrt(speed / (DURAN_RC * nu))
    y = np.linspace(0.0, 20.0, 200001)
    # act
    length = duran_andreotti_claudin_mixing_length(y, np.full_like(y, speed), nu)
    # assert
    near = y < 0.02 / (vaf.KAPPA * a**2)  # a sqrt(l) < 0.01
    assert length[near][1:] == pytest.approx((vaf.KAPPA * a * y[near][1:] / 2) ** 2, rel=1e-2)
    assert a * math.sqrt(length[-1]) > 8
    assert np.gradient(length, y)[-10] == pytest.approx(vaf.KAPPA, rel=1e-3)


def test_richardson_zaki_hindrance():
    assert vaf.richardson_zaki_hindrance(0.0) == 1.0
    assert vaf.richardson_zaki_hindrance(0.5) == pytest.approx(2.0**vaf.HINDRANCE_EXPONENT, rel=1e-12)


def test_resting_grain_drag_is_the_engines_drag_law_per_unit_volume():
    # arrange: n grains per unit volume at rest in a flow U, each with drag 1/2 rho C_D (pi d^2/4) U^2
    rho, nu, cd_inf, speed = 1000.0, 1e-6, 0.4, 0.3
    phi_bed = 0.2
    n = phi_bed / (math.pi * D**3 / 6)
    reynolds = speed * D / nu
    per_grain = 0.5 * rho * (cd_inf + 24 / reynolds) * math.pi * D**2 / 4 * speed**2
    # act
    beta = vaf.resting_grain_drag_coefficient(phi_bed, 0.0, speed, D, nu, cd_inf, rho)
    hindered = vaf.resting_grain_drag_coefficient(phi_bed, 0.3, speed, D, nu, cd_inf, rho)
    # assert
    assert beta * speed == pytest.approx(n * per_grain, rel=1e-12)
    assert hindered / beta == pytest.approx(0.7**-vaf.HINDRANCE_EXPONENT, rel=1e-12)


# --- the solid fraction ----------------------------------------------------------------------
def test_a_regular_beds_top_layer_solid_fraction_is_what_its_geometry_implies():
    # arrange: the regular bed, a row of touching spheres at y = 0 in the slab L x B
    params = RunParameters(bed_model="regular", domain_length_over_d=40)
    bed = build_bed(params, np.random.default_rng(0))
    centres = bed_top_layer_centres(bed, params)
    area = params.domain_length * params.slice_width
    y = np.linspace(-D, D, 401)
    # act
    phi = spheres_solid_fraction_at(y, centres, D, area)
    # assert: pi (r^2 - y^2) per sphere's share d x B of the plane, and the row's volume per bed area
    expected = math.pi * np.clip((D / 2) ** 2 - y**2, 0, None) / (D * params.slice_width)
    assert phi == pytest.approx(expected, rel=1e-12, abs=1e-15)
    slabs = spheres_solid_fraction_in_slabs(y, centres, D, area)
    assert np.sum(slabs * np.diff(y)) == pytest.approx(math.pi * D**2 / (6 * params.slice_width), rel=1e-12)


def test_the_temporarily_set_bed_has_the_regular_row_whose_pockets_set_its_collision_level():
    params = RunParameters(bed_model="temporarily_set", domain_length_over_d=40)
    bed = build_bed(params, np.random.default_rng(0))
    centres = bed_top_layer_centres(bed, params)
    assert len(centres) == 40
    assert np.all(centres == 0)
    # the pocket of two touching grains at the datum holds a grain at (sqrt(3)/2) d = y_c to 0.5 %
    assert math.sqrt(3) / 2 * D == pytest.approx(params.collision_level_over_d * D, rel=5e-3)


def test_the_irregular_beds_solid_fraction_integrates_to_its_grains_volume():
    params = RunParameters(bed_model="irregular", domain_length_over_d=60)
    bed = build_bed(params, np.random.default_rng(3))
    centres = bed_top_layer_centres(bed, params)
    area = params.domain_length * params.slice_width
    edges = np.linspace(-2 * D, 2 * D, 81)
    phi = spheres_solid_fraction_in_slabs(edges, centres, D, area)
    assert np.sum(phi * np.diff(edges)) == pytest.approx(len(centres) * math.pi * D**3 / 6 / area, rel=1e-12)


def test_the_moving_grains_solid_fraction_integrates_to_their_volume_per_bed_area():
    # arrange: a short clear-water run's time-averaged occupancy
    params = quick_params(shields=0.3)
    result = simulate(params)
    st = result.group.statistics
    area = params.domain_length * params.slice_width
    # act
    edges, phi = moving_grain_solid_fraction(st.height_edges, st.time_in_bin, st.duration, D, area)
    # assert: the mean number of binned grains times a sphere's volume, per bed area
    binned_grains = st.time_in_bin.sum() / st.duration
    assert np.sum(phi * np.diff(edges)) == pytest.approx(binned_grains * math.pi * D**3 / 6 / area, rel=1e-12)
    assert binned_grains == pytest.approx(st.mean_grains(), rel=0.05)  # almost all grains are in the bins
    assert np.all(phi >= 0)


def test_the_moving_grains_solid_fraction_refuses_an_empty_window():
    with pytest.raises(ValueError, match="duration"):
        moving_grain_solid_fraction(EDGES, np.zeros(240), 0.0, D, 1.0)


# --- the solver ------------------------------------------------------------------------------
def drag_layer(params):
    d = params.grain_diameter
    return np.where((EDGES[:-1] >= 0.5 * d) & (EDGES[:-1] < 3 * d), 30.0, 0.0)


@pytest.mark.parametrize("closure", GRAIN_AWARE)
@pytest.mark.parametrize("shields", [0.06, 0.5])
def test_fluid_and_grain_stress_add_up_to_the_total_at_every_height(closure, shields):
    # arrange: a drag layer of moving grains with their solid fraction, over the regular bed's top layer
    params = RunParameters(shields=shields, fluid_closure=closure)
    phi_moving = np.where(EDGES[:-1] < 2 * D, 0.05, 0.0)
    # act
    solution = solve_grain_aware_mixed_flow(
        params, EDGES, drag_layer(params), EDGES, phi_moving, np.zeros(200), closure
    )
    flow = solution.volume_averaged
    # assert: tau_f + tau_p = rho u*^2 (1 - y/h) within 1 % (the solver's own to round-off), tau_f >= 0
    total = params.fluid_density * params.friction_velocity**2 * (1 - flow.faces / params.flow_depth)
    balance = flow.fluid_shear + flow.grain_drag_above + flow.bed_drag_above
    above = flow.faces >= 0
    scale = params.fluid_density * params.friction_velocity**2
    assert np.max(np.abs(balance - total)[above]) < 0.01 * scale
    assert solution.stress_balance_error < 1e-6
    assert np.all(flow.fluid_shear[above] >= -1e-9 * scale)
    assert np.all(solution.fluid_shear >= -1e-9 * scale)
    # the moving grains' drag above the faces is the layer's, and the bed takes the rest of the shear
    assert flow.grain_drag_above[np.searchsorted(flow.faces, 0.25 * D)] == pytest.approx(30.0 * 2.5 * D, rel=1e-9)
    assert solution.bed_grain_shear > 0
    assert solution.fluid_shear_at_bed + solution.particle_shear_at_bed == pytest.approx(
        solution.total_shear_at_bed, rel=1e-12
    )


@pytest.mark.parametrize("closure", GRAIN_AWARE)
def test_without_grains_and_with_a_bed_of_no_porosity_the_profile_is_a_log_law(closure):
    # arrange: no moving grains, no bed grains (a no-slip wall at the datum)
    params = RunParameters(shields=0.5, fluid_closure=closure)
    nu, ustar = params.kinematic_viscosity, params.friction_velocity
    # act
    solution = solve_grain_aware_mixed_flow(params, EDGES, np.zeros(240), EDGES, np.zeros(240), np.zeros(0), closure)
    flow = solution.volume_averaged
    # assert: in the log layer (30 < y+, y < 0.2 h) U/u* = (1/k) ln(y u*/nu) + B with k = kappa within 3 %,
    # and B that of an undamped mixing length (Li & Sawamoto: none) or of the van Driest-like damping
    # (Duran et al.: the smooth-wall value, about 5)
    y_plus = flow.y * ustar / nu
    log = (y_plus > 30) & (flow.y < 0.2 * params.flow_depth)
    slope, intercept = np.polyfit(np.log(y_plus[log]), flow.velocity[log] / ustar, 1)
    assert 1 / slope == pytest.approx(vaf.KAPPA, rel=0.03)
    if closure == "duran_andreotti_claudin":
        assert 4.0 < intercept < 6.0
    else:
        assert -2.0 < intercept < 0.5
    assert solution.stress_balance_error < 1e-6


def test_the_registry_refuses_an_unknown_closure_and_a_wall_closure_for_the_grain_aware_solver():
    with pytest.raises(ValueError, match="fluid_closure must be one of prandtl_wall, li_sawamoto"):
        fluid_closure("k_epsilon")
    with pytest.raises(ValueError, match="fluid_closure 'prandtl_wall' is not grain-aware"):
        solve_grain_aware_mixed_flow(
            RunParameters(), EDGES, np.zeros(240), EDGES, np.zeros(240), np.zeros(0), "prandtl_wall"
        )


def test_every_choice_of_the_parameter_is_a_closure_module_with_the_one_interface():
    # arrange: the parameter's choices and the registry
    from saltation.parameters import FLUID_CLOSURES

    # act
    modules = [fluid_closure(name) for name in FLUID_CLOSURES]
    # assert: the same names in the same order, each a module of its own named for it, with solve()
    assert tuple(CLOSURES) == FLUID_CLOSURES
    assert [m.__name__.rpartition(".")[2] for m in modules] == list(FLUID_CLOSURES)
    assert all(m.NAME == name and callable(m.solve) for name, m in zip(FLUID_CLOSURES, modules, strict=True))
    assert [name for name, m in CLOSURES.items() if hasattr(m, "mixing_length_law")] == list(GRAIN_AWARE)


@pytest.mark.parametrize("closure", GRAIN_AWARE)
def test_a_grain_aware_mixing_length_law_gives_lengths_at_the_faces_zero_inside_the_dense_bed(closure):
    # arrange: nodes through a dense bed up to 1 d above its top; fluid moving above it only
    y = np.linspace(-0.5 * D, D, 31)
    phi = np.where(y < 0.0, vaf.PHI_MAX, 0.0)
    velocity = np.where(y > 0.0, 0.1, 0.0)
    law = fluid_closure(closure).mixing_length_law
    # act
    faces = law(y, phi, dense_bed_top=0.0, viscosity=1e-6, phi_max=vaf.PHI_MAX, kappa=vaf.KAPPA)(velocity)
    # assert: one length per face, none inside the dense bed, growing above it
    assert faces.shape == (30,)
    assert np.all(faces[y[1:] < 0.0] == 0.0)  # both nodes of the face inside the dense bed
    assert faces[-1] > faces[len(faces) // 2] > 0.0


def test_fluid_closure_is_validated_with_its_choices():
    with pytest.raises(ParameterError, match="fluid_closure.*prandtl_wall, li_sawamoto, duran_andreotti_claudin"):
        RunParameters(fluid_closure="k_epsilon")
    assert RunParameters().fluid_closure == "prandtl_wall"


def test_the_default_closure_of_a_run_is_the_papers_solution():
    # arrange: a short run; the dispatch with the default closure
    params = quick_params(shields=0.3)
    result = simulate(params)
    # act
    dispatched = solve_mixed_flow_of_run(params, result)
    direct = solve_mixed_flow(params, *drag_of(result))
    # assert: bit for bit
    assert np.array_equal(dispatched.profile.velocity, direct.profile.velocity)
    assert np.array_equal(dispatched.fluid_shear, direct.fluid_shear)
    assert dispatched.fluid_closure == "prandtl_wall"


@pytest.mark.parametrize("bed_model", ["temporarily_set", "regular", "irregular"])
def test_a_grain_aware_closure_solves_a_runs_mixed_flow_on_every_bed(bed_model):
    params = quick_params(shields=0.3, bed_model=bed_model, fluid_closure="li_sawamoto")
    result = simulate(params)
    solution = solve_mixed_flow_of_run(params, result)
    scale = params.fluid_density * params.friction_velocity**2
    assert solution.fluid_closure == "li_sawamoto"
    flow = solution.volume_averaged
    assert solution.stress_balance_error < 0.01
    # tau_f >= 0 wherever the grains' measured drag above leaves the fluid something: the irregular bed's
    # clear-water grains ask for more than rho u*^2 (docs/mixed_flow.md), and the flow beneath them reverses
    total = params.fluid_density * params.friction_velocity**2 * (1 - flow.faces / params.flow_depth)
    within_budget = flow.grain_drag_above < total
    assert np.all(flow.fluid_shear[within_budget & (flow.faces > 0)] >= -1e-9 * scale)
    assert solution.solid_fraction_moving.max() > 0
    assert solution.solid_fraction_bed.max() > 0


def test_a_coupled_run_file_records_its_fluid_closure_and_solid_fractions(tmp_path):
    # arrange: two coupling iterations of a small run with the Li & Sawamoto closure
    params = quick_params(shields=0.3, mixed_flow=True, coupling_max_iterations=2, fluid_closure="li_sawamoto")
    path = tmp_path / "coupled.nc"
    # act
    write_netcdf(run_simulation(params), path)
    # assert
    with xr.open_dataset(path) as ds:
        assert ds.attrs["fluid_closure"] == "li_sawamoto"
        assert "Li & Sawamoto" in ds.attrs["coupling"]
        for name in ("solid_fraction_moving", "solid_fraction_bed", "bed_grain_shear", "stress_balance_error"):
            assert ds[name].attrs["units"] and ds[name].attrs["long_name"], name
        assert float(ds.stress_balance_error) < 0.01
        assert float(ds.solid_fraction_bed.max()) > 0


@pytest.mark.parametrize("closure", GRAIN_AWARE)
def test_the_solution_does_not_depend_on_the_grid_or_the_depth_into_the_bed(closure, monkeypatch):
    # arrange: a drag layer over the regular bed's top layer
    params = RunParameters(shields=0.5, fluid_closure=closure)
    drag = np.where((EDGES[:-1] >= 0.5 * D) & (EDGES[:-1] < 3 * D), 200.0, 0.0)
    phi_moving = np.where(EDGES[:-1] < 2 * D, 0.05, 0.0)
    heights = np.array([0.5, 1.0, 2.0]) * D

    def velocity():
        solution = solve_grain_aware_mixed_flow(params, EDGES, drag, EDGES, phi_moving, np.zeros(200), closure)
        return np.interp(heights, solution.profile.y, solution.profile.velocity)

    base = velocity()
    # act: half the spacing everywhere and twice the depth into the bed
    monkeypatch.setattr(vaf, "FINE_SPACING_OVER_D", 0.5 * vaf.FINE_SPACING_OVER_D)
    monkeypatch.setattr(vaf, "COARSE_SPACING_OVER_D", 0.5 * vaf.COARSE_SPACING_OVER_D)
    monkeypatch.setattr(vaf, "DEPTH_INTO_BED_OVER_D", 2 * vaf.DEPTH_INTO_BED_OVER_D)
    refined = velocity()
    # assert: U within 0.5 % at 0.5, 1 and 2 d (measured: 0.02-0.12 %)
    assert refined == pytest.approx(base, rel=5e-3)
