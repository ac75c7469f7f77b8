"""BVH motion files: read and write.

Position channels on a joint *replace* that component of its OFFSET (as Blender and bvhio read
them). The MOTION block is parsed by one vectorised numpy call streaming from the file; only when
that call fails does a line-by-line scan run, to name the line and what was wrong with it. Numbers
use the syntax np.loadtxt reads (decimal, optional exponent), and must be finite and within
±MAX_VALUE; counts are whole numbers (at most 6 channels a joint, MAX_FRAMES frames). Reading and writing are
iterative and linear in the file's size, whatever its depth or line lengths.
"""
from __future__ import annotations

import io
import math
import os
import re
import warnings
from collections import deque
from pathlib import Path

import numpy as np

from .motion import Motion
from .skeleton import POSITION_CHANNELS, ROTATION_CHANNELS, Skeleton

KNOWN_CHANNELS = POSITION_CHANNELS + ROTATION_CHANNELS
# one way to match each number, so a long token that fails does not backtrack quadratically
_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
_COUNT = re.compile(r"\d+", re.ASCII)
_LINE_BREAK = re.compile(rb"\r\n|\r|\n")
MAX_VALUE = 1e12  # no real offset, position (cm, inches) or angle (degrees) comes near
MAX_FRAMES = 10**9  # counts are checked by their digits first: int() refuses past 4300 of them


class BVHError(ValueError):
    """A BVH file that cannot be read: names the file, the line and what was expected."""

    def __init__(self, path, line: int | None, message: str):
        self.path, self.line, self.message = str(path), line, message
        where = f"{self.path}, line {line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


class BVHWarning(UserWarning):
    """A problem in a BVH file that did not stop reading it."""


def _finite(text: str, what: str) -> float:
    """`text` as a finite float; ValueError saying what was expected otherwise."""
    if not _NUMBER.fullmatch(text) and text.lstrip("+-").lower() not in ("nan", "inf", "infinity"):
        raise ValueError(f"expected {what}, found {_short(text)}")
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"expected {what}, found {_short(text)}, which is not finite")
    if abs(value) > MAX_VALUE:
        raise ValueError(f"expected {what}, found {_short(text)}, beyond ±{MAX_VALUE:g}")
    return value


def _short(text: str) -> str:
    """`text` quoted, cut to 40 characters (a 5,000-digit token is not worth printing)."""
    return repr(text) if len(text) <= 40 else f"{text[:20]!r}…({len(text)} characters)"


def _not_utf8(path) -> BVHError:
    """The error for a file that does not decode: the line of its first bad byte."""
    data = Path(path).read_bytes()
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = len(_LINE_BREAK.findall(data, 0, exc.start)) + 1
        return BVHError(path, line, f"not UTF-8 text (byte {data[exc.start]:#04x})")
    return BVHError(path, None, "not UTF-8 text")


class _Header:
    """Token stream over the HIERARCHY part of a file, keeping line numbers."""

    def __init__(self, path, stream):
        self.path, self.stream = path, stream
        self.line_no = 0
        self.tokens: deque[str] = deque()
        self.token_line = 0

    def _fill(self) -> bool:
        while not self.tokens:
            line = self.stream.readline()
            if not line:
                return False
            self.line_no += 1
            self.tokens = deque(line.split())
        self.token_line = self.line_no
        return True

    def error(self, message: str) -> BVHError:
        return BVHError(self.path, self.token_line or self.line_no or None, message)

    def _end_of_file(self, expected: str) -> BVHError:
        if self.line_no == 0:
            return BVHError(self.path, None, "the file is empty")
        return BVHError(self.path, self.line_no, f"unexpected end of file, expected {expected}")

    def next(self, expected: str) -> str:
        if not self._fill():
            raise self._end_of_file(expected)
        return self.tokens.popleft()

    def keyword(self, word: str) -> None:
        token = self.next(repr(word))
        if token != word:
            raise self.error(f"expected {word!r}, found {_short(token)}")

    def number(self, what: str) -> float:
        token = self.next(what)
        try:
            return _finite(token, what)
        except ValueError as exc:
            raise self.error(str(exc)) from None

    def count(self, what: str, most: int) -> int:
        token = self.next(what)
        if not _COUNT.fullmatch(token):
            raise self.error(f"expected {what} (a whole number), found {_short(token)}")
        digits = token.lstrip("0") or "0"
        if len(digits) > len(str(most)) or int(digits) > most:
            shown = digits if len(digits) <= 40 else f"a {len(digits)}-digit number"
            raise self.error(f"expected {what} of at most {most}, found {shown}")
        return int(digits)

    def offset(self) -> list[float]:
        self.keyword("OFFSET")
        return [self.number("an OFFSET value") for _ in range(3)]

    def rest_of_line(self) -> list[str]:
        rest, self.tokens = list(self.tokens), deque()
        return rest


