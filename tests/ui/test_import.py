"""Importing motions in the window: the file dialog and drops take the same path; one undoable step;
a corrupted file shows an error naming the file, another body is refused in the import dialog, and
both leave the project as it was."""
from __future__ import annotations

from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QApplication, QDialogButtonBox, QProgressDialog
from window_helpers import dialogs, folder, open_built, settings_file, window  # noqa: F401

from studio.project import project_to_dict
from studio.ui.import_dialog import ImportDialog

KICK = "bandai/kick/dataset-1_kick_normal_001.bvh"
CMU = "cmu/jump/01_01.bvh"


def _mime(*paths) -> QMimeData:
    data = QMimeData()
    data.setUrls([QUrl.fromLocalFile(str(p)) for p in paths])
    return data


def test_a_file_from_the_dialog_is_one_undoable_step(qtbot, window, folder, dialogs, data_dir):
    open_built(qtbot, window, folder)
    project = window.context.project
    dialogs.files = [str(data_dir / KICK)]
    window.import_action.trigger()
    clip = project.motions[-1]
    assert clip.id == "dataset-1_kick_normal_001" and clip.trim == (0, 358)
    assert clip.path == "motions/dataset-1_kick_normal_001.bvh"  # copied into the project by default
    assert project.motion_path(clip.id).read_bytes() == (data_dir / KICK).read_bytes()
    assert window.context.current_motion == clip.id and window.isWindowModified()
    unused = window.motion_panel.tree.topLevelItem(window.motion_panel.tree.topLevelItemCount() - 1)
    assert unused.text(0) == "Unused · 1 motion" and unused.child(0).text(0) == clip.id
    assert window.undo_action.text() == f"Undo Add motion {clip.id}"
    window.undo_action.trigger()
    assert clip.id not in [c.id for c in project.motions] and window.context.current_motion is None
    assert dialogs.errors == []


def test_a_corrupted_file_and_a_cmu_file_are_refused_and_change_nothing(qtbot, window, folder, dialogs, data_dir,
                                                                        tmp_path):
    open_built(qtbot, window, folder)
    before = project_to_dict(window.context.project)
    lines = (data_dir / KICK).read_text().splitlines()
    bad = tmp_path / "corrupted.bvh"
    bad.write_text("\n".join(lines[:200] + ["0.0 1.0 nan?"] + lines[201:]) + "\n")
    dialogs.files = [str(bad)]
    window.import_action.trigger()
    title, text = dialogs.errors[-1]
    assert title == "Motions not imported" and str(bad) in text and "line 201" in text
    window.import_files([data_dir / CMU])  # another body: the import dialog says why, Cancel leaves all as it was
    [choice] = window.findChildren(ImportDialog)
    assert choice.files.item(0).text() == "✗ 01_01.bvh — refused"
    assert "its body differs from the character's: the spine (Hips → Spine1)" in choice.summary.text()
    assert not choice.buttons.button(QDialogButtonBox.StandardButton.Ok).isEnabled()
    choice.reject()
    assert project_to_dict(window.context.project) == before
    assert len(window.context.undo.stack) == 0 and not window.isWindowModified()
    assert window.statusBar().currentMessage() == "Imported 0 of 1 motion file(s): 1 refused"  # the corrupted one


def test_dropped_files_import_through_the_same_path_with_progress(qtbot, window, folder, dialogs, data_dir):
    open_built(qtbot, window, folder)
    files = [data_dir / KICK, data_dir / CMU, data_dir / "bandai/pose/dataset-1_bow_old_001.bvh"]
    mime = _mime(*files)  # kept alive: the events do not own it
    enter = QDragEnterEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                            Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, enter)
    assert enter.isAccepted()
    drop = QDropEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                      Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, drop)
    [choice] = window.findChildren(ImportDialog)  # the CMU file is refused there, the other two wait for OK
    assert [choice.files.item(i).text() for i in range(3)] == [
        "✓ dataset-1_kick_normal_001.bvh — the character's skeleton", "✗ 01_01.bvh — refused",
        "✓ dataset-1_bow_old_001.bvh — the character's skeleton"]
    choice.accept()
    project = window.context.project
    assert [c.id for c in project.motions[-2:]] == ["dataset-1_kick_normal_001", "dataset-1_bow_old_001"]
    assert window.context.undo.stack.undo_text() == "Import 2 motions"
    [progress] = window.findChildren(QProgressDialog)
    assert progress.maximum() == 3 and progress.labelText() == f"Reading {files[2].name} (3 of 3)"
    assert dialogs.errors == []


def test_a_text_file_is_not_taken(qtbot, window, folder, tmp_path):
    open_built(qtbot, window, folder)
    note = tmp_path / "notes.txt"
    note.write_text("not a motion")
    mime = _mime(note)
    enter = QDragEnterEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                            Qt.KeyboardModifier.NoModifier)
    enter.ignore()
    QApplication.sendEvent(window, enter)
    assert not enter.isAccepted()


def test_referencing_instead_of_copying_is_an_option_kept_in_the_settings(qtbot, window, folder, data_dir):
    open_built(qtbot, window, folder)
    assert window.copy_action.isChecked()
    window.copy_action.setChecked(False)
    window.import_files([data_dir / KICK])
    clip = window.context.project.motions[-1]
    assert clip.path.startswith("../") and clip.path.endswith("bandai/kick/dataset-1_kick_normal_001.bvh")
    assert window.context.project.motion_path(clip.id).resolve() == (data_dir / KICK).resolve()
    assert not (folder / "motions").exists()
    assert window.settings.value("import/copy_into_project", type=bool) is False
