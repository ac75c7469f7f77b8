"""Resampling a motion sampled at irregular times to a fixed frame rate (slerp, linear)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.resample import frame_times, resample
from studio.motion.rotations import matrix_to_euler

WALK = "bandai/walk/dataset-1_walk_normal_001.bvh"


def _spinning(skeleton, times, omega, velocity):
    """Every joint turning about Y at omega rad/s, the root moving at velocity (3,) units/s."""
    n, joints = len(times), skeleton.num_joints
    angles = np.repeat(omega * times, joints)
    local = Rotation.from_rotvec(angles[:, None] * [0.0, 1.0, 0.0]).as_matrix().reshape(n, joints, 3, 3)
    euler = matrix_to_euler(local, [skeleton.rotation_order(j) for j in range(joints)])
    translations = np.broadcast_to(skeleton.offsets, (n, joints, 3)).copy()
    translations[:, 0] = times[:, None] * velocity
    return Motion(skeleton, translations, euler, 1.0)


def test_irregular_samples_of_a_steady_turn_come_out_exact_at_every_frame(data_dir):
    skeleton = bvh.load(data_dir / WALK).skeleton
    rng = np.random.default_rng(7)
    times = np.concatenate([[0.0, 0.0], np.cumsum(rng.uniform(0.008, 0.040, 120))])  # a repeated first tick
    velocity = np.array([30.0, 0.0, -12.0])
    out = resample(_spinning(skeleton, times, 2.0, velocity), times, 30)
    assert out.frame_time == 1 / 30
    assert abs((out.num_frames - 1) / 30 - times[-1]) <= 0.5 / 30  # the duration, within half a frame
    # slerp is exact on a steady turn; the last frame's time may pass the last sample by < half a frame
    exact = _spinning(skeleton, np.minimum(np.arange(out.num_frames) / 30, times[-1]), 2.0, velocity)
    np.testing.assert_allclose(out.global_positions(), exact.global_positions(), atol=1e-6)


def test_a_regular_motion_at_its_own_rate_is_unchanged(data_dir):
    motion = bvh.load(data_dir / WALK).slice(0, 90)
    out = resample(motion, np.arange(90) * motion.frame_time, round(1 / motion.frame_time))
    assert out.num_frames == 90
    np.testing.assert_allclose(out.global_positions(), motion.global_positions(), atol=0.01)  # cm (0.0333333 s is not 1/30)


def test_a_capture_thinned_to_irregular_frames_comes_back_within_millimetres(data_dir):
    motion = bvh.load(data_dir / WALK)  # 195 frames, 6.5 s at 30 fps
    rng = np.random.default_rng(3)
    kept = np.unique(np.concatenate([[0], np.cumsum(rng.integers(1, 3, 150))]))
    kept = kept[kept < motion.num_frames]
    thinned = Motion(motion.skeleton, motion.translations[kept], motion.euler[kept], 1.0)
    out = resample(thinned, kept * motion.frame_time, 30)
    frames = np.round(np.arange(out.num_frames) / 30 / motion.frame_time).astype(int)
    error_cm = np.linalg.norm(out.global_positions() - motion.global_positions()[frames], axis=-1)
    assert error_cm.max() < 2.5 and np.median(error_cm) < 0.05  # a dropped 30 fps frame, at walking speed


def test_bad_times_are_refused(data_dir):
    motion = bvh.load(data_dir / WALK).slice(0, 3)
    with pytest.raises(ValueError, match="must not decrease"):
        resample(motion, np.array([0.0, 0.2, 0.1]), 30)
    with pytest.raises(ValueError, match="3 frames"):
        resample(motion, np.array([0.0, 0.1]), 30)
    with pytest.raises(ValueError, match="> 0 frames per second"):
        frame_times(1.0, 0)
    assert len(frame_times(1.0, 24)) == 25
