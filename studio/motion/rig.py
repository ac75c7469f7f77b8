"""A rig: a skeleton with its joint roles and the anatomical frame of each joint that retargeting
carries over, which says how the joint's own axes sit on the body part whatever the rest pose.

Rest poses do not mean the same thing on every rig: CMU and Mixamo rest in a T-pose with every joint
frame aligned with the body; Bandai's zero-rotation pose lays every bone along ±X, its joint frames
set by the authoring tool. So each anchor (the roles, and the chest: the joint the neck and the arms
leave) and each joint between two anchors gets a frame W = [bone, reference ⊥ bone, bone × reference]
built from world joint positions, and C = mean over frames of Gᵀ W: the same body-part frame in the
joint's local axes, measured on the rest pose (one frame, G = I) when it stands like a body (a T-,
A- or I-pose: `rests_as_a_body`), else on the frames of a motion (`make_rig(..., motion)`). The
trunk's bones (pelvis, chest, neck) are always its rest pose's, carried by its frames: its children
sit still in them.

| joint | bone toward | reference |
|---|---|---|
| pelvis | the chest | right hip → left hip |
| chest | the neck (the chest from the pelvis, when the neck sits on it) | right → left clavicle (upper arm, when the clavicles sit on the chest) |
| neck | the head | the chest's left |
| clavicle | the upper arm | the chest's forward |
| thigh, shin / upper arm, forearm | knee, ankle / elbow, hand | the knee's / elbow's hinge axis |
| ankle | the toes | the knee's hinge axis |
| between two anchors | the next joint down | the upper anchor's reference |
| hand, head, toes | — (their parent anchor's C: their rotation relative to it carries over) | |

The hinge axis is n = unit(thigh × shin) (upper arm × forearm) in the thigh's (upper arm's) and the
shin's (forearm's) axes, averaged over the frames bent more than `HINGE_BEND_DEG`; with fewer, it is
bone × ∓forward of the rest pose (knees bend back, elbows forward). retarget.py pairs two rigs' joints
through C: G_target · C_target = G_source · C_source.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from .motion import Motion
from .roles import ROLES, JointRoles, detect_roles
from .skeleton import Skeleton

ANCHORS = ROLES[:1] + ("chest",) + ROLES[1:]
"""The joints retargeting carries over, parents before children."""
HINGE_BEND_DEG = 15.0
"""A knee or elbow bent more than this tells its hinge axis."""
_MIN_BENT_FRAMES = 5
_INHERIT = {"head": "neck", "neck": "chest", "chest": "pelvis", "clavicle_l": "chest", "clavicle_r": "chest"} | {
    f"{a}_{s}": f"{b}_{s}" for s in "lr" for a, b in (("hand", "forearm"), ("ankle", "knee"), ("toes", "ankle"),
                                                      ("upper_arm", "clavicle"), ("knee", "hip"), ("forearm", "upper_arm"))}
"""anchor -> the anchor whose C it takes when it has no frame of its own."""


def anchor_joints(roles: JointRoles) -> dict[str, int]:
    """Anchor -> joint index: the roles found, and the chest (the top of the spine, when it has joints)."""
    joints = dict(roles.index)
    if roles.spine:
        joints["chest"] = roles.spine[-1]
    return {a: joints[a] for a in ANCHORS if a in joints}


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-300)


def _frames(bone: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F, 3, 3) columns bone, reference ⊥ bone, bone × reference from (F, 3) vectors, and (F,) where
    both are well defined."""
    size = np.linalg.norm(bone, axis=-1)
    b = _unit(bone)
    r = reference - np.sum(reference * b, axis=-1, keepdims=True) * b
    valid = (size > 1e-9) & (np.linalg.norm(r, axis=-1) > 1e-6 * np.maximum(np.linalg.norm(reference, axis=-1), 1e-300))
    r = _unit(r)
    return np.stack([b, r, np.cross(b, r)], axis=-1), valid


def _hinge(positions: np.ndarray, world: np.ndarray, top: int, mid: int, end: int) -> tuple[np.ndarray, np.ndarray] | None:
    """The hinge axis of joint `mid` in the local axes of `top` and of `mid`: unit((mid - top) × (end - mid))
    over the frames bent more than HINGE_BEND_DEG, averaged; None with fewer than a few such frames."""
    upper, lower = _unit(positions[:, mid] - positions[:, top]), _unit(positions[:, end] - positions[:, mid])
    cross = np.cross(upper, lower)
    bent = np.sum(upper * lower, axis=-1) < np.cos(np.radians(HINGE_BEND_DEG))
    if bent.sum() < _MIN_BENT_FRAMES:
        return None
    n = _unit(cross[bent])
    return tuple(_unit(np.einsum("fba,fb->a", world[bent, j], n)) for j in (top, mid))


