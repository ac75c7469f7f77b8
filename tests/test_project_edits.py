"""Project mutators: each emits its past-tense signal with the new value, then `changed`; refused edits
change nothing and emit nothing."""
from pathlib import Path

import pytest
from psygnal import Signal

from studio.project import ActionModelSpec, MotionClip, PoseExample, Project, ProjectError, load_project

V1 = Path(__file__).parent / "data" / "project_v1"
PUNCH_2 = "../../../../shared/data/bandai/punch/dataset-1_punch_normal_002.bvh"
TAKE = {"file": "takes/take_002.bvh", "created": "2024-05-02T09:00:00+00:00"}

# (mutator, its arguments, the signal it emits, the signal's arguments); the commands test reuses it.
EDITS = [
    ("set_skeleton", (PUNCH_2,), "skeleton_changed", (PUNCH_2,)),
    ("set_scale", (0.0254,), "scale_changed", (0.0254,)),
    ("set_joint_role", ("head", "Head"), "joint_role_changed", ("head", "Head")),
    ("set_joint_role", ("pelvis", None), "joint_role_changed", ("pelvis", None)),
    ("add_motion", (MotionClip("jab_3", PUNCH_2, (94, 137), key_frame=114), 1), "motion_added", ("jab_3", 1)),
    ("remove_motion", ("kick_take",), "motion_removed", ("kick_take", 11)),
    ("rename_motion", ("jab_1", "jab_one"), "motion_renamed", ("jab_1", "jab_one")),
    ("set_motion_path", ("jab_2", PUNCH_2), "motion_path_changed", ("jab_2", PUNCH_2)),
    ("set_trim", ("jab_1", 10, 50), "trim_changed", ("jab_1", (10, 50))),
    ("set_key_frame", ("jab_1", 31), "key_frame_changed", ("jab_1", 31)),
    ("set_key_frame", ("bow_normal", 130), "key_frame_changed", ("bow_normal", 130)),
    ("set_key_frame", ("kick_take", 60), "key_frame_changed", ("kick_take", 60)),
    ("set_base_foot", ("jab_1", "left"), "base_foot_changed", ("jab_1", "left")),
    ("set_orientation", ("jab_1", -12.5), "orientation_changed", ("jab_1", -12.5)),
    ("set_orientation", ("straight_1", "auto"), "orientation_changed", ("straight_1", "auto")),
    ("set_label", ("jab_2", "second jab"), "label_changed", ("jab_2", "second jab")),
    ("set_notes", ("jab_2", "a bit slow"), "notes_changed", ("jab_2", "a bit slow")),
    ("set_motion_joint_role", ("jab_2", "hand_l", "Hand_L"), "motion_joint_role_changed", ("jab_2", "hand_l", "Hand_L")),
    ("add_pose_example", ("bow_normal", 130), "pose_example_added", (4, PoseExample("bow_normal", 130))),
    ("add_pose_example", ("kick_take", 5, 0), "pose_example_added", (0, PoseExample("kick_take", 5))),
    ("remove_pose_example", (0,), "pose_example_removed", (0, PoseExample("bow_normal", 137))),
    ("remove_pose_example", (-1,), "pose_example_removed", (3, PoseExample("jab_1", 15))),
    ("set_pose_k", (8,), "pose_k_changed", (8,)),
    ("set_assignment", (None, "right_z", 3), "assignment_changed", (None, "right_z", 3)),
    ("set_assignment", (None, "right_x", None), "assignment_changed", (None, "right_x", None)),
    ("set_assignment", ("punch", "left_index", 0), "assignment_changed", ("punch", "left_index", 0)),
    ("add_action_model", (ActionModelSpec("kick_pair", ("kick_1", "kick_2")),), "action_model_added",
     ("kick_pair", 3)),
    ("remove_action_model", ("punch",), "action_model_removed", ("punch", 0)),
    ("rename_action_model", ("kick", "front_kick"), "action_model_renamed", ("kick", "front_kick")),
    ("set_action_examples", ("punch", ["jab_1", "jab_2"]), "action_examples_changed", ("punch", ("jab_1", "jab_2"))),
    ("set_no_return", ("kick", 0.45), "no_return_changed", ("kick", 0.45)),
    ("set_moves_body", ("kick", True), "moves_body_changed", ("kick", True)),
    ("set_selection_position", ("kick", 0.25, -0.75), "selection_moved", ("kick", (0.25, -0.75))),
    ("set_selection_radius", ("kick", "auto"), "selection_radius_changed", ("kick", "auto")),
    ("set_selection_radius", ("walk", 0.3), "selection_radius_changed", ("walk", 0.3)),
    ("set_components", ("kick", 5), "components_changed", ("kick", 5)),
    ("set_setting", ("dead_zone", 0.15), "setting_changed", ("dead_zone", 0.15)),
    ("set_setting", ("selection_basis", "wendland"), "setting_changed", ("selection_basis", "wendland")),
    ("set_setting", ("calibration", {"right": {"origin": [1, 2, 3]}}), "setting_changed",
     ("calibration", {"right": {"origin": [1, 2, 3]}})),
    ("add_take", (TAKE,), "take_added", (1, {**TAKE, "notes": ""})),
    ("remove_take", (0,), "take_removed",
     (0, {"created": "2024-05-01T10:30:00+00:00", "file": "takes/take_001.bvh", "notes": "first try"})),
]
SIGNALS = [name for name, value in vars(Project).items() if isinstance(value, Signal)]


