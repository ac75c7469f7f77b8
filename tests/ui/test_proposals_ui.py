"""Proposed marks in the editor: import proposes in the background with progress, dashed marks on the
timeline, Split into examples and Accept / Accept all clicked as one undoable step each, the artist's
marks kept; the same actions from the motion list's context menu, the Edit menu and their shortcuts."""
from __future__ import annotations

from gui_helpers import choose, context_menu, window_click
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication
from window_helpers import dialogs, folder, open_built, settings_file, show_active, window  # noqa: F401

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


def _row(window, motion_id, group=0):
    tree = window.motion_panel.tree
    item = window.motion_panel.item(motion_id, group)
    tree.scrollToItem(item)
    return tree.visualItemRect(item).center()


def _marks(clip):
    return tuple(clip.trim), clip.key_frame, clip.base_foot, clip.orientation


def _activate(qtbot, window):
    """Make the window the active one, so that its shortcuts reach it."""
    window.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is window, timeout=5000)


def _edit_menu(qtbot, window):
    """Click Edit in the menu bar; the menu that opens."""
    bar = window.menuBar()
    edit = next(a for a in bar.actions() if a.text() == "&Edit")
    window_click(bar, bar.actionGeometry(edit).center())
    qtbot.waitUntil(lambda: edit.menu().isVisible(), timeout=2000)
    return edit.menu()


