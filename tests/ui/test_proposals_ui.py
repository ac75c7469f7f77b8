"""Proposed marks in the editor: import proposes in the background with progress, dashed marks on the
timeline, Split into examples and Accept / Accept all clicked as one undoable step each, the artist's
marks kept."""
from __future__ import annotations

from PySide6.QtCore import Qt
from window_helpers import dialogs, folder, open_built, settings_file, window  # noqa: F401

from studio.project import commands, project_to_dict

PUNCH = "bandai/punch/dataset-1_punch_normal_001.bvh"
KICK = "bandai/kick/dataset-1_kick_normal_001.bvh"
WALK = "bandai/walk/dataset-1_walk_tired_001.bvh"
SWEEP = "bandai/slash/dataset-1_slash_normal_002.bvh"  # these three: not in the small project


def _imported(window, qtbot, folder, data_dir, *files):
    """Open the project, import `files` through the window, wait until their proposals are in."""
    open_built(qtbot, window, folder)
    service = window.editor.proposals
    qtbot.waitUntil(lambda: not service.busy, timeout=60000)
    seen = []
    bar = window.editor.proposal_bar
    service.progress.connect(lambda done, total: seen.append((done, total, bar.progress.isHidden())))
    window.import_files([data_dir / f for f in files])
    ids = [c.id for c in window.context.project.motions[-len(files):]]
    qtbot.waitUntil(lambda: all(service.of_motion(i) is not None for i in ids), timeout=60000)
    return service, ids, seen


def test_import_proposes_in_the_background_with_progress(qtbot, window, folder, data_dir):
    service, ids, seen = _imported(window, qtbot, folder, data_dir, SWEEP, KICK, WALK)
    assert seen[-1] == (3, 3, True) and (1, 3, False) in seen  # one step per file, shown until the end
    assert [service.of_motion(i).kind.value for i in ids] == ["swing", "kick", "gait"]
    assert window.editor.proposal_bar.progress.isHidden()  # shown only while proposing


def test_dashed_marks_and_split_into_examples_undo_as_one_step(qtbot, window, folder, data_dir):
    service, (punch,), _ = _imported(window, qtbot, folder, data_dir, PUNCH)
    context, bar, marks = window.context, window.editor.proposal_bar, window.editor.proposal_marks
    context.select_motion(punch)
    qtbot.waitUntil(lambda: len(marks.keys) == 5, timeout=60000)
    keys = sorted(line.value() for line in marks.keys)
    assert len(keys) == 5 and abs(keys[0] - 30) <= 3
    assert all(line.pen.style() == Qt.PenStyle.DashLine for line in marks.keys + marks.cuts)
    assert len(marks.cuts) >= 6 and "proposed cut" in marks.cuts[0].toolTip()
    assert "farthest reach" in marks.keys[0].toolTip()
    before = project_to_dict(context.project)
    assert bar.split_button.isEnabled()
    qtbot.mouseClick(bar.split_button, Qt.MouseButton.LeftButton)
    jabs = [c for c in context.project.motions if c.id.startswith(punch + "_")]
    assert len(jabs) == 5 and punch not in [c.id for c in context.project.motions]
    assert context.current_motion == jabs[0].id and {c.base_foot for c in jabs} == {"right"}
    assert not bar.split_button.isEnabled() and not bar.accept_button.isEnabled()  # one example, all marked
    assert window.undo_action.text() == f"Undo Split {punch} into 5 examples"
    window.undo_action.trigger()
    assert project_to_dict(context.project) == before


def test_accept_and_accept_all_keep_the_artists_marks(qtbot, window, folder, data_dir):
    service, (kick, walk), _ = _imported(window, qtbot, folder, data_dir, KICK, WALK)
    context, bar = window.context, window.editor.proposal_bar
    context.select_motion(kick)
    context.push(commands.set_key_frame(context.project, kick, 190))  # the artist's key, in the 2nd kick
    assert "key" in bar.summary.text() and "kick" in bar.summary.toolTip()
    qtbot.mouseClick(bar.accept_button, Qt.MouseButton.LeftButton)
    clip = context.project.motion(kick)
    assert clip.key_frame == 190 and clip.trim[0] < 190 < clip.trim[1] < 300
    assert not bar.accept_button.isEnabled()  # nothing unset is left
    qtbot.mouseClick(bar.accept_all_button, Qt.MouseButton.LeftButton)
    assert context.project.motion(walk).key_frame is not None
    assert context.project.motion(kick).key_frame == 190
    window.undo_action.trigger()  # Accept all
    assert context.project.motion(walk).key_frame is None
    window.undo_action.trigger()  # Accept
    assert context.project.motion(kick).trim == (0, 358) and context.project.motion(kick).key_frame == 190


def test_a_model_takes_the_proposed_no_return_with_one_click(qtbot, window, folder, data_dir):
    from studio.project import ActionModelSpec

    service, (punch,), _ = _imported(window, qtbot, folder, data_dir, PUNCH)
    context, bar = window.context, window.editor.proposal_bar
    context.select_motion(punch)
    qtbot.mouseClick(bar.split_button, Qt.MouseButton.LeftButton)
    jabs = tuple(f"{punch}_{i}" for i in range(1, 5))
    context.push(commands.add_action_model(context.project, ActionModelSpec(name="jabs", examples=jabs)))
    context.select_motion(jabs[1])
    assert not bar.no_return_button.isHidden() and bar.no_return_button.isEnabled()
    assert bar.no_return_button.text().startswith("No return of jabs: 0.")
    qtbot.mouseClick(bar.no_return_button, Qt.MouseButton.LeftButton)
    value = context.project.action_model("jabs").no_return
    assert 0.45 <= value <= 0.7 and not bar.no_return_button.isEnabled()
    window.undo_action.trigger()
    assert context.project.action_model("jabs").no_return == 0.5


def test_a_new_scale_proposes_again_for_the_new_character(qtbot, window, folder, data_dir):
    service, (kick,), _ = _imported(window, qtbot, folder, data_dir, KICK)
    first = service.of_motion(kick)
    window.context.select_motion(kick)
    window.context.push(commands.set_scale(window.context.project, "m"))  # read 100x too large: it runs
    assert service.of_motion(kick) is None or service.of_motion(kick) is not first
    qtbot.waitUntil(lambda: service.of_motion(kick) is not None, timeout=60000)
    assert service.of_motion(kick) is not first and service.of_motion(kick).kind.value == "gait"
