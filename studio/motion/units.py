"""Length units: how many metres one file unit is, estimated from the skeleton's proportions.

BVH files carry no unit. Thresholds of the method (METHOD.md §8: every joint within 10 cm) and the
viewport need metres, so the character's scale is estimated once and recorded in the project.

Stature rule: stature = (thigh + shin) / (0.245 + 0.246), the hip-knee and knee-ankle segment
lengths as shares of stature from Drillis & Contini's anthropometric table. Only the legs are used:
across the seven skeleton families of shared/data the pelvis-to-neck length is 0.28 (CMU, whose
neck joint sits at mid-chest) to 0.69 (AV_8Walk) of the leg length, the head chain is missing or
zero-length (Bandai's head End Site is zero, so its top joint is ~20% below the top of the head),
and the arms come out 10-20% short; the legs give 1.63-1.78 m in every family. The unit is the known
unit nearest (in log scale) to 1.70 m / stature-in-units: a person between 1.15 and 2.5 m tall gets
the right unit whichever of the known units the file is in (inch and cmu, the closest pair, are 2.2x
apart).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .roles import JointRoles
from .skeleton import Skeleton

KNOWN_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "inch": 0.0254, "cmu": 0.056444}
THIGH_SHARE = 0.245  # hip -> knee / stature
SHIN_SHARE = 0.246   # knee -> ankle / stature
REFERENCE_STATURE_M = 1.70


@dataclass(frozen=True)
class Scale:
    """unit: a KNOWN_UNITS name, or "custom" for a number given as override."""

    unit: str
    metres_per_unit: float
    height_units: float
    height_m: float


def segment_length(skeleton: Skeleton, top: int, bottom: int) -> float:
    """Rest-pose distance from joint `top` down to its descendant `bottom` (sum of the offsets between)."""
    vector = np.zeros(3)
    j = bottom
    while j != top:
        if j < 0:
            raise ValueError(f"{skeleton.names[bottom]!r} is not below {skeleton.names[top]!r}")
        vector += skeleton.offsets[j]
        j = skeleton.parents[j]
    return float(np.linalg.norm(vector))


def leg_length(skeleton: Skeleton, roles: JointRoles) -> float:
    """Mean over both legs of thigh + shin (hip -> knee -> ankle), file units."""
    legs = [roles.leg(side) for side in "lr"]
    lengths = [segment_length(skeleton, hip, knee) + segment_length(skeleton, knee, ankle) for hip, knee, ankle, _ in legs]
    return float(np.mean(lengths))


def stature_units(skeleton: Skeleton, roles: JointRoles) -> float:
    """Estimated stature in file units: the leg length / (0.245 + 0.246)."""
    return leg_length(skeleton, roles) / (THIGH_SHARE + SHIN_SHARE)


def estimate_scale(skeleton: Skeleton, roles: JointRoles, override: str | float | None = None) -> Scale:
    """Metres per file unit: the known unit that makes the skeleton closest to 1.70 m tall.

    override: a KNOWN_UNITS name, or metres per unit as a number; replaces the estimate.
    height_m = stature_units * metres_per_unit (the module docstring gives the stature rule).
    """
    height = stature_units(skeleton, roles)
    if override is None:
        estimate = REFERENCE_STATURE_M / height
        unit = min(KNOWN_UNITS, key=lambda name: abs(math.log(KNOWN_UNITS[name] / estimate)))
        metres = KNOWN_UNITS[unit]
    elif isinstance(override, str):
        if override not in KNOWN_UNITS:
            raise ValueError(f"unknown unit {override!r}; known units are {', '.join(KNOWN_UNITS)}")
        unit, metres = override, KNOWN_UNITS[override]
    else:
        metres = float(override)
        if not (math.isfinite(metres) and metres > 0):
            raise ValueError(f"metres per unit must be a positive number, not {override!r}")
        unit = next((name for name, value in KNOWN_UNITS.items() if math.isclose(value, metres)), "custom")
    return Scale(unit, metres, height, height * metres)
