"""The character a project animates, and the local frame of each example motion (METHOD §3)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from studio.motion.kinematics import forward_kinematics
from studio.motion.motion import Motion
from studio.motion.rig import Rig, make_rig
from studio.motion.roles import JointRoles, detect_roles
from studio.motion.skeleton import Skeleton
from studio.motion.units import estimate_scale, leg_length

from .contacts import CONTACT_HEIGHT_M, ground_height

UP = np.array([0.0, 1.0, 0.0])
SOLE_CLEARANCE = 0.053
"""Height of a standing foot's lowest joint (the toes or the ankle) above the floor, in leg lengths
(thigh + shin): Bandai's stand 4.25 cm above its floor on a 0.80 m leg, in every take."""
FLOOR_TOLERANCE_M = 0.01
"""A character's floor this close to where `SOLE_CLEARANCE` puts it is taken as it is (Bandai's
files: within 0.4 mm)."""


@dataclass(frozen=True, eq=False)
class Character:
    """A skeleton with its joint roles and its scale (metres per file unit); `reference`: frames of a
    motion on it (the file it came from), on which its `rig` measures its hinges for retargeting."""

    skeleton: Skeleton
    roles: JointRoles
    metres_per_unit: float
    reference: Motion | None = None

    @cached_property
    def rig(self) -> Rig:
        """The character as a rig, for mapping motions of other skeletons onto it and takes off it."""
        return make_rig(self.skeleton, self.roles, self.reference)

    @cached_property
    def contact_joints(self) -> np.ndarray:
        """(4,) the joints of the contact points (model.contacts.CONTACT_POINTS): per side the ankle
        (the heel) and the toes (the ankle again where the skeleton has none)."""
        legs = [self.roles.leg(side) for side in ("l", "r")]
        return np.array([j for _, _, ankle, toe in legs for j in (ankle, ankle if toe is None else toe)])

    @cached_property
    def ground(self) -> float | None:
        """The floor of the character's own file (model.contacts.ground_height), metres; None without one."""
        return None if self.reference is None else motion_ground(self, self.reference)

    @cached_property
    def lift(self) -> float:
        """How far the character's floor (`ground`) lies above the studio's (metres), where its standing
        feet's lowest joints are `SOLE_CLEARANCE` leg lengths up: 0 within `FLOOR_TOLERANCE_M` or
        without a file of its own. CMU 01_01's floor is 2.2 cm high (a project of its takes held its
        idle toes 3.2 cm over the drawn floor), the Xia retargets' 4.3 cm low (their toe joints on it)."""
        if self.ground is None:
            return 0.0
        lift = self.ground - SOLE_CLEARANCE * leg_length(self.skeleton, self.roles) * self.metres_per_unit
        return lift if abs(lift) > FLOOR_TOLERANCE_M else 0.0

    @property
    def rest_translations(self) -> np.ndarray:
        """(J, 3) bone offsets in metres."""
        return self.skeleton.offsets * self.metres_per_unit

    def transforms(self, motion: Motion, frames) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World positions (N, J, 3) in metres, world (N, J, 3, 3) and local (N, J, 3, 3) rotations."""
        local = motion.local_rotations(frames)  # only the frames asked: a local frame needs one
        positions, world = forward_kinematics(
            local, motion.translations[frames] * self.metres_per_unit, self.skeleton.parents
        )
        return positions, world, local


def yaw_matrix(yaw: float | np.ndarray) -> np.ndarray:
    """Rotation about +Y by `yaw` radians: (3, 3), or (N, 3, 3) for an array (0 = facing +Z)."""
    if np.ndim(yaw) == 0:  # cos and sin: 1.5 us, where scipy's from_euler took 20 us a new angle
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    yaw = np.asarray(yaw, dtype=float)
    out = np.zeros(yaw.shape + (9,))
    out[..., 0] = out[..., 8] = np.cos(yaw)
    out[..., 2] = np.sin(yaw)
    out[..., 6] = -out[..., 2]
    out[..., 4] = 1.0
    return out.reshape(yaw.shape + (3, 3))


@lru_cache(maxsize=64)
def motion_ground(character: Character, motion: Motion) -> float:
    """The floor of a motion on the character (model.contacts.ground_height over all its frames), metres."""
    positions = character.transforms(motion, np.arange(motion.num_frames))[0]
    return ground_height(positions[:, character.contact_joints], motion.frame_time)


def ground_offset(character: Character, motion: Motion) -> float:
    """How far the motion's floor lies above the character's (metres): 0 within CONTACT_HEIGHT_M,
    where the contact detector already takes both for one floor (the estimate varies by a few mm
    with the style of a motion of the same capture), else the difference, which the example's
    local frame removes so that every file stands on the character's floor. 0 for a character
    without a file of its own (nothing to compare with)."""
    if character.ground is None:
        return 0.0
    offset = motion_ground(character, motion) - character.ground
    return offset if abs(offset) > CONTACT_HEIGHT_M else 0.0


@dataclass(frozen=True)
class LocalFrame:
    """An example motion's local frame: origin at the base foot's initial position on the motion's
    floor (`ground_offset`: the character's floor unless the file's lies elsewhere; the character's
    floor where its feet stand on the studio's, `Character.lift`), z along the initial body
    orientation (horizontal), y up, x = y × z (right-handed, det = +1)."""

    origin: np.ndarray  # (3,) metres, y = the file's floor above the studio's
    yaw: float  # radians about +Y, 0 = +Z, positive toward +X

    @property
    def matrix(self) -> np.ndarray:
        """(3, 3) columns x, y, z of the frame in world axes."""
        return yaw_matrix(self.yaw)

    def to_local(self, positions: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World (..., 3) positions and (..., 3, 3) rotations expressed in this frame."""
        m = self.matrix
        return (positions - self.origin) @ m, m.T @ rotations


def facing_yaw(character: Character, positions: np.ndarray) -> float:
    """Body orientation estimate in radians from one frame's joint positions (J, 3): the
    horizontal direction left × up, with 'left' the mean of the hip line and the shoulder line."""
    roles = character.roles
    left = (positions[roles["hip_l"]] - positions[roles["hip_r"]]) + (
        positions[roles["upper_arm_l"]] - positions[roles["upper_arm_r"]]
    )
    forward = np.cross(left, UP)
    return float(np.arctan2(forward[0], forward[2]))


def local_frame(
    character: Character, motion: Motion, start: int, base_foot: str, yaw_deg: float | None
) -> LocalFrame:
    """The frame of an example motion whose first frame is `start` (METHOD §3).

    base_foot: "left" or "right"; yaw_deg: the body orientation in degrees, or None for the
    automatic estimate (`facing_yaw` at the first frame).
    """
    positions = character.transforms(motion, [start])[0][0]
    ankle = positions[character.roles["ankle_l" if base_foot == "left" else "ankle_r"]]
    yaw = facing_yaw(character, positions) if yaw_deg is None else np.radians(yaw_deg)
    floor = ground_offset(character, motion) + character.lift
    return LocalFrame(origin=np.array([ankle[0], floor, ankle[2]]), yaw=float(yaw))


def character_of(motion: Motion, sample_frames: int = 24) -> Character:
    """The character of a motion file outside any project: joint roles detected (left and right
    from `sample_frames` evenly spread frames where the names do not tell) and the scale estimated
    from the legs; its rig measured on the motion's frames. Raises RoleError when the roles are not found."""
    frames = np.linspace(0, motion.num_frames - 1, min(sample_frames, motion.num_frames)).round().astype(int)
    sample = Motion(motion.skeleton, motion.translations[frames], motion.euler[frames], motion.frame_time)
    positions = sample.global_positions() if motion.num_frames else None
    roles = detect_roles(motion.skeleton, positions=positions)
    return Character(motion.skeleton, roles, estimate_scale(motion.skeleton, roles).metres_per_unit, motion)
