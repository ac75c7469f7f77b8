"""What every hand device adapter shares: a reader thread, a bounded frame queue, a status.

A device reads on its own thread and never blocks the caller: drain() hands over the frames
queued since the last call. The queue is bounded; when the consumer falls behind, the oldest
frames are dropped and counted. After start() nothing raises into the caller: a failure shows
in `status` ("error: ...") and `last_error`. Only a missing optional package raises, at
construction, as DeviceUnavailable with the pip command that installs it.

Timestamps: each queued frame is a DeviceFrame (a HandFrame) whose `timestamp` is the device's
own time moved onto the receiver's monotonic clock (`clock`, time.monotonic by default): the
offset is taken at the first frame of a connection, so the device's frame spacing is kept
exactly, and it is taken again after a reconnect or when the device clock jumps. `arrival` is
the receiver's clock when the frame came in, so `arrival - timestamp` is each frame's delay
beyond the first frame's.
"""
from __future__ import annotations

import importlib
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from types import ModuleType

from studio import DISTRIBUTION
from studio.runtime.hands import HandFrame
from studio.runtime.leap import ParseStats

Clock = Callable[[], float]


class DeviceUnavailable(RuntimeError):
    """The optional package a device needs is not installed."""


def require(module: str, package: str, extra: str, needed_by: str = "this device") -> ModuleType:
    """Import an optional module, or DeviceUnavailable naming the extra that installs it."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise DeviceUnavailable(
            f"{needed_by} needs the optional package {package}: pip install '{DISTRIBUTION}[{extra}]'"
        ) from None


class State(str, Enum):
    """Where a device stands; `Device.status` adds the error message to ERROR."""

    STOPPED = "stopped"
    CONNECTING = "connecting"
    CONNECTED = "connected"
    DISCONNECTED = "disconnected"
    ERROR = "error"


@dataclass(frozen=True)
class DeviceFrame(HandFrame):
    """A HandFrame as a device delivered it.

    timestamp: seconds on the receiver's monotonic clock (see the module docstring).
    device_time: the device's own timestamp in seconds. arrival: the receiver's clock on arrival.
    """

    device_time: float = math.nan
    arrival: float = math.nan

    @property
    def latency(self) -> float:
        """Seconds from the frame's timestamp to its arrival."""
        return self.arrival - self.timestamp


class DeviceClock:
    """Moves device timestamps onto the receiver's clock (offset set by the first frame)."""

    def __init__(self, max_jump_s: float = 1.0) -> None:
        self.max_jump_s = max_jump_s
        self._offset: float | None = None
        self._last_device = self._last_arrival = self._last_mapped = -math.inf

    def reset(self) -> None:
        """Take a new offset at the next frame (a new connection)."""
        self._offset = None

    def map(self, device_time: float, arrival: float) -> float:
        """Device seconds -> receiver seconds, never earlier than the last frame's.

        The offset is re-taken at this frame when the device clock goes back, or leaps ahead
        of the arrivals by more than max_jump_s from one frame to the next (a device restart);
        a slow drift between the clocks is kept, so that it shows in the latencies. The result
        is held at the last frame's where rounding would put it before (one ulp after a jump,
        or all of it for an absurd stamp such as 1e294 s, where device_time + offset is 0)."""
        if self._offset is not None and not (
            0 <= device_time - self._last_device <= arrival - self._last_arrival + self.max_jump_s
        ):
            self._offset = None
        if self._offset is None:
            self._offset = max(arrival, self._last_mapped) - device_time
        self._last_device, self._last_arrival = device_time, arrival
        self._last_mapped = max(device_time + self._offset, self._last_mapped)
        return self._last_mapped


