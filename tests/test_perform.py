"""Headless re-performance: controls files and real Leap recordings in, takes and BVH out."""
import json

import numpy as np
import pytest

from studio.cli import main
from studio.motion import bvh
from studio.runtime.controller import ActionState
from studio.runtime.leap import read_recording
from studio.runtime.performer import perform_hands

CLAPS = "hands/leapjs-playback/three-claps.json"


def _controls_file(path, steps):
    path.write_text("\n".join(json.dumps(s) for s in steps) + "\n")
    return path


def test_zero_controls_file_exports_the_average_pose(small_project, small_built, tmp_path, capsys):
    stream = _controls_file(tmp_path / "zero.jsonl", [{"dt": 1 / 60}] * 121)
    out = tmp_path / "take.bvh"
    assert main(["perform", str(small_project), "--input", str(stream), "--output", str(out), "--report"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["steps"] == 121 and report["actions"] == {} and report["character_path_m"] == 0.0
    motion = bvh.load(out)  # at the project's capture rate, Bandai's 30 fps: 2 s from the first pose to the last
    assert motion.num_frames == 61 and motion.frame_time == pytest.approx(1 / 30, abs=1e-9)
    average = small_built.pose.synthesize(np.zeros(small_built.pose.k)).global_positions
    positions = motion.global_positions() * small_built.character.metres_per_unit
    body = [j for j in range(positions.shape[1]) if j not in small_built.features.ancestors]
    assert 1000 * np.abs(positions[:, body] - average[body]).max() < 1e-3  # mm


def test_exported_take_reproduces_the_poses_seen(small_project, small_built, tmp_path):
    steps = [{"dt": 1 / 60, "t": 0.0, "s": [0.5, 0.0], "theta": [0.5, -0.3]}] * 5
    steps += [{"dt": 1 / 60, "t": 1.0, "s": [0.5, 0.0], "phi": [0.4, -0.2]}] * 90  # a walk
    stream = _controls_file(tmp_path / "walk.jsonl", steps)
    from studio.runtime.controls import read_controls_jsonl
    from studio.runtime.performer import perform_controls

    take = perform_controls(small_built.controller(), read_controls_jsonl(stream, small_built.pose.k, 3))
    motion = take.to_motion(small_built.character, 60)  # the steps' own rate: a frame per step
    bvh.save(motion, tmp_path / "walk.bvh")
    again = bvh.load(tmp_path / "walk.bvh").global_positions() * 0.01
    seen = np.stack([o.pose.global_positions for _, _, o in take.steps])
    body = [j for j in range(seen.shape[1]) if j not in small_built.features.ancestors]
    assert 1000 * np.abs(again[:, body] - seen[:, body]).max() < 0.01  # mm, after the 9-digit text round trip
    assert take.report()["actions"]["walk"]["starts"] == 1


def test_bvhio_opens_an_exported_take(small_built, tmp_path):
    import bvhio

    from studio.runtime.controls import Controls
    from studio.runtime.performer import perform_controls

    k = small_built.pose.k
    take = perform_controls(small_built.controller(), [(1 / 30, Controls(np.full(k, 0.3), np.zeros(3)))] * 10)
    bvh.save(take.to_motion(small_built.character, 30), tmp_path / "t.bvh")
    container = bvhio.readAsBvh(str(tmp_path / "t.bvh"))
    assert container.FrameCount == 10
    assert container.Root.Name == "joint_Root"


def test_a_real_recording_drives_perform_end_to_end(small_project, data_dir, tmp_path, capsys):
    out = tmp_path / "claps.bvh"
    assert main(["perform", str(small_project), "--input", str(data_dir / CLAPS), "--output", str(out),
                 "--report"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["steps"] == 403 and report["input"]["frames"] == 403 and report["input"]["malformed"] == 0
    motion = bvh.load(out)  # the recording's 403 frames at ~108 Hz, written at the project's 30 fps
    duration = report["duration_s"]
    quality = report["quality"]  # the take as Blender will see it
    assert quality["duration_error_frames"] <= 0.5 and quality["ik_miss_mm"] <= 1.0 and quality["slide_cm"] <= 1.0
    assert motion.frame_time == pytest.approx(1 / 30, abs=1e-9)
    assert abs((motion.num_frames - 1) / 30 - duration) <= 0.5 / 30 and 3.6 < duration < 3.8
    out60 = tmp_path / "claps60.bvh"
    assert main(["perform", str(small_project), "--input", str(data_dir / CLAPS), "--output", str(out60),
                 "--fps", "60"]) == 0
    assert bvh.load(out60).frame_time == pytest.approx(1 / 60, abs=1e-9)
    assert abs((bvh.load(out60).num_frames - 1) / 60 - duration) <= 0.5 / 60
    with pytest.raises(SystemExit):
        main(["perform", str(small_project), "--input", str(data_dir / CLAPS), "--fps", "0"])
    assert "expected a number of frames per second > 0, got '0'" in capsys.readouterr().err


def _pushed(frames, shift_mm, after_s):
    """The recording with the left palm moved `shift_mm` forward (device -z) from `after_s` on:
    the documented transform that makes a real two-hand recording start an action."""
    start = frames[0].timestamp
    shifted = []
    for f in frames:
        if f.left is not None and f.timestamp - start >= after_s:
            palm = f.left.palm_position + np.array([0.0, 0.0, -shift_mm])
            f = type(f)(f.timestamp, type(f.left)(palm, f.left.confidence, f.left.finger_joints, f.left.finger_bends),
                        f.right)
        shifted.append(f)
    return shifted


def test_a_real_recording_pushed_forward_plays_an_action_through(small_built, data_dir):
    frames, _ = read_recording(data_dir / CLAPS)
    looped = frames + [type(f)(f.timestamp + frames[-1].timestamp - frames[0].timestamp + 0.01, f.left, f.right)
                       for f in frames]
    controller = small_built.controller()
    take = perform_hands(controller, _pushed(looped, 250.0, 0.5), small_built.hand_driver(controller))
    states = [o.state for _, _, o in take.steps]
    assert ActionState.PAST_NO_RETURN in states
    report = take.report()
    assert sum(a["completed"] for a in report["actions"].values()) >= 1


def test_bad_input_is_a_clear_error(small_project, small_built, tmp_path, capsys):
    """One line: the file, the line, the field and what it must be (the project's k for theta)."""
    k = small_built.pose.k
    for step, error in (({"dt": 0.1, "theta": [3.0]}, f"theta: expected a list of at most {k} numbers in [-1, 1] "
                                                      "(the pose model's components), got [3.0]"),
                        ({"dt": 0.1, "theta": [0.0] * (k + 2)}, f"theta: expected a list of at most {k} numbers "
                                                                f"in [-1, 1] (the pose model's components), got "
                                                                f"{k + 2} values"),
                        ({"dt": 0.1, "t": "0.5"}, 't: expected a number in [-1, 1], got "0.5"')):
        stream = _controls_file(tmp_path / "bad.jsonl", [{"dt": 0.1}, step])
        assert main(["perform", str(small_project), "--input", str(stream)]) == 1
        assert capsys.readouterr().err == f"studio perform: {stream}:2: {error}\n"


def test_a_hand_stream_recorded_by_studio_replays_the_same_take(small_project, data_dir, tmp_path, capsys):
    from studio.runtime.devices.replay import write_hand_stream

    frames, _ = read_recording(data_dir / CLAPS)
    stream = tmp_path / "take.hands.jsonl"
    assert write_hand_stream(stream, frames[:200]) == 200
    runs = []
    for source in (stream, stream):
        out = tmp_path / f"run{len(runs)}.bvh"
        assert main(["perform", str(small_project), "--input", str(source), "--output", str(out)]) == 0
        runs.append(bvh.load(out).global_positions())
    assert abs(runs[0].shape[0] - 1 - 30 * (frames[199].timestamp - frames[0].timestamp)) <= 0.5
    assert np.array_equal(runs[0], runs[1])  # deterministic re-performance


def test_a_recording_without_a_left_hand_warns_that_no_action_can_play(small_project, data_dir, tmp_path, capsys):
    grab = data_dir / "hands/leapjs-playback/grab.json"  # one right hand, 374 frames
    assert main(["perform", str(small_project), "--input", str(grab)]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (f"studio perform: warning: {grab}: the left hand never appears in its 374 frame(s) (the right "
                      "in 374): no action can be played, the right hand only poses the character")
    recording = json.loads(grab.read_text())  # the same frames with their hands taken out
    for frame in recording["frames"]:
        frame["hands"], frame["pointables"] = [], []
    empty = tmp_path / "no-hands.json"
    empty.write_text(json.dumps(recording))
    assert main(["perform", str(small_project), "--input", str(empty)]) == 0
    assert capsys.readouterr().err.splitlines()[0] == (
        f"studio perform: warning: {empty}: no hand in any of its 374 frame(s): the character stays in its idle pose")
    assert main(["perform", str(small_project), "--input", str(data_dir / CLAPS)]) == 0  # both hands: no warning
    assert "warning" not in capsys.readouterr().err
