"""The guided calibration's captures: the hand samples of each step, for its duration in device
time, and the calibration they give (calibrate_hand per side). The dialog holds the steps' texts."""
from __future__ import annotations

from collections.abc import Iterable

from .calibration import Calibration, calibrate_hand
from .hands import SIDES, HandFrame

CALIBRATION_STEPS = (("neutral", 2.0), ("reach", 5.0), ("relaxed", 2.0), ("bent", 2.0), ("extended", 2.0))
"""The guided calibration: (key, seconds of device time to capture) per step, in order."""
NEUTRAL_STEPS = ("neutral", "relaxed")
"""Steps whose samples give the neutral palm position and the relaxed finger angles; the others
are the sweep that gives the range and the bent / extended angles (calibrate_hand)."""


class CalibrationCapture:
    """The hand samples of each calibration step, captured for its duration in device time."""

    def __init__(self, steps=CALIBRATION_STEPS) -> None:
        self.steps = steps
        self.samples = {key: {side: [] for side in SIDES} for key, _ in steps}
        self.spans = {key: 0.0 for key, _ in steps}
        self.current: str | None = None
        self._start: float | None = None

    def begin(self, key: str) -> None:
        """Capture step `key` afresh from the next frame."""
        self.samples[key] = {side: [] for side in SIDES}
        self.spans[key], self.current, self._start = 0.0, key, None

    def add(self, frames: Iterable[HandFrame]) -> bool:
        """Add frames to the step being captured; True once its duration is full (capture stops)."""
        if self.current is None:
            return False
        key = self.current
        duration = self.duration(key)
        for frame in frames:
            self._start = frame.timestamp if self._start is None else self._start
            self.spans[key] = frame.timestamp - self._start
            for side in SIDES:
                hand = frame.hand(side)
                if hand is not None and hand.is_valid():
                    self.samples[key][side].append(hand)
            if self.spans[key] >= duration:
                self.current = None
                return True
        return False

    def duration(self, key: str) -> float:
        return dict(self.steps)[key]

    def done(self, key: str) -> bool:
        return self.current != key and self.spans[key] >= self.duration(key)

    def counts(self, key: str) -> dict[str, int]:
        return {side: len(self.samples[key][side]) for side in SIDES}

    def calibration(self, base: Calibration) -> tuple[Calibration, list[str]]:
        """The measured calibration (calibrate_hand per side), and notes: a hand not seen in the
        neutral or the sweep steps keeps its `base` calibration."""
        hands, notes = {}, []
        for side in SIDES:
            neutral = [h for key in NEUTRAL_STEPS for h in self.samples[key][side]]
            sweep = [h for key, _ in self.steps if key not in NEUTRAL_STEPS for h in self.samples[key][side]]
            if neutral and sweep:
                hands[side] = calibrate_hand(neutral, sweep, side)
            else:
                hands[side] = base.hand(side)
                notes.append(f"the {side} hand was not seen: its calibration is kept")
        return Calibration(**hands), notes
