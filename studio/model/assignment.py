"""Assigning principal components to hand DOFs by centre-of-mass movement (METHOD §5, Eq. 4)."""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from .pca import PCA, ModelError

POSE_AXES = ("right_x", "right_y", "right_z")
POSE_FINGERS = ("right_index", "right_middle", "right_ring")
POSE_DOFS = POSE_AXES + POSE_FINGERS
ACTION_DOFS = ("left_index", "left_middle", "left_ring")
VISIBLE_M = 0.05
"""A component whose -1 and +1 poses differ by less at every joint (m) barely shows."""


def com_shifts(pca: PCA, centre_of_mass: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Eq. 4: (k, 3) ΔC_j = C(f+j) − C(f−j), f±j the pose with θ_j = ±1 and the others 0.

    centre_of_mass maps (N, D) feature vectors to (N, 3) centres of mass of the decoded poses.
    """
    eye = np.eye(pca.k)
    plus = centre_of_mass(pca.synthesize(pca.weights(eye)))
    minus = centre_of_mass(pca.synthesize(pca.weights(-eye)))
    return plus - minus


def largest_joint_shifts(k: int, positions: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """(k,) per component j the largest distance a joint moves between the poses with its control
    at -1 and at +1 (the others 0): how visible the DOF that drives it is. `positions` maps the
    controls (k,) (θ, or φ of a key pose; Eq. 3 scaling) to joint positions (J, 3)."""
    return np.array([np.linalg.norm(positions(e) - positions(-e), axis=-1).max() for e in np.eye(k)])


@dataclass(frozen=True)
class Assignment:
    """Which component each hand DOF drives, and the sign that makes the DOF's positive
    direction move the centre of mass the positive way along its axis."""

    component: dict[str, int]
    sign: dict[str, float]

    def dof_of(self, component: int) -> str | None:
        return next((d for d, c in self.component.items() if c == component), None)


def assign(
    shifts: np.ndarray, axes: tuple[str, ...], fingers: tuple[str, ...],
    overrides: Mapping[str, int] | None = None, kept: Mapping[str, tuple[int, float]] | None = None,
) -> Assignment:
    """Eq. 4 assignment: the component with the largest |ΔC_j.x| drives axes[0], then y, z
    (each component used once); of the rest the largest |ΔC_j| drive the fingers in order.
    `overrides` (DOF -> component, the author's) are taken first, then `kept` (DOF ->
    (component, sign), carried from the previous build: `continuity.continue_from`) where
    neither the DOF nor the component is taken; the remaining DOFs are assigned as above."""
    k = shifts.shape[0]
    chosen: dict[str, int] = {}
    sign: dict[str, float] = {}
    for dof, c in (overrides or {}).items():
        if dof not in axes + fingers:
            raise ModelError(f"unknown hand DOF {dof!r} in the assignment (expected one of {', '.join(axes + fingers)})")
        if not 0 <= c < k:
            raise ModelError(f"{dof} is assigned component {c}, but the model has components 0..{k - 1}")
        if c in chosen.values():
            raise ModelError(f"component {c} is assigned to two hand DOFs")
        chosen[dof] = int(c)
    for dof, (c, s) in (kept or {}).items():
        if dof in axes + fingers and (chosen.get(dof) == c or (dof not in chosen and c not in chosen.values())):
            chosen[dof], sign[dof] = int(c), float(s)
    free = [c for c in range(k) if c not in chosen.values()]
    for axis, dof in enumerate(axes):
        if dof not in chosen and free:
            best = max(free, key=lambda c: abs(shifts[c, axis]))
            chosen[dof] = best
            free.remove(best)
    by_size = sorted(free, key=lambda c: -np.linalg.norm(shifts[c]))
    for dof in fingers:
        if dof not in chosen and by_size:
            chosen[dof] = by_size.pop(0)
    for axis, dof in enumerate(axes):
        if dof in chosen and dof not in sign:
            sign[dof] = -1.0 if shifts[chosen[dof], axis] < 0 else 1.0
    order = [d for d in axes + fingers if d in chosen]
    return Assignment({d: chosen[d] for d in order}, {d: sign.get(d, 1.0) for d in order})
