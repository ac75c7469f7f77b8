"""Takes that are right, through the controller on the demo project (issue 10) and on a CMU-skeleton
project of capture the demo does not use (tests/cmu_project.py): performed from idle through an
action and back at 60 Hz and at display-like jittered dt, exported at 30 fps and read back: duration
within a frame, no joint faster than 1.2x the examples' fastest (the ground node included), the base
foot still while planted, the leg IK on its targets."""
from pathlib import Path

import numpy as np
import pytest

from studio.model.character import ground_offset
from studio.model.contacts import detect_contacts
from studio.motion import bvh
from studio.project import load_project
from studio.project.build import example_frames, motion_of
from studio.runtime.controller import ActionState
from studio.runtime.controls import Controls
from studio.runtime.take import Take
from studio.runtime.take_quality import joint_speeds, measure

from cmu_project import write_cmu_project

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"


@pytest.fixture(scope="module")
def demo():
    project = load_project(DEMO)
    return project, project.build()


@pytest.fixture(scope="module")
def cmu(data_dir, tmp_path_factory):
    project = load_project(write_cmu_project(data_dir, tmp_path_factory.mktemp("cmu")))
    return project, project.build()


def _through(built, position, phi, dts):
    """0.5 s idle, execute, back to idle, 0.5 s more."""
    controller, take, clock, done = built.controller(), Take(), 0.0, None
    for i, dt in enumerate(dts):
        clock += dt
        controls = Controls(np.zeros(built.pose.k), phi, 0.0, position, execute=i == round(0.5 / np.mean(dts)))
        out = controller.step(controls, dt)
        take.record(dt, controls, out)
        if take.report()["actions"] and out.state is ActionState.IDLE:
            done = clock if done is None else done
            if clock - done >= 0.5:
                return take
    raise AssertionError("the action did not end")


def _examples_fastest(project, built, name):
    """The examples' fastest joint (m/s), read as the build reads them (on the character)."""
    return max(joint_speeds(positions, frame_time).max() for positions, _, _, frame_time in
               (example_frames(project, built.character, i) for i in project.action_model(name).examples))


def _check_takes(project, built, name, folder, corners=True):
    """The four figures on takes at φ = 0 and (corners) φ = ±1, at 60 Hz and jittered dt."""
    model = built.action(name)
    position = np.array(project.action_model(name).position)
    base = project.motion(project.action_model(name).examples[0]).base_foot
    fastest = _examples_fastest(project, built, name)
    rng = np.random.default_rng(10)
    for phi in (np.zeros(model.n_phi), np.ones(model.n_phi), -np.ones(model.n_phi))[: 3 if corners else 1]:
        for dts in (np.full(900, 1 / 60), rng.uniform(0.008, 0.040, 900)):
            dts[0] = 0.0
            take = _through(built, position, phi, dts)
            bvh.save(take.to_motion(built.character, 30), folder / "take.bvh")
            motion = bvh.load(folder / "take.bvh")
            figures = measure(take, motion, built.character, built.features, base)
            assert motion.frame_time == pytest.approx(1 / 30, abs=1e-12)
            assert figures["duration_error_frames"] <= 1.0
            assert figures["fastest_joint_m_s"] <= 1.2 * fastest, (phi, figures)
            assert figures["slide_cm"] <= 1.0, (phi, figures)
            assert figures["ik_miss_mm"] <= 1.0, (phi, figures)


@pytest.mark.parametrize("name", ["jab", "kick", "walk", "turn_left"])
def test_a_take_through_an_action_is_timed_continuous_planted_and_reached(demo, name, tmp_path):
    _check_takes(*demo, name, tmp_path)


@pytest.mark.parametrize("name, corners", [("jump", True), ("walk", False),
                                           pytest.param("walk", True, marks=pytest.mark.xfail(strict=True, reason=(
                                               "Xia's knees hyperextend up to 22 mm at heel strike: their swivel turns "
                                               "155 deg while the leg is nearly straight, and where the foot lock bends "
                                               "that leg the knee swings backward at 5 m/s (1.23x the examples)")))])
def test_takes_on_the_cmu_skeleton_are_timed_continuous_planted_and_reached(cmu, name, corners, tmp_path):
    _check_takes(*cmu, name, tmp_path, corners)


