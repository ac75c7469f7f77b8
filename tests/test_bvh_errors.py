"""Every unreadable BVH file raises `bvh.BVHError` naming the exact line; accepted variants load
the same numbers as the original.

Bad files are built from one real file: `DASH` has 22 joints (132 channels), its hierarchy on
lines 1-131, `MOTION` on line 132, `Frames:` 133, `Frame Time:` 134 and 20 rows on lines 135-154.
"""
import re
import warnings

import numpy as np
import pytest

from studio.motion import bvh

DASH = "bandai/dash/dataset-1_dash_normal_001.bvh"
FIRST_ROW = 135


@pytest.fixture(scope="module")
def lines(data_dir):
    text = (data_dir / DASH).read_text()
    result = text.splitlines(keepends=True)
    assert len(result) == 154 and result[131] == "MOTION\n" and result[FIRST_ROW - 1].startswith("0 0 0 ")
    return result


@pytest.fixture(scope="module")
def original(data_dir):
    return bvh.load(data_dir / DASH)


def _edit(lines, changes):
    """The file text with 1-based line `n` replaced by `changes[n]` (None deletes it)."""
    out = list(lines)
    for n in sorted(changes, reverse=True):
        if changes[n] is None:
            del out[n - 1]
        else:
            out[n - 1] = changes[n]
    return "".join(out)


def _row(lines, r, index=None, value=None, drop=False):
    """Row r (0-based) as a line, with value `index` (0-based) replaced or dropped."""
    values = lines[FIRST_ROW - 1 + r].split()
    if drop:
        del values[index]
    elif index is not None:
        values[index] = value
    return " ".join(values) + "\n"


def _frames(n):
    return {133: f"Frames: {n}\n"}


