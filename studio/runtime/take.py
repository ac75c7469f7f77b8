"""A performance's take: every step with its real elapsed time, and the motion at a fixed rate."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from studio.model.export import poses_to_motion
from studio.motion.motion import Motion
from studio.motion.resample import resample

from .controller import CharacterPose
from .controls import Controls


@dataclass
class Take:
    """Every step of a performance: its real elapsed dt, its controls and the pose it gave."""

    steps: list[tuple[float, Controls, CharacterPose]] = field(default_factory=list)

    def record(self, dt: float, controls: Controls, output: CharacterPose) -> None:
        self.steps.append((dt, controls, output))

    def __len__(self) -> int:
        return len(self.steps)

    @property
    def times(self) -> np.ndarray:
        """(F,) seconds from the first step to each step's pose (the sum of the dts after the first)."""
        dts = np.array([dt for dt, _, _ in self.steps], dtype=float)
        return np.cumsum(dts) - (dts[0] if len(dts) else 0.0)

    def step_motion(self, character) -> Motion:
        """The steps as they were, one frame per step (its frame time means nothing: see `times`)."""
        positions = np.stack([out.pose.global_positions for _, _, out in self.steps])
        rotations = np.stack([out.pose.global_rotations for _, _, out in self.steps])
        return poses_to_motion(character, positions, rotations, 1.0)

    def to_motion(self, character, fps: float) -> Motion:
        """The take at `fps` frames per second: frame k shows the performance at k / fps seconds."""
        return resample(self.step_motion(character), self.times, fps)

    @property
    def duration(self) -> float:
        """Seconds from the first step to the last."""
        return float(self.times[-1]) if self.steps else 0.0

    def report(self) -> dict:
        """Per action: runs started and completed, their start and end times (s); the path length (m)."""
        actions: dict[str, dict] = {}
        path, run = 0.0, None
        times = list(self.times) + [self.duration]
        previous_position = self.steps[0][2].position if self.steps else None
        for i, (_, _, out) in enumerate(self.steps + [(0.0, None, None)]):
            action = out.action if out else None
            if run and action != run["name"]:
                entry = actions.setdefault(run["name"], {"starts": 0, "completed": 0, "start_times": [], "end_times": []})
                entry["starts"] += 1
                entry["completed"] += int(run["t"] >= 1.0)
                entry["start_times"].append(round(run["start"], 4))
                entry["end_times"].append(round(times[i - 1], 4))
                run = None
            if action and run is None:
                run = {"name": action, "start": times[i], "t": 0.0}
            if run:
                run["t"] = max(run["t"], out.t)
            if out:
                path += float(np.linalg.norm((out.position - previous_position)[[0, 2]]))
                previous_position = out.position
        return {"steps": len(self.steps), "duration_s": round(self.duration, 4), "actions": actions,
                "character_path_m": round(path, 4)}
