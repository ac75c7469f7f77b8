"""The performance tab under Xvfb: sliders, the selection space, a replayed recording, takes, a
device that goes away."""
from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from gui_helpers import shown_performance_tab
from PySide6.QtCore import QPointF, Qt
from PySide6.QtWidgets import QApplication, QDialogButtonBox

from studio.motion import bvh
from studio.runtime.controller import ActionState
from studio.runtime.timing import TickClock
from studio.ui.context import ProjectContext
from studio.ui.export_dialog import ExportDialog

HANDS = "hands/leapjs-playback"


class FakeClock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture
def project_copy(small_project, tmp_path):
    """The small project copied to a folder of the same depth (its motion paths are relative)."""
    shutil.copytree(small_project, tmp_path, dirs_exist_ok=True)
    return tmp_path


@pytest.fixture
def tab(qtbot, project_copy):
    context = ProjectContext()
    context.open(project_copy)
    tab = shown_performance_tab(qtbot, context, (1100, 760))
    yield tab
    tab.devices.stop()


def manual_ticks(tab, dt=1 / 60):
    """Stop the timer; return a function that runs n ticks of exactly dt seconds."""
    tab.timer.stop()
    clock = FakeClock()
    tab.ticks = TickClock(clock)
    tab.ticks.tick()

    def run(n):
        for _ in range(n):
            clock.now += dt
            tab.tick()
        return tab.session.output

    return run


def test_a_theta_slider_moves_the_character_and_its_monitor(tab):
    run = manual_ticks(tab)
    before = run(1).global_positions.copy()
    tab.sliders.theta[0].setValue(80)  # as the user drags it: valueChanged -> θ1 = 0.8
    after = run(3).global_positions
    assert tab.session.controls.theta[0] == pytest.approx(0.8)
    assert np.linalg.norm(after - before, axis=-1).max() > 0.05  # some joint moved more than 5 cm
    np.testing.assert_allclose(tab.stage.figure.positions, after)  # and the figure shows it
    assert tab.monitors.theta.values[0] == pytest.approx(0.8)
    assert tab.stage.key_figure.visible  # idle: the red key pose is shown


def test_a_double_click_in_the_selection_space_executes_the_action(tab, qtbot):
    run = manual_ticks(tab)
    run(1)
    plot = tab.selection.plot
    jab = tab.session.controller.selection.positions[0]
    scene = plot.getPlotItem().vb.mapViewToScene(QPointF(*jab))
    pos = plot.mapFromScene(scene)
    # a real double-click: press, release, double-click, release (QTest's mouseDClick sends only the third)
    qtbot.mouseClick(plot.viewport(), Qt.MouseButton.LeftButton, pos=pos)
    qtbot.mouseDClick(plot.viewport(), Qt.MouseButton.LeftButton, pos=pos)
    qtbot.mouseRelease(plot.viewport(), Qt.MouseButton.LeftButton, pos=pos)
    states, times, key_shown = [], [], []
    for _ in range(300):
        out = run(1)
        states.append(out.state)
        times.append(out.t if out.action else 0.0)
        key_shown.append(tab.stage.key_figure.visible)
        if out.state is ActionState.IDLE:
            break
    assert tab.session.manual.s == pytest.approx(jab, abs=0.03)
    assert out.selected == "jab"
    assert states[0] is ActionState.EXECUTING and ActionState.PAST_NO_RETURN in states
    assert states[-1] is ActionState.IDLE and max(times) == 1.0
    assert key_shown[-1] and not any(key_shown[:-1])  # the red key pose only while idle


def test_the_monitors_say_which_left_finger_does_nothing_for_the_selected_model(tab, qtbot):
    run = manual_ticks(tab)
    plot = tab.selection.plot
    for index, name in enumerate(m.name for m in tab.session.controller.actions):
        point = tab.session.controller.selection.positions[index]
        pos = plot.mapFromScene(plot.getPlotItem().vb.mapViewToScene(QPointF(*point)))
        qtbot.mouseClick(plot.viewport(), Qt.MouseButton.LeftButton, pos=pos)
        run(4)  # the readouts refresh every few ticks
        assert tab.session.output.selected == name
        # three examples span two components: the ring finger drives none (METHOD §6)
        assert tab.monitors.fingers.text.startswith(f"{name}: the left ring finger does nothing"), tab.monitors.fingers.text


