"""A project whose motion files moved: it opens, the missing motions are marked, the models that need
them say so and the rest build; Locate… re-points one file and finds the others in its folder, as
one undoable step; paths stay relative to the project."""
from __future__ import annotations

import json
import shutil

import pytest
from gui_helpers import choose, context_menu
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFileDialog
from window_helpers import DEMO, dialogs, open_built, settings_file, window  # noqa: F401

from studio.project import load_project
from studio.project.references import missing_motions


@pytest.fixture
def moved(tmp_path):
    """A copy of the demo whose motions/punch folder was moved out to ../elsewhere/punch."""
    if not (DEMO / "project.json").is_file():
        pytest.skip("projects/demo is not in this checkout")
    shutil.copytree(DEMO, tmp_path / "demo")
    (tmp_path / "elsewhere").mkdir()
    shutil.move(tmp_path / "demo" / "motions" / "punch", tmp_path / "elsewhere" / "punch")
    return tmp_path / "demo"


def test_a_project_with_moved_files_opens_and_locate_finds_them(qtbot, window, moved, dialogs, monkeypatch):
    window.resize(1400, 900)
    window.show()
    qtbot.waitExposed(window)
    assert open_built(qtbot, window, moved) and dialogs.errors == []
    context, project = window.context, window.context.project
    gone = missing_motions(project)
    punch = [c.id for c in project.motions if c.path.startswith("motions/punch/")]
    assert gone == punch and len(gone) == 9  # jab_1-4, straight_1-4 and the pose example guard_jab
    row = window.motion_panel.item("jab_2")
    assert row.foreground(0).color() == Qt.GlobalColor.red and row.font(0).strikeOut()
    assert "file not found" in row.toolTip(0)
    assert window.motion_panel.missing.text().startswith("9 motion file(s) not found")
    built = context.built
    assert sorted(built.skipped) == ["jab", "pose model", "straight"]
    assert built.skipped["pose model"] == ("built without 1 of its 18 example poses: file not found: "
                                           "motions/punch/dataset-1_punch_normal_001.bvh (guard_jab)")
    assert [a.name for a in built.actions] == [m.name for m in project.action_models if m.name not in built.skipped]
    assert window.build_label.text().endswith("11 action model(s); 2 not built (files not found)")
    window.tabs.setCurrentWidget(window.action_tab)
    window.action_tab.models.setCurrentRow(0)
    view = window.action_tab.view
    assert view.title.text() == "<b>jab</b>: not built" and not view.body.isVisible()
    assert view.statement.text().startswith("File not found: motions/punch/dataset-1_punch_normal_001.bvh "
                                            "(jab_1, jab_2, jab_3, jab_4). Right-click")

    chosen = moved.parent / "elsewhere" / "punch" / "dataset-1_punch_normal_002.bvh"  # straight's file
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *a, **k: (str(chosen), ""))
    tree = window.motion_panel.tree
    tree.scrollToItem(window.motion_panel.item("straight_3"))
    menu = context_menu(qtbot, tree.viewport(), tree.visualItemRect(window.motion_panel.item("straight_3")).center())
    choose(qtbot, menu, "Locate File…")
    assert missing_motions(project) == []  # the jabs' file (punch_normal_001) was found beside it
    stack = context.undo.stack
    assert len(stack) == 1 and stack.undo_text() == "Locate 9 files"
    assert {project.motion(i).path for i in punch} == {"../elsewhere/punch/dataset-1_punch_normal_001.bvh",
                                                        "../elsewhere/punch/dataset-1_punch_normal_002.bvh"}
    qtbot.waitUntil(lambda: context.built.skipped == {}, timeout=15000)
    assert len(context.built.actions) == 13 and not window.motion_panel.missing.isVisible()
    assert window.motion_panel.item("jab_2").foreground(0).color() != Qt.GlobalColor.red
    window.save_action.trigger()
    saved = json.loads((moved / "project.json").read_text())
    assert {c["path"] for c in saved["motions"] if c["id"] in punch} == {project.motion(i).path for i in punch}
    assert missing_motions(load_project(moved)) == []
    context.undo.undo()
    assert missing_motions(project) == punch
