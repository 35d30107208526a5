"""The adaptive integrator (numerics.integrator: adaptive) and the fixed step beside it."""

import importlib.util
import json
import math

import numpy as np
from support import REPO, quick_params

from saltation import simulate
from saltation.impl import layout
from saltation.impl.hermite import hermite_apex
from saltation.impl.step_statistics import spread_along_chord


def load_digest_script():
    spec = importlib.util.spec_from_file_location("fixed_rk4_digest", REPO / "scripts" / "fixed_rk4_digest.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_fixed_step_reproduces_the_engine_of_46f8238_bit_for_bit():
    # arrange: digests made with the engine of 46f8238 (scripts/fixed_rk4_digest.py on that checkout)
    stored = json.loads((REPO / "tests" / "data" / "fixed_rk4_digest_46f8238.json").read_text())
    digest = load_digest_script()
    # act: the same runs with today's engine (integrator fixed_rk4, the default)
    today = {name: digest.digest(overrides) for name, overrides in digest.RUNS.items()}
    # assert: every hop record, statistic and final state the same to the last bit
    assert today == stored


def test_the_hermite_apex_of_a_parabola_is_exact():
    # arrange: a vertical throw at v0 under g: apex v0^2 / (2 g) at v0 / g
    g, v0, duration = 9.81, 0.3, 0.05
    y1, v1 = v0 * duration - 0.5 * g * duration**2, v0 - g * duration
    # act
    apex = hermite_apex(0.0, v0, y1, v1, duration)
    # assert
    assert math.isclose(apex, v0**2 / (2 * g), rel_tol=1e-12)


def test_a_step_across_bins_shares_its_time_and_drag_by_the_height_it_spends_in_each():
    # arrange: a tracker's empty statistics; a step rising from 0.02 d to 0.17 d (bins of 0.05 d)
    from support import tracker_for

    tracker = tracker_for("regular", [[0.0, 0.0, 0.0, 0.0]])
    consts, stats = tracker.consts, tracker.stats
    w = consts.height_bin
    h, drag = 1e-3, 2.0e-9
    # act
    spread_along_chord(0.4 * w, 3.4 * w, 0.1, 0.4, h, drag, stats, consts)
    # assert: 0.6, 1, 1, 0.4 of a bin's height in bins 0..3, time and drag shared alike; the totals whole
    shares = np.array([0.6, 1.0, 1.0, 0.4]) / 3.0
    np.testing.assert_allclose(stats.time_in_bin[:4], shares * h, rtol=1e-12)
    below = round(-consts.drag_bins_origin / w)
    np.testing.assert_allclose(stats.drag_time_in_bin[below : below + 4], shares * drag, rtol=1e-12)
    assert math.isclose(stats.totals[layout.T_TIME], h, rel_tol=1e-15)
    assert math.isclose(stats.u_time_in_bin.sum(), 0.25 * h, rel_tol=1e-12)  # u linear from 0.1 to 0.4
    assert math.isclose(stats.drag_time_in_bin.sum(), drag, rel_tol=1e-12)


def test_the_adaptive_drag_budget_closes_to_round_off():
    # arrange: a short run with the adaptive integrator
    params = quick_params(integrator="adaptive")
    # act
    result = simulate(params)
    # assert: the drag bins hold the whole drag impulse (every grain above the drag bins' origin)
    stats = result.group.tracker.stats
    assert result.group.tracker.integration_steps < result.group.tracker.steps
    assert math.isclose(stats.drag_time_in_bin.sum(), stats.totals[layout.T_DRAG_TIME], rel_tol=1e-10)
    assert stats.totals[layout.T_DRAG_TIME] > 0.0


def test_the_adaptive_step_finds_as_many_grain_collisions_as_the_fixed_step_on_a_dense_case():
    # arrange: 70 grains on 60 d (about three times the Meyer-Peter & Mueller areal density at tau* 0.23)
    def collision_rate(integrator):
        params = quick_params(integrator=integrator, shields=0.23, group_max_time=1.0, group_target_saltations=10**8)
        tracker = simulate(params, n_grains=70).group.tracker
        grain_seconds = tracker.time * tracker.n_grains
        count = tracker.counter("grain_collisions")
        return count, count / grain_seconds, math.sqrt(count) / grain_seconds

    # act
    fixed, rate_fixed, noise_fixed = collision_rate("fixed_rk4")
    adaptive, rate_adaptive, noise_adaptive = collision_rate("adaptive")
    # assert: the collision rates per grain-second agree within three combined Poisson errors
    assert fixed > 300
    assert abs(rate_adaptive - rate_fixed) < 3 * math.hypot(noise_fixed, noise_adaptive)


def test_the_step_with_error_is_the_plain_step_and_its_error_is_third_order():
    # arrange: a grain rising through the flow near the bed, where the drag changes fast
    from support import tracker_for

    from saltation.impl.integrator import rk4_step, rk4_step_with_error

    tracker = tracker_for("regular", [[0.0, 0.0, 0.0, 0.0]])
    flow, consts = tracker.world.flow, tracker.consts
    start = (0.01, 1.5 * consts.diameter, 0.1, 0.3)

    def step(h):
        return rk4_step(*start, h, flow, consts, 0.0, 0.0, None), rk4_step_with_error(
            *start, h, flow, consts, 0.0, 0.0, None
        )

    # act
    (plain, with_error), (_, half) = step(2e-3), step(1e-3)
    # assert: the same stages give the same step (to round-off: fastmath orders the two kernels'
    # sums differently, 1 ulp apart); the midpoint estimate falls by about 2^3 per halving
    np.testing.assert_allclose(with_error[:4], plain, rtol=1e-14, atol=0.0)
    assert with_error[4] > 0.0
    assert 4.0 < with_error[4] / half[4] < 16.0


def test_the_adaptive_control_is_the_parameters_own_and_absent_with_the_fixed_step():
    # arrange
    from saltation import RunParameters
    from saltation.tracker import adaptive_control

    adaptive = RunParameters(integrator="adaptive")
    # act
    control, none = adaptive_control(adaptive), adaptive_control(RunParameters(integrator="fixed_rk4"))
    # assert: every value from parameters.py's defaults (no second default in the tracker)
    assert none is None
    assert control == layout.AdaptiveControl(
        adaptive.adaptive_tolerance,
        adaptive.adaptive_max_step,
        adaptive.adaptive_max_displacement_over_d * adaptive.grain_diameter,
        adaptive.dt,
    )


def test_the_step_length_keeps_the_fastest_grain_within_its_displacement_and_lands_on_the_checkpoint():
    # arrange: one grain at 1 m/s; at most 1 mm per step, steps of 0.1 to 2 ms
    from saltation.impl.adaptive_step import step_length

    state = np.zeros((2, layout.N_STATE))
    state[0, layout.U] = 1.0
    control = layout.AdaptiveControl(tolerance=1e-4, max_step=2e-3, max_displacement=1e-3, min_step=1e-4)
    # act
    far, near = step_length(state, 0.0, 1.0, 2e-3, control), step_length(state, 0.0, 1.005e-3, 2e-3, control)
    # assert
    assert far == 1e-3
    assert near == 1.005e-3


def test_the_fixed_step_takes_its_steps_at_t_start_plus_k_dt_and_keeps_its_step():
    # arrange: a grain far above the bed (free flight only)
    from support import tracker_for

    from saltation.impl.time_loop import advance

    t = tracker_for("regular", [[0.0, 1.0, 0.0, 0.0]])
    dt = t.params.dt
    # act
    reached, h, steps = advance(
        t.state, 0.5, 0.0, 7, dt, layout.STAGE_PILOT, t.world, t.records, t.stats, t.cells, None
    )
    # assert
    assert (steps, h) == (7, dt)
    assert math.isclose(reached, 0.5 + 7 * dt, rel_tol=1e-15)
    assert t.counter("steps") == 7
    assert math.isclose(t.stats.totals[layout.T_TIME], 7 * dt, rel_tol=1e-12)


def test_a_long_step_takes_the_hop_apex_from_the_curve_inside_it():
    # arrange: a grain thrown up at 1 m/s that is back at its height at -1 m/s 0.2 s later (g = 10)
    from saltation.impl.hops import raise_apex_on_curve

    state = np.zeros((1, layout.N_STATE))
    state[0, layout.V_START] = 1.0
    state[0, layout.V] = -1.0
    # act
    raise_apex_on_curve(state, 0, 0.2)
    # assert: the parabola's apex v^2 / (2 g), which neither end of the step reaches
    assert math.isclose(state[0, layout.Y_MAX], 0.05, rel_tol=1e-12)
