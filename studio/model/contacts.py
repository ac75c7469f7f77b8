"""Foot contacts: when a heel or a toe of an example motion is planted (METHOD §3: the feet stay
where the examples had them).

The contact points are, per foot, the heel (the ankle joint: few skeletons have a heel) and the
toes (the ankle where a skeleton has none), in the order CONTACT_POINTS. A point is planted in a
frame when it is within CONTACT_HEIGHT_M of its floor height and moves slower than
CONTACT_SPEED_M_S, both in the example's local frame (y up); its floor height is the project's:
a low percentile of the point's height over all the example frames, so a skeleton whose ankle
joint stands 12 cm above the sole is measured from there. One frame of noise neither lifts nor
plants a foot.

Files need not share a floor (a retarget may put the toe joints at y = 0, another capture the
soles): `ground_height` measures a file's floor where its feet rest, and the example's local frame
(model.character.local_frame) stands it on the character's.
"""
from __future__ import annotations

import numpy as np

CONTACT_POINTS = ("heel_l", "toe_l", "heel_r", "toe_r")
CONTACT_HEIGHT_M = 0.03
CONTACT_SPEED_M_S = 0.3
FLOOR_PERCENTILE = 5.0


def floor_heights(points: np.ndarray) -> np.ndarray:
    """(4,) floor height of each contact point: a low percentile of its heights.

    points: (N, 4, 3) contact point positions (metres, y up) over example frames.
    """
    return np.percentile(points[..., 1], FLOOR_PERCENTILE, axis=0)


def ground_height(points: np.ndarray, frame_time: float) -> float:
    """A motion's floor (metres): the median over its frames of the lowest contact point among those
    slower than CONTACT_SPEED_M_S (a resting heel or toe), frames with none left out; the lowest
    point's height over all frames when no point ever rests.

    points: (T, 4, 3) contact point positions (metres, y up), frame_time: seconds per frame.
    """
    if len(points) < 3:
        return float(points[..., 1].min())
    speed = np.linalg.norm(np.gradient(points, frame_time, axis=0), axis=-1)
    lowest = np.where(speed < CONTACT_SPEED_M_S, points[..., 1], np.inf).min(axis=1)
    resting = np.isfinite(lowest)
    return float(np.median(lowest[resting]) if resting.any() else points[..., 1].min())


def planted(points: np.ndarray, floor: np.ndarray) -> np.ndarray:
    """(..., 4) bool: the points (..., 4, 3) within CONTACT_HEIGHT_M of their floor (4,)."""
    return points[..., 1] < floor + CONTACT_HEIGHT_M


def detect_contacts(points: np.ndarray, frame_time: float, floor: np.ndarray) -> np.ndarray:
    """(T, 4) bool contacts of a motion's contact points (T, 4, 3) sampled every frame_time s:
    near the floor and slow (central-difference speed); a one-frame gap is closed, then a
    one-frame contact dropped."""
    if len(points) < 3:
        return planted(points, floor)
    speed = np.linalg.norm(np.gradient(points, frame_time, axis=0), axis=-1)
    c = planted(points, floor) & (speed < CONTACT_SPEED_M_S)
    c[1:-1] |= c[:-2] & c[2:]
    c[1:-1] &= c[:-2] | c[2:]
    return c