def test_a_replayed_recording_drives_the_character_and_the_monitors(tab, qtbot, data_dir):
    first = tab.session.output.global_positions.copy()
    tab.devices.select("Replay a recording", str(data_dir / HANDS / "three-claps.json"))
    assert tab.devices.start()
    assert not tab.sliders.isEnabled()
    qtbot.waitUntil(lambda: tab.session.hand_frames > 150, timeout=4000)  # about 1.5 s of the 3.7 s claps
    qtbot.waitUntil(lambda: tab.stage.meter.summary()["paints"] > 20, timeout=4000)  # a loaded machine paints less
    assert np.abs(tab.session.controls.theta).max() > 0.1
    assert np.abs(tab.monitors.theta.values).max() > 0.1
    assert np.linalg.norm(tab.stage.figure.positions - first, axis=-1).max() > 0.02
    assert tab.devices.status.text == "connected · hands L✓ R✓"
    summary = tab.stage.meter.summary()
    assert summary["paints"] > 20 and summary["inputs"] > 100  # device frames carried to paints
    assert 0 < summary["latency_p50_ms"] < 500
    assert "fps" in tab.monitors.rate.text
    dialog = tab.open_calibration()  # the dialog reads the same device through the tab
    dialog.start_capture()
    qtbot.waitUntil(lambda: dialog.capture.counts("neutral")["right"] > 20, timeout=2000)
    dialog.reject()
    assert tab.calibration is None and tab.session.taps == []


def test_record_stop_export_and_undo(tab, qtbot, tmp_path):
    run = manual_ticks(tab, dt=1 / 50)
    tab.sliders.theta[1].setValue(-60)
    placed = lambda: [w.geometry() for w in (tab.takes.record, tab.takes.replay, tab.takes.message)]  # noqa: E731
    still = placed()
    qtbot.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    assert tab.take_actions.recording and tab.takes.message.text() == "Recording…"
    run(75)
    qtbot.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    assert not tab.take_actions.recording
    project = tab.context.project
    [record] = project.performance.takes
    # 75 ticks of 20 ms: 1.48 s from the first pose to the last, saved at the capture rate (30 fps)
    assert record["file"] == "takes/take-001.bvh" and record["duration_s"] == pytest.approx(1.48)
    assert record["fps"] == 30 and record["frames"] == 45
    saved = bvh.load(project.path(record["file"]))
    assert saved.num_frames == 45 and saved.frame_time == pytest.approx(1 / 30, abs=1e-9)
    assert tab.takes.takes.count() == 1
    tab.takes.takes.setCurrentRow(0)
    qtbot.mouseClick(tab.takes.export, Qt.MouseButton.LeftButton)  # the export dialog opens
    dialog = tab.findChild(ExportDialog)
    assert dialog.isVisible() and dialog.fps == 30  # the project's capture rate by default
    exported = tmp_path / "exported.bvh"
    dialog.file.setText(str(exported))
    dialog.rate.setValue(60)
    qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok), Qt.MouseButton.LeftButton)
    motion = bvh.load(exported)
    assert motion.frame_time == pytest.approx(1 / 60, abs=1e-9) and motion.num_frames == 90  # 1.48 s at 60 fps
    assert motion.skeleton.names == tab.context.built.character.skeleton.names
    assert "90 frames at 60 fps" in tab.takes.message.text()
    QApplication.processEvents()
    assert placed() == still  # whatever the message says, on one line or three, nothing moves
    assert tab.takes.message.toolTip() == tab.takes.message.text()
    tab.take_actions.replay(0)
    out = run(5)
    assert tab.session.playback is not None and tab.session.controls.theta[1] == pytest.approx(-0.6)
    tab.context.undo.undo()
    assert project.performance.takes == [] and tab.takes.takes.count() == 0


