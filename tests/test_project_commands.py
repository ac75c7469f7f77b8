"""Undo commands: every command's undo restores the exact state before and redo re-applies it; merging of
drags; clean-state tracking; macros."""
import inspect
from pathlib import Path

import pytest

from studio.project import ProjectError, UndoStack, commands, load_project
from test_project_edits import EDITS

V1 = Path(__file__).parent / "data" / "project_v1"


@pytest.fixture
def project(data_dir):
    return load_project(V1)


@pytest.fixture
def stack():
    return UndoStack()


def factories():
    return {name for name, f in vars(commands).items()
            if inspect.isfunction(f) and not name.startswith("_") and f.__module__ == commands.__name__}


def test_every_mutator_has_a_command_and_every_command_is_tested():
    assert factories() == {e[0] for e in EDITS} | {"delete_motion", "assignment_command", "component_count_command"}


def test_pinning_a_dof_to_a_taken_component_unpins_the_other_in_one_step(project, stack):
    assert project.pose_model.assignment == {"right_x": 0, "right_y": 2}
    stack.push(commands.assignment_command(project, None, 0, "right_z"))
    assert project.pose_model.assignment == {"right_y": 2, "right_z": 0}
    assert len(stack) == 1
    stack.undo()
    assert project.pose_model.assignment == {"right_x": 0, "right_y": 2}
    assert commands.assignment_command(project, None, 0, "right_x") is None  # nothing would change


def test_fewer_components_unpin_the_dofs_of_the_ones_that_go(project, stack):
    stack.push(commands.component_count_command(project, None, 2))
    assert (project.pose_model.k, project.pose_model.assignment) == (2, {"right_x": 0})
    stack.undo()
    assert (project.pose_model.k, project.pose_model.assignment) == (6, {"right_x": 0, "right_y": 2})
    stack.push(commands.component_count_command(project, "punch", 1))
    assert project.action_model("punch").assignment == {} and project.action_model("punch").components == 1


@pytest.mark.parametrize("name, args", [e[:2] for e in EDITS], ids=[f"{e[0]}{e[1]}" for e in EDITS])
def test_undo_restores_the_exact_state_and_redo_reapplies(project, stack, name, args):
    before = project.to_dict()
    stack.push(getattr(commands, name)(project, *args))
    after = project.to_dict()
    assert after != before
    for _ in range(2):
        stack.undo()
        assert project.to_dict() == before
        stack.redo()
        assert project.to_dict() == after
    assert (len(stack), stack.index) == (1, 1)


def test_consecutive_drags_of_one_mark_merge(project, stack):
    start = project.action_model("kick").position
    for x in (0.1, 0.2, 0.3):
        stack.push(commands.set_selection_position(project, "kick", x, -x))
    assert (len(stack), stack.index, project.action_model("kick").position) == (1, 1, (0.3, -0.3))
    stack.push(commands.set_selection_position(project, "punch", 0.9, 0.9))  # another mark
    stack.push(commands.set_selection_position(project, "kick", 0.4, 0.4))
    assert len(stack) == 3
    stack.undo()
    stack.undo()
    assert project.action_model("punch").position == (-0.5, 0.5)
    stack.undo()
    assert project.action_model("kick").position == start
    stack.redo()
    assert project.action_model("kick").position == (0.3, -0.3)


def test_different_edits_of_one_motion_do_not_merge(project, stack):
    stack.push(commands.set_key_frame(project, "jab_1", 31))
    stack.push(commands.set_trim(project, "jab_1", 12, 52))
    stack.push(commands.set_key_frame(project, "jab_1", 32))
    assert len(stack) == 3
    stack.push(commands.set_key_frame(project, "jab_1", 33))
    assert len(stack) == 3 and stack.undo_text() == "Set key frame of jab_1"
    stack.undo()
    assert project.motion("jab_1").key_frame == 31


