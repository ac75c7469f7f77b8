"""Role-based retargeting: a motion of one rig played on another, joint role by joint role.

One mapping (`RoleMap`) serves both directions: a file onto the project's character (import), a take
onto another rig (export); `RoleMap.reversed()` maps back, with the inverse corrections.

- **Anchors** (rig.py): the roles both rigs have, and the chest. Two anchors on one joint (a rig
  without a neck joint: neck = head) keep the later.
- **Rest-pose difference**: each anchor's world rotation carries over through one fixed correction
  A = W_source · W_targetᵀ of the anchors' anatomical frames (rig.py): G_target = G_source · A puts
  the target's body part where the source's is (G_target W_target = G_source W_source), bone
  direction and twist, whatever either rig's rest pose (T-pose, A-pose, Bandai's bones along ±X).
- **Joints between anchors**: where both rigs have as many between the same two anchors, each takes
  its source joint's world rotation through its own correction (rig.py frames them too); otherwise, on the spine
  and the neck (Spine, Chest, Neck1), they share the turn Q between their two anchors equally,
  Q^(1/n) each, composing back to the anchors exactly, and elsewhere (a pelvis-to-hip bone, a twist
  bone) they keep their rest rotation.
- **Joints beyond the anchors** (fingers, toe ends, eyes): one with the same name on both rigs, under
  the same-named (or paired) parent, keeps its rotation relative to its parent through the parent's
  correction A: R_target = Aᵀ · R_source · A, so G_target = G_source · A for it too (CMU 01_01's and
  Xia's LeftFingerBase, LThumb: the same joints, where only the index finger's name differs). The
  others keep their rest rotation: the source's are `left_out`, the target's `at_rest`.
- **The pelvis** moves to the source pelvis' world position times the ratio of the leg lengths
  (thigh + shin, `units.leg_length`), in the target's units; it is written on the pelvis or the
  nearest joint above it with position channels, the joints above it keep their rest transforms.
  Every other joint keeps its offset (no bone changes length); the Euler angles are in each target
  joint's own channel order.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .motion import Motion
from .rig import ANCHORS, Rig, anchor_joints
from .rotations import matrix_to_euler, rotation_share
from .skeleton import Skeleton
from .units import leg_length, segment_length

_FLEXIBLE = ("chest", "neck", "head")
"""Anchors whose joints above them (up to the previous anchor) share the turn: the spine and neck."""
BODY_BONES = {"thigh_l": ("hip_l", "knee_l"), "thigh_r": ("hip_r", "knee_r"), "shin_l": ("knee_l", "ankle_l"),
              "shin_r": ("knee_r", "ankle_r"), "spine": ("pelvis", "chest")}
"""The bones whose length, relative to the leg length, says whether two bodies are alike."""
BODY_TOLERANCE = 0.10
"""Largest relative difference of a body bone / leg length between two skeletons that still fit."""


def _chains(skeleton: Skeleton, anchors: dict[str, int]) -> dict[str, list[int]]:
    """Anchor -> the joints strictly between it and the anchor above it, top to bottom (none for the pelvis)."""
    joints = set(anchors.values())
    chains = {}
    for name, j in anchors.items():
        if name == "pelvis":
            continue
        between = []
        for a in skeleton.ancestors(j):
            if a in joints:
                break
            between.append(a)
        chains[name] = between[::-1]
    return chains


@dataclass(frozen=True, eq=False)
class RoleMap:
    """How the joints of the `source` rig play on the `target` rig (`map_roles` makes one).

    pairs: anchor -> (source joint, target joint), ANCHORS order, for the anchors both have.
    """

    source: Rig
    target: Rig
    pairs: dict[str, tuple[int, int]]

    def reversed(self) -> "RoleMap":
        """The map from target back to source."""
        return RoleMap(self.target, self.source, {a: (t, s) for a, (s, t) in self.pairs.items()})

    def rows(self) -> list[tuple[str, str | None, str | None]]:
        """(anchor, source joint name, target joint name) for every anchor either rig has."""
        source, target = self.source.anchors, self.target.anchors
        return [(a, self.source.skeleton.names[source[a]] if a in source else None,
                 self.target.skeleton.names[target[a]] if a in target else None)
                for a in ANCHORS if a in source or a in target]

    @cached_property
    def _source_chains(self) -> dict[str, list[int]]:
        return _chains(self.source.skeleton, {a: s for a, (s, _) in self.pairs.items()})

    @cached_property
    def _target_chains(self) -> dict[str, list[int]]:
        return _chains(self.target.skeleton, {a: t for a, (_, t) in self.pairs.items()})

    @cached_property
    def _above(self) -> dict[str, str]:
        """Anchor -> the anchor above it on the target (where its chain starts)."""
        on_target = {t: a for a, (_, t) in self.pairs.items()}
        parents = self.target.skeleton.parents
        return {anchor: on_target[int(parents[chain[0] if chain else self.pairs[anchor][1]])]
                for anchor, chain in self._target_chains.items()}

    @cached_property
    def _carried(self) -> dict[int, tuple[int, np.ndarray]]:
        """Target joint -> (source joint, A) for every joint whose world rotation carries over exactly:
        the anchors, the joints between them paired one to one."""
        carried = {t: (src, self.corrections[a]) for a, (src, t) in self.pairs.items()}
        for anchor, chain in self._target_chains.items():
            matched = self._source_chains[anchor]
            if chain and len(matched) == len(chain):
                carried |= {t: (src, a) for src, t, a in zip(matched, chain, self.between_corrections(anchor))}
        return carried

    @cached_property
    def named(self) -> dict[int, tuple[int, np.ndarray]]:
        """Target joint -> (source joint, A of its parent) for the joints beyond the anchors carried by
        name (module docstring), parents before children."""
        source, target = self.source.skeleton, self.target.skeleton
        carried, named = dict(self._carried), {}
        above = set(target.ancestors(self.pairs["pelvis"][1]))
        for t, name in enumerate(target.names):
            if t in carried or t in above or name not in source.names or target.parents[t] not in carried:
                continue
            src, (parent, a) = source.index(name), carried[int(target.parents[t])]
            if source.parents[src] == parent and src not in {s for s, _ in carried.values()}:
                carried[t] = named[t] = (src, a)
        return named

    @staticmethod
    def _unused(rig: Rig, joints: list[int], chains: dict[str, list[int]]) -> list[str]:
        kept = set(joints) | {j for chain in chains.values() for j in chain}
        kept |= set(rig.skeleton.ancestors(rig.anchors["pelvis"]))
        return [n for j, n in enumerate(rig.skeleton.names) if j not in kept]

    @property
    def left_out(self) -> list[str]:
        """Names of the source joints whose motion is not carried over (fingers, toe ends, unmapped roles)."""
        return self._unused(self.source, [s for s, _ in self.pairs.values()] + [s for s, _ in self.named.values()],
                            self._source_chains)

    @property
    def at_rest(self) -> list[str]:
        """Names of the target joints that keep their rest rotation because nothing maps onto them."""
        return self._unused(self.target, [t for _, t in self.pairs.values()] + list(self.named), self._target_chains)

    @cached_property
    def corrections(self) -> dict[str, np.ndarray]:
        """Anchor -> (3, 3) A = W_source · W_targetᵀ, with G_target = G_source · A (module docstring)."""
        return {a: self.source.frames[s] @ self.target.frames[t].T for a, (s, t) in self.pairs.items()}

    def between_corrections(self, anchor: str) -> np.ndarray:
        """(n, 3, 3) A of the joints between `anchor` and the one above it, where both rigs have n."""
        pairs = zip(self._source_chains[anchor], self._target_chains[anchor])
        return np.stack([self.source.frames[s] @ self.target.frames[t].T for s, t in pairs])

    @property
    def scale(self) -> float:
        """Target / source leg length, in their own units: the factor on the pelvis' path."""
        return (leg_length(self.target.skeleton, self.target.roles)
                / leg_length(self.source.skeleton, self.source.roles))


