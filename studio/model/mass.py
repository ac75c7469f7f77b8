"""Whole-body centre of mass from joint positions (METHOD §5, Eq. 4).

Segment masses (fraction of body mass) and centre-of-mass locations (fraction of the segment
length from its proximal joint) from D. A. Winter, *Biomechanics and Motor Control of Human
Movement*, 4th ed., Wiley 2009, Table 4.1 (after Dempster 1955): trunk 0.497 at 0.50 (hips to
shoulders), head and neck 0.081 (taken at the head joint), upper arm 0.028 at 0.436, forearm 0.016
at 0.430, hand 0.006 (at the wrist joint), thigh 0.100 at 0.433, leg 0.0465 at 0.433, foot 0.0145
at 0.50 (ankle to toes, at the ankle where a skeleton has no toes). The fractions sum to 1.
"""
from __future__ import annotations

import numpy as np

from studio.motion.roles import JointRoles


def _limb(side: str, roles: JointRoles):
    toes = roles.get(f"toes_{side}")
    ankle = roles[f"ankle_{side}"]
    return [
        (0.028, roles[f"upper_arm_{side}"], roles[f"forearm_{side}"], 0.436),
        (0.016, roles[f"forearm_{side}"], roles[f"hand_{side}"], 0.430),
        (0.006, roles[f"hand_{side}"], roles[f"hand_{side}"], 0.0),
        (0.100, roles[f"hip_{side}"], roles[f"knee_{side}"], 0.433),
        (0.0465, roles[f"knee_{side}"], ankle, 0.433),
        (0.0145, ankle, ankle if toes is None else toes, 0.5),
    ]


def centre_of_mass(positions: np.ndarray, roles: JointRoles) -> np.ndarray:
    """(..., J, 3) joint positions -> (..., 3) whole-body centre of mass (Winter 2009, Table 4.1)."""
    hips = 0.5 * (positions[..., roles["hip_l"], :] + positions[..., roles["hip_r"], :])
    shoulders = 0.5 * (positions[..., roles["upper_arm_l"], :] + positions[..., roles["upper_arm_r"], :])
    total = 0.497 * (0.5 * (hips + shoulders)) + 0.081 * positions[..., roles["head"], :]
    for side in ("l", "r"):
        for mass, proximal, distal, along in _limb(side, roles):
            p, d = positions[..., proximal, :], positions[..., distal, :]
            total = total + mass * (p + along * (d - p))
    return total