@dataclass(frozen=True, eq=False)
class Rig:
    """skeleton, roles, and frames: joint index -> (3, 3) C, its anatomical frame in its local axes,
    for every anchor and every joint between two anchors (module docstring)."""

    skeleton: Skeleton
    roles: JointRoles
    frames: dict[int, np.ndarray]

    @property
    def anchors(self) -> dict[str, int]:
        return anchor_joints(self.roles)


def rests_as_a_body(skeleton: Skeleton, roles: JointRoles) -> bool:
    """Whether the rest pose stands like a body (a T-, A- or I-pose): both thighs within 45° of
    straight down from the pelvis to the chest, neither upper arm more than 30° above horizontal nor
    across to the other side. Such a rig's frames come from its rest pose alone, the same whichever
    motion it carries."""
    rest, joints = skeleton.rest_positions(), anchor_joints(roles)
    up = _unit(rest[joints.get("chest", joints["neck"])] - rest[joints["pelvis"]])
    left = _unit(np.cross(up, np.cross(rest[joints["hip_l"]] - rest[joints["hip_r"]], up)))
    for s, sign in (("l", 1.0), ("r", -1.0)):
        thigh = _unit(rest[joints[f"knee_{s}"]] - rest[joints[f"hip_{s}"]])
        arm = _unit(rest[joints[f"forearm_{s}"]] - rest[joints[f"upper_arm_{s}"]])
        if thigh @ -up < np.cos(np.radians(45.0)) or arm @ up > np.sin(np.radians(30.0)) or sign * (arm @ left) < -0.5:
            return False
    return True


class _Builder:
    """World frames W (F, 3, 3) anchor by anchor, and their C = mean Gᵀ W (on the rest pose: G = I)."""

    def __init__(self, skeleton: Skeleton, roles: JointRoles, motion: Motion | None):
        self.skeleton, self.joints = skeleton, anchor_joints(roles)
        self.rest = skeleton.rest_positions()[None]
        if motion is None:
            self.positions, self.world = self.rest, np.eye(3)[None, None].repeat(skeleton.num_joints, 1)
        else:
            self.positions, self.world = motion.global_transforms()
        self.scale = max(np.ptp(self.rest[0], axis=0).max(), 1e-12)
        self.W: dict[str, np.ndarray] = {}
        self.C: dict[int, np.ndarray] = {}

    def bone(self, top: str, bottom: str, rest: bool = False) -> np.ndarray:
        """(F, 3) (rest: (1, 3)) from anchor top to anchor bottom; zeros when either is missing."""
        positions = self.rest if rest else self.positions
        if top not in self.joints or bottom not in self.joints:
            return np.zeros_like(positions[:, 0])
        return positions[:, self.joints[bottom]] - positions[:, self.joints[top]]

    def carried(self, anchor: str, rest_vector: np.ndarray) -> np.ndarray:
        """(F, 3) a vector of the rest pose (= of the joint's local axes) carried by the anchor's frames."""
        return self.world[:, self.joints[anchor]] @ rest_vector

    def longest(self, *bones: np.ndarray) -> np.ndarray:
        """The first of `bones` that is not of zero length (in its first frame)."""
        return next((b for b in bones if np.linalg.norm(b[0]) > 1e-6 * self.scale), bones[-1])

    def set(self, joint: int, bone: np.ndarray, reference: np.ndarray, anchor: str | None = None) -> None:
        """C of `joint` from its world frames (one row: the rest pose, G = I); `anchor` keeps its world
        frames W = G C over the motion for the joints below."""
        frames, valid = _frames(bone, reference)
        if valid.any():
            world = self.world[valid, joint] if len(frames) > 1 else np.eye(3)[None]
            self.C[joint] = Rotation.from_matrix(np.swapaxes(world, -1, -2) @ frames[valid]).mean().as_matrix()
            if anchor is not None:
                self.W[anchor] = self.world[:, joint] @ self.C[joint]


