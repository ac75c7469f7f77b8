"""Gait cycles of a locomotion take (walk, run, dash, walking backward or turning).

A cycle runs from one mid-stance of the base foot to the next: the frames where the other ankle
passes the planted base ankle along the direction of travel. Both ends of a cycle are then the same
phase of the same foot, planted, so consecutive cycles join and the cycles of different takes line
up in normalised time (METHOD §6 blends examples frame by frame). Its key pose is the stride peak
with the base foot leading: the feet farthest apart along the travel, the heel strike of the base
foot, the sharpest extreme of a stride.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import find_peaks

from .tracks import Tracks, smooth, yaw_of

HEADING_S = 0.35
"""The pelvis velocity is averaged over this window into the direction of travel."""
PEAK_SHARE = 0.5
"""A stride peak reaches at least this share of the largest stride in its cycle."""


def odd_frames(tracks: Tracks, seconds: float) -> int:
    """The odd number of frames closest to `seconds` (at least 1)."""
    return max(1, int(round(seconds / tracks.frame_time)) // 2 * 2 + 1)


def heading(tracks: Tracks) -> np.ndarray:
    """(F, 3) unit horizontal direction of the pelvis's travel (y = 0)."""
    velocity = tracks.velocity(tracks.joint("pelvis")) * np.array([1.0, 0.0, 1.0])
    direction = smooth(velocity, odd_frames(tracks, HEADING_S))
    return direction / np.maximum(np.linalg.norm(direction, axis=1, keepdims=True), 1e-9)


def lead(tracks: Tracks, side: str = "l", direction: np.ndarray | None = None) -> np.ndarray:
    """(F,) how far (m) the ankle of `side` is ahead of the other one along the travel (`heading`)."""
    other = "r" if side == "l" else "l"
    direction = heading(tracks) if direction is None else direction
    return np.einsum("fi,fi->f", tracks.foot(side) - tracks.foot(other), direction)


def mid_stances(tracks: Tracks, side: str = "l", ahead: np.ndarray | None = None) -> list[int]:
    """Frames where the other ankle passes the ankle of `side` along the travel while it is on the ground:
    the first frame it is level or ahead. A pass within a frame of either end counts: frame 0 when it
    fell within the frame before it (a take that starts on a mid-stance), and the frame count F (one past
    the last frame) when it falls within the frame after it (a take that ends on one), so the cycle
    [start, F) ending there is whole."""
    ahead = lead(tracks, side) if ahead is None else ahead  # > 0 while `side` leads
    if len(ahead) < 2:
        return []
    ground = np.r_[tracks.on_ground(side), tracks.on_ground(side)[-1]]
    passes = list(np.flatnonzero((ahead[:-1] > 0) & (ahead[1:] <= 0)) + 1)
    if ahead[0] <= 0 < 2 * ahead[0] - ahead[1]:  # extrapolated one frame back, `side` still led
        passes.insert(0, 0)
    if 2 * ahead[-1] - ahead[-2] <= 0 < ahead[-1]:  # extrapolated one frame on, the other ankle is level
        passes.append(len(ahead))
    return [int(f) for f in passes if ground[f]]


def stride_peak(ahead: np.ndarray, start: int, stop: int) -> int | None:
    """The first frame in [start, stop) where the base foot's lead `ahead` (F,) is a local maximum of at
    least `PEAK_SHARE` of its largest there (feet farthest apart); None when it never leads."""
    ahead = ahead[start:stop]
    if len(ahead) < 3 or ahead.max() <= 0:
        return None
    peaks, _ = find_peaks(np.r_[-np.inf, ahead, -np.inf], height=PEAK_SHARE * ahead.max())
    return start + int(peaks[0]) - 1


@dataclass(frozen=True)
class Cycle:
    """One gait cycle [start, stop) from a mid-stance of the base foot to the next; `key` its stride
    peak; `turn` the change of the body's facing over it (radians, positive toward +X)."""

    start: int
    stop: int
    key: int
    turn: float


def cycles(tracks: Tracks, side: str = "l") -> list[Cycle]:
    """Every complete cycle of the base foot `side` in the take, in order."""
    ahead = lead(tracks, side)
    stances = mid_stances(tracks, side, ahead)
    facing = np.unwrap(tracks.facing)
    found = []
    for start, stop in zip(stances, stances[1:]):
        key = stride_peak(ahead, start, stop)
        if key is not None:
            found.append(Cycle(start, stop, key, float(facing[min(stop, len(facing) - 1)] - facing[start])))
    return found


def travel_yaw(tracks: Tracks, start: int, stop: int) -> float:
    """Yaw (radians) of the pelvis's displacement from frame `start` to `stop` - 1."""
    pelvis = tracks.joint("pelvis")
    return float(yaw_of(pelvis[stop - 1] - pelvis[start]))


def path_length(tracks: Tracks, start: int, stop: int) -> float:
    """Metres the pelvis travels horizontally over frames [start, stop)."""
    pelvis = tracks.joint("pelvis")[start:stop, [0, 2]]
    return float(np.linalg.norm(np.diff(pelvis, axis=0), axis=1).sum())
