"""The demo project's models meet the method's bars (issue: pose model, action models)."""
import json
import subprocess
import sys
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


FIVE = ("turn_left", "turn_right", "step_back", "run", "dash")  # four examples each since issue 16
FAINT = {("turn_right", "left_ring"): 0.04}  # the four right turns' key poses differ little there (README)


@pytest.fixture(scope="module")
def report():
    """What `studio build projects/demo --json` prints."""
    run = subprocess.run([sys.executable, "-m", "studio", "build", str(DEMO), "--json"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    return {m["name"]: m for m in json.loads(run.stdout)["action_models"]}


def plus_minus(model, j: int, t: float | None = None):
    """Joint positions (2, J, 3) of the ±1 poses of component j: at time t through the blend of
    Eq. 5–8, or (t None) straight from Eq. 2–3, f = f_average + w_j p_j with w_j = w_max,j or w_min,j."""
    e = np.eye(model.n_phi)[j]
    if t is not None:
        return np.stack([model.pose_at(s * e, t).global_positions for s in (1, -1)])
    return np.stack([model.features.decode(model.pca.synthesize(model.pca.weights(s * e))).global_positions
                     for s in (1, -1)])


def test_every_left_finger_visibly_shapes_the_five_gaits_key_poses(demo, report):
    """3 kept components each (4 examples span 3), every finger drives one, and between φ_j = -1
    and +1 some joint of the key pose moves >= 5 cm (turn_right's ring: 4.3 cm at the key, but
    more than 5 cm later in the turn)."""
    for name in FIVE:
        built, shown = demo.action(name), report[name]
        assert shown["examples"] == 4 and shown["dropped"] == 0 and len(shown["components"]) == 3, name
        assert sorted(c["hand_dof"] for c in shown["components"]) == ["left_index", "left_middle", "left_ring"]
        assert shown["idle_dofs"] == [] and shown["fingers"].startswith("4 examples span 3 components: each finger")
        for j, component in enumerate(shown["components"]):
            shift = component["max_joint_shift_m"]
            key = np.linalg.norm(np.subtract(*plus_minus(built, j)), axis=-1).max()  # Eq. 2-3, not the report's path
            assert shift == pytest.approx(key, abs=1e-3), (name, j)
            assert component["com_shift_m"] > 0.02, (name, j)
            floor = FAINT.get((name, component["hand_dof"]), 0.05)
            assert shift >= floor, (name, component)
            if floor < 0.05:
                over_time = max(np.linalg.norm(np.subtract(*plus_minus(built, j, t)), axis=-1).max()
                                for t in np.linspace(0, 1, 21))
                assert over_time >= 0.05, (name, j, over_time)


def test_the_five_gaits_reproduce_each_examples_key_pose_exactly(demo):
    """m = n' + 1 = 4: φ set to example i's own key-pose weights gives example i's key pose (METHOD §6)."""
    for name in FIVE:
        model = demo.action(name)
        for example, w in zip(model.examples, model.example_weights):
            got = model.key_pose(model.phi_of_weights(w)).global_positions
            want = model.features.decode(example.features[example.key]).global_positions
            assert np.linalg.norm(got - want, axis=-1).max() < 1e-3, name


def test_kick_slash_and_sweep_say_which_fingers_do_nothing(report):
    expected = {"kick": ["left_ring"], "slash": ["left_ring"], "sweep": ["left_middle", "left_ring"]}
    for name, idle in expected.items():
        assert report[name]["idle_dofs"] == idle
        assert len(report[name]["components"]) == 3 - len(idle)
    assert report["kick"]["fingers"] == "3 examples span 2 components (of the 3 asked for): the left ring finger does nothing"
    assert report["sweep"]["fingers"].endswith(": the left middle and ring fingers do nothing")
