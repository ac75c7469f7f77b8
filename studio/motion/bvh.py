"""BVH motion files: read and write.

Position channels on a joint *replace* that component of its OFFSET (as Blender and bvhio read
them). The MOTION block is parsed by one vectorised numpy call streaming from the file; only when
that call fails does a line-by-line scan run, to name the line and what was wrong with it.
"""
from __future__ import annotations

import io
import math
import os
import warnings
from pathlib import Path

import numpy as np

from .motion import Motion
from .skeleton import POSITION_CHANNELS, ROTATION_CHANNELS, Skeleton

KNOWN_CHANNELS = POSITION_CHANNELS + ROTATION_CHANNELS


class BVHError(ValueError):
    """A BVH file that cannot be read: names the file, the line and what was expected."""

    def __init__(self, path, line: int | None, message: str):
        self.path, self.line, self.message = str(path), line, message
        where = f"{self.path}, line {line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


class BVHWarning(UserWarning):
    """A problem in a BVH file that did not stop reading it."""


class _Header:
    """Token stream over the HIERARCHY part of a file, keeping line numbers."""

    def __init__(self, path, stream):
        self.path, self.stream = path, stream
        self.line_no = 0
        self.tokens: list[str] = []
        self.token_line = 0

    def _fill(self) -> bool:
        while not self.tokens:
            line = self.stream.readline()
            if not line:
                return False
            self.line_no += 1
            self.tokens = line.split()
        self.token_line = self.line_no
        return True

    def error(self, message: str) -> BVHError:
        return BVHError(self.path, self.token_line or self.line_no or None, message)

    def next(self, expected: str) -> str:
        if not self._fill():
            raise BVHError(self.path, self.line_no, f"unexpected end of file, expected {expected}")
        return self.tokens.pop(0)

    def peek(self, expected: str) -> str:
        if not self._fill():
            raise BVHError(self.path, self.line_no, f"unexpected end of file, expected {expected}")
        return self.tokens[0]

    def keyword(self, word: str) -> None:
        token = self.next(repr(word))
        if token != word:
            raise self.error(f"expected {word!r}, found {token!r}")

    def number(self, what: str) -> float:
        token = self.next(what)
        try:
            value = float(token)
        except ValueError:
            raise self.error(f"expected {what}, found {token!r}") from None
        if not math.isfinite(value):
            raise self.error(f"expected a finite {what}, found {token!r}")
        return value

    def offset(self) -> list[float]:
        self.keyword("OFFSET")
        return [self.number("an OFFSET value") for _ in range(3)]

    def rest_of_line(self) -> list[str]:
        rest, self.tokens = self.tokens, []
        return rest


def _read_hierarchy(header: _Header):
    names: list[str] = []
    parents: list[int] = []
    offsets: list[list[float]] = []
    channels: list[tuple[str, ...]] = []
    end_sites: list[int] = []
    end_offsets: list[list[float]] = []

    header.keyword("HIERARCHY")
    stack: list[int] = []
    while True:
        token = header.next("ROOT, JOINT, End Site or '}'")
        if token in ("ROOT", "JOINT"):
            if (token == "ROOT") != (not stack):
                raise header.error("ROOT only at top level, JOINT only inside a joint")
            name_tokens = header.rest_of_line()
            if not name_tokens or name_tokens == ["{"]:
                raise header.error(f"expected a joint name after {token}")
            if name_tokens[-1] == "{":
                name_tokens.pop()
                header.tokens = ["{"]
            name = " ".join(name_tokens)
            if name in names:
                raise header.error(f"duplicate joint name {name!r}")
            header.keyword("{")
            parents.append(stack[-1] if stack else -1)
            names.append(name)
            offsets.append(header.offset())
            header.keyword("CHANNELS")
            count = header.number("a channel count")
            if count != int(count) or not 0 <= count <= 6:
                raise header.error(f"expected a channel count from 0 to 6, found {count:g}")
            joint_channels = tuple(header.next("a channel name") for _ in range(int(count)))
            for ch in joint_channels:
                if ch not in KNOWN_CHANNELS:
                    raise header.error(
                        f"unknown channel {ch!r}, expected one of {', '.join(KNOWN_CHANNELS)}"
                    )
            if len(set(joint_channels)) != len(joint_channels):
                raise header.error(f"repeated channel in {' '.join(joint_channels)}")
            channels.append(joint_channels)
            stack.append(len(names) - 1)
        elif token == "End":
            if not stack:
                raise header.error("End Site outside a joint")
            header.keyword("Site")
            header.keyword("{")
            end_sites.append(stack[-1])
            end_offsets.append(header.offset())
            header.keyword("}")
        elif token == "}":
            if not stack:
                raise header.error("unmatched '}'")
            stack.pop()
        elif token == "MOTION" and not stack:
            break
        else:
            expected = "JOINT, End Site or '}'" if stack else "ROOT or MOTION"
            raise header.error(f"expected {expected}, found {token!r}")
    if not names:
        raise header.error("no ROOT joint before MOTION")
    return Skeleton(
        names=names,
        parents=np.asarray(parents, dtype=int),
        offsets=np.asarray(offsets, dtype=np.float64).reshape(-1, 3),
        channels=channels,
        end_sites=np.asarray(end_sites, dtype=int),
        end_offsets=np.asarray(end_offsets, dtype=np.float64).reshape(-1, 3),
    )


