"""Display timing of a live performance: the real elapsed time between ticks, and the frame meter
(paint rate and input-to-display latency). Times are `time.monotonic` seconds, the devices' clock."""
from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Iterable

import numpy as np

Clock = Callable[[], float]
MAX_DT = 0.25
"""Longest step the controller takes after a stall (window hidden, debugger), in seconds."""


class TickClock:
    """Real elapsed seconds between ticks, clamped to [0, max_dt]; 0 at the first tick."""

    def __init__(self, clock: Clock = time.monotonic, max_dt: float = MAX_DT) -> None:
        self.clock, self.max_dt = clock, max_dt
        self.last: float | None = None

    def tick(self) -> float:
        now = self.clock()
        dt = 0.0 if self.last is None else min(max(now - self.last, 0.0), self.max_dt)
        self.last = now
        return dt

    def restart(self) -> None:
        self.last = None


class FrameMeter:
    """Paint times and input-to-display latencies over the last `window` paints."""

    def __init__(self, window: int = 240, clock: Clock = time.monotonic) -> None:
        self.clock = clock
        self.paints: deque[float] = deque(maxlen=window)
        self.latencies: deque[float] = deque(maxlen=window * 4)

    def painted(self, arrivals: Iterable[float] = (), now: float | None = None) -> None:
        """A paint at `now` showed the inputs that arrived at `arrivals` (seconds)."""
        now = self.clock() if now is None else now
        self.paints.append(now)
        self.latencies.extend(now - a for a in arrivals)

    def fps(self) -> float:
        """Paints per second over the window (0 with fewer than two paints)."""
        if len(self.paints) < 2 or self.paints[-1] <= self.paints[0]:
            return 0.0
        return (len(self.paints) - 1) / (self.paints[-1] - self.paints[0])

    def latency_ms(self, percentile: float = 50.0) -> float:
        """A percentile of the input-to-display latency in ms (NaN before any input was shown)."""
        if not self.latencies:
            return math.nan
        return 1000.0 * float(np.percentile(self.latencies, percentile))

    def summary(self) -> dict:
        """fps p50 / p5 (from the paint intervals), latency p50 / p95 in ms, counts."""
        intervals = np.diff(self.paints) if len(self.paints) > 1 else np.array([math.inf])
        return {
            "paints": len(self.paints),
            "fps_p50": 1.0 / float(np.percentile(intervals, 50)),
            "fps_p5": 1.0 / float(np.percentile(intervals, 95)),
            "latency_p50_ms": self.latency_ms(50),
            "latency_p95_ms": self.latency_ms(95),
            "inputs": len(self.latencies),
        }