def _jsonl_with_malformed_lines(data_dir, path):
    frames = json.loads((data_dir / HANDS / "wave.json").read_text())["frames"]
    lines = [json.dumps(f) for f in frames]
    for i, bad in zip((10, 40, 70), ("{not json", "[]", '{"foo": 1}')):
        lines.insert(i, bad)
    path.write_text("\n".join(lines) + "\n")
    return len(frames)


def test_a_device_that_goes_away_holds_the_pose_and_says_so(tab, qtbot, data_dir, tmp_path):
    stream = tmp_path / "wave-with-garbage.jsonl"
    frames = _jsonl_with_malformed_lines(data_dir, stream)
    tab.devices.select("Replay a recording", str(stream))
    assert tab.devices.start()
    device = tab.devices.device
    qtbot.waitUntil(lambda: device.status == "disconnected", timeout=3000)  # the 0.95 s wave ended
    qtbot.waitUntil(lambda: tab.devices.status.text.startswith("disconnected"), timeout=1000)
    # the status can read "disconnected" a tick before the session has drained the last frames
    qtbot.waitUntil(lambda: tab.session.hand_frames == frames, timeout=1000)
    qtbot.waitUntil(lambda: tab.devices.counts.text == f"{frames} frames · 3 malformed · 0 dropped", timeout=1000)
    held = tab.stage.figure.positions.copy()
    qtbot.wait(200)
    np.testing.assert_allclose(tab.stage.figure.positions, held)  # the pose holds at the last input
    assert tab.session.output.state is ActionState.IDLE


def test_space_executes_a_walk_that_moves_the_character_and_reset_brings_it_back(tab, qtbot):
    run = manual_ticks(tab, dt=1 / 30)
    tab.selection.clicked.emit(0.5, 0.0)  # the walk, as a click in the selection space
    run(1)
    with qtbot.waitActive(tab):
        tab.activateWindow()
    tab.stage.view.widget.setFocus()
    qtbot.keyClick(tab.stage.view, Qt.Key.Key_Space)
    assert tab.session.manual.pending_execute
    states = []
    for _ in range(200):
        out = run(1)
        states.append(out.state)
        if out.state is ActionState.IDLE:
            break
    assert out.selected == "walk" and states[0] is ActionState.EXECUTING and out.state is ActionState.IDLE
    assert np.linalg.norm(out.position[[0, 2]]) > 0.3  # one stride moved the character
    tab.sliders.theta[2].setValue(40)
    tab.context.rebuild()  # an edit elsewhere rebuilds the models: a new session, same place and inputs
    rebuilt = run(1)
    np.testing.assert_allclose(rebuilt.position, out.position)
    assert rebuilt.yaw == out.yaw and tab.session.controls.theta[2] == pytest.approx(0.4)
    assert tab.sliders.theta[2].value() == 40
    qtbot.mouseClick(tab.takes.reset, Qt.MouseButton.LeftButton)
    out = run(1)
    assert np.allclose(out.position, 0.0) and out.yaw == 0.0


def test_a_real_websocket_stream_drives_the_tab_and_it_survives_the_server_going_away(tab, qtbot, data_dir):
    pytest.importorskip("websockets")
    from leap_server import LeapServer

    document = json.loads((data_dir / HANDS / "three-claps.json").read_text())
    messages = [json.dumps(frame) for frame in document["frames"]]
    server = LeapServer(messages, interval=0.009)  # the recording's ~110 Hz
    first = tab.stage.figure.positions.copy()
    tab.devices.select("Ultraleap (WebSocket)", f"ws://127.0.0.1:{server.port}/v6.json")
    assert tab.devices.start()
    selected = []
    for _ in range(60):  # about 3 s of the 3.7 s stream
        qtbot.wait(50)
        selected.append(tab.session.output.selected)
    assert tab.session.hand_frames > 200
    assert np.linalg.norm(tab.stage.figure.positions - first, axis=-1).max() > 0.02  # the character moved
    assert len(set(selected)) >= 2  # the left hand's x/y moved the selection between models
    assert tab.devices.status.text.startswith("connected")

    port = server.port
    server.kill()
    qtbot.waitUntil(lambda: tab.devices.status.text.startswith("disconnected"), timeout=3000)
    held = tab.stage.figure.positions.copy()
    qtbot.wait(200)
    np.testing.assert_allclose(tab.stage.figure.positions, held)  # the pose holds, no exception
    frames = tab.session.hand_frames

    again = LeapServer(messages[:100], interval=0.009, port=port)
    qtbot.waitUntil(lambda: tab.session.hand_frames > frames + 50, timeout=8000)  # it reconnected by itself
    assert tab.devices.status.text.startswith("connected")
    again.kill()