def _read_motion_header(header: _Header) -> tuple[int, float]:
    token = header.next("'Frames:'")
    if token == "Frames":
        header.keyword(":")
    elif token != "Frames:":
        raise header.error(f"expected 'Frames:', found {token!r}")
    frames = header.number("a frame count")
    if frames != int(frames) or frames < 0:
        raise header.error(f"expected a whole, non-negative frame count, found {frames:g}")
    header.keyword("Frame")
    token = header.next("'Time:'")
    if token == "Time":
        header.keyword(":")
    elif token != "Time:":
        raise header.error(f"expected 'Time:', found {token!r}")
    frame_time = header.number("a frame time")
    if frame_time <= 0:
        raise header.error(f"expected a positive frame time, found {frame_time:g}")
    if header.tokens:
        raise header.error(f"unexpected {header.tokens[0]!r} after the frame time")
    return int(frames), frame_time


def _diagnose_rows(path, first_line: int, num_channels: int) -> BVHError:
    """Scan the MOTION rows line by line to say which one is bad (only after a failed parse)."""
    with open(path, encoding="utf-8", errors="replace", newline=None) as f:
        for _ in range(first_line - 1):
            f.readline()
        for line_no, line in enumerate(f, start=first_line):
            values = line.split()
            if not values:
                continue
            if len(values) != num_channels:
                return BVHError(path, line_no, f"expected {num_channels} values, found {len(values)}")
            for column, text in enumerate(values, start=1):
                try:
                    value = float(text)
                except ValueError:
                    return BVHError(path, line_no, f"value {column}: expected a number, found {text!r}")
                if not math.isfinite(value):
                    return BVHError(path, line_no, f"value {column}: expected a finite number, found {text!r}")
    return BVHError(path, None, "the MOTION block could not be read")


def _read_rows(path, stream, first_line: int, num_channels: int) -> np.ndarray:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # numpy: "input contained no data"
            rows = np.loadtxt(stream, dtype=np.float64, comments=None, ndmin=2)
    except (ValueError, UnicodeDecodeError):
        raise _diagnose_rows(path, first_line, num_channels) from None
    if rows.size == 0:
        return np.zeros((0, num_channels))
    if rows.shape[1] != num_channels or not np.isfinite(rows).all():
        raise _diagnose_rows(path, first_line, num_channels)
    return rows


