"""The Qt-free live session: tick clock, frame meter, slider fallback, key pose, takes on disk, playback."""
from __future__ import annotations

import json

import numpy as np
import pytest

from studio.motion import bvh
from studio.runtime.controller import ActionState
from studio.runtime.controls import Controls, read_controls_jsonl
from studio.runtime.devices.replay import read_hand_stream
from studio.runtime.leap import read_recording
from studio.runtime.playback import ControlsPlayback
from studio.runtime.recorder import next_take_stem, take_motion
from studio.runtime.session import PerformanceSession
from studio.runtime.timing import FrameMeter, TickClock


class FakeClock:
    def __init__(self, now=100.0):
        self.now = now

    def __call__(self):
        return self.now


class ListDevice:
    """Hands over a real recording's frames, `per_drain` at a time."""

    def __init__(self, frames, per_drain):
        self.frames, self.per_drain = list(frames), per_drain

    def drain(self):
        out, self.frames = self.frames[: self.per_drain], self.frames[self.per_drain:]
        return out


@pytest.fixture
def session(small_built):
    controller = small_built.controller()
    return PerformanceSession(controller, small_built.hand_driver(controller))


def test_tick_clock_gives_real_elapsed_time_clamped_after_a_stall():
    clock = FakeClock()
    ticks = TickClock(clock, max_dt=0.25)
    assert ticks.tick() == 0.0
    clock.now += 0.016
    assert ticks.tick() == pytest.approx(0.016)
    clock.now += 3.0
    assert ticks.tick() == 0.25
    clock.now -= 1.0  # a clock never goes back, but a dt never goes negative either
    assert ticks.tick() == 0.0


def test_frame_meter_counts_paints_and_input_latency():
    clock = FakeClock(0.0)
    meter = FrameMeter(window=100, clock=clock)
    assert meter.fps() == 0.0 and np.isnan(meter.latency_ms())
    for i in range(61):
        clock.now = i / 60
        meter.painted([clock.now - 0.010, clock.now - 0.030] if i % 2 else [])
    assert meter.fps() == pytest.approx(60.0)
    summary = meter.summary()
    assert summary["fps_p50"] == pytest.approx(60.0)
    assert summary["inputs"] == 60
    assert summary["latency_p50_ms"] == pytest.approx(20.0)
    assert summary["latency_p95_ms"] == pytest.approx(30.0)


def test_theta_slider_moves_the_character(session):
    first = session.step(0.0).global_positions.copy()
    session.manual.set_theta(0, 1.0)
    moved = session.step(1 / 60).global_positions
    shift = np.linalg.norm(moved - first, axis=-1).max()
    assert shift > 0.05  # the first pose component moves some joint by more than 5 cm
    assert session.controls.theta[0] == 1.0
    assert len(session.take_arrivals()) == 1  # the slider move's time, carried to the paint


def test_execute_plays_the_selected_action_through_and_back_to_idle(session):
    session.manual.set_point(-0.5, 0.0)  # the jab
    session.step(0.0)
    session.manual.execute()
    states, times = [], []
    for _ in range(400):
        out = session.step(1 / 60)
        states.append(out.state)
        times.append(out.t if out.action else 0.0)
        if out.state is ActionState.IDLE and len(states) > 1:
            break
    assert states[0] is ActionState.EXECUTING and states[-1] is ActionState.IDLE
    order = [s for i, s in enumerate(states) if i == 0 or s is not states[i - 1]]
    assert order == [ActionState.EXECUTING, ActionState.PAST_NO_RETURN, ActionState.TRANSITION, ActionState.IDLE]
    assert max(times) == 1.0
    assert session.output.selected == "jab"
    assert not session.controls.execute  # the trigger held for one step only


def test_key_pose_is_the_selected_models_shaped_key_pose_while_idle(session, small_built):
    session.manual.set_point(0.5, 0.0)  # walk
    session.manual.set_phi(0, 0.8)
    session.step(0.0)
    key = session.key_pose()
    walk = small_built.action("walk")
    expected = session.controller.key_pose(walk, np.array([0.8, 0.0][: walk.n_phi]))  # where the walk would start
    np.testing.assert_allclose(key, expected.global_positions)
    assert session.key_pose() is key  # nothing changed: not recomputed
    session.manual.execute()
    session.step(1 / 60)
    assert session.key_pose() is None


