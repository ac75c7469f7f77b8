"""3-vectors and 3 × 3 rotations of one pose on Python floats: tuples of 3, and matrices as
nested lists of rows.

A performance step handles a few such vectors per foot and per leg, where numpy's cost per call
(1–3 µs on arrays of 3) is most of the time; these are the formulas of the batched code
(studio.motion.rotations, studio.model.features, studio.model.legs) on plain floats.
"""
from __future__ import annotations

import math

import numpy as np

from .rotations import HALF_TURN_COS, rotvec_of_matrix


def dot(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a) -> float:
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def cross(a, b) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def scaled(a, s: float) -> tuple:
    return (s * a[0], s * a[1], s * a[2])


def add(a, b, s: float = 1.0) -> tuple:
    """a + s·b."""
    return (a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2])


def apply(m, v) -> tuple:
    """m @ v."""
    (a, b, c), (d, e, f), (g, h, i) = m
    x, y, z = v
    return (a * x + b * y + c * z, d * x + e * y + f * z, g * x + h * y + i * z)


def apply_transposed(m, v) -> tuple:
    """mᵀ @ v."""
    (a, b, c), (d, e, f), (g, h, i) = m
    x, y, z = v
    return (a * x + d * y + g * z, b * x + e * y + h * z, c * x + f * y + i * z)


def product(m, n) -> list:
    """m @ n (written out: a third of the time of rows times columns by dot)."""
    (a, b, c), (d, e, f), (g, h, i) = m
    (p, q, r), (s, t, u), (v, w, x) = n
    return [[a * p + b * s + c * v, a * q + b * t + c * w, a * r + b * u + c * x],
            [d * p + e * s + f * v, d * q + e * t + f * w, d * r + e * u + f * x],
            [g * p + h * s + i * v, g * q + h * t + i * w, g * r + h * u + i * x]]


def product_transposed(m, n) -> list:
    """m @ nᵀ."""
    return product(m, transposed(n))


def transposed(m) -> list:
    (a, b, c), (d, e, f), (g, h, i) = m
    return [[a, d, g], [b, e, h], [c, f, i]]


def rodrigues(axis, angle: float) -> list:
    """The rotation by `angle` about the unit `axis`: R = cos θ I + sin θ [k]x + (1 − cos θ) k kᵀ."""
    (x, y, z), c, s = axis, math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return [[c + t * x * x, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, c + t * z * z]]


def turned(rotvec, m) -> list:
    """matrix_of_rotvec(rotvec) @ m: Rodrigues' rotation by θ = |v| about v / θ (m itself at θ = 0)."""
    angle = norm(rotvec)
    return m if angle == 0.0 else product(rodrigues(scaled(rotvec, 1.0 / angle), angle), m)


def least_turn(a, b) -> list | None:
    """The least rotation taking direction a onto b: about k = a × b / |a × b| by
    θ = atan2(|a × b|, a · b); None (no turn) where |a × b| ≤ 1e-12."""
    axis = cross(a, b)
    sin = norm(axis)
    return rodrigues(scaled(axis, 1.0 / sin), math.atan2(sin, dot(a, b))) if sin > 1e-12 else None


def rotvec(m) -> tuple:
    """rotvec_of_matrix of one matrix: the axis times sin θ is the antisymmetric part,
    cos θ = (tr R − 1) / 2, θ = atan2(sin θ, cos θ); near a half turn rotvec_of_matrix itself."""
    cos = 0.5 * (m[0][0] + m[1][1] + m[2][2] - 1.0)
    if cos < HALF_TURN_COS:
        return tuple(rotvec_of_matrix(np.array(m)).tolist())
    axis_sin = (0.5 * (m[2][1] - m[1][2]), 0.5 * (m[0][2] - m[2][0]), 0.5 * (m[1][0] - m[0][1]))
    sin = norm(axis_sin)
    return scaled(axis_sin, math.atan2(sin, cos) / sin if sin > 0.0 else 0.0)


def from_yzx(a: float, b: float, c: float) -> list:
    """R = Ry(a) Rz(b) Rx(c), the feature space's Euler convention (features._from_euler)."""
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    return [[ca * cb, sa * sc - ca * sb * cc, ca * sb * sc + sa * cc],
            [sb, cb * cc, -cb * sc],
            [-sa * cb, sa * sb * cc + ca * sc, ca * cc - sa * sb * sc]]


def to_yzx(m) -> tuple:
    """(a, b, c) of R = Ry(a) Rz(b) Rx(c) (features._to_euler: R[1][0] = sin b, R[0][0] = cos a cos b,
    R[2][0] = −sin a cos b, R[1][1] = cos b cos c, R[1][2] = −cos b sin c)."""
    return (math.atan2(-m[2][0], m[0][0]), math.atan2(m[1][0], math.hypot(m[0][0], m[2][0])),
            math.atan2(-m[1][2], m[1][1]))


def yaw_rows(yaw: float) -> list:
    """character.yaw_matrix(yaw): the rotation about +Y by `yaw` radians."""
    c, s = math.cos(yaw), math.sin(yaw)
    return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
