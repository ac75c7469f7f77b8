"""A VMC receiver for the tests: a loopback UDP socket collecting bundles on a thread, and the
rebuild a receiver does (Unity's humanoid hierarchy, rest offsets, rotations, Unity's axes)."""
from __future__ import annotations

import socket
import threading
import time

import numpy as np
from pythonosc import osc_bundle
from scipy.spatial.transform import Rotation

# Unity's HumanBodyBones hierarchy (the bones studio can map), each bone's parent candidates, nearest first
UNITY_PARENTS = {
    "Spine": ["Hips"], "Chest": ["Spine", "Hips"], "UpperChest": ["Chest", "Spine", "Hips"],
    "Neck": ["UpperChest", "Chest", "Spine", "Hips"], "Head": ["Neck", "UpperChest", "Chest", "Spine", "Hips"],
    **{f"{s}Shoulder": ["UpperChest", "Chest", "Spine"] for s in ("Left", "Right")},
    **{f"{s}UpperArm": [f"{s}Shoulder", "UpperChest", "Chest", "Spine"] for s in ("Left", "Right")},
    **{f"{s}LowerArm": [f"{s}UpperArm"] for s in ("Left", "Right")},
    **{f"{s}Hand": [f"{s}LowerArm"] for s in ("Left", "Right")},
    **{f"{s}UpperLeg": ["Hips"] for s in ("Left", "Right")},
    **{f"{s}LowerLeg": [f"{s}UpperLeg"] for s in ("Left", "Right")},
    **{f"{s}Foot": [f"{s}LowerLeg"] for s in ("Left", "Right")},
    **{f"{s}Toes": [f"{s}Foot"] for s in ("Left", "Right")},
}
ROLE_OF = {"Hips": "pelvis", "Neck": "neck", "Head": "head",
           **{f"{S}{bone}": f"{role}_{s}" for S, s in (("Left", "l"), ("Right", "r")) for bone, role in (
               ("Shoulder", "clavicle"), ("UpperArm", "upper_arm"), ("LowerArm", "forearm"), ("Hand", "hand"),
               ("UpperLeg", "hip"), ("LowerLeg", "knee"), ("Foot", "ankle"), ("Toes", "toes"))}}


def studio_joint(roles, name: str) -> int:
    if name in ("Spine", "Chest"):  # the demo's spine has two joints: Spine, Chest
        return roles.spine[("Spine", "Chest").index(name)]
    return roles[ROLE_OF[name]]


class Receiver:
    """A UDP socket on a free loopback port collecting datagrams on a thread."""

    def __init__(self):
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.socket.bind(("127.0.0.1", 0))
        self.socket.settimeout(0.1)
        self.port = self.socket.getsockname()[1]
        self.datagrams: list[bytes] = []
        self._running = True
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while self._running:
            try:
                self.datagrams.append(self.socket.recv(65536))
            except socket.timeout:
                continue

    def close(self, expected: int, timeout: float = 5.0):
        deadline = time.monotonic() + timeout
        while len(self.datagrams) < expected and time.monotonic() < deadline:
            time.sleep(0.01)
        self._running = False
        self._thread.join()
        self.socket.close()
        return self.datagrams


def messages(datagram: bytes) -> list[tuple[str, list]]:
    bundle = osc_bundle.OscBundle(datagram)
    return [(m.address, list(m.params)) for m in bundle]


def rebuild(bundle, rest: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Global bone positions in Unity axes from one bundle: root, then each bone at its parent's
    position plus the parent's rotation of its rest offset (Hips: at its received position)."""
    root = next(args for address, args in bundle if address == "/VMC/Ext/Root/Pos")
    root_rotation = Rotation.from_quat(root[4:8])
    bones = {args[0]: args[1:] for address, args in bundle if address == "/VMC/Ext/Bone/Pos"}
    positions, rotations = {}, {}
    for name, values in bones.items():  # the sender lists parents first
        local = Rotation.from_quat(values[3:7])
        if name == "Hips":
            positions[name] = np.array(root[1:4]) + root_rotation.apply(values[0:3])
            rotations[name] = root_rotation * local
            continue
        parent = next(p for p in UNITY_PARENTS[name] if p in bones)
        positions[name] = positions[parent] + rotations[parent].apply(rest[name])
        rotations[name] = rotations[parent] * local
    return positions
