"""The main window: opening (demo or small project), modified flag and save, undo/redo actions,
autosave and recovery, unreadable projects, recent projects and geometry, new project, save as."""
from __future__ import annotations

import json
import os
import time

import numpy as np
from gui_helpers import drawn_pixels
from PySide6.QtCore import QSettings, QTimer
from PySide6.QtGui import QKeySequence
from window_helpers import Button, demo_or_small, dialogs, folder, open_built, settings_file, window  # noqa: F401

from studio.project import commands, load_project
from studio.project.autosave import autosave_file
from studio.ui.main_window import MainWindow
from studio.ui.motion_tree import motion_groups


def test_opens_the_project_at_once_builds_in_the_background_and_draws_the_selected_motion(
        qtbot, window, demo_or_small):
    window.show()
    qtbot.waitExposed(window)
    ticks = []
    timer = QTimer(interval=10, timeout=lambda: ticks.append(time.perf_counter()))
    timer.start()
    steps = []
    window.context.build_progress.connect(lambda fraction, what: steps.append((fraction, what)))
    assert window.open_project(demo_or_small)
    project = window.context.project
    assert window.windowTitle().startswith(f"{project.name}[*]") and not window.isWindowModified()
    tree = window.motion_panel.tree
    titles = [tree.topLevelItem(i).text(0) for i in range(tree.topLevelItemCount())]
    assert titles == [title for _, title, _ in motion_groups(project)]  # the window shows it at once
    assert titles[0].startswith("Pose model · ") and len(titles) == len(project.action_models) + 2
    assert window.context.built is None and window.build_label.text() == "building…"
    opened = time.perf_counter()
    qtbot.waitUntil(lambda: window.build_label.text().startswith("built: pose model k="), timeout=30000)
    timer.stop()
    assert sum(t > opened for t in ticks) >= 3  # the UI thread ran its timers while the models built
    assert steps and steps[-1] == (1.0, "built") and not window.build_bar.isVisible()
    assert [f for f, _ in steps] == sorted(f for f, _ in steps)  # the bar only moves forward
    assert any(what.startswith("building action model") for _, what in steps)
    clip = project.action_models[0].examples[0]
    window.motion_panel.tree.setCurrentItem(window.motion_panel.item(clip))
    assert window.context.current_motion == clip
    assert window.context.frame == project.motion(clip).key_frame
    expected = window.context.positions(clip)[window.context.frame]
    np.testing.assert_allclose(window.figure.positions, expected)
    assert drawn_pixels(window.viewport, (320, 320)) > 100


def test_an_edit_marks_the_window_modified_and_save_clears_it(qtbot, window, folder):
    open_built(qtbot, window, folder)
    project = window.context.project
    window.context.push(commands.set_key_frame(project, "jab1", 60))
    assert window.isWindowModified()
    assert window.undo_action.text() == "Undo Set key frame of jab1" and window.undo_action.isEnabled()
    window.save_action.trigger()
    assert not window.isWindowModified()
    assert load_project(folder).motion("jab1").key_frame == 60
    window.undo_action.trigger()
    assert project.motion("jab1").key_frame == 71 and window.isWindowModified()  # differs from the file
    window.redo_action.trigger()
    assert project.motion("jab1").key_frame == 60 and not window.isWindowModified()


def test_undo_and_redo_shortcuts(window):
    assert window.undo_action.shortcut() == QKeySequence("Ctrl+Z")
    assert window.redo_action.shortcuts()[0] == QKeySequence("Ctrl+Shift+Z")
    assert not window.undo_action.isEnabled() and not window.redo_action.isEnabled()


def test_a_refused_edit_changes_nothing_and_says_why(qtbot, window, folder):
    open_built(qtbot, window, folder)
    assert not window.context.push(commands.set_key_frame(window.context.project, "jab1", 5))  # outside 52-94
    assert window.context.project.motion("jab1").key_frame == 71 and not window.isWindowModified()
    assert "trim range [52, 94)" in window.statusBar().currentMessage()


def test_autosave_after_an_edit_and_recovery_on_open(qtbot, window, folder, dialogs, settings_file):
    window.autosaver.after_edit.setInterval(50)
    open_built(qtbot, window, folder)
    window.context.push(commands.set_base_foot(window.context.project, "walk1", "right"))
    side = autosave_file(folder)
    qtbot.waitUntil(side.exists, timeout=2000)
    assert json.loads(side.read_text())["motions"][16]["base_foot"] == "right"
    os.utime(folder / "project.json", (0, 0))  # the save is older than the autosave
    # as if the first window had crashed: a second one opens the project and is offered the autosave
    again = MainWindow(QSettings(str(settings_file), QSettings.Format.IniFormat))
    qtbot.addWidget(again)
    dialogs.answers = [Button.Yes]
    assert open_built(qtbot, again, folder)
    assert dialogs.questions[-1][0] == "Recover unsaved changes?" and str(side) in dialogs.questions[-1][1]
    assert again.context.project.motion("walk1").base_foot == "right" and again.isWindowModified()
    again.save()
    assert not side.exists() and load_project(folder).motion("walk1").base_foot == "right"


