"""Device streams: mutated Leap WebSocket messages (from a real recording) and OSC datagrams (a
glove's frames built from it), each put between good frames. Every message is counted once; the
good frames all reach the pipeline (none dropped as stale, whatever the mutant's timestamp); every
hand that comes out is usable; the controls stay finite and in [-1, 1]; no warning."""
from __future__ import annotations

import io
import json
import logging
import math
import random
import socket
import struct
import time
import warnings
from contextlib import redirect_stderr
from pathlib import Path

import numpy as np

from studio.runtime.calibration import Calibration
from studio.runtime.devices.base import Device
from studio.runtime.hands import HandFrame, HandState
from studio.runtime.leap import ParseStats, parse_message
from studio.runtime.pipeline import InputPipeline

from . import LOADED, REFUSED
from .mutate import mutate_bytes, mutate_number, mutate_tree

CLAPS = Path("hands") / "leapjs-playback" / "three-claps.json"
AROUND = 2  # good frames before and after each mutant
_DT = 0.009  # the recording's frame spacing, about 110 Hz


def leap_bases(data_dir: Path) -> list[dict]:
    """The three-claps frames (both hands in every one), as decoded JSON objects."""
    return json.loads((data_dir / CLAPS).read_text())["frames"]


def mutate_leap(rng: random.Random, frame: dict) -> str | bytes:
    """One frame's message, mutated as a JSON tree, as text, or with a hostile timestamp."""
    kind = rng.choice(["tree", "tree", "tree", "bytes", "number", "timestamp"])
    if kind == "tree":
        return mutate_tree(rng, frame)
    text = json.dumps(frame).encode()
    if kind == "bytes":
        return mutate_bytes(rng, text)
    if kind == "number":
        return mutate_number(rng, text)
    stamp = rng.choice([1e300, -1e300, 1e20, 0, -1, frame["timestamp"] - 10**6, frame["timestamp"] + 10**12])
    return json.dumps({**frame, "timestamp": stamp})


class _Stream(Device):
    """A device that is never started: the fuzz case pushes frames as its reader thread would."""

    def __init__(self) -> None:
        self.now = 100.0
        super().__init__(queue_size=64, clock=lambda: self.now)


def _check_outputs(stream: _Stream, good: int) -> None:
    frames = stream.drain()
    times = [f.timestamp for f in frames]
    assert all(b >= a for a, b in zip(times, times[1:])), "timestamps went back"
    assert sum(f.left is not None and f.right is not None for f in frames) >= good, "a good frame was lost"
    pipeline = InputPipeline(Calibration())
    for frame in frames:
        for hand in (frame.left, frame.right):
            assert hand is None or hand.is_valid()
        pipeline.feed(frame)
        controls = pipeline.controls(6, 3)
        values = np.concatenate([controls.theta, controls.phi, [controls.t], controls.s])
        assert np.isfinite(values).all() and (np.abs(values) <= 1).all()
    assert pipeline.stale_frames == 0


def check_leap(mutant: str | bytes, frames: list[dict], at: int) -> str:
    """`mutant` between the good frames around index `at`: LOADED when it gave a frame."""
    good = [json.dumps(f) for f in frames[at - AROUND:at] + frames[at + 1:at + 1 + AROUND]]
    stream, stats = _Stream(), ParseStats()
    loaded = False
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for i, message in enumerate(good[:AROUND] + [mutant] + good[AROUND:]):
            stream.now += _DT
            frame = parse_message(message, stats)
            loaded |= i == AROUND and frame is not None
            if frame is not None:
                stream._push(frame)
        assert stats.messages == len(good) + 1 == stats.frames + stats.skipped + stats.malformed
        _check_outputs(stream, len(good))
    return LOADED if loaded else REFUSED


def glove_bases(data_dir: Path) -> list[HandFrame]:
    """The three-claps frames as a glove sends them: palm positions and calibrated bends."""
    from studio.runtime.leap import read_recording

    calibration = Calibration()

    def glove(frame, side):
        hand = frame.hand(side)
        return HandState(hand.palm_position, hand.confidence, finger_bends=calibration.hand(side).bends(hand))

    return [HandFrame(f.timestamp, glove(f, "left"), glove(f, "right"))
            for f in read_recording(data_dir / CLAPS)[0]]


