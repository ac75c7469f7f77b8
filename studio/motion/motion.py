"""Motion: a skeleton's local channels over frames, as arrays."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .kinematics import forward_kinematics
from .rotations import euler_to_matrix
from .skeleton import Skeleton

# Frames per block when chaining transforms: bounds the (block, J, 3, 3) temporaries to a few
# megabytes (they stay in cache) instead of several times the motion's own size.
FK_BLOCK_FRAMES = 4096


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

    def local_rotations(self, frames=slice(None)) -> np.ndarray:
        """(F, J, 3, 3) local rotation matrices of every frame, or (N, J, 3, 3) of `frames` (an
        index array or a slice)."""
        return euler_to_matrix(self.euler[frames], self.rotation_orders)

    def _global_blocks(self):
        """(start, stop, positions, rotations) of `forward_kinematics` over blocks of frames."""
        orders, parents = self.rotation_orders, self.skeleton.parents
        for start in range(0, self.num_frames, FK_BLOCK_FRAMES):
            stop = min(start + FK_BLOCK_FRAMES, self.num_frames)
            local = euler_to_matrix(self.euler[start:stop], orders)
            yield start, stop, *forward_kinematics(local, self.translations[start:stop], parents)

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """World positions (F, J, 3) and rotations (F, J, 3, 3) of every joint."""
        positions = np.empty(self.translations.shape)
        rotations = np.empty(self.translations.shape + (3,))
        for start, stop, block_positions, block_rotations in self._global_blocks():
            positions[start:stop] = block_positions
            rotations[start:stop] = block_rotations
        return positions, rotations

    def global_positions(self) -> np.ndarray:
        """(F, J, 3) float64 world joint positions, file units and axes (no (F, J, 3, 3) array is held)."""
        positions = np.empty(self.translations.shape)
        for start, stop, block_positions, _ in self._global_blocks():
            positions[start:stop] = block_positions
        return positions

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
