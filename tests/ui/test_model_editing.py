"""Action models and their examples with the mouse and keyboard (small project copy): a model made
from selected motions and renamed in place, motions dropped onto a model's group and taken out by the
context menu, in-place renames, delete and undo, the Action models tab's controls, the pose model's
examples and k. Each edit is one step on the undo stack."""
from __future__ import annotations

import numpy as np
import pytest
from gui_helpers import choose, context_menu, window_click
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QAbstractItemView, QApplication
from window_helpers import dialogs, folder, open_built, settings_file, show_active, window  # noqa: F401

from studio.model.selection import free_position
from studio.ui.motion_tree import ACTION, POSE

CTRL = Qt.KeyboardModifier.ControlModifier


@pytest.fixture
def editing(qtbot, window, folder):
    show_active(qtbot, window)
    assert open_built(qtbot, window, folder)
    return window


def _row(window, motion_id, group=0):
    tree = window.motion_panel.tree
    item = window.motion_panel.item(motion_id, group)
    tree.scrollToItem(item)
    return tree.visualItemRect(item).center()


def _click_row(window, motion_id, modifiers=Qt.KeyboardModifier.NoModifier, group=0):
    window_click(window.motion_panel.tree.viewport(), _row(window, motion_id, group), modifiers=modifiers)


def _type(qtbot, text):
    """Type into the focused widget (an in-place editor) and press Enter."""
    editor = QApplication.focusWidget()
    editor.selectAll()
    QTest.keyClicks(editor, text)
    QTest.keyClick(editor, Qt.Key.Key_Return)


def _undo(window, times=1):
    for _ in range(times):
        QTest.keyClick(window, Qt.Key.Key_Z, CTRL)


def _drop(qtbot, tree, motion_ids, group_key):
    """Drag the rows of ``motion_ids`` onto the group ``group_key``: the tree's own drag payload,
    delivered as enter, move and drop events at the group's row."""
    items = [tree.item(i) for i in motion_ids]
    data = tree.mimeData(items)
    group = tree.group_item(group_key)
    tree.scrollToItem(group)
    point = QPointF(tree.visualItemRect(group).center())
    copy, left = Qt.DropAction.CopyAction, Qt.MouseButton.LeftButton
    for event in (QDragEnterEvent(point, copy, data, left, Qt.KeyboardModifier.NoModifier),
                  QDragMoveEvent(point, copy, data, left, Qt.KeyboardModifier.NoModifier),
                  QDropEvent(point, copy, data, left, Qt.KeyboardModifier.NoModifier, QEvent.Type.Drop)):
        QApplication.sendEvent(tree.viewport(), event)
    return event.isAccepted()


def test_a_model_from_selected_motions_renamed_in_place_and_undone(qtbot, editing):
    window, project, stack = editing, editing.context.project, editing.context.undo.stack
    before = project.to_dict()
    _click_row(window, "walk0")
    _click_row(window, "turn0", CTRL)
    _click_row(window, "jab0", CTRL)
    assert window.motion_panel.tree.selected_motions() == ["jab0", "walk0", "turn0"]
    others = [m.position for m in project.action_models]
    window_click(window.motion_panel.new_model_button, window.motion_panel.new_model_button.rect().center())
    spec = project.action_models[-1]
    assert spec.name == "action" and spec.examples == ("jab0", "walk0", "turn0")
    assert spec.position == free_position(others)  # a free place in the selection space
    editing_state = QAbstractItemView.State.EditingState
    qtbot.waitUntil(lambda: window.motion_panel.tree.state() == editing_state, timeout=2000)
    _type(qtbot, "combo")  # the new group's name is being edited
    qtbot.waitUntil(lambda: project.action_models[-1].name == "combo", timeout=2000)
    assert [stack.command(i).text for i in range(len(stack))] == ["New action model action",
                                                                 "Rename action model action to combo"]
    assert window.motion_panel.tree.group_item((ACTION, "combo")) is not None
    qtbot.waitUntil(lambda: "combo" in [a.name for a in window.context.built.actions], timeout=8000)
    _undo(window, 2)
    assert project.to_dict() == before and not window.isWindowModified()


def test_dropping_motions_on_a_model_adds_them_and_the_menu_takes_them_out(qtbot, editing):
    window, project, stack = editing, editing.context.project, editing.context.undo.stack
    tree = window.motion_panel.tree
    _click_row(window, "pose3")  # a pose example's motion, without a key pose
    assert _drop(qtbot, tree, ["pose3"], (ACTION, "jab"))
    qtbot.waitUntil(lambda: "pose3" in project.action_model("jab").examples, timeout=2000)
    assert project.motion("pose3").key_frame == 58  # the middle of its trim [0, 117), in the same step
    assert len(stack) == 1 and stack.undo_text() == "Add pose3 to jab"
    assert not _drop(qtbot, tree, ["jab0"], (ACTION, "jab"))  # already there: the drop is refused
    menu = context_menu(qtbot, tree.viewport(), _row(window, "pose3", group=1))  # its row under "Action: jab"
    choose(qtbot, menu, "Remove from jab")
    assert project.action_model("jab").examples == ("jab0", "jab1", "jab2") and len(stack) == 2
    menu = context_menu(qtbot, tree.viewport(), _row(window, "jab0", group=0))
    choose(qtbot, menu, "Add to Action Model", "walk")
    assert project.action_model("walk").examples == ("walk0", "walk1", "walk2", "jab0") and len(stack) == 3


