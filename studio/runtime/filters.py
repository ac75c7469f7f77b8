"""Filters applied to timestamped device samples as they arrive (METHOD.md §2).

Both work on one hand's few values as Python floats: for 8 values a numpy call costs more than the
arithmetic."""
from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from math import copysign

import numpy as np


class MovingAverage:
    """Moving-average low-pass filter over a time window in milliseconds.

    The output after a sample at time t is the plain mean of the samples with timestamps in
    (t - window, t]: the newest is always in, one exactly `window` old is out. So a step input
    reaches its new value exactly once every sample before the step is `window` old, and the
    output depends only on the samples fed, never on how often it is read. window_ms = 0 passes
    samples through. A sample of another length than the last starts the window over.
    """

    def __init__(self, window_ms: float) -> None:
        if not np.isfinite(window_ms) or window_ms < 0:
            raise ValueError(f"filter window must be >= 0 ms, got {window_ms!r}")
        self.window = window_ms / 1000.0
        self._times: deque[float] = deque()
        self._samples: deque[list[float]] = deque()  # the window's samples, oldest first
        self.value: list[float] | None = None

    def feed(self, timestamp: float, values: Sequence[float]) -> list[float]:
        """Add a sample (timestamp in seconds, not earlier than the last; a flat sequence of
        numbers) -> filtered values."""
        times, samples = self._times, self._samples
        if times and timestamp < times[-1]:
            raise ValueError(f"sample at {timestamp} s is earlier than {times[-1]} s")
        values = list(values)
        if samples and len(samples[-1]) != len(values):
            times.clear()
            samples.clear()
        times.append(timestamp)
        samples.append(values)
        while times[0] <= timestamp - self.window and len(times) > 1:
            times.popleft()
            samples.popleft()
        count = len(samples)
        # sum() adds in order from 0 as np.mean does, so the same bits (Python 3.12+ compensates
        # the rounding: within an ulp)
        self.value = [sum(column) / count for column in zip(*samples)]
        return self.value


class DeadZone:
    """Zero inside |x| <= width, rescaled outside so that ±1 stays ±1 and the map is continuous:
    x -> sign(x) · max(|x| - width, 0) / (1 - width), with one width or one per value."""

    def __init__(self, width) -> None:
        self.width = np.asarray(width, dtype=float)
        if not ((0 <= self.width) & (self.width < 1)).all():
            raise ValueError(f"dead zone must be in [0, 1), got {self.width.tolist()!r}")
        self._zones = [(w, 1.0 - w) for w in self.width.reshape(-1).tolist()]

    def __call__(self, values: Sequence[float]) -> list[float]:
        """values (flat, in [-1, 1]: one per width, any number for one width) -> list of floats."""
        zones = self._zones * len(values) if len(self._zones) == 1 else self._zones
        out = []
        for value, (width, scale) in zip(values, zones, strict=True):
            excess = abs(value) - width
            out.append(copysign((0.0 if excess < 0.0 else excess) / scale, value))  # NaN stays NaN
        return out


def dead_zone(values, width) -> np.ndarray:
    """`DeadZone(width)` of an array: values (...) in [-1, 1] -> (...), width one or one per value."""
    values = np.asarray(values, dtype=float)
    return np.reshape(DeadZone(width)(values.ravel().tolist()), values.shape)