def map_roles(source: Rig, target: Rig) -> RoleMap:
    """The RoleMap from the `source` rig to the `target` rig."""
    source_joints, target_joints = source.anchors, target.anchors
    both = [a for a in ANCHORS if a in source_joints and a in target_joints]
    on_source = {source_joints[a]: a for a in both}  # one joint playing two anchors keeps the later
    on_target = {target_joints[a]: a for a in both}
    pairs = {a: (source_joints[a], target_joints[a]) for a in both
             if on_source[source_joints[a]] == a and on_target[target_joints[a]] == a}
    return RoleMap(source, target, pairs)


def body_differences(mapping: RoleMap, tolerance: float = BODY_TOLERANCE) -> list[tuple[str, float, float]]:
    """(bone, source ratio, target ratio) for every BODY_BONES bone whose length over the leg length
    (mean thigh + shin) differs between the two rigs by more than `tolerance` of the target's."""
    out, ratios = [], []
    for rig in (mapping.source, mapping.target):
        joints, leg = rig.anchors, leg_length(rig.skeleton, rig.roles)
        joints.setdefault("chest", joints["neck"])
        ratios.append({bone: segment_length(rig.skeleton, joints[top], joints[bottom]) / leg
                       for bone, (top, bottom) in BODY_BONES.items()})
    for bone in BODY_BONES:
        source, target = ratios[0][bone], ratios[1][bone]
        if abs(source - target) > tolerance * target:
            out.append((bone, source, target))
    return out


