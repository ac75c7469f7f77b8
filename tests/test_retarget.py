"""Role-based retargeting (motion/rig.py, motion/retarget.py) on every skeleton of ../shared/data:
bone directions carried over exactly, no bone changes length, the pelvis path scaled by leg length,
twists recovered whatever the rest pose, joints between anchors composed, and back again."""
from __future__ import annotations

import dataclasses
import functools
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from studio.motion import bvh
from studio.motion.retarget import body_differences, map_roles, retarget
from studio.motion.rig import make_rig, rests_as_a_body
from studio.motion.roles import detect_roles
from studio.motion.rotations import matrix_to_euler
from studio.motion.units import leg_length

from skeleton_files import DATA, FILES

BANDAI = "bandai/walk/dataset-1_walk_normal_001.bvh"
RIGS = {family: path for family, path in FILES.items() if not family.startswith("bandai")}
ROLE_BONES = [(f"{a}_{s}", f"{b}_{s}") for s in "lr" for a, b in (
    ("clavicle", "upper_arm"), ("upper_arm", "forearm"), ("forearm", "hand"),
    ("hip", "knee"), ("knee", "ankle"), ("ankle", "toes"))] + [("neck", "head")]


@functools.cache
def _motion(path: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        return bvh.load(DATA / path)


@functools.cache
def _rig(path: str):
    motion = _motion(path)
    return make_rig(motion.skeleton, detect_roles(motion.skeleton), motion)


def _directions(motion, rig, bones):
    """bone -> (F, 3) unit world directions of the bones whose two ends are distinct joints of `rig`."""
    positions, joints = motion.global_positions(), rig.anchors
    out = {}
    for a, b in bones:
        if a in joints and b in joints and joints[a] != joints[b]:
            d = positions[:, joints[b]] - positions[:, joints[a]]
            out[(a, b)] = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return out


def _angles_deg(u, v):
    return np.degrees(np.arccos(np.clip(np.sum(u * v, axis=-1), -1.0, 1.0)))


@pytest.mark.parametrize("name", RIGS)
def test_a_bandai_walk_on_every_rig_points_every_role_bone_the_same_way(name):
    source, rig = _motion(BANDAI), _rig(RIGS[name])
    mapping = map_roles(_rig(BANDAI), rig)
    out = retarget(source, mapping)
    assert out.skeleton is rig.skeleton and out.frame_time == source.frame_time
    assert out.num_frames == source.num_frames
    want, got = _directions(source, mapping.source, ROLE_BONES), _directions(out, rig, ROLE_BONES)
    shared = [bone for bone in want if bone in got and all(a in mapping.pairs for a in bone)]
    assert len(shared) >= 10  # the limbs (test_mocapbank has no toes), and the neck where both have one
    for bone in shared:  # exactly, but where the rig has joints between neck and head (CMU's Neck1)
        assert _angles_deg(want[bone], got[bone]).max() < (3.0 if bone == ("neck", "head") else 1e-4), bone
    # no bone changes length: every joint sits at its offset's distance from its parent
    positions, parents = out.global_positions(), rig.skeleton.parents
    lengths = np.linalg.norm(positions[:, 1:] - positions[:, parents[1:]], axis=-1)
    moving = np.ones(rig.skeleton.num_joints, dtype=bool)
    moving[[mapping.pairs["pelvis"][1]] + [j for j in range(rig.skeleton.num_joints) if parents[j] < 0]] = False
    np.testing.assert_allclose(lengths[:, moving[1:]], np.broadcast_to(rig.skeleton.bone_lengths()[1:][moving[1:]],
                                                                      lengths[:, moving[1:]].shape), atol=1e-9)
    # the pelvis path, scaled by the leg lengths, in the rig's units
    ratio = leg_length(rig.skeleton, rig.roles) / leg_length(source.skeleton, mapping.source.roles)
    np.testing.assert_allclose(positions[:, mapping.pairs["pelvis"][1]],
                               source.global_positions()[:, mapping.pairs["pelvis"][0]] * ratio, atol=1e-9)


@pytest.mark.parametrize("name", RIGS)
def test_there_and_back_again_keeps_the_role_bones_within_2_degrees(name):
    source, bandai = _motion(BANDAI), _rig(BANDAI)
    mapping = map_roles(bandai, _rig(RIGS[name]))
    back = retarget(retarget(source, mapping), mapping.reversed())
    want, got = _directions(source, bandai, ROLE_BONES), _directions(back, bandai, ROLE_BONES)
    kept = [bone for bone in want if all(a in mapping.pairs for a in bone)]
    for bone in kept:
        assert _angles_deg(want[bone], got[bone]).max() < 2.0, bone
    np.testing.assert_allclose(back.global_positions()[:, bandai.anchors["pelvis"]],
                               source.global_positions()[:, bandai.anchors["pelvis"]], atol=1e-9)


def _scrambled(motion, rig, seed=7):
    """The same motion (same world joint positions) on a rig whose limb joints have other local axes:
    each limb joint's frame turned by a random rotation (the hand's and the toes' with their parent's),
    as an authoring tool's joint orients do (Bandai's bones all along ±X at rest)."""
    rng = np.random.default_rng(seed)
    skeleton, joints = motion.skeleton, rig.anchors
    turn = np.broadcast_to(np.eye(3), (skeleton.num_joints, 3, 3)).copy()
    for s in "lr":
        for role, shared in (("clavicle", ()), ("upper_arm", ()), ("forearm", ("hand",)), ("hip", ()), ("knee", ()),
                             ("ankle", ("toes",))):
            q = Rotation.random(random_state=rng).as_matrix()
            for r in (role, *shared):
                if f"{r}_{s}" in joints:
                    turn[joints[f"{r}_{s}"]] = q
    parents = skeleton.parents
    above = np.stack([turn[p] if p >= 0 else np.eye(3) for p in parents])
    offsets = np.einsum("jba,jb->ja", above, skeleton.offsets)
    local = np.swapaxes(above, -1, -2) @ motion.local_rotations() @ turn
    orders = [skeleton.rotation_order(j) for j in range(skeleton.num_joints)]
    new = dataclasses.replace(skeleton, offsets=offsets)
    translations = np.einsum("jba,fjb->fja", above, motion.translations)
    return dataclasses.replace(motion, skeleton=new, translations=translations, euler=matrix_to_euler(local, orders))


def test_twists_come_back_whatever_the_joint_axes_of_the_rest_pose():
    """A rig whose limb joints have scrambled axes (its rest pose a heap of bones) retargeted onto the
    original: the hinge axes measured on the frames recover every local rotation."""
    motion = _motion(RIGS["xia"])
    rig = make_rig(motion.skeleton, detect_roles(motion.skeleton), motion, measure=True)  # both measured
    scrambled = _scrambled(motion, rig)
    np.testing.assert_allclose(scrambled.global_positions(), motion.global_positions(), atol=1e-9)
    assert not np.allclose(scrambled.skeleton.rest_positions(), motion.skeleton.rest_positions(), atol=1.0)
    other = make_rig(scrambled.skeleton, detect_roles(scrambled.skeleton), scrambled)
    assert not rests_as_a_body(scrambled.skeleton, other.roles) and rests_as_a_body(motion.skeleton, rig.roles)
    out = retarget(scrambled, map_roles(other, rig))
    carried = sorted(rig.frames)  # anchors and the joints between them: all but fingers and thumbs
    error = Rotation.from_matrix(out.local_rotations()[:, carried]).inv() * Rotation.from_matrix(
        motion.local_rotations()[:, carried])
    assert np.degrees(error.magnitude()).max() < 1e-4


def test_the_rest_pose_axes_alone_miss_the_twist_the_frames_recover():
    """Without frames the scrambled rig's hinges come from its rest pose, which is no body: the thighs
    turn about themselves, which is why import and export measure the rigs on their motions."""
    motion = _motion(RIGS["xia"])
    rig = make_rig(motion.skeleton, detect_roles(motion.skeleton), motion, measure=True)
    scrambled = _scrambled(motion, rig)
    blind = make_rig(scrambled.skeleton, detect_roles(scrambled.skeleton, positions=scrambled.global_positions()[:50]),
                     scrambled, measure=False)
    out = retarget(scrambled, map_roles(blind, rig))
    hip = rig.anchors["hip_l"]
    error = Rotation.from_matrix(out.local_rotations()[:, hip]).inv() * Rotation.from_matrix(motion.local_rotations()[:, hip])
    assert np.degrees(error.magnitude()).min() > 5.0


def test_joints_between_anchors_share_the_turn_or_match_one_to_one():
    source, bandai = _motion(BANDAI), _rig(BANDAI)
    cmu = _rig(RIGS["xia"])
    out = retarget(source, map_roles(bandai, cmu))
    names = cmu.skeleton.names
    local = out.local_rotations()
    spine = [names.index(n) for n in ("LowerBack", "Spine", "Spine1")]  # Bandai has Spine, Chest: 2 against 3
    np.testing.assert_allclose(local[:, spine[0]], local[:, spine[1]], atol=1e-12)
    np.testing.assert_allclose(local[:, spine[1]], local[:, spine[2]], atol=1e-12)
    _, world = out.global_transforms()
    _, world_source = source.global_transforms()
    corrections = map_roles(bandai, cmu).corrections
    np.testing.assert_allclose(world[:, names.index("Spine1")],
                               world_source[:, bandai.anchors["chest"]] @ corrections["chest"], atol=1e-9)
    # Boxing has Ab, Chest like Bandai's Spine, Chest: one to one, and back exactly
    boxing = _rig(RIGS["boxing"])
    back = retarget(retarget(source, map_roles(bandai, boxing)), map_roles(boxing, bandai))
    np.testing.assert_allclose(back.local_rotations(), source.local_rotations(), atol=1e-9)


def test_a_rig_onto_itself_is_the_same_motion():
    source, bandai = _motion(BANDAI), _rig(BANDAI)
    out = retarget(source, map_roles(bandai, bandai))
    np.testing.assert_allclose(out.local_rotations(), source.local_rotations(), atol=1e-9)
    # Bandai's position channels repeat the offsets to 6 digits; the retarget writes the offsets
    np.testing.assert_allclose(out.global_positions(), source.global_positions(), atol=1e-4)


def test_what_is_left_out_and_what_stays_at_rest():
    bandai, free, cmu, mocapbank = _rig(BANDAI), _rig(RIGS["freebvh"]), _rig(RIGS["cmu"]), _rig(RIGS["mocapbank"])
    onto_free = map_roles(bandai, free)
    assert onto_free.left_out == []
    assert [n.split(":")[1] for n in onto_free.at_rest] == (
        ["HeadTop_End", "LeftEye", "RightEye"]
        + [f"{s}Hand{f}{i}" for s in ("Left", "Right") for f in ("Middle", "Thumb", "Index", "Ring", "Pinky")
           for i in (1, 2, 3)])
    from_cmu = map_roles(cmu, bandai)
    assert from_cmu.left_out == ["LeftFingerBase", "LFingers", "LThumb", "RightFingerBase", "RFingers", "RThumb"]
    assert from_cmu.at_rest == []
    from_mocapbank = map_roles(mocapbank, bandai)  # no toes: Bandai's keep their rest pose under the ankles
    assert from_mocapbank.left_out == [] and from_mocapbank.at_rest == ["Toes_L", "Toes_R"]
    rows = dict((role, (a, b)) for role, a, b in from_mocapbank.rows())
    assert rows["toes_l"] == (None, "Toes_L") and rows["knee_r"] == ("RightKnee", "LowerLeg_R")
    assert rows["chest"] == ("Chest2", "Chest")


def test_no_neck_joint_maps_the_head_and_shares_the_neck():
    """AV_8Walk goes Spine -> Head: its one joint plays neck and head, so Bandai's Neck shares the turn."""
    av, bandai = _rig(RIGS["av_walk"]), _rig(BANDAI)
    mapping = map_roles(av, bandai)
    assert "neck" not in mapping.pairs and mapping.pairs["head"] == (av.anchors["head"], bandai.anchors["head"])
    out = retarget(_motion(RIGS["av_walk"]), mapping)
    local = out.local_rotations()
    names = bandai.skeleton.names
    np.testing.assert_allclose(local[:, names.index("Neck")], local[:, names.index("Head")], atol=1e-12)


@pytest.mark.parametrize("name, refused", [
    ("xia", {"spine"}), ("cmu", {"spine"}), ("cmu_3dsmax", set()), ("av_walk", {"spine"}),
    ("boxing", {"spine"}), ("freebvh", {"spine"}), ("mocapbank", {"thigh_l", "thigh_r", "shin_l", "shin_r"}),
])
def test_bodies_that_differ_from_bandai(name, refused):
    differences = body_differences(map_roles(_rig(RIGS[name]), _rig(BANDAI)))
    assert {bone for bone, _, _ in differences} == refused


def test_a_body_difference_is_the_bone_over_the_leg_length():
    """test_mocapbank's thigh against Bandai's, from the offsets: its knee's offset over the mean
    of both legs' knee + ankle offsets."""
    def ratio(skeleton, knee, ankles):
        leg = np.mean([np.linalg.norm(skeleton.offsets[skeleton.index(k)]) + np.linalg.norm(skeleton.offsets[skeleton.index(a)])
                       for k, a in ankles])
        return np.linalg.norm(skeleton.offsets[skeleton.index(knee)]) / leg

    theirs = ratio(_motion(RIGS["mocapbank"]).skeleton, "LeftKnee", [("LeftKnee", "LeftAnkle"), ("RightKnee", "RightAnkle")])
    ours = ratio(_motion(BANDAI).skeleton, "LowerLeg_L", [("LowerLeg_L", "Foot_L"), ("LowerLeg_R", "Foot_R")])
    differences = {bone: (a, b) for bone, a, b in body_differences(map_roles(_rig(RIGS["mocapbank"]), _rig(BANDAI)))}
    np.testing.assert_allclose(differences["thigh_l"], (theirs, ours), rtol=1e-12)
    assert theirs / ours - 1 > 0.10


@pytest.mark.parametrize("name, refused", [
    ("cmu", set()), ("cmu_3dsmax", set()), ("av_walk", set()), ("boxing", {"spine"}), ("freebvh", {"spine"}),
    ("mocapbank", {"thigh_l", "thigh_r", "shin_l", "shin_r"}),
])
def test_bodies_that_differ_from_xia(name, refused):
    assert {bone for bone, _, _ in body_differences(map_roles(_rig(RIGS[name]), _rig(RIGS["xia"])))} == refused


def test_a_target_that_cannot_move_is_refused():
    bandai = _rig(BANDAI)
    skeleton = bandai.skeleton
    still = dataclasses.replace(skeleton, channels=[tuple(c for c in ch if "position" not in c) for ch in skeleton.channels])
    rig = make_rig(still, bandai.roles)
    with pytest.raises(ValueError, match="no position channels on its pelvis 'Hips' or above"):
        retarget(_motion(BANDAI), map_roles(bandai, rig))


def test_the_file_is_written_in_the_rigs_channel_orders_and_reads_back(tmp_path):
    source, free = _motion(BANDAI), _rig(RIGS["freebvh"])
    out = retarget(source, map_roles(_rig(BANDAI), free))
    path = tmp_path / "walk_on_mixamo.bvh"
    bvh.save(out, path)
    again = bvh.load(path)
    assert again.skeleton.names == free.skeleton.names and again.skeleton.channels == free.skeleton.channels
    np.testing.assert_allclose(again.global_positions(), out.global_positions(), atol=1e-4)  # cm, 9 digits


@pytest.mark.parametrize("name", ["bandai", *RIGS])
def test_which_rigs_rest_as_a_body(name):
    """Bandai's zero-rotation pose lays its bones along ±X; every other family rests in a T-, A- or
    I-pose (test_mocapbank and the 3ds Max CMU with the arms down)."""
    motion = _motion(BANDAI if name == "bandai" else RIGS[name])
    assert rests_as_a_body(motion.skeleton, _rig(BANDAI if name == "bandai" else RIGS[name]).roles) == (name != "bandai")


def test_one_skeleton_under_two_motions_maps_as_it_is():
    """01_01 and the Xia files share CMU's skeleton: whichever motion each rig came with, the map
    between them changes nothing (a rig that rests as a body is framed on its rest pose)."""
    mapping = map_roles(_rig(RIGS["cmu"]), _rig(RIGS["xia"]))
    for anchor, correction in mapping.corrections.items():
        np.testing.assert_allclose(correction, np.eye(3), atol=1e-12, err_msg=anchor)
    out = retarget(_motion(RIGS["cmu"]), mapping)
    kept = [j for j, n in enumerate(mapping.source.skeleton.names) if n not in mapping.left_out]
    np.testing.assert_allclose(out.global_positions()[:, kept], _motion(RIGS["cmu"]).global_positions()[:, kept],
                               atol=1e-9)


def test_same_named_joints_beyond_the_anchors_follow_the_file():
    """CMU 01_01 and Xia share every finger joint's name but the index finger's (LFingers /
    LeftHandIndex1); the 3ds Max CMU names its thumbs LThumb too, under a hand of other joint axes
    (ZXY, its own rest frames): each same-named joint takes G_target = G_source · A of its hand."""
    for source_file, target_file in (("xia", "cmu"), ("xia", "cmu_3dsmax")):
        source, target = _rig(RIGS[source_file]), _rig(RIGS[target_file])
        mapping = map_roles(source, target)
        motion = _motion(RIGS[source_file])
        world_s = motion.global_transforms()[1]
        world_t = retarget(motion, mapping).global_transforms()[1]
        names = {target.skeleton.names[t] for t in mapping.named}
        assert {"LThumb", "RThumb"} <= names and not names & {"LeftHandIndex1", "LFingers"}
        for t, (s, a) in mapping.named.items():
            np.testing.assert_allclose(world_t[:, t], world_s[:, s] @ a, atol=1e-9)
    assert map_roles(_rig(RIGS["xia"]), _rig(RIGS["cmu"])).at_rest == ["LFingers", "RFingers"]