def _error(tmp_path, content) -> bvh.BVHError:
    path = tmp_path / "bad.bvh"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(bvh.BVHError) as info:
        bvh.load(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert str(err).startswith(str(path))
    return err


def _load(tmp_path, content, name="ok.bvh"):
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with warnings.catch_warnings():
        warnings.simplefilter("error", bvh.BVHWarning)
        return bvh.load(path)


BAD = [
    # (id, content from the real file's lines, expected line, words the message must contain)
    ("header cut inside OFFSET", lambda L: "".join(L[:7]) + "    OFFSET 0.0408292 93.9915",
     8, ["unexpected end of file", "OFFSET value"]),
    ("header cut inside an End Site", lambda L: "".join(L[:50]), 50, ["unexpected end of file", "'}'"]),
    ("cut after Frames:", lambda L: "".join(L[:133]), 133, ["unexpected end of file", "'Frame'"]),
    ("file ends inside a row", lambda L: "".join(L[:136]) + L[136][:40],
     137, ["expected 132 values, found", "the file ends inside this row"]),
    ("fewer rows than declared", lambda L: "".join(L[:139]), 140,
     ["truncated", "declares 20 frames", "after 5 rows"]),
    ("fewer rows, blank lines among them", lambda L: "".join(L[:136] + ["\n", "  \t\n"] + L[136:139] + ["\n"]),
     142, ["truncated", "declares 20 frames", "after 5 rows"]),
    ("absurd frame count", lambda L: _edit(L, _frames(10**21)), 133,
     ["frame count of at most 1000000000", f"found {10**21}"]),
    ("5,000-digit frame count", lambda L: _edit(L, _frames("9" * 5000)), 133,
     ["frame count of at most 1000000000", "found a 5000-digit number"]),
    ("5,000-digit channel count", lambda L: _edit(L, {5: L[4].replace("6 X", "7" * 5000 + " X")}), 5,
     ["channel count of at most 6", "found a 5000-digit number"]),
    ("frame count with leading zeros", lambda L: _edit(L, _frames("0" * 5000 + "21")), 155,
     ["truncated", "declares 21 frames", "after 20 rows"]),
    ("header only, no rows", lambda L: "".join(L[:134]), 135, ["truncated", "after 0 rows"]),
    ("one value missing", lambda L: _edit(L, {140: _row(L, 5, 60, drop=True)}), 140,
     ["expected 132 values, found 131"]),
    ("one value too many", lambda L: _edit(L, {150: _row(L, 15, 3, "1 2")}), 150,
     ["expected 132 values, found 133"]),
    ("not a number", lambda L: _edit(L, {138: _row(L, 3, 6, "abc")}), 138,
     ["value 7", "expected a number", "'abc'"]),
    ("decimal comma", lambda L: _edit(L, {139: _row(L, 4, 0, "0,5")}), 139, ["value 1", "'0,5'"]),
    ("underscore digits", lambda L: _edit(L, {139: _row(L, 4, 1, "1_000")}), 139, ["value 2", "'1_000'"]),
    ("non-ASCII digit", lambda L: _edit(L, {139: _row(L, 4, 2, "\u0663")}), 139, ["value 3", "expected a number"]),
    ("NaN", lambda L: _edit(L, {154: _row(L, 19, 131, "NaN")}), 154, ["value 132", "'NaN'", "not finite"]),
    ("inf", lambda L: _edit(L, {135: _row(L, 0, 0, "inf")}), 135, ["value 1", "not finite"]),
    ("-Infinity", lambda L: _edit(L, {136: _row(L, 1, 9, "-Infinity")}), 136, ["value 10", "not finite"]),
    ("overflow to inf", lambda L: _edit(L, {137: _row(L, 2, 4, "1e999")}), 137, ["'1e999'", "not finite"]),
    ("duplicate joint name", lambda L: _edit(L, {10: "    JOINT Hips\n"}), 10, ["duplicate joint name 'Hips'"]),
    ("unknown channel", lambda L: _edit(L, {5: L[4].replace("Xposition", "Xpos")}), 5, ["unknown channel 'Xpos'"]),
    ("repeated channel", lambda L: _edit(L, {5: L[4].replace("Yposition", "Xposition")}), 5, ["repeated channel"]),
    ("fewer channel names than the count", lambda L: _edit(L, {5: L[4].replace(" Yrotation", "")}), 5,
     ["CHANNELS declares 6 channels but lists 5"]),
    ("more channel names than the count", lambda L: _edit(L, {9: L[8].replace("CHANNELS 6", "CHANNELS 5")}), 9,
     ["CHANNELS declares 5 channels but lists 6"]),
    ("channel count above 6", lambda L: _edit(L, {5: L[4].replace("6 X", "7 X")}), 5, ["at most 6", "found 7"]),
    ("absurd channel count", lambda L: _edit(L, {5: L[4].replace("6 X", "9" * 30 + " X")}), 5, ["at most 6"]),
    ("channel count not a number", lambda L: _edit(L, {5: L[4].replace("6 X", "six X")}), 5,
     ["channel count", "whole number", "'six'"]),
    ("MOTION section missing", lambda L: "".join(L[:131]), 131, ["unexpected end of file", "expected MOTION"]),
    ("MOTION misspelt", lambda L: _edit(L, {132: "MOTON\n"}), 132, ["expected MOTION", "'MOTON'"]),
    ("HIERARCHY missing", lambda L: "".join(L[1:]), 1, ["expected 'HIERARCHY'", "'ROOT'"]),
    ("JOINT at top level", lambda L: _edit(L, {2: "JOINT joint_Root\n"}), 2, ["ROOT only at top level"]),
    ("negative frame count", lambda L: _edit(L, _frames(-3)), 133, ["frame count", "whole number", "'-3'"]),
    ("fractional frame count", lambda L: _edit(L, _frames(2.5)), 133, ["frame count", "'2.5'"]),
    ("frame count not a number", lambda L: _edit(L, _frames("twenty")), 133, ["frame count", "'twenty'"]),
    ("Frames without colon", lambda L: _edit(L, {133: "Frames 20\n"}), 133, ["expected ':'", "'20'"]),
    ("Frames misspelt", lambda L: _edit(L, {133: "Frame: 20\n"}), 133, ["expected 'Frames:'", "'Frame:'"]),
    ("Frame Time missing", lambda L: _edit(L, {134: None}), 134, ["expected 'Frame'", "found '0'"]),
    ("zero frame time", lambda L: _edit(L, {134: "Frame Time: 0\n"}), 134, ["positive frame time"]),
    ("negative frame time", lambda L: _edit(L, {134: "Frame Time: -0.03\n"}), 134, ["positive frame time"]),
    ("frame time not a number", lambda L: _edit(L, {134: "Frame Time: fast\n"}), 134, ["frame time", "'fast'"]),
    ("frame time NaN", lambda L: _edit(L, {134: "Frame Time: nan\n"}), 134, ["frame time", "not finite"]),
    ("text after the frame time", lambda L: _edit(L, {134: "Frame Time: 0.033 fps\n"}), 134,
     ["unexpected 'fps' after the frame time"]),
    ("OFFSET not a number", lambda L: _edit(L, {8: "    OFFSET 0.04 x 0.06\n"}), 8, ["OFFSET value", "'x'"]),
    ("OFFSET inf", lambda L: _edit(L, {8: "    OFFSET 0.04 inf 0.06\n"}), 8, ["OFFSET value", "not finite"]),
    ("OFFSET beyond 1e12", lambda L: _edit(L, {8: "    OFFSET 0.04 2e12 0.06\n"}), 8,
     ["OFFSET value", "'2e12'", "beyond ±1e+12"]),
    ("an angle of 1e160 degrees (loaded, then NaN positions)", lambda L: _edit(L, {150: _row(L, 15, 9, "1e160")}),
     150, ["value 10", "'1e160'", "beyond ±1e+12"]),
    ("a position of -1e300", lambda L: _edit(L, {137: _row(L, 2, 0, "-1e300")}), 137, ["value 1", "beyond"]),
    ("a 100,000-digit OFFSET ending in a letter (quadratic regex: minutes)",
     lambda L: _edit(L, {8: "    OFFSET 0 " + "1" * 100_000 + "x 0\n"}), 8, ["OFFSET value", "(100001 characters)"]),
    ("an unknown channel of 20,000 characters (found by scripts/fuzz.py: printed whole)",
     lambda L: _edit(L, {5: L[4].replace("Zrotation", "Zrotatio" + "9" * 20_000, 1)}), 5,
     ["unknown channel 'Zrotatio999999999999'…(20008 characters)"]),
    ("a joint name of 20,000 characters left open", lambda L: _edit(L, {2: "ROOT " + "H" * 20_000 + "\n", 131: None}),
     131, ["missing '}' to close joint 'HHHHHHHHHHHHHHHHHHHH'…(20000 characters) before MOTION"]),
    ("a 5,000-digit angle", lambda L: _edit(L, {150: _row(L, 15, 9, "9" * 5000)}), 150, ["value 10", "not finite"]),
    ("one '}' too many", lambda L: _edit(L, {131: "}\n}\n"}), 132, ["unmatched '}'"]),
    ("one '}' missing", lambda L: _edit(L, {131: None}), 131,
     ["missing '}' to close joint 'joint_Root' before MOTION"]),
    ("End Site without '{'", lambda L: "".join(L).replace("End Site\n", "End Site\nOFFSET\n", 1), 27,
     ["expected '{'", "'OFFSET'"]),
    ("joint name missing", lambda L: _edit(L, {6: "  JOINT {\n"}), 6, ["expected a joint name after JOINT"]),
    ("not UTF-8 in a joint name", lambda L: _edit(L, {6: "  JOINT H\u00fcfte\n"}).encode("latin-1"), 6,
     ["not UTF-8", "0xfc"]),
    ("not UTF-8 in a row", lambda L: _edit(L, {150: _row(L, 15, 3, "\u00ff")}).encode("latin-1"), 150,
     ["not UTF-8", "0xff"]),
    ("binary garbage", lambda L: bytes(range(256)) * 4, 3, ["not UTF-8", "0x80"]),
    ("control bytes (valid UTF-8)", lambda L: b"\x00\x01\x02\x03 HIERARCHY", 1, ["expected 'HIERARCHY'"]),
    ("whitespace only", lambda L: "  \n\t\n\n", 3, ["unexpected end of file", "'HIERARCHY'"]),
    ("empty file", lambda L: "", None, ["the file is empty"]),
]


@pytest.mark.parametrize("make, line, words", [case[1:] for case in BAD], ids=[case[0] for case in BAD])
def test_bad_file_raises_bvherror_at_the_line(tmp_path, lines, make, line, words):
    err = _error(tmp_path, make(lines))
    assert err.line == line, str(err)
    for word in words:
        assert word in err.message, str(err)
    if line is not None:
        assert f", line {line}: " in str(err)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(bvh.BVHError, match="cannot open: No such file") as info:
        bvh.load(tmp_path / "nothing.bvh")
    assert info.value.line is None
    with pytest.raises(bvh.BVHError, match="cannot open") as info:
        bvh.load(tmp_path)
    assert info.value.line is None
    with pytest.raises(bvh.BVHError, match="cannot open"):
        bvh.load(str(tmp_path / "nul\x00byte.bvh"))


def _same(a, b):
    assert a.skeleton.names == b.skeleton.names
    assert a.skeleton.channels == b.skeleton.channels
    np.testing.assert_array_equal(a.skeleton.parents, b.skeleton.parents)
    np.testing.assert_array_equal(a.skeleton.offsets, b.skeleton.offsets)
    np.testing.assert_array_equal(a.skeleton.end_offsets, b.skeleton.end_offsets)
    assert a.frame_time == b.frame_time
    np.testing.assert_array_equal(a.translations, b.translations)
    np.testing.assert_array_equal(a.euler, b.euler)


def _sci(line):
    return " ".join(f"{float(v):.15E}" for v in line.split()) + "\n"


GOOD = [
    ("CRLF", lambda L: "".join(L).replace("\n", "\r\n")),
    ("CR only", lambda L: "".join(L).replace("\n", "\r")),
    ("tabs", lambda L: "".join(L).replace("  ", "\t").replace(" ", "\t")),
    ("multiple spaces", lambda L: "".join(L).replace(" ", "   ")),
    ("scientific notation", lambda L: "".join(L[:134] + [_sci(row) for row in L[134:]])),
    ("blank lines among rows", lambda L: "".join(L[:134] + ["\n", " \t \n"] + [r + "\n" for r in L[134:]])),
    ("'{' on every ROOT, JOINT and End Site line", lambda L: re.sub(r"\n[ \t]*\{\n", " {\n", "".join(L))),
    ("'{' on the JOINT line", lambda L: "".join(L).replace("JOINT Hips\n  {\n", "JOINT Hips {\n")),
    ("'Frames :' with a space", lambda L: _edit(L, {133: "Frames : 20\n", 134: "Frame Time :\t0.0333333\n"})),
    ("UTF-8 byte order mark", lambda L: "\ufeff" + "".join(L)),
    ("trailing whitespace everywhere", lambda L: "".join(line.replace("\n", "  \t\n") for line in L)),
]


@pytest.mark.parametrize("make", [case[1] for case in GOOD], ids=[case[0] for case in GOOD])
def test_accepted_variant_loads_the_same_numbers(tmp_path, lines, original, make):
    content = make(lines)
    assert content != "".join(lines)
    _same(_load(tmp_path, content), original)


def test_frames_zero_with_trailing_whitespace(tmp_path, lines, original):
    motion = _load(tmp_path, "".join(lines[:132]) + "Frames: 0 \t \nFrame Time: 0.0333333\n  \n")
    assert motion.num_frames == 0
    assert motion.skeleton.num_joints == 22
    assert motion.translations.shape == (0, 22, 3) and motion.euler.shape == (0, 22, 3)
    assert motion.global_positions().shape == (0, 22, 3)
    np.testing.assert_array_equal(motion.skeleton.offsets, original.skeleton.offsets)


def test_single_row(tmp_path, lines, original):
    motion = _load(tmp_path, _edit(lines[:135], _frames(1)))
    assert motion.num_frames == 1
    np.testing.assert_array_equal(motion.euler[0], original.euler[0])
    np.testing.assert_array_equal(motion.translations[0], original.translations[0])


def test_more_rows_than_declared_warns_and_keeps_all(tmp_path, lines, original):
    path = tmp_path / "extra.bvh"
    path.write_text(_edit(lines, _frames(0)))
    with pytest.warns(bvh.BVHWarning, match="declares 0 frames but 20 rows"):
        motion = bvh.load(path)
    assert motion.num_frames == 20 and len(motion.warnings) == 1


def test_last_row_without_line_break_warns(tmp_path, lines, original):
    path = tmp_path / "cut.bvh"
    path.write_text("".join(lines).rstrip("\n"))
    with pytest.warns(bvh.BVHWarning, match="no line break"):
        motion = bvh.load(path)
    _same(motion, original)


def test_one_channel_skeleton(tmp_path):
    # np.loadtxt returns one column here; one row of one value is the smallest case of all
    text = "HIERARCHY\nROOT only\n{\n OFFSET 1 2 3\n CHANNELS 1 Yrotation\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n"
    motion = _load(tmp_path, text + "10\n20\n-30.5\n")
    np.testing.assert_array_equal(motion.euler[:, 0], [[10, 0, 0], [20, 0, 0], [-30.5, 0, 0]])  # Y first
    np.testing.assert_array_equal(motion.translations[:, 0], [[1, 2, 3]] * 3)
    assert motion.rotation_orders == ["YXZ"]
    one = _load(tmp_path, text.replace("Frames: 3", "Frames: 1") + "7\n", "one.bvh")
    np.testing.assert_array_equal(one.euler, [[[7, 0, 0]]])
    assert _error(tmp_path, text + "10\n20 21\n30\n").line == 11