def _string(text: bytes) -> bytes:
    text += b"\0"
    return text + b"\0" * (-len(text) % 4)


def osc_message(address: str | bytes, args: list[tuple[str, object]]) -> bytes:
    """An OSC message: `args` as (type tag, value) with tags i, h, f, d, s, T, F, N."""
    address = address.encode("utf-8", "surrogatepass") if isinstance(address, str) else address
    tags, body = ",", b""
    for tag, value in args:
        tags += tag
        if tag in "ihfd":
            body += struct.pack(">" + {"i": "i", "h": "q", "f": "f", "d": "d"}[tag], value)
        elif tag == "s":
            body += _string(value.encode("utf-8", "surrogatepass"))
    return _string(address) + _string(tags.encode()) + body


def osc_bundle(contents: list[bytes]) -> bytes:
    return b"#bundle\0" + struct.pack(">Q", 1) + b"".join(struct.pack(">i", len(c)) + c for c in contents)


def osc_frame(frame: HandFrame, stamp: float | None = None) -> list[bytes]:
    messages = []
    for side in ("left", "right"):
        hand = frame.hand(side)
        messages.append(osc_message(f"/studio/hand/{side}/palm", [("d", float(v)) for v in hand.palm_position]))
        messages.append(osc_message(f"/studio/hand/{side}/fingers", [("d", float(v)) for v in hand.finger_bends]))
        messages.append(osc_message(f"/studio/hand/{side}/confidence", [("f", hand.confidence)]))
    return messages + [osc_message("/studio/frame", [("d", frame.timestamp if stamp is None else stamp)])]


_ODD_ARGS = [("d", math.nan), ("d", math.inf), ("d", 1e308), ("d", -1e300), ("f", math.nan), ("h", 2**63 - 1),
             ("i", -(2**31)), ("s", "x"), ("s", "\ud800"), ("T", True), ("N", None)]
_ODD_ADDRESSES = ["/studio/hand/*/palm", "/studio/hand/left/[", "/studio/{frame", "/studio", "/studio/", "",
                  "/studio/hand/middle/palm", "/other/thing", "/studio/frame/", "\ud800", b"/studio/\xff"]


def mutate_osc(rng: random.Random, frame: HandFrame) -> list[bytes]:
    """The datagrams of one mutant frame: odd arguments or addresses, bytes edits, garbage, bundles
    nested thousands deep, over 8 KB, or empty."""
    messages = osc_frame(frame, stamp=rng.choice([None, None, 1e300, -1e300, 0.0, frame.timestamp - 100]))
    kind = rng.choice(["args", "args", "address", "bytes", "garbage", "nested", "big", "empty"])
    if kind == "args":
        i = rng.randrange(len(messages))
        address = messages[i][:messages[i].index(b"\0")]
        count = rng.choice([0, 1, 2, 3, 5, 6])
        messages[i] = osc_message(address, [rng.choice(_ODD_ARGS) for _ in range(count)])
    elif kind == "address":
        messages[rng.randrange(len(messages))] = osc_message(rng.choice(_ODD_ADDRESSES), [("d", 1.0)] * 3)
    elif kind == "bytes":
        i = rng.randrange(len(messages))
        messages[i] = mutate_bytes(rng, messages[i])
    elif kind == "garbage":
        head = rng.choice([b"", b"#bundle\0", b"/studio/frame\0\0\0,d\0\0"])
        return [head + bytes(rng.randrange(256) for _ in range(rng.randrange(40)))]
    elif kind == "nested":
        datagram = osc_bundle(messages)
        for _ in range(rng.choice([2, 100, 1000, 3000])):
            datagram = osc_bundle([datagram])
        return [datagram]
    elif kind == "big":
        return [osc_bundle(messages * rng.choice([20, 60, 150]))]  # about 8, 25 and 63 KB
    elif kind == "empty":
        return [osc_bundle([])]
    return [osc_bundle(messages)] if rng.random() < 0.5 else messages


