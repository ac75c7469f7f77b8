"""Replay of a recorded hand stream at its real speed (or `speed` times it), optionally looped.

Sources: a studio hand stream (JSON Lines written by write_hand_stream, below), or any Leap
recording that studio.runtime.leap.read_recording reads (LeapJS Playback `.json` / `.json.lz`,
`.jsonl` of WebSocket messages).

Studio hand stream, one JSON object per line, UTF-8:
    {"format": "studio.hands", "version": 1}
    {"t": 12.3456, "left": HAND or null, "right": HAND or null}
    ...
with t in seconds (any origin, non-decreasing) and HAND
    {"palm": [x, y, z], "confidence": c, "joints": [[[x, y, z] * 4 (mcp, pip, dip, tip)] * 5]}
or the same with "bends": [thumb, index, middle, ring, pinky] instead of "joints" (devices that
measure bends directly). Positions in device units and Leap axes (studio.runtime.hands).

Timing: frame i of loop cycle c is due (t_i - t_0 + c * period) / speed seconds after start(),
period = the recording's duration plus its median frame interval. Its timestamp is exactly
that time on the device's clock (start time + due time), whatever the thread's jitter, so a
replay feeds an InputPipeline the same frames at the same times every run; `device_time`
keeps the recorded timestamp. Inject `clock` for deterministic tests.
"""
from __future__ import annotations

import json
import math
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from studio import json_reading
from studio.runtime.devices.base import Clock, Device, State
from studio.runtime.hands import SIDES, HandFrame, HandState
from studio.runtime.leap import ParseStats, read_recording

HEADER = {"format": "studio.hands", "version": 1}
_POLL_S = 0.05  # longest wait between looks at the clock (so an injected clock is seen)


class HandStreamError(ValueError):
    """A studio hand stream file that cannot be read; the message names the file and line."""


def _hand_to_dict(hand: HandState | None) -> dict | None:
    if hand is None:
        return None
    data = {"palm": hand.palm_position.tolist(), "confidence": hand.confidence}
    if hand.finger_joints is not None:
        data["joints"] = hand.finger_joints.tolist()
    else:
        data["bends"] = hand.finger_bends.tolist()
    return data


_HAND_FIELDS = {  # a hand's keys: the shape of their nested lists, and what each level holds
    "palm": ((3,), ["numbers"]), "confidence": ((), []), "joints": ((5, 4, 3), ["fingers", "joints", "numbers"]),
    "bends": ((5,), ["numbers"])}


def _misfit(value, shape: tuple[int, ...], words: list[str], where: str) -> str:
    """Empty when `value` is JSON numbers nested as lists of `shape` ((): one number; true and false
    are none); else "where: expected ..., got ..." for its first part that is not."""
    if not shape:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return ""
        return f"{where}: expected a number, got {json_reading.shown(value)}"
    if not isinstance(value, list) or len(value) != shape[0]:
        expected = " of ".join(f"{n} {word}" for n, word in zip(shape, words))
        got = f"a list of {len(value)}" if isinstance(value, list) else json_reading.shown(value)
        return f"{where}: expected {expected}, got {got}"
    return next(filter(None, (_misfit(v, shape[1:], words[1:], f"{where}[{i}]") for i, v in enumerate(value))), "")


def _hand_from_dict(data, side: str) -> HandState | None:
    """A hand of a stream line (null: none); ValueError naming the field and what it must be."""
    if data is None:
        return None
    if not isinstance(data, dict):
        raise ValueError(f"{side}: expected null or an object with palm, confidence and joints or bends, "
                         f"got {json_reading.shown(data)}")
    if set(data) - set(_HAND_FIELDS) or "palm" not in data or ("joints" in data) == ("bends" in data):
        raise ValueError(f"{side}: expected the keys palm, confidence (optional) and joints or bends, "
                         f"got {json_reading.shown(sorted(data))}")
    for name, value in data.items():
        misfit = _misfit(value, *_HAND_FIELDS[name], f"{side}.{name}")
        if misfit:
            raise ValueError(misfit)
    return HandState(data["palm"], data.get("confidence", 1.0), data.get("joints"), data.get("bends"))


def write_hand_stream(path: str | Path, frames: Iterable[HandFrame]) -> int:
    """Write frames as a studio hand stream (format above) -> the number of frames written."""
    count = 0
    with Path(path).open("w", encoding="utf-8") as handle:
        handle.write(json.dumps(HEADER) + "\n")
        for frame in frames:
            line = {"t": frame.timestamp, **{s: _hand_to_dict(frame.hand(s)) for s in SIDES}}
            handle.write(json.dumps(line) + "\n")
            count += 1
    return count


def _is_hand_stream(path: Path) -> bool:
    with path.open("rb") as handle:
        first = handle.readline()
    try:
        return json_reading.loads(first.decode("utf-8")) == HEADER
    except ValueError:
        return False


