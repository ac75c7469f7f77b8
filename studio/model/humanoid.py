"""The character as a Unity humanoid: bone names from the joint roles, a T-pose rest, and each pose
as humanoid local rotations relative to that rest (what VMC receivers put on an avatar).

Receivers (VSeeFace, EVMC4U, VMC4B) treat a bone rotation as relative to the avatar's rest: a
T-pose, Y up, facing +Z, every bone's rest rotation the identity (a VRM-normalised rig). So each
mapped joint gets a constant correction T⁻¹, where T is its world rotation in a T-pose of studio's
own skeleton, and a pose's humanoid world rotation is H = R · T⁻¹ (R the joint's world rotation).
The T-pose is a standing pose (the pose model's average) faced to +Z, with each bone swung by
the shortest arc onto its T-pose direction: spine and head up, arms out sideways, legs down; the
feet keep their standing orientation (flat, toes forward) and a bone with nothing to aim at
follows its parent's swing. Arms hanging at the sides swing out with their palms turned down, as
a T-posed avatar holds them. Offsets between bones come from that T-pose, so an avatar rebuilt
from the rest offsets and the rotations puts every mapped joint where studio's pose has it.

Axes here are studio's (right-handed, Y up; the character's left is +X when it faces +Z); the
VMC sender converts to Unity's left-handed axes. Studio joints between two mapped bones (none in
the Bandai skeleton; CMU's Neck1, LHipJoint) have no humanoid bone: a bone reaching its only child
through them is turned to point at it (`Humanoid.aims`); under the Hips, which has three children,
their motion is lost (CMU takes rebuild within 22 mm, one-to-one skeletons within float precision).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from .character import Character, facing_yaw, yaw_matrix
from .features import Pose

UP, DOWN, LEFT = np.array([0.0, 1.0, 0.0]), np.array([0.0, -1.0, 0.0]), np.array([1.0, 0.0, 0.0])

# Unity HumanBodyBones chains, parent to child: (bone, role, T-pose direction; None keeps the standing one)
_LIMBS = tuple(
    chain for side, name, left in (("l", "Left", LEFT), ("r", "Right", -LEFT)) for chain in (
        ((f"{name}Shoulder", f"clavicle_{side}", left), (f"{name}UpperArm", f"upper_arm_{side}", left),
         (f"{name}LowerArm", f"forearm_{side}", left), (f"{name}Hand", f"hand_{side}", left)),
        ((f"{name}UpperLeg", f"hip_{side}", DOWN), (f"{name}LowerLeg", f"knee_{side}", DOWN),
         (f"{name}Foot", f"ankle_{side}", None), (f"{name}Toes", f"toes_{side}", None)),
    )
)
_SPINE_NAMES = ("Spine", "Chest", "UpperChest")
SAME_PLACE_M = 1e-6  # a bone shorter than this has no direction to aim


@dataclass(frozen=True, eq=False)
class Humanoid:
    """Studio's skeleton mapped onto Unity humanoid bones.

    names:        B Unity bone names (HumanBodyBones), parents before children; names[0] == "Hips".
    joints:       (B,) the studio joint of each bone.
    parents:      (B,) the humanoid parent of each bone, -1 for Hips.
    rest_offsets: (B, 3) metres, each bone's T-pose position relative to its parent (Hips: 0,
                  its position is sent with every pose).
    correction:   (B, 3, 3) T⁻¹, the inverse of the joint's world rotation in the T-pose.
    aims:         (B,) the one humanoid child a bone reaches through joints that are not mapped
                  (CMU's Neck -> Neck1 -> Head), -1 for none: such a bone is turned by the shortest
                  arc to point where the character has that child, so the child lands there.
    """

    names: tuple[str, ...]
    joints: np.ndarray
    parents: np.ndarray
    rest_offsets: np.ndarray
    correction: np.ndarray
    aims: np.ndarray

    def world_rotations(self, positions: np.ndarray, rotations: np.ndarray) -> np.ndarray:
        """Studio world positions (..., J, 3) and rotations (..., J, 3, 3) -> humanoid world
        rotations H = R·T⁻¹ (..., B, 3, 3), aiming bones turned onto their child."""
        world = rotations[..., self.joints, :, :] @ self.correction
        for b in np.flatnonzero(self.aims >= 0):
            c = self.aims[b]
            reach = positions[..., self.joints[c], :] - positions[..., self.joints[b], :]
            world[..., b, :, :] = _shortest_arcs(world[..., b, :, :] @ self.rest_offsets[c], reach) @ world[..., b, :, :]
        return world

    def local_rotations(self, positions: np.ndarray, rotations: np.ndarray) -> np.ndarray:
        """Studio world positions (..., J, 3) and rotations (..., J, 3, 3) -> each bone's rotation
        relative to its humanoid parent, H_parent⁻¹·H (Hips: H, relative to the world) (..., B, 3, 3)."""
        world = self.world_rotations(positions, rotations)
        parent = world[..., np.maximum(self.parents, 0), :, :]
        parent[..., self.parents < 0, :, :] = np.eye(3)
        return np.swapaxes(parent, -1, -2) @ world


def _spine_bones(spine: tuple[int, ...]) -> list[tuple[str, int]]:
    """Spine joints bottom to top -> Spine, Chest, UpperChest (the top one UpperChest when there are more)."""
    if len(spine) <= 3:
        return list(zip(_SPINE_NAMES, spine))
    return [("Spine", spine[0]), ("Chest", spine[1]), ("UpperChest", spine[-1])]


def _chains(character: Character) -> list[list[tuple[str, int, np.ndarray | None]]]:
    """The mapped bones as chains of (name, studio joint, T-pose direction), roles that are absent left out."""
    roles = character.roles
    neck = [("Neck", roles["neck"], UP)] if roles["neck"] != roles["head"] else []
    trunk = [("Hips", roles["pelvis"], UP)] + [(n, j, UP) for n, j in _spine_bones(roles.spine)]
    chains = [trunk + neck + [("Head", roles["head"], UP)]]
    for chain in _LIMBS:
        chains.append([(name, roles[role], aim) for name, role, aim in chain if roles.get(role) is not None])
    return chains


def _shortest_arcs(u: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(..., 3, 3) the smallest rotations taking directions u (..., 3) onto directions d (..., 3):
    I + [w]x + [w]x² / (1 + c) with w = û × d̂, c = û · d̂ (a half turn where they are opposite)."""
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    w, c = np.cross(u, d), np.sum(u * d, axis=-1)
    cross = np.zeros(w.shape + (3,))
    cross[..., 0, 1], cross[..., 0, 2], cross[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    cross -= np.swapaxes(cross, -1, -2)
    opposite = c < -1 + 1e-9
    out = np.eye(3) + cross + cross @ cross / np.where(opposite, 1.0, 1 + c)[..., None, None]
    if opposite.any():
        side = np.cross(u[opposite], np.where(np.abs(u[opposite, :1]) < 0.9, LEFT, UP))
        side /= np.linalg.norm(side, axis=-1, keepdims=True)
        out[opposite] = 2 * side[..., :, None] * side[..., None, :] - np.eye(3)
    return out


def _tip(character: Character, j: int) -> np.ndarray | None:
    """Where a chain's last joint points in its own frame: the mean of its children's offsets and
    End Sites (a hand's fingers, a head's top), or None when it has neither."""
    skeleton = character.skeleton
    ends = [skeleton.end_offsets[e] for e in np.flatnonzero(skeleton.end_sites == j)]
    offsets = [skeleton.offsets[c] for c in skeleton.children(j)] + ends
    mean = np.mean(offsets, axis=0) if offsets else None
    return None if mean is None or np.linalg.norm(mean) * character.metres_per_unit < SAME_PLACE_M else mean


def humanoid(character: Character, standing: Pose) -> Humanoid:
    """Map `character` onto the Unity humanoid, its T-pose built from `standing`, one standing
    pose (world positions (J, 3) metres, world and local rotations (J, 3, 3)), e.g. the pose model's
    average."""
    face = yaw_matrix(facing_yaw(character, standing.global_positions)).T
    upright = face @ standing.global_rotations  # faced to +Z
    chains = _chains(character)
    tpose: dict[int, np.ndarray] = {}
    for chain in chains:
        for i, (_, j, aim) in enumerate(chain):
            steps = [standing.global_positions[k] - standing.global_positions[j] for _, k, _ in chain[i + 1:]]
            step = next((v for v in steps if np.linalg.norm(v) > SAME_PLACE_M), None)  # CMU's LowerBack sits on Hips
            tip = _tip(character, j) if step is None else standing.global_rotations[j].T @ step
            if aim is None:
                swing = np.eye(3)
            elif tip is None:
                before = chain[i - 1][1] if i else None
                swing = np.eye(3) if before is None else tpose[before] @ upright[before].T
            else:
                swing = _shortest_arcs(upright[j] @ tip, aim)
            tpose[j] = swing @ upright[j]
    return _assemble(character, standing, chains, tpose)


def _assemble(character: Character, standing: Pose, chains, tpose: dict[int, np.ndarray]) -> Humanoid:
    """The Humanoid of `chains` with T-pose world rotations `tpose` (studio joint -> (3, 3)); the
    joints that are not mapped keep their standing local rotations."""
    skeleton = character.skeleton
    offsets = character.rest_translations
    world = np.zeros((skeleton.num_joints, 3, 3))
    positions = np.zeros((skeleton.num_joints, 3))
    for j, p in enumerate(skeleton.parents):
        above = np.eye(3) if p < 0 else world[p]
        world[j] = tpose.get(j, above @ standing.local_rotations[j])
        positions[j] = offsets[j] if p < 0 else positions[p] + world[p] @ offsets[j]
    bones = sorted((j, name) for chain in chains for name, j, _ in chain)
    joints = np.array([j for j, _ in bones])
    index = {j: b for b, j in enumerate(joints)}
    parents = []
    for j in joints:
        p = skeleton.parents[j]
        while p >= 0 and p not in index:
            p = skeleton.parents[p]
        parents.append(index.get(p, -1))
    parents = np.array(parents)
    rest = np.where(parents[:, None] >= 0, positions[joints] - positions[joints[np.maximum(parents, 0)]], 0.0)
    aims = np.full(len(joints), -1)
    for b in range(len(joints)):
        children = np.flatnonzero(parents == b)
        if len(children) == 1 and skeleton.parents[joints[children[0]]] != joints[b]:
            aims[b] = children[0]
    return Humanoid(tuple(name for _, name in bones), joints, parents, rest,
                    np.swapaxes(world[joints], -1, -2), aims)
