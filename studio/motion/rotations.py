"""Euler angles as BVH means them, through scipy's Rotation (one convention, declared once).

A BVH joint with channels ``Zrotation Xrotation Yrotation`` has the local rotation
R = Rz(a) · Rx(b) · Ry(c): intrinsic rotations in channel order, which is scipy's upper-case
sequence ``"ZXY"``. Quaternions, where used, are scipy's scalar-last (x, y, z, w).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation


def _by_order(orders: Sequence[str]) -> dict[str, np.ndarray]:
    groups: dict[str, list[int]] = {}
    for j, order in enumerate(orders):
        groups.setdefault(order, []).append(j)
    return {order: np.asarray(idx) for order, idx in groups.items()}


def _axis_rotations(angles_rad: np.ndarray, axis: str) -> np.ndarray:
    """(N,) angles -> (N, 3, 3) rotations about one coordinate axis (scipy's rotation vectors)."""
    rotvec = np.zeros(angles_rad.shape + (3,))
    rotvec[:, "XYZ".index(axis)] = angles_rad
    return Rotation.from_rotvec(rotvec).as_matrix()


def euler_to_matrix(euler_deg: np.ndarray, orders: Sequence[str]) -> np.ndarray:
    """(..., J, 3) degrees, one intrinsic order per joint -> (..., J, 3, 3) rotation matrices.

    R = R_a(α) · R_b(β) · R_c(γ) for order "abc": each factor from scipy, multiplied in
    batches (scipy's own `from_euler` solves the general case and is ~4x slower here). Angles
    are first reduced modulo 360° (exact, and no change below 360°), so any finite angle gives
    its rotation: scipy squares a rotation vector's angle, which overflows past ~1e154 rad.
    """
    euler = np.radians(np.fmod(np.asarray(euler_deg, dtype=np.float64), 360.0))
    out = np.empty(euler.shape[:-1] + (3, 3))
    for order, idx in _by_order(orders).items():
        angles = euler[..., idx, :].reshape(-1, 3)
        first, second, third = (_axis_rotations(angles[:, i], order[i]) for i in range(3))
        out[..., idx, :, :] = (first @ second @ third).reshape(euler[..., idx, :].shape[:-1] + (3, 3))
    return out


def matrix_to_euler(matrices: np.ndarray, orders: Sequence[str]) -> np.ndarray:
    """(..., J, 3, 3) rotation matrices -> (..., J, 3) degrees in each joint's intrinsic order."""
    matrices = np.asarray(matrices, dtype=np.float64)
    out = np.empty(matrices.shape[:-2] + (3,))
    for order, idx in _by_order(orders).items():
        mats = matrices[..., idx, :, :]
        angles = Rotation.from_matrix(mats.reshape(-1, 3, 3)).as_euler(order, degrees=True)
        out[..., idx, :] = angles.reshape(mats.shape[:-2] + (3,))
    return out


def rotation_share(matrices: np.ndarray, share: float) -> np.ndarray:
    """(..., 3, 3) rotations -> R^share: the same axis, `share` of the angle (scipy's rotation vector)."""
    matrices = np.asarray(matrices, dtype=np.float64)
    rotvec = Rotation.from_matrix(matrices.reshape(-1, 3, 3)).as_rotvec() * share
    return Rotation.from_rotvec(rotvec).as_matrix().reshape(matrices.shape)


# Small batches of rotations, as the per-step code has them: the formulas in a few whole-array
# operations, without scipy's per-call cost (tens of µs, more than the arithmetic of a pose).

_SKEW = np.zeros((3, 3, 3))
_SKEW[0, 1, 2] = _SKEW[1, 2, 0] = _SKEW[2, 0, 1] = -1.0
_SKEW[0, 2, 1] = _SKEW[1, 0, 2] = _SKEW[2, 1, 0] = 1.0
_SKEW = _SKEW.reshape(3, 9)  # v @ _SKEW = [v]x, the cross-product matrix, flattened
_EYE = np.eye(3)
HALF_TURN_COS = -0.99
"""rotvec_of_matrix hands rotations closer than this (cos θ) to a half turn to scipy: there the
antisymmetric part that gives the axis vanishes."""


def matrix_of_rotvec(rotvec: np.ndarray) -> np.ndarray:
    """(..., 3) rotation vectors -> (..., 3, 3) matrices, Rodrigues' formula
    R = cos θ I + (sin θ / θ) [v]x + ((1 − cos θ) / θ²) v vᵀ, θ = |v| (scipy's from_rotvec within
    1e-15; at θ = 0 the last two terms are 0 whatever their factors)."""
    rotvec = np.asarray(rotvec, dtype=float)
    angle = np.sqrt(np.add.reduce(rotvec * rotvec, axis=-1))[..., None, None]
    cos, divisor = np.cos(angle), np.where(angle > 0.0, angle, 1.0)
    skew = (rotvec @ _SKEW).reshape(rotvec.shape + (3,))
    return (cos * _EYE + (np.sin(angle) / divisor) * skew
            + ((1.0 - cos) / (divisor * divisor)) * (rotvec[..., :, None] * rotvec[..., None, :]))


_AXIS_PLUS, _AXIS_MINUS, _DIAGONAL = np.array([7, 2, 3]), np.array([5, 6, 1]), np.array([0, 4, 8])


def rotvec_of_matrix(matrices: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 3) rotation vectors θ·axis, θ in [0, π]: the axis
    times sin θ is the antisymmetric part, cos θ = (tr R − 1) / 2, θ = atan2(sin θ, cos θ)."""
    m = np.asarray(matrices, dtype=float)
    flat = m.reshape(m.shape[:-2] + (9,))
    axis_sin = 0.5 * (flat.take(_AXIS_PLUS, axis=-1) - flat.take(_AXIS_MINUS, axis=-1))
    sin = np.sqrt(np.add.reduce(axis_sin * axis_sin, axis=-1))
    cos = 0.5 * (np.add.reduce(flat.take(_DIAGONAL, axis=-1), axis=-1) - 1.0)
    rotvec = axis_sin * (np.arctan2(sin, cos) / np.where(sin > 0.0, sin, 1.0))[..., None]
    near_half_turn = cos < HALF_TURN_COS
    if near_half_turn.any():
        rotvec[near_half_turn] = Rotation.from_matrix(m[near_half_turn]).as_rotvec()
    return rotvec