def test_the_motion_list_menu_the_edit_menu_and_shortcuts_take_proposals(qtbot, window, folder, data_dir):
    from studio.project import ActionModelSpec

    window.resize(1400, 900)
    window.show()
    _activate(qtbot, window)
    service, (punch, kick, walk), _ = _imported(window, qtbot, folder, data_dir, PUNCH, KICK, WALK)
    context, tree = window.context, window.motion_panel.tree
    # right-click the punch take in the motion list: Split into its five jabs
    menu = context_menu(qtbot, tree.viewport(), _row(window, punch))
    assert context.current_motion == punch
    texts = [a.text() for a in menu.actions()]
    assert f"Accept Proposed Marks of {punch}" in texts and "Accept All Proposed Marks" in texts
    choose(qtbot, menu, f"Split {punch} into Proposed Examples")
    jabs = [c.id for c in context.project.motions if c.id.startswith(punch + "_")]
    assert len(jabs) == 5 and punch not in [c.id for c in context.project.motions]
    assert context.current_motion == jabs[0] and window.undo_action.text() == f"Undo Split {punch} into 5 examples"
    # Edit ▸ Accept Proposed Marks of the kick take, then the same by its shortcut after an undo
    window_click(tree.viewport(), _row(window, kick))
    assert context.current_motion == kick and context.project.motion(kick).key_frame is None
    choose(qtbot, _edit_menu(qtbot, window), f"Accept Proposed Marks of {kick}")
    accepted = _marks(context.project.motion(kick))
    trim, key, _, orientation = accepted
    assert key is not None and trim[0] < key < trim[1] < 300 and orientation != "auto"
    window.undo_action.trigger()
    assert _marks(context.project.motion(kick)) == ((0, 358), None, "left", "auto")
    _activate(qtbot, window)  # a closed menu leaves no window active under a bare X server
    QTest.keyClick(window, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
    assert _marks(context.project.motion(kick)) == accepted
    assert not window.editor.proposal_actions.accept.isEnabled()  # nothing unset is left: the button says so too
    assert not window.editor.proposal_bar.accept_button.isEnabled()
    # Ctrl+Shift+Return: Accept All (the walk's marks), Ctrl+E: the walk split into its cycles
    QTest.keyClick(window, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    assert context.project.motion(walk).key_frame is not None
    window.undo_action.trigger()
    window_click(tree.viewport(), _row(window, walk))
    cycles = len(service.of_motion(walk).examples)
    QTest.keyClick(window, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    assert cycles >= 3 and len([c for c in context.project.motions if c.id.startswith(walk + "_")]) == cycles
    # a model of the jabs takes its proposed time of no return from a jab's context menu
    context.push(commands.add_action_model(context.project, ActionModelSpec(name="jabs", examples=tuple(jabs[:4]))))
    menu = context_menu(qtbot, tree.viewport(), _row(window, jabs[1]))
    entry = next(a for a in menu.actions() if a.text().startswith("Set No Return of jabs to 0."))
    choose(qtbot, menu, entry.text())
    assert 0.45 <= context.project.action_model("jabs").no_return <= 0.7
    assert not window.editor.proposal_actions.no_return.isEnabled()


def test_a_model_of_accepted_walk_cycles_moves_the_body_and_one_of_jabs_does_not(qtbot, window, folder, data_dir):
    """New model on motions whose marks came from proposals: walk cycles travel, so the model moves
    the body (else the performed walk slides back to where it started); the jabs stay in place."""
    show_active(qtbot, window)
    happy = "bandai/walk/dataset-1_walk_happy_002.bvh"
    service, (walk, other, punch), _ = _imported(window, qtbot, folder, data_dir, WALK, happy, PUNCH)
    context, tree, panel = window.context, window.motion_panel.tree, window.motion_panel
    models = [m.name for m in context.project.action_models]
    context.select_motion(punch)
    qtbot.mouseClick(window.editor.proposal_bar.split_button, Qt.MouseButton.LeftButton)
    qtbot.mouseClick(window.editor.proposal_bar.accept_all_button, Qt.MouseButton.LeftButton)
    assert context.project.motion(walk).key_frame is not None and context.project.motion(other).key_frame is not None
    for group, name in (((walk, other), "dataset-1_walk"), ((f"{punch}_1", f"{punch}_2"), "dataset-1_punch_normal")):
        window_click(tree.viewport(), _row(window, group[0]))
        window_click(tree.viewport(), _row(window, group[1]), modifiers=Qt.KeyboardModifier.ControlModifier)
        qtbot.mouseClick(panel.new_model_button, Qt.MouseButton.LeftButton)
        assert context.project.action_models[-1].name == name
    walks, jabs = context.project.action_models[-2:]
    assert walks.examples == (walk, other) and walks.moves_body
    assert jabs.examples == (f"{punch}_1", f"{punch}_2") and not jabs.moves_body
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert [m.name for m in context.project.action_models] == models


def test_accept_on_a_take_of_several_examples_says_which_and_how_sure(qtbot, window, folder, data_dir):
    """A whole take holds several proposed examples: the line, the button's tooltip and the status
    after the click name the one Accept takes (of how many) and its confidence; a low one is flagged
    before the click. Each Accept is one undo step."""
    show_active(qtbot, window)
    service, (kick, walk), _ = _imported(window, qtbot, folder, data_dir, KICK, WALK)
    context, bar = window.context, window.editor.proposal_bar
    for motion_id, count, low in ((walk, 5, False), (kick, 3, True)):
        window_click(window.motion_panel.tree.viewport(), _row(window, motion_id))
        assert context.current_motion == motion_id
        before = project_to_dict(context.project)
        line = bar.summary.text()
        assert f"example 1 of {count} · confidence {0.2 if low else 0.9:.2f}" in line
        assert line.startswith("⚠") == low and ("check it before accepting" in line) == low
        assert "Split into Proposed Examples makes one motion of each" in bar.accept_button.toolTip()
        assert f"Accept takes this one of the {count} examples" in bar.summary.toolTip()
        qtbot.mouseClick(bar.accept_button, Qt.MouseButton.LeftButton)
        first = service.of_motion(motion_id).examples[0]
        clip = context.project.motion(motion_id)
        assert clip.trim == first.trim.value and clip.key_frame == first.key_frame.value
        message = window.statusBar().currentMessage()
        assert message.startswith(f"Accepted the proposed example 1 of {count}") and message.endswith(motion_id)
        assert (", low: " in message) == low
        window.undo_action.trigger()
        assert project_to_dict(context.project) == before
