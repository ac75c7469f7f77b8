"""A take exported onto another rig (a BVH file's skeleton), its feet on the floor: retargeting (motion/retarget.py) scales
the pelvis path by the leg length, but hips, ankles and toes sit elsewhere on another body, so a
planted foot would float or sink. Where the take's foot is on the ground (`Tracks.on_ground`: its
ankle or toes within 3 cm of their lowest in the take; a running foot rolls too fast to count as
still), the target's foot is put at the take's foot height times the leg-length ratio k:

- foot height: the lower of the ankle and the toes joints, in metres above y = 0;
- Δ_side(f) = k · h_take(f) − h_target(f) on those frames, interpolated in time between them
  (held before the first and after the last), so the correction never jumps;
- the body moves up by s(f) = min(Δ_l, Δ_r) (the pelvis, and every joint with it), the foot that
  needs more is raised by the rest, Δ − s ≥ 0, by the two-bone leg IK (legs.py: the knee keeps its
  swivel about the hip–ankle axis; thigh and shin turn by the shortest arc onto their new
  directions), its orientation kept; a raise never asks a leg for more reach than it had. Off the
  ground the raise fades out over `FADE_S`, so a swing or a kick keeps its leg's shape.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.retarget import map_roles, retarget
from studio.motion.roles import RoleError
from studio.motion.rotations import matrix_to_euler

from .character import Character, character_of
from .legs import _unit, solve_knee, swivel_angle
from .tracks import Tracks

DOWN = np.array([0.0, -1.0, 0.0])
FADE_S = 0.25
"""Seconds over which a foot's raise fades out after it leaves the ground (and in before it lands)."""


def foot_heights(character: Character, positions: np.ndarray) -> np.ndarray:
    """(F, 2) the lower of ankle and toes (left, right), metres, from (F, J, 3) positions in metres."""
    out = []
    for side in "lr":
        joints = [character.roles[f"ankle_{side}"]] + [j for j in [character.roles.get(f"toes_{side}")] if j is not None]
        out.append(positions[:, joints, 1].min(axis=1))
    return np.stack(out, axis=1)


def contacts(character: Character, motion: Motion) -> np.ndarray:
    """(F, 2) bool: the take's left and right foot on the ground (`Tracks.on_ground`)."""
    tracks = Tracks.of(character, motion)
    return np.stack([tracks.on_ground(side) for side in "lr"], axis=1)


def _spread(values: np.ndarray, where: np.ndarray) -> np.ndarray:
    """(F,) `values` kept where `where`, linearly interpolated in frame number between, held at the ends;
    zeros where `where` is never true."""
    frames = np.flatnonzero(where)
    if not len(frames):
        return np.zeros(len(values))
    return np.interp(np.arange(len(values)), frames, values[frames])


def _near(where: np.ndarray, frames: float) -> np.ndarray:
    """(F,) 1 on the frames of `where`, falling linearly to 0 at `frames` frames from the nearest one."""
    marked = np.flatnonzero(where)
    if not len(marked):
        return np.zeros(len(where))
    index = np.arange(len(where))
    after = np.searchsorted(marked, index).clip(0, len(marked) - 1)
    before = (after - 1).clip(0)
    distance = np.minimum(np.abs(marked[after] - index), np.abs(marked[before] - index))
    return np.clip(1.0 - distance / max(frames, 1e-9), 0.0, 1.0)


def _turns(old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """(N, 3, 3) the shortest rotations taking the directions `old` (N, 3) onto `new` (N, 3)."""
    old, new = _unit(old), _unit(new)
    axis = np.cross(old, new)
    angle = np.arctan2(np.linalg.norm(axis, axis=-1), np.sum(old * new, axis=-1))
    return Rotation.from_rotvec(_unit(axis + 1e-300) * angle[:, None]).as_matrix()


def ground_feet(take: Motion, character: Character, out: Motion, target: Character, scale: float) -> Motion:
    """`out` (the take retargeted onto `target`) with its feet at the take's foot height times
    `scale` (target / take leg length, metres) where the take's feet are on the ground (module docstring)."""
    planted = contacts(character, take)
    want = foot_heights(character, take.global_positions() * character.metres_per_unit) * scale
    positions, world = out.global_transforms()
    mpu, skeleton = target.metres_per_unit, target.skeleton
    have = foot_heights(target, positions * mpu)
    delta = np.stack([_spread(want[:, i] - have[:, i], planted[:, i]) for i in range(2)], axis=1)
    lift = delta.min(axis=1)  # metres: the whole body
    positions = positions + np.array([0.0, 1.0, 0.0]) * (lift[:, None, None] / mpu)
    local = out.local_rotations()
    pelvis = target.roles["pelvis"]
    down, forward = world[:, pelvis] @ DOWN, world[:, pelvis] @ np.array([0.0, 0.0, 1.0])
    for i, side in enumerate("lr"):
        hip, knee, ankle, _ = target.roles.leg(side)
        raise_by = (delta[:, i] - lift) * _near(planted[:, i], FADE_S / take.frame_time) / mpu
        if not np.any(raise_by > 1e-9):
            continue
        hip_p, knee_p, ankle_p = positions[:, hip], positions[:, knee], positions[:, ankle]
        swivel = swivel_angle(hip_p, knee_p, ankle_p, forward, down, forward)  # a straight knee faces forward
        goal = ankle_p + np.array([0.0, 1.0, 0.0]) * raise_by[:, None]
        thigh, shin = (np.linalg.norm(skeleton.offsets[j]) for j in (knee, ankle))
        new_knee, new_ankle, _ = solve_knee(hip_p, goal, swivel, thigh, shin, down, forward)
        thigh_world = _turns(knee_p - hip_p, new_knee - hip_p) @ world[:, hip]
        shin_world = _turns(ankle_p - knee_p, new_ankle - new_knee) @ world[:, knee]
        parent = skeleton.parents[hip]
        local[:, hip] = np.swapaxes(world[:, parent], -1, -2) @ thigh_world
        local[:, knee] = np.swapaxes(thigh_world, -1, -2) @ shin_world
        local[:, ankle] = np.swapaxes(shin_world, -1, -2) @ world[:, ankle]
    translations = out.translations.copy()
    translations[:, skeleton.mover(pelvis), 1] += lift / mpu  # the joints above it hold no rotation
    euler = matrix_to_euler(local, [skeleton.rotation_order(j) for j in range(skeleton.num_joints)])
    return Motion(skeleton, translations, euler, out.frame_time)


def retarget_take(take: Motion, character: Character, target: Character) -> Motion:
    """A take on the project's character played on another rig (`target`, e.g. `character_of` a BVH
    file): mapped by joint roles (retarget.py), in the target's proportions, channel orders and units,
    the feet on the floor where the take's are (module docstring)."""
    mapping = map_roles(character.rig, target.rig)
    scale = mapping.scale * target.metres_per_unit / character.metres_per_unit
    return ground_feet(take, character, retarget(take, mapping), target, scale)


def target_rig(path) -> Character:
    """The rig of a BVH file to play takes on: its skeleton, joint roles and scale, measured on its
    frames. Raises ValueError (BVHError, or naming the file when its roles are not found)."""
    motion = bvh.load(path)
    try:
        return character_of(motion)
    except RoleError as error:
        raise ValueError(f"{path}: {error}") from None