def _wheel(widget, notches):
    """A real wheel turn over the widget's centre (120 = one notch, positive away from the user)."""
    from PySide6.QtCore import QPoint
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication

    centre = QPointF(widget.width() / 2, widget.height() / 2)
    event = QWheelEvent(centre, widget.mapToGlobal(centre), QPoint(), QPoint(0, round(120 * notches)),
                        Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(widget, event)


def test_the_t_slider_pushes_holds_and_undoes_an_action_and_the_wheel_pushes_it_too(tab, qtbot):
    run = manual_ticks(tab)
    tab.selection.clicked.emit(-0.5, 0.0)  # the jab (no return at 0.6)
    run(1)
    tab.sliders.t.setValue(30)  # as the user drags it to 0.3
    out = run(60)
    assert out.action == "jab" and out.state is ActionState.EXECUTING and out.t == pytest.approx(0.3)  # held there
    tab.sliders.t.setValue(0)  # pulled back before the time of no return: undone
    states = [run(1).state for _ in range(60)]
    assert ActionState.PAST_NO_RETURN not in states and states[-1] is ActionState.IDLE
    assert tab.session.output.action is None
    view = tab.selection.plot.getPlotItem().vb.viewRange()
    for _ in range(14):  # 14 notches of 0.05 over the selection space: t = 0.7, past the time of no return
        _wheel(tab.selection.plot.viewport(), 1)
    assert tab.session.manual.t == pytest.approx(0.7) and tab.sliders.t.value() == 70
    assert tab.selection.plot.getPlotItem().vb.viewRange() == view  # the wheel does not zoom the space
    states = [run(1).state for _ in range(60)]
    assert ActionState.PAST_NO_RETURN in states
    tab.sliders.t.setValue(0)  # too late to undo: it plays out
    times = [run(1).t for _ in range(60)]
    assert max(times) == 1.0 and tab.session.output.state is not ActionState.EXECUTING


def _record_action(tab, qtbot, at, ticks, seed):
    """Click the action at `at` in the selection space, record `ticks` display-like ticks (8-40 ms)
    executing it at the 20th; returns the recorder, the take's record, its motion read back and
    the clock's last time."""
    tab.timer.stop()
    clock = FakeClock()
    tab.ticks = TickClock(clock)
    tab.ticks.tick()
    rng = np.random.default_rng(seed)
    tab.selection.clicked.emit(*at)
    tab.tick()
    qtbot.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    recorder = tab.session.recorder
    for i in range(ticks):
        clock.now += rng.uniform(0.008, 0.040)
        if i == 20:
            tab.execute()
        tab.tick()
    qtbot.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    [record] = tab.context.project.performance.takes
    return recorder, record, bvh.load(tab.context.project.path(record["file"])), clock.now


def test_a_recorded_walk_lasts_as_long_as_it_was_performed_and_keeps_its_feet(tab, qtbot):
    from studio.runtime.take_quality import measure

    recorder, record, motion, now = _record_action(tab, qtbot, (0.5, 0.0), 150, 4)  # the walk, about 3.6 s
    built = tab.context.built
    figures = measure(recorder.take, motion, built.character, built.features, "left")
    assert recorder.take.report()["actions"]["walk"]["completed"] == 1
    assert motion.frame_time == pytest.approx(1 / 30, abs=1e-9) and figures["duration_error_frames"] <= 1.0
    assert record["duration_s"] == pytest.approx(now - 1000.0 - recorder.take.steps[0][0], abs=1e-4)
    assert figures["fastest_joint_m_s"] <= 1.2 * built.action("walk").top_speed
    assert figures["slide_cm"] <= 1.0 and figures["ik_miss_mm"] <= 1.0


def _in_view(view, points) -> np.ndarray:
    """Normalised device coordinates (N, 2) of points (N, 3; metres, y up) through the view's camera."""
    from PySide6.QtGui import QVector4D

    from studio.ui.viewport import to_gl

    w, h = view.width(), view.height()
    matrix = view.projectionMatrix((0, 0, w, h), (0, 0, w, h)) * view.viewMatrix()
    out = []
    for x, y, z in to_gl(points):
        clip = matrix.map(QVector4D(float(x), float(y), float(z), 1.0))
        out.append((clip.x() / clip.w(), clip.y() / clip.w()))
    return np.array(out)


def test_the_view_frames_the_character_and_its_key_pose_both(tab, qtbot):
    """The walk's key pose stands a stride away from the character: framing (F, a reset, the first
    pose) puts both bodies inside the view, centred between their pelvises, seen side-on (the ghost
    beside the character, not over it)."""
    run = manual_ticks(tab)
    run(1)
    plot = tab.selection.plot
    walk = tab.session.controller.selection.positions[[a.name for a in tab.session.controller.actions].index("walk")]
    qtbot.mouseClick(plot.viewport(), Qt.MouseButton.LeftButton,
                     pos=plot.mapFromScene(plot.getPlotItem().vb.mapViewToScene(QPointF(*walk))))
    run(3)
    stage = tab.stage
    assert tab.session.output.selected == "walk" and stage.key_figure.visible
    tab.frame_character()
    for figure in (stage.figure, stage.key_figure):
        corners = _in_view(stage.view, figure.shape.outline(figure.positions))
        assert np.abs(corners).max() < 1.0  # inside the view, not cut off at its edge
    pelvises = [f.positions[tab._pelvis] for f in (stage.figure, stage.key_figure)]
    assert np.linalg.norm(pelvises[1] - pelvises[0]) > 0.3  # the ghost stands apart
    across = _in_view(stage.view, np.array(pelvises))[:, 0]
    width = np.ptp(_in_view(stage.view, stage.figure.shape.outline(stage.figure.positions))[:, 0])
    assert abs(across[1] - across[0]) > 0.8 * width  # beside: a body's width apart on the screen at least
    centre = stage.view.opts["center"]
    from studio.ui.viewport import to_gl
    np.testing.assert_allclose([centre.x(), centre.y()], to_gl(np.mean(pelvises, axis=0))[:2], atol=1e-6)


def test_a_jump_recorded_on_the_cmu_skeleton_is_timed_continuous_and_planted(qtbot, data_dir, tmp_path):
    """The Performance tab on capture the demo does not use (tests/cmu_project.py): a jump recorded
    at display-like ticks lasts as long as it was performed, no joint (the root included) outruns
    the examples' fastest by more than 1.2x, its planted feet stay put and let go no more often
    than an example lifts its feet."""
    from cmu_project import write_cmu_project

    from studio.runtime.take_quality import lifts, measure

    context = ProjectContext()
    context.open(write_cmu_project(data_dir, tmp_path / "cmu"))
    tab = shown_performance_tab(qtbot, context, (1100, 760))
    try:
        recorder, _, motion, _ = _record_action(tab, qtbot, (-0.5, 0.0), 200, 5)  # the jump, about 4.8 s
        built = context.built
        figures = measure(recorder.take, motion, built.character, built.features)
        assert recorder.take.report()["actions"]["jump"]["completed"] == 1
        assert motion.frame_time == pytest.approx(1 / 120, abs=1e-6) and figures["duration_error_frames"] <= 1.0
        assert figures["fastest_joint_m_s"] <= 1.2 * built.action("jump").top_speed, figures
        assert figures["slide_cm"] <= 1.0 and figures["ik_miss_mm"] <= 1.0, figures
        assert figures["pin_releases"] <= max(lifts(e.contacts) for e in built.action("jump").examples), figures
    finally:
        tab.devices.stop()
