"""The drawn body's shape from the joint roles: sides, radii scaled to the character, skull and feet
where a body has them (real Bandai and CMU skeletons; headless)."""
import numpy as np
import pytest

from studio.model.character import Character
from studio.motion import bvh
from studio.motion.roles import detect_roles, name_side
from studio.motion.units import estimate_scale
from studio.ui.body_shape import LEFT, RIGHT, STICK_BONE, body_shape

FILES = {"bandai": "bandai/walk/dataset-1_walk_normal_001.bvh", "cmu": "cmu/walk/xia_neutral_01_000.bvh"}


@pytest.fixture(scope="module", params=sorted(FILES))
def take(request, data_dir):
    motion = bvh.load(data_dir / FILES[request.param])
    skeleton = motion.skeleton
    roles = detect_roles(skeleton)
    character = Character(skeleton, roles, estimate_scale(skeleton, roles).metres_per_unit)
    positions = motion.global_positions()[::20] * character.metres_per_unit
    return character, positions


def leg_length(character: Character) -> float:
    lengths = np.linalg.norm(character.rest_translations, axis=1)
    return float(lengths[character.roles["knee_l"]] + lengths[character.roles["ankle_l"]])


def test_each_side_is_tinted_as_its_joint_names_say(take):
    character, _ = take
    shape = body_shape(character)
    names = character.skeleton.names
    said = {LEFT: "l", RIGHT: "r"}
    checked = 0
    for joint, side in zip(shape.joints, shape.sides):
        by_name = name_side(names[joint])
        if side in said:
            assert by_name in (said[side], None), names[joint]
            checked += by_name is not None
        else:
            assert by_name is None, names[joint]  # a named side is never drawn as the trunk
    assert checked >= 14  # both arms and legs: upper, lower, hand/foot at least


def test_the_body_covers_the_skeleton_and_a_skull_above_the_head(take):
    character, positions = take
    shape = body_shape(character, [j for j in range(character.roles["pelvis"])])
    head, neck = character.roles["head"], character.roles["neck"]
    for pose in positions:
        outline = shape.outline(pose)
        shown = pose[character.roles["pelvis"]:]
        assert (outline.min(axis=0) <= shown.min(axis=0) + 1e-9).all()
        assert (outline.max(axis=0) >= shown.max(axis=0) - 1e-9).all()
        up = (pose[head] - pose[neck]) / np.linalg.norm(pose[head] - pose[neck])
        skull = (outline - pose[head]) @ up
        assert 0.15 <= skull.max() / (leg_length(character) / 0.8) <= 0.3  # a skull 15-30 cm above the head joint


def test_radii_scale_with_the_legs_and_sticks_are_thin(take):
    character, positions = take
    body, sticks = body_shape(character), body_shape(character, sticks=True)
    thigh = np.flatnonzero((body.ends == character.roles["knee_l"]) & ~body.balls)
    assert len(thigh) == 1
    assert body.radii[thigh[0], 0] / leg_length(character) == pytest.approx(0.075 / 0.8)
    bones = ~sticks.balls
    assert len(sticks.tips) == 0 and sticks.balls.sum() == character.skeleton.num_joints  # a dot per joint
    np.testing.assert_allclose(sticks.radii[bones], STICK_BONE * leg_length(character) / 0.8)
    starts, ends = sticks.capsules(positions[0])
    np.testing.assert_allclose(starts[bones], positions[0][character.skeleton.parents[sticks.ends[bones]]])
    np.testing.assert_allclose(ends[bones], positions[0][sticks.ends[bones]])
