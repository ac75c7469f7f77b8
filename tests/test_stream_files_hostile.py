"""Hostile recorded-input files (issue 12): controls files, studio hand streams and Leap recordings
raise their reader's error naming the file and line (a Leap .jsonl counts a bad line), never
RecursionError, UnicodeDecodeError, OverflowError or a TypeError from inside."""
import json

import pytest

from studio.runtime.controls import read_controls_jsonl
from studio.runtime.devices.replay import HEADER, HandStreamError, read_hand_stream
from studio.runtime.leap import LeapFormatError, read_recording

DEEP = "[" * 5000 + "]" * 5000
LINES = [
    ("deep", DEEP, "not readable: nested deeper than 64 lists and objects"),
    ("400 digits", '{"dt": ' + "9" * 400 + ', "t": ' + "9" * 400 + "}", "dt: expected a number of seconds >= 0, got a 400-digit integer"),
    ("5,000 digits", '{"dt": ' + "9" * 5000 + ', "t": ' + "9" * 5000 + "}", "dt: expected a number of seconds >= 0, got a 5000-digit integer"),
    ("not UTF-8", b'{"dt": 0.1, "t": 0.5, "x": "\xff"}', "'utf-8' codec can't decode byte 0xff in position 28"),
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


def test_a_hand_stream_frame_at_an_infinite_time_is_named(tmp_path):
    """Found by scripts/fuzz.py: it was read, and the replay then refused it without a file or line."""
    path = tmp_path / "h.jsonl"
    path.write_text(json.dumps(HEADER) + '\n{"t": Infinity, "left": null, "right": null}\n')
    with pytest.raises(HandStreamError, match=rf"^{path}:2: t must be a finite number, found inf$"):
        read_hand_stream(path)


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
