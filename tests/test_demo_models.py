"""The demo project's models meet the method's bars (issue: pose model, action models)."""
from pathlib import Path

import numpy as np
import pytest

from studio.project import load_project

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"


@pytest.fixture(scope="module")
def demo():
    return load_project(DEMO).build()


def test_every_frame_of_every_example_round_trips_within_1mm(demo):
    # build_project decodes every pose example and every trimmed frame of every action example
    assert len(demo.round_trip_mm) == 1 + len(demo.actions) >= 8
    worst = max(demo.round_trip_mm.values())
    assert worst < 1.0, demo.round_trip_mm


def test_each_of_the_six_pose_components_visibly_changes_the_pose(demo):
    k = demo.pose.k
    assert k == 6 and demo.pose.pca.dropped == 0
    for j in range(k):
        theta = np.zeros(k)
        theta[j] = 1.0
        plus = demo.pose.synthesize(theta).global_positions
        theta[j] = -1.0
        minus = demo.pose.synthesize(theta).global_positions
        assert np.linalg.norm(plus - minus, axis=-1).max() >= 0.10, f"component {j}"


def test_every_hand_dof_drives_one_component(demo):
    assert sorted(demo.pose.assignment.component.values()) == list(range(6))


def test_feet_stay_planted_at_the_average_pose(demo):
    pose = demo.pose.synthesize(np.zeros(6)).global_positions
    feet = [demo.character.roles["ankle_l"], demo.character.roles["ankle_r"]]
    assert pose[feet, 1].max() < 0.2  # ankles near the ground (metres)
    assert pose[:, 1].max() > 1.3  # the head well above


def test_every_action_plays_through_without_a_joint_jumping(demo):
    """Start, play out, blend back: no joint faster than 1.5x the model's examples' fastest joint
    (the kick spins past 180 degrees: its angles must be unwrapped along time)."""
    from studio.runtime.controls import Controls

    body = [j for j in range(demo.character.skeleton.num_joints) if j not in demo.features.ancestors]
    dt = 1 / 60
    for index, model in enumerate(demo.actions):
        controller = demo.controller()
        s = demo.selection.positions[index]
        steps = [0.0] * 5 + [1.0] * int(model.duration(np.zeros(3)) / dt + 40) + [0.0] * 40
        positions = np.stack([controller.step(Controls(np.zeros(6), np.zeros(3), t=t, s=s), dt).global_positions[body]
                              for t in steps])
        fastest = max(np.linalg.norm(np.diff(demo.features.decode(e.features).global_positions[:, body], axis=0),
                                     axis=-1).max() / e.frame_time for e in model.examples)
        assert controller.state.value == "idle", model.name
        assert np.linalg.norm(np.diff(positions, axis=0), axis=-1).max() < 1.5 * fastest * dt, model.name
