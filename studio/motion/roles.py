"""Joint roles: which joint of a skeleton is the pelvis, a knee, a hand, ... (topology first, names second).

Names mislead ("Shoulder" is the clavicle in Bandai and CMU but the upper arm in Boxing_Toes; every
file calls its pelvis "Hips"), so roles come from the tree and its bone lengths:

- pelvis: the first joint, from the root down, where two or more substantial branches leave (legs
  and spine); the spine is the branch with the most leaves, the legs the two longest others.
- chest (the joint the neck leaves): the first joint up the spine where two or more substantial
  branches leave; one holds the head (below), the others are arms.
- a limb (leg or arm) follows its chain down to the first joint that branches (fingers) or ends,
  drops trailing short bones (toes, finger ends: shorter than half the limb's longest bone), and
  takes the last two long bones: hip-knee-ankle, upper arm-forearm-hand. The joint before the upper
  arm is the clavicle, the joint after the ankle the toes. Joints at the same place (zero offset)
  count as one, named by the first of them (CMU: LeftHand, not LeftFingerBase).
- head chain: the shortest branch at the chest (or the only one with a joint named "head": an arm
  cut down to its clavicle is shorter); neck is its first joint, head the joint where it branches or
  ends (a skeleton with no neck joint, like AV_8Walk, gets neck = head). A chain of fewer than two
  bones is no limb: its roles stay missing.
Left/right come from names where they are unambiguous ("Left", "_L", "LThumb"), otherwise from
geometry: the character's left is up x forward (BVH: +X when it faces +Z with Y up), forward from
the feet (ankle -> toes, or the knees' bend), measured on real frames when `positions` are given.
"""
from __future__ import annotations

import functools
import re
from dataclasses import dataclass

import numpy as np

from .skeleton import Skeleton

ROLES = ("pelvis", "neck", "head", "clavicle_l", "clavicle_r", "upper_arm_l", "upper_arm_r",
         "forearm_l", "forearm_r", "hand_l", "hand_r", "hip_l", "hip_r", "knee_l", "knee_r",
         "ankle_l", "ankle_r", "toes_l", "toes_r")
OPTIONAL_ROLES = ("toes_l", "toes_r", "clavicle_l", "clavicle_r")
REQUIRED_ROLES = tuple(r for r in ROLES if r not in OPTIONAL_ROLES)

