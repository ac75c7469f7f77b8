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
