"""UltraleapDevice against a real WebSocket server on 127.0.0.1 streaming a real Leap recording."""
import json
import math
import sys
import time

import numpy as np
import pytest

from studio.runtime.devices import DeviceUnavailable
from studio.runtime.pipeline import InputPipeline

pytest.importorskip("websockets", reason="the ultraleap tests need the websockets package")
from studio.runtime.devices.ultraleap import UltraleapDevice  # noqa: E402

from leap_server import LeapServer, claps  # noqa: E402, F401 (claps is a fixture)
from polling import wait_for  # noqa: E402


@pytest.fixture
def make_device():
    devices = []

    def make(server, **options):
        options = {"reconnect_min_s": 0.05, "reconnect_max_s": 0.2, **options}
        device = UltraleapDevice(f"ws://127.0.0.1:{server.port}/v6.json", **options)
        devices.append(device)
        device.start()
        return device

    yield make
    for device in devices:
        device.stop()


def test_frames_of_both_hands_drive_the_pipeline(claps, make_device):
    server = LeapServer(claps[:120], interval=0.009)  # the recording's pace (about 110 Hz)
    device = make_device(server)
    assert wait_for(lambda: device.frames == 120)
    assert device.status == "connected"
    frames = device.drain()
    server.kill()
    assert len(frames) == 120 and device.dropped == 0
    assert all(f.left is not None and f.right is not None for f in frames)
    assert device.stats.skipped == 1 and device.stats.malformed == 0  # the greeting
    assert [json.loads(m) for m in server.received] == [
        {"enableGestures": False}, {"background": False}, {"focused": True}
    ]
    device_times = np.array([f.device_time for f in frames])
    assert device_times[0] == json.loads(claps[0])["timestamp"] / 1e6
    timestamps = np.array([f.timestamp for f in frames])
    np.testing.assert_allclose(np.diff(timestamps), np.diff(device_times), atol=1e-9)
    latencies = np.array([f.latency for f in frames])
    assert abs(latencies[0]) < 1e-9 and abs(latencies).max() < 0.1

    pipeline = InputPipeline()
    pipeline.feed(frames[0])
    first = pipeline.controls(6, 3)
    for frame in frames[1:]:
        pipeline.feed(frame)
    last = pipeline.controls(6, 3)
    assert pipeline.tracked == {"left": True, "right": True} and pipeline.stale_frames == 0
    assert np.abs(np.subtract(last.theta, first.theta)).max() > 0.1


def test_killed_server_then_restarted_on_the_same_port(claps, make_device):
    server = LeapServer(claps, interval=0.002)
    device = make_device(server)
    assert wait_for(lambda: device.frames >= 50)
    server.kill()
    assert wait_for(lambda: device.status == "disconnected")
    before = device.drain()
    assert 50 <= len(before) < len(claps) and device.connections == 1
    assert device.last_error  # why it was lost
    time.sleep(0.3)  # several failed reconnections: still no exception, still disconnected
    assert device.status == "disconnected" and device.frames == len(before)

    again = LeapServer(claps[:100], port=server.port)
    assert wait_for(lambda: device.frames == len(before) + 100)
    after = device.drain()
    again.kill()
    assert device.connections == 2
    assert [json.loads(m) for m in again.received][-1] == {"focused": True}
    assert after[0].timestamp >= before[-1].timestamp  # re-anchored: never back in time
    pipeline = InputPipeline()
    for frame in before + after:
        pipeline.feed(frame)
    assert pipeline.stale_frames == 0


def test_malformed_and_nan_messages_are_counted_and_dropped(claps, make_device):
    nan_palm = json.loads(claps[10])
    nan_palm["hands"][0]["palmPosition"][0] = math.nan
    messages = [
        claps[0],
        '{"timestamp": 1, "hands": [',  # cut off
        "not json at all",
        json.dumps(nan_palm),  # json.dumps writes the NaN token, as a C++ server may
        json.dumps({"event": {"type": "deviceEvent"}}),
        claps[20],
    ]
    server = LeapServer(messages)
    device = make_device(server)
    assert wait_for(lambda: device.stats.messages == 7)  # with the greeting
    frames = device.drain()
    server.kill()
    assert device.stats.malformed == 2 and device.stats.nan_hands == 1 and device.stats.skipped == 2
    assert len(frames) == 3
    assert frames[1].left is None or frames[1].right is None  # the NaN hand is gone, the frame kept
    assert all(f.left is not None and f.right is not None for f in (frames[0], frames[2]))


def test_slow_consumer_never_blocks_the_reader(claps, make_device):
    server = LeapServer(claps, interval=0)
    device = make_device(server, queue_size=50)
    assert wait_for(lambda: device.frames == len(claps))  # read all while nobody drained
    frames = device.drain()
    server.kill()
    assert len(frames) == 50 and device.dropped == len(claps) - 50
    expected = [json.loads(m)["timestamp"] / 1e6 for m in claps[-50:]]
    assert [f.device_time for f in frames] == expected  # the newest kept, oldest dropped


def test_no_server_keeps_trying_without_raising():
    probe = LeapServer([])
    port = probe.port
    probe.kill()  # a port that nothing listens on now
    device = UltraleapDevice(f"ws://127.0.0.1:{port}/v6.json", reconnect_min_s=0.02,
                             reconnect_max_s=0.05)
    device.start()
    assert wait_for(lambda: device.last_error is not None)
    time.sleep(0.1)
    assert device.status == "connecting" and device.connections == 0
    assert "refused" in device.last_error.lower() or "Errno" in device.last_error
    started = time.monotonic()
    device.stop()
    assert time.monotonic() - started < 0.5 and device.status == "stopped"
    assert device.drain() == []


def test_bad_url_and_missing_package_say_so(monkeypatch):
    with pytest.raises(ValueError, match="ws or wss"):
        UltraleapDevice("http://127.0.0.1:6437/v6.json")
    monkeypatch.setitem(sys.modules, "websockets.asyncio.client", None)
    with pytest.raises(DeviceUnavailable, match=r"pip install 'handpuppet-studio\[ultraleap\]'"):
        UltraleapDevice()
