"""Pose feature vectors (METHOD §3) and their decoding with two-bone leg IK.

A feature vector f (D,) holds, in the local frame of its example motion:
pelvis position (3) and orientation (3), each foot's (ankle's) position (3) and orientation (3),
each knee's swivel angle (1), and the local rotation of every upper-body joint (3 each; also the
fixed pelvis-to-hip bones some skeletons have). Positions are metres, angles radians.

Rotations are Euler angles (intrinsic YZX: the middle axis is roll, which bodies rarely turn by
90°) of the deviation from one reference rotation per joint for the whole project, the joint's
mean over the poses the space is fitted to (the build fits it to the pose model's examples): R = R_ref · Δ for joint rotations, R = Δ · R_ref for the pelvis and feet
(so their Δ axes are the frame's x, y, z). Angles stay small and far from gimbal lock.

The joints above the pelvis (a ground node such as Bandai's joint_Root) are decoded under the
pelvis on the ground, turned to the body's heading, so that they follow the body continuously as
the captures that move it do, never jumping when the character's coordinates advance.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from .character import Character, yaw_matrix
from .contacts import floor_heights
from studio.motion import vec3
from .legs import _unit, aim_rotation, bone_frame, leg_rotations, solve_knee, swivel_angle

EULER = "YZX"
SIDES = ("l", "r")
DOWN = np.array([0.0, -1.0, 0.0])
_GROUND = np.array([1.0, 0.0, 1.0])  # keeps x and z
_EYE = np.eye(3)
FORWARD = np.array([0.0, 0.0, 1.0])
FEW_POSES = 2
"""A decode of up to this many poses solves each leg on floats: numpy's batch costs more below it."""


def _to_euler(matrices: np.ndarray) -> np.ndarray:
    """(..., 3, 3) -> (..., 3) angles (a, b, c) of R = Ry(a) Rz(b) Rx(c): R[1, 0] = sin b,
    R[0, 0] = cos a cos b, R[2, 0] = −sin a cos b, R[1, 1] = cos b cos c, R[1, 2] = −cos b sin c
    (scipy's as_euler("YZX") within 1e-14 away from b = ±90°, which feature angles never near)."""
    m = matrices.reshape(matrices.shape[:-2] + (9,))
    sines = m.take(_EULER_SINES, axis=-1) * _EULER_SIGNS  # sin a cos b, sin b, sin c cos b
    cosines = m.take(_EULER_COSINES, axis=-1)  # cos a cos b, (cos b), cos b cos c
    cosines[..., 1] = np.sqrt(cosines[..., 0] * cosines[..., 0] + sines[..., 0] * sines[..., 0])
    return np.arctan2(sines, cosines)


_EULER_SINES, _EULER_SIGNS, _EULER_COSINES = np.array([6, 3, 5]), np.array([-1.0, 1.0, -1.0]), np.array([0, 0, 4])


def _elementary(axis: int) -> np.ndarray:
    """(3, 3, 3) the rotation about coordinate `axis` as cos · [0] + sin · [1] + 1 · [2]."""
    i, j = [k for k in range(3) if k != axis]
    terms = np.zeros((3, 3, 3))
    terms[0, i, i] = terms[0, j, j] = 1.0
    terms[1, j, i], terms[1, i, j] = (1.0, -1.0) if axis != 1 else (-1.0, 1.0)
    terms[2, axis, axis] = 1.0
    return terms


_EULER_TERMS = np.einsum("pik,qkl,rlj->pqrij", _elementary(1), _elementary(2), _elementary(0)).reshape(27, 9)
"""Ry(a) Rz(b) Rx(c) is linear in each of (cos, sin, 1) of a, b and c: its entries are these
coefficients (0 or ±1, at most two terms an entry) times the 27 products of those factors."""


