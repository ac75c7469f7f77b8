"""Forward kinematics over all frames at once."""
from __future__ import annotations

import numpy as np


def forward_kinematics(
    local_rotations: np.ndarray, local_translations: np.ndarray, parents: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """World positions and rotations of every joint.

    local_rotations:    (..., J, 3, 3) rotation of each joint relative to its parent.
    local_translations: (..., J, 3) position of each joint in its parent's frame.
    parents:            (J,) parent index, -1 for a root; parents precede children.
    Returns positions (..., J, 3) and rotations (..., J, 3, 3):
    G_j = G_parent · [R_j | t_j], so p_j = p_parent + R_parent · t_j.
    """
    positions = np.empty(local_translations.shape)
    rotations = np.empty(local_rotations.shape)
    for j, p in enumerate(parents):
        if p < 0:
            positions[..., j, :] = local_translations[..., j, :]
            rotations[..., j, :, :] = local_rotations[..., j, :, :]
        else:
            parent_rot = rotations[..., p, :, :]
            positions[..., j, :] = positions[..., p, :] + np.einsum(
                "...ab,...b->...a", parent_rot, local_translations[..., j, :]
            )
            rotations[..., j, :, :] = parent_rot @ local_rotations[..., j, :, :]
    return positions, rotations
