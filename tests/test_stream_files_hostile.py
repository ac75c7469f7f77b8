"""Hostile recorded-input files (issue 12): controls files, studio hand streams and Leap recordings
raise their reader's error naming the file and line (a Leap .jsonl counts a bad line), never
RecursionError, UnicodeDecodeError, OverflowError or a TypeError from inside."""
import json
import math

import pytest

from studio.runtime.controls import read_controls_jsonl
from studio.runtime.devices.replay import HEADER, HandStreamError, read_hand_stream
from studio.runtime.leap import LeapFormatError, read_recording

DEEP = "[" * 5000 + "]" * 5000
LINES = [
    ("deep", DEEP, "not readable: nested deeper than 64 lists and objects"),
    ("400 digits", '{"dt": ' + "9" * 400 + ', "t": ' + "9" * 400 + "}", "dt: expected a number of seconds >= 0, got a 400-digit integer"),
    ("5,000 digits", '{"dt": ' + "9" * 5000 + ', "t": ' + "9" * 5000 + "}", "dt: expected a number of seconds >= 0, got a 5000-digit integer"),
    ("not UTF-8", b'{"dt": 0.1, "t": 0.5, "x": "\xff"}', "not UTF-8 text (byte 0xff)"),  # was Python's codec message
]


@pytest.mark.parametrize("line, message", [case[1:] for case in LINES], ids=[case[0] for case in LINES])
def test_a_bad_line_of_a_controls_file_or_hand_stream_is_named(tmp_path, line, message):
    line = line if isinstance(line, bytes) else line.encode()
    controls = tmp_path / "c.jsonl"
    controls.write_bytes(b'{"dt": 0.1}\n' + line + b"\n")
    with pytest.raises(ValueError) as caught:
        read_controls_jsonl(controls)
    assert str(caught.value).startswith(f"{controls}:2: ") and message in str(caught.value)
    hands = tmp_path / "h.jsonl"
    hands.write_bytes(json.dumps(HEADER).encode() + b'\n{"t": 0.5, "left": null, "right": null}\n'
                      + line.replace(b'"dt"', b'"left": null, "right": null, "t0"') + b"\n")
    with pytest.raises(HandStreamError, match=rf"^{hands}:3: "):
        read_hand_stream(hands)


def test_a_controls_line_with_phi_not_a_list_is_named(tmp_path):
    """Found by scripts/fuzz.py: "phi": 1.5 raised TypeError from len()."""
    path = tmp_path / "c.jsonl"
    path.write_text('{"dt": 0.1}\n{"dt": 0.1, "phi": 1.5}\n')
    with pytest.raises(ValueError, match=rf"^{path}:2: phi: expected a list of at most 0 numbers in \[-1, 1\] "
                                         rf"\(the action models' components\), got 1.5$"):
        read_controls_jsonl(path)


HAND = {"palm": [1, 2, 3], "confidence": 0.5, "bends": [0, 0.1, 0.2, 0.3, 0.4]}
JOINTS = [[[0, 0, 0]] * 4] * 4 + [[[0, 0, 0]] * 3 + [[0, "x", 0]]]


@pytest.mark.parametrize("frame, message", [
    # found by scripts/fuzz.py: it was read, and the replay then refused it without a file or line
    ({"t": math.inf}, "t: expected a finite number of seconds, got Infinity"),
    ({"left": None}, 'expected an object with t, left and right, got {"left": null}'),  # said only "'t'"
    ({"t": "1"}, 't: expected a finite number of seconds, got "1"'),  # was read as 1.0
    ({"t": 1, "right": {**HAND, "bends": [0, 1, 2, 3]}}, "right.bends: expected 5 numbers, got a list of 4"),
    # numpy's "setting an array element with a sequence. The requested array has an inhomogeneous shape ..."
    ({"t": 1, "left": {"palm": [1, 2, 3], "joints": JOINTS}}, 'left.joints[4][3][1]: expected a number, got "x"'),
    ({"t": 1, "left": {"palm": [1, 2, 3], "joints": [[[0, 0, 0]] * 3] * 5}},
     "left.joints[0]: expected 4 joints of 3 numbers, got a list of 3"),
    ({"t": 1, "left": {**HAND, "palm": [1, 2, 10**400]}}, "left.palm[2]: expected a number, got a 401-digit integer"),
    ({"t": 1, "right": {**HAND, "confidence": [1]}}, "right.confidence: expected a number, got [1]"),  # float() of a list
    ({"t": 1, "left": {"palm": [1, 2, 3]}},
     'left: expected the keys palm, confidence (optional) and joints or bends, got ["palm"]'),
    ({"t": 1, "right": [1, 2]},
     "right: expected null or an object with palm, confidence and joints or bends, got [1, 2]"),
])
def test_a_bad_hand_stream_frame_names_its_field(tmp_path, frame, message):
    path = tmp_path / "h.jsonl"
    path.write_text(json.dumps(HEADER) + "\n" + json.dumps(frame) + "\n")
    with pytest.raises(HandStreamError) as caught:
        read_hand_stream(path)
    assert str(caught.value) == f"{path}:2: {message}"


def test_leap_recordings(tmp_path):
    whole = tmp_path / "r.json"
    for text, message in [(DEEP, "not readable: nested deeper than 64"),
                          ('{"frames": [\n\xff]}', "not UTF-8 text (byte 0xff) (line 2)")]:
        whole.write_bytes(text.encode("latin-1"))
        with pytest.raises(LeapFormatError) as caught:
            read_recording(whole)
        assert str(caught.value).startswith(f"{whole}: {message}")
    lines = tmp_path / "r.jsonl"
    lines.write_bytes(b"\n".join([DEEP.encode(), b'{"timestamp": ' + b"9" * 5000 + b"}", b"\xff\xfe", b"{}"]))
    frames, stats = read_recording(lines)
    assert frames == [] and stats.messages == 4 and stats.malformed == 4