def test_clean_state_follows_undo_redo_and_save(project, stack):
    states = []
    stack.clean_changed.connect(states.append)
    assert stack.is_clean() and not stack.can_undo() and not stack.can_redo()
    stack.push(commands.set_no_return(project, "kick", 0.3))
    assert not stack.is_clean() and states == [False]
    stack.undo()
    assert stack.is_clean() and states == [False, True] and stack.can_redo()
    stack.redo()
    stack.set_clean()  # saved at index 1
    assert stack.is_clean() and stack.clean_index == 1
    stack.push(commands.set_no_return(project, "kick", 0.35))  # same mark, but not merged into the saved state
    assert len(stack) == 2 and not stack.is_clean()
    stack.undo()
    assert stack.is_clean() and project.action_model("kick").no_return == 0.3
    stack.undo()
    assert not stack.is_clean()
    stack.push(commands.set_moves_body(project, "kick", True))  # drops the saved state from the history
    assert stack.clean_index is None and len(stack) == 1
    stack.undo()
    assert not stack.is_clean()
    assert states == [False, True, False, True, False, True, False]
    stack.clear()
    assert stack.is_clean() and len(stack) == 0


def test_index_changes_are_signalled(project, stack):
    indices = []
    stack.index_changed.connect(indices.append)
    stack.push(commands.set_label(project, "jab_1", "a"))
    stack.push(commands.set_label(project, "jab_1", "b"))
    stack.undo()
    stack.undo()
    stack.undo()  # nothing left: no change, no signal
    stack.redo()
    assert indices == [1, 2, 1, 0, 1]
    assert (stack.undo_text(), stack.redo_text()) == ("Label jab_1", "Label jab_1")


def test_a_refused_command_is_not_recorded(project, stack):
    before = project.to_dict()
    with pytest.raises(ProjectError, match=r"action_models\[1\]\.no_return"):
        stack.push(commands.set_no_return(project, "kick", 2))
    assert len(stack) == 0 and project.to_dict() == before


def test_a_macro_is_one_step(project, stack):
    before = project.to_dict()
    with stack.macro("Move jab_1"):
        stack.push(commands.set_trim(project, "jab_1", 12, 60))
        stack.push(commands.set_key_frame(project, "jab_1", 40))
        assert not stack.can_undo()
    assert (len(stack), stack.undo_text()) == (1, "Move jab_1")
    assert (project.motion("jab_1").trim, project.motion("jab_1").key_frame) == ((12, 60), 40)
    after = project.to_dict()
    stack.undo()
    assert project.to_dict() == before
    stack.redo()
    assert project.to_dict() == after


def test_a_failing_macro_undoes_its_steps_and_records_nothing(project, stack):
    before = project.to_dict()
    with pytest.raises(ProjectError, match="key_frame"):
        with stack.macro("Trim jab_1"):
            stack.push(commands.set_label(project, "jab_1", "moved"))
            stack.push(commands.set_trim(project, "jab_1", 40, 52))  # the key frame 30 falls outside
    assert len(stack) == 0 and project.to_dict() == before


def test_delete_motion_removes_its_uses_in_one_step(project, stack):
    before = project.to_dict()
    stack.push(commands.delete_motion(project, "jab_1"))
    assert "jab_1" not in [c.id for c in project.motions]
    assert project.action_model("punch").examples == ("jab_2", "straight_1")
    assert [e.motion for e in project.pose_model.examples] == ["bow_normal", "bow_happy", "call_normal"]
    assert len(stack) == 1
    stack.undo()
    assert project.to_dict() == before
    with pytest.raises(ProjectError, match='action model "walk" would keep 1 example'):
        commands.delete_motion(project, "walk_active")


def test_a_take_keeps_its_creation_time_on_redo(project, stack):
    stack.push(commands.add_take(project, {"file": "takes/new.bvh"}))
    created = project.performance.takes[-1]["created"]
    assert created.endswith("+00:00")
    stack.undo()
    assert len(project.performance.takes) == 1
    stack.redo()
    assert project.performance.takes[-1] == {"file": "takes/new.bvh", "created": created, "notes": ""}


def test_the_stack_says_when_a_change_comes_from_a_command(project, stack):
    """What the window's guard reads: every change made by push, undo, redo or a failed macro is
    `applying`; a mutator called directly is not."""
    seen = []
    project.changed.connect(lambda: seen.append(stack.applying))
    stack.push(commands.set_no_return(project, "punch", 0.7))
    stack.undo()
    stack.redo()
    with pytest.raises(ProjectError), stack.macro("Two"):
        stack.push(commands.set_no_return(project, "punch", 0.8))
        stack.push(commands.set_key_frame(project, "jab_1", 10_000))  # outside the trim: refused
    project.set_no_return("punch", 0.1)
    assert seen == [True, True, True, True, True, False] and not stack.applying
