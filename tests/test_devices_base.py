"""Device base: the device clock, the bounded queue, errors on the reader thread."""
import threading
import time

import pytest

from studio.runtime.devices.base import Backoff, Device, DeviceClock, DeviceFrame, State
from studio.runtime.hands import HandFrame
from studio.runtime.pipeline import InputPipeline


def test_device_clock_keeps_spacing_and_reanchors_on_restarts():
    clock = DeviceClock(max_jump_s=1.0)
    assert clock.map(5000.0, 10.0) == 10.0  # offset from the first frame
    assert clock.map(5000.009, 10.020) == pytest.approx(10.009, abs=1e-9)  # delayed: spacing kept
    assert clock.map(5000.018, 10.021) == pytest.approx(10.018, abs=1e-9)
    # a device restart: its clock goes back to 3 s; the stream goes on at the arrival
    assert clock.map(3.0, 10.030) == 10.030
    assert clock.map(3.009, 10.039) == pytest.approx(10.039, abs=1e-9)
    # a leap of 60 s in device time between two frames 10 ms apart: re-anchored
    assert clock.map(63.009, 10.049) == pytest.approx(10.049, abs=1e-9)
    # a sender running 5x faster than real time keeps its own spacing (no leap per frame)
    times = [clock.map(63.009 + 0.05 * i, 10.049 + 0.01 * i) for i in range(1, 40)]
    assert times[-1] - times[0] == pytest.approx(0.05 * 38, abs=1e-9)
    assert times[-1] == pytest.approx(10.049 + 0.05 * 39, abs=1e-9)  # ahead of the arrivals
    clock.reset()  # a new connection
    assert clock.map(7.0, 11.0) == times[-1]  # anchored, but not earlier than the last frame
    clock.reset()
    assert clock.map(7.0, 13.0) == 13.0


def test_device_clock_never_goes_back_in_time():
    clock = DeviceClock()
    clock.map(0.0, 10.0)
    ahead = clock.map(0.5, 10.01)  # device ahead of arrivals by 0.49 s
    assert clock.map(0.1, 10.02) == ahead  # the device restarted: not earlier than the last


class ListDevice(Device):
    """Pushes `count` frames as fast as it can, then fails if asked to."""

    def __init__(self, count, fail=None, **options):
        super().__init__(**options)
        self.count, self.fail = count, fail
        self.done = threading.Event()

    def _run(self):
        self._set_state(State.CONNECTED)
        for i in range(self.count):
            self._push(HandFrame(0.01 * i))
        self.done.set()
        if self.fail:
            raise RuntimeError(self.fail)
        self._stopping.wait()


def test_bounded_queue_drops_the_oldest_and_counts():
    device = ListDevice(1000, queue_size=64)
    with device:
        assert device.done.wait(2)
        frames = device.drain()
        assert device.status == "connected"
    assert device.frames == 1000 and device.dropped == 936 and len(frames) == 64
    assert [f.device_time for f in frames] == [0.01 * i for i in range(936, 1000)]
    assert all(isinstance(f, DeviceFrame) for f in frames) and device.drain() == []
    pipeline = InputPipeline()
    for frame in frames:
        pipeline.feed(frame)  # a DeviceFrame is a HandFrame
    assert pipeline.stale_frames == 0 and pipeline.timestamp == frames[-1].timestamp
    assert device.status == "stopped"


def test_an_exception_on_the_reader_thread_becomes_the_error_status():
    device = ListDevice(3, fail="sensor on fire")
    device.start()
    assert device.done.wait(2)
    end = time.monotonic() + 2
    while device.state is not State.ERROR and time.monotonic() < end:
        time.sleep(0.002)
    assert device.status == "error: RuntimeError: sensor on fire"
    assert len(device.drain()) == 3  # what came before the failure stays
    device.stop()
    assert device.status == "error: RuntimeError: sensor on fire"


def test_backoff_doubles_to_its_cap_and_resets():
    backoff = Backoff(0.25, 1.0)
    assert [backoff.next() for _ in range(5)] == [0.25, 0.5, 1.0, 1.0, 1.0]
    backoff.reset()
    assert backoff.next() == 0.25
    with pytest.raises(ValueError):
        Backoff(0, 1)
