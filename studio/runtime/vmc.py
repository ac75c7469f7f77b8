"""Live output over the VMC protocol: each displayed pose goes out as one OSC bundle over UDP.

VSeeFace, Warudo, VNyan, Unity's EVMC4U and Blender's VMC4B receive it (default port 39539).
One bundle per pose, its messages in this order (python-osc builds them; floats are float32):

  /VMC/Ext/Root/Pos  "root" px py pz qx qy qz qw   the world origin, identity: the whole path is
                                                   in the Hips position, so a receiver that
                                                   ignores the root still sees the body travel
  /VMC/Ext/Bone/Pos  name px py pz qx qy qz qw     one per Unity humanoid bone (`Humanoid.names`):
                                                   its T-pose offset from its parent (Hips: its
                                                   position over the ground) and its rotation
                                                   relative to its parent and to the T-pose rest
  /VMC/Ext/T         t                             seconds since the sender started
  /VMC/Ext/OK        1 3 0                         avatar loaded, calibrated, normal mode

Axes are Unity's: metres, left-handed, Y up, the character facing +Z with its right at +X. From
studio's right-handed axes that is the mirror x -> -x: a position (x, y, z) goes out as
(-x, y, z) and a quaternion (x, y, z, w) as (x, -y, -z, w).
"""
from __future__ import annotations

import socket
import time
from collections.abc import Callable, Iterable

import numpy as np
from scipy.spatial.transform import Rotation

from studio.model.features import Pose
from studio.model.humanoid import Humanoid, humanoid
from studio.runtime.controller import Controller
from studio.runtime.devices.base import require

DEFAULT_HOST, DEFAULT_PORT = "127.0.0.1", 39539
_MIRROR = np.array([-1.0, 1.0, 1.0])
_QUATERNION_MIRROR = np.array([1.0, -1.0, -1.0, 1.0])
_IDENTITY = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


def parse_address(text: str) -> tuple[str, int]:
    """"HOST:PORT", "HOST", ":PORT" or "[IPv6]:PORT" -> (host, port), defaults filled in; ValueError if bad."""
    text = text.strip()
    host, port = text, ""
    if text.startswith("["):
        host, _, rest = text[1:].partition("]")
        if rest and not rest.startswith(":"):
            raise ValueError(f"{text!r}: expected [IPv6]:PORT")
        port = rest[1:]
    elif text.count(":") == 1:
        host, port = text.split(":")
    try:
        number = int(port) if port else DEFAULT_PORT
    except ValueError:
        raise ValueError(f"{text!r}: the port must be a number, not {port!r}") from None
    if not 0 < number < 65536:
        raise ValueError(f"{text!r}: the port must be 1-65535")
    return host or DEFAULT_HOST, number


def rig_for(controller: Controller) -> Humanoid:
    """The humanoid of a controller's character, its T-pose from the pose model's average pose."""
    model = controller.pose_model
    return humanoid(model.features.character, model.features.decode(model.feature(np.zeros(model.k))))


def to_unity(positions: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Studio positions (..., 3) and rotation matrices (..., 3, 3) -> Unity positions (..., 3) and
    quaternions (..., 4) in (x, y, z, w) order."""
    quaternions = Rotation.from_matrix(rotations.reshape(-1, 3, 3)).as_quat().reshape(rotations.shape[:-2] + (4,))
    return positions * _MIRROR, quaternions * _QUATERNION_MIRROR


class VmcSender:
    """Sends poses of one character to a VMC receiver. After start() nothing raises: a failure
    shows in `status` ("error: ...") and `failed` counts the bundles that did not go out."""

    def __init__(self, rig: Humanoid, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
                 clock: Callable[[], float] = time.monotonic):
        self._bundles = require("pythonosc.osc_bundle_builder", "python-osc", "osc", "VMC output")
        self._messages = require("pythonosc.osc_message_builder", "python-osc", "osc", "VMC output")
        self.rig, self.host, self.port, self.clock = rig, host, port, clock
        self.status, self.sent, self.failed = "stopped", 0, 0
        self._socket: socket.socket | None = None
        self._target = None
        self._start = 0.0

    @property
    def address(self) -> str:
        return f"[{self.host}]:{self.port}" if ":" in self.host else f"{self.host}:{self.port}"

    def start(self) -> None:
        """Resolve the receiver's address and open the socket (UDP: nothing is connected)."""
        self.stop()
        try:
            family, kind, proto, _, target = socket.getaddrinfo(self.host, self.port, type=socket.SOCK_DGRAM)[0]
            self._socket = socket.socket(family, kind, proto)
            self._socket.setblocking(False)  # a full send buffer drops a bundle, never stalls the display
        except OSError as error:
            self.status = f"error: {self.address}: {error.strerror or error}"
            return
        self._target, self._start, self.status = target, self.clock(), "sending"

    def stop(self) -> None:
        if self._socket is not None:
            self._socket.close()
        self._socket = None
        self.status = "stopped"

    def bundle(self, pose: Pose, t: float) -> bytes:
        """One pose (world positions (J, 3) metres, rotations (J, 3, 3)) at time t as an OSC bundle."""
        rig = self.rig
        local = rig.local_rotations(pose.global_positions, pose.global_rotations)
        offsets = rig.rest_offsets.copy()
        offsets[rig.parents < 0] = pose.global_positions[rig.joints[rig.parents < 0]]
        positions, quaternions = to_unity(offsets, local)
        builder = self._bundles.OscBundleBuilder(self._bundles.IMMEDIATELY)
        builder.add_content(self._message("/VMC/Ext/Root/Pos", "root", *_IDENTITY))
        for name, p, q in zip(rig.names, positions.tolist(), quaternions.tolist()):
            builder.add_content(self._message("/VMC/Ext/Bone/Pos", name, *p, *q))
        builder.add_content(self._message("/VMC/Ext/T", float(t)))
        builder.add_content(self._message("/VMC/Ext/OK", 1, 3, 0))
        return builder.build().dgram

    def _message(self, address: str, *args):
        builder = self._messages.OscMessageBuilder(address)
        for arg in args:
            builder.add_arg(arg)
        return builder.build()

    def send(self, pose: Pose) -> bool:
        """Send one pose now; False (and `failed` counted) when it could not go out."""
        if self._socket is None:
            return False
        try:
            self._socket.sendto(self.bundle(pose, self.clock() - self._start), self._target)
        except OSError as error:  # a full buffer, no route to the host, ...
            self.failed += 1
            self.status = f"error: {self.address}: {error.strerror or error}"
            return False
        self.sent += 1
        self.status = "sending"
        return True


def play(steps: Iterable[tuple[float, Pose]], sender: VmcSender,
         sleep: Callable[[float], None] = time.sleep) -> float:
    """Send (dt, pose) steps at their real rate, each pose once its time has come; returns the
    seconds it took. A step that falls behind is sent at once, and the next ones keep the schedule."""
    start = due = sender.clock()
    for dt, pose in steps:
        due += dt
        wait = due - sender.clock()
        if wait > 0:
            sleep(wait)
        sender.send(pose)
    return sender.clock() - start
