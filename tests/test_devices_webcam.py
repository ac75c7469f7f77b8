"""Webcam path: landmark geometry on a synthetic pinhole view, MediaPipe on real photographs."""
import sys
import time

import numpy as np
import pytest

from studio.runtime.calibration import Calibration
from studio.runtime.devices import DeviceUnavailable
from studio.runtime.devices.webcam import (
    FINGER_LANDMARKS,
    CameraModel,
    WebcamDevice,
    detect_hands,
    landmarks_to_hand,
)
from studio.runtime.hands import finger_flexion
from studio.runtime.leap import ParseStats

pytestmark = pytest.mark.filterwarnings("ignore:SymbolDatabase.GetPrototype:UserWarning")


def flat_hand(curl_deg=0.0):
    """(21, 3) world landmarks in metres, camera axes (y down): a flat hand facing the camera,
    fingers up; index, middle, ring curled by curl_deg at pip and at dip (about x)."""
    world = np.zeros((21, 3))
    bases = {0: -0.03, 1: -0.015, 2: 0.0, 3: 0.015, 4: 0.03}  # knuckle x per finger
    for finger, x in bases.items():
        direction = np.array([0.0, -1.0, 0.0])
        point = np.array([x, -0.09 if finger else -0.03, 0.0])
        for joint, landmark in enumerate(FINGER_LANDMARKS[finger]):
            world[landmark] = point
            if joint in (1, 2) and finger in (1, 2, 3):  # bend at pip and at dip
                a = np.radians(curl_deg)
                direction = np.array([0, direction[1] * np.cos(a) - direction[2] * np.sin(a),
                                      direction[1] * np.sin(a) + direction[2] * np.cos(a)])
            point = point + 0.025 * direction
    return world - world[[0, 5, 9, 13, 17]].mean(axis=0)


def project(world, position, camera):
    """Normalised image landmarks of a hand whose palm centre is at `position` (camera axes)."""
    points = world + position
    u = 0.5 + camera.focal * points[:, 0] / points[:, 2]
    v = 0.5 + camera.focal * camera.width / camera.height * points[:, 1] / points[:, 2]
    return np.column_stack([u, v, points[:, 2] - position[2]])


def test_pinhole_view_recovers_the_palm_position_and_bends():
    camera = CameraModel(640, 480, fov_deg=60.0, neutral_distance_m=0.5, neutral_height_mm=180.0)
    world = flat_hand()
    where = np.array([0.10, -0.05, 0.60])  # 10 cm right, 5 cm above the axis, 60 cm away
    side, hand = landmarks_to_hand(project(world, where, camera), "Right", world, camera, 0.9)
    assert side == "right" and hand.confidence == 0.9
    np.testing.assert_allclose(hand.palm_position, [100.0, 230.0, 100.0], atol=1e-6)
    np.testing.assert_allclose(finger_flexion(hand.finger_joints), 0.0, atol=1e-6)
    np.testing.assert_allclose(Calibration().right.bends(hand), [-1, -1, -1, -1, -1])
    tips = hand.finger_joints[:, 3]
    assert (tips[:, 1] > hand.palm_position[1]).all()  # fingers up: +y in Leap axes

    fist = flat_hand(curl_deg=85.0)
    _, bent = landmarks_to_hand(project(fist, where, camera), "Left", fist, camera)
    np.testing.assert_allclose(finger_flexion(bent.finger_joints)[1:4], 170.0, atol=1e-6)
    assert (Calibration().left.bends(bent)[1:4] == 1.0).all()
    closer = landmarks_to_hand(project(world, [0.10, -0.05, 0.30], camera), "Right", world, camera)[1]
    assert closer.palm_position[2] == pytest.approx(-200.0)  # toward the camera: -z
    with pytest.raises(ValueError, match="handedness"):
        landmarks_to_hand(project(world, where, camera), "Middle", world, camera)


@pytest.fixture(scope="module")
def mediapipe():
    return pytest.importorskip("mediapipe", reason="the webcam extra (mediapipe==0.10.14) is absent")


@pytest.fixture(scope="module")
def photos(data_dir, mediapipe):
    names = ("test_image", "hand_thumb_up")
    return {name: data_dir / "hands" / "images" / f"{name}.jpg" for name in names}


@pytest.fixture(scope="module")
def detected(photos, mediapipe):
    """HandFrames of the two photographs as taken (not mirrored), static-image MediaPipe."""
    import cv2

    stats = ParseStats()
    with mediapipe.solutions.hands.Hands(static_image_mode=True, max_num_hands=2) as hands:
        frames = {name: detect_hands(hands, cv2.imread(str(path)), 0.0, mirror=False, stats=stats)
                  for name, path in photos.items()}
    return frames, stats


@pytest.mark.parametrize("name", ["test_image", "hand_thumb_up"])
def test_fists_in_real_photographs_read_fully_bent(detected, name):
    frames, _ = detected
    hands = {side: frames[name].hand(side) for side in ("left", "right") if frames[name].hand(side)}
    assert hands, f"no hand found in {name}"
    if name == "hand_thumb_up":
        assert set(hands) == {"right"}  # one right hand (data README)
    calibration = Calibration()
    for side, hand in hands.items():
        bends = calibration.hand(side).bends(hand)
        np.testing.assert_allclose(bends[1:4], 1.0, atol=0.01)  # index, middle, ring fully bent
        assert bends[0] < 0.3  # the thumb is up, not bent
        distance = hand.palm_position[2] / 1000 + 0.5
        assert 0.1 < distance < 0.6  # close-up photographs, 60° field of view assumed


def test_palm_position_follows_the_image(detected):
    frames, stats = detected
    front = frames["test_image"].left  # MediaPipe's label for the front hand of the two
    assert front is not None and front.palm_position[0] < -20  # left of the image centre
    assert front.palm_position[1] < 180  # below it
    assert stats.frames == 2 and stats.nan_hands == 0


def test_webcam_device_reads_an_image_source(photos):
    once = {"reconnect_min_s": 5.0, "reconnect_max_s": 5.0}  # no second reading within the test
    device = WebcamDevice(str(photos["hand_thumb_up"]), mirror=False, **once)
    device.start()
    end = time.monotonic() + 8
    while device.frames == 0 and time.monotonic() < end:
        time.sleep(0.01)
    device.stop()
    frames = device.drain()
    assert len(frames) == 1 and frames[0].right is not None
    np.testing.assert_allclose(Calibration().right.bends(frames[0].right)[1:4], 1.0, atol=0.05)
    assert 0 < frames[0].latency < 5  # MediaPipe's time on the image
    assert device.connections == 1 and device.stats.frames == 1


def test_missing_camera_keeps_trying_without_raising(mediapipe, tmp_path):
    device = WebcamDevice(str(tmp_path / "no-such-camera.mp4"), reconnect_min_s=5.0,
                          reconnect_max_s=5.0)
    device.start()
    end = time.monotonic() + 3
    while device.last_error is None and time.monotonic() < end:
        time.sleep(0.01)
    assert device.status == "connecting" and "cannot open camera" in device.last_error
    started = time.monotonic()
    device.stop()
    assert time.monotonic() - started < 0.5 and device.status == "stopped"


def test_missing_mediapipe_says_which_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "mediapipe.python.solutions.hands", None)
    with pytest.raises(DeviceUnavailable, match=r"pip install 'handpuppet-studio\[webcam\]'"):
        WebcamDevice()