@pytest.fixture
def project(data_dir):
    return load_project(V1)


def record_signals(project):
    fired = []
    for name in SIGNALS:
        getattr(project, name).connect(lambda *args, name=name: fired.append((name, args)))
    return fired


@pytest.mark.parametrize("mutator, args, signal, emitted", EDITS, ids=[f"{e[0]}{e[1]}" for e in EDITS])
def test_a_mutator_emits_its_signal_then_changed(project, mutator, args, signal, emitted):
    before = project.to_dict()
    fired = record_signals(project)
    getattr(project, mutator)(*args)
    assert fired == [(signal, emitted), ("changed", ())]
    assert project.to_dict() != before
    fired.clear()
    if not mutator.startswith(("add_", "remove_", "rename_")):
        getattr(project, mutator)(*args)  # the same value again: nothing changes, nothing is emitted
        assert fired == []


def test_renaming_a_motion_renames_its_references(project):
    project.rename_motion("jab_1", "jab_one")
    assert project.action_model("punch").examples == ("jab_one", "jab_2", "straight_1")
    assert project.pose_model.examples[3] == PoseExample("jab_one", 15)
    assert project.motion("jab_one").trim == (11, 52)


def test_added_parts_are_copies(project):
    clip = MotionClip("jab_3", PUNCH_2, (94, 137), key_frame=114)
    project.add_motion(clip)
    clip.key_frame = 100
    assert project.motion("jab_3").key_frame == 114


def test_all_signals_are_covered():
    assert {e[2] for e in EDITS} | {"changed"} == set(SIGNALS)