def _read_hierarchy(header: _Header) -> Skeleton:
    names, parents, offsets, channels, end_sites, end_offsets = [], [], [], [], [], []
    seen: set[str] = set()
    header.keyword("HIERARCHY")
    stack: list[int] = []  # the open joints, innermost last
    while True:
        expected = "JOINT, End Site or '}'" if stack else ("MOTION" if names else "ROOT")
        token = header.next(expected)
        if token in ("ROOT", "JOINT"):
            if (token == "ROOT") != (not stack):
                raise header.error("ROOT only at top level, JOINT only inside a joint")
            name_tokens = header.rest_of_line()
            if name_tokens[-1:] == ["{"]:
                name_tokens.pop()
                header.tokens = deque(["{"])
            if not name_tokens:
                raise header.error(f"expected a joint name after {token}")
            name = " ".join(name_tokens)
            if name in seen:
                raise header.error(f"duplicate joint name {_short(name)}")
            seen.add(name)
            header.keyword("{")
            parents.append(stack[-1] if stack else -1)
            names.append(name)
            offsets.append(header.offset())
            header.keyword("CHANNELS")
            count = header.count("a channel count", 6)
            joint_channels = tuple(header.rest_of_line())
            if len(joint_channels) != count:
                raise header.error(f"CHANNELS declares {count} channels but lists {len(joint_channels)}")
            unknown = [ch for ch in joint_channels if ch not in KNOWN_CHANNELS]
            if unknown:
                raise header.error(f"unknown channel {_short(unknown[0])}, expected one of {', '.join(KNOWN_CHANNELS)}")
            if len(set(joint_channels)) != count:
                raise header.error(f"repeated channel in {' '.join(joint_channels)}")
            channels.append(joint_channels)
            stack.append(len(names) - 1)
        elif token == "End" and stack:
            header.keyword("Site")
            header.keyword("{")
            end_sites.append(stack[-1])
            end_offsets.append(header.offset())
            header.keyword("}")
        elif token == "}":
            if not stack:
                raise header.error("unmatched '}'")
            stack.pop()
        elif token == "MOTION" and names:
            if stack:
                raise header.error(f"missing '}}' to close joint {_short(names[stack[-1]])} before MOTION")
            break
        else:
            raise header.error(f"expected {expected}, found {_short(token)}")
    return Skeleton(
        names=names,
        parents=np.asarray(parents, dtype=int),
        offsets=np.asarray(offsets, dtype=np.float64).reshape(-1, 3),
        channels=channels,
        end_sites=np.asarray(end_sites, dtype=int),
        end_offsets=np.asarray(end_offsets, dtype=np.float64).reshape(-1, 3),
    )


def _label(header: _Header, word: str) -> None:
    """`word:`, also written with a space before the colon."""
    token = header.next(f"'{word}:'")
    if token == word:
        header.keyword(":")
    elif token != f"{word}:":
        raise header.error(f"expected '{word}:', found {_short(token)}")


def _read_motion_header(header: _Header) -> tuple[int, float]:
    _label(header, "Frames")
    frames = header.count("a frame count", MAX_FRAMES)
    header.keyword("Frame")
    _label(header, "Time")
    frame_time = header.number("a frame time")
    if frame_time <= 0:
        raise header.error(f"expected a positive frame time, found {frame_time:g}")
    if header.tokens:
        raise header.error(f"unexpected {_short(header.tokens[0])} after the frame time")
    return frames, frame_time


def _data_lines(path, first_line: int):
    """(line number, line) of each non-blank line from `first_line` on (error paths only)."""
    with open(path, encoding="utf-8-sig", newline=None) as f:
        for line_no, line in enumerate(f, start=1):
            if line_no >= first_line and not line.isspace():
                yield line_no, line


