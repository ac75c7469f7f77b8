"""Replaying a take's recorded controls at real speed."""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from .controls import Controls


class ControlsPlayback:
    """A recorded (dt, Controls) stream replayed at real speed: `advance(dt)` gives the controls
    due at the new time (an execute anywhere in the steps passed is kept), None once past the end."""

    def __init__(self, steps: Sequence[tuple[float, Controls]]) -> None:
        if not steps:
            raise ValueError("a playback needs at least one step")
        self.steps = list(steps)
        self.due = np.cumsum([dt for dt, _ in self.steps])
        self.time, self.index = 0.0, 0

    @property
    def duration(self) -> float:
        return float(self.due[-1])

    def advance(self, dt: float) -> Controls | None:
        if self.index >= len(self.steps):
            return None
        self.time += dt
        due = int(np.searchsorted(self.due, self.time - 1e-9))  # the step whose span holds the time
        if due >= len(self.steps):
            self.index = len(self.steps)
            return None
        passed = self.steps[self.index:due + 1]
        self.index = max(self.index, due + 1)
        controls = self.steps[due][1]
        execute = any(c.execute for _, c in passed)
        return controls if controls.execute == execute else replace(controls, execute=execute)
