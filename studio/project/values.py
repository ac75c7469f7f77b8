"""Checkers for the values of project fields.

A checker is called as ``check(value, at)``, where ``at`` is the field path (``motions[3].trim``); it
returns the value in its stored form (tuples for pairs, plain ints and floats) or raises `ProjectError`
naming ``at``. The same checkers read the file and guard every edit, so both refuse the same values.
"""
from __future__ import annotations

import json
import math
import numbers
from collections.abc import Callable, Sequence
from datetime import datetime
from pathlib import PurePosixPath, PureWindowsPath
from typing import Any, NoReturn

from studio.json_reading import MAX_DEPTH
from studio.model.selection import BASES
from studio.motion.roles import ROLES
from studio.motion.units import KNOWN_UNITS
from studio.runtime.calibration import Calibration

from .errors import ProjectError

Checker = Callable[[Any, str], Any]

POSE_DOFS = ("right_x", "right_y", "right_z", "right_index", "right_middle", "right_ring")
"""Hand DOFs that drive pose-control components (METHOD.md §2, §5)."""
ACTION_DOFS = ("left_index", "left_middle", "left_ring")
"""Hand DOFs that drive the key-pose components of the current action model."""
SELECTION_BASES = tuple(BASES)
"""Names of the radial basis functions B of the selection space (METHOD.md §7, Eq. 9)."""


def sub(at: str, key: str) -> str:
    """The path of field ``key`` inside the object at ``at``."""
    return f"{at}.{key}" if at else key


def describe(value: Any) -> str:
    """A value as the error message shows it: JSON where possible, cut to 60 characters."""
    try:
        text = json.dumps(value, ensure_ascii=False)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def check_nesting(value: Any, at: str, limit: int = MAX_DEPTH) -> None:
    """Refuse lists and objects nested deeper than ``limit`` (walked without recursion, so the
    checkers, copies and writers that recurse afterwards stay far from Python's limit)."""
    stack = [(value, at, 0)]
    while stack:
        value, at, depth = stack.pop()
        if isinstance(value, (dict, list, tuple)):
            if depth == limit:
                raise ProjectError(f"nested deeper than {limit} lists and objects", field=at)
            items = value.items() if isinstance(value, dict) else enumerate(value)
            stack.extend((v, sub(at, str(k)) if isinstance(value, dict) else f"{at}[{k}]", depth + 1)
                         for k, v in items)


def fail(at: str, expected: str, value: Any) -> NoReturn:
    raise ProjectError(f"expected {expected}, found {describe(value)}", field=at)


class Scalar:
    """A checker of one value: ``convert`` returns the stored form or raises TypeError/ValueError."""

    def __init__(self, expected: str, convert: Callable[[Any], Any]) -> None:
        self.expected = expected
        self.convert = convert

    def __call__(self, value: Any, at: str) -> Any:
        try:
            return self.convert(value)
        except (TypeError, ValueError, OverflowError):  # OverflowError: an int too large for a float
            fail(at, self.expected, value)