def read_hand_stream(path: str | Path) -> list[HandFrame]:
    """A studio hand stream -> its frames; HandStreamError naming the line of a bad one."""
    path = Path(path)
    if not _is_hand_stream(path):
        raise HandStreamError(f"{path}:1: not a studio hand stream (expected header {HEADER})")
    frames = []
    with path.open("rb") as handle:
        next(handle)
        for number, line in enumerate(handle, start=2):
            if not line.strip():
                continue
            try:
                data = json_reading.loads(json_reading.decode(line))
                if not isinstance(data, dict) or set(data) - {"t", *SIDES} or "t" not in data:
                    raise ValueError(f"expected an object with t, left and right, got {json_reading.shown(data)}")
                if _misfit(data["t"], (), [], "t") or not math.isfinite(data["t"]):
                    raise ValueError(f"t: expected a finite number of seconds, got {json_reading.shown(data['t'])}")
                frame = HandFrame(float(data["t"]), *(_hand_from_dict(data.get(s), s) for s in SIDES))
            except ValueError as error:
                raise HandStreamError(f"{path}:{number}: {error}") from None
            if frames and frame.timestamp < frames[-1].timestamp:
                raise HandStreamError(f"{path}:{number}: t goes back in time")
            frames.append(frame)
    return frames


def load_stream(path: str | Path) -> tuple[list[HandFrame], ParseStats]:
    """Frames of a studio hand stream or of a Leap recording (see the module docstring)."""
    path = Path(path)
    if path.suffix == ".jsonl" and _is_hand_stream(path):
        frames = read_hand_stream(path)
        return frames, ParseStats(messages=len(frames), frames=len(frames))
    return read_recording(path)


class ReplaySchedule:
    """When each frame of a recording is due, in seconds after the start (see the module doc)."""

    def __init__(self, timestamps: Sequence[float], speed: float = 1.0, loop: bool = False) -> None:
        times = np.asarray(timestamps, dtype=float)
        if times.ndim != 1 or times.size == 0 or not np.isfinite(times).all():
            raise ValueError("a replay needs at least one frame with finite timestamps")
        if (np.diff(times) < 0).any():
            raise ValueError("replay timestamps must not decrease")
        if not (np.isfinite(speed) and speed > 0):
            raise ValueError(f"speed must be > 0, got {speed!r}")
        if loop and times.size < 2:
            raise ValueError("looping needs at least two frames")
        self.offsets = (times - times[0]) / speed  # (F,) due times of the first cycle
        self.period = (
            self.offsets[-1] + np.median(np.diff(self.offsets)) if loop else np.inf
        )
        self.loop = loop
        self._next = 0  # frames handed out, over all cycles

    @property
    def finished(self) -> bool:
        return not self.loop and self._next >= self.offsets.size

    def _due_time(self, n: int) -> float:
        cycle, index = divmod(n, self.offsets.size)
        return cycle * self.period + self.offsets[index] if cycle else self.offsets[index]

    def next_time(self) -> float:
        """Due time of the next frame (inf when finished)."""
        return np.inf if self.finished else self._due_time(self._next)

    def due(self, elapsed: float) -> list[tuple[int, float]]:
        """(frame index, due time) of every frame due by `elapsed`, not handed out before."""
        out = []
        while not self.finished and self._due_time(self._next) <= elapsed:
            out.append((self._next % self.offsets.size, self._due_time(self._next)))
            self._next += 1
        return out


class ReplayDevice(Device):
    """Plays frames (or the file at `source`) as a live device would, on its own thread.

    Status: "connected" while playing, "disconnected" when a recording without loop has ended.
    For a Leap recording, `stats` holds what reading it counted.
    """

    name = "replay"

    def __init__(
        self,
        source: str | Path | Sequence[HandFrame],
        speed: float = 1.0,
        loop: bool = False,
        queue_size: int = 1024,
        clock: Clock = time.monotonic,
    ) -> None:
        super().__init__(queue_size, clock)
        if isinstance(source, (str, Path)):
            self.recording, self.stats = load_stream(source)
        else:
            self.recording = list(source)
        self.speed, self.loop = speed, loop
        ReplaySchedule([f.timestamp for f in self.recording], speed, loop)  # validates

    def _run(self) -> None:
        schedule = ReplaySchedule([f.timestamp for f in self.recording], self.speed, self.loop)
        start = self.clock()
        self._set_state(State.CONNECTED)
        while not self._stopping.is_set():
            for index, due in schedule.due(self.clock() - start):
                frame = self.recording[index]
                self._push(frame, device_time=frame.timestamp, timestamp=start + due)
            if schedule.finished:
                self._set_state(State.DISCONNECTED)
                return
            wait = schedule.next_time() - (self.clock() - start)
            self._stopping.wait(min(max(wait, 0.0), _POLL_S))
