"""The shape of the drawn character: a capsule per bone, a ball per limb joint, capsules past the last
joints for the head, hands and feet, with their radii from the joint roles (Qt-free, pure numpy).

A `BodyShape` lists capsules as pairs of points in an extended point array: the J joint positions,
then for each of T tips (a joint pushed on along its parent bone: the skull past the head joint, the
palm past the wrist, the toe tip past the toes) its start and its end point. A ball is a capsule
whose two points are the same. `capsules(positions)` gives each capsule's two end points for a pose.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from studio.model.character import Character

LEG_LENGTH = 0.8
"""Hip-knee-ankle length (metres) the radii below are written for; other characters scale by theirs."""
BONE_RADII = {  # role of a bone's child joint -> radius at its parent end, at its child end (metres)
    "hip": (0.10, 0.085), "spine": (0.105, 0.115), "neck": (0.11, 0.06), "head": (0.05, 0.05),
    "clavicle": (0.06, 0.055), "upper_arm": (0.055, 0.052), "forearm": (0.05, 0.04), "hand": (0.04, 0.032),
    "knee": (0.075, 0.052), "ankle": (0.05, 0.038), "toes": (0.038, 0.03),
}
OTHER_BONE = 0.5
"""A bone with no role (a finger, a second neck joint) goes on with its parent bone's end radius, at
most this share of its own length (and at least 1 cm)."""
TIPS = {  # role -> start and end along the bone's direction past the joint (metres), radii at both ends
    "head": (0.05, 0.13, 0.085, 0.085), "hand": (0.0, 0.08, 0.034, 0.028), "toes": (0.0, 0.05, 0.03, 0.026),
}
JOINT_BALL = 1.1
"""A limb joint's ball, as a share of the widest bone end it joins."""
STICK_BONE, STICK_JOINT = 0.011, 0.02
"""Radii (metres at LEG_LENGTH) of the stick figure's bones and joint dots."""
LEFT, CENTRE, RIGHT = -1, 0, 1


