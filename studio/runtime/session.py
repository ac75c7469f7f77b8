"""A live performance without Qt: the per-tick loop that drives the controller.

The GUI calls `PerformanceSession.step(dt)` at display rate: it drains the device (which reads on
its own thread), feeds the hand driver, takes the controls (device, sliders or a take being
replayed), steps the controller with the real elapsed dt and records the step when recording; the
action duration the next step will need is worked out meanwhile on a thread (`warming`).
Every input carries its arrival time (a device frame's `arrival`, a slider move's clock) to the
paint that shows it, so `timing.FrameMeter` measures input-to-display latency, not just tick time.
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from .controller import ActionState, CharacterPose, Controller
from .controls import Controls
from .hands import HandFrame
from .manual_input import ManualInput
from .hand_driver import HandDriver
from .playback import ControlsPlayback
from .recorder import TakeRecorder
from .timing import Clock
from .warming import WARMER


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
        upcoming = self.controller.next_duration()
        if upcoming is not None:
            WARMER.warm(*upcoming)  # on its own thread, before the next step needs it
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
