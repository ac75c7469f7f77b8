"""The motion panel and timeline: mark drags previewed live and pushed once, undo/redo of each mark,
the base foot, the body orientation and its arrow, pose examples, playback and scrubbing."""
from __future__ import annotations

import numpy as np
import pytest
from gui_helpers import drag
from PySide6.QtCore import QElapsedTimer
from PySide6.QtWidgets import QHBoxLayout, QWidget
from window_helpers import folder  # noqa: F401

from studio.project import commands
from studio.ui.context import ProjectContext
from studio.ui.editor_tab import EditorTab
from studio.ui.motion_panel import MotionPanel
from studio.ui.viewport import to_gl


class Editor(QWidget):
    """The motion panel beside the editor tab on one context: the main window's motion editing
    without its other tabs (faster to build)."""

    def __init__(self, context: ProjectContext):
        super().__init__()
        self.context = context
        self.motion_panel = MotionPanel(context)
        self.editor = EditorTab(context)
        self.viewport = self.editor.view
        layout = QHBoxLayout(self)
        layout.addWidget(self.motion_panel)
        layout.addWidget(self.editor, 1)
        self.resize(1100, 700)

    @property
    def figure(self):
        return self.editor.figure

    def undo(self):
        self.context.undo.undo()

    def redo(self):
        self.context.undo.redo()


@pytest.fixture
def jab(qtbot, folder):
    """The editor on the small project with jab1 (trim 52-94, key 71) selected, playhead at 60."""
    context = ProjectContext()
    context.open(folder)
    editor = Editor(context)
    qtbot.addWidget(editor)
    editor.show()
    qtbot.waitExposed(editor)
    context.select_motion("jab1")
    context.set_frame(60)
    return editor


def _mid_y(timeline) -> float:
    return float(np.mean(timeline.plot.getViewBox().viewRange()[1]))


def test_dragging_the_key_pose_mark_previews_then_pushes_one_step(qtbot, jab):
    timeline, project, undo = jab.editor.timeline, jab.context.project, jab.context.undo.stack
    seen, shown = [], []
    project.key_frame_changed.connect(lambda motion, frame: seen.append(frame))

    def during():
        shown.append((timeline.key.value(), jab.context.frame))
        np.testing.assert_allclose(jab.figure.positions, jab.context.positions("jab1")[jab.context.frame])

    drag(qtbot, timeline.plot, (71, _mid_y(timeline)), (80, _mid_y(timeline)), during=during)
    landed = project.motion("jab1").key_frame
    assert abs(landed - 80) <= 1  # the mouse moves in pixels, about a third of a frame each
    moved = [(key, frame) for key, frame in shown if key != 71]  # pyqtgraph starts a drag after a few pixels
    assert len(set(moved)) > 2 and all(key == frame == int(key) for key, frame in moved)  # whole frames, the
    assert seen == [landed]  # viewport at the dragged pose; the document changed once, on release
    assert len(undo) == 1 and undo.undo_text() == "Set key frame of jab1"
    assert timeline.key.value() == landed and not jab.context.undo.is_clean()
    jab.undo()
    assert project.motion("jab1").key_frame == 71 and timeline.key.value() == 71
    jab.redo()
    assert project.motion("jab1").key_frame == landed


def test_the_key_pose_mark_stays_inside_the_trim(qtbot, jab):
    timeline, project = jab.editor.timeline, jab.context.project
    drag(qtbot, timeline.plot, (71, _mid_y(timeline)), (120, _mid_y(timeline)))  # past the trim's end (94)
    assert project.motion("jab1").key_frame == 93 and len(jab.context.undo.stack) == 1


def test_dragging_the_trim_keeps_the_key_pose_inside(qtbot, jab):
    timeline, project = jab.editor.timeline, jab.context.project
    origins = []
    drag(qtbot, timeline.plot, (52, _mid_y(timeline)), (30, _mid_y(timeline)),  # the start edge
         during=lambda: origins.append(tuple(jab.viewport.frame_marker.pos[2])))
    start, stop = project.motion("jab1").trim
    assert abs(start - 30) <= 1 and stop == 94 and len(jab.context.undo.stack) == 1
    assert len(set(origins)) > 1  # the local frame, placed at the trim start, followed the drag
    drag(qtbot, timeline.plot, (start, _mid_y(timeline)), (85, _mid_y(timeline)))  # past the key pose (71)
    assert project.motion("jab1").trim == (71, 94)
    assert len(jab.context.undo.stack) == 1  # the same mark dragged again: one step
    jab.undo()
    assert project.motion("jab1").trim == (52, 94)


def test_base_foot_toggle(jab):
    panel, project = jab.motion_panel, jab.context.project
    assert panel.right.isChecked()  # the jabs stand on the right foot
    panel.left.click()
    assert project.motion("jab1").base_foot == "left"
    jab.undo()
    assert project.motion("jab1").base_foot == "right" and panel.right.isChecked()


def _arrow_yaw(view) -> float:
    """Facing yaw (radians) of the frame marker drawn on the ground."""
    points = view.frame_marker.pos  # GL axes: (x, -z, y)
    forward = points[3] - points[2]
    return float(np.arctan2(forward[0], -forward[1]))


