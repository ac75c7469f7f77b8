"""Motion: a skeleton's local channels over frames, as arrays."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .kinematics import forward_kinematics
from .rotations import euler_to_matrix
from .skeleton import Skeleton


@dataclass(eq=False)
class Motion:
    """Frames of local joint transforms, in the file's units and axes.

    translations: (F, J, 3) local translation of each joint (its offset, with position
                  channels replacing the components they carry).
    euler:        (F, J, 3) local rotation in degrees, in each joint's `rotation_order`.
    frame_time:   seconds per frame, the float in the file (never rounded to an fps).
    warnings:     problems found while reading that did not stop it (e.g. a frame-count mismatch).
    """

    skeleton: Skeleton
    translations: np.ndarray
    euler: np.ndarray
    frame_time: float
    warnings: list[str] = field(default_factory=list)

    @property
    def num_frames(self) -> int:
        return int(self.translations.shape[0])

    @property
    def rotation_orders(self) -> list[str]:
        return [self.skeleton.rotation_order(j) for j in range(self.skeleton.num_joints)]

    def local_rotations(self) -> np.ndarray:
        """(F, J, 3, 3) local rotation matrices."""
        return euler_to_matrix(self.euler, self.rotation_orders)

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """World positions (F, J, 3) and rotations (F, J, 3, 3) of every joint."""
        return forward_kinematics(self.local_rotations(), self.translations, self.skeleton.parents)

    def global_positions(self) -> np.ndarray:
        """(F, J, 3) float64 world joint positions, file units and axes."""
        return self.global_transforms()[0]

    def end_site_positions(self) -> np.ndarray:
        """(F, E, 3) world positions of the End Sites."""
        positions, rotations = self.global_transforms()
        parents = self.skeleton.end_sites
        return positions[:, parents] + np.einsum(
            "feab,eb->fea", rotations[:, parents], self.skeleton.end_offsets
        )

    def slice(self, start: int, stop: int) -> "Motion":
        """Frames [start, stop) as a new motion sharing the skeleton."""
        return Motion(
            self.skeleton, self.translations[start:stop].copy(), self.euler[start:stop].copy(),
            self.frame_time,
        )
