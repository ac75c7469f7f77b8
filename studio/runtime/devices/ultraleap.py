"""Ultraleap / Leap Motion through the tracking service's WebSocket (protocol v6, JSON frames).

The Ultraleap Tracking WebSocket server (or the old Leap Motion service) listens on
ws://127.0.0.1:6437/v6.json. It greets with {"serviceVersion": ..., "version": 6}, then sends
one JSON frame per tracking frame. Like LeapJS, the client says after connecting
{"enableGestures": false}, {"background": <bool>} (frames also while another application has
the focus) and {"focused": true}. Frames are parsed by studio.runtime.leap.parse_message; bad
ones are counted in `stats` and dropped. When the server goes away (or anything unforeseen
breaks the reading of a connection) the device says "disconnected" with the reason and connects
again by itself, waiting reconnect_min_s, doubling up to reconnect_max_s between tries. Needs the optional package websockets (handpuppet-studio[ultraleap]).
"""
from __future__ import annotations

import asyncio
import json
import time

from studio.runtime.devices.base import Backoff, Clock, Device, State, require
from studio.runtime.leap import parse_message

DEFAULT_URL = "ws://127.0.0.1:6437/v6.json"


class UltraleapDevice(Device):
    """WebSocket client of the Ultraleap tracking service, on an asyncio loop in its own thread."""

    name = "ultraleap"

    def __init__(
        self,
        url: str = DEFAULT_URL,
        background: bool = False,
        reconnect_min_s: float = 0.25,
        reconnect_max_s: float = 4.0,
        open_timeout_s: float = 2.0,
        queue_size: int = 1024,
        clock: Clock = time.monotonic,
    ) -> None:
        super().__init__(queue_size, clock)
        self._client = require("websockets.asyncio.client", "websockets", "ultraleap")
        self._errors = require("websockets.exceptions", "websockets", "ultraleap")
        try:
            require("websockets.uri", "websockets", "ultraleap").parse_uri(url)
        except self._errors.InvalidURI as error:
            raise ValueError(str(error)) from None
        self.url = url
        self.background = bool(background)
        self.open_timeout_s = open_timeout_s
        self._backoff = Backoff(reconnect_min_s, reconnect_max_s)
        self._loop: asyncio.AbstractEventLoop | None = None
        self._task: asyncio.Task | None = None

    def hello_messages(self) -> list[dict]:
        """What the client sends after each connection, in order."""
        return [{"enableGestures": False}, {"background": self.background}, {"focused": True}]

    def _run(self) -> None:
        asyncio.run(self._connect_forever())

    def _wake(self) -> None:
        loop, task = self._loop, self._task
        if loop is not None and task is not None:
            try:
                loop.call_soon_threadsafe(task.cancel)
            except RuntimeError:  # the loop has already closed
                pass

    async def _connect_forever(self) -> None:
        self._loop, self._task = asyncio.get_running_loop(), asyncio.current_task()
        try:
            while not self._stopping.is_set():
                try:
                    error = await self._read_one_connection()
                except Exception as unexpected:  # whatever a message did, the device connects again
                    error = f"{type(unexpected).__name__}: {unexpected}"
                lost = State.DISCONNECTED if self.connections else State.CONNECTING
                self._set_state(lost, error)
                await asyncio.sleep(self._backoff.next())
        except asyncio.CancelledError:
            pass
        finally:
            self._loop = self._task = None

    async def _read_one_connection(self) -> str:
        """Connect, send the hello messages, queue frames until the connection ends -> why."""
        try:
            async with self._client.connect(
                self.url, open_timeout=self.open_timeout_s, proxy=None, compression=None
            ) as socket:
                self._set_state(State.CONNECTED)
                self._backoff.reset()
                for message in self.hello_messages():
                    await socket.send(json.dumps(message))
                async for message in socket:
                    frame = parse_message(message, self.stats)
                    if frame is not None:
                        self._push(frame)
            return "the server closed the connection"
        except (OSError, TimeoutError, self._errors.WebSocketException) as error:
            return f"{type(error).__name__}: {error}"