def _bound(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    if low is not None and high is not None:
        return f"in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    if low is not None:
        return f"{'>' if low_open else '>='} {low:g}"
    return ""


def _in_bounds(x: float, low, high, low_open, high_open) -> bool:
    above = low is None or (x > low if low_open else x >= low)
    below = high is None or (x < high if high_open else x <= high)
    return above and below


def number(low=None, high=None, *, low_open=False, high_open=False) -> Scalar:
    """A finite real number within the bounds. An integer stays an int (50 is written back as 50); any
    other number becomes a float of at most 12 significant digits (0.1 + 0.2 is written 0.3)."""

    def convert(value):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError
        x = float(value)
        if not math.isfinite(x) or not _in_bounds(x, low, high, low_open, high_open):
            raise ValueError
        return int(value) if isinstance(value, numbers.Integral) else float(f"{x:.12g}")

    return Scalar(f"a number {_bound(low, high, low_open, high_open)}".strip(), convert)


def integer(low=None, high=None) -> Scalar:
    """An integer (not a bool, not 3.0) within the closed bounds."""

    def convert(value):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise TypeError
        if not _in_bounds(int(value), low, high, False, False):
            raise ValueError
        return int(value)

    return Scalar(f"an integer {_bound(low, high, False, False)}".strip(), convert)


def choice(*options: str) -> Scalar:
    def convert(value):
        if not isinstance(value, str) or value not in options:
            raise ValueError
        return value

    names = ", ".join(json.dumps(o) for o in options)
    return Scalar(names if len(options) == 1 else f"one of {names}", convert)


def any_of(*checkers: Scalar) -> Scalar:
    """The first of ``checkers`` that accepts the value."""

    def convert(value):
        for checker in checkers:
            try:
                return checker.convert(value)
            except (TypeError, ValueError, OverflowError):
                pass
        raise ValueError

    return Scalar(" or ".join(c.expected for c in checkers), convert)


def _null(value):
    if value is not None:
        raise ValueError


def _encodes(value: str) -> bool:
    """Whether UTF-8 can write ``value``: not with a lone surrogate ("\\ud800" in JSON), so such
    text is refused when read or edited rather than when the project is saved."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def _text(value):
    if not isinstance(value, str):
        raise TypeError
    if not _encodes(value):
        raise ValueError
    return value


def _name(value):
    if not _text(value) or value != value.strip():
        raise ValueError
    return value


def _flag(value):
    if not isinstance(value, bool):
        raise TypeError
    return value


def _relative_path(value):
    if not _text(value).strip() or any(len(part.encode()) > 255 for part in PurePosixPath(value).parts):
        # 255 bytes: the longest file name a file system takes (longer ones raise ENAMETOOLONG)
        raise ValueError
    if PurePosixPath(value).is_absolute() or PureWindowsPath(value).is_absolute() or PureWindowsPath(value).drive:
        raise ValueError
    return value


def _pair(value, item: Scalar) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise TypeError
    return tuple(item.convert(v) for v in value)


def _trim(value):
    start, stop = _pair(value, integer(0))
    if start >= stop:
        raise ValueError
    return start, stop


def _position(value):
    return _pair(value, number(-1, 1))


def _iso_time(value):
    datetime.fromisoformat(_text(value))
    return value


null = Scalar("null", _null)
text = Scalar("a string of Unicode text", _text)
name = Scalar("a non-empty string without surrounding spaces", _name)
flag = Scalar("true or false", _flag)
relative_path = Scalar("a path relative to the project folder", _relative_path)
iso_time = Scalar("an ISO 8601 date and time", _iso_time)
frame = integer(0)
trim = Scalar("[start, stop) frames with 0 <= start < stop", _trim)
position = Scalar("[x, y] with x and y in [-1, 1]", _position)
scale = any_of(choice("auto", *KNOWN_UNITS), number(1e-6, 1e6))  # metres per unit: from micrometres to 1000 km
orientation = any_of(choice("auto"), number(-180, 180))
radius = any_of(choice("auto"), number(0, low_open=True))


def list_of(item: Checker, min_len: int = 0, max_len: int | None = None, into: type = list) -> Checker:
    """A JSON list of items each passing ``item``; stored as ``into`` (list or tuple)."""
    if max_len is None:
        size = f"at least {min_len} items" if min_len else "items"
    else:
        size = f"{min_len} to {max_len} items"

    def check(value, at):
        sized = isinstance(value, (list, tuple))
        if not sized or len(value) < min_len or (max_len is not None and len(value) > max_len):
            fail(at, f"a list of {size}", value)
        return into(item(v, f"{at}[{i}]") for i, v in enumerate(value))

    return check


def mapping(value_check: Checker, keys: Sequence[str] | None = None) -> Checker:
    """A JSON object with string keys (only ``keys``, when given) mapped to values passing ``value_check``."""

    def check(value, at):
        if not isinstance(value, dict):
            fail(at, "an object", value)
        result = {}
        for key, item in value.items():
            if not isinstance(key, str) or not key:
                fail(at, "an object with non-empty string keys", value)
            if not _encodes(key):
                fail(at, "an object with keys of Unicode text", key)
            if keys is not None and key not in keys:
                raise ProjectError(f"unknown key, expected one of {', '.join(keys)}", field=sub(at, key))
            result[key] = value_check(item, sub(at, key))
        return dict(sorted(result.items(), key=lambda kv: keys.index(kv[0]) if keys else kv[0]))

    return check


def json_value(value: Any, at: str) -> Any:
    """Any JSON value (objects with string keys, finite numbers, Unicode text), copied."""
    if isinstance(value, dict):
        return mapping(json_value)(value, at)
    if isinstance(value, (list, tuple)):
        return [json_value(v, f"{at}[{i}]") for i, v in enumerate(value)]
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, str):
        return text(value, at)
    return number()(value, at)


def json_object(value: Any, at: str) -> dict[str, Any]:
    """A JSON object of any JSON values, nested at most MAX_DEPTH levels."""
    check_nesting(value, at)
    return mapping(json_value)(value, at)


def calibration(value: Any, at: str) -> dict[str, Any]:
    """The calibration record: a JSON object `Calibration.from_dict` reads (a part it lacks takes
    the default), so a bad one is refused at its field when read, not when the models are built."""
    record = json_object(value, at)
    try:
        Calibration.from_dict(record)
    except (TypeError, ValueError, OverflowError) as error:
        raise ProjectError(f"not a calibration: {error}", field=at) from None
    return record
joint_roles = mapping(name, ROLES)


def take(value: Any, at: str) -> dict[str, Any]:
    """A recorded take: ``file`` (relative path), ``created`` (ISO 8601), ``notes``; other keys kept as they are."""
    record = json_object(value, at)
    for key, check in (("file", relative_path), ("created", iso_time)):
        if key not in record:
            raise ProjectError("missing (required)", field=sub(at, key))
        check(record[key], sub(at, key))
    record.setdefault("notes", "")
    text(record["notes"], sub(at, "notes"))
    return record
