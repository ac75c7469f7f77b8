"""Motion files on the project's character: used as they are when their skeleton is the character's,
else mapped onto it joint role by joint role (motion/retarget.py), whatever their names, extra or
missing leaf joints (fingers, toe ends, twist bones) and rest pose, when their body is alike.

A file fits when
- its skeleton is the character's (names, hierarchy, channels) with every bone below the pelvis
  within `BONE_TOLERANCE_M` of the character's: used as it is; or
- every role the method uses is found in it (`roles.detect_roles`, with the clip's `joint_roles`
  overrides), and no bone of the legs or the spine differs from the character's, relative to the
  leg length, by more than `retarget.BODY_TOLERANCE` (10 %): mapped by its roles, the pelvis path
  scaled by the leg length.
Otherwise `Fit.reasons` says every way it does not.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from studio.model.character import Character
from studio.motion.motion import Motion
from studio.motion.retarget import BODY_BONES, BODY_TOLERANCE, RoleMap, body_differences, map_roles, retarget
from studio.motion.rig import Rig, make_rig
from studio.motion.roles import RoleError, detect_roles
from studio.motion.skeleton import Skeleton

BONE_TOLERANCE_M = 0.01
"""Largest difference in a bone's length (metres) for a file on the character's own skeleton to be used as it is."""
_SHOWN = 6  # names listed in a reason before "and N more"
_SIDE_FRAMES = 200  # frames of a file that tell its left from its right where the names do not


def listed(names: Sequence[str]) -> str:
    """Names joined by commas, the first few and "and N more"."""
    shown = ", ".join(names[:_SHOWN])
    return shown + (f" and {len(names) - _SHOWN} more" if len(names) > _SHOWN else "")


def _below(parents: np.ndarray, top: int) -> list[int]:
    """Joints whose chain to the root passes through ``top`` (``top`` excluded)."""
    chosen = []
    for j in range(len(parents)):
        p = parents[j]
        while p >= 0 and p != top:
            p = parents[p]
        if p == top:
            chosen.append(j)
    return chosen


def skeleton_differences(character: Character, skeleton: Skeleton,
                         tolerance_m: float = BONE_TOLERANCE_M) -> list[str]:
    """Every way ``skeleton`` is not the character's own: joints, hierarchy, channels, bone lengths
    below the pelvis (metres, at the character's scale). Empty when it is."""
    ref = character.skeleton
    if ref.names != skeleton.names:
        reasons = [f"{what}: {listed(names)}" for what, names in (
            ("missing joints", [n for n in ref.names if n not in skeleton.names]),
            ("extra joints", [n for n in skeleton.names if n not in ref.names])) if names]
        return reasons or ["the joints are in another order than the character's"]
    reasons = []
    moved = [n for n, a, b in zip(ref.names, ref.parents, skeleton.parents) if a != b]
    if moved:
        reasons.append(f"joints under another parent: {listed(moved)}")
    rechanneled = [n for n, a, b in zip(ref.names, ref.channels, skeleton.channels) if a != b]
    if rechanneled:
        reasons.append(f"other channels on joints: {listed(rechanneled)}")
    if moved:
        return reasons
    scale = character.metres_per_unit
    below = _below(ref.parents, character.roles["pelvis"])
    ours, theirs = ref.bone_lengths()[below] * scale, skeleton.bone_lengths()[below] * scale
    off = np.flatnonzero(np.abs(theirs - ours) > tolerance_m)
    if off.size:
        worst = off[np.argsort(-np.abs(theirs - ours)[off])]
        bones = [f"{ref.names[below[i]]} {100 * theirs[i]:.1f} cm (character {100 * ours[i]:.1f} cm)" for i in worst]
        reasons.append(f"{off.size} bone(s) differ by more than {100 * tolerance_m:g} cm: {listed(bones)}")
    return reasons


@dataclass(frozen=True, eq=False)
class Fit:
    """How a motion file fits the character: `mapping` None for one on the character's own skeleton
    (or one that does not fit: `reasons`, empty when it fits); `own` the ways it is not the
    character's own skeleton (why it is mapped)."""

    mapping: RoleMap | None = None
    reasons: list[str] = field(default_factory=list)
    own: list[str] = field(default_factory=list)

    @property
    def fits(self) -> bool:
        return not self.reasons


def _same_tree(a: Skeleton, b: Skeleton) -> bool:
    return a.names == b.names and np.array_equal(a.parents, b.parents)


def _bone_joints(mapping: RoleMap, bone: str) -> str:
    top, bottom = BODY_BONES[bone]
    joints = mapping.source.anchors
    joints.setdefault("chest", joints["neck"])
    names = mapping.source.skeleton.names
    return f"{names[joints[top]]} → {names[joints[bottom]]}"


def fit(character: Character, motion: Motion, overrides: dict[str, str] | None = None) -> Fit:
    """How `motion` fits `character` (module docstring); `overrides`: role -> joint name in the file."""
    own = skeleton_differences(character, motion.skeleton)
    if not own and not overrides:
        return Fit()
    try:
        positions = motion.global_positions()[:: max(1, motion.num_frames // _SIDE_FRAMES)]
        roles = detect_roles(motion.skeleton, overrides or None, positions)
    except RoleError as error:
        return Fit(reasons=[str(error)], own=own)
    if _same_tree(motion.skeleton, character.skeleton) and roles.index == character.roles.index:
        rig = Rig(motion.skeleton, roles, character.rig.frames)  # the same joints, other lengths: the same frames
    else:
        rig = make_rig(motion.skeleton, roles, motion)
    mapping = map_roles(rig, character.rig)
    reasons = [f"its body differs from the character's: the {bone.replace('_', ' ')} "
               f"({_bone_joints(mapping, bone)}) is {theirs:.3f} of the leg length, the character's "
               f"{ours:.3f} ({100 * (theirs / ours - 1):+.0f} %, more than {100 * BODY_TOLERANCE:g} %)"
               for bone, theirs, ours in body_differences(mapping)]
    return Fit(mapping, reasons, own)


@lru_cache(maxsize=64)
def _mapped(motion: Motion, character: Character, overrides: tuple[tuple[str, str], ...]) -> tuple[Motion, Fit]:
    result = fit(character, motion, dict(overrides))
    return (retarget(motion, result.mapping) if result.mapping is not None and result.fits else motion), result


def on_character(character: Character, motion: Motion, overrides: dict[str, str] | None = None) -> Motion:
    """`motion` on the character's skeleton: itself, or mapped by its roles (kept for the same motion,
    character and overrides). Raises ValueError with the reasons when it does not fit."""
    mapped, result = _mapped(motion, character, tuple(sorted((overrides or {}).items())))
    if not result.fits:
        raise ValueError("; ".join(result.reasons))
    return mapped
