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
    samples through.
    """

    def __init__(self, window_ms: float) -> None:
        if not np.isfinite(window_ms) or window_ms < 0:
            raise ValueError(f"filter window must be >= 0 ms, got {window_ms!r}")
        self.window = window_ms / 1000.0
        self._samples: deque[tuple[float, np.ndarray]] = deque()
        self.value: np.ndarray | None = None

    def feed(self, timestamp: float, values: np.ndarray) -> np.ndarray:
        """Add a sample (timestamp in seconds, not earlier than the last) -> filtered values."""
        if self._samples and timestamp < self._samples[-1][0]:
            raise ValueError(f"sample at {timestamp} s is earlier than {self._samples[-1][0]} s")
        self._samples.append((timestamp, np.asarray(values, dtype=float)))
        while self._samples[0][0] <= timestamp - self.window and len(self._samples) > 1:
            self._samples.popleft()
        self.value = np.mean([v for _, v in self._samples], axis=0)
        return self.value


def dead_zone(values: np.ndarray, width: float) -> np.ndarray:
    """Zero inside |x| <= width, rescaled outside so that ±1 stays ±1 and the map is continuous.

    values (...) in [-1, 1] -> (...): sign(x) · max(|x| - width, 0) / (1 - width).
    """
    if not 0 <= width < 1:
        raise ValueError(f"dead zone must be in [0, 1), got {width!r}")
    values = np.asarray(values, dtype=float)
    return np.sign(values) * np.maximum(np.abs(values) - width, 0.0) / (1.0 - width)
