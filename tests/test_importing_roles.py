"""Import by roles: files of other skeletons join a project when their body is the character's,
mapped joint by joint role; every other-skeletons file is accepted or refused, and why; a role the
artist fixes goes into the clip; the mapped motions build."""
from __future__ import annotations

import numpy as np
import pytest

from studio.motion import bvh
from studio.motion.retarget import retarget
from studio.project import PoseExample, Project, UndoStack, commands, load_project
from studio.project.build import clip_motion
from studio.project.importing import import_command, import_motions, project_character

XIA = ["cmu/walk/xia_neutral_01_000.bvh", "cmu/walk/xia_sexy_01_000.bvh", "cmu/jump/xia_neutral_16_000.bvh"]
CMU = "cmu/jump/01_01.bvh"
OTHERS = "other-skeletons"
SPINE = "its body differs from the character's: the spine"
LEGS = [f"its body differs from the character's: the {bone}" for bone in ("thigh l", "thigh r", "shin l", "shin r")]
# file -> the start of each reason it is refused for (None: accepted), into a Xia (CMU-bodied) project
INTO_XIA = {
    "cmu-3dsmax_131_03.bvh": None,  # CMU's skeleton as 3ds Max names it: LeftHip, LeftKnee, lowerneck...
    "AV_8Walk_Meredith_HVHA_Rep1.bvh": None,  # no neck joint, spine 0.26 of the leg length (CMU 0.28)
    "Boxing_Toes.bvh": [SPINE],  # spine 0.36 of the leg length against 0.28: +30 %
    "test_freebvh.bvh": [SPINE],  # Mixamo: spine 0.43 of the leg length, +54 %
    "test_mocapbank.bvh": LEGS,  # thighs 0.56 of the leg length against 0.48
}
# and into a Bandai project (its spine 0.31 of the leg length): only the 3ds Max CMU (0.28, -9 %) is alike
INTO_BANDAI = {name: [SPINE] for name in INTO_XIA} | {"cmu-3dsmax_131_03.bvh": None, "test_mocapbank.bvh": LEGS}


@pytest.fixture
def xia_project(data_dir, tmp_path):
    project = Project(folder=tmp_path)
    result = import_motions(project, [data_dir / f for f in XIA])
    assert result.errors == []
    UndoStack().push(import_command(project, result.clips))
    return project


def _starts(reason: str) -> list[str]:
    return [part.split(" (")[0] for part in reason.split("; ")]


def test_cmu_01_01_joins_the_xia_project_by_its_roles(xia_project, data_dir):
    result = import_motions(xia_project, [data_dir / CMU])
    assert result.errors == []
    [check] = result.checks
    mapping = check.fit.mapping
    assert check.fit.own == ["missing joints: LeftHandIndex1, RightHandIndex1", "extra joints: LFingers, RFingers"]
    assert all(source == target for _, source, target in mapping.rows())  # the same names, role by role
    # the same-named finger joints carry their motion; only the index finger, named otherwise, does not
    assert mapping.left_out == ["LFingers", "RFingers"]
    assert mapping.at_rest == ["LeftHandIndex1", "RightHandIndex1"]
    # the same body: the motion lands on the character's skeleton with every carried joint where it was
    UndoStack().push(import_command(xia_project, result.clips))
    character = project_character(xia_project)
    motion = clip_motion(xia_project, "01_01", character)
    assert motion.skeleton is character.skeleton
    source = bvh.load(data_dir / CMU)
    carried = [source.skeleton.index(n) for n in source.skeleton.names if n not in mapping.left_out]
    ours = [character.skeleton.index(n) for n in source.skeleton.names if n not in mapping.left_out]
    np.testing.assert_allclose(motion.global_positions()[:, ours], source.global_positions()[:, carried], atol=1e-9)


@pytest.mark.parametrize("name", INTO_XIA)
def test_each_other_skeleton_into_the_xia_project(xia_project, data_dir, name):
    result = import_motions(xia_project, [data_dir / OTHERS / name])
    [check] = result.checks
    if INTO_XIA[name] is None:
        assert check.clip is not None and check.fit.mapping is not None
        rows = {role: (source, target) for role, source, target in check.fit.mapping.rows()}
        assert rows["hip_l"][1] == "LeftUpLeg" and rows["pelvis"] == ("Hips", "Hips")
    else:
        assert check.clip is None and _starts(check.reason) == INTO_XIA[name]