def test_a_manual_orientation_turns_the_arrow_and_undoes_in_one_step(jab):
    box, project, view = jab.motion_panel.orientation, jab.context.project, jab.viewport
    jab.context.select_motion("walk1")  # automatic orientation
    assert box.auto.isChecked() and not box.dial.isEnabled()
    auto_yaw = _arrow_yaw(view)
    assert np.degrees(auto_yaw) == pytest.approx(box.angle.value(), abs=0.5)
    box.auto.click()
    assert project.motion("walk1").orientation == box.angle.value() and box.dial.isEnabled()
    manual = project.motion("walk1").orientation
    box.dial.setSliderDown(True)
    for value in (30, 60, 90):
        box.dial.setValue(value)
        assert np.degrees(_arrow_yaw(view)) == pytest.approx(value) and box.angle.value() == value  # previewed
        assert project.motion("walk1").orientation == manual  # not written while dragging
    box.dial.setSliderDown(False)  # release
    assert project.motion("walk1").orientation == 90
    stack = jab.context.undo.stack
    assert len(stack) == 1 and stack.undo_text() == "Set orientation of walk1"  # merged with the toggle
    jab.undo()
    assert project.motion("walk1").orientation == "auto" and box.auto.isChecked()
    assert _arrow_yaw(view) == pytest.approx(auto_yaw)


def test_the_arrow_starts_at_the_base_foot(jab):
    character, positions = jab.context.character, jab.context.positions("jab1")
    ankle = positions[52, character.roles["ankle_r"]]
    origin = jab.viewport.frame_marker.pos[2]
    np.testing.assert_allclose(origin, to_gl([ankle[0], 0.0, ankle[2]]), atol=1e-9)


def test_add_the_current_frame_as_a_pose_example(jab):
    panel, project = jab.motion_panel, jab.context.project
    count = len(project.pose_model.examples)
    assert panel.add_pose_button.isEnabled()
    panel.add_pose_button.click()
    assert project.pose_model.examples[-1].motion == "jab1" and project.pose_model.examples[-1].frame == 60
    assert not panel.add_pose_button.isEnabled()  # already an example
    assert [panel.tree.topLevelItem(0).child(i).text(0) for i in range(13)][-1] == "jab1"
    jab.context.set_frame(30)  # outside the trim
    assert not panel.add_pose_button.isEnabled()
    jab.undo()
    assert len(project.pose_model.examples) == count


def test_playback_follows_the_trim_and_the_viewport_follows_the_frame(qtbot, jab):
    timeline, context = jab.editor.timeline, jab.context
    clock = QElapsedTimer()
    clock.start()
    timeline.play_button.click()
    assert timeline.playing
    qtbot.waitUntil(lambda: context.frame >= 63, timeout=3000)  # 30 fps from 60
    timeline.play_button.click()
    frames = clock.elapsed() / 1000 * 30
    assert not timeline.playing and 63 <= context.frame <= 60 + frames + 1
    positions = context.positions("jab1")[context.frame]
    np.testing.assert_allclose(jab.figure.positions, positions)
    pelvis = to_gl(positions[context.character.roles["pelvis"]])
    centre = jab.viewport.opts["center"]
    assert (centre.x(), centre.y()) == pytest.approx((pelvis[0], pelvis[1]))


def test_scrubbing_moves_the_playhead(jab):
    timeline, context = jab.editor.timeline, jab.context
    timeline.playhead.setValue(33.6)
    assert context.frame == 34 and timeline.frame_box.value() == 34
    np.testing.assert_allclose(jab.figure.positions, context.positions("jab1")[34])
    timeline.frame_box.setValue(90)
    assert context.frame == 90 and timeline.playhead.value() == 90


def test_an_unreadable_motion_file_is_named_and_nothing_breaks(jab, tmp_path):
    messages = []
    jab.context.message.connect(messages.append)
    bad = tmp_path / "cut.bvh"
    bad.write_text(jab.context.project.motion_path("walk0").read_text()[:3000])  # cut inside the header
    jab.context.push(commands.set_motion_path(jab.context.project, "walk0", bad.name))
    jab.context.select_motion("walk0")
    assert not jab.editor.timeline.plot.isEnabled() and not jab.figure.visible
    assert messages and messages[-1].startswith(f"{bad}, line ")
    jab.context.select_motion("jab1")  # the others still show
    assert jab.editor.timeline.plot.isEnabled() and jab.figure.visible


def test_group_titles_count_what_each_group_holds(qtbot, jab):
    """The pose model's title counts its poses (a motion may hold two), an action model's its examples;
    the frames and key columns fit five digits and their labels, whatever rows are scrolled into view."""
    tree, context = jab.motion_panel.tree, jab.context
    project = context.project
    titles = lambda: [g.text(0) for g in tree.groups()]  # noqa: E731
    assert titles()[:2] == ["Pose model · 12 poses", "Action: jab · 3 examples"]
    assert titles()[-1] == "Unused · 0 motions" and all(g.isFirstColumnSpanned() for g in tree.groups())
    context.push(commands.add_pose_example(project, "pose0", 40, len(project.pose_model.examples)))
    assert titles()[0] == "Pose model · 13 poses" and tree.groups()[0].childCount() == 12  # pose0 holds two
    jab.undo()
    assert titles()[0] == "Pose model · 12 poses"
    metrics = tree.fontMetrics()
    for column, label in ((1, "frames"), (2, "key")):
        assert tree.columnWidth(column) > max(metrics.horizontalAdvance("00000"), metrics.horizontalAdvance(label))
