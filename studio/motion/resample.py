"""A motion sampled at irregular times, resampled at a fixed frame rate.

A live take is stepped at display rate, whose ticks are neither regular nor the rate an animator
works at. `resample` places output frame k at time k / fps (k = 0 .. round(duration · fps)), and
takes each joint's local rotation there by slerp between the two samples around it and its local
translation by linear interpolation, so the file's duration is the take's within half a frame.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from .motion import Motion
from .rotations import euler_to_matrix, matrix_to_euler


def frame_times(duration: float, fps: float) -> np.ndarray:
    """(K,) times k / fps of the frames covering [0, duration], K = round(duration · fps) + 1."""
    if not fps > 0:
        raise ValueError(f"a frame rate must be > 0 frames per second, got {fps!r}")
    return np.arange(int(round(max(duration, 0.0) * fps)) + 1) / fps


def resample(motion: Motion, times: np.ndarray, fps: float) -> Motion:
    """`motion` whose frame i was sampled at times[i] (F,) seconds (non-decreasing; a later sample
    at the same time replaces an earlier one), as a motion of frame time exactly 1 / fps that
    starts at times[0]: rotations by slerp, translations linearly."""
    times = np.asarray(times, dtype=float)
    if times.shape != (motion.num_frames,):
        raise ValueError(f"{len(times)} sample times for {motion.num_frames} frames")
    if motion.num_frames == 0:
        raise ValueError("nothing to resample: the motion has no frames")
    if (np.diff(times) < 0).any():
        raise ValueError("sample times must not decrease")
    keep = np.append(np.diff(times) > 0, True)  # the last sample at each time
    times, translations, euler = times[keep] - times[0], motion.translations[keep], motion.euler[keep]
    out_times = frame_times(times[-1], fps)
    orders = motion.rotation_orders
    if len(times) == 1:
        out_translations = np.repeat(translations, len(out_times), axis=0)
        out_euler = np.repeat(euler, len(out_times), axis=0)
    else:
        query = np.minimum(out_times, times[-1])
        lo = np.clip(np.searchsorted(times, query, side="right") - 1, 0, len(times) - 2)
        a = ((query - times[lo]) / (times[lo + 1] - times[lo]))[:, None, None]
        out_translations = (1 - a) * translations[lo] + a * translations[lo + 1]
        local = euler_to_matrix(euler, orders)
        rotations = np.stack([Slerp(times, Rotation.from_matrix(local[:, j]))(query).as_matrix()
                              for j in range(motion.skeleton.num_joints)], axis=1)
        out_euler = matrix_to_euler(rotations, orders)
    return Motion(motion.skeleton, out_translations, out_euler, 1.0 / fps)
