"""Device samples to a project's controls: the input pipeline, then the hand -> controls mapping
for the action model the selection picks from those same samples (METHOD Table 2)."""
from __future__ import annotations

from collections.abc import Sequence

from studio.model.action_model import ActionModel
from studio.model.assignment import ACTION_DOFS, Assignment

from .calibration import Calibration
from .controller import Controller
from .controls import Controls
from .hands import HandFrame
from .mapping import Mapped
from .pipeline import InputPipeline, InputSettings


def component_dofs(assignment: Assignment, k: int) -> list[str | None]:
    """For each of k components, the hand DOF that drives it (None where none does)."""
    return [assignment.dof_of(j) for j in range(k)]


def finger_order(model: ActionModel | None) -> tuple[int, ...]:
    """For each φ component of `model`, where its finger is in [ACTION_DOFS values..., 0] (the
    trailing 0 where no finger drives it); no components without a model."""
    if model is None:
        return ()
    dofs = component_dofs(model.assignment, model.n_phi)
    return tuple(ACTION_DOFS.index(d) if d in ACTION_DOFS else len(ACTION_DOFS) for d in dofs)


def hand_controls(raw: Mapped | Controls, theta_signs: Sequence[float], model: ActionModel | None,
                  order: Sequence[int] | None = None) -> Controls:
    """The controls for `model`, the action model selected at raw.s: θ (k,) times the pose
    assignment's signs, φ_j the finger (raw.phi, in ACTION_DOFS order) that `model`'s assignment
    gives component j (0 where none does; no φ without a model); t and s as they are. `order` is
    `finger_order(model)`, when the caller keeps it. A few values: Python floats, not numpy calls;
    raw is the pipeline's values (InputPipeline.mapped), checked once, here, as Controls."""
    order = finger_order(model) if order is None else order
    fingers = [*raw.phi, 0.0]
    theta = [value * sign for value, sign in zip(raw.theta, theta_signs, strict=True)]
    return Controls(theta, [fingers[i] for i in order], raw.t, raw.s, False)


class HandDriver:
    """Device samples -> Controls for a project's models, through their component assignments."""

    def __init__(self, controller: Controller, calibration: Calibration | None = None,
                 settings: InputSettings | None = None):
        self.controller = controller
        pose = controller.pose_model
        self.k = pose.k
        dofs = component_dofs(pose.assignment, self.k)
        self.pipeline = InputPipeline(calibration, settings, dofs, ACTION_DOFS)
        self.signs = tuple(float(pose.assignment.sign.get(d, 1.0)) if d else 1.0 for d in dofs)
        self._orders = {id(model): finger_order(model) for model in controller.actions}

    def feed(self, frame: HandFrame) -> None:
        self.pipeline.feed(frame)

    def controls(self) -> Controls:
        """The latest controls, φ ordered for the model the selection picks at their s (the one
        the controller's next step uses)."""
        raw = self.pipeline.mapped(self.k, len(ACTION_DOFS))
        model = self.controller.select(raw.s)
        return hand_controls(raw, self.signs, model, self._orders.get(id(model)) if model is not None else None)
