"""An action's duration worked out before the live step needs it, on a thread of its own.

`ActionModel.duration` at a φ cell it has not met decodes the whole action to find its fastest
joint: 1–9 ms on the demo, inside a step that otherwise takes a fraction of a millisecond of a
16 ms frame. After each step the session asks for the cell the next step will use
(`Controller.next_duration`), and `DurationWarmer` works it out meanwhile, so the step finds it
known. The value depends on the model and the cell only, so the pose is the same whichever thread
worked it out, and a step that comes first works it out itself, as it always did.
"""
from __future__ import annotations

import threading

import numpy as np

from studio.model.action_model import ActionModel


class DurationWarmer:
    """`warm(model, phi)`: have `model.duration(phi)` known soon. One request waits at a time; a
    newer one replaces it, so the thread follows the performance and never falls behind it."""

    def __init__(self) -> None:
        self._changed = threading.Condition()
        self._request: tuple[ActionModel, np.ndarray] | None = None
        self._busy = False
        self._thread: threading.Thread | None = None

    def warm(self, model: ActionModel, phi: np.ndarray) -> None:
        if model.knows_duration(phi):
            return
        with self._changed:
            self._request = model, np.array(phi, dtype=float)
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="duration warmer", daemon=True)
                self._thread.start()
            self._changed.notify_all()

    def wait(self, timeout: float) -> bool:
        """Block until no request waits or is being worked out; False if `timeout` s passed first."""
        with self._changed:
            return self._changed.wait_for(lambda: self._request is None and not self._busy, timeout)

    def _run(self) -> None:
        while True:
            with self._changed:
                self._changed.wait_for(lambda: self._request is not None)
                (model, phi), self._request, self._busy = self._request, None, True
            try:
                model.duration(phi)
            except Exception:  # noqa: BLE001 - the step that needs it works it out again, and raises there
                pass
            finally:
                with self._changed:
                    self._busy = False
                    self._changed.notify_all()


WARMER = DurationWarmer()
"""The one warmer of the process (a daemon thread, started on its first request)."""
