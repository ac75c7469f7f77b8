"""Filters applied to timestamped device samples as they arrive (METHOD.md §2)."""
from __future__ import annotations

from collections import deque

import numpy as np


class MovingAverage:
    """Moving-average low-pass filter over a time window in milliseconds.

    The output after a sample at time t is the plain mean of the samples with timestamps in
    (t - window, t]: the newest is always in, one exactly `window` old is out. So a step input
    reaches its new value exactly once every sample before the step is `window` old, and the
    output depends only on the samples fed, never on how often it is read. window_ms = 0 passes
    samples through. The samples live in one growing (n, D) array, the window a slice of it: a
    sample costs one copy and one sum, nothing is gathered per sample.
    """

    def __init__(self, window_ms: float) -> None:
        if not np.isfinite(window_ms) or window_ms < 0:
            raise ValueError(f"filter window must be >= 0 ms, got {window_ms!r}")
        self.window = window_ms / 1000.0
        self._times: list[float] = []
        self._buffer: np.ndarray | None = None  # (capacity, D); the window is rows [_start, len(_times))
        self._start = 0
        self.value: np.ndarray | None = None

    def feed(self, timestamp: float, values: np.ndarray) -> np.ndarray:
        """Add a sample (timestamp in seconds, not earlier than the last) -> filtered values."""
        times = self._times
        if times and timestamp < times[-1]:
            raise ValueError(f"sample at {timestamp} s is earlier than {times[-1]} s")
        values = np.asarray(values, dtype=float)
        if self._buffer is None or self._buffer.shape[1:] != values.shape:
            self._buffer, self._start = np.empty((16, *values.shape)), 0
            times.clear()
        if len(times) == len(self._buffer):  # full: drop what left the window, or grow
            kept = len(times) - self._start
            buffer = self._buffer if kept < len(times) // 2 else np.empty((2 * len(times), *values.shape))
            buffer[:kept] = self._buffer[self._start:len(times)]
            self._buffer, self._times, self._start = buffer, times[self._start:], 0
            times = self._times
        self._buffer[len(times)] = values
        times.append(timestamp)
        while times[self._start] <= timestamp - self.window and len(times) - self._start > 1:
            self._start += 1
        self.value = np.add.reduce(self._buffer[self._start:len(times)], axis=0) / (len(times) - self._start)
        return self.value  # np.mean's own arithmetic (a sum along the samples, then one division)


class DeadZone:
    """Zero inside |x| <= width, rescaled outside so that ±1 stays ±1 and the map is continuous:
    x -> sign(x) · max(|x| - width, 0) / (1 - width), with one width or one per value."""

    def __init__(self, width) -> None:
        self.width = np.asarray(width, dtype=float)
        if not ((0 <= self.width) & (self.width < 1)).all():
            raise ValueError(f"dead zone must be in [0, 1), got {self.width.tolist()!r}")
        self._scale = 1.0 - self.width

    def __call__(self, values: np.ndarray) -> np.ndarray:
        """values (...) in [-1, 1] -> (...)."""
        return np.copysign(np.maximum(np.abs(values) - self.width, 0.0) / self._scale, values)


def dead_zone(values: np.ndarray, width) -> np.ndarray:
    """`DeadZone(width)(values)`: values (...) in [-1, 1] -> (...)."""
    return DeadZone(width)(np.asarray(values, dtype=float))
