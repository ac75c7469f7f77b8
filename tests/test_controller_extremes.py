"""Non-finite and extreme dt and controls never enter the controller's state (issue 12): a NaN dt
is no time, a huge dt one long step, NaN controls that bypass `Controls` count as zero."""
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from studio.runtime.controller import MAX_STEP, ActionState
from studio.runtime.controls import Controls

from fuzzing.controller import ODD, check, finite

DT = 1 / 60
JAB = np.array([-0.5, 0.0])


def _state(controller):
    return (controller.state, controller.tau, controller.blend, controller.yaw,
            controller.position.tolist(), None if controller.output is None else controller.output.tolist())


@pytest.mark.parametrize("bad", [np.nan, -np.inf, -1.0])
def test_a_nan_or_negative_dt_mid_action_is_no_time(small_built, bad):
    """The regression: one dt = NaN while a jab ran made τ NaN for good (every pose NaN)."""
    k = small_built.pose.k
    clean, hit = small_built.controller(), small_built.controller()
    push = Controls(np.zeros(k), np.zeros(3), t=1.0, s=JAB)
    for _ in range(10):
        clean.step(push, DT), hit.step(push, DT)
    before = _state(hit)
    out = hit.step(push, bad)
    assert out.t == before[1] and np.isfinite(out.global_positions).all()
    clean.step(push, 0.0)
    for _ in range(300):
        a, b = clean.step(push, DT), hit.step(push, DT)
        assert np.array_equal(a.global_positions, b.global_positions)
    assert b.state is ActionState.IDLE and b.t == 1.0


def test_an_infinite_or_huge_dt_is_one_long_step_that_finishes_the_action(small_built):
    k = small_built.pose.k
    push = Controls(np.zeros(k), np.zeros(3), t=1.0, s=JAB)
    for dt in (np.inf, 1e308, MAX_STEP * 10):
        controller = small_built.controller()
        controller.step(push, DT)
        out = controller.step(push, dt)
        assert out.t == 1.0 and out.state is ActionState.TRANSITION and finite(controller)
        idle = controller.step(push, dt)
        assert idle.state is ActionState.IDLE and np.isfinite(idle.global_positions).all()


def test_nan_controls_that_bypass_the_constructor_count_as_zero(small_built):
    """The regression: NaN θ/φ/t reaching `step` without `Controls` made every pose NaN."""
    k = small_built.pose.k
    controller, reference = small_built.controller(), small_built.controller()
    sneaky = SimpleNamespace(theta=np.full(k, np.nan), phi=np.full(3, np.nan), t=np.nan,
                             s=np.array([np.nan, np.inf]), execute=False)
    zero = Controls(np.zeros(k), np.zeros(3), s=np.array([0.0, 1.0]))
    for _ in range(5):
        assert np.array_equal(controller.step(sneaky, DT).global_positions,
                              reference.step(zero, DT).global_positions)
    mutated = Controls(np.zeros(k), np.zeros(3), t=0.5, s=JAB)
    object.__setattr__(mutated, "t", np.nan)
    object.__setattr__(mutated, "phi", np.array([np.inf, 2.0, -3.0]))
    controller.step(mutated, DT)
    assert controller.state is ActionState.IDLE and finite(controller)


def test_coerce_keeps_valid_controls_and_clips_the_rest():
    valid = Controls(np.array([0.5, -1.0]), np.array([1.0]), t=0.25, s=np.array([0.1, 0.2]))
    assert Controls.coerce(valid) is valid
    bad = SimpleNamespace(theta=[np.nan, 5.0, -np.inf], phi=[np.inf], t=-7.0, s=[0.3, np.nan], execute=True)
    fixed = Controls.coerce(bad)
    assert fixed.theta.tolist() == [0.0, 1.0, -1.0] and fixed.phi.tolist() == [1.0]
    assert fixed.t == -1.0 and fixed.s.tolist() == [0.3, 0.0] and fixed.execute is True


_value = st.sampled_from(ODD) | st.floats(-2.0, 2.0) | st.floats(allow_nan=True, allow_infinity=True)
_dt = st.sampled_from(ODD) | st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(steps=st.lists(st.tuples(_dt, st.lists(_value, min_size=20, max_size=20), st.booleans(), st.booleans()),
                      min_size=1, max_size=25))
def test_random_extreme_steps_keep_every_number_finite(small_built, steps):
    controller, k = small_built.controller(), small_built.pose.k
    for dt, values, execute, direct in steps:
        check(controller, k, dt, values[:k + 6], execute, direct)
