"""The timeline shows where the key pose is (issue 9, item 6): curves of the hands, feet, head and
centre of mass (reach from the pelvis, height, speed) picked with the mouse, in m and m/s on every
motion, and a playhead whose colour, hovered or not, is no mark's."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from gui_helpers import open_context, pixel
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtTest import QTest

from studio.ui import proposal_marks, timeline as timeline_module
from studio.ui.editor_tab import EditorTab

DEMO = Path(__file__).resolve().parents[2] / "projects" / "demo"


@pytest.fixture
def tab(qtbot, tmp_path):
    shutil.copytree(DEMO, tmp_path / "demo")
    tab = EditorTab(open_context(tmp_path / "demo"))
    qtbot.addWidget(tab)
    tab.resize(1200, 700)
    tab.show()
    qtbot.waitExposed(tab)
    return tab


def _pick(qtbot, combo, text: str) -> None:
    """Choose `text` in a combo box with the keyboard, as a user tabbing to it would."""
    target = combo.findText(text)
    assert target >= 0, text
    for _ in range(combo.count()):
        if combo.currentIndex() == target:
            return
        QTest.keyClick(combo, Qt.Key.Key_Down if combo.currentIndex() < target else Qt.Key.Key_Up)
    assert combo.currentIndex() == target


def test_the_left_hands_reach_peaks_at_the_jabs_key_pose(qtbot, tab):
    timeline = tab.timeline
    tab.context.select_motion("jab_1")
    shown = [name for name, curve in timeline.curves.items() if curve.isVisible()]
    assert shown == ["left hand", "right hand", "left foot", "right foot"]
    assert "reach (m)" in timeline.plot.getAxis("left").labelString()
    frames, reach = timeline.curves["left hand"].getData()
    clip = tab.context.project.motion("jab_1")
    start, stop = clip.trim
    assert abs(frames[start + int(np.argmax(reach[start:stop]))] - clip.key_frame) <= 1
    qtbot.mouseClick(timeline.picker.buttons["left foot"], Qt.MouseButton.LeftButton)  # off
    qtbot.mouseClick(timeline.picker.buttons["head"], Qt.MouseButton.LeftButton)  # on
    shown = [name for name, curve in timeline.curves.items() if curve.isVisible()]
    assert shown == ["left hand", "right hand", "right foot", "head"]


def test_speeds_are_in_metres_per_second_on_a_fast_and_a_still_motion(qtbot, tab):
    timeline = tab.timeline
    _pick(qtbot, timeline.picker.quantity_box, "speed (m/s)")
    qtbot.mouseClick(timeline.picker.buttons["centre of mass"], Qt.MouseButton.LeftButton)
    labels = {}
    for motion_id in ("walk_normal", "bow_old"):  # 1.3 m/s, and nearly still: pyqtgraph would say mm/s
        tab.context.select_motion(motion_id)
        labels[motion_id] = timeline.plot.getAxis("left").labelString()
        speed = timeline.curves["centre of mass"].getData()[1]
        if motion_id == "walk_normal":
            start, stop = tab.context.project.motion(motion_id).trim
            assert 1.1 < np.median(speed[start:stop]) < 1.4
    assert all("(m/s)" in label and "mm/s" not in label for label in labels.values()), labels
    _pick(qtbot, timeline.picker.quantity_box, "height (m)")
    assert "(m)" in timeline.plot.getAxis("left").labelString()


def _distance(a: QColor, b: QColor) -> float:
    return float(np.linalg.norm(np.subtract(a.getRgb()[:3], b.getRgb()[:3])))


def test_the_playhead_keeps_its_own_colour_when_hovered(qtbot, tab):
    timeline = tab.timeline
    tab.context.select_motion("jab_1")
    tab.context.set_frame(40)
    marks = [timeline_module.KEY_PEN.color(), timeline_module.KEY_HOVER_PEN.color(),
             timeline_module.TRIM_PEN.color(), timeline_module.TRIM_HOVER_PEN.color(),
             timeline.poses.opts["brush"].color(), QColor(*proposal_marks.KEY_COLOUR),
             QColor(*proposal_marks.CUT_COLOUR)]
    y = sum(timeline.plot.getPlotItem().getViewBox().viewRange()[1]) / 2
    for x in (36, 38, 40):  # the mouse comes over the playhead
        QTest.mouseMove(timeline.plot.viewport(), pixel(timeline.plot, x, y))
        qtbot.wait(30)  # pyqtgraph takes at most one move per 10 ms
    qtbot.waitUntil(lambda: timeline.playhead.mouseHovering, timeout=2000)
    hovered = timeline.playhead.currentPen.color()
    assert hovered == timeline_module.PLAYHEAD_HOVER_PEN.color()  # not pyqtgraph's red
    for colour in (timeline_module.PLAYHEAD_PEN.color(), hovered):
        assert min(_distance(colour, mark) for mark in marks) > 100  # RGB distance: no mark's colour


def test_a_split_clip_opens_on_its_own_range(qtbot, tab):
    """jab_1 is frames 11–52 of a 230-frame take: the timeline shows its range with half its length
    either side, not the whole take; a whole-file clip shows the whole file."""
    context = tab.context
    context.select_motion("jab_1")
    start, stop = context.project.motion("jab_1").trim
    frames = len(context.positions("jab_1"))
    assert stop - start < frames / 3
    low, high = tab.timeline.plot.getViewBox().viewRange()[0]
    margin = 0.02 * (stop + (stop - start) // 2 - max(0, start - (stop - start) // 2)) + 1
    assert low == pytest.approx(max(0, start - (stop - start) // 2), abs=margin)
    assert high == pytest.approx(stop + (stop - start) // 2, abs=margin)
    assert timeline_module.shown_range((0, frames), frames) == (0, frames)


def test_a_spike_of_a_frame_or_two_never_sets_the_axis(data_dir):
    """CMU 01_01 starts on a T-pose: its first two frames jump into the motion at 720–1440 units/s (40–80 m/s
    at its scale) where the take never passes 75 units/s after; the axis fits the take, not the jump.
    A real peak of three frames still sets it."""
    from studio.motion import bvh

    motion = bvh.load(data_dir / "cmu" / "jump" / "01_01.bvh")
    positions = motion.global_positions()  # (F, J, 3): its fastest joint's speed at each frame
    speed = np.linalg.norm(np.gradient(positions, motion.frame_time, axis=0), axis=-1).max(axis=1)
    assert speed[:2].min() > 9 * speed[2:].max()  # the T-pose frames
    low, high = timeline_module.axis_span(speed)
    assert high == pytest.approx(speed[2:].max()) and low == pytest.approx(speed.min())
    peaked = speed.copy()
    peaked[1000:1003] = 1.5 * speed[2:].max()
    assert timeline_module.axis_span(peaked[2:])[1] == pytest.approx(1.5 * speed[2:].max())
