"""Performing a built project: device samples or scripted controls in, a take out."""
from __future__ import annotations

from collections.abc import Iterable

from .controller import Controller
from .controls import Controls
from .hand_driver import HandDriver
from .hands import HandFrame
from .take import Take


def perform_controls(controller: Controller, steps: Iterable[tuple[float, Controls]]) -> Take:
    """Run scripted (dt, Controls) steps through the controller, one output per step."""
    take = Take()
    for dt, controls in steps:
        take.record(dt, controls, controller.step(controls, dt))
    return take


def perform_hands(controller: Controller, frames: Iterable[HandFrame], driver: HandDriver) -> Take:
    """Run a recorded hand stream through the input pipeline and the controller, a step per frame."""
    take = Take()
    previous = None
    for frame in frames:
        driver.feed(frame)
        dt = 0.0 if previous is None else max(frame.timestamp - previous, 0.0)
        previous = frame.timestamp
        controls = driver.controls()
        take.record(dt, controls, controller.step(controls, dt))
    return take
