"""Joint roles on every skeleton family of ../shared/data: topology first, names only for sides."""
import dataclasses
import functools
import warnings

import numpy as np
import pytest

from studio.motion import bvh
from studio.motion.roles import ROLES, RoleError, detect_roles, name_side
from studio.motion.skeleton import Skeleton

from skeleton_files import DATA, FILES


def _expected(pelvis, neck, head, clavicle, upper_arm, forearm, hand, hip, knee, ankle, toes, prefix=""):
    """role -> name from name patterns with '{}' for the side word."""
    row = {"pelvis": pelvis, "neck": neck, "head": head}
    for role, pattern in (("clavicle", clavicle), ("upper_arm", upper_arm), ("forearm", forearm),
                          ("hand", hand), ("hip", hip), ("knee", knee), ("ankle", ankle), ("toes", toes)):
        if pattern is not None:
            for side, word in pattern[1].items():
                row[f"{role}_{side}"] = pattern[0].format(word)
    return {role: prefix + name for role, name in row.items()}


LR_SUFFIX = {"l": "L", "r": "R"}
LR_WORD = {"l": "Left", "r": "Right"}
BANDAI = _expected("Hips", "Neck", "Head", ("Shoulder_{}", LR_SUFFIX), ("UpperArm_{}", LR_SUFFIX),
                   ("LowerArm_{}", LR_SUFFIX), ("Hand_{}", LR_SUFFIX), ("UpperLeg_{}", LR_SUFFIX),
                   ("LowerLeg_{}", LR_SUFFIX), ("Foot_{}", LR_SUFFIX), ("Toes_{}", LR_SUFFIX))
CMU = _expected("Hips", "Neck", "Head", ("{}Shoulder", LR_WORD), ("{}Arm", LR_WORD), ("{}ForeArm", LR_WORD),
                ("{}Hand", LR_WORD), ("{}UpLeg", LR_WORD), ("{}Leg", LR_WORD), ("{}Foot", LR_WORD),
                ("{}ToeBase", LR_WORD))
# the 3dsMax release renames the CMU joints: its "lowerneck" is CMU's Neck, its "Shoulder" CMU's Arm
CMU_3DSMAX = _expected("Hips", "lowerneck", "Head", ("{}Collar", LR_WORD), ("{}Shoulder", LR_WORD),
                       ("{}Elbow", LR_WORD), ("{}Wrist", LR_WORD), ("{}Hip", LR_WORD), ("{}Knee", LR_WORD),
                       ("{}Ankle", LR_WORD), ("{}Toe", LR_WORD))
BOXING = _expected("Hips", "Neck", "Head", ("{}Collar", LR_WORD), ("{}Shoulder", LR_WORD),
                   ("{}Elbow", LR_WORD), ("{}Wrist", LR_WORD), ("{}Hip", LR_WORD), ("{}Knee", LR_WORD),
                   ("{}Ankle", LR_WORD), ("{}Toes", LR_WORD))
MOCAPBANK = _expected("Hips", "Neck", "Head", ("{}Collar", LR_WORD), ("{}Shoulder", LR_WORD),
                      ("{}Elbow", LR_WORD), ("{}Wrist", LR_WORD), ("{}Hip", LR_WORD), ("{}Knee", LR_WORD),
                      ("{}Ankle", LR_WORD), None)
FREEBVH = _expected("Hips", "Neck", "Head", ("{}Shoulder", LR_WORD), ("{}Arm", LR_WORD), ("{}ForeArm", LR_WORD),
                    ("{}Hand", LR_WORD), ("{}UpLeg", LR_WORD), ("{}Leg", LR_WORD), ("{}Foot", LR_WORD),
                    ("{}ToeBase", LR_WORD), prefix="mixamorig:")
# AV_8Walk has no neck joint: Spine -> Head, so the neck role falls on Head too
AV_WALK = {**CMU, "neck": "Head"}

EXPECTED = {"bandai": BANDAI, "bandai_moved_root": BANDAI, "cmu": CMU, "xia": CMU, "cmu_3dsmax": CMU_3DSMAX,
            "boxing": BOXING, "mocapbank": MOCAPBANK, "freebvh": FREEBVH, "av_walk": AV_WALK}


