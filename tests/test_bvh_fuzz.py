"""Mutated real BVH files either load (and save/reload to the same numbers) or raise `BVHError`
with a line inside the file: never another exception, never another warning, never a hang."""
import re
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from studio.motion import bvh

from conftest import all_bvh_files

# small real files of different flavours: Bandai LF/tabs, cgspeed 3dsMax CRLF with mixed orders,
# MocapBank CRLF + tabs, Mixamo with colons in names
SOURCES = ["dataset-1_dash_normal_001.bvh", "cmu-3dsmax_131_03.bvh", "test_mocapbank.bvh", "test_freebvh.bvh"]
ROWS_KEPT = 3
_BREAK = re.compile(rb"\r\n|\r|\n")


def _shortened(path) -> bytes:
    """The file's header and first rows, with `Frames:` set to match (so the base loads clean)."""
    lines = path.read_bytes().splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if line.lstrip().startswith(b"Frames"))
    lines[at] = re.sub(rb"\d+", str(ROWS_KEPT).encode(), lines[at], count=1)
    return b"".join(lines[: at + 2 + ROWS_KEPT])


BASES = [_shortened(p) for p in all_bvh_files() if p.name in SOURCES]
INSERTS = [b" ", b"\n", b"\r", b"\t", b"{", b"}", b"-", b".", b"e", b"nan", b"inf", b"1e999", b"\xff",
           b"\x00", b"\xc3", b"JOINT X", b"End Site", b"ROOT", b"MOTION", b"CHANNELS 6", b"OFFSET", b":",
           b"9" * 40, b"\xef\xbb\xbf", "\u2028".encode(), b"Frames: 999999999999999999999"]


@st.composite
def mutated(draw):
    data = bytearray(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["flip", "delete", "insert", "truncate", "duplicate line", "swap tokens"]))
        motion = max(bytes(data).rfind(b"MOTION"), 0)  # half the edits land in the MOTION block
        at = draw(st.integers(0, len(data)) | st.integers(motion, len(data)))
        if kind == "flip" and at < len(data):
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif kind == "delete":
            del data[at: at + draw(st.integers(1, 12))]
        elif kind == "insert":
            data[at:at] = draw(st.sampled_from(INSERTS) | st.binary(min_size=1, max_size=4))
        elif kind == "truncate":
            del data[at:]
        elif kind == "duplicate line":
            lines = bytes(data).splitlines(keepends=True)
            i = draw(st.integers(0, max(len(lines) - 1, 0)))
            data = bytearray(b"".join(lines[: i + 1] + lines[i:]))
        elif kind == "swap tokens":
            parts = re.split(rb"(\s+)", bytes(data))
            words = range(0, len(parts), 2)
            i, j = draw(st.sampled_from(words)), draw(st.sampled_from(words))
            parts[i], parts[j] = parts[j], parts[i]
            data = bytearray(b"".join(parts))
    return bytes(data)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


def test_bases_load_clean(workdir):
    assert len(BASES) == len(SOURCES)
    for k, data in enumerate(BASES):
        (workdir / f"base{k}.bvh").write_bytes(data)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert bvh.load(workdir / f"base{k}.bvh").num_frames == ROWS_KEPT


def _check_error(err, data):
    """Every error names a line of the file; a decoding error names the line of the bad byte."""
    if not data.strip(b"\xef\xbb\xbf"):
        assert err.line is None and err.message == "the file is empty"
        return
    assert err.line is not None and 1 <= err.line <= len(_BREAK.findall(data)) + 1, str(err)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        if err.message.startswith("not UTF-8"):
            assert err.line == len(_BREAK.findall(data, 0, exc.start)) + 1, str(err)
    else:
        assert "UTF-8" not in err.message, str(err)


def _by_parent(skeleton):
    order = np.argsort(skeleton.end_sites, kind="stable")
    return skeleton.end_sites[order], skeleton.end_offsets[order]


@settings(max_examples=150, deadline=1000, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=mutated())
def test_mutated_file_loads_or_raises_bvherror(workdir, data):
    path = workdir / "mutant.bvh"
    path.write_bytes(data)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning but BVHWarning fails the test
        warnings.simplefilter("ignore", bvh.BVHWarning)
        try:
            motion = bvh.load(path)
        except bvh.BVHError as err:
            _check_error(err, data)
            return
        skeleton = motion.skeleton
        frames, joints = motion.num_frames, skeleton.num_joints
        assert motion.translations.shape == motion.euler.shape == (frames, joints, 3)
        assert np.isfinite(motion.translations).all() and np.isfinite(motion.euler).all()
        bvh.save(motion, workdir / "again.bvh")
        again = bvh.load(workdir / "again.bvh")
    assert again.skeleton.names == skeleton.names and again.skeleton.channels == skeleton.channels
    np.testing.assert_array_equal(again.skeleton.parents, skeleton.parents)
    assert again.frame_time == motion.frame_time and again.num_frames == frames
    np.testing.assert_allclose(again.translations, motion.translations, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(again.euler, motion.euler, rtol=1e-8, atol=1e-12)
    (ends, offsets), (ends2, offsets2) = _by_parent(skeleton), _by_parent(again.skeleton)
    np.testing.assert_array_equal(ends2, ends)
    np.testing.assert_allclose(offsets2, offsets, rtol=1e-8, atol=1e-12)
