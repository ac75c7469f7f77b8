"""The motion list's authoring edits (project/authoring.py), headless: each is one undoable step whose
undo restores the document exactly; bounds on the examples; a new model's free place."""
from pathlib import Path

import numpy as np
import pytest

from studio.model.selection import free_position
from studio.project import ProjectError, UndoStack, authoring, load_project

V1 = Path(__file__).parent / "data" / "project_v1"


@pytest.fixture
def project():
    return load_project(V1)


def _one_step(project, command):
    """Push `command`; check it is one step and that undo, then redo, give back each state exactly."""
    stack, before = UndoStack(), project.to_dict()
    stack.push(command)
    after = project.to_dict()
    assert len(stack) == 1 and after != before
    stack.undo()
    assert project.to_dict() == before
    stack.redo()
    assert project.to_dict() == after


def test_a_new_model_takes_its_examples_with_key_frames_and_a_free_place(project):
    command = authoring.new_action_model(project, ["bow_normal", "bow_happy", "call_normal"])
    assert command.text == "New action model action"  # no common prefix beyond "b"/"c"
    _one_step(project, command)
    spec = project.action_model("action")
    assert spec.examples == ("bow_normal", "bow_happy", "call_normal")
    assert [project.motion(i).key_frame for i in spec.examples] == [68, 68, 85]  # the trims' middles
    others = np.array([m.position for m in project.action_models[:-1]])
    nearest = np.linalg.norm(others - spec.position, axis=1).min()
    # no point of the grid lies farther from the three other models
    grid = np.array([(x, y) for x in np.arange(-0.9, 0.91, 0.05) for y in np.arange(-0.9, 0.91, 0.05)])
    assert nearest == pytest.approx(np.linalg.norm(grid[:, None] - others[None], axis=-1).min(axis=1).max(), abs=1e-6)


def test_model_names_come_from_the_motions_and_stay_unique(project):
    assert authoring.model_name(project, ["jab_1", "jab_2"]) == "jab"
    assert authoring.model_name(project, ["kick_2", "kick_3"]) == "kick_2"  # "kick" is taken
    assert authoring.model_name(project, ["walk-fast 01", "walk-fast 02"]) == "walk-fast"


def test_a_model_needs_two_to_five_examples(project):
    with pytest.raises(ProjectError, match="needs 2 to 5 example motions"):
        authoring.new_action_model(project, ["jab_1"])
    with pytest.raises(ProjectError, match="would have 6"):
        authoring.add_action_examples(project, "punch", ["kick_1", "kick_2", "kick_3"])
    with pytest.raises(ProjectError, match="fewer than 2: delete the model instead"):
        authoring.remove_action_examples(project, "walk", ["walk_active"])


def test_adding_and_removing_examples(project):
    add = authoring.add_action_examples(project, "walk", ["walk_normal", "bow_normal"])  # one is in already
    assert add.text == "Add bow_normal to walk"
    _one_step(project, add)
    assert project.action_model("walk").examples == ("walk_normal", "walk_active", "bow_normal")
    assert project.motion("bow_normal").key_frame == 68
    assert authoring.add_action_examples(project, "walk", ["bow_normal"]) is None
    remove = authoring.remove_action_examples(project, "punch", ["straight_1", "kick_1"])
    assert remove.text == "Remove straight_1 from punch"
    _one_step(project, remove)
    assert project.action_model("punch").examples == ("jab_1", "jab_2")


def test_pose_examples_are_added_and_removed_in_one_step(project):
    add = authoring.add_pose_examples(project, [("kick_1", 30), ("kick_2", 150), ("jab_1", 15)])
    _one_step(project, add)
    assert [(e.motion, e.frame) for e in project.pose_model.examples[-2:]] == [("kick_1", 30), ("kick_2", 150)]
    remove = authoring.remove_pose_examples(project, ["bow_normal", "kick_2"])
    _one_step(project, remove)
    assert [e.motion for e in project.pose_model.examples] == ["bow_happy", "call_normal", "jab_1", "kick_1"]


def test_free_position_on_a_small_case():
    assert free_position([]) == (0.0, 0.0)
    assert free_position([(0.0, 0.0)]) == (-0.9, -0.9)  # a corner, the first of the four equals
    x, y = free_position([(-0.9, -0.9), (0.9, 0.9), (-0.9, 0.9)])
    assert (x, y) == (0.9, -0.9)
