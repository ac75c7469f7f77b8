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
    The chain runs joint-major (one contiguous (..., 3, 3) block per joint), so every step
    reads and writes contiguous memory instead of a stride of J joints.
    """
    local_rotations = np.ascontiguousarray(np.moveaxis(local_rotations, -3, 0))
    local_translations = np.ascontiguousarray(np.moveaxis(local_translations, -2, 0))
    positions = np.empty(local_translations.shape)
    rotations = np.empty(local_rotations.shape)
    for j, p in enumerate(parents):
        if p < 0:
            positions[j] = local_translations[j]
            rotations[j] = local_rotations[j]
        else:
            positions[j] = positions[p] + np.einsum(
                "...ab,...b->...a", rotations[p], local_translations[j]
            )
            rotations[j] = rotations[p] @ local_rotations[j]
    return (
        np.ascontiguousarray(np.moveaxis(positions, 0, -2)),
        np.ascontiguousarray(np.moveaxis(rotations, 0, -3)),
    )
