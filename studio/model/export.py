"""Poses back to a BVH-ready Motion on the character's skeleton."""
from __future__ import annotations

import numpy as np

from studio.motion.motion import Motion
from studio.motion.rotations import matrix_to_euler
from studio.motion.skeleton import POSITION_CHANNELS

from .character import Character


def poses_to_motion(character: Character, positions: np.ndarray, rotations: np.ndarray, frame_time: float) -> Motion:
    """World joint positions (F, J, 3) metres and rotations (F, J, 3, 3) -> Motion in file units.

    Local rotations are parent⁻¹ · world; joints with position channels get their local
    translation from the positions (the root and the pelvis move), the others keep their offset.
    Each joint's Euler angles are in its own channel order, so the file is the character's own.
    """
    skeleton = character.skeleton
    parents = skeleton.parents
    units = np.asarray(positions, dtype=float) / character.metres_per_unit
    local = np.array(rotations, dtype=float)
    translations = np.broadcast_to(skeleton.offsets, units.shape).copy()
    for j, p in enumerate(parents):
        moves = any(c in POSITION_CHANNELS for c in skeleton.channels[j])
        if p < 0:
            if moves:
                translations[:, j] = units[:, j]
            continue
        parent_rot = rotations[:, p]
        local[:, j] = np.swapaxes(parent_rot, -1, -2) @ rotations[:, j]
        if moves:
            translations[:, j] = np.einsum("fba,fb->fa", parent_rot, units[:, j] - units[:, p])
    euler = matrix_to_euler(local, [skeleton.rotation_order(j) for j in range(skeleton.num_joints)])
    return Motion(skeleton, translations, euler, float(frame_time))
