"""Knee swivel angle and analytic two-bone leg IK (METHOD §3).

The swivel is the rotation of the knee about the hip–ankle axis a, measured from a reference
direction carried along with the leg: the pelvis' forward direction, turned by the minimal
rotation that takes the pelvis' down direction onto a. That reference is defined for every leg
direction except straight up, so kicks and steps are as well-defined as standing legs.

Straight knees have no knee offset to measure. The angle is taken of k⊥ + ε·ŵ, where k⊥ is the
knee's offset from the axis and ŵ the thigh's own knee-forward direction (a fixed vector in the
thigh's frame) projected off the axis, with ε = 0.01 mm: a bent knee's angle moves by a negligible
amount, and a straight knee keeps the swivel its thigh has, so it never jumps.
"""
from __future__ import annotations

import math

import numpy as np

from studio.motion import vec3

KNEE_EPSILON_M = 1e-5


def _norm(v: np.ndarray) -> np.ndarray:
    """|v| over the last axis (numpy.linalg.norm's arithmetic, without its per-call checks)."""
    return np.sqrt(np.add.reduce(v * v, axis=-1))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / _norm(v)[..., None]


_YZX, _ZXY = np.array([1, 2, 0]), np.array([2, 0, 1])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis (numpy.cross without its per-call axis handling)."""
    return a.take(_YZX, -1) * b.take(_ZXY, -1) - a.take(_ZXY, -1) * b.take(_YZX, -1)


def _perpendicular(v: np.ndarray, axis: np.ndarray) -> np.ndarray:
    return v - np.add.reduce(v * axis, axis=-1)[..., None] * axis


def swivel_reference(axis: np.ndarray, pelvis_down: np.ndarray, pelvis_forward: np.ndarray) -> np.ndarray:
    """(..., 3) unit reference direction ⟂ axis: pelvis_forward turned by the rotation down -> axis.

    axis, pelvis_down, pelvis_forward: (..., 3) unit vectors (pelvis_forward ⟂ pelvis_down), broadcast.
    With c = down × axis (|c| = sin θ), Rodrigues' rotation of v is v + c × v + c × (c × v) (1 − cos θ) / |c|²;
    it keeps v's length and its angle to down, so the result is unit and ⟂ axis as it is. Where
    |c| ≤ 1e-12 (the leg along down, or straight up, where no turn is least) v stays.
    """
    cross = _cross(pelvis_down, axis)
    cos = np.add.reduce(pelvis_down * axis, axis=-1)[..., None]
    sin2 = np.add.reduce(cross * cross, axis=-1)[..., None]
    turning = sin2 > 1e-24
    towards = _cross(cross, pelvis_forward)
    turned = pelvis_forward + towards + _cross(cross, towards) * ((1.0 - cos) / np.where(turning, sin2, 1.0))
    return np.where(turning, turned, pelvis_forward)


def swivel_angle(
    hip: np.ndarray, knee: np.ndarray, ankle: np.ndarray, knee_forward: np.ndarray,
    pelvis_down: np.ndarray, pelvis_forward: np.ndarray,
) -> np.ndarray:
    """(N,) knee swivel in radians about the hip->ankle axis.

    hip, knee, ankle: (N, 3) joint positions (metres); knee_forward: (N, 3) the thigh's
    knee-forward direction in world axes (unit); pelvis_down/forward: (N, 3) unit.
    """
    axis = _unit(ankle - hip)
    ref = swivel_reference(axis, pelvis_down, pelvis_forward)
    v = _perpendicular(knee - hip, axis) + KNEE_EPSILON_M * _perpendicular(knee_forward, axis)
    return np.arctan2(np.sum(_cross(ref, v) * axis, axis=-1), np.sum(ref * v, axis=-1))


def solve_knee(
    hip: np.ndarray, ankle_target: np.ndarray, swivel: np.ndarray, thigh, shin,
    pelvis_down: np.ndarray, pelvis_forward: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two-bone IK: knee and reached ankle positions (..., 3) for hip -> knee -> ankle, and the
    unit direction (..., 3) ⟂ the hip–ankle axis toward which the knee bends. thigh, shin: bone
    lengths, scalars or (...,); pelvis_down/forward broadcast against hip.

    The knee lies in the plane through the hip–ankle axis turned by `swivel` (N,) from the
    reference. Unreachable targets are clamped: the hip–ankle distance is limited to
    [|thigh − shin|, thigh + shin] along the same direction, so the foot stops on the sphere
    the leg can reach and the knee goes straight (too far) or fully folded (too near).
    """
    delta = ankle_target - hip
    dist = _norm(delta)
    axis = delta / np.maximum(dist, 1e-12)[..., None]
    dist = np.minimum(np.maximum(dist, np.abs(thigh - shin)), thigh + shin)
    along = (thigh**2 - shin**2 + dist**2) / (2.0 * np.maximum(dist, 1e-12))
    radial = np.sqrt(np.maximum(thigh**2 - along**2, 0.0))
    ref = swivel_reference(axis, pelvis_down, pelvis_forward)
    bend = np.cos(swivel)[..., None] * ref + np.sin(swivel)[..., None] * _cross(axis, ref)
    knee = hip + along[..., None] * axis + radial[..., None] * bend
    return knee, hip + dist[..., None] * axis, bend