def udp_sized(datagrams: list[bytes]) -> list[bytes]:
    """The datagrams UDP over IPv4 can carry (65,507 bytes at most)."""
    return [d for d in datagrams if len(d) <= 65507]


def check_osc(mutant: list[bytes], frames: list[HandFrame], at: int) -> str:
    """`mutant`'s datagrams between good frames around `at`: each datagram counted at least once;
    LOADED when one of its messages was accepted."""
    from studio.runtime.devices.osc import OscDevice

    device = OscDevice(port=0)  # not started: the case hands it the datagrams as its thread would
    stream = _Stream()
    device._push = lambda frame, **_: stream._push(frame)
    good = [(osc_bundle(osc_frame(frames[i])), False) for i in [*range(at - AROUND, at), *range(at + 1, at + 1 + AROUND)]]
    accepted, logged = False, _Records()
    logging.getLogger().addHandler(logged)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for datagram, bad in good[:AROUND] + [(d, True) for d in udp_sized(mutant)] + good[AROUND:]:
            stream.now += _DT
            before, refused = device.stats.messages, device.stats.malformed + device.stats.skipped
            device.receive(datagram)
            counted = device.stats.messages - before
            assert counted >= 1, "a datagram changed no counter"
            accepted |= bad and device.stats.malformed + device.stats.skipped - refused < counted
        _check_outputs(stream, len(good))
    logging.getLogger().removeHandler(logged)
    assert not logged.records, f"python-osc logged {logged.records[0].getMessage()[:200]!r}"
    return LOADED if accepted else REFUSED


class _Records(logging.Handler):
    """Keeps what is logged (python-osc logs to the root logger on some bytes)."""

    def __init__(self) -> None:
        super().__init__()
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record)


def live_osc(datagrams: list[bytes]) -> tuple[ParseStats, ParseStats, str]:
    """Send `datagrams` over UDP to a started OscDevice, each once all messages of the ones before
    were counted (so no socket buffer overflows; waiting for the first message of a bundle of 1,000
    let 60 KB datagrams pile up, and the counts were read before the last ones were handled): (its
    stats, the stats of the same datagrams handed to a device offline, what it printed)."""
    from studio.runtime.devices.osc import OscDevice

    offline, counted = OscDevice(port=0), []
    offline._push = lambda frame, **_: None
    for datagram in datagrams:
        offline.receive(datagram)
        counted.append(offline.stats.messages)
    printed = io.StringIO()
    with redirect_stderr(printed), OscDevice(port=0) as device:
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for datagram, total in zip(datagrams, counted):
            sender.sendto(datagram, device.address)
            deadline = time.monotonic() + 2
            while device.stats.messages < total and time.monotonic() < deadline:
                time.sleep(0.0001)
        sender.close()
        return device.stats, offline.stats, printed.getvalue()


def live_leap(messages: list[str | bytes], interval: float = 0.0002) -> tuple[ParseStats, ParseStats, str]:
    """Stream `messages` from a WebSocket server on loopback to a started UltraleapDevice: (its
    stats once all arrived, the stats of parsing them offline with the greeting, what it printed)."""
    from leap_server import GREETING, LeapServer
    from studio.runtime.devices.ultraleap import UltraleapDevice

    offline = ParseStats()
    for message in [GREETING, *messages]:
        parse_message(message, offline)
    printed = io.StringIO()
    server = LeapServer(messages, interval=interval)
    device = UltraleapDevice(f"ws://127.0.0.1:{server.port}/v6.json", reconnect_min_s=0.05, reconnect_max_s=0.2)
    try:
        with redirect_stderr(printed):
            device.start()
            deadline = time.monotonic() + 30 + len(messages) * interval * 3
            while device.stats.messages < offline.messages and time.monotonic() < deadline:
                time.sleep(0.05)
        assert device.connections == 1 and device.status == "connected", device.status
        return device.stats, offline, printed.getvalue()
    finally:
        device.stop()
        server.kill()
