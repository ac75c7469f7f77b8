"""Stable controls in the GUI: removing a pose example in the pose tab rebuilds in the background,
keeps each continuing component's hand DOF and sign, shows which components changed, and Save
keeps the mapping for the next opening."""
import shutil

import numpy as np
from PySide6.QtCore import Qt

from studio.model.continuity import match
from studio.project.build import build_project
from studio.project.controls_file import FILE
from studio.ui.context import ProjectContext
from studio.ui.pose_tab import PoseModelTab


def test_an_edit_keeps_the_hand_mapping_and_the_table_says_what_changed(qtbot, small_project, tmp_path):
    shutil.copytree(small_project, tmp_path, dirs_exist_ok=True)  # the same depth: relative motion paths
    context = ProjectContext()
    context.open(tmp_path)
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    tab.show()
    before = context.built
    assert [tab.table.item(j, 6).text() for j in range(6)] == [""] * 6  # first build: nothing to compare
    tab.examples.selectRow(1)  # a bow: every component continues, a fresh Eq. 4 would swap middle and ring
    qtbot.mouseClick(tab.remove_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: context.built is not before, timeout=20000)  # the background rebuild
    after = context.built.pose
    index, cos = match(before.pose.pca.components, after.pca.components)
    texts = [tab.table.item(j, 6).text() for j in range(after.k)]
    for j in range(after.k):
        if index[j] >= 0:
            dof = before.pose.assignment.dof_of(int(index[j]))
            assert after.assignment.dof_of(j) == dof and after.assignment.sign[dof] == before.pose.assignment.sign[dof]
            assert cos[j] > 0 and texts[j] in ("unchanged", f"changed · cos {cos[j]:.4f}")
        else:
            assert texts[j] == "new"
    assert sum(index >= 0) == 6 and "changed" in texts[0]
    fresh = build_project(context.project, anchors={}).pose.assignment
    assert fresh.component != after.assignment.component  # what the performer would have suffered
    context.save()
    assert (tmp_path / FILE).is_file()
    reopened = ProjectContext()
    reopened.open(tmp_path)
    assert reopened.built.pose.assignment == after.assignment
    np.testing.assert_array_equal(reopened.built.pose.pca.components, after.pca.components)
