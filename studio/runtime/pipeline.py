"""Hand frames in, control parameters out: calibration, filter, dead zone, Table 2 mapping.

Per device sample, per hand: calibrate (palm to [-1, 1], joint angles to bends), moving-average
over the last `filter_window_ms` of that hand's samples, dead zone, store. controls() reads the
latest stored values; so the controls depend only on the samples fed, not on when or how often
they are read. A hand that is missing, not finite or below `min_confidence` in a sample keeps
its last values; the other hand goes on.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, fields
from math import isfinite

import numpy as np

from studio.runtime.calibration import Calibration
from studio.runtime.controls import Controls
from studio.runtime.filters import DeadZone, MovingAverage
from studio.runtime.hands import SIDES, HandFrame, HandState
from studio.runtime.mapping import (
    DEFAULT_PHI_DOFS,
    DEFAULT_THETA_DOFS,
    DEVICE_TO_FORWARD,
    HAND_DOFS,
    check_dofs,
    Mapped,
    map_inputs,
)


@dataclass(frozen=True)
class InputSettings:
    """filter_window_ms: moving-average window. *_dead_zone: half-width around 0 in [0, 1).
    min_confidence: samples of a hand below it are ignored (the hand holds)."""

    filter_window_ms: float = 50.0
    position_dead_zone: float = 0.05
    finger_dead_zone: float = 0.1
    min_confidence: float = 0.1

    def __post_init__(self) -> None:
        MovingAverage(self.filter_window_ms)  # validates the window
        for width in (self.position_dead_zone, self.finger_dead_zone):
            DeadZone(width)  # validates the width
        if not 0 <= self.min_confidence <= 1:
            raise ValueError(f"min_confidence must be in [0, 1], got {self.min_confidence!r}")

    def to_dict(self) -> dict:
        """Plain JSON-ready dict."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> InputSettings:
        """Inverse of to_dict; missing keys take the defaults, unknown keys raise ValueError."""
        unknown = set(data) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"unknown input settings {sorted(unknown)}")
        return cls(**{key: float(value) for key, value in data.items()})


class InputPipeline:
    """Deterministic hand pipeline: feed(frame) per device sample, controls(k, n_phi) any time.

    theta_dofs / phi_dofs: the hand DOF names (studio.runtime.mapping.DOF_NAMES) driving
    theta_1.. and phi_1.. in order, as the models' component assignment gives them.
    """

    def __init__(
        self,
        calibration: Calibration | None = None,
        settings: InputSettings | None = None,
        theta_dofs: Sequence[str | None] = DEFAULT_THETA_DOFS,
        phi_dofs: Sequence[str | None] = DEFAULT_PHI_DOFS,
    ) -> None:
        self.calibration = calibration if calibration is not None else Calibration()
        self.settings = settings if settings is not None else InputSettings()
        self.theta_dofs = check_dofs(theta_dofs)
        self.phi_dofs = check_dofs(phi_dofs)
        self._filters = {side: MovingAverage(self.settings.filter_window_ms) for side in SIDES}
        self._inputs = {side: [0.0] * len(HAND_DOFS) for side in SIDES}
        self._dead_zone = DeadZone([self.settings.position_dead_zone] * 3 + [self.settings.finger_dead_zone] * 5)
        self.timestamp: float | None = None
        self.tracked = {side: False for side in SIDES}  # valid in the latest sample
        self.held = {side: 0 for side in SIDES}  # samples in which the hand held its values
        self.stale_frames = 0  # frames older than the latest, ignored

    def feed(self, frame: HandFrame) -> None:
        """Process one device sample (frames must come in timestamp order; older ones are ignored).
        Each hand's 8 values go through as Python floats: cheaper than numpy calls at that size."""
        if self.timestamp is not None and frame.timestamp < self.timestamp:
            self.stale_frames += 1
            return
        self.timestamp = frame.timestamp
        for side, hand in zip(SIDES, (frame.left, frame.right)):
            raw = self._raw_inputs(side, hand) if self._usable(hand) else None
            self.tracked[side] = raw is not None and all(map(isfinite, raw))
            if not self.tracked[side]:
                self.held[side] += 1
                continue
            self._inputs[side] = self._dead_zone(self._filters[side].feed(frame.timestamp, raw))

    def _usable(self, hand: HandState | None) -> bool:
        return hand is not None and hand.confidence >= self.settings.min_confidence and hand.is_valid()

    def _raw_inputs(self, side: str, hand: HandState) -> list[float]:
        """The 8 calibrated inputs of a hand (HAND_DOFS order)."""
        inputs = self.calibration.hand(side).inputs(hand)
        return [value * axis for value, axis in zip(inputs, DEVICE_TO_FORWARD)] + inputs[3:]

    def hand_inputs(self, side: str) -> np.ndarray:
        """The latest (8,) filtered inputs of a hand, in studio.runtime.mapping.HAND_DOFS order."""
        return np.array(self._inputs[side])

    def controls(self, k: int, n_phi: int) -> Controls:
        """The latest controls, with k pose weights theta and n_phi key-pose weights phi."""
        return Controls(*self.mapped(k, n_phi))

    def mapped(self, k: int, n_phi: int) -> Mapped:
        """The latest controls' values (mapping.map_inputs), not yet checked as Controls."""
        return map_inputs(self._inputs, self.theta_dofs, self.phi_dofs, k, n_phi)
