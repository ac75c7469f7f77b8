"""BVH: real files cut to a few rows, mutated; loaded files must read back the same numbers and give
finite joint positions, refused ones raise `BVHError` at a line inside the file."""
from __future__ import annotations

import random
import re
import warnings
from pathlib import Path

import numpy as np

from studio.motion import bvh

from . import LOADED, REFUSED
from .mutate import GARBAGE, mutate_bytes, mutate_number

# small real files of different flavours: Bandai LF/tabs, cgspeed 3dsMax CRLF with mixed orders,
# MocapBank CRLF + tabs, Mixamo with colons in names
SOURCES = ["dataset-1_dash_normal_001.bvh", "cmu-3dsmax_131_03.bvh", "test_mocapbank.bvh", "test_freebvh.bvh"]
ROWS_KEPT = 3
INSERTS = GARBAGE + [b" ", b"\n", b"\r", b"\t", b"nan", b"inf", b"1e999", b"JOINT X", b"End Site", b"ROOT",
                     b"MOTION", b"CHANNELS 6", b"OFFSET", b"Frames: 999999999999999999999"]
_BREAK = re.compile(rb"\r\n|\r|\n")


def _shortened(path: Path) -> bytes:
    """The file's header and first rows, with `Frames:` set to match (so the base loads clean)."""
    lines = path.read_bytes().splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if line.lstrip().startswith(b"Frames"))
    lines[at] = re.sub(rb"\d+", str(ROWS_KEPT).encode(), lines[at], count=1)
    return b"".join(lines[: at + 2 + ROWS_KEPT])


def bases(data_dir: Path) -> list[bytes]:
    paths = {p.name: p for p in sorted(data_dir.rglob("*.bvh"))}
    return [_shortened(paths[name]) for name in SOURCES]


def _deep_chain(rng: random.Random, data: bytes) -> bytes:
    """A chain of 10 to 5,000 joints without channels, put before an End Site (rows stay valid)."""
    at = data.find(b"End Site")
    if at < 0:
        return data
    depth = rng.choice([10, 100, 1000, 5000])
    chain = b"".join(b"JOINT deep%d\n{\nOFFSET 0 1 0\nCHANNELS 0\n" % i for i in range(depth))
    return data[:at] + chain + b"}\n" * depth + data[at:]


def mutate(rng: random.Random, data: bytes) -> bytes:
    """1-3 edits: byte-level ones (half of them in the MOTION block), whole lines, tokens, numbers,
    counts, a deep chain, a long line."""
    for _ in range(rng.randint(1, 3)):
        kind = rng.choice(["bytes", "insert", "insert", "line", "swap", "number", "number", "count", "deep",
                           "long line"])
        motion = max(data.rfind(b"MOTION"), 0)
        at = rng.randrange(motion, len(data) + 1) if rng.random() < 0.5 else rng.randrange(len(data) + 1)
        lines = data.splitlines(keepends=True)
        if kind == "bytes":
            data = mutate_bytes(rng, data)
        elif kind == "insert":
            data = data[:at] + rng.choice(INSERTS) + data[at:]
        elif kind == "line" and lines:
            i = rng.randrange(len(lines))
            data = b"".join(lines[:i] + (lines[i:i + 1] if rng.random() < 0.5 else []) + lines[i + 1:])
        elif kind == "swap":
            parts = re.split(rb"(\s+)", data)
            i, j = rng.randrange(0, len(parts), 2), rng.randrange(0, len(parts), 2)
            parts[i], parts[j] = parts[j], parts[i]
            data = b"".join(parts)
        elif kind == "number":
            data = mutate_number(rng, data)
        elif kind == "count":
            data = re.sub(rb"(Frames:|CHANNELS)\s*\d+", lambda m: m[1] + b" " + rng.choice(
                [b"0", b"7", b"4", b"9" * 30, b"9" * 5000, b"-1", b"2"]), data, count=rng.randint(1, 3))
        elif kind == "deep":
            data = _deep_chain(rng, data)
        elif kind == "long line" and lines:
            i = rng.randrange(len(lines))
            data = b"".join(lines[:i] + [lines[i].rstrip(b"\r\n") * rng.choice([100, 5000]) + b"\n"] + lines[i + 1:])
    return data


def _by_parent(skeleton):
    order = np.argsort(skeleton.end_sites, kind="stable")
    return skeleton.end_sites[order], skeleton.end_offsets[order]


def _check_error(err: bvh.BVHError, data: bytes) -> None:
    """Every error names a line of the file; a decoding error names the line of the bad byte."""
    if not data.strip(b"\xef\xbb\xbf"):
        assert err.line is None and err.message == "the file is empty"
        return
    assert err.line is not None and 1 <= err.line <= len(_BREAK.findall(data)) + 1, str(err)
    assert len(err.message) < 400, "the message should cut long tokens"
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        if err.message.startswith("not UTF-8"):
            assert err.line == len(_BREAK.findall(data, 0, exc.start)) + 1, str(err)
    else:
        assert "UTF-8" not in err.message, str(err)


def check(data: bytes, folder: Path) -> str:
    """Load `data` as a BVH file in `folder`: LOADED (finite numbers and positions, saved and read
    back the same) or REFUSED (BVHError at a line of the file); any other warning or error raises."""
    path = folder / "mutant.bvh"
    path.write_bytes(data)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning but BVHWarning is a failure
        warnings.simplefilter("ignore", bvh.BVHWarning)
        try:
            motion = bvh.load(path)
        except bvh.BVHError as err:
            _check_error(err, data)
            return REFUSED
        skeleton = motion.skeleton
        frames, joints = motion.num_frames, skeleton.num_joints
        assert motion.translations.shape == motion.euler.shape == (frames, joints, 3)
        assert np.isfinite(motion.translations).all() and np.isfinite(motion.euler).all()
        assert np.isfinite(motion.global_positions()).all()
        assert bvh.frame_count(path) == frames
        bvh.save(motion, folder / "again.bvh")
        again = bvh.load(folder / "again.bvh")
    assert again.skeleton.names == skeleton.names and again.skeleton.channels == skeleton.channels
    np.testing.assert_array_equal(again.skeleton.parents, skeleton.parents)
    assert again.frame_time == motion.frame_time and again.num_frames == frames
    np.testing.assert_allclose(again.translations, motion.translations, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(again.euler, motion.euler, rtol=1e-8, atol=1e-12)
    (ends, offsets), (ends2, offsets2) = _by_parent(skeleton), _by_parent(again.skeleton)
    np.testing.assert_array_equal(ends2, ends)
    np.testing.assert_allclose(offsets2, offsets, rtol=1e-8, atol=1e-12)
    return LOADED
