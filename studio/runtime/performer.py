"""Performing a built project: device samples or scripted controls in, a take out."""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from studio.model.action_model import ActionModel
from studio.model.assignment import ACTION_DOFS, Assignment
from studio.model.export import poses_to_motion
from studio.motion.motion import Motion

from .calibration import Calibration
from .controller import CharacterPose, Controller
from .controls import Controls
from .hands import HandFrame
from .pipeline import InputPipeline, InputSettings


def component_dofs(assignment: Assignment, k: int) -> list[str | None]:
    """For each of k components, the hand DOF that drives it (None where none does)."""
    return [assignment.dof_of(j) for j in range(k)]


class HandDriver:
    """Device samples -> Controls for a project's models (METHOD Table 2, through the models'
    component assignments and their signs)."""

    def __init__(self, controller: Controller, calibration: Calibration | None = None,
                 settings: InputSettings | None = None):
        self.controller = controller
        pose = controller.pose_model
        self.k = pose.k
        self.pipeline = InputPipeline(calibration, settings, component_dofs(pose.assignment, self.k), ACTION_DOFS)
        self.signs = np.array([pose.assignment.sign.get(d, 1.0) if d else 1.0
                               for d in component_dofs(pose.assignment, self.k)])

    def feed(self, frame: HandFrame) -> None:
        self.pipeline.feed(frame)

    def controls(self) -> Controls:
        """The latest controls, φ ordered for the currently selected action model."""
        raw = self.pipeline.controls(self.k, len(ACTION_DOFS))
        actions = self.controller.actions
        model: ActionModel | None = actions[self.controller.selector.current or 0] if actions else None
        fingers = dict(zip(ACTION_DOFS, raw.phi))
        phi = [fingers.get(model.assignment.dof_of(j), 0.0) for j in range(model.n_phi)] if model else []
        return Controls(raw.theta * self.signs, np.array(phi), raw.t, raw.s, False)


@dataclass
class Take:
    """Every step of a performance: its dt, its controls and the pose it gave."""

    steps: list[tuple[float, Controls, CharacterPose]] = field(default_factory=list)

    def record(self, dt: float, controls: Controls, output: CharacterPose) -> None:
        self.steps.append((dt, controls, output))

    def __len__(self) -> int:
        return len(self.steps)

    @property
    def frame_time(self) -> float:
        """The median step, the BVH frame time of the take (one frame per step)."""
        dts = [dt for dt, _, _ in self.steps if dt > 0]
        return float(np.median(dts)) if dts else 1 / 60

    def to_motion(self, character) -> Motion:
        positions = np.stack([out.pose.global_positions for _, _, out in self.steps])
        rotations = np.stack([out.pose.global_rotations for _, _, out in self.steps])
        return poses_to_motion(character, positions, rotations, self.frame_time)

    def report(self) -> dict:
        """Per action: runs started and completed, their start and end times (s); the path length (m)."""
        actions: dict[str, dict] = {}
        time, path, run = 0.0, 0.0, None
        previous_position = self.steps[0][2].position if self.steps else None
        for dt, _, out in self.steps + [(0.0, None, None)]:
            time += dt
            action = out.action if out else None
            if run and action != run["name"]:
                entry = actions.setdefault(run["name"], {"starts": 0, "completed": 0, "start_times": [], "end_times": []})
                entry["starts"] += 1
                entry["completed"] += int(run["t"] >= 1.0)
                entry["start_times"].append(round(run["start"], 4))
                entry["end_times"].append(round(time - dt, 4))
                run = None
            if action and run is None:
                run = {"name": action, "start": time, "t": 0.0}
            if run:
                run["t"] = max(run["t"], out.t)
            if out:
                path += float(np.linalg.norm((out.position - previous_position)[[0, 2]]))
                previous_position = out.position
        return {"steps": len(self.steps), "duration_s": round(time, 4), "actions": actions,
                "character_path_m": round(path, 4)}


def perform_controls(controller: Controller, steps: Iterable[tuple[float, Controls]]) -> Take:
    """Run scripted (dt, Controls) steps through the controller, one output per step."""
    take = Take()
    for dt, controls in steps:
        take.record(dt, controls, controller.step(controls, dt))
    return take


def perform_hands(controller: Controller, frames: Iterable[HandFrame], driver: HandDriver) -> Take:
    """Run a recorded hand stream through the input pipeline and the controller, a step per frame."""
    take = Take()
    previous = None
    for frame in frames:
        driver.feed(frame)
        dt = 0.0 if previous is None else max(frame.timestamp - previous, 0.0)
        previous = frame.timestamp
        controls = driver.controls()
        take.record(dt, controls, controller.step(controls, dt))
    return take