def test_examples_off_the_characters_floor_stand_on_it_and_plant_their_feet(cmu):
    """01_01 and 131_03 stand 6.5-6.9 cm higher over their floor than the Xia walk the character
    comes from: read on the character's floor, their resting toes are where the walks' are, and a
    jump's feet are planted before and after the flight (not one frame when read as filed)."""
    project, built = cmu
    floor, joints = built.features.floor, built.features.contact_joints
    offsets = {clip_id: ground_offset(built.character, motion_of(project, built.character, clip_id))
               for clip_id in project.action_model("jump").examples}
    assert [round(o, 3) for o in offsets.values()] == pytest.approx([0.065, 0.065, 0.065, 0.068], abs=0.002)
    resting = {}
    for name in ("walk", "jump"):
        for clip_id in project.action_model(name).examples:
            positions, _, _, frame_time = example_frames(project, built.character, clip_id)
            contacts = detect_contacts(positions[:, joints], frame_time, floor)
            resting[clip_id] = np.median(positions[:, joints[[1, 3]], 1][contacts[:, [1, 3]]])
            assert contacts[:, [1, 3]].any(axis=1).mean() > 0.3, clip_id  # a toe planted in most frames
    assert max(resting.values()) - min(resting.values()) < 0.02  # the Xia walks differ by 1.5 cm among themselves


def test_the_ground_node_follows_the_body_through_a_walk_and_never_jumps(demo):
    project, built = demo
    take = _through(built, np.array(project.action_model("walk").position), np.zeros(3), np.full(300, 1 / 60))
    positions = np.stack([out.global_positions for _, _, out in take.steps])
    root, pelvis = positions[:, 0], positions[:, built.features.pelvis]
    assert np.linalg.norm(root[-1] - root[0]) > 1.0  # it walked away from where it stood
    np.testing.assert_allclose(root[:, [0, 2]], pelvis[:, [0, 2]], atol=1e-9)  # under the pelvis
    np.testing.assert_allclose(root[:, 1], 0.0, atol=1e-12)  # on the ground
    step = np.linalg.norm(np.diff(root, axis=0), axis=-1).max() * 60
    assert step < 1.2 * _examples_fastest(project, built, "walk")  # m/s: the 1.39 m jump at the end is gone


@pytest.mark.parametrize("which", ["demo", "cmu"])
def test_pose_control_over_its_whole_range_keeps_the_feet_planted(which, request, tmp_path):
    """θ swept over [-1, 1] on all components at once (the corners extrapolate beyond every
    example): the examples all stand on both feet, so the feet stay where they stand and the
    pelvis gives way. Before, the components lifted the feet more than 3 cm (no longer planted)
    or carried the pelvis out of the legs' reach (let go, never planted again): on the demo no
    foot was planted in 66 % of the steps and the stance toe moved 87 cm/s."""
    project, built = request.getfixturevalue(which)
    controller, take, clock = built.controller(), Take(), 0.0
    rates = np.array([0.3, 0.5, 0.2, 0.4, 0.6, 0.1])[: built.pose.k]
    for i in range(360):
        dt = 0.0 if i == 0 else 1 / 60
        clock += dt
        controls = Controls(np.sin(2 * np.pi * clock * rates), np.zeros(3), 0.0, np.zeros(2))
        take.record(dt, controls, controller.step(controls, dt))
    bvh.save(take.to_motion(built.character, 30), tmp_path / "take.bvh")
    figures = measure(take, bvh.load(tmp_path / "take.bvh"), built.character, built.features)
    feet = np.array([out.contacts for _, _, out in take.steps]).reshape(-1, 2, 2).any(axis=2)
    assert feet.mean() > 0.95 and figures["pin_releases"] <= (0 if which == "demo" else 1), figures
    assert figures["slide_cm"] <= 1.0 and figures["ik_miss_mm"] <= 1.0, figures


@pytest.mark.parametrize("which, name", [("demo", "kick"), ("demo", "walk"), ("cmu", "jump")])
def test_fingers_that_reshape_an_action_as_it_plays_move_no_joint_faster_than_the_examples(which, name, request, tmp_path):
    """φ swept over [-1, 1] at 0.7-1.7 Hz while the action plays: the action's φ follows as fast
    as keeps every joint within the speed limit. Before, it followed at once: on the CMU jump a
    finger moved 8.7 m/s (1.36x the examples) and the stance toe 68 cm/s."""
    project, built = request.getfixturevalue(which)
    position = np.array(project.action_model(name).position)
    controller, take, clock = built.controller(), Take(), 0.0
    for i in range(240):
        dt = 0.0 if i == 0 else 1 / 60
        clock += dt
        phi = np.sin(2 * np.pi * clock * np.array([0.7, 1.1, 1.7]))
        controls = Controls(np.zeros(built.pose.k), phi, 0.0, position, execute=i == 0)
        take.record(dt, controls, controller.step(controls, dt))
    assert take.report()["actions"][name]["starts"] == 1
    bvh.save(take.to_motion(built.character, 30), tmp_path / "take.bvh")
    figures = measure(take, bvh.load(tmp_path / "take.bvh"), built.character, built.features)
    assert figures["fastest_joint_m_s"] <= 1.2 * _examples_fastest(project, built, name), figures
