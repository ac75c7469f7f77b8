"""Hostile device streams (issue 12), each a case that broke a device: counted and survived, no good
frame dropped, nothing printed."""
import json
import logging
import math
import socket
import warnings

import numpy as np
import pytest

from studio.runtime import leap
from studio.runtime.devices.base import DeviceClock
from studio.runtime.leap import ParseStats, parse_message
from studio.runtime.pipeline import InputPipeline

pytest.importorskip("websockets", reason="the ultraleap tests need the websockets package")
pytest.importorskip("pythonosc", reason="the OSC tests need the python-osc package")
from studio.runtime.devices.osc import OscDevice  # noqa: E402
from studio.runtime.devices.ultraleap import UltraleapDevice  # noqa: E402

from fuzzing.devices import glove_bases, osc_bundle, osc_frame, osc_message  # noqa: E402
from leap_server import LeapServer, claps  # noqa: E402, F401 (claps is a fixture)
from polling import wait_for  # noqa: E402

DEEP = "[" * 1000 + "]" * 1000


def _device(server):
    device = UltraleapDevice(f"ws://127.0.0.1:{server.port}/v6.json", reconnect_min_s=0.05, reconnect_max_s=0.2)
    device.start()
    return device


def test_deeply_nested_json_does_not_kill_the_ultraleap_reader(claps):
    """One 1,000-level message left the status at "error: RecursionError" for good."""
    huge = json.loads(claps[3])
    huge["timestamp"] = 10**400  # float() raises OverflowError
    big_hand = json.loads(claps[4])
    big_hand["hands"][0]["confidence"] = 10**400
    server = LeapServer([claps[0], DEEP, '{"timestamp": ' + DEEP + "}", json.dumps(huge), json.dumps(big_hand),
                         claps[5]])
    device = _device(server)
    try:
        assert wait_for(lambda: device.stats.messages == 7)
        frames = device.drain()
        assert device.status == "connected" and device.connections == 1
        assert device.stats.malformed == 3 and device.stats.bad_hands == 1
        assert len(frames) == 3 and frames[-1].left is not None and frames[-1].right is not None
    finally:
        device.stop()
        server.kill()


def test_an_unforeseen_error_while_reading_reconnects(claps, monkeypatch):
    """Whatever escapes the reading of a connection, the device connects again."""
    calls = []

    def parse_once_badly(message, stats):
        calls.append(message)
        if len(calls) == 2:
            raise MemoryError("a bug somewhere")
        return parse_message(message, stats)

    monkeypatch.setattr("studio.runtime.devices.ultraleap.parse_message", parse_once_badly)
    server = LeapServer(claps[:20])
    device = _device(server)
    try:
        assert wait_for(lambda: device.connections == 2 and device.frames >= 19)
        assert device.status == "connected" and "MemoryError: a bug somewhere" in device.last_error
    finally:
        device.stop()
        server.kill()


def test_an_absurd_timestamp_drops_no_good_frame():
    """1e300 µs was mapped to 0.0; the frames after it fell below earlier ones: 142 dropped as stale."""
    clock, mapped = DeviceClock(), []
    arrivals = 100.0 + 0.009 * np.arange(300)
    device_times = 5000.0 + 0.009 * np.arange(300) - 0.004  # a little ahead of the arrivals
    device_times[150] = 1e294  # 1e300 µs
    for device_time, arrival in zip(device_times, arrivals):
        mapped.append(clock.map(device_time, arrival))
    assert all(b >= a for a, b in zip(mapped, mapped[1:]))
    np.testing.assert_allclose(np.diff(mapped[152:]), 0.009, atol=1e-9)  # spacing kept after re-anchoring


def test_a_one_ulp_rounding_after_a_jump_does_not_go_back():
    """d + (L - d) < L for these numbers: after the jump the frame fell before its predecessor."""
    last, leap_to = 134.36424411240122, 847433.7369372327
    assert leap_to + (last - leap_to) < last
    clock = DeviceClock()
    first = clock.map(last, last)
    assert first == last and clock.map(leap_to, last) >= first


def test_absurd_coordinates_are_counted_without_an_overflow_warning(claps):
    """Coordinates of 1e308 printed a numpy overflow warning."""
    frame = json.loads(claps[7])
    frame["pointables"][0]["tipPosition"] = [1e308, -1e308, 1e308]
    frame["hands"][1]["palmPosition"] = [2e6, 0, 0]
    stats, pipeline = ParseStats(), InputPipeline()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parsed = parse_message(json.dumps(frame), stats)
        pipeline.feed(parsed)
        controls = pipeline.controls(6, 3)
    assert stats.nan_hands == 2 and parsed.left is None and parsed.right is None
    assert np.isfinite(controls.theta).all()
    assert leap.ParseStats().nan_hands == 0


@pytest.fixture(scope="module")
def glove(data_dir):
    return glove_bases(data_dir)


def test_osc_datagrams_of_every_kind_are_counted_and_nothing_is_printed(glove, capfd):
    """Datagrams over 8 KB vanished uncounted; 364 of 367 garbage datagrams changed no counter;
    46 raised inside python-osc's server thread and printed tracebacks."""
    frame = osc_frame(glove[10])
    nested = osc_bundle(frame)
    for _ in range(3000):
        nested = osc_bundle([nested])
    datagrams = [
        osc_bundle(frame * 50),  # 21 KB: read whole, 50 frames
        b"\x00garbage", b"", b"#bundle\0", b"#bundle\0" + bytes(8) + b"\x7f\xff\xff\xff",
        nested,  # python-osc recurses: RecursionError
        osc_bundle([]),  # an empty bundle
        osc_bundle([b"\x00\x00\x00\x00,ddd"]),  # python-osc logs "Could not identify content type"
        osc_message("/studio/hand/left/palm", [("d", 1.0)]).replace(b",d", b",x"),  # an unknown type tag
        osc_message("/studio/hand/[/palm", [("d", 1.0)] * 3),  # a pattern python-osc made a regex of
        osc_message("/studio/frame", [("d", 1e300)]),
    ]
    root = logging.getLogger()
    handlers = list(root.handlers)
    with OscDevice(port=0) as device:
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for datagram in datagrams:
            before = device.stats.messages
            sender.sendto(datagram, device.address)
            assert wait_for(lambda: device.stats.messages > before), datagram[:40]
        sender.close()
        frames = device.drain()
    assert device.stats.frames == 51 and len(frames) == 51
    assert device.stats.malformed == 8 and device.stats.skipped == 1  # the empty bundle
    assert all(f.left is not None and f.right is not None for f in frames[:50])
    assert all(b.timestamp >= a.timestamp for a, b in zip(frames, frames[1:]))
    assert capfd.readouterr().err == "" and root.handlers == handlers  # python-osc set up no logging


def test_osc_values_past_a_float_or_absurd_are_nan_hands(glove):
    device = OscDevice(port=0)
    device._push = lambda frame, **_: pushed.append(frame)
    pushed = []
    palm = [("d", 1e308), ("d", 0.0), ("d", 0.0)]
    for datagram in [osc_message("/studio/hand/left/palm", palm),
                     osc_message("/studio/hand/left/fingers", [("d", 0.0)] * 5),
                     osc_message("/studio/frame", [("d", 1.0)])]:
        device.receive(datagram)
    assert device.stats.nan_hands == 1 and pushed[0].left is None
    assert not math.isnan(pushed[0].timestamp)
