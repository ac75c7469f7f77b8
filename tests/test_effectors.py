"""The timeline's curves (issue 9, item 6): end effectors' height, speed and reach from the pelvis,
in metres and m/s in each motion's local frame, show where the key pose is."""
from pathlib import Path

import numpy as np
import pytest

from studio.model.character import Character, local_frame
from studio.model.effectors import EFFECTORS, QUANTITIES, effector_curve
from studio.motion import bvh
from studio.motion.roles import detect_roles
from studio.motion.units import estimate_scale
from studio.project import load_project
from studio.project.build import clip_motion, project_character

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"


@pytest.fixture(scope="module")
def demo():
    project = load_project(DEMO)
    return project, project_character(project)


def _curve(project, character, clip_id, name, quantity):
    clip = project.motion(clip_id)
    motion = clip_motion(project, clip_id, character)
    positions = character.transforms(motion, np.arange(motion.num_frames))[0]
    yaw = None if clip.orientation == "auto" else float(clip.orientation)
    frame = local_frame(character, motion, clip.trim[0], clip.base_foot, yaw)
    return clip, effector_curve(positions, character.roles, frame, motion.frame_time, name, quantity)


@pytest.mark.parametrize("model, hand", [("jab", "left hand"), ("straight", "right hand")])
def test_the_punching_hands_reach_peaks_at_the_key_pose(demo, model, hand):
    project, character = demo
    for clip_id in project.action_model(model).examples:
        clip, reach = _curve(project, character, clip_id, hand, "reach from the pelvis")
        start, stop = clip.trim
        peak = start + int(np.argmax(reach[start:stop]))
        assert abs(peak - clip.key_frame) <= 1, (clip_id, peak, clip.key_frame)
        assert 0.5 < reach[peak] < 1.0  # metres: an arm's length from the pelvis


def test_a_walk_moves_at_walking_speed_and_plants_its_feet(demo):
    project, character = demo
    clip, speed = _curve(project, character, "walk_normal", "centre of mass", "speed")
    start, stop = clip.trim
    assert 1.1 < np.median(speed[start:stop]) < 1.4  # m/s (the data README: 1.24 m/s for this take)
    _, height = _curve(project, character, "walk_normal", "left foot", "height")
    assert 0.05 < height[start:stop].min() < 0.15 < height[start:stop].max()  # ankle on the ground, lifted


def test_the_units_are_metres_whatever_the_file_uses(data_dir):
    motion = bvh.load(data_dir / "cmu/walk/xia_neutral_01_000.bvh")  # CMU length units, 120 fps
    roles = detect_roles(motion.skeleton)
    character = Character(motion.skeleton, roles, estimate_scale(motion.skeleton, roles).metres_per_unit, motion)
    positions = character.transforms(motion, np.arange(motion.num_frames))[0]
    frame = local_frame(character, motion, 0, "left", None)
    speed = effector_curve(positions, roles, frame, motion.frame_time, "centre of mass", "speed")
    head = effector_curve(positions, roles, frame, motion.frame_time, "head", "height")
    assert 0.8 < np.median(speed) < 1.8  # m/s, like the Bandai walks (centimetres, 30 fps)
    assert 1.2 < np.median(head) < 1.9  # metres: the head joint (the skull's base) of a standing adult


def test_every_curve_is_one_value_a_frame_and_unknown_quantities_are_refused(demo):
    project, character = demo
    for name in EFFECTORS:
        for quantity in QUANTITIES:
            clip, curve = _curve(project, character, "kick_1", name, quantity)
            assert curve.shape == (clip_motion(project, "kick_1", character).num_frames,)
            assert np.isfinite(curve).all()
            assert quantity == "height" or (curve >= 0).all()  # a speed or a distance
    with pytest.raises(ValueError, match="unknown quantity 'width'"):
        _curve(project, character, "kick_1", "head", "width")
