"""Takes that are right, through the controller on the demo project (issue 10): performed from idle
through an action and back at 60 Hz and at display-like jittered dt, exported at 30 fps and read
back: duration within a frame, no joint faster than 1.2x the examples' fastest (the ground node
included), the base foot still while planted, the leg IK on its targets."""
from pathlib import Path

import numpy as np
import pytest

from studio.motion import bvh
from studio.project import load_project
from studio.runtime.controller import ActionState
from studio.runtime.controls import Controls
from studio.runtime.take import Take
from studio.runtime.take_quality import joint_speeds, measure

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"


@pytest.fixture(scope="module")
def demo():
    project = load_project(DEMO)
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
    speeds = []
    for clip_id in project.action_model(name).examples:
        clip = project.motion(clip_id)
        motion = bvh.load(project.motion_path(clip_id)).slice(*clip.trim)
        speeds.append(joint_speeds(motion.global_positions() * built.character.metres_per_unit, motion.frame_time).max())
    return max(speeds)


@pytest.mark.parametrize("name", ["jab", "kick", "walk", "turn_left"])
def test_a_take_through_an_action_is_timed_continuous_planted_and_reached(demo, name, tmp_path):
    project, built = demo
    model = built.action(name)
    position = np.array(project.action_model(name).position)
    base = project.motion(project.action_model(name).examples[0]).base_foot
    fastest = _examples_fastest(project, built, name)
    rng = np.random.default_rng(10)
    for phi in (np.zeros(model.n_phi), np.ones(model.n_phi), -np.ones(model.n_phi)):
        for dts in (np.full(900, 1 / 60), rng.uniform(0.008, 0.040, 900)):
            dts[0] = 0.0
            take = _through(built, position, phi, dts)
            bvh.save(take.to_motion(built.character, 30), tmp_path / "take.bvh")
            motion = bvh.load(tmp_path / "take.bvh")
            figures = measure(take, motion, built.character, built.features, base)
            assert motion.frame_time == pytest.approx(1 / 30, abs=1e-12)
            assert figures["duration_error_frames"] <= 1.0
            assert figures["fastest_joint_m_s"] <= 1.2 * fastest, (phi, figures)
            assert figures["slide_cm"] <= 1.0, (phi, figures)
            assert figures["ik_miss_mm"] <= 1.0, (phi, figures)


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
