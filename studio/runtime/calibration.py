"""Per-hand calibration: device units and finger angles to the [-1, 1] inputs of METHOD.md §2.

Palm: p_norm = (p - palm_neutral) / palm_range per device axis, clamped to [-1, 1], so the
neutral position is 0 and neutral ± range spans -1..1.
Finger (angle a = finger_flexion(joints), degrees): a relaxed, slightly bent finger (neutral) is
0, fully bent +1, fully extended -1, piecewise linear in between and clamped beyond.

The defaults fit the Leap recordings in shared/data/hands: hands held about 70 mm either side
of the device, 180 mm above it; flat fingers 5°, relaxed 35°, fist 150° (index..pinky, whose
polyline flexion reaches 160-170° in `grab`); the thumb bends far less (0°, 15°, 50°).
"""
from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from studio.runtime.hands import MAX_VALUE, SIDES, HandState, clamp, finger_flexion, flexions

_DEFAULT_NEUTRAL_DEG = (15.0, 35.0, 35.0, 35.0, 35.0)
_DEFAULT_BENT_DEG = (50.0, 150.0, 150.0, 150.0, 150.0)
_DEFAULT_EXTENDED_DEG = (0.0, 5.0, 5.0, 5.0, 5.0)
_DEFAULT_RANGE_MM = (80.0, 70.0, 70.0)
_SMALLEST = 1e-3  # of a palm range (device units) and of a gap between finger angles (degrees)
_FIELDS = {
    "palm_neutral": 3,
    "palm_range": 3,
    "finger_neutral_deg": 5,
    "finger_bent_deg": 5,
    "finger_extended_deg": 5,
}


@dataclass(frozen=True, eq=False)
class HandCalibration:
    """palm_neutral (3,), palm_range (3,) in device units; finger_*_deg (5,) in FINGERS order."""

    palm_neutral: np.ndarray
    palm_range: np.ndarray = field(default_factory=lambda: np.array(_DEFAULT_RANGE_MM))
    finger_neutral_deg: np.ndarray = field(default_factory=lambda: np.array(_DEFAULT_NEUTRAL_DEG))
    finger_bent_deg: np.ndarray = field(default_factory=lambda: np.array(_DEFAULT_BENT_DEG))
    finger_extended_deg: np.ndarray = field(
        default_factory=lambda: np.array(_DEFAULT_EXTENDED_DEG)
    )

    def __post_init__(self) -> None:
        for name, size in _FIELDS.items():
            array = np.array(getattr(self, name), dtype=float)
            if array.shape != (size,) or not (np.abs(array) <= MAX_VALUE).all():
                raise ValueError(f"calibration {name} must be {size} finite numbers within ±{MAX_VALUE:g}")
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        if (self.palm_range < _SMALLEST).any():
            raise ValueError(f"calibration palm_range must be at least {_SMALLEST:g}")
        if not (
            (self.finger_neutral_deg - self.finger_extended_deg >= _SMALLEST).all()
            and (self.finger_bent_deg - self.finger_neutral_deg >= _SMALLEST).all()
        ):
            raise ValueError(f"calibration needs finger extended < neutral < bent angles, at least {_SMALLEST:g}° apart")

    @classmethod
    def default(cls, side: str) -> HandCalibration:
        """Defaults for a hand of side "left" or "right" over a Leap device."""
        if side not in SIDES:
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        return cls(np.array([-70.0 if side == "left" else 70.0, 180.0, 10.0]))

    def normalise_position(self, palm: Sequence[float]) -> list[float]:
        """One palm position (3 device units) -> 3 floats in [-1, 1], device axes."""
        neutral, span = self._rows[:2]
        return [clamp((p - n) / r) for p, n, r in zip(palm, neutral, span, strict=True)]

    def bends_from_angles(self, angles: Sequence[float]) -> list[float]:
        """One hand's 5 flexion angles (degrees) -> 5 bends in [-1, 1]."""
        neutral, bending, extending = self._rows[2:]
        offsets = [a - n for a, n in zip(angles, neutral, strict=True)]
        return [clamp(o / (b if o >= 0 else e)) for o, b, e in zip(offsets, bending, extending)]

    def inputs(self, hand: HandState) -> list[float]:
        """A hand sample's 8 calibrated values: the palm (`normalise_position`, device axes), then
        the finger bends (`bends`)."""
        palm = self.normalise_position(hand.palm_position.tolist())
        if hand.finger_joints is not None:
            return palm + self.bends_from_angles(flexions(hand.finger_joints.reshape(5, 12).tolist()))
        return palm + [clamp(bend) for bend in hand.finger_bends.tolist()]

    def bends(self, hand: HandState) -> np.ndarray:
        """The (5,) finger bends of a hand sample: from its joints, or its own bends clamped."""
        return np.array(self.inputs(hand)[3:])

    @functools.cached_property
    def _rows(self) -> tuple[list[float], ...]:
        """The fields as Python floats (a hand's few values cost less so than as arrays): palm
        neutral and range, finger neutral, the spans of bending (bent - neutral) and of extending
        (neutral - extended)."""
        neutral = self.finger_neutral_deg
        return (self.palm_neutral.tolist(), self.palm_range.tolist(), neutral.tolist(),
                (self.finger_bent_deg - neutral).tolist(), (neutral - self.finger_extended_deg).tolist())

    def to_dict(self) -> dict:
        """Plain JSON-ready dict of lists."""
        return {name: getattr(self, name).tolist() for name in _FIELDS}

    @classmethod
    def from_dict(cls, data: dict, side: str) -> HandCalibration:
        """Inverse of to_dict; a missing field takes the side's default, a bad one raises."""
        default = cls.default(side)
        if not isinstance(data, dict):
            raise ValueError(f"calibration of the {side} hand must be an object")
        return cls(**{name: data.get(name, getattr(default, name)) for name in _FIELDS})


