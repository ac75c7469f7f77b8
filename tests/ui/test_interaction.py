"""Interaction at display rate (issue 9, item 8): views follow the signals of what they show, so a
trim drag and its undoable release leave the two selection fields alone; hidden tabs redraw when
shown."""
from __future__ import annotations

import shutil

import pytest
from gui_helpers import drag, pixel
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from window_helpers import DEMO, dialogs, open_built, settings_file, window  # noqa: F401

import studio.ui.selection_editor as selection_editor

LEFT = Qt.MouseButton.LeftButton


@pytest.fixture
def demo_copy(tmp_path):
    shutil.copytree(DEMO, tmp_path / "demo")
    return tmp_path / "demo"


@pytest.fixture
def fields(monkeypatch):
    """Counts every computation of a selection field (Eq. 9 over the 161x161 grid)."""
    calls = []
    real = selection_editor.field_image

    def counted(space, *args):
        calls.append(len(space))
        return real(space, *args)

    monkeypatch.setattr(selection_editor, "field_image", counted)
    return calls


def _visit(qtbot, window, widget) -> None:
    bar = window.tabs.tabBar()
    QTest.mouseClick(bar, LEFT, pos=bar.tabRect(window.tabs.indexOf(widget)).center())
    qtbot.waitUntil(widget.isVisible, timeout=2000)


def test_a_trim_drag_and_its_release_leave_the_selection_fields_alone(qtbot, window, demo_copy, fields):
    window.resize(1400, 900)
    window.show()
    qtbot.waitExposed(window)
    assert open_built(qtbot, window, demo_copy)
    assert fields == []  # both selection editors sit in hidden tabs: nothing drawn yet
    for tab in (window.selection_editor, window.performance_tab, window.editor):
        _visit(qtbot, window, tab)
    assert fields == [13, 13]  # each drew its field once, when first shown
    context, timeline = window.context, window.editor.timeline
    context.select_motion("slash_1")
    start, stop = context.project.motion("slash_1").trim
    y = sum(timeline.plot.getPlotItem().getViewBox().viewRange()[1]) / 2
    drag(qtbot, timeline.plot, (stop, y), (stop - 12, y), steps=6)
    dragged = context.project.motion("slash_1").trim
    assert dragged[0] == start and stop - 14 <= dragged[1] <= stop - 10  # one command, on release
    assert len(context.undo.stack) == 1
    qtbot.wait(context.REBUILD_DELAY_MS + 100)
    qtbot.waitUntil(lambda: not context.builder.building, timeout=20000)
    context.undo.undo()
    assert timeline.trim.getRegion() == (start, stop)  # the timeline follows trim_changed
    assert fields == [13, 13]  # neither field was recomputed: a trim is not what they show

    _visit(qtbot, window, window.selection_editor)  # now move a model: both fields follow
    editor = window.selection_editor
    x, y0 = context.project.action_models[0].position
    drag(qtbot, editor.plot, (x, y0), (x + 0.1, y0 - 0.1), steps=4)
    assert context.project.action_models[0].position != (x, y0)
    moved = len(fields)
    assert moved > 2  # the shown one at once, on every preview step of the drag
    _visit(qtbot, window, window.performance_tab)
    assert len(fields) == moved + 1  # the hidden one once, when shown

