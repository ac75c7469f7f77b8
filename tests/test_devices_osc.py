"""OscDevice fed by a real python-osc UDP client on 127.0.0.1 with a real Leap take's values."""
import math
import socket
import sys
import time

import numpy as np
import pytest

from studio.runtime.calibration import Calibration
from studio.runtime.devices import DeviceUnavailable
from studio.runtime.hands import HandFrame, HandState
from studio.runtime.leap import read_recording
from studio.runtime.pipeline import InputPipeline

pytest.importorskip("pythonosc", reason="the OSC tests need the python-osc package")
from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder  # noqa: E402
from pythonosc.osc_message_builder import OscMessageBuilder  # noqa: E402
from pythonosc.udp_client import SimpleUDPClient  # noqa: E402

from studio.runtime.devices.osc import OscDevice  # noqa: E402

from polling import wait_for


@pytest.fixture(scope="module")
def glove_frames(data_dir):
    """60 frames of three-claps as a glove would send them: palm and calibrated bends."""
    frames = read_recording(data_dir / "hands" / "leapjs-playback" / "three-claps.json")[0][::5][:60]
    calibration = Calibration()

    def glove(frame, side):
        hand = frame.hand(side)
        bends = calibration.hand(side).bends(hand)
        return HandState(hand.palm_position, hand.confidence, finger_bends=bends)

    return [HandFrame(f.timestamp, glove(f, "left"), glove(f, "right")) for f in frames]


@pytest.fixture
def device():
    device = OscDevice(port=0)
    device.start()
    yield device
    device.stop()


def message(address, *values, kind="d"):
    builder = OscMessageBuilder(address)
    for value in values:
        builder.add_arg(float(value), kind)
    return builder.build()


def frame_messages(frame):
    messages = []
    for side in ("left", "right"):
        hand = frame.hand(side)
        messages.append(message(f"/studio/hand/{side}/palm", *hand.palm_position))
        messages.append(message(f"/studio/hand/{side}/fingers", *hand.finger_bends))
        messages.append(message(f"/studio/hand/{side}/confidence", hand.confidence, kind="f"))
    messages.append(message("/studio/frame", frame.timestamp))
    return messages


def test_glove_stream_in_datagrams_and_bundles(device, glove_frames):
    assert device.status == "connected" and device.address[0] == "127.0.0.1"
    client = SimpleUDPClient(*device.address)
    for i, frame in enumerate(glove_frames):
        if i % 2:  # odd frames in one bundle each, even frames one datagram per message
            bundle = OscBundleBuilder(IMMEDIATELY)
            for content in frame_messages(frame):
                bundle.add_content(content)
            client.send(bundle.build())
        else:
            for content in frame_messages(frame):
                client.send(content)
        time.sleep(0.0005)
    assert wait_for(lambda: device.frames == 60)
    received = device.drain()
    assert device.stats.messages == 60 * 7 and device.stats.malformed == device.stats.bad_hands == 0
    assert device.stats.hands == 120
    for got, sent in zip(received, glove_frames):
        assert got.device_time == sent.timestamp
        for side in ("left", "right"):
            np.testing.assert_array_equal(got.hand(side).palm_position, sent.hand(side).palm_position)
            np.testing.assert_array_equal(got.hand(side).finger_bends, sent.hand(side).finger_bends)
            assert got.hand(side).confidence == pytest.approx(sent.hand(side).confidence, abs=1e-7)
    np.testing.assert_allclose(
        np.diff([f.timestamp for f in received]), np.diff([f.timestamp for f in glove_frames]),
        atol=1e-9,
    )
    # the glove's bends drive the pipeline as the Leap joints they came from did
    by_osc, by_joints = InputPipeline(), InputPipeline()
    for got in received:
        by_osc.feed(got)
    for sent in glove_frames:
        by_joints.feed(sent)
    for side in ("left", "right"):
        np.testing.assert_allclose(by_osc.hand_inputs(side), by_joints.hand_inputs(side), atol=1e-6)
    assert np.abs(by_osc.hand_inputs("right")).max() > 0.1


def test_partial_updates_bad_and_foreign_messages(device):
    client = SimpleUDPClient(*device.address)
    sends = [
        ("/studio/hand/right/palm", [10.0, 200.0, 5.0]),
        ("/studio/hand/right/fingers", [0.0, 1.0, 1.0, 1.0, 0.5]),
        ("/studio/hand/left/fingers", [0.0, 0.0, 0.0, 0.0, 0.0]),  # left has no palm yet
        ("/studio/frame", [1.0]),  # frame 1: right only, left counted as a bad hand
        ("/studio/hand/right/fingers", [0.0, -1.0, -1.0, -1.0, -1.0]),
        ("/studio/frame", [1.01]),  # frame 2: right with its last palm and new fingers
        ("/studio/frame", [1.02]),  # frame 3: nothing updated: no hand
        ("/studio/hand/right/palm", [1.0, 2.0]),  # malformed: two values
        ("/studio/hand/right/palm", ["a", "b", "c"]),  # malformed: strings
        ("/studio/hand/middle/palm", [1.0, 2.0, 3.0]),  # malformed: no such hand
        ("/studio/frame", [1.0, 2.0]),  # malformed
        ("/synth/volume", [0.5]),  # someone else's: skipped
        ("/studio/hand/left/palm", [math.nan, 200.0, 0.0]),
        ("/studio/frame", []),  # frame 4: left NaN, dropped; stamped on arrival
    ]
    for address, values in sends:
        client.send_message(address, values)
    assert wait_for(lambda: device.stats.messages == len(sends))
    frames = device.drain()
    stats = device.stats
    counts = (stats.frames, stats.malformed, stats.skipped, stats.bad_hands, stats.nan_hands)
    assert counts == (4, 4, 1, 1, 1)
    assert len(frames) == 4 and all(f.left is None for f in frames)
    np.testing.assert_array_equal(frames[1].right.palm_position, [10.0, 200.0, 5.0])
    np.testing.assert_array_equal(frames[1].right.finger_bends, [0, -1, -1, -1, -1])
    assert frames[2].right is None and frames[3].right is None
    sent_times = [f.device_time for f in frames[:3]]
    np.testing.assert_allclose(sent_times, [1.0, 1.01, 1.02], rtol=1e-7)  # sent as float32
    assert abs(frames[3].device_time - time.monotonic()) < 1.0  # stamped on arrival


def test_port_in_use_is_an_error_status_not_an_exception():
    taken = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    taken.bind(("127.0.0.1", 0))
    try:
        device = OscDevice(port=taken.getsockname()[1])
        device.start()
        assert device.status.startswith("error: cannot listen on 127.0.0.1:")
        device.stop()
        assert device.status.startswith("error:") and device.drain() == []
    finally:
        taken.close()


def test_stop_is_prompt_and_frees_the_port():
    device = OscDevice(port=0)
    device.start()
    port = device.address[1]
    started = time.monotonic()
    device.stop()
    assert time.monotonic() - started < 0.3 and device.status == "stopped"
    again = OscDevice(port=port)
    again.start()
    assert again.status == "connected" or again.status == "connecting"
    again.stop()


def test_missing_python_osc_says_which_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "pythonosc.osc_packet", None)
    with pytest.raises(DeviceUnavailable, match=r"pip install 'handpuppet-studio\[osc\]'"):
        OscDevice()
