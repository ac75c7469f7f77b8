"""Device-independent hand samples: what every hand device adapter produces.

Positions use the Leap/Ultraleap device axes, whatever the device: +x to the user's right, +y up,
+z toward the user, in device units (millimetres for Leap). An adapter for another device
converts into these axes; the calibration then maps device units to [-1, 1].
"""
from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from math import acos, degrees, nan, sqrt

import numpy as np

FINGERS = ("thumb", "index", "middle", "ring", "pinky")
JOINTS = ("mcp", "pip", "dip", "tip")
SIDES = ("left", "right")
MAX_VALUE = 1e6
"""The largest magnitude of a usable sample value: a kilometre, in the Leap's millimetres."""


@dataclass(frozen=True, eq=False)
class HandState:
    """One hand in one device sample.

    palm_position (3,): device units, device axes (see the module docstring).
    confidence: the device's tracking confidence in [0, 1] (1 where the device has none).
    finger_joints (5, 4, 3): per finger (FINGERS order) the mcp, pip, dip, tip positions, or
    finger_bends (5,): bends already in [-1, 1] for devices that measure them directly.
    Exactly one of the two is given.
    """

    palm_position: np.ndarray
    confidence: float = 1.0
    finger_joints: np.ndarray | None = None
    finger_bends: np.ndarray | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "palm_position", _array(self.palm_position, (3,), "palm_position"))
        object.__setattr__(self, "confidence", float(self.confidence))
        if (self.finger_joints is None) == (self.finger_bends is None):
            raise ValueError("give exactly one of finger_joints and finger_bends")
        if self.finger_joints is not None:
            object.__setattr__(
                self, "finger_joints", _array(self.finger_joints, (5, 4, 3), "finger_joints")
            )
        else:
            object.__setattr__(self, "finger_bends", _array(self.finger_bends, (5,), "finger_bends"))

    def is_valid(self) -> bool:
        """True when every value of this sample is finite and within ±MAX_VALUE (NaN fails), so
        the differences, norms and filters computed from it stay finite."""
        return self._valid

    @functools.cached_property
    def _valid(self) -> bool:
        """is_valid, worked out once: a sample never changes (frozen, read-only arrays), and the
        device that made it checks it before the input pipeline asks again."""
        fingers = self.finger_joints if self.finger_joints is not None else self.finger_bends
        return bool(  # max() of an array with a NaN is NaN, and NaN <= x is false
            abs(self.confidence) <= MAX_VALUE
            and np.abs(self.palm_position).max() <= MAX_VALUE
            and np.abs(fingers).max() <= MAX_VALUE
        )


def _array(values, shape: tuple[int, ...], name: str) -> np.ndarray:
    array = np.array(values, dtype=float)
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class HandFrame:
    """One timestamped device sample: timestamp in seconds (device clock), each hand or None."""

    timestamp: float
    left: HandState | None = None
    right: HandState | None = None

    def hand(self, side: str) -> HandState | None:
        """The hand of side "left" or "right"."""
        if side not in SIDES:
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        return self.left if side == "left" else self.right


def finger_flexion(joints: np.ndarray) -> np.ndarray:
    """Total flexion angle of each finger's mcp -> pip -> dip -> tip polyline, in degrees.

    joints: (..., 4, 3) joint positions (mcp, pip, dip, tip). Returns (...,): the sum of the
    angles between consecutive bones (at pip and at dip), 0 for a straight finger, about 160-170
    for a fist in the Leap recordings. A zero-length bone gives NaN.
    """
    joints = np.asarray(joints, dtype=float)
    return np.array(flexions(joints.reshape(-1, 12).tolist()), dtype=float).reshape(joints.shape[:-2])[()]


def flexions(fingers: Iterable[Sequence[float]]) -> list[float]:
    """`finger_flexion` of fingers given as Python floats, each its 12 joint coordinates (mcp x, y,
    z, then pip, dip, tip): one hand's 5 fingers cost a few µs as floats, several times that as
    numpy calls on arrays this small."""
    angles = []
    for ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz in fingers:
        ux, uy, uz = bx - ax, by - ay, bz - az
        vx, vy, vz = cx - bx, cy - by, cz - bz
        wx, wy, wz = dx - cx, dy - cy, dz - cz
        vv = vx * vx + vy * vy + vz * vz
        angles.append(degrees(_angle(ux * vx + uy * vy + uz * vz, (ux * ux + uy * uy + uz * uz) * vv)
                              + _angle(vx * wx + vy * wy + vz * wz, vv * (wx * wx + wy * wy + wz * wz))))
    return angles


def _angle(dot: float, squares: float) -> float:
    """The angle (radians) between two bones, from their dot product and the product of their
    squared lengths; NaN where a bone has no length."""
    length = sqrt(squares)
    if not length > 0.0:
        return nan
    return acos(clamp(dot / length))


def clamp(value: float) -> float:
    """A float clamped to [-1, 1] (NaN stays NaN, as with np.clip)."""
    return -1.0 if value < -1.0 else 1.0 if value > 1.0 else value
