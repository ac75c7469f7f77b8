"""A project with a pose model and no action model performs its pose model alone; a project that
cannot perform says why in one line (METHOD §4, §8)."""
import json

import numpy as np
import pytest

from studio.cli import main
from studio.motion import bvh
from studio.project import load_project, save_project
from studio.runtime.controller import ActionState
from studio.runtime.controls import Controls
from studio.runtime.session import PerformanceSession


@pytest.fixture(scope="module")
def built(pose_only_project):
    return load_project(pose_only_project).build()


def test_the_controller_follows_theta_and_ignores_execute_and_the_push(built):
    controller = built.controller()
    assert controller.max_phi == 0 and built.actions == ()
    theta = np.array([0.6, -0.4] + [0.0] * (built.pose.k - 2))
    out = [controller.step(Controls(theta, np.zeros(0), t=1.0, s=np.zeros(2), execute=True), 1 / 60)
           for _ in range(30)][-1]
    assert out.state is ActionState.IDLE and out.action is None and out.selected is None
    expected = built.pose.synthesize(theta).global_positions
    assert 1000 * np.abs(out.global_positions - expected).max() < 1e-6  # mm: the pose model's pose


def test_a_session_runs_sliders_and_a_hand_stream(built, data_dir):
    from studio.runtime.leap import read_recording

    controller = built.controller()
    session = PerformanceSession(controller, built.hand_driver(controller))
    assert session.selected_model is None and len(session.manual.phi) == 0
    session.manual.set_theta(0, 0.8)
    out = session.step(1 / 60)
    assert session.key_pose() is None and session.controls.theta[0] == pytest.approx(0.8)
    average = built.pose.synthesize(np.zeros(built.pose.k)).global_positions
    assert np.linalg.norm(out.global_positions - average, axis=-1).max() > 0.02  # θ1 moved a joint > 2 cm
    frames, _ = read_recording(data_dir / "hands/leapjs-playback/three-claps.json")
    thetas = []
    for frame in frames:
        session.driver.feed(frame)
        thetas.append(session.driver.controls().theta)
        assert len(session.driver.controls().phi) == 0
    assert np.ptp(np.array(thetas), axis=0).max() > 0.2  # the right hand drives θ as in any project


def test_studio_perform_writes_the_take(pose_only_project, built, tmp_path, capsys):
    stream = tmp_path / "c.jsonl"
    stream.write_text("\n".join(json.dumps({"dt": 1 / 60, "theta": [0.5], "t": 1.0, "execute": i == 3})
                                for i in range(40)) + "\n")
    out = tmp_path / "take.bvh"
    assert main(["perform", str(pose_only_project), "--input", str(stream), "--output", str(out), "--report"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["steps"] == 40 and report["actions"] == {}
    positions = bvh.load(out).global_positions() * built.character.metres_per_unit
    expected = built.pose.synthesize(np.array([0.5] + [0.0] * (built.pose.k - 1))).global_positions
    body = [j for j in range(positions.shape[1]) if j not in built.features.ancestors]
    assert 1000 * np.abs(positions[-1, body] - expected[body]).max() < 0.01  # mm, after the BVH text


def test_a_project_that_cannot_perform_says_why_in_one_line(pose_only_project, tmp_path, capsys):
    import shutil

    folder = tmp_path  # the same depth: the motion paths are relative
    shutil.copytree(pose_only_project, folder, dirs_exist_ok=True)
    project = load_project(folder)
    while len(project.pose_model.examples) > 1:
        project.remove_pose_example(0)
    save_project(project)
    stream = tmp_path / "c.jsonl"
    stream.write_text('{"dt": 0.02}\n')
    assert main(["perform", str(folder), "--input", str(stream)]) == 1
    err = capsys.readouterr().err
    assert err == "studio perform: pose model: needs at least 2 example poses, has 1\n"