def make_rig(skeleton: Skeleton, roles: JointRoles | None = None, motion: Motion | None = None,
             measure: bool | None = None) -> Rig:
    """The Rig of `skeleton` (roles detected when not given: RoleError when they cannot be), its frames
    measured on the frames of `motion` (on this skeleton) where `measure` (default: unless the rest
    pose stands like a body), else on the rest pose (module docstring)."""
    roles = detect_roles(skeleton) if roles is None else roles
    if motion is not None and not motion.skeleton.same_layout(skeleton):
        raise ValueError("the motion is not on this skeleton")
    measure = not rests_as_a_body(skeleton, roles) if measure is None else measure
    b = _Builder(skeleton, roles, motion if measure else None)
    joints = b.joints
    # the trunk's bones on the rest pose (its children sit still in its frames), carried by its frames
    up = b.longest(b.bone("pelvis", "chest", True), b.bone("pelvis", "neck", True))[0]
    b.set(joints["pelvis"], b.carried("pelvis", up), b.carried("pelvis", b.bone("hip_r", "hip_l", True)[0]), "pelvis")
    rest_left = b.bone("clavicle_r", "clavicle_l", True)
    left = b.bone("clavicle_r", "clavicle_l") if np.linalg.norm(rest_left) > 1e-6 * b.scale \
        else b.bone("upper_arm_r", "upper_arm_l")  # clavicles on the chest: the shoulders, as they go
    if "chest" in joints:
        b.set(joints["chest"], b.carried("chest", b.longest(b.bone("chest", "neck", True), up[None])[0]), left, "chest")
    chest = b.W.get("chest", b.W.get("pelvis"))
    if chest is not None:
        b.set(joints["neck"], b.carried("neck", b.bone("neck", "head", True)[0]), chest[..., 1], "neck")
    for s in "lr":
        if f"clavicle_{s}" in joints and chest is not None:
            b.set(joints[f"clavicle_{s}"], b.bone(f"clavicle_{s}", f"upper_arm_{s}"), -chest[..., 2])
        forward = {"hip": -b.W["pelvis"][..., 2] if "pelvis" in b.W else up,
                   "upper_arm": -chest[..., 2] if chest is not None else up}
        for top, mid, end, sign in (("hip", "knee", "ankle", -1.0), ("upper_arm", "forearm", "hand", 1.0)):
            names = [f"{r}_{s}" for r in (top, mid, end)]
            upper, lower = b.bone(names[0], names[1]), b.bone(names[1], names[2])
            hinge = None if motion is None else _hinge(b.positions, b.world, *(joints[n] for n in names))
            if hinge is None:  # the rest pose's: bone × ∓forward, in rest axes (= local axes)
                rest_hinge = np.cross(upper[0], sign * forward[top][0])
                hinge = (b.world[0, joints[names[0]]].T @ rest_hinge,) * 2
            world_hinges = [np.einsum("fab,b->fa", b.world[:, joints[n]], h) for n, h in zip(names[:2], hinge)]
            b.set(joints[names[0]], upper, world_hinges[0])
            b.set(joints[names[1]], lower, world_hinges[1])
            if top == "hip" and f"toes_{s}" in joints:
                b.set(joints[f"ankle_{s}"], b.bone(f"ankle_{s}", f"toes_{s}"), world_hinges[1])
    _between(b, roles)
    for anchor in ANCHORS:  # anchors without a frame of their own take their parent anchor's
        if anchor in joints and joints[anchor] not in b.C:
            parent = _INHERIT.get(anchor)
            while parent is not None and (parent not in joints or joints[parent] not in b.C):
                parent = _INHERIT.get(parent)
            b.C[joints[anchor]] = np.eye(3) if parent is None else b.C[joints[parent]]
    return Rig(skeleton, roles, b.C)


def _between(b: _Builder, roles: JointRoles) -> None:
    """C of each joint strictly between two anchors: bone toward the next joint down, reference the
    upper anchor's reference (the pelvis' or the chest's left)."""
    parents, anchors = b.skeleton.parents, {j: a for a, j in b.joints.items()}
    for anchor, j in b.joints.items():
        child, k = j, int(parents[j])
        chain = []
        while k >= 0 and k not in anchors:
            chain.append((k, child))
            child, k = k, int(parents[k])
        if k < 0 or not chain:
            continue
        upper = b.W.get(anchors[k]) if anchors[k] in b.W else b.W.get("chest", b.W.get("pelvis"))
        if upper is None:
            continue
        for joint, below in chain:
            b.set(joint, b.positions[:, below] - b.positions[:, joint], upper[..., 1])
            if joint not in b.C:
                b.C[joint] = b.C.get(k, np.eye(3))
