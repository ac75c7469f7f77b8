"""The whole authoring workflow through the real widgets, with the mouse and the keyboard only (the
system's file dialogs answer from `dialogs`): a new project, three Bandai walks imported, an action
model made from them, their key poses, trims and base feet set on the timeline, pose examples added,
the model placed in the selection space, performed with the sliders, recorded and exported; saved,
closed, reopened: the same document and the same models."""
from __future__ import annotations

import numpy as np
import pytest
from gui_helpers import choose, drag, window_click, window_key
from PySide6.QtCore import QSettings, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QAbstractItemView, QLineEdit
from window_helpers import dialogs, settings_file, show_active, window  # noqa: F401

from studio.motion import bvh
from studio.project import project_to_dict
from studio.runtime.controller import ActionState
from studio.ui.export_dialog import ExportDialog
from studio.ui.main_window import MainWindow
from studio.ui.motion_tree import ACTION, UNUSED

SHIFT, CTRL = Qt.KeyboardModifier.ShiftModifier, Qt.KeyboardModifier.ControlModifier
WALKS = [  # file, trim, key frame (the foot's push-off), base foot: one stride each
    ("dataset-1_walk_normal_001", (52, 84), 76, "left"),
    ("dataset-1_walk_active_001", (50, 82), 74, "left"),
    ("dataset-1_walk_tired_001", (80, 117), 107, "right"),  # this stride starts on the right foot
]


def _click(widget, point=None, modifiers=Qt.KeyboardModifier.NoModifier):
    window_click(widget, widget.rect().center() if point is None else point, modifiers=modifiers)


def _type_into(widget, text):
    _click(widget)
    QTest.keyClick(widget, Qt.Key.Key_A, CTRL)
    QTest.keyClicks(widget, text)
    QTest.keyClick(widget, Qt.Key.Key_Return)


def _row_point(tree, item):
    tree.scrollToItem(item)
    return tree.visualItemRect(item).center()


def _tab(window, widget):
    bar = window.tabs.tabBar()
    _click(bar, bar.tabRect(window.tabs.indexOf(widget)).center())


def _set_marks(qtbot, window, motion_id, trim, key, foot):
    """On the Motions tab: the key pose at a typed frame, the trim by dragging its edges, the base foot."""
    timeline, panel, context = window.editor.timeline, window.motion_panel, window.context
    _click(panel.tree.viewport(), _row_point(panel.tree, panel.tree.item(motion_id, 0)))
    assert context.current_motion == motion_id
    _type_into(timeline.frame_box, str(key))
    assert context.frame == key
    _click(timeline.key_button)
    clip = context.project.motion(motion_id)
    assert clip.key_frame == key
    y = float(np.mean(timeline.plot.getViewBox().viewRange()[1]))
    drag(qtbot, timeline.plot, (clip.trim[0], y), (trim[0], y), steps=12)
    drag(qtbot, timeline.plot, (context.project.motion(motion_id).trim[1], y), (trim[1], y), steps=12)
    start, stop = context.project.motion(motion_id).trim
    assert abs(start - trim[0]) <= 1 and abs(stop - trim[1]) <= 1  # the mouse moves in whole pixels
    _click(panel.left if foot == "left" else panel.right)
    assert context.project.motion(motion_id).base_foot == foot
    _type_into(timeline.frame_box, str(start + 4))  # an example pose: the stride's contact
    _click(panel.add_pose_button)
    assert (motion_id, start + 4) in [(e.motion, e.frame) for e in context.project.pose_model.examples]