@dataclass(frozen=True)
class Calibration:
    """Both hands' calibrations; stored in the project's `calibration` dict."""

    left: HandCalibration = field(default_factory=lambda: HandCalibration.default("left"))
    right: HandCalibration = field(default_factory=lambda: HandCalibration.default("right"))

    def hand(self, side: str) -> HandCalibration:
        """The calibration of side "left" or "right"."""
        if side not in SIDES:
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        return self.left if side == "left" else self.right

    def to_dict(self) -> dict:
        """{"left": {...}, "right": {...}}, JSON-ready."""
        return {side: self.hand(side).to_dict() for side in SIDES}

    @classmethod
    def from_dict(cls, data: dict) -> Calibration:
        """Inverse of to_dict; a missing hand or field takes the default, a bad value raises."""
        return cls(**{side: HandCalibration.from_dict(data.get(side, {}), side) for side in SIDES})


def calibrate_hand(
    neutral: Sequence[HandState], sweep: Sequence[HandState], side: str, min_range: float = 20.0
) -> HandCalibration:
    """Measure one hand's calibration (METHOD.md §2) from two takes of samples.

    neutral: the hand held relaxed at its starting position. sweep: the hand moved over its
    whole operating range, fingers fully opened and fully bent. palm_neutral is the median
    neutral palm position, palm_range per axis the largest distance from it in the sweep (at
    least min_range). Finger angles (only from samples with joints; else the defaults stay):
    neutral the median neutral angle, bent / extended the largest / smallest sweep angle, each
    kept at least 5° away from neutral.
    """
    neutral = [h for h in neutral if h.is_valid()]
    sweep = [h for h in sweep if h.is_valid()]
    if not neutral or not sweep:
        raise ValueError("calibration needs finite neutral and sweep samples")
    default = HandCalibration.default(side)
    palm_neutral = np.median([h.palm_position for h in neutral], axis=0)
    reach = np.abs(np.array([h.palm_position for h in sweep]) - palm_neutral).max(axis=0)
    angles = {}
    for name, samples in (("neutral", neutral), ("sweep", sweep)):
        joints = [h.finger_joints for h in samples if h.finger_joints is not None]
        angles[name] = finger_flexion(np.array(joints)) if joints else None
    if angles["neutral"] is None or angles["sweep"] is None:
        finger = default.finger_neutral_deg, default.finger_bent_deg, default.finger_extended_deg
    else:
        relaxed = np.median(angles["neutral"], axis=0)
        finger = (
            relaxed,
            np.maximum(angles["sweep"].max(axis=0), relaxed + 5.0),
            np.minimum(angles["sweep"].min(axis=0), relaxed - 5.0),
        )
    return HandCalibration(palm_neutral, np.maximum(reach, min_range), *finger)
