"""A live performance without Qt: the per-tick loop, the mouse/slider fallback, the frame meter,
recording a take to disk and replaying its controls.

The GUI calls `PerformanceSession.step(dt)` at display rate: it drains the device (which reads on
its own thread), feeds the hand driver, takes the controls (device, sliders or a take being
replayed), steps the controller with the real elapsed dt and records the step when recording.
Every input carries its arrival time (a device frame's `arrival`, a slider move's clock) to the
paint that shows it, so `FrameMeter` measures input-to-display latency, not just tick time.
Times are `time.monotonic` seconds, the devices' clock.
"""
from __future__ import annotations

import json
import math
import time
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from studio.motion import bvh

from .controller import ActionState, CharacterPose, Controller
from .controls import Controls
from .hands import HandFrame
from .performer import HandDriver, Take

Clock = Callable[[], float]
MAX_DT = 0.25
"""Longest step the controller takes after a stall (window hidden, debugger), in seconds."""
TAKES = "takes"
"""The folder of a project that holds its recorded takes."""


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


class ManualInput:
    """The mouse / slider fallback (METHOD §8): θ and φ sliders, a clicked point s, and an
    execute trigger that holds for one step. Each change stamps its arrival time."""

    def __init__(self, k: int, n_phi: int, clock: Clock = time.monotonic) -> None:
        self.clock = clock
        self.theta, self.phi, self.s = np.zeros(k), np.zeros(n_phi), np.zeros(2)
        self.pending_execute = False
        self.arrivals: list[float] = []

    def set_theta(self, j: int, value: float) -> None:
        self.theta[j] = np.clip(value, -1.0, 1.0)
        self._stamp()

    def set_phi(self, j: int, value: float) -> None:
        self.phi[j] = np.clip(value, -1.0, 1.0)
        self._stamp()

    def set_point(self, x: float, y: float) -> None:
        self.s[:] = np.clip((x, y), -1.0, 1.0)
        self._stamp()

    def execute(self) -> None:
        """Play the selected action through at the next step."""
        self.pending_execute = True
        self._stamp()

    def controls(self, n_phi: int) -> Controls:
        """The current controls with the first n_phi φ; consumes the execute trigger."""
        execute, self.pending_execute = self.pending_execute, False
        return Controls(self.theta.copy(), self.phi[:n_phi].copy(), 0.0, self.s.copy(), execute)

    def take_arrivals(self) -> list[float]:
        arrivals, self.arrivals = self.arrivals, []
        return arrivals

    def _stamp(self) -> None:
        self.arrivals.append(self.clock())


class ControlsPlayback:
    """A recorded (dt, Controls) stream replayed at real speed: `advance(dt)` gives the controls
    due at the new time (an execute anywhere in the steps passed is kept), None once past the end."""

    def __init__(self, steps: Sequence[tuple[float, Controls]]) -> None:
        if not steps:
            raise ValueError("a playback needs at least one step")
        self.steps = list(steps)
        self.due = np.cumsum([dt for dt, _ in self.steps])
        self.time, self.index = 0.0, 0

    @property
    def duration(self) -> float:
        return float(self.due[-1])

    def advance(self, dt: float) -> Controls | None:
        if self.index >= len(self.steps):
            return None
        self.time += dt
        due = int(np.searchsorted(self.due, self.time - 1e-9))  # the step whose span holds the time
        if due >= len(self.steps):
            self.index = len(self.steps)
            return None
        passed = self.steps[self.index:due + 1]
        self.index = max(self.index, due + 1)
        controls = self.steps[due][1]
        execute = any(c.execute for _, c in passed)
        return controls if controls.execute == execute else replace(controls, execute=execute)


