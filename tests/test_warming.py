"""An action's duration worked out ahead of the live step, on the warmer's thread (issue 15's spike)."""
from __future__ import annotations

import numpy as np

from studio.model.action_model import _duration
from studio.runtime.controller import ActionState
from studio.runtime.session import PerformanceSession
from studio.runtime.warming import WARMER, DurationWarmer


def test_a_duration_is_worked_out_once_per_phi_cell(small_built):
    model = small_built.actions[0]
    phi = np.full(model.n_phi, 0.73)
    assert not model.knows_duration(phi)
    seconds = model.duration(phi)
    assert model.knows_duration(phi) and model.knows_duration(phi + 0.01)  # the same 0.05 cell
    assert not model.knows_duration(phi + 0.05)
    assert seconds == _duration(model, model._duration_cell(phi)) > 0.1
    model.durations[model._duration_cell(phi)] = 99.0  # what is known is not worked out again
    assert model.duration(phi) == 99.0


def test_the_warmer_gives_the_value_the_step_would_have_worked_out(small_built):
    model, warmer = small_built.actions[1], DurationWarmer()
    phi = np.full(model.n_phi, -0.61)
    assert not model.knows_duration(phi)
    warmer.warm(model, phi)
    assert warmer.wait(30.0)
    assert model.knows_duration(phi)
    assert model.durations[model._duration_cell(phi)] == _duration(model, model._duration_cell(phi))


class Failing:
    """An action model whose duration cannot be worked out."""

    def knows_duration(self, phi):
        return False

    def duration(self, phi):
        raise ValueError("no duration")


def test_a_duration_that_fails_leaves_the_warmer_working(small_built):
    warmer, model = DurationWarmer(), small_built.actions[0]
    warmer.warm(Failing(), np.zeros(1))
    assert warmer.wait(30.0)
    phi = np.full(model.n_phi, 0.44)
    warmer.warm(model, phi)
    assert warmer.wait(30.0) and model.knows_duration(phi)


def test_the_session_warms_the_cell_the_next_step_of_an_action_asks_for(small_built):
    controller = small_built.controller()
    session = PerformanceSession(controller, small_built.hand_driver(controller))
    session.manual.set_point(-0.5, 0.0)  # the jab
    session.step(0.0)
    assert controller.next_duration() is None  # idle: nothing to warm
    session.manual.set_phi(0, -0.87)
    session.manual.execute()
    for i in range(5):
        session.manual.set_phi(0, -0.8 + 0.1 * i)  # the fingers move: the step plays toward a new φ cell
        out = session.step(1 / 60)
        assert out.state is ActionState.EXECUTING
        model, phi = controller.next_duration()
        assert model is controller.action and np.array_equal(phi, controller.phi)
        assert WARMER.wait(30.0) and model.knows_duration(phi)  # not yet asked for by any step