def test_new_project_to_exported_take_and_back(qtbot, window, dialogs, settings_file, data_dir, tmp_path):
    show_active(qtbot, window)
    context, stack = window.context, window.context.undo.stack

    # a new project, three walks imported (copied into its motions/)
    folder = tmp_path / "walker"
    folder.mkdir()
    dialogs.folder = str(folder)
    window_key(window, Qt.Key.Key_N, CTRL)
    assert context.project.folder == folder and context.project.motions == []
    dialogs.files = [str(data_dir / "bandai" / "walk" / f"{name}.bvh") for name, *_ in WALKS]
    window_key(window, Qt.Key.Key_I, CTRL)
    ids = [name for name, *_ in WALKS]
    assert [c.id for c in context.project.motions] == ids
    assert all(c.path == f"motions/{c.id}.bvh" and (folder / c.path).is_file() for c in context.project.motions)

    # an action model of the three, named in place (once their proposals are in: walks move the body)
    qtbot.waitUntil(lambda: all(window.editor.proposals.of_motion(i) is not None for i in ids), timeout=60000)
    tree = window.motion_panel.tree
    unused = tree.group_item((UNUSED, None))
    _click(tree.viewport(), _row_point(tree, unused.child(0)))
    _click(tree.viewport(), _row_point(tree, unused.child(2)), SHIFT)
    assert tree.selected_motions() == ids
    _click(window.motion_panel.new_model_button)
    qtbot.waitUntil(lambda: tree.state() == QAbstractItemView.State.EditingState, timeout=2000)
    editor = tree.viewport().findChild(QLineEdit)  # the new group's name, being edited in place
    QTest.keyClick(editor, Qt.Key.Key_A, CTRL)
    QTest.keyClicks(editor, "walk")
    QTest.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: [m.name for m in context.project.action_models] == ["walk"], timeout=2000)
    assert tree.group_item((ACTION, "walk")) is not None

    # the marks of each example on the timeline
    _tab(window, window.editor)
    for name, trim, key, foot in WALKS:
        _set_marks(qtbot, window, name, trim, key, foot)

    # the model moves the body (its walks travel, it started so) and has a later no return; its place
    _tab(window, window.action_tab)
    view = window.action_tab.view
    qtbot.waitUntil(lambda: view.model is not None and len(view.model.examples) == 3, timeout=20000)
    assert view.moves_body.isChecked()
    _type_into(view.no_return_spin, "0.8")
    spec = context.project.action_model("walk")
    assert spec.moves_body and spec.no_return == 0.8
    _tab(window, window.selection_editor)
    qtbot.wait(200)
    drag(qtbot, window.selection_editor.plot, spec.position, (0.5, 0.5), steps=10)
    assert context.project.action_model("walk").position == pytest.approx((0.5, 0.5), abs=0.02)

    # perform: the first pose component with the keys, then the action pushed through with t
    qtbot.waitUntil(lambda: context.built is not None and context.built.selection.positions[0][0] > 0.4
                    and context.built.action("walk").moves_body, timeout=20000)
    _tab(window, window.performance_tab)
    tab = window.performance_tab
    qtbot.waitUntil(lambda: tab.session is not None and tab.session.selected_model.name == "walk", timeout=10000)
    _click(tab.takes.record)
    assert tab.take_actions.recording
    theta = tab.sliders.theta[0]
    _click(theta)
    for _ in range(3):
        QTest.keyClick(theta, Qt.Key.Key_PageUp)
    qtbot.waitUntil(lambda: tab.session.controls.theta[0] > 0.1, timeout=3000)
    pelvis = context.built.features.pelvis
    start = tab.session.output.global_positions[pelvis].copy()
    states = []

    def walked() -> bool:
        states.append(tab.session.output.state)
        return ActionState.PAST_NO_RETURN in states and states[-1] is ActionState.IDLE

    _click(tab.sliders.t)
    QTest.keyClick(tab.sliders.t, Qt.Key.Key_End)  # t = 1: the walk runs to its end
    qtbot.waitUntil(walked, timeout=15000)
    moved = tab.session.output.global_positions[pelvis] - start
    assert np.hypot(moved[0], moved[2]) > 0.3  # a stride forward, kept: the walk moves the body
    _click(tab.takes.record)
    [take] = context.project.performance.takes
    assert (folder / take["file"]).is_file()

    # export the take
    takes = tab.takes.takes
    _click(takes.viewport(), takes.visualItemRect(takes.item(0)).center())
    _click(tab.takes.export)
    dialog = tab.findChild(ExportDialog)
    qtbot.waitExposed(dialog)
    exported = tmp_path / "walk-take.bvh"
    _type_into(dialog.file, str(exported))
    qtbot.waitUntil(exported.is_file, timeout=5000)
    motion = bvh.load(exported)
    assert motion.num_frames == pytest.approx(take["duration_s"] * dialog.fps, abs=2)
    positions = context.built.character.transforms(motion, np.arange(motion.num_frames))[0][:, pelvis]
    assert np.hypot(*(positions[-1] - positions[0])[[0, 2]]) > 0.3  # the next tool sees the walk too

    # save, close, reopen
    show_active(qtbot, window)  # no window manager here gives the focus back when the dialog closes
    window_key(window, Qt.Key.Key_S, CTRL)
    assert not window.isWindowModified() and len(stack) > 10, (dialogs.errors, window.statusBar().currentMessage())
    saved, saved_bytes = project_to_dict(context.project), (folder / "project.json").read_bytes()
    built_before = context.built
    window_key(window, Qt.Key.Key_Q, CTRL)
    assert not window.isVisible()
    again = MainWindow(QSettings(str(settings_file), QSettings.Format.IniFormat))
    qtbot.addWidget(again)
    show_active(qtbot, again)
    bar = again.menuBar()
    file_menu = next(a for a in bar.actions() if a.text() == "&File")
    _click(bar, bar.actionGeometry(file_menu).center())
    qtbot.waitUntil(lambda: file_menu.menu().isVisible(), timeout=2000)
    choose(qtbot, file_menu.menu(), "Open &Recent", str(folder))
    qtbot.waitUntil(lambda: again.context.project is not None and again.context.built is not None, timeout=20000)
    assert project_to_dict(again.context.project) == saved
    walk_before, walk_after = built_before.action("walk"), again.context.built.action("walk")
    np.testing.assert_allclose(walk_after.pca.components, walk_before.pca.components, atol=1e-12)
    assert [e.key for e in walk_after.examples] == [e.key for e in walk_before.examples]
    window_key(again, Qt.Key.Key_S, CTRL)
    assert (folder / "project.json").read_bytes() == saved_bytes
