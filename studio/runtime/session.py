"""A live performance without Qt: the per-tick loop, the mouse/slider fallback, the frame meter,
recording a take to disk, replaying its controls, and the guided calibration's captures.

The GUI calls `PerformanceSession.step(dt)` at display rate: it drains the device (which reads on
its own thread), feeds the hand driver, takes the controls (device, sliders or a take being
replayed), steps the controller with the real elapsed dt and records the step when recording.
Every input carries its arrival time (a device frame's `arrival`, a slider move's clock) to the
paint that shows it, so `FrameMeter` measures input-to-display latency, not just tick time.
Times are `time.monotonic` seconds, the devices' clock.
"""
from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from studio.motion import bvh

from .calibration import Calibration, calibrate_hand
from .controller import ActionState, CharacterPose, Controller
from .controls import Controls, write_controls_jsonl
from .devices.replay import write_hand_stream
from .hands import SIDES, HandFrame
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
        """Write into the project folder `takes/<stem>.bvh` (the take on the character's skeleton),
        `takes/<stem>.controls.jsonl` and, when a device drove it, `takes/<stem>.hands.jsonl` (the
        hand frames as a studio hand stream, replayable by the replay device); the take record."""
        if not len(self.take):
            raise ValueError("nothing was recorded")
        folder = Path(project_folder) / TAKES
        folder.mkdir(parents=True, exist_ok=True)
        motion_path, controls_path = folder / f"{stem}.bvh", folder / f"{stem}.controls.jsonl"
        bvh.save(self.take.to_motion(character), motion_path)
        write_controls_jsonl(controls_path, [(dt, c) for dt, c, _ in self.take.steps])
        record = {
            "file": f"{TAKES}/{motion_path.name}",
            "controls": f"{TAKES}/{controls_path.name}",
            "source": self.source,
            "frames": len(self.take),
            "hand_frames": len(self.frames),
            "duration_s": self.take.report()["duration_s"],
            "frame_time": self.take.frame_time,
            "notes": "",
        }
        if self.frames:
            write_hand_stream(folder / f"{stem}.hands.jsonl", self.frames)
            record["hands"] = f"{TAKES}/{stem}.hands.jsonl"
        return record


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
        self.manual = ManualInput(controller.pose_model.k, controller.max_phi, clock)
        self.device = None
        self.playback: ControlsPlayback | None = None
        self.recorder: TakeRecorder | None = None
        self.controls: Controls | None = None
        self.output: CharacterPose | None = None
        self.arrivals: list[float] = []  # inputs shown by the latest step, not yet painted
        self.hand_frames = 0
        self.taps: list[Callable[[list[HandFrame]], None]] = []  # also given every drained batch
        self._key_cache: tuple | None = None

    @property
    def selected_model(self):
        """The current action model; None in a project without any."""
        actions = self.controller.actions
        return actions[self.controller.selector.current or 0] if actions else None

    def step(self, dt: float) -> CharacterPose:
        """Drain, feed, control, step; the pose to show."""
        frames = self.device.drain() if self.device is not None else []
        for frame in frames:
            self.driver.feed(frame)
            arrival = getattr(frame, "arrival", math.nan)
            self.arrivals.append(arrival if math.isfinite(arrival) else self.clock())
        self.hand_frames += len(frames)
        if frames:
            for tap in self.taps:
                tap(frames)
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
        n_phi = self.selected_model.n_phi if self.selected_model is not None else 0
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
        """(J, 3) the shaped key pose of the selected model where it would play from now, while
        idle, else None; recomputed only when the model, φ, the pelvis or the place changed."""
        out = self.output
        if out is None or out.state is not ActionState.IDLE:
            return None
        model = self.selected_model
        if model is None:
            return None
        phi = np.zeros(model.n_phi)
        if self.controls is not None:
            given = self.controls.phi[: model.n_phi]
            phi[: len(given)] = given
        key = (model.name, phi.tobytes(), out.feature[:3].tobytes(), out.position.tobytes(), out.yaw)
        if self._key_cache is None or self._key_cache[0] != key:
            pose = self.controller.key_pose(model, phi)  # where the action would play from now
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


CALIBRATION_STEPS = (
    ("neutral", "Neutral hands", "Hold both hands relaxed above the device, where a performance starts.", 2.0),
    ("reach", "Range of reach", "Move both hands over the whole range you will use: left and right, up and "
     "down, forward and back.", 5.0),
    ("relaxed", "Fingers relaxed", "Keep the hands still, the fingers relaxed and slightly bent.", 2.0),
    ("bent", "Fingers bent", "Make fists: bend every finger as far as it goes.", 2.0),
    ("extended", "Fingers extended", "Open the hands flat: stretch every finger out.", 2.0),
)
"""The guided calibration: (key, title, instruction, seconds of device time to capture)."""
NEUTRAL_STEPS = ("neutral", "relaxed")
"""Steps whose samples give the neutral palm position and the relaxed finger angles; the others
are the sweep that gives the range and the bent / extended angles (calibrate_hand)."""


class CalibrationCapture:
    """The hand samples of each calibration step, captured for its duration in device time."""

    def __init__(self, steps=CALIBRATION_STEPS) -> None:
        self.steps = steps
        self.samples = {key: {side: [] for side in SIDES} for key, *_ in steps}
        self.spans = {key: 0.0 for key, *_ in steps}
        self.current: str | None = None
        self._start: float | None = None

    def begin(self, key: str) -> None:
        """Capture step `key` afresh from the next frame."""
        self.samples[key] = {side: [] for side in SIDES}
        self.spans[key], self.current, self._start = 0.0, key, None

    def add(self, frames: Iterable[HandFrame]) -> bool:
        """Add frames to the step being captured; True once its duration is full (capture stops)."""
        if self.current is None:
            return False
        key = self.current
        duration = self.duration(key)
        for frame in frames:
            self._start = frame.timestamp if self._start is None else self._start
            self.spans[key] = frame.timestamp - self._start
            for side in SIDES:
                hand = frame.hand(side)
                if hand is not None and hand.is_finite():
                    self.samples[key][side].append(hand)
            if self.spans[key] >= duration:
                self.current = None
                return True
        return False

    def duration(self, key: str) -> float:
        return next(seconds for k, _, _, seconds in self.steps if k == key)

    def done(self, key: str) -> bool:
        return self.current != key and self.spans[key] >= self.duration(key)

    def counts(self, key: str) -> dict[str, int]:
        return {side: len(self.samples[key][side]) for side in SIDES}

    def calibration(self, base: Calibration) -> tuple[Calibration, list[str]]:
        """The measured calibration (calibrate_hand per side), and notes: a hand not seen in the
        neutral or the sweep steps keeps its `base` calibration."""
        hands, notes = {}, []
        for side in SIDES:
            neutral = [h for key in NEUTRAL_STEPS for h in self.samples[key][side]]
            sweep = [h for key, *_ in self.steps if key not in NEUTRAL_STEPS for h in self.samples[key][side]]
            if neutral and sweep:
                hands[side] = calibrate_hand(neutral, sweep, side)
            else:
                hands[side] = base.hand(side)
                notes.append(f"the {side} hand was not seen: its calibration is kept")
        return Calibration(**hands), notes