def _from_euler(angles: np.ndarray) -> np.ndarray:
    """(..., 3) angles (a, b, c) -> (..., 3, 3) R = Ry(a) Rz(b) Rx(c), intrinsic YZX: one cos and
    one sin of all the angles, their products, one matrix product with _EULER_TERMS."""
    trig = np.empty(angles.shape + (3,))  # (..., angle, [cos, sin, 1])
    np.cos(angles, out=trig[..., 0])
    np.sin(angles, out=trig[..., 1])
    trig[..., 2] = 1.0
    products = trig[..., 0, :, None, None] * trig[..., 1, None, :, None] * trig[..., 2, None, None, :]
    return (products.reshape(angles.shape[:-1] + (27,)) @ _EULER_TERMS).reshape(angles.shape[:-1] + (3, 3))


def _basic_index(joints) -> slice | np.ndarray:
    """Joint indices as a slice where they are evenly spaced (length 1 where all are one joint, which
    broadcasts as a parent), else as they are: basic indexing gives a view, where an index array
    gathers a copy (and setting through it scatters), the larger part of a small batch's cost."""
    joints = np.asarray(joints, dtype=int)
    if len(joints) and (joints == joints[0]).all():
        return slice(int(joints[0]), int(joints[0]) + 1)
    steps = np.diff(joints)
    if len(joints) > 1 and joints[0] < joints[1] and (steps == steps[0]).all():
        return slice(int(joints[0]), int(joints[-1]) + 1, int(steps[0]))
    return joints


def _mean_rotation(matrices: np.ndarray) -> np.ndarray:
    """(N, 3, 3) -> (3, 3) chordal mean rotation (scipy's Rotation.mean)."""
    return Rotation.from_matrix(matrices).mean().as_matrix()


@dataclass(frozen=True)
class Pose:
    """Decoded poses: world positions (N, J, 3) metres, world and local rotations (N, J, 3, 3)."""

    global_positions: np.ndarray
    global_rotations: np.ndarray
    local_rotations: np.ndarray

    def __getitem__(self, i) -> "Pose":
        return Pose(self.global_positions[i], self.global_rotations[i], self.local_rotations[i])


