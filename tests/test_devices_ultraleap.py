"""UltraleapDevice against a real WebSocket server on 127.0.0.1 streaming a real Leap recording."""
import asyncio
import json
import math
import sys
import threading
import time

import numpy as np
import pytest

from studio.runtime.devices import DeviceUnavailable
from studio.runtime.pipeline import InputPipeline

pytest.importorskip("websockets", reason="the ultraleap tests need the websockets package")
from websockets.asyncio.server import serve  # noqa: E402
from websockets.exceptions import ConnectionClosed  # noqa: E402

from studio.runtime.devices.ultraleap import UltraleapDevice  # noqa: E402

from polling import wait_for

GREETING = json.dumps({"serviceVersion": "5.17.1", "version": 6})


@pytest.fixture(scope="module")
def claps(data_dir):
    """The three-claps frames as v6 WebSocket messages (403 frames, both hands in every one)."""
    document = json.loads((data_dir / "hands" / "leapjs-playback" / "three-claps.json").read_text())
    return [json.dumps(frame) for frame in document["frames"]]


class LeapServer:
    """A Leap v6 WebSocket server on its own thread: greets, then sends `messages` at one per
    `interval` s (on a fixed schedule) to each client, and records what clients send."""

    def __init__(self, messages, interval=0.001, port=0):
        self.messages, self.interval, self.port = messages, interval, port
        self.received: list[str] = []
        self.sent = 0
        self._ready = threading.Event()
        self._thread = threading.Thread(target=asyncio.run, args=(self._main(),), daemon=True)
        self._thread.start()
        assert self._ready.wait(2), "the test server did not start"

    async def _handler(self, socket):
        async def listen():
            try:
                async for message in socket:
                    self.received.append(message)
            except ConnectionClosed:  # killed
                pass

        listener = asyncio.create_task(listen())
        start = asyncio.get_running_loop().time()
        try:
            await socket.send(GREETING)
            for i, message in enumerate(self.messages):
                await socket.send(message)
                self.sent += 1
                await asyncio.sleep(start + (i + 1) * self.interval - asyncio.get_running_loop().time())
        except ConnectionClosed:  # killed
            pass
        await listener

    async def _main(self):
        self._loop = asyncio.get_running_loop()
        self._stop = asyncio.Event()
        async with serve(self._handler, "127.0.0.1", self.port, compression=None) as server:
            self.port = server.sockets[0].getsockname()[1]
            self._server = server
            self._ready.set()
            await self._stop.wait()
            for connection in list(server.connections):
                connection.transport.abort()  # killed: no closing handshake

    def kill(self):
        self._loop.call_soon_threadsafe(self._stop.set)
        self._thread.join(2)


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
    with pytest.raises(DeviceUnavailable, match=r"pip install 'studio\[ultraleap\]'"):
        UltraleapDevice()
