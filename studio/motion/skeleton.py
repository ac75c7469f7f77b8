"""Skeleton: the joint hierarchy as plain arrays (names, parents, offsets, channel layout)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")


@dataclass(frozen=True, eq=False)
class Skeleton:
    """A joint hierarchy in file order (End Sites excluded from the joints).

    names:     J joint names, file order (a parent always precedes its children).
    parents:   (J,) int, -1 for the root.
    offsets:   (J, 3) rest offsets from the parent, file units.
    channels:  J tuples of BVH channel names, in file order per joint.
    end_sites: (E,) parent joint index of each End Site, with `end_offsets` (E, 3).
    """

    names: list[str]
    parents: np.ndarray
    offsets: np.ndarray
    channels: list[tuple[str, ...]]
    end_sites: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    end_offsets: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def num_joints(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)

    def children(self, j: int) -> list[int]:
        return [int(c) for c in np.flatnonzero(self.parents == j)]

    def rotation_order(self, j: int) -> str:
        """The joint's rotation axes in channel order ('ZXY'); missing axes are appended."""
        axes = "".join(c[0] for c in self.channels[j] if c in ROTATION_CHANNELS)
        return axes + "".join(a for a in "XYZ" if a not in axes)

    @property
    def num_channels(self) -> int:
        return sum(len(c) for c in self.channels)

    def bone_lengths(self) -> np.ndarray:
        """(J,) length of the offset from each joint's parent (0 for the root)."""
        lengths = np.linalg.norm(self.offsets, axis=1)
        lengths[self.parents < 0] = 0.0
        return lengths

    def ancestors(self, j: int) -> list[int]:
        """The joints above `j`, its parent first."""
        out, j = [], int(self.parents[j])
        while j >= 0:
            out.append(j)
            j = int(self.parents[j])
        return out

    def mover(self, j: int) -> int | None:
        """The joint whose position channels move joint `j`: itself or the nearest above it with some."""
        return next((k for k in [j, *self.ancestors(j)] if set(self.channels[k]) & set(POSITION_CHANNELS)), None)

    def rest_positions(self) -> np.ndarray:
        """(J, 3) joint positions with every rotation zero (offsets summed down the tree), file units."""
        positions = np.zeros((self.num_joints, 3))
        for j, p in enumerate(self.parents):
            positions[j] = self.offsets[j] + (positions[p] if p >= 0 else 0.0)
        return positions

    def same_layout(self, other: "Skeleton") -> bool:
        return (
            self.names == other.names
            and np.array_equal(self.parents, other.parents)
            and self.channels == other.channels
        )
