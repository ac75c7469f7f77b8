"""Joint tracks of one motion in metres, and the body signals the mark proposer reads.

All arrays are over the motion's frames F: positions (F, J, 3) metres, y up (the character's
forward kinematics); speeds in m/s from central differences (`np.gradient`); yaw in radians about
+Y with 0 = +Z, positive toward +X, as everywhere in the studio.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from studio.motion.motion import Motion
from studio.motion.roles import JointRoles

from .character import UP, Character

GROUND_BAND_M = 0.03
"""A foot is on the ground while its ankle or its toes are within this of their height where it stands."""
STANDS_SPEED = 0.1
"""m/s: an ankle slower than this stands on the ground; the foot's ground height is the median of its
heights there (not the take's lowest: CMU 01_01's landings press the ankle 3 cm below where it stands,
and the stance then reads as off the ground)."""
PLANTED_SPEED = 0.25
"""m/s: a foot on the ground that moves slower than this horizontally is planted."""


def smooth(x: np.ndarray, frames: int) -> np.ndarray:
    """Moving average of (F, ...) along axis 0 over `frames` (odd) frames, edges held."""
    if frames <= 1 or len(x) < 2:
        return np.asarray(x, dtype=float)
    half = frames // 2
    padded = np.concatenate([np.repeat(x[:1], half, axis=0), x, np.repeat(x[-1:], half, axis=0)])
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    return np.apply_along_axis(lambda c: np.convolve(c, kernel, mode="valid"), 0, padded)


def yaw_of(v: np.ndarray) -> np.ndarray:
    """Yaw (radians) of horizontal directions (..., 3)."""
    return np.arctan2(v[..., 0], v[..., 2])


def mean_yaw(yaws: np.ndarray) -> float:
    """Circular mean of yaws (radians)."""
    return float(np.arctan2(np.mean(np.sin(yaws)), np.mean(np.cos(yaws))))


def angle_between(a: float, b: float) -> float:
    """|a - b| wrapped into [0, π]."""
    return float(abs((a - b + np.pi) % (2 * np.pi) - np.pi))


@dataclass(frozen=True, eq=False)
class Tracks:
    """A motion's world joint positions (F, J, 3) in metres with its joint roles and frame time."""

    positions: np.ndarray
    roles: JointRoles
    frame_time: float

    @classmethod
    def of(cls, character: Character, motion: Motion) -> "Tracks":
        return cls(motion.global_positions() * character.metres_per_unit, character.roles, motion.frame_time)

    @property
    def frames(self) -> int:
        return len(self.positions)

    def joint(self, role: str) -> np.ndarray:
        """(F, 3) world position of the joint playing `role`."""
        return self.positions[:, self.roles[role]]

    def mid(self, a: str, b: str) -> np.ndarray:
        return (self.joint(a) + self.joint(b)) / 2

    @property
    def chest(self) -> np.ndarray:
        """(F, 3) the joint the neck leaves (the top of the spine)."""
        top = self.roles.spine[-1] if self.roles.spine else self.roles["neck"]
        return self.positions[:, top]

    def velocity(self, track: np.ndarray) -> np.ndarray:
        """(F, ...) time derivative of a track, per second."""
        if len(track) < 2:
            return np.zeros_like(track)
        return np.gradient(track, axis=0) / self.frame_time

    @cached_property
    def body_speed(self) -> np.ndarray:
        """(F,) mean joint speed, m/s."""
        return np.linalg.norm(self.velocity(self.positions), axis=-1).mean(axis=1)

    @cached_property
    def pelvis_speed(self) -> np.ndarray:
        """(F,) horizontal speed of the pelvis, m/s."""
        return np.linalg.norm(self.velocity(self.joint("pelvis"))[:, [0, 2]], axis=1)

    @cached_property
    def facing(self) -> np.ndarray:
        """(F,) body orientation per frame (radians): left × up with left the mean of the hip line and
        the shoulder line, as `character.facing_yaw`."""
        left = (self.joint("hip_l") - self.joint("hip_r")) + (self.joint("upper_arm_l") - self.joint("upper_arm_r"))
        return yaw_of(np.cross(left, UP))

    def foot(self, side: str) -> np.ndarray:
        """(F, 3) the ankle of side "l" or "r"."""
        return self.joint(f"ankle_{side}")

    def on_ground(self, side: str) -> np.ndarray:
        """(F,) bool: the foot's ankle or toes within `GROUND_BAND_M` of their standing height."""
        return self._ground[side]

    def planted(self, side: str) -> np.ndarray:
        """(F,) bool: on the ground and slower than `PLANTED_SPEED` horizontally."""
        return self._planted[side]

    @cached_property
    def _ground(self) -> dict[str, np.ndarray]:
        out = {}
        for side in "lr":
            stands = np.linalg.norm(self.velocity(self.foot(side)), axis=1) < STANDS_SPEED
            toes = self.roles.get(f"toes_{side}")
            joints = [self.roles[f"ankle_{side}"]] + ([toes] if toes is not None else [])
            low = np.zeros(self.frames, dtype=bool)
            for height in self.positions[:, joints, 1].T:
                ground = np.median(height[stands]) if stands.any() else height.min()
                low |= height < ground + GROUND_BAND_M
            out[side] = low
        return out

    @cached_property
    def _planted(self) -> dict[str, np.ndarray]:
        speed = {s: np.linalg.norm(self.velocity(self.foot(s))[:, [0, 2]], axis=1) for s in "lr"}
        return {s: self._ground[s] & (speed[s] < PLANTED_SPEED) for s in "lr"}

    def foot_travel(self, side: str, start: int, stop: int) -> float:
        """Largest horizontal distance (m) of the ankle in [start, stop) from where it was at `start`."""
        x = self.foot(side)[start:stop, [0, 2]]
        return float(np.linalg.norm(x - x[0], axis=1).max()) if len(x) else 0.0