def test_declining_the_recovery_discards_the_autosave(qtbot, window, folder, dialogs):
    project = load_project(folder)
    project.set_base_foot("walk1", "right")
    from studio.project.autosave import write_autosave

    write_autosave(project)
    os.utime(folder / "project.json", (0, 0))
    assert open_built(qtbot, window, folder)  # the stub answers No
    assert window.context.project.motion("walk1").base_foot == "left" and not autosave_file(folder).exists()


def test_an_unreadable_project_names_the_file_and_keeps_the_open_one(qtbot, window, folder, tmp_path_factory, dialogs):
    open_built(qtbot, window, folder)
    broken = tmp_path_factory.mktemp("broken")
    (broken / "project.json").write_text('{"schema_version": 1, "motions": [}')
    assert not window.open_project(broken)
    title, text = dialogs.errors[-1]
    assert title == "Cannot open project" and str(broken / "project.json") in text and "not valid JSON" in text
    assert window.context.project.folder == folder


def test_recent_projects_and_the_window_layout_live_in_qsettings(qtbot, window, folder, settings_file):
    open_built(qtbot, window, folder)
    window.motion_dock.hide()
    geometry = window.saveGeometry()
    window.close()
    settings = QSettings(str(settings_file), QSettings.Format.IniFormat)
    assert settings.value("recent_projects") in ([str(folder)], str(folder))
    assert settings.value("window/geometry") == geometry
    again = MainWindow(settings)
    qtbot.addWidget(again)
    again.show()
    assert not again.motion_dock.isVisible()  # the dock layout came back
    again.recent.fill()
    assert [a.text() for a in again.recent_menu.actions()] == [str(folder)]
    assert "recent" not in (folder / "project.json").read_text()


def test_a_new_project_builds_once_it_has_motions(window, tmp_path, dialogs, data_dir):
    dialogs.folder = str(tmp_path / "fresh")
    (tmp_path / "fresh").mkdir()
    assert window.new_project()
    assert load_project(tmp_path / "fresh").motions == [] and window.context.built is None
    assert window.build_label.text() == "not built"
    bows = sorted((data_dir / "bandai" / "pose").glob("*.bvh"))[:2]
    window.import_files(bows)
    assert [c.id for c in window.context.project.motions] == [p.stem for p in bows]
    assert window.figure is not None and window.context.current_motion == bows[0].stem


def test_save_as_keeps_the_motion_files_reachable(qtbot, window, folder, tmp_path_factory, dialogs):
    open_built(qtbot, window, folder)
    target = tmp_path_factory.mktemp("deeper") / "a" / "b"
    target.mkdir(parents=True)
    dialogs.folder = str(target)
    assert window.save_as()
    moved = load_project(target)  # raises if a motion file is not found from there
    assert [moved.motion_path(c.id) for c in moved.motions] == [window.context.project.motion_path(c.id)
                                                                 for c in moved.motions]
    assert window.windowTitle().startswith("b[*]")


def test_the_window_keeps_its_size_through_every_tab(qtbot, window, demo_or_small):
    """At the default 1280 × 800, no tab asks for more room than the window has: switching tabs never
    grows it (the performance tab's monitors and side column used to make it 1401 wide)."""
    window.resize(1280, 800)
    window.show()
    qtbot.waitExposed(window)
    open_built(qtbot, window, demo_or_small)
    assert window.minimumSizeHint().width() <= 1280
    for index in [*range(window.tabs.count()), 0]:
        window.tabs.setCurrentIndex(index)
        qtbot.wait(50)
        assert (window.width(), window.height()) == (1280, 800), window.tabs.tabText(index)


def test_the_new_project_dialog_takes_a_new_or_empty_folder_and_says_why_not(qtbot, tmp_path):
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QDialogButtonBox

    from studio.ui.new_project_dialog import NewProjectDialog

    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    dialog = NewProjectDialog(start=tmp_path / "busy")
    qtbot.addWidget(dialog)
    dialog.show()
    ok = dialog.buttons.button(QDialogButtonBox.StandardButton.Ok)
    assert "is not empty and holds no project" in dialog.status.text() and not ok.isEnabled()
    for typed, words, enabled in (("/", "is the root of the file system", False),
                                  (str(tmp_path / "show" / "puppet"), "Makes the folder", True),
                                  (str(tmp_path), "is not empty", False)):
        dialog.line.selectAll()
        QTest.keyClicks(dialog.line, typed)
        assert words in dialog.status.text() and ok.isEnabled() == enabled, typed
    dialog.line.setText(str(tmp_path / "show" / "puppet"))
    qtbot.mouseClick(ok, Qt.MouseButton.LeftButton)
    assert dialog.result() == dialog.DialogCode.Accepted and dialog.folder == tmp_path / "show" / "puppet"
    assert not (tmp_path / "show").exists()  # the dialog only chooses; File ▸ New Project makes it


def test_new_project_makes_a_missing_folder_and_refuses_an_unwritable_one(window, tmp_path, dialogs, folder):
    assert window.open_project(folder)
    dialogs.folder = "/proc/studio-test/new"
    assert not window.new_project()
    [(title, text)] = dialogs.errors
    assert title == "Cannot create project" and text.startswith("cannot create the project in /proc/studio-test/new")
    assert window.context.project.folder == folder and not os.path.exists("/proc/studio-test")
    dialogs.folder = str(tmp_path / "shows" / "puppet")
    assert window.new_project()
    assert window.context.project.folder == tmp_path / "shows" / "puppet"
    assert load_project(tmp_path / "shows" / "puppet").motions == []
