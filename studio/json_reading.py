"""JSON from files anyone may have written (project files, Leap recordings, controls files, hand
streams): every way reading one can fail is a ValueError that says what and where, never a
UnicodeDecodeError without a line, a RecursionError, or the ValueError of int()'s 4,300-digit limit.
"""
from __future__ import annotations

import codecs
import json
import re
from typing import Any

MAX_DIGITS = 100
"""Digits of the longest integer read as an int; a longer one is a `LongInteger`."""
MAX_DEPTH = 64
"""Levels of lists and objects that the nesting errors speak of (studio's files nest a few)."""
_BRACKETS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')  # strings (skipped) and brackets


class LongInteger:
    """An integer literal of more than MAX_DIGITS digits, as `loads` leaves it. It is no number
    (float() and the checkers refuse it with TypeError), so the error names where it was."""

    def __init__(self, literal: str) -> None:
        self.digits = len(literal.lstrip("-"))

    def __repr__(self) -> str:
        return f"a {self.digits}-digit integer"

    def __float__(self) -> float:
        raise ValueError(f"{self!r} is too long for a number")


def _integer(literal: str) -> int | LongInteger:
    return LongInteger(literal) if len(literal.lstrip("-")) > MAX_DIGITS else int(literal)


def decode(raw: bytes) -> str:
    """UTF-8 bytes as text (a BOM is skipped); ValueError naming the bad byte, and its line where
    the bytes hold several (one line of a JSON Lines file is named by its reader)."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        utf16 = raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE))
        what = "UTF-16 text, not UTF-8 (save it as UTF-8)" if utf16 else f"not UTF-8 text (byte {raw[error.start]:#04x})"
        line = raw.count(b"\n", 0, error.start) + 1
        where = f" (line {line})" if b"\n" in raw.rstrip() else ""
        raise ValueError(f"{what}{where}") from None


def loads(text: str) -> Any:
    """``json.loads`` with integers past MAX_DIGITS digits as LongIntegers; ValueError for text
    that is not JSON (with line and column; the column alone for one line, such as a line of a
    JSON Lines file) or nests past what Python can read (with the line)."""
    lines = "\n" in text.rstrip()
    try:
        return json.loads(text, parse_int=_integer)
    except json.JSONDecodeError as error:
        where = f"line {error.lineno}, column {error.colno}" if lines else f"column {error.colno}"
        raise ValueError(f"not valid JSON: {error.msg} ({where})") from None
    except RecursionError:
        where = f" (line {_line_too_deep(text)})" if lines else ""
        raise ValueError(f"not readable: nested deeper than {MAX_DEPTH} lists and objects{where}") from None


def shown(value) -> str:
    """A value read from a file, as the file has it, cut to 60 characters (for error messages)."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):  # a LongInteger, or a nesting json.dumps cannot write
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _line_too_deep(text: str) -> int:
    """The line where brackets outside strings first nest deeper than MAX_DEPTH."""
    depth = 0
    for match in _BRACKETS.finditer(text):
        depth += {"[": 1, "{": 1, "]": -1, "}": -1}.get(match[0], 0)
        if depth > MAX_DEPTH:
            return text.count("\n", 0, match.start()) + 1
    return 1