@functools.cache
def _motion(family: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        return bvh.load(DATA / FILES[family])


def _anonymous(skeleton: Skeleton) -> Skeleton:
    return dataclasses.replace(skeleton, names=[f"j{i}" for i in range(skeleton.num_joints)])


def _without(skeleton: Skeleton, name: str) -> Skeleton:
    """The skeleton with the subtree of joint `name` removed."""
    gone = {skeleton.index(name)}
    for j in range(skeleton.num_joints):
        if skeleton.parents[j] in gone:
            gone.add(j)
    keep = [j for j in range(skeleton.num_joints) if j not in gone]
    new = {old: new for new, old in enumerate(keep)}
    ends = [e for e, p in enumerate(skeleton.end_sites) if p not in gone]
    return Skeleton(
        names=[skeleton.names[j] for j in keep],
        parents=np.array([new.get(int(skeleton.parents[j]), -1) for j in keep]),
        offsets=skeleton.offsets[keep],
        channels=[skeleton.channels[j] for j in keep],
        end_sites=np.array([new[int(skeleton.end_sites[e])] for e in ends], dtype=int),
        end_offsets=skeleton.end_offsets[ends].reshape(-1, 3),
    )


@pytest.mark.parametrize("family", EXPECTED)
def test_every_role_is_the_expected_joint(family):
    skeleton = _motion(family).skeleton
    expected = EXPECTED[family]
    assert detect_roles(skeleton).names(skeleton) == {r: expected[r] for r in ROLES if r in expected}


@pytest.mark.parametrize("family", EXPECTED)
def test_topology_alone_with_real_frames_finds_the_same_joints(family):
    """No names at all: sides come from the frames (left = up x forward), and agree with the names."""
    motion = _motion(family)
    named = detect_roles(motion.skeleton)
    anonymous = detect_roles(_anonymous(motion.skeleton), positions=motion.global_positions()[::20])
    assert anonymous.index == named.index
    assert anonymous.spine == named.spine


def test_bandai_rest_pose_cannot_tell_sides_without_frames():
    """Bandai's zero-rotation pose is no T-pose (bones along +-X): refuse rather than guess."""
    with pytest.raises(RoleError, match="could not be told apart") as err:
        detect_roles(_anonymous(_motion("bandai").skeleton))
    assert set(err.value.missing) == {f"{r}_{s}" for r in ("upper_arm", "forearm", "hand", "hip", "knee", "ankle")
                                      for s in "lr"}


def test_spine_and_upper_body():
    cmu = _motion("cmu").skeleton
    roles = detect_roles(cmu)
    assert [cmu.names[j] for j in roles.spine] == ["LowerBack", "Spine", "Spine1"]
    assert [cmu.names[j] for j in roles.upper_body] == [
        "LowerBack", "Spine", "Spine1", "Neck", "Neck1", "Head",
        "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
        "RightShoulder", "RightArm", "RightForeArm", "RightHand"]
    free = _motion("freebvh").skeleton
    upper = [free.names[j].split(":")[1] for j in detect_roles(free).upper_body]
    assert upper == ["Spine", "Spine1", "Spine2", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm",
                     "LeftHand", "RightShoulder", "RightArm", "RightForeArm", "RightHand"]  # no fingers, eyes, HeadTop_End
    bandai = _motion("bandai").skeleton
    assert [bandai.names[j] for j in detect_roles(bandai).spine] == ["Spine", "Chest"]
    av = _motion("av_walk").skeleton
    assert [av.names[j] for j in detect_roles(av).spine] == ["Spine"]


def test_leg_and_optional_roles():
    mocapbank = _motion("mocapbank").skeleton
    roles = detect_roles(mocapbank)
    hip, knee, ankle, toes = roles.leg("l")
    assert [mocapbank.names[j] for j in (hip, knee, ankle)] == ["LeftHip", "LeftKnee", "LeftAnkle"]
    assert toes is None and roles.get("toes_r") is None
    with pytest.raises(KeyError, match="toes_l"):
        roles["toes_l"]
    bandai = _motion("bandai").skeleton
    assert [bandai.names[j] for j in detect_roles(bandai).leg("r")] == ["UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"]
    with pytest.raises(ValueError):
        roles.leg("left")


@pytest.mark.parametrize("family, arm, missing", [
    ("cmu", "LeftShoulder", ("upper_arm_l", "forearm_l", "hand_l")),
    ("bandai", "Shoulder_R", ("upper_arm_r", "forearm_r", "hand_r")),
    ("boxing", "LeftShoulder", ("upper_arm_l", "forearm_l", "hand_l")),  # the collar stays, without an arm
])
def test_a_missing_arm_is_named(family, arm, missing):
    skeleton = _without(_motion(family).skeleton, arm)
    with pytest.raises(RoleError) as err:
        detect_roles(skeleton)
    assert err.value.missing == missing
    for role in missing:
        assert role in str(err.value)


def test_overrides_win_and_rebuild_the_spine():
    cmu = _motion("cmu").skeleton
    roles = detect_roles(cmu, overrides={"neck": "Neck1", "hand_l": "LeftFingerBase"})
    assert roles["neck"] == cmu.index("Neck1") and roles["hand_l"] == cmu.index("LeftFingerBase")
    assert [cmu.names[j] for j in roles.spine] == ["LowerBack", "Spine", "Spine1", "Neck"]
    with pytest.raises(RoleError, match="'LeftPinky'"):
        detect_roles(cmu, overrides={"hand_l": "LeftPinky"})
    with pytest.raises(RoleError, match="unknown role 'tail'"):
        detect_roles(cmu, overrides={"tail": "Hips"})


def test_overrides_fill_what_detection_cannot():
    bandai = _motion("bandai").skeleton
    anonymous = _anonymous(bandai)
    by_name = {role: f"j{bandai.index(name)}" for role, name in BANDAI.items()}
    roles = detect_roles(anonymous, overrides=by_name)
    assert roles.index == detect_roles(bandai).index


@pytest.mark.parametrize("name, side", [
    ("LeftUpLeg", "l"), ("RightHand", "r"), ("Shoulder_L", "l"), ("Toes_R", "r"), ("LHipJoint", "l"),
    ("RThumb", "r"), ("mixamorig:LeftArm", "l"), ("lShldr", "l"), ("hand.r", "r"),
    ("Hips", None), ("lhand", None), ("LowerBack", None), ("Spine1", None), ("LeftRight", None),
])
def test_name_side(name, side):
    assert name_side(name) == side

