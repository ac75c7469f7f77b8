"""Feature vectors (METHOD §3): local frame, decode(encode) in millimetres, encode(decode), leg IK rules."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from studio.motion import bvh
from studio.motion.roles import detect_roles
from studio.model.character import Character, LocalFrame, local_frame
from studio.model.features import FeatureSpace


@pytest.fixture(scope="module")
def bandai(data_dir):
    """Every frame of every Bandai take, each in its own local frame (left base foot, auto yaw)."""
    motions = [bvh.load(p) for p in sorted((data_dir / "bandai").rglob("*.bvh"))]
    character = Character(motions[0].skeleton, detect_roles(motions[0].skeleton), 0.01)
    parts = []
    for m in motions:
        frame = local_frame(character, m, 0, "left", None)
        positions, world, local = character.transforms(m, np.arange(m.num_frames))
        parts.append((*frame.to_local(positions, world), local))
    positions, world, local = (np.concatenate(x) for x in zip(*parts))
    space = FeatureSpace(character, positions[::7], world[::7], local[::7])
    return character, space, positions, world, local


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5, np.pi])
def test_local_frame_is_right_handed_with_z_along_the_orientation(yaw):
    m = LocalFrame(np.zeros(3), yaw).matrix
    x, y, z = m.T
    assert np.linalg.det(m) == pytest.approx(1.0)
    np.testing.assert_allclose(np.cross(y, x := np.cross(y, z)), -z, atol=1e-12)
    np.testing.assert_allclose(y, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(z, [np.sin(yaw), 0, np.cos(yaw)], atol=1e-12)


def test_local_frame_origin_is_the_base_foot_on_the_ground(data_dir):
    m = bvh.load(data_dir / "bandai/walk/dataset-1_walk_normal_001.bvh")
    character = Character(m.skeleton, detect_roles(m.skeleton), 0.01)
    frame = local_frame(character, m, 10, "right", 5.0)
    ankle = m.global_positions()[10, character.roles["ankle_r"]] * 0.01
    np.testing.assert_allclose(frame.origin, [ankle[0], 0.0, ankle[2]])
    assert frame.yaw == pytest.approx(np.radians(5.0))
    walk_yaw = local_frame(character, m, 0, "left", None).yaw  # walks toward +Z
    assert abs(np.degrees(walk_yaw)) < 15


def test_feature_layout_has_the_method_dofs(bandai):
    _, space, *_ = bandai
    # pelvis 6 + feet 12 + knee swivels 2 + 12 upper-body joints x 3 = 56 (METHOD §3: ~52)
    assert space.size == 56
    assert [space.character.skeleton.names[j] for j in space.joints][:4] == ["Spine", "Chest", "Neck", "Head"]


def test_decode_encode_reproduces_every_joint_of_every_frame_within_1mm(bandai):
    character, space, positions, world, local = bandai
    pose = space.decode(space.encode(positions, world, local))
    body = [j for j in range(character.skeleton.num_joints) if j not in space.ancestors]
    error_mm = 1000 * np.linalg.norm(pose.global_positions[:, body] - positions[:, body], axis=-1)
    assert positions.shape[0] > 8000
    assert error_mm.max() < 1.0, f"max {error_mm.max():.3f} mm"
    assert np.median(error_mm) < 1e-3  # Bandai position channels differ from OFFSET by ~1e-6 cm


def _angle(a, b):
    return Rotation.from_matrix(np.swapaxes(a, -1, -2) @ b).magnitude()


def test_encode_decode_gives_back_the_same_rotations_and_positions(bandai):
    character, space, positions, world, local = bandai
    rng = np.random.default_rng(3)
    f = space.encode(positions[::40], world[::40], local[::40])
    f[:, space.layout["joint_rotations"]] += rng.normal(scale=0.15, size=(len(f), space.size - 20))
    f[:, space.layout["pelvis_rotation"]] += rng.normal(scale=0.1, size=(len(f), 3))
    f[:, space.layout["foot_l_position"]] += rng.normal(scale=0.03, size=(len(f), 3))
    pose = space.decode(f)
    hip, knee, ankle = space.legs["l"]
    reach = np.linalg.norm(pose.global_positions[:, ankle] - pose.global_positions[:, hip], axis=-1)
    bent = reach < 0.999 * sum(space.bone["l"])  # reachable with a bent knee
    again = space.decode(space.encode(pose.global_positions, pose.global_rotations, pose.local_rotations))
    assert bent.sum() > 0.6 * len(f)
    assert _angle(pose.global_rotations[bent], again.global_rotations[bent]).max() < 1e-7
    assert _angle(pose.local_rotations[bent][:, space.joints], again.local_rotations[bent][:, space.joints]).max() < 1e-7
    assert np.abs(pose.global_positions[bent] - again.global_positions[bent]).max() < 1e-8


def test_one_pose_decode_equals_the_batch_on_reached_folded_and_unreachable_feet(bandai):
    """A decode of one pose solves its legs in plain floats (legs.leg_rotations): the same poses as
    the batched numpy IK, feet out of reach, folded under the hip, on it and straight up among them."""
    character, space, positions, world, local = bandai
    rng = np.random.default_rng(5)
    f = space.encode(positions[::300], world[::300], local[::300])
    for side in ("l", "r"):
        f[:, space.layout[f"foot_{side}_position"]] += rng.normal(scale=0.4, size=(len(f), 3))
        f[:, space.layout[f"knee_{side}_swivel"]] += rng.normal(scale=1.0, size=(len(f), 1))
    f[0, 6:9] = f[0, 0:3] + [0.0, 1.0, 0.0]  # straight up: no swivel reference turn
    f[1, 12:15] = f[1, 0:3]  # on the pelvis: folded
    f[4, 6:9] = space.hip_positions(f[4])[0]  # on the hip joint itself: no bone to aim, the thigh at rest
    for i, side in ((2, 0), (3, 1)):  # the knee at a right angle: a bone along the bend, no aim
        thigh, shin = sorted(space.lengths[side], reverse=True)
        f[i, 6 + 6 * side: 9 + 6 * side] = np.array(space.hip_positions(f[i])[side]) + [0.0, -np.sqrt(thigh**2 - shin**2), 0.0]
    with np.errstate(invalid="ignore"):  # the batch's aim of a bone of no length: NaN, not `defined`
        batch = space.decode(f, (0.3, 0.0, -1.2), 0.8)
    assert np.isfinite(batch.global_positions).all()
    hip, ankle = space.legs["l"][0], space.legs["l"][2]
    reach = np.linalg.norm(batch.global_positions[:, ankle] - batch.global_positions[:, hip], axis=-1)
    assert (reach > 0.999 * sum(space.bone["l"])).sum() > 5 and len(f) > 25
    for i in range(len(f)):
        one = space.decode(f[i], (0.3, 0.0, -1.2), 0.8)
        np.testing.assert_allclose(one.global_positions, batch.global_positions[i], rtol=0, atol=1e-12)
        np.testing.assert_allclose(one.local_rotations, batch.local_rotations[i], rtol=0, atol=1e-12)


def test_unreachable_foot_is_clamped_onto_the_reach_sphere(bandai):
    character, space, positions, world, local = bandai
    f = space.encode(positions[:1], world[:1], local[:1])[0]
    hip, knee, ankle = space.legs["r"]
    target = f[space.layout["foot_r_position"]] + [0.0, -0.5, 0.6]
    f[space.layout["foot_r_position"]] = target
    pose = space.decode(f)
    hip_pos = pose.global_positions[hip]
    reached = pose.global_positions[ankle]
    assert np.linalg.norm(reached - hip_pos) == pytest.approx(sum(space.bone["r"]), abs=1e-9)
    direction = (target - hip_pos) / np.linalg.norm(target - hip_pos)
    np.testing.assert_allclose((reached - hip_pos) / np.linalg.norm(reached - hip_pos), direction, atol=1e-9)


def test_straight_knee_keeps_its_swivel(bandai):
    character, space, positions, world, local = bandai
    f = space.encode(positions[:1], world[:1], local[:1])[0]
    hip, knee, ankle = space.legs["l"]
    pose = space.decode(f)
    hip_pos = pose.global_positions[hip]
    foot = f[space.layout["foot_l_position"]]
    f[space.layout["foot_l_position"]] = hip_pos + (foot - hip_pos) / np.linalg.norm(foot - hip_pos) * sum(space.bone["l"])
    for swivel in (-0.6, 0.0, 0.4):
        f[space.layout["knee_l_swivel"]] = swivel
        straight = space.decode(f)
        again = space.encode(straight.global_positions[None], straight.global_rotations[None], straight.local_rotations[None])[0]
        assert again[space.layout["knee_l_swivel"]][0] == pytest.approx(swivel, abs=1e-6)


def test_feature_euler_angles_are_scipys_yzx_on_every_joint_of_every_frame(bandai):
    """The decode's own Euler formulas (no scipy per call) against scipy's, on the feature angles
    of real poses."""
    from studio.model.features import _from_euler, _to_euler

    _, space, positions, world, local = bandai
    f = space.encode(positions[::5], world[::5], local[::5])
    angles = f[:, space.angle_columns].reshape(-1, 3)
    matrices = Rotation.from_euler("YZX", angles).as_matrix()
    np.testing.assert_allclose(_from_euler(angles), matrices, rtol=0, atol=1e-14)
    np.testing.assert_allclose(_to_euler(matrices), Rotation.from_matrix(matrices).as_euler("YZX"), rtol=0, atol=1e-12)