class TakeRecorder:
    """The steps of a take and the hand frames that drove it, kept until `save`."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.take = Take()
        self.frames: list[HandFrame] = []

    def record(self, dt: float, controls: Controls, output: CharacterPose, frames: Sequence[HandFrame]) -> None:
        self.take.record(dt, controls, output)
        self.frames.extend(frames)

    def save(self, project_folder: Path, stem: str, character) -> dict:
        """Write `takes/<stem>.bvh` (the take on the character's skeleton) and
        `takes/<stem>.controls.jsonl` into the project folder; returns the take record."""
        if not len(self.take):
            raise ValueError("nothing was recorded")
        folder = Path(project_folder) / TAKES
        folder.mkdir(parents=True, exist_ok=True)
        motion_path, controls_path = folder / f"{stem}.bvh", folder / f"{stem}.controls.jsonl"
        bvh.save(self.take.to_motion(character), motion_path)
        write_controls_jsonl(controls_path, [(dt, c) for dt, c, _ in self.take.steps])
        return {
            "file": f"{TAKES}/{motion_path.name}",
            "controls": f"{TAKES}/{controls_path.name}",
            "source": self.source,
            "frames": len(self.take),
            "hand_frames": len(self.frames),
            "duration_s": self.take.report()["duration_s"],
            "frame_time": self.take.frame_time,
            "notes": "",
        }


def write_controls_jsonl(path: str | Path, steps: Iterable[tuple[float, Controls]]) -> None:
    """Write (dt, Controls) steps as a controls file that `read_controls_jsonl` reads back."""
    with Path(path).open("w", encoding="utf-8", newline="\n") as handle:
        for dt, controls in steps:
            handle.write(json.dumps({"dt": float(dt), **controls.to_dict()}) + "\n")


def next_take_stem(folder: Path, prefix: str = "take") -> str:
    """`take-001`, `take-002`, ...: the first number no file in folder uses."""
    folder = Path(folder)
    used = {p.name.split(".", 1)[0] for p in folder.glob(f"{prefix}-*")} if folder.is_dir() else set()
    number = 1
    while f"{prefix}-{number:03d}" in used:
        number += 1
    return f"{prefix}-{number:03d}"


class PerformanceSession:
    """One live performance: a device (or the sliders, or a take replayed) drives the controller.

    device: anything with drain() -> frames (HandFrames; a DeviceFrame's `arrival` is used for
    latency). While no device is set the ManualInput drives; the execute trigger works with both.
    """

    def __init__(self, controller: Controller, driver: HandDriver, clock: Clock = time.monotonic) -> None:
        self.controller, self.driver, self.clock = controller, driver, clock
        self.manual = ManualInput(controller.pose_model.k, max(a.n_phi for a in controller.actions), clock)
        self.device = None
        self.playback: ControlsPlayback | None = None
        self.recorder: TakeRecorder | None = None
        self.controls: Controls | None = None
        self.output: CharacterPose | None = None
        self.arrivals: list[float] = []  # inputs shown by the latest step, not yet painted
        self.hand_frames = 0
        self._key_cache: tuple | None = None

    @property
    def selected_model(self):
        return self.controller.actions[self.controller.selector.current or 0]

    def step(self, dt: float) -> CharacterPose:
        """Drain, feed, control, step; the pose to show."""
        frames = self.device.drain() if self.device is not None else []
        for frame in frames:
            self.driver.feed(frame)
            arrival = getattr(frame, "arrival", math.nan)
            self.arrivals.append(arrival if math.isfinite(arrival) else self.clock())
        self.hand_frames += len(frames)
        self.arrivals.extend(self.manual.take_arrivals())
        controls = self._controls(dt)
        self.controls, self.output = controls, self.controller.step(controls, dt)
        if self.recorder is not None:
            self.recorder.record(dt, controls, self.output, frames)
        return self.output

    def _controls(self, dt: float) -> Controls:
        if self.playback is not None:
            controls = self.playback.advance(dt)
            if controls is not None:
                return controls
            self.playback = None
        n_phi = self.selected_model.n_phi
        if self.device is None:
            return self.manual.controls(n_phi)
        controls = self.driver.controls()
        if self.manual.pending_execute:
            self.manual.pending_execute = False
            controls = replace(controls, execute=True)
        return controls

    def take_arrivals(self) -> list[float]:
        """The arrival times of the inputs the latest pose shows (once, for the paint)."""
        arrivals, self.arrivals = self.arrivals, []
        return arrivals

    def key_pose(self) -> np.ndarray | None:
        """(J, 3) the shaped key pose of the selected model at the character's place while idle,
        else None; recomputed only when the model, φ or the place changed."""
        out = self.output
        if out is None or out.state is not ActionState.IDLE:
            return None
        model = self.selected_model
        phi = np.zeros(model.n_phi)
        if self.controls is not None:
            given = self.controls.phi[: model.n_phi]
            phi[: len(given)] = given
        key = (model.name, phi.tobytes(), out.position.tobytes(), out.yaw)
        if self._key_cache is None or self._key_cache[0] != key:
            pose = model.key_pose(phi, out.position, out.yaw)
            self._key_cache = (key, pose.global_positions)
        return self._key_cache[1]

    def reset(self) -> None:
        """The character back to idle at the origin; inputs and the recording go on."""
        self.controller.reset()
        self.playback = None
        self._key_cache = None

    def start_recording(self, source: str) -> None:
        self.recorder = TakeRecorder(source)

    def stop_recording(self) -> TakeRecorder | None:
        recorder, self.recorder = self.recorder, None
        return recorder

    def replay(self, steps: Sequence[tuple[float, Controls]]) -> None:
        """Replay a take's controls from the character's start."""
        self.reset()
        self.playback = ControlsPlayback(steps)