@pytest.mark.parametrize("name", INTO_BANDAI)
def test_each_other_skeleton_into_a_bandai_project(small_project, data_dir, name):
    result = import_motions(load_project(small_project), [data_dir / OTHERS / name])
    [check] = result.checks
    if INTO_BANDAI[name] is None:
        rows = {role: (source, target) for role, source, target in check.fit.mapping.rows()}
        assert rows["neck"] == ("lowerneck", "Neck") and rows["hand_r"] == ("RightWrist", "Hand_R")
        assert check.fit.mapping.left_out == ["lhand", "LFingers", "LThumb", "rhand", "RFingers", "RThumb"]
    else:
        assert check.clip is None and _starts(check.reason) == INTO_BANDAI[name]


def test_the_artist_fixes_a_role_and_the_clip_keeps_it(xia_project, data_dir):
    path = data_dir / CMU
    fixed = import_motions(xia_project, [path], overrides={str(path): {"hand_l": "LeftFingerBase"}})
    [clip] = fixed.clips
    assert clip.joint_roles == {"hand_l": "LeftFingerBase"}
    rows = {role: source for role, source, _ in fixed.checks[0].fit.mapping.rows()}
    assert rows["hand_l"] == "LeftFingerBase"
    stack = UndoStack()
    stack.push(import_command(xia_project, fixed.clips))
    stack.push(commands.set_motion_joint_role(xia_project, clip.id, "hand_l", None))
    assert xia_project.motion(clip.id).joint_roles == {}
    stack.undo()
    assert xia_project.motion(clip.id).joint_roles == {"hand_l": "LeftFingerBase"}
    wrong = import_motions(xia_project, [path], overrides={str(path): {"hand_l": "LeftPinky"}})
    assert wrong.errors == [(str(path), "override hand_l='LeftPinky': the skeleton has no joint named 'LeftPinky'")]
    assert wrong.checks[0].joints[:3] == ["Hips", "LHipJoint", "LeftUpLeg"]


def test_a_project_of_three_skeletons_builds(xia_project, data_dir):
    result = import_motions(xia_project, [data_dir / CMU, data_dir / OTHERS / "cmu-3dsmax_131_03.bvh",
                                          data_dir / OTHERS / "AV_8Walk_Meredith_HVHA_Rep1.bvh"])
    assert result.errors == []
    stack = UndoStack()
    stack.push(import_command(xia_project, result.clips))
    for clip_id, frame in (("xia_neutral_01_000", 10), ("01_01", 200), ("cmu-3dsmax_131_03", 40),
                           ("AV_8Walk_Meredith_HVHA_Rep1", 300), ("xia_sexy_01_000", 100)):
        xia_project.add_pose_example(clip_id, frame)
    built = xia_project.build()
    assert built.pose_examples.shape[0] == 5 and built.round_trip_mm["pose model"] < 1.0
    # the 3ds Max file's pose example is its retargeted frame
    character = built.character
    av = [c for c in result.checks if c.path.endswith("AV_8Walk_Meredith_HVHA_Rep1.bvh")][0]
    expected = retarget(bvh.load(data_dir / OTHERS / "AV_8Walk_Meredith_HVHA_Rep1.bvh"), av.fit.mapping)
    np.testing.assert_allclose(clip_motion(xia_project, "AV_8Walk_Meredith_HVHA_Rep1", character).euler,
                               expected.euler, atol=1e-9)
    assert xia_project.pose_model.examples[3] == PoseExample("AV_8Walk_Meredith_HVHA_Rep1", 300)


def test_marks_are_proposed_on_a_mapped_file(xia_project, data_dir):
    """The mark proposer reads a file of another skeleton through the same mapping (it indexes the
    character's joints)."""
    from studio.project.proposing import propose_file

    proposal = propose_file(data_dir / OTHERS / "AV_8Walk_Meredith_HVHA_Rep1.bvh", project_character(xia_project))
    assert proposal.examples
    with pytest.raises(ValueError, match="its body differs from the character's: the spine"):
        propose_file(data_dir / OTHERS / "Boxing_Toes.bvh", project_character(xia_project))