def _diagnose_rows(path, first_line: int, num_channels: int) -> BVHError:
    """Scan the MOTION rows line by line to say which one is bad (only after a failed parse)."""
    for line_no, line in _data_lines(path, first_line):
        values = line.split()
        if len(values) != num_channels:
            cut = "" if line.endswith("\n") else "; the file ends inside this row"
            return BVHError(path, line_no, f"expected {num_channels} values, found {len(values)}{cut}")
        for column, text in enumerate(values, start=1):
            try:
                _finite(text, "a number")
            except ValueError as exc:
                return BVHError(path, line_no, f"value {column}: {exc}")
    return BVHError(path, None, "the MOTION block could not be read")


def _has_rows(stream) -> bool:
    """Whether anything but white space follows in `stream`; its position is kept. (np.loadtxt
    warns on no data, and silencing that with catch_warnings is not thread-safe: files are read
    on the build thread while the UI thread warns of edits outside commands.)"""
    start = stream.tell()
    while chunk := stream.read(1 << 16):
        if chunk.strip():
            stream.seek(start)
            return True
    return False


def _read_rows(path, stream, first_line: int, num_channels: int) -> np.ndarray:
    if not _has_rows(stream):
        return np.zeros((0, num_channels))
    try:
        rows = np.loadtxt(stream, dtype=np.float64, comments=None, ndmin=2)
    except UnicodeDecodeError:
        raise
    except ValueError:
        raise _diagnose_rows(path, first_line, num_channels) from None
    if rows.size == 0:
        return np.zeros((0, num_channels))
    if rows.shape[1] != num_channels or not (np.abs(rows) <= MAX_VALUE).all():  # NaN fails too
        raise _diagnose_rows(path, first_line, num_channels)
    return rows


def _ends_with_line_break(path) -> bool:
    with open(path, "rb") as f:
        f.seek(-1, os.SEEK_END)
        return f.read(1) in (b"\n", b"\r")


def _open(path: Path):
    try:
        return open(path, encoding="utf-8-sig", newline=None)
    except (OSError, ValueError) as exc:
        raise BVHError(path, None, f"cannot open: {getattr(exc, 'strerror', None) or exc}") from None


def frame_count(path: str | os.PathLike) -> int:
    """How many frames `load` reads from the file: its non-blank lines after the MOTION header, not
    parsed (a quick check of marks against a motion's length). BVHError where the header is bad."""
    path = Path(path)
    with _open(path) as stream:
        header = _Header(path, stream)
        try:
            _read_hierarchy(header)
            _read_motion_header(header)
            return sum(1 for line in stream if not line.isspace())
        except UnicodeDecodeError:
            raise _not_utf8(path) from None


def load(path: str | os.PathLike) -> Motion:
    """Read a BVH file into a `Motion`; raises `BVHError` for any file it cannot read."""
    path = Path(path)
    with _open(path) as stream:
        header = _Header(path, stream)
        try:
            skeleton = _read_hierarchy(header)
            declared, frame_time = _read_motion_header(header)
            first_line = header.line_no + 1
            rows = _read_rows(path, stream, first_line, skeleton.num_channels)
        except UnicodeDecodeError:
            raise _not_utf8(path) from None

    found = rows.shape[0]
    if found < declared:
        last_line = max((n for n, _ in _data_lines(path, first_line)), default=first_line - 1)
        raise BVHError(
            path, last_line + 1,
            f"truncated: the header declares {declared} frames but the file ends after {found} rows",
        )
    problems = []
    if found > declared:
        problems.append(f"the header declares {declared} frames but {found} rows are present; all rows were read")
    if found and not _ends_with_line_break(path):
        problems.append("the last row has no line break: the file may be cut short")
    for problem in problems:
        warnings.warn(f"{path}: {problem}", BVHWarning, stacklevel=2)
    translations, euler = _split_channels(skeleton, rows)
    return Motion(skeleton, translations, euler, frame_time, problems)


