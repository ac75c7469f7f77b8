"""The bundled demo stays clean: opening it from a checkout opens the user's own copy (the window says
so); recording and saving write there, never into projects/demo."""
from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from window_helpers import DEMO, dialogs, settings_file, show_active, window  # noqa: F401

from studio.project import load_project
from studio.project.demo_copy import COPY_NAME, SHIPPED, is_bundled_demo, user_copy
from studio.ui.main_window import user_data_folder


def _snapshot(folder):
    """Every file under ``folder`` with its size and modification time."""
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*") if p.is_file()}


@pytest.fixture
def demo():
    if not (DEMO / "project.json").is_file():
        pytest.skip("projects/demo is not in this checkout")
    return DEMO


def test_the_demo_opens_as_a_copy_and_recording_and_saving_stay_there(qtbot, window, demo, user_data):
    before = _snapshot(demo)
    show_active(qtbot, window)
    assert window.open_project(demo)
    copy = user_data_folder() / COPY_NAME
    assert copy.is_relative_to(user_data)  # the test's XDG_DATA_HOME
    project = window.context.project
    assert project.folder == copy.absolute() and (copy / "project.json").read_bytes() == (demo / "project.json").read_bytes()
    assert "(your copy of the bundled demo)" in window.windowTitle()
    assert str(copy) in window.statusBar().currentMessage()
    window.tabs.setCurrentWidget(window.performance_tab)
    tab = window.performance_tab
    qtbot.waitUntil(lambda: tab.session is not None, timeout=10000)
    QTest.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    frames = tab.frames
    qtbot.waitUntil(lambda: tab.frames > frames + 20, timeout=10000)
    QTest.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    [take] = project.performance.takes
    assert (copy / take["file"]).is_file() and window.isWindowModified()
    QTest.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    assert not window.isWindowModified()
    assert load_project(copy).performance.takes[0]["file"] == take["file"]
    assert _snapshot(demo) == before  # nothing written into the checkout
    assert window.open_project(demo) and window.context.project.performance.takes  # the same copy, reused


def test_the_copy_takes_only_what_ships_and_an_interrupted_copy_is_redone(tmp_path, demo):
    assert is_bundled_demo(demo) and is_bundled_demo(demo / "project.json") and not is_bundled_demo(tmp_path)
    copy = user_copy(tmp_path / "data")
    assert sorted(p.name for p in copy.iterdir()) == sorted(n for n in SHIPPED if (demo / n).exists())
    assert _snapshot(copy / "motions").keys() == _snapshot(demo / "motions").keys()
    (copy / "project.json").unlink()  # as if a copy had stopped half-way
    (copy / "notes.txt").write_text("mine")
    again = user_copy(tmp_path / "data")
    assert again == copy and (again / "project.json").is_file()
    assert (tmp_path / "data" / f"{COPY_NAME}.old-1" / "notes.txt").read_text() == "mine"  # kept aside
