"""The mouse / slider fallback's input state (METHOD §8)."""
from __future__ import annotations

import time

import numpy as np

from .controls import Controls
from .timing import Clock


class ManualInput:
    """The mouse / slider fallback (METHOD §8): θ and φ sliders, the push t (a slider or the mouse
    wheel: the left hand's forward push, so an action starts past 0, follows t, is undone by pulling
    t back before its time of no return and plays out after it), a clicked point s, and an execute
    trigger that holds for one step. Each change stamps its arrival time."""

    def __init__(self, k: int, n_phi: int, clock: Clock = time.monotonic) -> None:
        self.clock = clock
        self.theta, self.phi, self.s = np.zeros(k), np.zeros(n_phi), np.zeros(2)
        self.t = 0.0
        self.pending_execute = False
        self.arrivals: list[float] = []

    def set_theta(self, j: int, value: float) -> None:
        self.theta[j] = np.clip(value, -1.0, 1.0)
        self._stamp()

    def set_phi(self, j: int, value: float) -> None:
        self.phi[j] = np.clip(value, -1.0, 1.0)
        self._stamp()

    def set_t(self, value: float) -> None:
        """The push, in [0, 1] (0: no action)."""
        self.t = float(np.clip(value, 0.0, 1.0))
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
        return Controls(self.theta.copy(), self.phi[:n_phi].copy(), self.t, self.s.copy(), execute)

    def take_arrivals(self) -> list[float]:
        arrivals, self.arrivals = self.arrivals, []
        return arrivals

    def _stamp(self) -> None:
        self.arrivals.append(self.clock())
