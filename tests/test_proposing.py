"""Proposed marks into the document (Qt-free): Split makes one motion per strike, Accept fills only
the marks import left unset, a model takes its proposed time of no return; each is one undo step."""
from __future__ import annotations

import pytest

from studio.project import UndoStack, load_project, project_to_dict
from studio.project.importing import import_command, import_motions, project_character
from studio.project.proposing import (accept_all_command, accept_command, no_return_command, propose_file,
                                      proposed_no_return, split_command, unset_marks)

PUNCH = "bandai/punch/dataset-1_punch_normal_001.bvh"
KICK = "bandai/kick/dataset-1_kick_normal_001.bvh"
WALK = "bandai/walk/dataset-1_walk_normal_001.bvh"


@pytest.fixture
def imported(small_project, data_dir):
    """The small project with the punch, kick and walk takes imported whole, and their proposals."""
    project = load_project(small_project)
    stack = UndoStack()
    result = import_motions(project, [data_dir / PUNCH, data_dir / KICK, data_dir / WALK])
    stack.push(import_command(project, result.clips))
    character = project_character(project)
    proposals = {c.id: propose_file(project.motion_path(c.id), character) for c in result.clips}
    return project, stack, proposals, [c.id for c in result.clips]


def test_split_makes_one_motion_per_jab_and_undoes_in_one_step(imported):
    project, stack, proposals, (punch, _, _) = imported
    before = project_to_dict(project)
    stack.push(split_command(project, punch, proposals[punch]))
    assert punch not in [c.id for c in project.motions]  # unused and unmarked: replaced
    jabs = [c for c in project.motions if c.id.startswith(punch + "_")]
    assert [c.id for c in jabs] == [f"{punch}_{i}" for i in range(1, 6)]
    assert [c.key_frame for c in jabs][:4] == pytest.approx([30, 71, 114, 156], abs=3)
    assert {c.base_foot for c in jabs} == {"right"} and all(abs(c.orientation) <= 10 for c in jabs)
    assert all(c.path == jabs[0].path and c.trim[0] <= c.key_frame < c.trim[1] for c in jabs)
    assert stack.undo_text() == f"Split {punch} into 5 examples"
    stack.undo()
    assert project_to_dict(project) == before
    stack.redo()
    assert len([c for c in project.motions if c.id.startswith(punch + "_")]) == 5


def test_split_keeps_a_marked_original_beside_the_examples(imported):
    from studio.project import commands

    project, stack, proposals, (punch, _, _) = imported
    stack.push(commands.set_orientation(project, punch, 0.0))  # the artist's mark on the whole take
    stack.push(split_command(project, punch, proposals[punch]))
    ids = [c.id for c in project.motions]
    assert punch in ids and ids[ids.index(punch) + 1] == f"{punch}_1" and project.motion(punch).orientation == 0.0
    assert split_command(project, f"{punch}_1", proposals[punch]) is None  # one example: nothing to split


def test_accept_fills_the_unset_marks_of_a_kick(imported):
    project, stack, proposals, (_, kick, _) = imported
    assert unset_marks(project.motion(kick), 358) == {"trim", "key_frame", "base_foot", "orientation"}
    stack.push(accept_command(project, kick, proposals[kick]))
    clip = project.motion(kick)
    assert clip.key_frame in range(clip.trim[0], clip.trim[1]) and clip.trim != (0, 358)
    assert clip.key_frame in (60, 194, 326) and clip.base_foot == "left" and isinstance(clip.orientation, float)
    assert accept_command(project, kick, proposals[kick]) is None  # nothing left unset
    stack.undo()
    assert project.motion(kick).key_frame is None and project.motion(kick).trim == (0, 358)


def test_accept_never_overwrites_the_artists_marks(imported):
    from studio.project import commands

    project, stack, proposals, (_, kick, _) = imported
    stack.push(commands.set_key_frame(project, kick, 190))  # the artist's key, in the second kick
    stack.push(accept_command(project, kick, proposals[kick]))
    clip = project.motion(kick)
    assert clip.key_frame == 190 and clip.trim[0] < 190 < clip.trim[1] < 300  # the second kick's trim
    assert isinstance(clip.orientation, float)
    stack.push(commands.set_trim(project, kick, 0, 358))
    stack.push(commands.set_key_frame(project, kick, 100))  # between two kicks: the artist's, kept
    stack.push(commands.set_orientation(project, kick, 45.0))
    assert accept_command(project, kick, proposals[kick]) is None  # no proposed trim holds frame 100


def test_accept_all_is_one_step_over_every_motion(imported):
    project, stack, proposals, ids = imported
    stack.push(accept_all_command(project, proposals))
    assert all(project.motion(i).key_frame is not None for i in ids)
    walk = project.motion(ids[2])
    assert walk.trim[1] - walk.trim[0] in range(30, 37)  # one gait cycle
    assert stack.undo_text() == "Accept proposed marks of 3 motion(s)"
    stack.undo()
    assert all(project.motion(i).key_frame is None for i in ids)


def test_a_model_takes_its_proposed_no_return_only_while_it_is_the_default(imported):
    from studio.project import ActionModelSpec, commands

    project, stack, proposals, (punch, _, _) = imported
    stack.push(split_command(project, punch, proposals[punch]))
    jabs = [f"{punch}_{i}" for i in range(1, 5)]
    stack.push(commands.add_action_model(project, ActionModelSpec(name="jabs", examples=tuple(jabs))))
    by_clip = {j: proposals[punch] for j in jabs}
    proposed = proposed_no_return(project, "jabs", by_clip)
    assert 0.45 <= proposed.value <= 0.7 and proposed.reason
    stack.push(no_return_command(project, "jabs", by_clip))
    assert project.action_model("jabs").no_return == proposed.value
    stack.push(commands.set_no_return(project, "jabs", 0.8))  # the artist's
    assert no_return_command(project, "jabs", by_clip) is None
