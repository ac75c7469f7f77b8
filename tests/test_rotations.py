"""The per-step rotation helpers (studio.motion.rotations) give scipy's rotations, on real joints."""
import numpy as np
from scipy.spatial.transform import Rotation

from studio.model.character import yaw_matrix
from studio.motion import bvh
from studio.motion.rotations import HALF_TURN_COS, matrix_of_rotvec, rotvec_of_matrix


def _local_rotations(data_dir) -> np.ndarray:
    motion = bvh.load(data_dir / "bandai" / "walk" / "dataset-1_walk_normal_001.bvh")
    return motion.local_rotations(np.arange(0, motion.num_frames, 4)).reshape(-1, 3, 3)


def test_rotation_vectors_both_ways_match_scipy_on_a_walks_joints(data_dir):
    matrices = _local_rotations(data_dir)
    rotvecs = Rotation.from_matrix(matrices).as_rotvec()
    np.testing.assert_allclose(rotvec_of_matrix(matrices), rotvecs, rtol=0, atol=1e-12)
    np.testing.assert_allclose(matrix_of_rotvec(rotvecs), matrices, rtol=0, atol=1e-14)


def test_no_turn_tiny_turns_and_near_half_turns_match_scipy():
    axis = np.array([0.48, -0.6, 0.64])
    angles = np.array([0.0, 1e-300, 1e-12, 1e-6, np.arccos(HALF_TURN_COS) - 1e-9, np.arccos(HALF_TURN_COS) + 1e-9,
                       np.pi - 1e-7, np.pi])
    rotvecs = angles[:, None] * axis
    matrices = Rotation.from_rotvec(rotvecs).as_matrix()
    np.testing.assert_allclose(matrix_of_rotvec(rotvecs), matrices, rtol=0, atol=1e-15)
    np.testing.assert_allclose(rotvec_of_matrix(matrices), Rotation.from_matrix(matrices).as_rotvec(), rtol=0, atol=1e-12)
    assert (matrix_of_rotvec(np.zeros(3)) == np.eye(3)).all() and (rotvec_of_matrix(np.eye(3)) == 0).all()


def test_yaw_matrices_of_an_array_are_scipys():
    yaws = np.linspace(-7.0, 7.0, 29).reshape(29, 1)
    np.testing.assert_allclose(yaw_matrix(yaws), Rotation.from_euler("Y", yaws).as_matrix().reshape(29, 1, 3, 3),
                               rtol=0, atol=1e-15)
    assert (yaw_matrix(yaws)[3, 0] == yaw_matrix(float(yaws[3, 0]))).all()