def load(path: str | os.PathLike) -> Motion:
    """Read a BVH file into a `Motion`; raises `BVHError` for any file it cannot read."""
    path = Path(path)
    try:
        stream = open(path, encoding="utf-8", newline=None)
    except OSError as exc:
        raise BVHError(path, None, f"cannot open: {exc.strerror or exc}") from None
    with stream:
        header = _Header(path, stream)
        try:
            skeleton = _read_hierarchy(header)
            declared, frame_time = _read_motion_header(header)
        except UnicodeDecodeError:
            raise BVHError(path, header.line_no + 1, "not UTF-8 text") from None
        rows = _read_rows(path, stream, header.line_no + 1, skeleton.num_channels)

    found = rows.shape[0]
    motion_warnings = []
    if found < declared:
        raise BVHError(
            path, header.line_no + found + 1,
            f"truncated: the header declares {declared} frames, only {found} rows are present",
        )
    if found > declared:
        motion_warnings.append(
            f"the header declares {declared} frames but {found} rows are present; all rows were read"
        )
        warnings.warn(f"{path}: {motion_warnings[-1]}", BVHWarning, stacklevel=2)
    translations, euler = _split_channels(skeleton, rows)
    return Motion(skeleton, translations, euler, frame_time, motion_warnings)


def _channel_columns(skeleton: Skeleton):
    """Per joint: (column, axis) of each position channel and of each rotation channel."""
    column = 0
    for j in range(skeleton.num_joints):
        order = skeleton.rotation_order(j)
        positions, rotations = [], []
        for ch in skeleton.channels[j]:
            if ch in POSITION_CHANNELS:
                positions.append((column, "XYZ".index(ch[0])))
            else:
                rotations.append((column, order.index(ch[0])))
            column += 1
        yield j, positions, rotations


def _split_channels(skeleton: Skeleton, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    frames = rows.shape[0]
    translations = np.broadcast_to(skeleton.offsets, (frames,) + skeleton.offsets.shape).copy()
    euler = np.zeros((frames, skeleton.num_joints, 3))
    for j, positions, rotations in _channel_columns(skeleton):
        for column, axis in positions:
            translations[:, j, axis] = rows[:, column]
        for column, axis in rotations:
            euler[:, j, axis] = rows[:, column]
    return translations, euler


def _join_channels(motion: Motion) -> np.ndarray:
    skeleton = motion.skeleton
    rows = np.empty((motion.num_frames, skeleton.num_channels))
    for j, positions, rotations in _channel_columns(skeleton):
        for column, axis in positions:
            rows[:, column] = motion.translations[:, j, axis]
        for column, axis in rotations:
            rows[:, column] = motion.euler[:, j, axis]
    return rows


def _format_offset(values) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def dumps(motion: Motion) -> str:
    """The BVH text of a motion (hierarchy, channel orders and values as held)."""
    skeleton = motion.skeleton
    out = io.StringIO()
    out.write("HIERARCHY\n")
    ends_by_parent: dict[int, list[int]] = {}
    for e, p in enumerate(skeleton.end_sites):
        ends_by_parent.setdefault(int(p), []).append(e)

    def write_joint(j: int, depth: int) -> None:
        pad = "  " * depth
        keyword = "ROOT" if skeleton.parents[j] < 0 else "JOINT"
        out.write(f"{pad}{keyword} {skeleton.names[j]}\n{pad}{{\n")
        out.write(f"{pad}  OFFSET {_format_offset(skeleton.offsets[j])}\n")
        out.write(f"{pad}  CHANNELS {len(skeleton.channels[j])} {' '.join(skeleton.channels[j])}".rstrip() + "\n")
        for c in skeleton.children(j):
            write_joint(c, depth + 1)
        for e in ends_by_parent.get(j, []):
            out.write(f"{pad}  End Site\n{pad}  {{\n")
            out.write(f"{pad}    OFFSET {_format_offset(skeleton.end_offsets[e])}\n{pad}  }}\n")
        out.write(f"{pad}}}\n")

    for root in np.flatnonzero(skeleton.parents < 0):
        write_joint(int(root), 0)
    out.write(f"MOTION\nFrames: {motion.num_frames}\nFrame Time: {motion.frame_time!r}\n")
    rows = _join_channels(motion)
    if rows.size:
        np.savetxt(out, rows, fmt="%.9g", delimiter=" ")
    return out.getvalue()


def save(motion: Motion, path: str | os.PathLike) -> None:
    """Write a motion as BVH, atomically (temporary file beside, fsync, rename)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(dumps(motion))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
