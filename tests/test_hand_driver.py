"""The hand -> controls mapping: φ ordered for the model the selection picks in the same step."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from studio.model.assignment import Assignment
from studio.runtime.controller import Controller
from studio.runtime.controls import Controls
from studio.runtime.hand_driver import HandDriver, hand_controls


class ScriptedPipeline:
    """Stands in for the input pipeline: hands over the raw controls it is given."""

    def __init__(self):
        self.raw = None

    def mapped(self, k, n_phi):
        return self.raw


@pytest.fixture
def models(small_built):
    jab, walk, turn = small_built.actions
    # the walk's fingers the other way round from the jab's, so a φ ordered for the wrong model shows
    swapped = replace(walk, assignment=Assignment({"left_middle": 0, "left_index": 1},
                                                  {"left_middle": 1.0, "left_index": 1.0}))
    return small_built, [jab, swapped, turn]


def test_hand_controls_orders_phi_by_the_models_fingers_and_signs_theta(models):
    built, (jab, walk, _) = models
    raw = Controls(np.full(built.pose.k, 0.5), [0.9, -0.4, 0.2], 0.3, [0.1, 0.2])
    signs = np.array([1.0, -1.0, 1.0, 1.0, -1.0, 1.0])
    for_jab, for_walk = hand_controls(raw, signs, jab), hand_controls(raw, signs, walk)
    np.testing.assert_array_equal(for_jab.phi, [0.9, -0.4])  # index, middle
    np.testing.assert_array_equal(for_walk.phi, [-0.4, 0.9])  # middle, index
    np.testing.assert_array_equal(for_walk.theta, 0.5 * signs)
    assert (for_walk.t, list(for_walk.s), for_walk.execute) == (0.3, [0.1, 0.2], False)


def test_when_s_crosses_into_another_model_phi_is_ordered_for_it_in_that_step(models):
    built, actions = models
    controller = Controller(built.pose, actions, built.selection, built.settings)
    driver = HandDriver(controller)
    driver.pipeline = ScriptedPipeline()
    fingers = [0.9, -0.4, 0.0]
    driver.pipeline.raw = Controls(np.zeros(built.pose.k), fingers, 0.0, [-0.5, 0.0])  # on the jab
    out = controller.step(driver.controls(), 1 / 60)
    assert out.selected == "jab"
    driver.pipeline.raw = Controls(np.zeros(built.pose.k), fingers, 0.0, [0.5, 0.0])  # one tick later: the walk
    controls = driver.controls()
    out = controller.step(controls, 1 / 60)
    assert out.selected == "walk"
    np.testing.assert_array_equal(controls.phi, [-0.4, 0.9])  # the walk's order, not the jab's