LEG_ROLES = ("hip", "knee", "ankle", "toes")
# a limb's joints found by `_limb` -> the role each one plays on a leg and on an arm
_LEG_PARTS = {"top": "hip", "mid": "knee", "end": "ankle", "after": "toes"}
_ARM_PARTS = {"before": "clavicle", "top": "upper_arm", "mid": "forearm", "end": "hand"}
SIGNIFICANT = 0.05  # a branch shorter than this share of the skeleton's span is a detail (fingers, eyes)
SHORT_TAIL = 0.5    # a limb's trailing bone shorter than this share of its longest bone is toes/fingers
_END_MARKER = re.compile(r"(end|nub|top|tip)(_?site)?$", re.IGNORECASE)  # leaf joints standing for an End Site
_NAME_TOKENS = re.compile(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+|\d+")


class RoleError(ValueError):
    """Roles that could not be found (`missing`; `found` holds role -> joint of those that were),
    or an override naming an unknown role or joint."""

    def __init__(self, message: str, missing: tuple[str, ...] = (), found: dict[str, int] | None = None):
        super().__init__(message)
        self.missing = missing
        self.found = dict(found or {})


@dataclass(frozen=True)
class JointRoles:
    """Role -> joint index for one skeleton.

    index:   role -> joint index (optional roles may be absent).
    spine:   joints strictly above the pelvis up to the joint the neck leaves, bottom to top.
    parents: (J,) the skeleton's parent indices, for `upper_body`.
    """

    index: dict[str, int]
    spine: tuple[int, ...]
    parents: tuple[int, ...]

    def __getitem__(self, role: str) -> int:
        try:
            return self.index[role]
        except KeyError:
            raise KeyError(f"role {role!r} is not mapped for this skeleton") from None

    def get(self, role: str) -> int | None:
        return self.index.get(role)

    def leg(self, side: str) -> tuple[int, int, int, int | None]:
        """Hip, knee, ankle and toes (None when absent) of side "l" or "r"."""
        if side not in ("l", "r"):
            raise ValueError(f"side must be 'l' or 'r', not {side!r}")
        return (self[f"hip_{side}"], self[f"knee_{side}"], self[f"ankle_{side}"], self.get(f"toes_{side}"))

    @property
    def upper_body(self) -> tuple[int, ...]:
        """Joints of the spine subtree, hands and head included, fingers and above-head joints not; file order."""
        top = self.spine[0] if self.spine else self["neck"]
        ends = {self.index[r] for r in ("hand_l", "hand_r", "head") if r in self.index}
        legs = {self.index[f"{r}_{s}"] for r in LEG_ROLES for s in "lr" if f"{r}_{s}" in self.index}
        chosen = []
        for j in range(len(self.parents)):
            ancestors = _ancestors(self.parents, j)
            if (j == top or top in ancestors) and j not in legs and not ends.intersection(ancestors):
                chosen.append(j)
        return tuple(chosen)

    def names(self, skeleton: Skeleton) -> dict[str, str]:
        """Role -> joint name, in ROLES order."""
        return {r: skeleton.names[self.index[r]] for r in ROLES if r in self.index}


def _ancestors(parents, j: int) -> list[int]:
    out = []
    j = parents[j]
    while j >= 0:
        out.append(int(j))
        j = parents[j]
    return out


def name_side(name: str) -> str | None:
    """'l' or 'r' when a joint name says its side unambiguously ("LeftArm", "Hand_L", "LThumb"), else None."""
    base = name.rsplit(":", 1)[-1]
    low = base.lower()
    words = {"l": "left" in low, "r": "right" in low}
    if not any(words.values()):
        tokens = {t.lower() for t in _NAME_TOKENS.findall(base)}
        words = {"l": "l" in tokens, "r": "r" in tokens}
    if words["l"] == words["r"]:
        return None
    return "l" if words["l"] else "r"


class _Tree:
    """The skeleton as a tree with bone lengths, end-marker leaves (HeadTop_End) treated as End Sites."""

    def __init__(self, skeleton: Skeleton):
        self.parents = skeleton.parents
        self.bone = skeleton.bone_lengths()
        num = skeleton.num_joints
        marker = [_END_MARKER.search(n) is not None and not skeleton.children(j)
                  for j, n in enumerate(skeleton.names)]
        self.kids = [[c for c in skeleton.children(j) if not marker[c]] for j in range(num)]
        self.reach = np.zeros(num)  # longest way down from each joint, End Sites included
        for e, j in enumerate(skeleton.end_sites):
            self.reach[j] = max(self.reach[j], np.linalg.norm(skeleton.end_offsets[e]))
        self.leaves = np.zeros(num, dtype=int)
        for j in range(num - 1, -1, -1):
            self.leaves[j] += not self.kids[j]
            p = self.parents[j]
            if p >= 0:
                self.reach[p] = max(self.reach[p], self.bone[j] + self.reach[j])
                self.leaves[p] += self.leaves[j] if not marker[j] else 0
        # the skeleton's size: the longest way through a branching joint (hand to foot, hand to hand);
        # not the reach from the root, which counts a root's placement offset (Bandai: up to 4.5 m)
        spans = [sum(sorted(self.branch(c) for c in self.kids[j])[-2:]) for j in range(num) if len(self.kids[j]) > 1]
        self.span = max(max(spans, default=float(self.reach.max())), 1e-12)

    def branch(self, c: int) -> float:
        return float(self.bone[c] + self.reach[c])

    def subtree(self, j: int) -> set[int]:
        """`j` and its descendants."""
        inside = {j}
        for k in range(j + 1, len(self.parents)):
            if self.parents[k] in inside:
                inside.add(k)
        return inside

    def significant(self, j: int) -> list[int]:
        return [c for c in self.kids[j] if self.branch(c) >= SIGNIFICANT * self.span]

    def chain(self, start: int) -> list[int]:
        """Joints from `start` down to the first one that branches or ends."""
        path = [start]
        while len(self.kids[path[-1]]) == 1:
            path.append(self.kids[path[-1]][0])
        return path

    def group_start(self, path: list[int], k: int) -> int:
        """Index in `path` of the first joint at the same place as path[k] (zero-length bones merged)."""
        while k > 0 and self.bone[path[k]] <= 1e-6 * self.span:
            k -= 1
        return k


def _limb(tree: _Tree, start: int) -> tuple[dict[str, int], list[int]] | None:
    """Joints of one limb from its first joint: {'before','top','mid','end','after'} -> joint, and its chain.

    None when the chain has fewer than two bones (an arm cut down to its clavicle).
    """
    path = tree.chain(start)
    e = tree.group_start(path, len(path) - 1)
    longest = max(tree.bone[j] for j in path)
    while e > 0 and tree.bone[path[e]] < SHORT_TAIL * longest:
        e = tree.group_start(path, e - 1)
    if e == 0 or tree.group_start(path, e - 1) == 0:
        return None  # fewer than two bones: a stump, not a limb
    m = tree.group_start(path, e - 1)
    t = tree.group_start(path, m - 1)
    found = {"end": path[e], "mid": path[m], "top": path[t]}
    if t > 0:
        found["before"] = path[tree.group_start(path, t - 1)]
    after = next((j for j in path[e + 1:] if tree.bone[j] > 1e-6 * tree.span), None)
    if after is not None:
        found["after"] = after
    return found, path[: e + 1]


def _sides_by_name(chains: list[list[int]], skeleton: Skeleton) -> list[str] | None:
    votes = []
    for chain in chains:
        sides = {name_side(skeleton.names[j]) for j in chain} - {None}
        votes.append(sides.pop() if len(sides) == 1 else None)
    if None in votes or len(set(votes)) != len(votes):
        return None
    return votes


def _left_axis(positions: np.ndarray, pelvis: int, chest: int | None, legs: list[dict[str, int]]):
    """(F, 3) the character's left per frame: up x forward, forward from the feet or the knees' bend."""
    up = positions[:, chest] - positions[:, pelvis] if chest is not None else np.array([[0.0, 1.0, 0.0]])
    up = up / np.maximum(np.linalg.norm(up, axis=-1, keepdims=True), 1e-12)
    forward = np.zeros_like(positions[:, 0])
    for leg in legs:
        if {"end", "after"} <= leg.keys():
            forward = forward + positions[:, leg["after"]] - positions[:, leg["end"]]
        elif {"top", "mid", "end"} <= leg.keys():
            forward = forward + positions[:, leg["mid"]] - (positions[:, leg["top"]] + positions[:, leg["end"]]) / 2
    forward = forward - up * np.sum(forward * up, axis=-1, keepdims=True)
    left = np.cross(up, forward)
    return left / np.maximum(np.linalg.norm(left, axis=-1, keepdims=True), 1e-12)


def _sides_by_geometry(joints: list[int], base: int, left: np.ndarray, positions: np.ndarray) -> list[str] | None:
    """Sides of one or two limbs from where their top joints sit along the character's left (F, 3)."""
    other = joints[1] if len(joints) == 2 else base
    score = float(np.mean(np.sum((positions[:, joints[0]] - positions[:, other]) * left, axis=-1)))
    if not score:
        return None
    first = "l" if score > 0 else "r"
    return [first, "r" if first == "l" else "l"][: len(joints)]


def _head_branch(tree: _Tree, starts: list[int], names: list[str]) -> int:
    """Of the branches leaving the chest, the one holding the head: the shortest, unless exactly one
    of them has a joint named "head" (an arm cut down to a stump is shorter than the head)."""
    named = [c for c in starts if any("head" in names[j].lower() for j in tree.subtree(c))]
    return named[0] if len(named) == 1 else min(starts, key=tree.branch)


def _detect(skeleton: Skeleton, positions: np.ndarray) -> tuple[dict[str, int], list[str]]:
    """Role -> joint for every role found, and notes on why some were not."""
    tree = _Tree(skeleton)
    index: dict[str, int] = {}
    pelvis = int(max(np.flatnonzero(skeleton.parents < 0), key=lambda r: tree.reach[r]))
    while len(tree.significant(pelvis)) == 1:
        pelvis = tree.significant(pelvis)[0]
    branches = tree.significant(pelvis)
    if len(branches) < 2:
        return index, ["no joint where the legs and the spine leave"]
    index["pelvis"] = pelvis
    spine_start = max(branches, key=lambda c: (tree.leaves[c], tree.branch(c)))
    leg_starts = sorted((c for c in branches if c != spine_start), key=tree.branch, reverse=True)[:2]
    legs = [limb for limb in map(functools.partial(_limb, tree), leg_starts) if limb]

    chest = spine_start
    while len(tree.significant(chest)) == 1:
        chest = tree.significant(chest)[0]
    tops = tree.significant(chest)
    arms = []
    if tops:
        head_start = _head_branch(tree, tops, skeleton.names)
        head_chain = tree.chain(head_start)
        index["head"] = head_chain[tree.group_start(head_chain, len(head_chain) - 1)]
        index["neck"] = head_chain[0]
        arm_starts = sorted((c for c in tops if c != head_start), key=tree.branch, reverse=True)[:2]
        arms = [limb for limb in map(functools.partial(_limb, tree), arm_starts) if limb]
    else:
        chest = None

    left, notes = None, []
    for limbs, base, parts in ((legs, pelvis, _LEG_PARTS), (arms, chest, _ARM_PARTS)):
        if not limbs:
            continue
        chains = [chain for _, chain in limbs]
        sides = _sides_by_name(chains, skeleton)
        if sides is None:
            if left is None:
                left = _left_axis(positions, pelvis, chest, [found for found, _ in legs])
            anchors = [found.get("top", found["end"]) for found, _ in limbs]
            sides = _sides_by_geometry(anchors, base, left, positions)
            if sides is None:
                notes.append(f"left and right {'legs' if parts is _LEG_PARTS else 'arms'} could not be told "
                             "apart (no side in the names; pass positions of real frames)")
        for (found, _), side in zip(limbs, sides or ()):
            index.update({f"{role}_{side}": found[part] for part, role in parts.items() if part in found})
    return index, notes


def detect_roles(skeleton: Skeleton, overrides: dict[str, str] | None = None,
                 positions: np.ndarray | None = None) -> JointRoles:
    """Map the skeleton's joints to ROLES (see the module docstring for the rules).

    overrides: role -> joint name; wins over detection.
    positions: (F, J, 3) or (J, 3) world joint positions of real frames (`motion.global_positions()`),
               used only where names leave left/right open; default the rest pose (all rotations zero).
    Raises RoleError naming every required role not found, or an unknown role / joint in overrides.
    """
    positions = skeleton.rest_positions()[None] if positions is None else np.asarray(positions, dtype=float)
    if positions.ndim == 2:
        positions = positions[None]
    index, notes = _detect(skeleton, positions)
    for role, name in (overrides or {}).items():
        if role not in ROLES:
            raise RoleError(f"unknown role {role!r} in overrides; roles are {', '.join(ROLES)}")
        if name not in skeleton.names:
            raise RoleError(f"override {role}={name!r}: the skeleton has no joint named {name!r}")
        index[role] = skeleton.index(name)
    missing = tuple(r for r in REQUIRED_ROLES if r not in index)
    if missing:
        why = "".join(f"; {note}" for note in notes)
        raise RoleError(f"could not find the joint for role(s) {', '.join(missing)}{why}; "
                        "name them with overrides (role=joint name)", missing, index)
    spine = _ancestors(skeleton.parents, index["neck"])
    if index["pelvis"] not in spine:
        raise RoleError(f"the pelvis {skeleton.names[index['pelvis']]!r} is not above the neck "
                        f"{skeleton.names[index['neck']]!r}", ("pelvis", "neck"),
                        {r: j for r, j in index.items() if r not in ("pelvis", "neck")})
    spine = tuple(reversed(spine[: spine.index(index["pelvis"])]))
    return JointRoles(dict(sorted(index.items(), key=lambda kv: ROLES.index(kv[0]))), spine,
                      tuple(int(p) for p in skeleton.parents))
