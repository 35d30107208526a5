"""Clear-water log law (docs/model.md §4), its tabulated form, and the Meyer-Peter & Müller grain count (§11)."""

import math

import numpy as np
import pytest

from saltation.flow.profile import FlowProfile, clear_water_profile
from saltation.parameters import RunParameters
from saltation.physics.grain_velocity import grain_velocity_fernandez_luque_van_beek_1976
from saltation.physics.log_law import log_law_velocity
from saltation.physics.transport_rate import (
    grains_per_unit_area,
    meyer_peter_muller,
    number_of_moving_grains,
    wong_parker_2006,
)


def test_friction_velocity_and_depth_follow_from_the_shields_number():
    p = RunParameters(shields=0.23)
    assert p.friction_velocity == pytest.approx(0.134, abs=5e-4)  # docs/model.md §3: 13.4 cm/s
    assert p.flow_depth == pytest.approx(p.friction_velocity**2 / (9.81 * 0.02))


def test_log_law_values_zero_below_the_roughness_origin_and_constant_above_the_depth():
    p = RunParameters()
    ustar, ks, yr, h = p.friction_velocity, p.roughness_height, p.theoretical_bed, p.flow_depth
    y = yr + ks  # 30 (y - y_r) / k_s = 30
    assert log_law_velocity(y, ustar, 0.4, ks, yr, h) == pytest.approx(ustar / 0.4 * math.log(30))
    assert log_law_velocity(yr + ks / 40, ustar, 0.4, ks, yr, h) == 0.0
    assert log_law_velocity(2 * h, ustar, 0.4, ks, yr, h) == pytest.approx(log_law_velocity(h, ustar, 0.4, ks, yr, h))


def test_tabulated_profile_interpolates_the_log_law_closely_where_grains_move():
    p = RunParameters()
    table = clear_water_profile(p)
    y = np.linspace(0.5 * p.grain_diameter, 12 * p.grain_diameter, 1000)
    exact = log_law_velocity(y, p.friction_velocity, p.von_karman, p.roughness_height, p.theoretical_bed, p.flow_depth)
    assert np.max(np.abs(table(y) - exact)) < 1e-4 * p.friction_velocity


def test_flow_profile_must_be_on_a_uniform_grid():
    with pytest.raises(ValueError, match="uniform"):
        FlowProfile(y=np.array([0.0, 1.0, 3.0]), velocity=np.zeros(3), name="bad")


def test_meyer_peter_muller_and_the_number_of_grains():
    assert meyer_peter_muller(0.23, 0.047) == pytest.approx(8 * 0.183**1.5)
    assert meyer_peter_muller(0.04, 0.047) == 0.0
    # q_B = ν_b A3 d³ ū_p  ⇒  ν_b = q* sqrt(R g d³) / (A3 d³ ū_p)
    nu_b = grains_per_unit_area(0.23, 0.047, 1.6, 9.81, 0.005, math.pi / 6, 0.5)
    assert nu_b * (math.pi / 6) * 0.005**3 * 0.5 == pytest.approx(8 * 0.183**1.5 * math.sqrt(1.6 * 9.81 * 0.005**3))
    assert number_of_moving_grains(nu_b, 1.0, 0.005) == round(nu_b * 0.005)
    assert number_of_moving_grains(1e-6, 1.0, 0.005) == 1


def test_wong_and_parker_s_transport_rate_is_3_97_of_the_excess_shields_number_to_the_1_5():
    # q* = 3.97 (tau* - 0.0495)^1.5: at tau* = 0.0495 + 0.25 the excess to the 1.5 is 0.125; nothing below 0.0495
    assert wong_parker_2006(0.2995) == pytest.approx(3.97 * 0.125)
    np.testing.assert_allclose(wong_parker_2006([0.04, 0.0495, 1.0495]), [0.0, 0.0, 3.97])


def test_fernandez_luque_and_van_beek_s_grain_velocity_is_11_5_of_the_excess_friction_velocity():
    # u_p = 11.5 (u* - 0.7 u*c), with u* proportional to sqrt(tau*)
    tau_c = 0.047
    for shields in (0.06, 0.1, 0.5):
        excess = 1.0 - 0.7 * math.sqrt(tau_c) / math.sqrt(shields)
        assert grain_velocity_fernandez_luque_van_beek_1976(shields, tau_c) == pytest.approx(11.5 * excess)
    assert grain_velocity_fernandez_luque_van_beek_1976(tau_c * 0.49, tau_c) == pytest.approx(0.0, abs=1e-12)