def retarget(motion: Motion, mapping: RoleMap) -> Motion:
    """`motion` (on mapping.source) played on mapping.target: a Motion with the target's skeleton,
    units and channel orders, the same frames and frame time (module docstring for the rules).

    Raises ValueError when the target has no position channels on or above its pelvis (its body
    could not move)."""
    source, target = mapping.source.skeleton, mapping.target.skeleton
    if not source.same_layout(motion.skeleton):
        raise ValueError("the motion is not on the map's source skeleton")
    frames = motion.num_frames
    positions, world_s = motion.global_transforms()
    world = {a: world_s[:, s] @ mapping.corrections[a] for a, (s, _) in mapping.pairs.items()}
    local = np.broadcast_to(np.eye(3), (frames, target.num_joints, 3, 3)).copy()
    pelvis = mapping.pairs["pelvis"][1]
    local[:, pelvis] = world["pelvis"]  # the joints above it keep their rest (identity) rotations
    for anchor, chain in mapping._target_chains.items():
        top, t = mapping._above[anchor], mapping.pairs[anchor][1]
        matched = mapping._source_chains[anchor]
        if chain and len(matched) == len(chain):  # one to one
            between = world_s[:, matched] @ mapping.between_corrections(anchor)
            frames_above = np.concatenate([world[top][:, None], between], axis=1)
            local[:, chain] = np.swapaxes(frames_above[:, :-1], -1, -2) @ between
            local[:, t] = np.swapaxes(between[:, -1], -1, -2) @ world[anchor]
            continue
        turn = np.swapaxes(world[top], -1, -2) @ world[anchor]
        if anchor in _FLEXIBLE:
            local[:, chain + [t]] = rotation_share(turn, 1.0 / (len(chain) + 1))[:, None]
        else:
            local[:, t] = turn
    for t, (src, a) in mapping.named.items():  # R_target = Aᵀ R_source A
        parent = source.parents[src]
        local[:, t] = a.T @ np.swapaxes(world_s[:, parent], -1, -2) @ world_s[:, src] @ a
    translations = np.broadcast_to(target.offsets, (frames, target.num_joints, 3)).copy()
    mover = target.mover(pelvis)
    if mover is None:
        raise ValueError(f"the target skeleton has no position channels on its pelvis "
                         f"{target.names[pelvis]!r} or above it: its body cannot move")
    rest = target.rest_positions()
    goal = positions[:, mapping.pairs["pelvis"][0]] * mapping.scale
    translations[:, mover] = goal - rest[pelvis] + target.offsets[mover]
    euler = matrix_to_euler(local, [target.rotation_order(j) for j in range(target.num_joints)])
    return Motion(target, translations, euler, motion.frame_time)