class Backoff:
    """Reconnection delays: min_s, doubling up to max_s; reset() after a good connection."""

    def __init__(self, min_s: float, max_s: float) -> None:
        if not 0 < min_s <= max_s:
            raise ValueError(f"need 0 < min_s <= max_s, got {min_s!r}, {max_s!r}")
        self.min_s, self.max_s = min_s, max_s
        self._next = min_s

    def reset(self) -> None:
        self._next = self.min_s

    def next(self) -> float:
        delay = self._next
        self._next = min(self._next * 2, self.max_s)
        return delay


class Device:
    """Base of the hand device adapters: subclasses implement _run(), the reader thread's body.

    _run() returns when `self._stopping` is set (stop() may also call _wake() to interrupt a
    blocking read); it reports through _set_state() and _push(). An exception escaping _run()
    becomes the "error" state. queue_size bounds the frames kept between two drain() calls.
    """

    name = "device"

    def __init__(self, queue_size: int = 1024, clock: Clock = time.monotonic) -> None:
        if queue_size < 1:
            raise ValueError(f"queue_size must be >= 1, got {queue_size!r}")
        self.clock = clock
        self.stats = ParseStats()  # what the device's messages held: malformed, NaN hands, ...
        self.frames = 0  # frames queued since construction
        self.dropped = 0  # frames discarded because the queue was full (oldest first)
        self.connections = 0  # times the device connected
        self.last_error: str | None = None
        self._queue: deque[DeviceFrame] = deque()
        self._queue_size = queue_size
        self._lock = threading.Lock()
        self._state = State.STOPPED
        self._stopping = threading.Event()
        self._thread: threading.Thread | None = None
        self._device_clock = DeviceClock()

    @property
    def state(self) -> State:
        return self._state

    @property
    def status(self) -> str:
        """"stopped", "connecting", "connected", "disconnected" or "error: <message>"."""
        if self._state is State.ERROR:
            return f"error: {self.last_error}"
        return self._state.value

    def start(self) -> None:
        """Start reading on the device's own thread (no-op when already running)."""
        if self._thread is not None and self._thread.is_alive():
            return
        self._stopping.clear()
        self._set_state(State.CONNECTING)
        self._thread = threading.Thread(target=self._thread_main, name=self.name, daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        """Stop reading and wait for the thread (queued frames stay drainable)."""
        self._stopping.set()
        thread = self._thread
        if thread is not None:
            self._wake()
            thread.join(timeout)
        self._thread = None
        if self._state is not State.ERROR:
            self._set_state(State.STOPPED)

    def drain(self) -> list[DeviceFrame]:
        """The frames queued since the last call, oldest first (never blocks on the reader)."""
        with self._lock:
            frames = list(self._queue)
            self._queue.clear()
        return frames

    def __enter__(self) -> Device:
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def _run(self) -> None:
        raise NotImplementedError

    def _wake(self) -> None:
        """Interrupt a blocking read so that _run() sees _stopping (default: nothing)."""

    def _thread_main(self) -> None:
        try:
            self._run()
        except Exception as error:  # the reader thread must never die silently
            self._set_state(State.ERROR, f"{type(error).__name__}: {error}")

    def _set_state(self, state: State, error: str | None = None) -> None:
        if error is not None:
            self.last_error = error
        if state is State.CONNECTED and self._state is not State.CONNECTED:
            self.connections += 1
            self._device_clock.reset()
        self._state = state

    def _push(self, frame: HandFrame, device_time: float | None = None,
              timestamp: float | None = None) -> None:
        """Queue a frame: device_time defaults to frame.timestamp; timestamp (receiver clock)
        to device_time moved by the DeviceClock."""
        arrival = self.clock()
        device_time = frame.timestamp if device_time is None else device_time
        if timestamp is None:
            timestamp = self._device_clock.map(device_time, arrival)
        queued = DeviceFrame(timestamp, frame.left, frame.right, device_time, arrival)
        with self._lock:
            if len(self._queue) >= self._queue_size:
                self._queue.popleft()
                self.dropped += 1
            self._queue.append(queued)
            self.frames += 1
