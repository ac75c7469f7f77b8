"""What an animator checks in a take, measured on the exported motion as Blender reads it: its
duration against the performance's, the fastest joint, how far a planted foot slides, how often
a planted foot lets go, and how far the leg IK falls short of its targets.

Every figure is a plain number so that `studio perform --report`, the tests and
benchmarks/bench_takes.py print and judge the same ones.
"""
from __future__ import annotations

import numpy as np

from studio.model.character import Character, yaw_matrix
from studio.model.contacts import CONTACT_POINTS
from studio.model.features import FeatureSpace
from studio.motion.motion import Motion

from .take import Take


def joint_speeds(positions: np.ndarray, frame_time: float) -> np.ndarray:
    """(F-1, J) speed of every joint between consecutive frames, m/s, from (F, J, 3) metres."""
    return np.linalg.norm(np.diff(positions, axis=0), axis=-1) / frame_time


def planted_runs(planted: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) frame runs where planted (F,) is true."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], planted.astype(int), [0]])))
    return list(zip(edges[::2], edges[1::2]))


def slide(points: np.ndarray, planted: np.ndarray) -> float:
    """The longest distance (metres) a point (F, 3) moves from where a planted run (F,) starts."""
    runs = planted_runs(planted)
    return max((float(np.linalg.norm(points[a:b] - points[a], axis=-1).max()) for a, b in runs), default=0.0)


def lifts(planted: np.ndarray) -> int:
    """How often a foot lets go: steps where a foot that had its heel or toe planted has neither
    (planted: (F, 4) heels and toes, model.contacts.CONTACT_POINTS)."""
    feet = np.asarray(planted, dtype=bool).reshape(len(planted), 2, 2).any(axis=2)
    return int((feet[:-1] & ~feet[1:]).sum())


def frame_contacts(take: Take, frames: int, fps: float) -> np.ndarray:
    """(frames, 4) the take's contacts at each frame of its motion at `fps`: a point is planted
    at a frame's time when it is in the steps on both sides of that time (the frame is
    interpolated between them)."""
    contacts = np.array([out.contacts for _, _, out in take.steps])
    times, last = np.arange(frames) / fps, len(contacts) - 1
    before = np.clip(np.searchsorted(take.times, times + 1e-9, side="right") - 1, 0, last)
    after = np.clip(np.searchsorted(take.times, times - 1e-9, side="left"), 0, last)
    return contacts[before] & contacts[after]


def ik_miss_mm(take: Take, features: FeatureSpace) -> float:
    """The largest distance (mm) between an ankle target of a decoded step and the ankle the leg
    IK reached, over the take."""
    worst = 0.0
    for _, _, out in take.steps:
        ankles, _ = features.feet(out.feature[None])
        targets = ankles[0] @ yaw_matrix(out.yaw).T + out.position
        reached = out.pose.global_positions[features.ankles]
        worst = max(worst, float(np.linalg.norm(reached - targets, axis=-1).max()))
    return 1000.0 * worst


def measure(take: Take, motion: Motion, character: Character, features: FeatureSpace,
            base_foot: str | None = None) -> dict:
    """The figures of a take and its exported motion (read back from its file, at 1 / frame_time):
    duration_error_frames, fastest_joint_m_s, slide_cm (per planted run of the heels and toes of
    `base_foot` "left" / "right", both feet when None), pin_releases (`lifts` of the steps' planted
    feet) and ik_miss_mm."""
    fps = 1.0 / motion.frame_time
    positions = motion.global_positions() * character.metres_per_unit
    contacts = frame_contacts(take, motion.num_frames, fps)
    sides = ("l", "r") if base_foot is None else (base_foot[0],)
    points = [k for k, name in enumerate(CONTACT_POINTS) if name[-1] in sides]
    slides = [slide(positions[:, features.contact_joints[k]], contacts[:, k]) for k in points]
    speeds = joint_speeds(positions, motion.frame_time)
    return {
        "duration_s": round(take.duration, 4),
        "duration_error_frames": abs((motion.num_frames - 1) / fps - take.duration) * fps,
        "fastest_joint_m_s": float(speeds.max()) if speeds.size else 0.0,
        "fastest_joint": character.skeleton.names[int(np.argmax(speeds.max(axis=0)))] if speeds.size else None,
        "slide_cm": 100.0 * max(slides, default=0.0),
        "pin_releases": lifts(np.array([out.contacts for _, _, out in take.steps]).reshape(-1, 4)),
        "ik_miss_mm": ik_miss_mm(take, features),
    }