def bone_frame(bone: np.ndarray, forward: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(..., 3, 3) orthonormal frames with columns (bone, forward ⟂ bone, bone × forward), and
    (...,) the length of forward's part ⟂ the bone (0: no twist information)."""
    b = _unit(bone)
    f = _perpendicular(forward, b)
    norm = _norm(f)[..., None]
    f = f / np.maximum(norm, 1e-300)
    rows = np.concatenate([b, f, _cross(b, f)], axis=-1).reshape(b.shape + (3,))
    return np.swapaxes(rows, -1, -2), norm[..., 0]


def aim_rotation(local_frame: np.ndarray, bone_target: np.ndarray, forward_target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(..., 3, 3) world rotations taking a joint's own `local_frame` (from `bone_frame` of its
    bone and forward axes; broadcast) onto the frame of bone_target / forward_target (..., 3), and
    (...,) where that frame is defined (the forward target not parallel to the bone): elsewhere
    the caller keeps the joint's current rotation."""
    world, norm = bone_frame(bone_target, forward_target)
    return world @ np.swapaxes(local_frame, -1, -2), norm > 1e-9


REACH_MARGIN_M = 0.01
"""reach_shift leaves each leg this short of straight: near full stretch the knee swings a long way
for the least move of the hip or the ankle."""
REACH_ITERATIONS = 6


def reach_shift(hips: list, targets: list, reach: list) -> tuple:
    """A translation of the pelvis (and so of both hips) that brings each ankle target within its
    leg's reach, |target − (hip + shift)| ≤ reach; zero where both already are.

    hips, targets: per leg 3 floats (metres, one pose: studio.motion.vec3); reach: per leg thigh +
    shin. Each leg in turn pulls the pelvis straight toward its target by what it lacks (a leg
    hanging short lowers the pelvis, a foot planted behind moves it back), a few rounds so that
    two legs agree where they can; where no shift reaches both, the legs share the miss.
    """
    shift = (0.0, 0.0, 0.0)
    for _ in range(REACH_ITERATIONS):
        moved = False
        for hip, target, limit in zip(hips, targets, reach):
            delta = vec3.add(vec3.add(target, hip, -1.0), shift, -1.0)
            distance = vec3.norm(delta)
            short = distance - (limit - REACH_MARGIN_M)
            if short > 0:
                moved = True
                shift = vec3.add(shift, delta, short / max(distance, 1e-12))
        if not moved:
            break
    return shift


# ---------------------------------------------------------------------- one leg in plain floats
# A decode of one pose (each performance step) solves two legs of 3-vectors, where numpy's cost
# per call (a few µs) is most of the time: the same equations on Python floats (studio.motion.vec3).

def leg_rotations(hip, target, swivel: float, thigh: float, shin: float, down, forward, frames):
    """World rotations (3 × 3 nested lists, or None where undefined, as aim_rotation's `defined`)
    of the thigh and the shin of one leg: solve_knee, then aim_rotation of each bone onto
    (knee − hip, bend) and (ankle − knee, bend), with the same equations (swivel_reference's
    Rodrigues turn, the clamped distance, along = (thigh² − shin² + d²) / 2d, radial =
    √(thigh² − along²)). hip, target, down, forward: 3 floats each; frames: the two bones'
    local frames (bone_frame), 3 × 3 nested lists. Written out component by component: a call
    per vector operation would cost a third of the time."""
    dx, dy, dz = target[0] - hip[0], target[1] - hip[1], target[2] - hip[2]
    dist = math.sqrt(dx * dx + dy * dy + dz * dz)
    inverse = 1.0 / max(dist, 1e-12)
    ax, ay, az = inverse * dx, inverse * dy, inverse * dz  # the hip-ankle axis
    dist = min(max(dist, abs(thigh - shin)), thigh + shin)
    along = (thigh * thigh - shin * shin + dist * dist) / (2.0 * max(dist, 1e-12))
    radial = math.sqrt(max(thigh * thigh - along * along, 0.0))
    (px, py, pz), (rx, ry, rz) = down, forward
    cx, cy, cz = py * az - pz * ay, pz * ax - px * az, px * ay - py * ax  # c = down × axis, |c| = sin θ
    sin2 = cx * cx + cy * cy + cz * cz
    if sin2 > 1e-24:  # the reference: forward + c × forward + c × (c × forward) (1 − cos θ) / sin² θ
        tx, ty, tz = cy * rz - cz * ry, cz * rx - cx * rz, cx * ry - cy * rx
        k = (1.0 - (px * ax + py * ay + pz * az)) / sin2
        rx, ry, rz = (rx + tx) + k * (cy * tz - cz * ty), (ry + ty) + k * (cz * tx - cx * tz), (rz + tz) + k * (cx * ty - cy * tx)
    cos, sin = math.cos(swivel), math.sin(swivel)  # bend = cos s · ref + sin s · (axis × ref)
    bend = (cos * rx + sin * (ay * rz - az * ry), cos * ry + sin * (az * rx - ax * rz), cos * rz + sin * (ax * ry - ay * rx))
    rest = dist - along
    to_knee = (along * ax + radial * bend[0], along * ay + radial * bend[1], along * az + radial * bend[2])
    to_ankle = (rest * ax + -radial * bend[0], rest * ay + -radial * bend[1], rest * az + -radial * bend[2])
    return [_aimed(frame, bone, bend) for frame, bone in zip(frames, (to_knee, to_ankle))]


def _aimed(frame, bone, forward):
    """aim_rotation of one bone: the frame (b, f ⟂ b, b × f) of bone / forward times the bone's
    local frame transposed, or None where forward is parallel to the bone or the bone has no
    length (an ankle target on the hip: the batch's NaN frame is not `defined` either)."""
    length = math.sqrt(bone[0] * bone[0] + bone[1] * bone[1] + bone[2] * bone[2])
    if not length > 0.0:
        return None
    scale = 1.0 / length
    bx, by, bz = scale * bone[0], scale * bone[1], scale * bone[2]
    along = -(forward[0] * bx + forward[1] * by + forward[2] * bz)
    fx, fy, fz = forward[0] + along * bx, forward[1] + along * by, forward[2] + along * bz
    norm = math.sqrt(fx * fx + fy * fy + fz * fz)
    if not norm > 1e-9:
        return None
    scale = 1.0 / norm
    fx, fy, fz = scale * fx, scale * fy, scale * fz
    return vec3.product_transposed([[bx, fx, by * fz - bz * fy], [by, fy, bz * fx - bx * fz], [bz, fz, bx * fy - by * fx]], frame)
