"""Curves of a motion's end effectors over its frames, to find its key pose on the timeline: the
height, speed and reach from the pelvis of the hands, feet, head and the centre of mass, in metres
and metres per second, in the motion's local frame (METHOD §3: origin on the ground at the base
foot, y up), whatever units the file uses."""
from __future__ import annotations

import numpy as np

from studio.motion.roles import JointRoles

from .character import LocalFrame
from .mass import centre_of_mass

EFFECTORS = {"left hand": "hand_l", "right hand": "hand_r", "left foot": "ankle_l", "right foot": "ankle_r",
             "head": "head", "centre of mass": None}
"""The effectors by name, and the joint role of each (None: the whole body's centre of mass)."""
QUANTITIES = {"reach from the pelvis": "m", "height": "m", "speed": "m/s"}
"""What a curve shows, and its unit."""


def effector_positions(positions: np.ndarray, roles: JointRoles, name: str) -> np.ndarray:
    """(F, J, 3) joint positions -> (F, 3) positions of effector `name` (a key of EFFECTORS)."""
    role = EFFECTORS[name]
    return centre_of_mass(positions, roles) if role is None else positions[:, roles[role]]


def effector_curve(positions: np.ndarray, roles: JointRoles, frame: LocalFrame, frame_time: float,
                   name: str, quantity: str) -> np.ndarray:
    """(F,) the `quantity` (a key of QUANTITIES) of effector `name` at every frame.

    positions: (F, J, 3) world joint positions in metres, y up; frame: the motion's local frame.
    height: the effector's y in the local frame (its ground is y = 0); speed: |dp/dt| by central
    differences (one-sided at the ends), m/s; reach from the pelvis: |p - p_pelvis|, m.
    """
    local = (positions - frame.origin) @ frame.matrix
    point = effector_positions(local, roles, name)
    if quantity == "height":
        return point[:, 1].copy()
    if quantity == "speed":
        if len(point) < 2:
            return np.zeros(len(point))
        return np.linalg.norm(np.gradient(point, frame_time, axis=0), axis=-1)
    if quantity == "reach from the pelvis":
        return np.linalg.norm(point - local[:, roles["pelvis"]], axis=-1)
    raise ValueError(f"unknown quantity {quantity!r}; expected one of {', '.join(QUANTITIES)}")
