"""OSC receiver for glove software and other trackers (UDP, python-osc, handpuppet-studio[osc]).

Address scheme (SIDE is `left` or `right`; numbers are OSC int32, float32 or float64):

    /studio/hand/SIDE/palm x y z           palm position, millimetres, Leap axes
                                            (+x the user's right, +y up, +z toward the user)
    /studio/hand/SIDE/fingers t i m r p    bends of thumb, index, middle, ring, pinky in [-1, 1]
                                            (-1 fully extended, 0 relaxed, +1 fully bent)
    /studio/hand/SIDE/confidence c         tracking confidence in [0, 1] (1 until sent)
    /studio/frame [t]                      end of a frame; t = the sender's time in seconds
                                            (without t the frame is stamped on arrival)

A frame holds each hand that got a palm, fingers or confidence message since the previous
/studio/frame; a value not sent again keeps its last value (a glove without position tracking
sends its palm once, then fingers only). A hand not updated is absent from that frame, so the
pipeline holds its last inputs. The messages of a frame may come one datagram each or in one
OSC bundle (its time tag is not used: put the time in /studio/frame). Bends are used as given
(clamped to [-1, 1]); positions go through the palm calibration like a Leap's.

Counted in `stats`: every message; `skipped` for addresses outside /studio; `malformed` for
unknown /studio addresses and wrong arguments; `bad_hands` for a hand updated before it had
both a palm and fingers; `nan_hands` for a hand with a NaN or infinite value. "connected" means
listening on the UDP port (`address`, also with port 0: the port the system chose).
"""
from __future__ import annotations

import math
import time

from studio.runtime.devices.base import Clock, Device, State, require
from studio.runtime.hands import SIDES, HandFrame, HandState

DEFAULT_PORT = 9000
_POLL_S = 0.05  # longest wait for a datagram before looking whether to stop
_SIZES = {"palm": 3, "fingers": 5, "confidence": 1}


def _numbers(args: tuple, size: int) -> list[float] | None:
    if len(args) != size or not all(
        isinstance(a, (int, float)) and not isinstance(a, bool) for a in args
    ):
        return None
    return [float(a) for a in args]


class OscDevice(Device):
    """Listens for the address scheme above on host:port, one datagram at a time."""

    name = "osc"

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = DEFAULT_PORT,
        prefix: str = "/studio",
        queue_size: int = 1024,
        clock: Clock = time.monotonic,
    ) -> None:
        super().__init__(queue_size, clock)
        self._dispatcher_module = require("pythonosc.dispatcher", "python-osc", "osc")
        self._server_module = require("pythonosc.osc_server", "python-osc", "osc")
        self.host, self.port, self.prefix = host, port, prefix.rstrip("/")
        self.address: tuple[str, int] | None = None  # where it listens, once started
        self._server = None
        self._hands = {side: {"palm": None, "fingers": None, "confidence": [1.0]} for side in SIDES}
        self._updated = set()

    def start(self) -> None:
        """Bind the UDP port and listen; a port that cannot be bound gives status "error: ..."."""
        if self._server is not None:
            return
        dispatcher = self._dispatcher_module.Dispatcher(strict_timing=False)
        for side in SIDES:
            for field in _SIZES:
                dispatcher.map(f"{self.prefix}/hand/{side}/{field}", self._on_hand, side, field)
        dispatcher.map(f"{self.prefix}/frame", self._on_frame)
        dispatcher.set_default_handler(self._on_other)
        try:
            self._server = self._server_module.BlockingOSCUDPServer((self.host, self.port), dispatcher)
        except OSError as error:
            self._set_state(State.ERROR, f"cannot listen on {self.host}:{self.port}: {error}")
            return
        self.address = self._server.server_address[:2]
        super().start()

    def stop(self, timeout: float = 2.0) -> None:
        super().stop(timeout)
        if self._server is not None:
            self._server.server_close()
            self._server = None

    def _run(self) -> None:
        self._set_state(State.CONNECTED)
        self._server.timeout = _POLL_S
        while not self._stopping.is_set():
            self._server.handle_request()  # one datagram, or none within _POLL_S

    def _on_hand(self, address: str, fixed: list, *args) -> None:
        self.stats.messages += 1
        side, field = fixed
        values = _numbers(args, _SIZES[field])
        if values is None:
            self.stats.malformed += 1
            return
        self._hands[side][field] = values
        self._updated.add(side)

    def _on_frame(self, address: str, *args) -> None:
        self.stats.messages += 1
        values = _numbers(args, len(args)) if len(args) <= 1 else None
        if values is None or (values and not math.isfinite(values[0])):
            self.stats.malformed += 1
            return
        found = {side: self._hand(side) for side in self._updated}
        found = {side: hand for side, hand in found.items() if hand is not None}
        self._updated.clear()
        self.stats.frames += 1
        self.stats.hands += len(found)
        self.stats.missing_left += "left" not in found
        self.stats.missing_right += "right" not in found
        frame = HandFrame(values[0] if values else self.clock(), found.get("left"), found.get("right"))
        self._push(frame)

    def _hand(self, side: str) -> HandState | None:
        values = self._hands[side]
        if values["palm"] is None or values["fingers"] is None:
            self.stats.bad_hands += 1
            return None
        hand = HandState(values["palm"], values["confidence"][0], finger_bends=values["fingers"])
        if not hand.is_finite():
            self.stats.nan_hands += 1
            return None
        return hand

    def _on_other(self, address: str, *args) -> None:
        self.stats.messages += 1
        if address == self.prefix or address.startswith(self.prefix + "/"):
            self.stats.malformed += 1
        else:
            self.stats.skipped += 1

