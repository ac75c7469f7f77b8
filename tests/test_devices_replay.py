"""Replay of real Leap recordings and of studio hand streams, with real and injected clocks."""
import json
import time

import numpy as np
import pytest

from studio.runtime.devices.replay import (
    HandStreamError,
    ReplayDevice,
    ReplaySchedule,
    load_stream,
    read_hand_stream,
    write_hand_stream,
)
from studio.runtime.hands import HandFrame, HandState
from studio.runtime.leap import read_recording
from studio.runtime.pipeline import InputPipeline

from polling import wait_for


@pytest.fixture(scope="module")
def leap_dir(data_dir):
    return data_dir / "hands" / "leapjs-playback"


@pytest.fixture(scope="module")
def grab(leap_dir):
    return read_recording(leap_dir / "grab.json")[0]


@pytest.fixture(scope="module")
def claps(leap_dir):
    return read_recording(leap_dir / "three-claps.json")[0]


class FakeClock:
    def __init__(self, now):
        self.now = now

    def __call__(self):
        return self.now


def same_frames(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.timestamp == y.timestamp
        for side in ("left", "right"):
            hx, hy = x.hand(side), y.hand(side)
            assert (hx is None) == (hy is None)
            if hx is not None:
                np.testing.assert_array_equal(hx.palm_position, hy.palm_position)
                assert hx.confidence == hy.confidence
                for field in ("finger_joints", "finger_bends"):
                    fx, fy = getattr(hx, field), getattr(hy, field)
                    assert (fx is None) == (fy is None)
                    if fx is not None:
                        np.testing.assert_array_equal(fx, fy)


def test_hand_stream_round_trips_a_real_recording_exactly(claps, tmp_path):
    glove = HandState([1.5, 2, 3], 0.5, finger_bends=[-1, 0, 0.25, 1, 0.5])
    bends = HandFrame(claps[-1].timestamp + 0.01, right=glove)
    frames = claps + [bends]
    path = tmp_path / "take.jsonl"
    assert write_hand_stream(path, frames) == 404
    lines = path.read_text().splitlines()
    assert json.loads(lines[0]) == {"format": "studio.hands", "version": 1} and len(lines) == 405
    same_frames(read_hand_stream(path), frames)
    loaded, stats = load_stream(path)
    same_frames(loaded, frames)
    assert stats.frames == 404


def test_bad_hand_streams_name_the_line(claps, tmp_path):
    path = tmp_path / "take.jsonl"
    write_hand_stream(path, claps[:3])
    lines = path.read_text().splitlines()
    cases = {
        3: '{"t": 1.0, "left": {"palm": [1, 2]}}',  # palm of 2 values
        4: '{"t": 1.0, "right": {"palm": [1, 2, 3], "joints": [[0, 0, 0]]}}',
        2: '{"t": 1.0, "left": null, "right": null, "extra": 1}',
    }
    for number, bad in cases.items():
        broken = lines.copy()
        broken[number - 1] = bad
        path.write_text("\n".join(broken) + "\n")
        with pytest.raises(HandStreamError, match=rf"take.jsonl:{number}: "):
            read_hand_stream(path)
    backwards = lines[:1] + [lines[2], lines[1]]
    path.write_text("\n".join(backwards) + "\n")
    with pytest.raises(HandStreamError, match="take.jsonl:3: t goes back"):
        read_hand_stream(path)
    path.write_text('{"format": "other"}\n')
    with pytest.raises(HandStreamError, match="take.jsonl:1: not a studio hand stream"):
        read_hand_stream(path)


def test_load_stream_reads_leap_recordings_too(leap_dir, grab):
    frames, stats = load_stream(leap_dir / "grab.json")
    assert len(frames) == 374 == stats.frames
    same_frames(frames, grab)


def test_schedule_keeps_the_recorded_spacing_scaled_and_loops(grab):
    times = np.array([f.timestamp for f in grab])
    schedule = ReplaySchedule(times, speed=2.0, loop=True)
    offsets = (times - times[0]) / 2
    half = schedule.due(offsets[-1] / 2)
    assert [i for i, _ in half] == list(range(int((offsets <= offsets[-1] / 2).sum())))
    rest = schedule.due(offsets[-1])
    assert [i for i, _ in half + rest] == list(range(374))
    np.testing.assert_array_equal([d for _, d in half + rest], offsets)
    period = offsets[-1] + np.median(np.diff(offsets))
    assert schedule.next_time() == period and not schedule.finished
    second = schedule.due(period + offsets[10])
    assert [i for i, _ in second] == list(range(11))
    np.testing.assert_allclose([d for _, d in second], period + offsets[:11], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="speed"):
        ReplaySchedule(times, speed=0)
    with pytest.raises(ValueError, match="decrease"):
        ReplaySchedule(times[::-1])


def test_replay_on_an_injected_clock_is_exact_and_repeatable(grab):
    def play():
        clock = FakeClock(100.0)
        device = ReplayDevice(grab, speed=1.0, loop=True, clock=clock)
        device.start()
        got = []
        for now in (100.0, 100.5, 101.7, 103.3, 104.0):  # past the end: the loop goes on
            clock.now = now
            expected = sum(1 for n in range(2 * 374) if 100 + due_time(n) <= now)
            assert wait_for(lambda: device.frames == expected)
            got += device.drain()
        time.sleep(0.06)  # more than the device's longest wait: nothing else comes
        assert device.drain() == [] and device.status == "connected"
        device.stop()
        return got

    times = np.array([f.timestamp for f in grab])
    offsets = times - times[0]
    period = offsets[-1] + np.median(np.diff(offsets))

    def due_time(n):
        return offsets[n % 374] + (n // 374) * period

    first, second = play(), play()
    assert len(first) == sum(1 for n in range(748) if due_time(n) <= 4.0) > 374
    assert [f.timestamp for f in first] == [f.timestamp for f in second]
    assert first[0].timestamp == 100.0 and first[373].timestamp == 100.0 + offsets[-1]
    assert first[374].timestamp == 100.0 + period and first[374].device_time == times[0]
    assert all(f.device_time == g.timestamp for f, g in zip(first, grab))
    pipelines = [InputPipeline(), InputPipeline()]
    for pipeline, frames in zip(pipelines, (first, second)):
        for frame in frames:
            pipeline.feed(frame)
    assert pipelines[0].stale_frames == 0
    controls = [p.controls(6, 3) for p in pipelines]
    np.testing.assert_array_equal(controls[0].theta, controls[1].theta)
    np.testing.assert_array_equal(controls[0].phi, controls[1].phi)


def test_replay_in_real_time_at_four_times_the_speed(leap_dir):
    device = ReplayDevice(leap_dir / "wave.json", speed=4.0)  # 0.95 s recorded
    assert device.stats.frames == 111
    started = time.monotonic()
    device.start()
    assert wait_for(lambda: device.status == "disconnected")
    took = time.monotonic() - started
    frames = device.drain()
    assert len(frames) == 111 and 0.2 < took < 0.6
    assert abs(frames[-1].timestamp - frames[0].timestamp - 0.95 / 4) < 0.01
    latencies = np.array([f.latency for f in frames])
    assert latencies.min() >= 0 and np.median(latencies) < 0.01
    device.stop()
    assert device.status == "stopped"
