"""Leap Motion / Ultraleap JSON frames -> HandFrame (no SDK needed; pure parsing).

Reads the frame objects of the Leap WebSocket protocol v6 (also used by the Ultraleap Tracking
WebSocket): `timestamp` in µs, `hands[]` (`id`, `type` "left"/"right", `palmPosition` mm,
`confidence`), `pointables[]` (`handId`, `type` 0 thumb .. 4 pinky, `mcpPosition`,
`pipPosition`, `dipPosition`, `tipPosition`). Sources: LeapJS Playback recordings
({"metadata": ..., "frames": [...]}, plain `.json` or LZString-base64 `.json.lz`), live
WebSocket messages (one JSON text each; the `{"serviceVersion": ..., "version": 6}` greeting and
`event` messages are skipped), or a `.jsonl` capture of such messages, one per line.

Bad input inside a stream never raises: a malformed message or frame (also JSON nested past
Python's limit, or a number too large for a float), a hand with NaN or absurd values (beyond
±hands.MAX_VALUE) or missing fingers, a second hand of the same side are counted in ParseStats
and skipped (the frame keeps its other hand). Only a file that is not a recording at all raises LeapFormatError.
"""
from __future__ import annotations

import json
import math
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from studio import json_reading
from studio.runtime.hands import JOINTS, SIDES, HandFrame, HandState

_JOINT_KEYS = tuple(f"{joint}Position" for joint in JOINTS)


class LeapFormatError(ValueError):
    """A file that cannot be read as a Leap recording at all."""


@dataclass
class ParseStats:
    """Counts of what parsing saw and skipped."""

    messages: int = 0  # objects or texts offered
    frames: int = 0  # frames returned
    skipped: int = 0  # non-frame messages: greeting, events
    malformed: int = 0  # messages or frames that could not be read
    hands: int = 0  # hands returned
    nan_hands: int = 0  # hands dropped for NaN, infinite or absurd values (hands.MAX_VALUE)
    bad_hands: int = 0  # hands dropped as malformed or with fingers missing
    duplicate_hands: int = 0  # a second hand of a side already seen in the frame
    missing_left: int = 0  # frames returned without a left hand
    missing_right: int = 0  # frames returned without a right hand


def _vector(value) -> np.ndarray:
    array = np.array(value, dtype=float)
    if array.shape != (3,):
        raise ValueError("not a 3-vector")
    return array


def _parse_hand(hand: dict, fingers: dict[int, dict]) -> HandState:
    """ValueError / KeyError / TypeError for a malformed hand, NaNs passed through."""
    joints = np.array([[_vector(fingers[f][key]) for key in _JOINT_KEYS] for f in range(5)])
    return HandState(
        palm_position=_vector(hand["palmPosition"]),
        confidence=float(hand.get("confidence", 1.0)),
        finger_joints=joints,
    )


def parse_frame(obj, stats: ParseStats | None = None) -> HandFrame | None:
    """One decoded frame object -> HandFrame, or None (counted in stats) for a non-frame."""
    stats = stats if stats is not None else ParseStats()
    stats.messages += 1
    if not isinstance(obj, dict):
        stats.malformed += 1
        return None
    if "timestamp" not in obj:
        if "serviceVersion" in obj or "version" in obj or "event" in obj:
            stats.skipped += 1
        else:
            stats.malformed += 1
        return None
    try:
        timestamp = float(obj["timestamp"]) / 1e6
        hands = obj.get("hands", [])
        pointables = obj.get("pointables", [])
        if not (math.isfinite(timestamp) and isinstance(hands, list) and isinstance(pointables, list)):
            raise ValueError("bad frame")
    except (TypeError, ValueError, OverflowError):  # OverflowError: an integer too large for a float
        stats.malformed += 1
        return None
    fingers: dict[object, dict[int, dict]] = defaultdict(dict)
    for pointable in pointables:
        if isinstance(pointable, dict) and pointable.get("type") in range(5):
            try:
                fingers[pointable.get("handId")][int(pointable["type"])] = pointable
            except TypeError:  # an unhashable handId: its hand finds no fingers
                continue
    found: dict[str, HandState] = {}
    for hand in hands:
        try:
            side = hand["type"]
            if side not in SIDES:
                raise ValueError(f"hand type {side!r}")
            state = _parse_hand(hand, fingers[hand.get("id")])
        except (KeyError, TypeError, ValueError, OverflowError):
            stats.bad_hands += 1
            continue
        if not state.is_valid():
            stats.nan_hands += 1
        elif side in found:
            stats.duplicate_hands += 1
        else:
            found[side] = state
    stats.frames += 1
    stats.hands += len(found)
    stats.missing_left += "left" not in found
    stats.missing_right += "right" not in found
    return HandFrame(timestamp, left=found.get("left"), right=found.get("right"))


def parse_message(text: str | bytes, stats: ParseStats | None = None) -> HandFrame | None:
    """One WebSocket message (JSON text) -> HandFrame, or None for a greeting, event or bad text."""
    try:
        obj = json.loads(text)
    except (ValueError, TypeError, RecursionError):  # JSONDecodeError, UnicodeDecodeError: ValueErrors
        stats = stats if stats is not None else ParseStats()
        stats.messages += 1
        stats.malformed += 1
        return None
    return parse_frame(obj, stats)


def _decode_lz(path: Path) -> str:
    try:
        import lzstring
    except ImportError:
        raise LeapFormatError(
            f"{path}: reading .json.lz needs the optional package lzstring "
            "(pip install lzstring), or read the decoded .json beside it"
        ) from None
    text = lzstring.LZString().decompressFromBase64(path.read_text(encoding="ascii").strip())
    if not text:
        raise LeapFormatError(f"{path}: not LZString base64 data")
    return text


def read_recording(path: str | Path) -> tuple[list[HandFrame], ParseStats]:
    """A recording file -> (frames in file order, stats).

    `.json`: a LeapJS Playback recording {"metadata": ..., "frames": [frame, ...]} (or a bare
    list of frames); `.json.lz`: the same, LZString-base64 compressed (needs lzstring);
    `.jsonl`: WebSocket messages, one per line. LeapFormatError if the file is none of these.
    """
    path = Path(path)
    stats = ParseStats()
    if path.suffix == ".jsonl":  # each line a message, bytes as they came (a bad one is counted)
        with path.open("rb") as handle:
            frames = [parse_message(line, stats) for line in handle if line.strip()]
        return [f for f in frames if f is not None], stats
    try:
        text = _decode_lz(path) if path.suffix == ".lz" else json_reading.decode(path.read_bytes())
        document = json_reading.loads(text)
    except ValueError as error:
        if isinstance(error, LeapFormatError):
            raise
        raise LeapFormatError(f"{path}: {error}") from None
    objects = document.get("frames") if isinstance(document, dict) else document
    if not isinstance(objects, list):
        raise LeapFormatError(f"{path}: no list of frames")
    if objects and isinstance(objects[0], list):
        raise LeapFormatError(f"{path}: packed LeapJS Playback recordings are not supported")
    frames = [parse_frame(obj, stats) for obj in objects]
    return [f for f in frames if f is not None], stats