class FeatureSpace:
    """Encode and decode poses of one character with project-wide reference rotations."""

    def __init__(self, character: Character, positions: np.ndarray, world: np.ndarray, local: np.ndarray):
        """Fit the references from example poses in their local frames: positions (N, J, 3)
        metres, world (N, J, 3, 3) and local (N, J, 3, 3) rotations."""
        self.character = character
        roles, skeleton = character.roles, character.skeleton
        self.pelvis = roles["pelvis"]
        self.legs = {side: roles.leg(side)[:3] for side in SIDES}
        leg_joints = {j for leg in self.legs.values() for j in leg}
        hip_paths = [j for side in SIDES for j in self._path(self.pelvis, self.legs[side][0])]
        self.joints = sorted(set(roles.upper_body) | set(hip_paths))  # rotation features
        self.ancestors = self._path(-1, self.pelvis)
        self.generic = [j for j in range(skeleton.num_joints)
                        if j not in leg_joints and j != self.pelvis and j not in self.ancestors]
        self.rest_local = np.stack([_mean_rotation(local[:, j]) for j in range(skeleton.num_joints)])
        self.ref_pelvis = _mean_rotation(world[:, self.pelvis])
        self.ref_ankle = {s: _mean_rotation(world[:, self.legs[s][2]]) for s in SIDES}
        self.knee_forward = {s: self._knee_forward(s, positions, world) for s in SIDES}
        offsets = character.rest_translations
        self.bone = {s: (np.linalg.norm(offsets[self.legs[s][1]]), np.linalg.norm(offsets[self.legs[s][2]]))
                     for s in SIDES}
        # both legs side by side, for one batched IK solve
        self.hips, self.knees, self.ankles = (np.array([self.legs[s][i] for s in SIDES]) for i in range(3))
        self.hip_parents = skeleton.parents[self.hips]
        self.lengths = np.array([self.bone[s] for s in SIDES])  # (2, 2) thigh, shin
        self.leg_frames = np.stack([bone_frame(offsets[joints], np.array([self.knee_forward[s][i] for s in SIDES]))[0]
                                    for i, joints in enumerate((self.knees, self.ankles))])[:, None]  # (2, 1, 2, 3, 3) thigh, shin
        self.leg_lengths = self.lengths.tolist()  # the same, and the frames per side, as floats for leg_rotations
        self.leg_frame_rows = np.swapaxes(self.leg_frames[:, 0], 0, 1).tolist()  # (side, bone, 3, 3)
        self.ref_ankles = np.stack([self.ref_ankle[s] for s in SIDES])
        self.hip_bones = [([(offsets[j].tolist(), self.rest_local[j].tolist(), self.joints.index(j))
                            for j in self._path(self.pelvis, hip)], offsets[hip].tolist()) for hip in self.hips]
        self.ref_pelvis_rows, self.ref_ankle_rows = self.ref_pelvis.tolist(), [self.ref_ankle[s].tolist() for s in SIDES]
        self.leg_reach = self.lengths.sum(axis=1)  # (2,) the longest hip-ankle distance
        toes = [roles.leg(s)[3] for s in SIDES]
        self.contact_joints = character.contact_joints
        self.toe_offsets = np.array([np.zeros(3) if toe is None else self._below(self.legs[s][2], toe)
                                     for s, toe in zip(SIDES, toes)])  # (2, 3) in the ankle's frame
        self.floor = floor_heights(positions[:, self.contact_joints])  # (4,) heel, toe per side
        below = [j for j in self.generic if set(self._path(-1, j)) & leg_joints]  # after the leg IK
        # the decode's order of the joints (slots): the ground nodes, the pelvis, the joints above
        # the legs by depth, the hips, knees and ankles, the joints below the legs by depth; each
        # depth in its parents' order, so that it and its parents are slices of the slots
        self.order = [*self.ancestors, self.pelvis]
        self.above_legs = self._levels([j for j in self.generic if j not in below])
        self.order += [*self.hips, *self.knees, *self.ankles]
        self.below_legs = self._levels(below)
        self.slot = np.argsort(self.order)  # (J,) where each joint is decoded
        n = 3 * len(self.joints)
        self.layout = {"pelvis_position": slice(0, 3), "pelvis_rotation": slice(3, 6)}
        for i, s in enumerate(SIDES):
            self.layout[f"foot_{s}_position"] = slice(6 + 6 * i, 9 + 6 * i)
            self.layout[f"foot_{s}_rotation"] = slice(9 + 6 * i, 12 + 6 * i)
            self.layout[f"knee_{s}_swivel"] = slice(18 + i, 19 + i)
        self.layout["joint_rotations"] = slice(20, 20 + n)
        self.size = 20 + n
        # what every decode needs, built once: the angles' columns (pelvis, feet, joints by slot), each
        # joint's transform to its parent at rest, [rest rotation | bone offset; 0 0 0 1]
        # joint's transform to its parent at rest, [rest rotation | bone offset; 0 0 0 1], in slots
        by_slot = sorted(self.joints, key=lambda j: self.slot[j])
        self.angle_columns = np.r_[3:6, 9:12, 15:18, [20 + 3 * self.joints.index(j) + i for j in by_slot for i in range(3)]]
        self.rest_links = np.zeros((skeleton.num_joints, 4, 4))
        self.rest_links[:, :3, :3], self.rest_links[:, :3, 3], self.rest_links[:, 3, 3] = self.rest_local[self.order], offsets[self.order], 1.0
        self.offsets = offsets  # (J, 3) metres
        self.rest_joints = self.rest_local[by_slot]
        self.rest_knees, self.knee_offsets, self.ankle_offsets = self.rest_local[self.knees], offsets[self.knees], offsets[self.ankles]
        self.joint_index = _basic_index(self.slot[by_slot])
        self.leg_index = tuple(_basic_index(self.slot[joints]) for joints in (self.hip_parents, self.hips, self.knees, self.ankles))
        self.leg_children = _basic_index(self.slot[np.concatenate([self.hips, self.knees, self.ankles])])
        self.leg_parents = _basic_index(self.slot[np.concatenate([self.hip_parents, self.hips, self.knees])])
        self.ancestor_slots = [(int(self.slot[j]), int(self.slot[p]) if p >= 0 else -1, offsets[j])
                               for j, p in zip(self.ancestors, skeleton.parents[self.ancestors])]

    def _levels(self, joints: list[int]) -> list[tuple[slice | np.ndarray, slice | np.ndarray]]:
        """`joints` grouped by depth in the hierarchy (parents before children), each group in its
        parents' order, appended to the decode's order `self.order`; returned as each group's slots
        and its parents' (`_basic_index`), so each group's forward kinematics is one batched step."""
        parents = self.character.skeleton.parents
        depth = {j: len(self._path(-1, j)) for j in joints}
        levels = []
        for d in sorted(set(depth.values())):
            slot = {j: i for i, j in enumerate(self.order)}
            level = sorted((j for j in joints if depth[j] == d), key=lambda j: slot[parents[j]])
            first = len(self.order)
            levels.append((_basic_index(range(first, first + len(level))), _basic_index([slot[parents[j]] for j in level])))
            self.order += level
        return levels

    def _path(self, top: int, joint: int) -> list[int]:
        """Joints strictly between `top` and `joint` on the chain (top = -1: the whole chain)."""
        path, j = [], int(self.character.skeleton.parents[joint])
        while j != top and j >= 0:
            path.append(j)
            j = int(self.character.skeleton.parents[j])
        return path[::-1]

    def _below(self, top: int, joint: int) -> np.ndarray:
        """(3,) `joint`'s position in `top`'s frame, through the rest rotations between them."""
        offsets, rotation, v = self.character.rest_translations, np.eye(3), np.zeros(3)
        for j in self._path(top, joint) + [joint]:
            v = v + rotation @ offsets[j]
            rotation = rotation @ self.rest_local[j]
        return v

    def _knee_forward(self, side: str, positions: np.ndarray, world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The knee's forward direction in the thigh's and in the shin's frame (unit, ⟂ bone)."""
        hip, knee, ankle = self.legs[side]
        axis = _unit(positions[:, ankle] - positions[:, hip])
        offset = positions[:, knee] - positions[:, hip]
        perp = offset - np.sum(offset * axis, axis=-1, keepdims=True) * axis
        bent = np.linalg.norm(perp, axis=-1) > 0.01
        if bent.any():
            direction = _unit(perp[bent])
            frames = (world[bent, hip], world[bent, knee])
        else:  # never bent: the pelvis forward stands in
            direction = (world[:, self.pelvis] @ np.linalg.inv(self.ref_pelvis) @ FORWARD)
            frames = (world[:, hip], world[:, knee])
        result = []
        for joint, rot in zip((knee, ankle), frames):
            local = np.einsum("nba,nb->na", rot, direction).mean(axis=0)
            bone = _unit(self.character.rest_translations[joint])
            result.append(_unit(local - local @ bone * bone))
        return tuple(result)

    # ------------------------------------------------------------------ encode
    def encode(self, positions: np.ndarray, world: np.ndarray, local: np.ndarray) -> np.ndarray:
        """(N, D) feature vectors of poses given in their example's local frame.

        positions (N, J, 3) metres, world (N, J, 3, 3), local (N, J, 3, 3) rotations.
        """
        n = positions.shape[0]
        f = np.empty((n, self.size))
        pelvis_rot = world[:, self.pelvis]
        f[:, 0:3] = positions[:, self.pelvis]
        deltas = [pelvis_rot @ self.ref_pelvis.T]
        delta_pelvis = deltas[0]
        down, forward = delta_pelvis @ DOWN, delta_pelvis @ FORWARD
        for i, s in enumerate(SIDES):
            hip, knee, ankle = self.legs[s]
            f[:, 6 + 6 * i: 9 + 6 * i] = positions[:, ankle]
            deltas.append(world[:, ankle] @ self.ref_ankle[s].T)
            knee_forward = world[:, hip] @ self.knee_forward[s][0]
            f[:, 18 + i] = swivel_angle(positions[:, hip], positions[:, knee], positions[:, ankle],
                                        knee_forward, down, forward)
        euler = _to_euler(np.stack(deltas, axis=1))
        f[:, 3:6] = euler[:, 0]
        f[:, 9:12], f[:, 15:18] = euler[:, 1], euler[:, 2]
        joint_deltas = np.swapaxes(self.rest_local[self.joints], -1, -2) @ local[:, self.joints]
        f[:, 20:] = _to_euler(joint_deltas).reshape(n, -1)
        return f

    # ------------------------------------------------------------------ decode
    def decode(self, f: np.ndarray, position=(0.0, 0.0, 0.0), yaw: float = 0.0) -> Pose:
        """Poses from feature vectors (N, D) or (D,), placed at the character's position (3,)
        metres and heading `yaw` radians; legs rebuilt by two-bone IK (METHOD §3).

        Each joint's transform to the world is the 4×4 [R | p; 0 0 0 1] = its parent's times its
        link [local rotation | bone offset], one matrix product per level of the hierarchy."""
        single = f.ndim == 1
        f = f[None] if single else f
        n = f.shape[0]
        rotations = _from_euler(f[:, self.angle_columns].reshape(n, -1, 3))
        deltas = rotations[:, :3]
        links = np.empty((n,) + self.rest_links.shape)
        links[:] = self.rest_links
        local = links[..., :3, :3]
        local[:, self.joint_index] = self.rest_joints @ rotations[:, 3:]
        transforms = links.copy()  # every joint's rows are set below; the last, [0 0 0 1], is the links'
        positions, world = transforms[..., :3, 3], transforms[..., :3, :3]

        if self.ancestors:  # the ground node follows the body: under the pelvis, turned with it
            heading = self.heading(deltas[:, 0])
            heading = yaw_matrix(float(heading[0]) if single else heading)  # one pose: one (3, 3)
            for j, p, offset in self.ancestor_slots:
                base = f[:, 0:3] * _GROUND if p < 0 else positions[:, p]
                positions[:, j] = base + heading @ offset
                world[:, j] = heading
                local[:, j] = heading if p < 0 else _EYE
        pelvis_rot = deltas[:, 0] @ self.ref_pelvis
        pelvis = len(self.ancestors)  # its slot, after theirs
        positions[:, pelvis] = f[:, 0:3]
        world[:, pelvis] = pelvis_rot
        local[:, pelvis] = world[:, pelvis - 1].swapaxes(-1, -2) @ pelvis_rot if self.ancestors else pelvis_rot

        self._chain(self.above_legs, transforms, links)
        self._solve_legs(f, deltas, transforms, links)
        self._chain(self.below_legs, transforms, links)
        at_origin = yaw == 0 and not any(position)  # the identity placement: no product
        placed = transforms if at_origin else self._placement(position, yaw) @ transforms
        pose = Pose(*(a.take(self.slot, axis=1) for a in (placed[..., :3, 3], placed[..., :3, :3], local)))  # in the skeleton's order
        return pose[0] if single else pose

    @staticmethod
    def heading(pelvis_deltas: np.ndarray) -> np.ndarray:
        """(N,) the body's heading (radians about +Y, 0 = +z) from the pelvis rotations (N, 3, 3)
        relative to its reference: forward = the hip line × up, so a bow or a lean keeps it."""
        hip_line = pelvis_deltas[:, :, 0]
        return np.arctan2(-hip_line[:, 2], hip_line[:, 0])

    @staticmethod
    def _chain(levels, transforms, links) -> None:
        """Forward kinematics of joint groups (from `_levels`) from their parents' world transforms."""
        for joints, parents in levels:
            transforms[:, joints] = transforms[:, parents] @ links[:, joints]

    def _solve_legs(self, f, deltas, transforms, links) -> None:
        """Both legs by one batched two-bone IK: hips from their parents, knees by the swivel,
        ankles at the (clamped) foot targets with the feet's orientations."""
        n = f.shape[0]
        hip_parents, hips, knees, ankles = self.leg_index
        positions, world = transforms[..., :3, 3], transforms[..., :3, :3]
        transforms[:, hips] = transforms[:, hip_parents] @ links[:, hips]  # the hips, their thighs at rest
        rest_thigh, hip = world[:, hips], positions[:, hips]
        pelvis = deltas[:, 0, None]  # (n, 1, 3, 3): R·DOWN and R·FORWARD are its columns
        down, forward = -pelvis[..., :, 1], pelvis[..., :, 2]
        targets = self._feet_view(f)[..., :3]
        if n <= FEW_POSES:  # a performance step's few poses: each leg in plain floats, same equations
            thigh_rot, shin_rot = self._solve_legs_few(hip, targets, f[:, 18:20], down[:, 0], forward[:, 0], rest_thigh)
        else:
            knee, ankle, bend = solve_knee(hip, targets, f[:, 18:20], self.lengths[:, 0], self.lengths[:, 1], down, forward)
            aimed, defined = aim_rotation(self.leg_frames, np.stack([knee - hip, ankle - knee]), bend)
            thigh_rot = np.where(defined[0][..., None, None], aimed[0], rest_thigh)
            shin_rot = np.where(defined[1][..., None, None], aimed[1], thigh_rot @ self.rest_knees)
        world[:, hips], world[:, knees] = thigh_rot, shin_rot
        world[:, ankles] = deltas[:, 1:3] @ self.ref_ankles
        knee = hip + (thigh_rot @ self.knee_offsets[..., None])[..., 0]
        positions[:, knees] = knee
        positions[:, ankles] = knee + (shin_rot @ self.ankle_offsets[..., None])[..., 0]
        links[:, self.leg_children, :3, :3] = np.swapaxes(world[:, self.leg_parents], -1, -2) @ world[:, self.leg_children]

    def _solve_legs_few(self, hip, targets, swivels, down, forward, rest_thigh):
        """(n, 2, 3, 3) thigh and shin rotations of a few poses' legs by legs.leg_rotations (hip,
        targets (n, 2, 3), swivels (n, 2), down, forward (n, 3)); an undefined aim keeps the thigh's
        rest rotation (rest_thigh (n, 2, 3, 3)) and puts the shin at rest under the thigh, as the batch does."""
        thighs, shins = [], []
        for i, (hips, feet, knees, d, fwd) in enumerate(zip(hip.tolist(), targets.tolist(), swivels.tolist(),
                                                             down.tolist(), forward.tolist())):
            thighs.append([]), shins.append([])
            for k, (h, target, swivel) in enumerate(zip(hips, feet, knees)):
                thigh, shin = leg_rotations(h, target, swivel, *self.leg_lengths[k], d, fwd, self.leg_frame_rows[k])
                thighs[i].append(rest_thigh[i, k].tolist() if thigh is None else thigh)
                shins[i].append((np.asarray(thighs[i][-1]) @ self.rest_knees[k]).tolist() if shin is None else shin)
        rotations = np.array([thighs, shins])  # one conversion for both bones
        return rotations[0], rotations[1]

    # ------------------------------------------------------------------ feet and reach
    @staticmethod
    def _feet_view(f: np.ndarray) -> np.ndarray:
        """(N, 2, 6) each foot's position and angles (f[:, 6:18], the layout's foot_l, foot_r), a
        view of f (N, D): read and written without gathering."""
        return f[:, 6:18].reshape(f.shape[0], 2, 6)

    def feet(self, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ankle positions (N, 2, 3), a view of f, and foot (ankle) rotations (N, 2, 3, 3) of
        feature vectors (N, D), in their frame."""
        feet = self._feet_view(f)
        return feet[..., :3], _from_euler(feet[..., 3:]) @ self.ref_ankles

    def contact_points(self, f: np.ndarray) -> np.ndarray:
        """(N, 4, 3) heel and toe of each foot (model.contacts.CONTACT_POINTS) of feature vectors (N, D)."""
        ankles, rotations = self.feet(f)
        toes = ankles + np.einsum("nkab,kb->nka", rotations, self.toe_offsets)
        return np.stack([ankles, toes], axis=2).reshape(-1, 4, 3)

    # ------------------------------------------------------------------ one pose in plain floats (vec3)
    def foot_frames(self, f: np.ndarray) -> list[tuple[tuple, list]]:
        """`feet` of one feature vector f (D,): per foot its ankle position (3 floats) and rotation
        (rows), in f's frame."""
        values = f[6:18].tolist()
        return [(tuple(values[6 * k:6 * k + 3]), vec3.product(vec3.from_yzx(*values[6 * k + 3:6 * k + 6]), ref))
                for k, ref in enumerate(self.ref_ankle_rows)]

    def with_feet(self, f: np.ndarray, feet: list[tuple[tuple, list]]) -> np.ndarray:
        """A copy of the feature vector f (D,) with the feet (as foot_frames gives them) replaced."""
        f = f.copy()
        f[6:18] = [x for (ankle, rotation), ref in zip(feet, self.ref_ankle_rows)
                   for x in (*ankle, *vec3.to_yzx(vec3.product_transposed(rotation, ref)))]
        return f

    def hip_positions(self, f: np.ndarray) -> list[tuple]:
        """The hip joints (3 floats each) of one feature vector f (D,): the pelvis and the bones to each hip."""
        values = f.tolist()
        pelvis = vec3.product(vec3.from_yzx(*values[3:6]), self.ref_pelvis_rows)
        hips = []
        for bones, hip_offset in self.hip_bones:
            position, rotation = tuple(values[0:3]), pelvis
            for offset, rest, k in bones:
                position = vec3.add(position, vec3.apply(rotation, offset))
                rotation = vec3.product(vec3.product(rotation, rest), vec3.from_yzx(*values[20 + 3 * k:23 + 3 * k]))
            hips.append(vec3.add(position, vec3.apply(rotation, hip_offset)))
        return hips

    @staticmethod
    def _placement(position, yaw) -> np.ndarray:
        """(4, 4) the character's frame: turned by `yaw` about +Y, then moved to `position`."""
        placement = np.eye(4)
        placement[:3, :3], placement[:3, 3] = yaw_matrix(float(yaw)), position
        return placement

    # ------------------------------------------------------------------ reframe
    def unwrap(self, f: np.ndarray) -> np.ndarray:
        """A sequence of feature vectors (T, D) with every angle unwrapped along time, so a
        spinning body's yaw runs on past ±π instead of jumping by 2π (blends stay continuous)."""
        f = np.array(f, dtype=float)
        angles = np.ones(self.size, dtype=bool)
        for name in ("pelvis", "foot_l", "foot_r"):
            angles[self.layout[f"{name}_position"]] = False
        f[:, angles] = np.unwrap(f[:, angles], axis=0)
        return f

    def shift(self, f: np.ndarray, offset: np.ndarray) -> np.ndarray:
        """The same poses (..., D) moved by `offset` (3,) metres: pelvis and feet positions."""
        f = np.array(f, dtype=float)
        f[..., :18].reshape(f.shape[:-1] + (3, 6))[..., :3] += offset  # the layout's pelvis, foot_l, foot_r positions
        return f

    def reframe(self, f: np.ndarray, origin: np.ndarray, turn: float) -> np.ndarray:
        """The same poses (..., D) expressed in a frame whose origin is `origin` (3,) and whose
        heading is turned by `turn` radians, both given in the current frame."""
        f = np.array(f, dtype=float)
        back = yaw_matrix(-float(turn))
        for name in ("pelvis", "foot_l", "foot_r"):
            pos, rot = self.layout[f"{name}_position"], self.layout[f"{name}_rotation"]
            f[..., pos] = (f[..., pos] - origin) @ back.T
            f[..., rot] = _to_euler(back @ _from_euler(f[..., rot]))
        return f
