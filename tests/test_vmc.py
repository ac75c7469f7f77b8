"""VMC output: a loopback receiver rebuilds the demo's performance from the bundles it gets.

The receiver here knows only what a real one knows: Unity's humanoid bone hierarchy, the rest
offsets and rotations in the messages, Unity's axes. It rebuilds every bone's global position
and compares it with studio's pose of the joint with that role.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from studio.cli import main
from studio.project import load_project
from studio.runtime.controls import read_controls_jsonl
from studio.runtime.performer import perform_controls
from studio.runtime.vmc import VmcSender, parse_address, play, rig_for

from vmc_receiver import ROLE_OF, Receiver, messages, rebuild, studio_joint

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"


@pytest.fixture(scope="module")
def demo():
    return load_project(DEMO).build()


def _scripted(path: Path, demo) -> float:
    """A controls file at 60 Hz: pose sliders throughout, the walk executed at 0.33 s, the jab
    pushed forward by t from 2.17 s."""
    points = {a.name: demo.selection.positions[i].tolist() for i, a in enumerate(demo.actions)}
    steps, dt = [], 1 / 60
    for i in range(180):
        theta = [0.8 * np.sin(2 * np.pi * i * dt + j) for j in range(demo.pose.k)]
        s = points["walk"] if i < 125 else points["jab"]
        t = 0.0 if i < 130 else min(1.0, (i - 130) / 30)
        steps.append({"dt": dt, "theta": theta, "phi": [0.3, -0.2, 0.1], "t": t, "s": s, "execute": i == 20})
    path.write_text("".join(json.dumps(step) + "\n" for step in steps))
    return dt * len(steps)


def test_a_loopback_receiver_rebuilds_every_joint_within_1mm_in_every_bundle(demo, tmp_path, capsys):
    controls = tmp_path / "controls.jsonl"
    duration = _scripted(controls, demo)
    receiver = Receiver()
    started = time.monotonic()
    assert main(["perform", str(DEMO), "--input", str(controls), "--vmc", f"127.0.0.1:{receiver.port}"]) == 0
    elapsed = time.monotonic() - started
    take = perform_controls(demo.controller(), read_controls_jsonl(controls, demo.pose.k, 3))
    datagrams = receiver.close(len(take))
    assert f"sent {len(take)} bundles" in capsys.readouterr().err
    assert len(datagrams) == len(take) == 180
    assert elapsed >= duration - 1 / 60  # real rate: never faster than the take

    first = messages(datagrams[0])
    rest = {args[0]: np.array(args[1:4]) for address, args in first if address == "/VMC/Ext/Bone/Pos"}
    assert set(rest) == set(ROLE_OF) | {"Spine", "Chest"}  # 21 bones: the Bandai skeleton maps one to one
    roles = demo.character.roles
    worst, times = 0.0, []
    for datagram, (_, _, out) in zip(datagrams, take.steps):
        bundle = messages(datagram)
        addresses = [address for address, _ in bundle]
        assert addresses[0] == "/VMC/Ext/Root/Pos" and addresses[-2:] == ["/VMC/Ext/T", "/VMC/Ext/OK"]
        assert bundle[-1][1] == [1, 3, 0]
        times.append(bundle[-2][1][0])
        for address, args in bundle:
            if address == "/VMC/Ext/Bone/Pos" and args[0] != "Hips":
                assert np.array_equal(args[1:4], rest[args[0]])  # the rest pose never changes
        unity = rebuild(bundle, rest)
        for name, position in unity.items():
            studio = out.pose.global_positions[studio_joint(roles, name)]
            worst = max(worst, float(np.linalg.norm(position * [-1, 1, 1] - studio)))
    assert worst < 1e-3, f"{worst * 1000:.3f} mm"
    print(f"loopback: {len(datagrams)} bundles, worst joint {worst * 1000:.6f} mm")
    actions = take.report()["actions"]
    assert actions["walk"]["completed"] == 1 and actions["jab"]["starts"] == 1
    spacing = np.diff(times)
    assert (spacing > 0).all() and times[-1] - times[0] >= duration - 2 / 60 - 1e-3


def test_the_rest_is_a_t_pose_in_unity_axes(demo):
    """Facing +Z with Y up in Unity's left-handed axes: the left arm out along -X, legs down, toes forward."""
    sender = VmcSender(rig_for(demo.controller()))
    stand = demo.pose.features.decode(demo.pose.feature(np.zeros(demo.pose.k)))
    rest = {args[0]: np.array(args[1:4]) for address, args in messages(sender.bundle(stand, 0.0))
            if address == "/VMC/Ext/Bone/Pos"}

    def direction(name):
        return rest[name] / np.linalg.norm(rest[name])

    for name in ("Spine", "Chest", "Neck", "Head"):
        np.testing.assert_allclose(direction(name), [0, 1, 0], atol=1e-6)
    for side, x in (("Left", -1), ("Right", 1)):
        for bone in ("UpperArm", "LowerArm", "Hand"):
            np.testing.assert_allclose(direction(f"{side}{bone}"), [x, 0, 0], atol=1e-6)
        for bone in ("LowerLeg", "Foot"):
            np.testing.assert_allclose(direction(f"{side}{bone}"), [0, -1, 0], atol=1e-6)
        assert direction(f"{side}Toes")[2] > 0.6  # forward, and down to the ground
        assert np.sign(rest[f"{side}UpperLeg"][0]) == x
    # the average pose's arms hang down: the upper arm turns the T-pose arm about Unity's z (forward)
    local = {args[0]: Rotation.from_quat(args[4:8]) for address, args in messages(sender.bundle(stand, 0.0))
             if address == "/VMC/Ext/Bone/Pos"}
    hanging = (local["Hips"] * local["Spine"] * local["Chest"] * local["LeftShoulder"] * local["LeftUpperArm"]).apply(
        direction("LeftLowerArm"))
    assert hanging[1] < -0.8


