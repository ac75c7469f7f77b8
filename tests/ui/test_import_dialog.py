"""The import dialog on a project of CMU-bodied Xia files: a CMU file of other finger joints is shown
mapped role by role with what is left out, the artist fixes a role, OK imports it as one undoable
step; a file of another body is refused with its reason."""
from __future__ import annotations

import os

import numpy as np
import pytest
from PySide6.QtWidgets import QComboBox, QDialogButtonBox
from window_helpers import dialogs, open_built, settings_file, window  # noqa: F401

from studio.project import Project, UndoStack, project_to_dict, save_project
from studio.project.importing import import_command, import_motions
from studio.ui.import_dialog import ImportDialog

XIA = ["cmu/walk/xia_neutral_01_000.bvh", "cmu/walk/xia_sexy_01_000.bvh"]
CMU = "cmu/jump/01_01.bvh"


@pytest.fixture
def xia_folder(data_dir, tmp_path):
    project = Project(folder=tmp_path)
    UndoStack().push(import_command(project, import_motions(project, [data_dir / f for f in XIA]).clips))
    save_project(project)
    return tmp_path


def _dialog(window, qtbot, paths) -> ImportDialog:
    window.import_files(paths)
    qtbot.waitUntil(lambda: len(window.findChildren(ImportDialog)) == 1)
    return window.findChildren(ImportDialog)[0]


def _row(choice: ImportDialog, role: str) -> int:
    return next(i for i in range(choice.table.rowCount()) if choice.table.item(i, 0).text() == role)


def test_a_cmu_file_is_shown_mapped_and_imported_with_a_fixed_role(window, qtbot, xia_folder, data_dir, dialogs):
    open_built(qtbot, window, xia_folder)
    window.show()
    choice = _dialog(window, qtbot, [data_dir / CMU])
    assert choice.files.item(0).text() == "✓ 01_01.bvh — mapped by joint roles"
    assert "not the character's own skeleton: missing joints: LeftHandIndex1, RightHandIndex1" in choice.summary.text()
    hand = _row(choice, "hand l")
    combo: QComboBox = choice.table.cellWidget(hand, 1)
    assert combo.currentText() == "LeftHand (found)"
    assert choice.table.item(hand, 2).text() == "LeftHand"
    assert choice.left_out.text() == (
        "Left out of the file: LFingers, RFingers.\n"  # the same-named finger joints are mapped
        "The character's joints kept at rest: LeftHandIndex1, RightHandIndex1.")
    qtbot.waitExposed(choice)
    choice.grab().save(os.environ.get("STUDIO_SCREENSHOT_DIR", str(xia_folder)) + "/import_dialog.png")
    with qtbot.waitSignal(choice.rechecked):
        combo.setCurrentText("LeftFingerBase")  # the artist's fix: the hand role on the finger base
    hand = _row(choice, "hand l")
    assert choice.table.cellWidget(hand, 1).currentText() == "LeftFingerBase"
    assert "LeftFingerBase" not in choice.left_out.text().split("\n")[0]
    ok = choice.buttons.button(QDialogButtonBox.StandardButton.Ok)
    assert ok.text() == "Import 1 motion(s)" and ok.isEnabled()
    ok.click()
    project = window.context.project
    clip = project.motions[-1]
    assert (clip.id, clip.joint_roles) == ("01_01", {"hand_l": "LeftFingerBase"})
    assert window.context.current_motion == "01_01" and window.undo_action.text() == "Undo Add motion 01_01"
    assert window.context.positions("01_01").shape == (2752, 31, 3)  # on the character's skeleton
    window.undo_action.trigger()
    assert [c.id for c in project.motions] == ["xia_neutral_01_000", "xia_sexy_01_000"]
    assert dialogs.errors == []


def test_another_body_is_refused_with_its_reason_and_cancel_changes_nothing(window, qtbot, xia_folder, data_dir):
    open_built(qtbot, window, xia_folder)
    before = project_to_dict(window.context.project)
    choice = _dialog(window, qtbot, [data_dir / "other-skeletons/test_freebvh.bvh",
                                     data_dir / "other-skeletons/cmu-3dsmax_131_03.bvh"])
    assert [choice.files.item(i).text() for i in range(2)] == ["✗ test_freebvh.bvh — refused",
                                                              "✓ cmu-3dsmax_131_03.bvh — mapped by joint roles"]
    assert "its body differs from the character's: the spine (mixamorig:Hips → mixamorig:Spine2) is 0.426" \
        in choice.summary.text()
    # readable: every file's line whole in the list, and Mixamo's 42 joints left out kept short (all in
    # the tooltip), so the roles' table keeps the height for at least 14 of its 20 roles
    qtbot.waitExposed(choice)
    assert choice.files.sizeHintForColumn(0) <= choice.files.viewport().width()
    assert "and 27 more." in choice.left_out.text() and "mixamorig:RightHandPinky3" in choice.left_out.toolTip()
    assert choice.table.viewport().height() >= 14 * choice.table.rowHeight(0)
    choice.files.setCurrentRow(1)
    assert choice.table.cellWidget(_row(choice, "neck"), 1).currentText() == "lowerneck (found)"
    assert choice.buttons.button(QDialogButtonBox.StandardButton.Ok).text() == "Import 1 motion(s)"
    choice.reject()
    assert project_to_dict(window.context.project) == before and not window.isWindowModified()


def test_joint_roles_of_an_imported_motion_are_fixed_later_and_undone(window, qtbot, xia_folder, data_dir):
    window.open_project(xia_folder)
    _dialog(window, qtbot, [data_dir / CMU]).accept()
    project = window.context.project
    assert window.context.current_motion == "01_01" and project.motion("01_01").joint_roles == {}
    hand = window.context.character.skeleton.index("LeftHand")
    before = window.context.motion("01_01").global_transforms()[1][:, hand]
    panel = window.motion_panel
    assert panel.roles_button.isEnabled()
    panel.roles_button.click()
    qtbot.waitUntil(lambda: any(d.windowTitle() == "Joint roles of 01_01" for d in window.findChildren(ImportDialog)))
    [roles] = [d for d in window.findChildren(ImportDialog) if d.windowTitle() == "Joint roles of 01_01"]
    ok = roles.buttons.button(QDialogButtonBox.StandardButton.Ok)
    assert ok.text() == "Apply"
    with qtbot.waitSignal(roles.rechecked):
        roles.table.cellWidget(_row(roles, "hand l"), 1).setCurrentText("LeftFingerBase")
    ok.click()
    assert project.motion("01_01").joint_roles == {"hand_l": "LeftFingerBase"}
    assert window.undo_action.text() == "Undo Set joint for hand_l in 01_01"
    after = window.context.motion("01_01").global_transforms()[1][:, hand]
    turn = np.degrees(np.arccos(np.clip((np.trace(np.swapaxes(before, -1, -2) @ after, axis1=-2, axis2=-1) - 1) / 2,
                                        -1, 1)))
    assert turn.mean() > 20  # the character's hand turns as the file's finger base (31° from the hand on average)
    window.undo_action.trigger()
    assert project.motion("01_01").joint_roles == {}