def test_rename_a_motion_in_place_and_full_names_as_tooltips(qtbot, editing):
    window, project = editing, editing.context.project
    tree = window.motion_panel.tree
    _click_row(window, "jab1")
    QTest.keyClick(tree, Qt.Key.Key_F2)
    _type(qtbot, "jab_the_second_of_three_left_jabs")
    qtbot.waitUntil(lambda: "jab_the_second_of_three_left_jabs" in project.action_model("jab").examples, timeout=2000)
    item = window.motion_panel.item("jab_the_second_of_three_left_jabs")
    assert item.toolTip(0).startswith("jab_the_second_of_three_left_jabs\n")
    assert project.motion("jab_the_second_of_three_left_jabs").path in item.toolTip(0)
    assert window.context.current_motion == "jab_the_second_of_three_left_jabs"
    _click_row(window, "jab0")
    QTest.keyClick(tree, Qt.Key.Key_F2)
    _type(qtbot, "jab2")  # taken: refused, and the status bar says why
    qtbot.waitUntil(lambda: "Not changed" in window.statusBar().currentMessage(), timeout=2000)
    assert project.action_model("jab").examples[0] == "jab0" and len(window.context.undo.stack) == 1


def test_delete_a_model_from_its_group_and_edit_one_in_the_action_models_tab(qtbot, editing):
    window, project, stack = editing, editing.context.project, editing.context.undo.stack
    tree = window.motion_panel.tree
    group = tree.group_item((ACTION, "turn"))
    menu = context_menu(qtbot, tree.viewport(), tree.visualItemRect(group).center())
    choose(qtbot, menu, "Delete Action Model")
    assert [m.name for m in project.action_models] == ["jab", "walk"] and "turn0" in [c.id for c in project.motions]
    _undo(window)
    assert [m.name for m in project.action_models] == ["jab", "walk", "turn"]

    tab = window.action_tab
    window.tabs.setCurrentWidget(tab)
    row = tab.models.visualItemRect(tab.models.item(1)).center()
    window_click(tab.models.viewport(), row, double=True)
    _type(qtbot, "stride")
    qtbot.waitUntil(lambda: project.action_models[1].name == "stride", timeout=2000)
    qtbot.waitUntil(lambda: tab.view.model is not None and tab.view.model.name == "stride", timeout=8000)
    spin = tab.view.no_return_spin
    window_click(spin, spin.rect().center())
    QTest.keyClick(spin, Qt.Key.Key_A, CTRL)
    QTest.keyClicks(spin, "0.45")
    QTest.keyClick(spin, Qt.Key.Key_Return)
    assert project.action_model("stride").no_return == 0.45
    window_click(tab.view.moves_body, tab.view.moves_body.rect().center())
    assert project.action_model("stride").moves_body is False
    window_click(tab.view.components_spin, tab.view.components_spin.rect().center())
    QTest.keyClick(tab.view.components_spin, Qt.Key.Key_Down)
    assert project.action_model("stride").components == 2
    window_click(tab.delete_button, tab.delete_button.rect().center())
    assert [m.name for m in project.action_models] == ["jab", "turn"]
    texts = [stack.command(i).text for i in range(len(stack))]
    assert texts == ["Rename action model walk to stride", "Set time of no return of stride",
                     "Set moves body of stride", "Set components of stride", "Remove action model stride"]


def test_pose_examples_by_drop_and_menu_and_k_in_the_pose_tab(qtbot, editing):
    window, project, stack = editing, editing.context.project, editing.context.undo.stack
    tree = window.motion_panel.tree
    count = len(project.pose_model.examples)
    _click_row(window, "jab2")
    window.context.set_frame(120)  # the playhead, in jab2's trim [94, 137)
    assert _drop(qtbot, tree, ["jab2"], (POSE, None))
    qtbot.waitUntil(lambda: len(project.pose_model.examples) == count + 1, timeout=2000)
    assert project.pose_model.examples[-1].motion == "jab2" and project.pose_model.examples[-1].frame == 120
    menu = context_menu(qtbot, tree.viewport(), _row(window, "jab2", group=0))  # now under "Pose model"
    choose(qtbot, menu, "Remove Pose Examples")
    assert len(project.pose_model.examples) == count and len(stack) == 2
    window.tabs.setCurrentWidget(window.pose_tab)
    spin = window.pose_tab.k_spin
    window_click(spin, spin.rect().center())
    QTest.keyClick(spin, Qt.Key.Key_Down)
    assert project.pose_model.k == 5 and stack.undo_text() == "Set pose components"
    np.testing.assert_array_equal([e.frame for e in project.pose_model.examples][:2], [137, 127])
