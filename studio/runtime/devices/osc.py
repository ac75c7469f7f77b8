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

Addresses are matched exactly (OSC address patterns with wildcards are not expanded). The device
reads each datagram whole (up to 64 KB, the UDP limit) and parses it with python-osc itself, so
nothing a sender does runs inside python-osc's server or prints there.

Counted in `stats`: every message; `skipped` for addresses outside /studio; `malformed` for
unknown /studio addresses, wrong arguments, and datagrams that are not OSC at all (each counts as
one message); `bad_hands` for a hand updated before it had both a palm and fingers; `nan_hands`
for a hand with a NaN, infinite or absurd value (hands.MAX_VALUE). "connected" means listening on
the UDP port (`address`, also with port 0: the port the system chose).
"""
from __future__ import annotations

import math
import socket
import time

from studio.runtime.devices.base import Clock, Device, State, require
from studio.runtime.hands import SIDES, HandFrame, HandState

DEFAULT_PORT = 9000
_POLL_S = 0.05  # longest wait for a datagram before looking whether to stop
_SIZES = {"palm": 3, "fingers": 5, "confidence": 1}
_MAX_DATAGRAM = 65536  # a longer one cannot come over UDP/IPv4; one this long may be cut
_MAX_NESTING = 8  # bundles in bundles
_TYPE_TAGS = frozenset("ihfdsbrmtTFN[]")  # what python-osc decodes


def _well_framed(datagram: bytes) -> bool:
    """Whether `datagram` is an OSC message, or a bundle whose elements (bundles to _MAX_NESTING
    levels) are all messages, each with a type tag string of types python-osc decodes. Only such a
    datagram is handed to python-osc: on anything else it logs through the root logger (which sets
    up logging for the whole application and prints), and it recurses into nested bundles."""
    stack = [(datagram, 0)]
    while stack:
        data, depth = stack.pop()
        if data.startswith(b"#bundle\0"):
            if depth == _MAX_NESTING or len(data) < 16:
                return False
            at = 16  # after the prefix and the time tag
            while at < len(data):
                size = int.from_bytes(data[at:at + 4], "big", signed=True)
                if len(data) < at + 4 or size < 0 or len(data) < at + 4 + size:
                    return False
                stack.append((data[at + 4:at + 4 + size], depth + 1))
                at += 4 + size
        elif data.startswith(b"/"):
            tags = data.find(b"\0") // 4 * 4 + 4  # the address, padded to 4 bytes
            end = data.find(b"\0", tags)
            if data[tags:tags + 1] != b"," or end < 0 or not _TYPE_TAGS.issuperset(data[tags + 1:end].decode("latin-1")):
                return False
        else:
            return False
    return True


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
        self._packet = require("pythonosc.osc_packet", "python-osc", "osc").OscPacket
        self.host, self.port, self.prefix = host, port, prefix.rstrip("/")
        self.address: tuple[str, int] | None = None  # where it listens, once started
        self._socket: socket.socket | None = None
        self._routes = {f"{self.prefix}/hand/{side}/{field}": (self._on_hand, (side, field))
                        for side in SIDES for field in _SIZES}
        self._routes[f"{self.prefix}/frame"] = (self._on_frame, ())
        self._hands = {side: {"palm": None, "fingers": None, "confidence": [1.0]} for side in SIDES}
        self._updated = set()

    def start(self) -> None:
        """Bind the UDP port and listen; a port that cannot be bound gives status "error: ..."."""
        if self._socket is not None:
            return
        try:
            family, kind, proto, _, where = socket.getaddrinfo(self.host, self.port, type=socket.SOCK_DGRAM)[0]
            self._socket = socket.socket(family, kind, proto)
            self._socket.bind(where)
        except OSError as error:  # socket.gaierror too
            if self._socket is not None:
                self._socket.close()
                self._socket = None
            self._set_state(State.ERROR, f"cannot listen on {self.host}:{self.port}: {error}")
            return
        self._socket.settimeout(_POLL_S)
        self.address = self._socket.getsockname()[:2]
        super().start()

    def stop(self, timeout: float = 2.0) -> None:
        super().stop(timeout)
        if self._socket is not None:
            self._socket.close()
            self._socket = None

    def _run(self) -> None:
        self._set_state(State.CONNECTED)
        while not self._stopping.is_set():
            try:
                datagram = self._socket.recv(_MAX_DATAGRAM)
            except TimeoutError:  # none within _POLL_S: look whether to stop
                continue
            self.receive(datagram)

    def receive(self, datagram: bytes) -> None:
        """Handle one datagram, whatever its bytes (the reader thread calls this)."""
        try:
            if len(datagram) >= _MAX_DATAGRAM or not _well_framed(datagram):
                raise ValueError("not OSC, or cut")
            # python-osc raises ParseError, but also IndexError, struct.error, UnicodeDecodeError
            # ... on some bytes that are not OSC
            messages = [timed.message for timed in self._packet(datagram).messages]
        except Exception:
            self.stats.messages += 1
            self.stats.malformed += 1
            return
        if not messages:  # an empty bundle
            self.stats.messages += 1
            self.stats.skipped += 1
        for message in messages:
            handler, fixed = self._routes.get(message.address, (self._on_other, ()))
            handler(message.address, fixed, *message.params)

    def _on_hand(self, address: str, fixed: tuple, *args) -> None:
        self.stats.messages += 1
        side, field = fixed
        values = _numbers(args, _SIZES[field])
        if values is None:
            self.stats.malformed += 1
            return
        self._hands[side][field] = values
        self._updated.add(side)

    def _on_frame(self, address: str, fixed: tuple, *args) -> None:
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
        if not hand.is_valid():
            self.stats.nan_hands += 1
            return None
        return hand

    def _on_other(self, address: str, fixed: tuple, *args) -> None:
        self.stats.messages += 1
        if address == self.prefix or address.startswith(self.prefix + "/"):
            self.stats.malformed += 1
        else:
            self.stats.skipped += 1

