"""Device samples to a project's controls: the input pipeline, then the hand -> controls mapping
for the action model the selection picks from those same samples (METHOD Table 2)."""
from __future__ import annotations

import numpy as np

from studio.model.action_model import ActionModel
from studio.model.assignment import ACTION_DOFS, Assignment

from .calibration import Calibration
from .controller import Controller
from .controls import Controls
from .hands import HandFrame
from .pipeline import InputPipeline, InputSettings


def component_dofs(assignment: Assignment, k: int) -> list[str | None]:
    """For each of k components, the hand DOF that drives it (None where none does)."""
    return [assignment.dof_of(j) for j in range(k)]


def hand_controls(raw: Controls, theta_signs: np.ndarray, model: ActionModel | None) -> Controls:
    """The controls for `model`, the action model selected at raw.s: θ (k,) times the pose
    assignment's signs, φ_j the finger (raw.phi, in ACTION_DOFS order) that `model`'s assignment
    gives component j (0 where none does; no φ without a model); t and s as they are."""
    fingers = dict(zip(ACTION_DOFS, raw.phi))
    dofs = component_dofs(model.assignment, model.n_phi) if model is not None else []
    phi = [fingers.get(dof, 0.0) for dof in dofs]
    return Controls(raw.theta * theta_signs, np.array(phi), raw.t, raw.s, False)


class HandDriver:
    """Device samples -> Controls for a project's models, through their component assignments."""

    def __init__(self, controller: Controller, calibration: Calibration | None = None,
                 settings: InputSettings | None = None):
        self.controller = controller
        pose = controller.pose_model
        self.k = pose.k
        dofs = component_dofs(pose.assignment, self.k)
        self.pipeline = InputPipeline(calibration, settings, dofs, ACTION_DOFS)
        self.signs = np.array([pose.assignment.sign.get(d, 1.0) if d else 1.0 for d in dofs])

    def feed(self, frame: HandFrame) -> None:
        self.pipeline.feed(frame)

    def controls(self) -> Controls:
        """The latest controls, φ ordered for the model the selection picks at their s (the one
        the controller's next step uses)."""
        raw = self.pipeline.controls(self.k, len(ACTION_DOFS))
        return hand_controls(raw, self.signs, self.controller.select(raw.s))
