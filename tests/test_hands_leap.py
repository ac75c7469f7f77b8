import copy
import json
import sys

import numpy as np
import pytest

from studio.runtime import leap
from studio.runtime.hands import HandFrame
from studio.runtime.leap import LeapFormatError, ParseStats, parse_frame, parse_message, read_recording

FRAME_COUNTS = {
    "three-claps": 403,
    "flapping": 328,
    "grab": 374,
    "pinch": 307,
    "HandSplay-110fps": 288,
    "Waiting-110fps": 326,
    "wave": 111,
    "gun": 134,
}
TWO_HANDS = {"three-claps", "flapping"}


@pytest.fixture(scope="module")
def recordings(data_dir):
    folder = data_dir / "hands" / "leapjs-playback"
    return {name: read_recording(folder / f"{name}.json") for name in FRAME_COUNTS}


@pytest.fixture(scope="module")
def grab_json(data_dir):
    return json.loads((data_dir / "hands" / "leapjs-playback" / "grab.json").read_text())


@pytest.mark.parametrize("name", sorted(FRAME_COUNTS))
def test_every_recording_parses_completely(recordings, name):
    frames, stats = recordings[name]
    assert len(frames) == FRAME_COUNTS[name] == stats.frames
    assert stats.malformed == stats.bad_hands == stats.nan_hands == stats.skipped == 0
    timestamps = np.array([f.timestamp for f in frames])
    assert (np.diff(timestamps) > 0).all()
    assert 0.9 < timestamps[-1] - timestamps[0] < 3.8  # seconds, as in the data README
    assert all(f.right is not None for f in frames)
    if name in TWO_HANDS:
        assert stats.hands == 2 * len(frames) and stats.missing_left == 0
        assert all(f.left is not None for f in frames)
        left_x = np.array([f.left.palm_position[0] for f in frames])
        right_x = np.array([f.right.palm_position[0] for f in frames])
        assert (left_x < right_x).all()  # the left hand is on the user's left (-x)
    else:
        assert stats.hands == len(frames) and stats.missing_left == len(frames)
        assert all(f.left is None for f in frames)


def test_frame_fields_come_through_in_mm_and_seconds(recordings, grab_json):
    frames, _ = recordings["grab"]
    raw = grab_json["frames"][100]
    hand = frames[100].right
    assert frames[100].timestamp == raw["timestamp"] / 1e6
    np.testing.assert_array_equal(hand.palm_position, raw["hands"][0]["palmPosition"])
    assert hand.confidence == raw["hands"][0]["confidence"]
    index = next(p for p in raw["pointables"] if p["type"] == 1)
    np.testing.assert_array_equal(hand.finger_joints[1, 0], index["mcpPosition"])
    np.testing.assert_array_equal(hand.finger_joints[1, 3], index["tipPosition"])


def test_lz_recording_equals_its_decoded_json(data_dir, recordings):
    pytest.importorskip("lzstring")
    frames, stats = read_recording(data_dir / "hands" / "leapjs-playback" / "wave.json.lz")
    reference, _ = recordings["wave"]
    assert stats.frames == 111
    assert [f.timestamp for f in frames] == [f.timestamp for f in reference]
    np.testing.assert_array_equal(frames[50].right.finger_joints, reference[50].right.finger_joints)


def test_lz_without_lzstring_says_what_to_do(data_dir, monkeypatch):
    monkeypatch.setitem(sys.modules, "lzstring", None)
    with pytest.raises(LeapFormatError, match="pip install lzstring"):
        read_recording(data_dir / "hands" / "leapjs-playback" / "wave.json.lz")


def test_nan_missing_and_malformed_hands_are_counted_not_raised(grab_json):
    frame = grab_json["frames"][10]
    stats = ParseStats()

    nan_palm = copy.deepcopy(frame)
    nan_palm["hands"][0]["palmPosition"][1] = float("nan")
    nan_tip = copy.deepcopy(frame)
    nan_tip["pointables"][3]["tipPosition"] = [None, 1.0, 2.0]
    no_finger = copy.deepcopy(frame)
    del no_finger["pointables"][2]
    bad_palm = copy.deepcopy(frame)
    bad_palm["hands"][0]["palmPosition"] = "here"
    no_hands = dict(frame, hands=[], pointables=[])

    results = [parse_frame(f, stats) for f in (nan_palm, nan_tip, no_finger, bad_palm, no_hands)]
    assert all(isinstance(r, HandFrame) and r.right is None and r.left is None for r in results)
    assert (stats.frames, stats.nan_hands, stats.bad_hands, stats.hands) == (5, 2, 2, 0)
    assert stats.missing_right == stats.missing_left == 5


def test_second_hand_of_a_side_is_counted_and_the_first_kept(grab_json):
    frame = copy.deepcopy(grab_json["frames"][10])
    twin = dict(frame["hands"][0], palmPosition=[0.0, 0.0, 0.0])
    frame["hands"].append(twin)
    stats = ParseStats()
    result = parse_frame(frame, stats)
    assert stats.duplicate_hands == 1
    np.testing.assert_array_equal(result.right.palm_position, grab_json["frames"][10]["hands"][0]["palmPosition"])


def test_websocket_stream_skips_greeting_events_and_bad_messages(grab_json):
    messages = [
        json.dumps({"serviceVersion": "2.3.1+33747", "version": 6}),
        json.dumps({"event": {"type": "deviceEvent", "state": {"attached": True, "streaming": True}}}),
        json.dumps(grab_json["frames"][0]),
        '{"timestamp": 12, "hands": [',  # cut off
        json.dumps([1, 2, 3]),
        json.dumps({"timestamp": "soon"}),
        json.dumps({"id": 5}),
        b"\xff\xfe",
        json.dumps(grab_json["frames"][1]),
    ]
    stats = ParseStats()
    frames = [parse_message(m, stats) for m in messages]
    assert [f is not None for f in frames] == [False, False, True, False, False, False, False, False, True]
    assert (stats.messages, stats.skipped, stats.malformed, stats.frames) == (9, 2, 5, 2)
    assert frames[8].timestamp - frames[2].timestamp == pytest.approx(
        (grab_json["frames"][1]["timestamp"] - grab_json["frames"][0]["timestamp"]) / 1e6
    )


def test_jsonl_capture_is_read_message_by_message(tmp_path, grab_json):
    path = tmp_path / "capture.jsonl"
    lines = [json.dumps({"serviceVersion": "5.0", "version": 6})]
    lines += [json.dumps(f) for f in grab_json["frames"][:20]]
    lines.insert(5, "not json")
    path.write_text("\n".join(lines) + "\n")
    frames, stats = read_recording(path)
    assert len(frames) == 20 and (stats.skipped, stats.malformed) == (1, 1)


def test_a_file_that_is_no_recording_raises_clearly(tmp_path):
    (tmp_path / "a.json").write_text("{broken")
    (tmp_path / "b.json").write_text('{"metadata": {}}')
    (tmp_path / "c.json").write_text('{"frames": [["id", "timestamp"], [1, 2]]}')
    for name, message in (("a", "not valid JSON"), ("b", "no list of frames"), ("c", "packed")):
        with pytest.raises(LeapFormatError, match=message):
            leap.read_recording(tmp_path / f"{name}.json")