def test_a_recorded_hand_stream_drives_the_character(session, data_dir):
    frames, _ = read_recording(data_dir / "hands/leapjs-playback/three-claps.json")
    session.device = ListDevice(frames, per_drain=2)  # ~108 Hz frames at a 60 Hz display
    first = session.step(0.0).global_positions.copy()
    thetas = []
    while session.device.frames:
        thetas.append(session.controls.theta.copy())
        out = session.step(1 / 60)
    assert session.hand_frames == len(frames) == 403
    assert np.ptp(np.array(thetas), axis=0).max() > 0.2  # the claps sweep a pose weight
    assert np.linalg.norm(out.global_positions - first, axis=-1).max() > 0.02


def test_a_take_saved_and_replayed(session, small_built, tmp_path):
    session.start_recording("sliders")
    session.step(0.0)
    session.manual.set_theta(1, -0.7)
    session.manual.set_point(-0.5, 0.0)
    for i in range(89):
        if i == 10:
            session.manual.execute()
        session.step(1 / 30)
    record = session.stop_recording().save(tmp_path, next_take_stem(tmp_path / "takes"), small_built.character, 30)
    assert record["file"] == "takes/take-001.bvh" and record["frames"] == 90
    assert next_take_stem(tmp_path / "takes") == "take-002"
    motion = bvh.load(tmp_path / record["file"])
    assert motion.num_frames == 90 and motion.frame_time == pytest.approx(1 / 30)
    at_60 = take_motion(tmp_path, record, 60)  # from the steps at their real times
    assert at_60.num_frames == 179 and at_60.frame_time == 1 / 60
    np.testing.assert_allclose(at_60.global_positions()[::2], motion.global_positions(), atol=1e-4)  # cm
    old = {key: value for key, value in record.items() if key != "steps"}  # a take saved before steps were
    np.testing.assert_allclose(take_motion(tmp_path, old, 60).global_positions()[::2], motion.global_positions(),
                               atol=1e-4)
    steps = read_controls_jsonl(tmp_path / record["controls"])
    assert len(steps) == 90 and sum(c.execute for _, c in steps) == 1
    assert steps[5][1].theta[1] == -0.7
    assert json.loads((tmp_path / record["controls"]).read_text().splitlines()[0])["dt"] == 0.0

    playback = ControlsPlayback(steps)
    assert playback.duration == pytest.approx(89 / 30)
    ticks, executes = 0, 0
    while (controls := playback.advance(1 / 60)) is not None:  # at twice the recorded rate
        ticks += 1
        executes += controls.execute
    assert ticks == pytest.approx(2 * 89, abs=2)  # real speed: twice as many ticks, same duration
    assert executes == 1


def test_playback_keeps_an_execute_between_two_slow_ticks():
    steps = [(0.01, Controls(np.zeros(1), np.zeros(1), execute=i == 3)) for i in range(10)]
    playback = ControlsPlayback(steps)
    seen = [playback.advance(0.05) for _ in range(3)]
    assert [c.execute for c in seen[:2]] == [True, False] and seen[2] is None


def test_a_take_driven_by_a_device_keeps_its_hand_stream(session, small_built, data_dir, tmp_path):
    frames, _ = read_recording(data_dir / "hands/leapjs-playback/wave.json")
    session.device = ListDevice(frames, per_drain=3)
    session.start_recording("replay")
    while session.device.frames:
        session.step(1 / 40)
    record = session.stop_recording().save(tmp_path, "take-001", small_built.character, 30)
    assert record["hands"] == "takes/take-001.hands.jsonl" and record["hand_frames"] == len(frames) == 111
    replayed = read_hand_stream(tmp_path / record["hands"])
    assert len(replayed) == 111
    np.testing.assert_allclose(replayed[50].right.finger_joints, frames[50].right.finger_joints)


def test_a_take_with_no_steps_is_refused(session, small_built, tmp_path):
    session.start_recording("sliders")
    with pytest.raises(ValueError, match="nothing was recorded"):
        session.stop_recording().save(tmp_path, "take-001", small_built.character, 30)
