"""A Leap v6 WebSocket server on loopback for tests, streaming a real recording."""
import asyncio
import json
import threading

import pytest
from websockets.asyncio.server import serve
from websockets.exceptions import ConnectionClosed

GREETING = json.dumps({"serviceVersion": "5.17.1", "version": 6})


@pytest.fixture(scope="module")
def claps(data_dir):
    """The three-claps frames as v6 WebSocket messages (403 frames, both hands in every one)."""
    document = json.loads((data_dir / "hands" / "leapjs-playback" / "three-claps.json").read_text())
    return [json.dumps(frame) for frame in document["frames"]]


class LeapServer:
    """A Leap v6 WebSocket server on its own thread: greets, then sends `messages` at one per
    `interval` s (on a fixed schedule) to each client, and records what clients send."""

    def __init__(self, messages, interval=0.001, port=0):
        self.messages, self.interval, self.port = messages, interval, port
        self.received: list[str] = []
        self.sent = 0
        self._ready = threading.Event()
        self._thread = threading.Thread(target=asyncio.run, args=(self._main(),), daemon=True)
        self._thread.start()
        assert self._ready.wait(2), "the test server did not start"

    async def _handler(self, socket):
        async def listen():
            try:
                async for message in socket:
                    self.received.append(message)
            except ConnectionClosed:  # killed
                pass

        listener = asyncio.create_task(listen())
        start = asyncio.get_running_loop().time()
        try:
            await socket.send(GREETING)
            for i, message in enumerate(self.messages):
                await socket.send(message)
                self.sent += 1
                await asyncio.sleep(start + (i + 1) * self.interval - asyncio.get_running_loop().time())
        except ConnectionClosed:  # killed
            pass
        await listener

    async def _main(self):
        self._loop = asyncio.get_running_loop()
        self._stop = asyncio.Event()
        async with serve(self._handler, "127.0.0.1", self.port, compression=None) as server:
            self.port = server.sockets[0].getsockname()[1]
            self._server = server
            self._ready.set()
            await self._stop.wait()
            for connection in list(server.connections):
                connection.transport.abort()  # killed: no closing handshake

    def kill(self):
        self._loop.call_soon_threadsafe(self._stop.set)
        self._thread.join(2)
