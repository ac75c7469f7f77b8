"""Browsing never edits: on a copy of the demo, a seeded random walk with the mouse and keyboard
selects every motion, visits every tab and action model, plays, scrubs and hovers the timeline;
after it, nothing is on the undo stack, the window is unmodified and Save writes the same bytes.
(Any write outside a command also fails the test at once: tests turn `UnrecordedEdit` into an error.)"""
from __future__ import annotations

import random
import shutil

import pytest
from gui_helpers import drag, pixel
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from window_helpers import DEMO, dialogs, open_built, settings_file, show_active, window  # noqa: F401

LEFT = Qt.MouseButton.LeftButton


@pytest.fixture
def demo_copy(tmp_path):
    if not (DEMO / "project.json").is_file():
        pytest.skip("projects/demo is not in this checkout")
    shutil.copytree(DEMO, tmp_path / "demo")
    return tmp_path / "demo"


def _click_row(tree, item) -> None:
    tree.scrollToItem(item)
    QTest.mouseClick(tree.viewport(), LEFT, pos=tree.visualItemRect(item).center())


def _visit_tab(window, index: int) -> None:
    bar = window.tabs.tabBar()
    QTest.mouseClick(bar, LEFT, pos=bar.tabRect(index).center())


def _hover(plot, xs, y) -> None:
    """Move the mouse, no button held, across data x positions (over the marks: their hover pens)."""
    for x in xs:
        QTest.mouseMove(plot.viewport(), pixel(plot, x, y))


@pytest.mark.parametrize("seed", [9])
def test_browsing_the_demo_writes_nothing(qtbot, window, demo_copy, seed):
    original = (demo_copy / "project.json").read_bytes()
    show_active(qtbot, window)
    assert open_built(qtbot, window, demo_copy)
    context, stack = window.context, window.context.undo.stack
    tree, timeline = window.motion_panel.tree, window.editor.timeline
    rng = random.Random(seed)
    motions = [clip.id for clip in context.project.motions]
    rng.shuffle(motions)
    tabs = list(range(window.tabs.count()))
    for n, motion_id in enumerate(motions):
        _click_row(tree, window.motion_panel.item(motion_id))
        assert context.current_motion == motion_id
        if n % 7 == 3:  # the arrow keys walk the list too
            QTest.keyClick(tree, Qt.Key.Key_Down)
        if n % 5 == 0:
            _visit_tab(window, rng.choice(tabs))
        if window.tabs.currentIndex() != 0 or n % 4 != 1:
            continue
        # on the timeline: hover the marks, click and drag the playhead, play a little
        plot, clip = timeline.plot, context.project.motion(context.current_motion)
        y = sum(plot.getViewBox().viewRange()[1]) / 2
        frames = len(context.positions(clip.id))
        _hover(plot, [clip.trim[0], clip.trim[1], clip.key_frame or 0, frames / 2], y)
        frame = rng.randrange(frames)
        QTest.mouseClick(plot.viewport(), LEFT, pos=pixel(plot, frame, y))
        assert abs(context.frame - frame) <= 1
        drag(qtbot, plot, (context.frame, y), (rng.randrange(frames), y), steps=4)
        QTest.mouseClick(timeline.play_button, LEFT)
        qtbot.waitUntil(lambda: context.frame != frame, timeout=3000)
        QTest.mouseClick(timeline.play_button, LEFT)
    action_list = window.action_tab.models
    _visit_tab(window, window.tabs.indexOf(window.action_tab))
    for row in rng.sample(range(action_list.count()), action_list.count()):
        item = action_list.item(row)
        QTest.mouseClick(action_list.viewport(), LEFT, pos=action_list.visualItemRect(item).center())
        assert window.action_tab.view.model_name == item.text()
    for index in tabs:
        _visit_tab(window, index)
        qtbot.wait(30)
    window.tabs.setCurrentIndex(0)
    qtbot.wait(context.REBUILD_DELAY_MS + 100)  # a rebuild, had anything asked for one
    assert len(stack) == 0 and not window.isWindowModified()
    QTest.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    assert "Saved" in window.statusBar().currentMessage()
    assert (demo_copy / "project.json").read_bytes() == original
    assert sorted(p.name for p in demo_copy.iterdir()) == sorted(p.name for p in DEMO.iterdir())  # no takes


def test_a_write_outside_a_command_is_caught(qtbot, window, demo_copy):
    """The rule's guard itself: a mutator called directly (as a preview once did) warns, and the
    tests' filter makes that warning an error."""
    from studio.project.errors import UnrecordedEdit

    open_built(qtbot, window, demo_copy)
    with pytest.warns(UnrecordedEdit, match="outside a command"):
        window.context.project.set_trim("raise_1", 26, 51)