def test_parse_address():
    assert parse_address("192.168.1.20:39540") == ("192.168.1.20", 39540)
    assert parse_address("studio-pc") == ("studio-pc", 39539)
    assert parse_address(":9000") == ("127.0.0.1", 9000)
    assert parse_address("[::1]:39539") == ("::1", 39539)
    for bad in ("host:port", "host:0", "host:70000", "[::1]x"):
        with pytest.raises(ValueError):
            parse_address(bad)


def test_a_bad_host_is_a_status_not_an_exception(demo):
    sender = VmcSender(rig_for(demo.controller()), "no-such-host.invalid", 39539)
    sender.start()
    assert sender.status.startswith("error: no-such-host.invalid:39539")
    stand = demo.pose.features.decode(demo.pose.feature(np.zeros(demo.pose.k)))
    assert sender.send(stand) is False and sender.sent == 0


def test_the_cli_names_a_bad_address(demo, tmp_path, capsys):
    controls = tmp_path / "c.jsonl"
    controls.write_text('{"dt": 0.1}\n')
    assert main(["perform", str(DEMO), "--input", str(controls), "--vmc", "localhost:port"]) == 1
    assert "the port must be a number" in capsys.readouterr().err


def test_play_keeps_the_schedule():
    class Clock:
        now = 0.0

        def __call__(self):
            return self.now

    clock, sent = Clock(), []

    class Sender:
        def __init__(self):
            self.clock = clock

        def send(self, pose):
            sent.append((clock.now, pose))

    def sleep(seconds):
        clock.now += seconds

    def late(seconds):  # the third send costs 0.25 s: the next ones catch up, the schedule holds
        sleep(seconds)
        if len(sent) == 2:
            clock.now += 0.25

    assert play([(0.1, "a"), (0.1, "b"), (0.1, "c")], Sender(), sleep) == pytest.approx(0.3)
    assert [t for t, _ in sent] == pytest.approx([0.1, 0.2, 0.3])
    sent.clear()
    clock.now = 0.0
    play([(0.1, p) for p in "abcdef"], Sender(), late)
    assert [t for t, _ in sent] == pytest.approx([0.1, 0.2, 0.55, 0.55, 0.55, 0.6])
