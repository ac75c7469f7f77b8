"""Performing a built project: device samples or scripted controls in, a take out."""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from studio.model.export import poses_to_motion
from studio.motion.motion import Motion

from .controller import CharacterPose, Controller
from .controls import Controls
from .hand_driver import HandDriver
from .hands import HandFrame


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