REFUSED = [
    ("set_no_return", ("kick", "abc"), 'action_models[1].no_return: expected a number in [0, 1], found "abc"'),
    ("set_trim", ("jab_1", 40, 52),
     'motions[0].key_frame: expected a frame in the trim range [40, 52) of motion "jab_1", found 30'),
    ("set_trim", ("bow_normal", 0, 100),
     'pose_model.examples[0].frame: expected a frame in the trim range [0, 100) of motion "bow_normal", found 137'),
    ("set_key_frame", ("jab_1", None),
     'action_models[0].examples[0]: motion "jab_1" has no key_frame (an action example needs its primary key pose)'),
    ("set_pose_k", (2,), "pose_model.assignment.right_y: expected a component index in [0, 2) (k = 2), found 2"),
    ("set_components", ("punch", 1),
     "action_models[0].assignment.left_index: expected a component index in [0, 1) (components = 1), found 1"),
    ("set_assignment", (None, "right_z", 2), "pose_model.assignment.right_z: component 2 is already assigned to right_y"),
    ("set_assignment", (None, "left_index", 0), "pose_model.assignment.left_index: unknown key, expected one of "
     "right_x, right_y, right_z, right_index, right_middle, right_ring"),
    ("set_assignment", ("jump", "left_index", 0), 'action_models: no entry with name "jump"'),
    ("remove_motion", ("jab_1",), 'motions[0]: motion "jab_1" is still used by pose_model.examples[3], '
     "action_models[0].examples[0]"),
    ("rename_motion", ("jab_1", "jab_2"), 'motions[1].id: duplicate id "jab_2" (also motions[0])'),
    ("add_motion", (MotionClip("jab_2", PUNCH_2, (0, 10)),), 'motions[12].id: duplicate id "jab_2" (also motions[1])'),
    ("add_motion", (MotionClip("x", PUNCH_2, (0, 10)), 14), "motions: cannot insert at 14 (there are 12)"),
    ("add_pose_example", ("nope", 1), 'pose_model.examples[4].motion: no motion with id "nope"'),
    ("add_pose_example", ("bow_normal", 137), "pose_model.examples[4]: the same pose as pose_model.examples[0]"),
    ("remove_pose_example", (4,), "pose_model.examples: no entry 4 (there are 4)"),
    ("add_action_model", (ActionModelSpec("walk", ("kick_1", "kick_2")),),
     'action_models[3].name: duplicate name "walk" (also action_models[2])'),
    ("rename_action_model", ("kick", "punch"), 'action_models[1].name: duplicate name "punch" (also action_models[0])'),
    ("set_action_examples", ("punch", ["jab_1"]), 'action_models[0].examples: expected a list of 2 to 5 items, '
     'found ["jab_1"]'),
    ("set_action_examples", ("punch", ["jab_1", "kick_take"]), 'action_models[0].examples[1]: motion "kick_take" has '
     "no key_frame (an action example needs its primary key pose)"),
    ("set_selection_position", ("kick", 0.5, 1.5), "action_models[1].position: expected [x, y] with x and y in "
     "[-1, 1], found [0.5, 1.5]"),
    ("set_setting", ("takes", []), "performance.takes: unknown setting, expected one of filter_window_ms, dead_zone, "
     "execution_speed, transition_in, transition_out, selection_basis, calibration"),
    ("set_setting", ("dead_zone", -0.1), "performance.dead_zone: expected a number in [0, 1), found -0.1"),
    ("add_take", ({"file": "/abs/take.bvh"},), 'performance.takes[1].file: expected a path relative to the project '
     'folder, found "/abs/take.bvh"'),
    ("set_motion_joint_role", ("jab_1", "tail", "Hips"), 'motions[0].joint_roles.tail: unknown key, expected one of '
     'pelvis, neck, head, clavicle_l, clavicle_r, upper_arm_l, upper_arm_r, forearm_l, forearm_r, hand_l, hand_r, '
     'hip_l, hip_r, knee_l, knee_r, ankle_l, ankle_r, toes_l, toes_r'),
    ("set_joint_role", ("neck", 5), 'character.joint_roles.neck: expected a non-empty string without surrounding '
     "spaces, found 5"),
]


@pytest.mark.parametrize("mutator, args, message", REFUSED, ids=[f"{r[0]}{r[1]}" for r in REFUSED])
def test_a_refused_edit_changes_nothing(project, mutator, args, message):
    before = project.to_dict()
    fired = record_signals(project)
    with pytest.raises(ProjectError) as caught:
        getattr(project, mutator)(*args)
    assert str(caught.value) == message
    assert caught.value.file is None
    assert project.to_dict() == before
    assert fired == []


def test_paths_resolve_against_the_folder(project, data_dir):
    assert project.folder == V1.absolute()
    assert project.name == "project_v1"
    assert project.motion_path("walk_normal") == data_dir / "bandai" / "walk" / "dataset-1_walk_normal_001.bvh"
    assert project.uses_of("kick_1") == ["action_models[1].examples[0]"]
    new = Project()
    new.add_motion(MotionClip("x", "x.bvh", (0, 10)))
    with pytest.raises(ProjectError, match="^the project has no folder yet: save it first$"):
        new.motion_path("x")