@dataclass(frozen=True)
class BodyShape:
    """Capsules over an extended point array (J joints, T tip starts, T tip ends).

    starts, ends: (N,) indices into the extended points (equal for a ball).
    radii:        (N, 2) metres at the start and at the end.
    joints:       (N,) the joint each capsule belongs to (a bone's lower joint, a tip's joint).
    sides:        (N,) LEFT, CENTRE or RIGHT, for the left/right tint.
    balls:        (N,) bool, True for joint balls (drawn a shade darker).
    tips:         (T, 2) int: the joint and the joint before it (the bone's direction); with
    tip_offsets:  (T, 2) metres along that direction past the joint, the tip's start and end.
    contacts:     (C,) extended-point indices that cast the soft contact shadow.
    """

    starts: np.ndarray
    ends: np.ndarray
    radii: np.ndarray
    joints: np.ndarray
    sides: np.ndarray
    balls: np.ndarray
    tips: np.ndarray
    tip_offsets: np.ndarray
    contacts: np.ndarray

    @property
    def count(self) -> int:
        return len(self.starts)

    def points(self, positions: np.ndarray) -> np.ndarray:
        """(J + 2T, 3): the joint positions (J, 3), then the tips' start and end points of this pose."""
        positions = np.asarray(positions, dtype=float)
        if not len(self.tips):
            return positions
        joint = positions[self.tips[:, 0]]
        direction = joint - positions[self.tips[:, 1]]
        direction /= np.maximum(np.linalg.norm(direction, axis=1, keepdims=True), 1e-9)
        tips = joint[None] + direction[None] * self.tip_offsets.T[:, :, None]  # (2, T, 3)
        return np.concatenate([positions, tips.reshape(-1, 3)])

    def capsules(self, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each capsule's start and end points, (N, 3) each, for joint positions (J, 3)."""
        points = self.points(positions)
        return points[self.starts], points[self.ends]

    def outline(self, positions: np.ndarray) -> np.ndarray:
        """(4N, 3) points bounding the capsules of a pose (their box is the drawn body's)."""
        starts, ends = self.capsules(positions)
        r0, r1 = self.radii[:, :1], self.radii[:, 1:]
        return np.concatenate([starts - r0, starts + r0, ends - r1, ends + r1])


def _role_of(character: Character) -> dict[int, str]:
    """Joint -> the role family of the bone that ends at it (hip, knee, spine, ...)."""
    roles = character.roles
    family = {j: role.rsplit("_", 1)[0] if role[-2:] in ("_l", "_r") else role for role, j in roles.index.items()}
    family.update({j: "spine" for j in roles.spine})
    return family


def _sides(character: Character) -> np.ndarray:
    """(J,) LEFT / RIGHT for each side's leg and arm (from where they leave the pelvis or the spine
    down to the toes and fingers), else CENTRE."""
    parents, roles = character.skeleton.parents, character.roles
    trunk = {roles["pelvis"], roles["neck"], *roles.spine}
    side = np.full(len(parents), CENTRE)
    for value, suffix in ((LEFT, "l"), (RIGHT, "r")):
        for top in (roles.get(f"hip_{suffix}"), roles.get(f"clavicle_{suffix}") or roles.get(f"upper_arm_{suffix}")):
            j = top
            while j is not None and j >= 0 and j not in trunk:  # up to the trunk: CMU's LHipJoint is the leg's
                side[j] = value
                j = int(parents[j])
    for j in range(len(parents)):  # parents precede children
        if side[j] == CENTRE and parents[j] >= 0 and side[parents[j]] != CENTRE:
            side[j] = side[parents[j]]
    return side


def body_shape(character: Character, hidden=(), sticks: bool = False) -> BodyShape:
    """The shaded body of a character (or, with `sticks`, its stick figure: thin bones and dots);
    `hidden` joints (those above the pelvis) and their bones are left out."""
    parents = character.skeleton.parents
    lengths = np.linalg.norm(character.rest_translations, axis=1)
    roles = character.roles
    leg = sum(lengths[roles[f"{r}_l"]] for r in ("knee", "ankle"))
    scale = leg / LEG_LENGTH if leg > 0 else 1.0
    hidden = set(int(h) for h in hidden)
    family, side = _role_of(character), _sides(character)
    starts, ends, radii, joints, balls = [], [], [], [], []

    def add(a: int, b: int, r0: float, r1: float, joint: int, ball: bool = False) -> None:
        starts.append(a), ends.append(b), radii.append((r0 * scale, r1 * scale)), joints.append(joint)
        balls.append(ball)

    shown = [j for j in range(len(parents)) if j not in hidden]
    end_radius: dict[int, float] = {}  # joint -> radius at the end of the bone reaching it
    for j in shown:
        p = int(parents[j])
        if p < 0 or p in hidden or lengths[j] < 1e-9:
            continue
        if sticks:
            add(p, j, STICK_BONE, STICK_BONE, j)
            continue
        r0, r1 = BONE_RADII.get(family.get(j), (None, None))
        if r0 is None:
            before = end_radius.get(p, BONE_RADII.get(family.get(p), (0.03, 0.03))[1])
            r0 = r1 = min(before, max(OTHER_BONE * lengths[j] / scale, 0.01))
        end_radius[j] = r1
        add(p, j, r0, r1, j)
    tips = [] if sticks else [(j, role) for role in TIPS for j in (roles.get(role + s) for s in ("", "_l", "_r"))
                              if j is not None and j not in hidden and parents[j] >= 0]
    for t, (j, role) in enumerate(tips):
        add(len(parents) + t, len(parents) + len(tips) + t, *TIPS[role][2:], j)
    joint_radius = np.zeros(len(parents))
    for a, b, (r0, r1) in zip(starts, ends, radii):
        for j, r in ((a, r0), (b, r1)):
            if j < len(parents):
                joint_radius[j] = max(joint_radius[j], r)
    for j in shown:
        if sticks:
            add(j, j, STICK_JOINT, STICK_JOINT, j, True)
        elif side[j] != CENTRE and joint_radius[j] > 0:
            r = JOINT_BALL * joint_radius[j] / scale
            add(j, j, r, r, j, True)
    tip_ends = range(len(parents) + len(tips), len(parents) + 2 * len(tips))
    joints = np.array(joints, dtype=int)
    return BodyShape(np.array(starts, dtype=int), np.array(ends, dtype=int), np.array(radii, dtype=float),
                     joints, side[joints], np.array(balls, dtype=bool),
                     np.array([(j, parents[j]) for j, _ in tips], dtype=int).reshape(-1, 2),
                     np.array([TIPS[role][:2] for _, role in tips], dtype=float).reshape(-1, 2) * scale,
                     np.array(shown + list(tip_ends), dtype=int))