def _channel_index(skeleton: Skeleton) -> tuple[list[int], list[int], list[int], list[int]]:
    """Row columns of the position and of the rotation channels, and where each goes in a
    frame's flattened (J*3) translations / euler angles: (pos_cols, pos_at, rot_cols, rot_at)."""
    pos_cols, pos_at, rot_cols, rot_at = [], [], [], []
    column = 0
    for j, joint_channels in enumerate(skeleton.channels):
        order = skeleton.rotation_order(j)
        for ch in joint_channels:
            if ch in POSITION_CHANNELS:
                pos_cols.append(column), pos_at.append(3 * j + "XYZ".index(ch[0]))
            else:
                rot_cols.append(column), rot_at.append(3 * j + order.index(ch[0]))
            column += 1
    return pos_cols, pos_at, rot_cols, rot_at


def _split_channels(skeleton: Skeleton, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows (F, C) -> translations and euler angles (F, J, 3) by one column gather; channels
    a joint lacks then get its offset, or a zero angle."""
    pos_cols, pos_at, rot_cols, rot_at = _channel_index(skeleton)
    frames, joints = rows.shape[0], skeleton.num_joints
    index = np.zeros(6 * joints, dtype=int)
    carried = np.concatenate([np.asarray(pos_at, dtype=int), 3 * joints + np.asarray(rot_at, dtype=int)])
    index[carried] = pos_cols + rot_cols
    block = np.take(rows, index, axis=1) if rows.shape[1] else np.zeros((frames, 6 * joints))
    constant = np.setdiff1d(np.arange(6 * joints), carried)
    block[:, constant] = np.append(skeleton.offsets.reshape(-1), np.zeros(3 * joints))[constant]
    return block[:, : 3 * joints].reshape(frames, joints, 3), block[:, 3 * joints:].reshape(frames, joints, 3)


def _join_channels(motion: Motion) -> np.ndarray:
    pos_cols, pos_at, rot_cols, rot_at = _channel_index(motion.skeleton)
    rows = np.empty((motion.num_frames, motion.skeleton.num_channels))
    rows[:, pos_cols] = motion.translations.reshape(motion.num_frames, -1)[:, pos_at]
    rows[:, rot_cols] = motion.euler.reshape(motion.num_frames, -1)[:, rot_at]
    return rows


def _format_offset(values) -> str:
    return " ".join(f"{v:.9g}" for v in values)


_MAX_INDENT = 32  # levels: deeper joints are written at this indent, so the text stays linear in depth


def dumps(motion: Motion) -> str:
    """The BVH text of a motion (hierarchy, channel orders and values as held); iterative and
    linear in the skeleton's size, whatever its depth."""
    skeleton = motion.skeleton
    children: list[list[int]] = [[] for _ in skeleton.names]
    sites: list[list[int]] = [[] for _ in skeleton.names]
    for j, p in enumerate(skeleton.parents.tolist()):
        if p >= 0:
            children[p].append(j)
    for e, j in enumerate(skeleton.end_sites.tolist()):
        sites[j].append(e)
    out = io.StringIO()
    out.write("HIERARCHY\n")
    # a stack of (joint, depth), or (~joint, depth) for the closing of a joint already written
    stack = [(int(r), 0) for r in reversed(np.flatnonzero(skeleton.parents < 0))]
    while stack:
        j, depth = stack.pop()
        pad = "  " * min(depth, _MAX_INDENT)
        if j < 0:
            for e in sites[~j]:
                out.write(f"{pad}  End Site\n{pad}  {{\n")
                out.write(f"{pad}    OFFSET {_format_offset(skeleton.end_offsets[e])}\n{pad}  }}\n")
            out.write(f"{pad}}}\n")
            continue
        keyword = "ROOT" if skeleton.parents[j] < 0 else "JOINT"
        out.write(f"{pad}{keyword} {skeleton.names[j]}\n{pad}{{\n")
        out.write(f"{pad}  OFFSET {_format_offset(skeleton.offsets[j])}\n")
        out.write(f"{pad}  CHANNELS {len(skeleton.channels[j])} {' '.join(skeleton.channels[j])}".rstrip() + "\n")
        stack.append((~j, depth))
        stack.extend((c, depth + 1) for c in reversed(children[j]))
    out.write(f"MOTION\nFrames: {motion.num_frames}\nFrame Time: {float(motion.frame_time)!r}\n")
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
