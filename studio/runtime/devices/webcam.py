"""Webcam hand tracking with MediaPipe Hands (handpuppet-studio[webcam]: mediapipe 0.10.14, OpenCV).

MediaPipe finds up to two hands per camera image and gives 21 landmarks each (0 wrist; then
per finger, thumb to pinky, 4 points: for the thumb CMC, MCP, IP, tip, for the others MCP, PIP,
DIP, tip), in two forms: normalised image coordinates, and metric "world" coordinates (metres,
centred on the hand, camera axes: x right, y down, z away from the camera).

landmarks_to_hand turns one hand into a HandState in the studio's device conventions:
- finger_joints (5, 4, 3): the four points of each finger from the world landmarks, in mm and
  Leap axes, so bends go through the same finger_flexion and calibration as a Leap's;
- palm_position: the centre of the wrist and the four knuckles, placed in space by a pinhole
  camera (CameraModel: horizontal field of view, default 60°): the hand's distance from the
  camera follows from its metric palm size over its size in the image. Millimetres, Leap axes,
  origin put so that a hand on the camera's axis, neutral_distance_m away, reads
  (0, neutral_height_mm, 0) like a hand held over a Leap; moving the hand toward the camera
  is -z.

MediaPipe labels handedness as if the image were mirrored (a selfie view), so by default the
device flips each camera image horizontally first: then "Left" is the user's left hand and
image x grows to the user's right, as Leap x does.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from studio.runtime.devices.base import Backoff, Clock, Device, State, require
from studio.runtime.hands import SIDES, HandFrame, HandState
from studio.runtime.leap import ParseStats

FINGER_LANDMARKS = np.array([[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12], [13, 14, 15, 16],
                             [17, 18, 19, 20]])  # (5, 4): FINGERS order, mcp..tip
PALM_LANDMARKS = np.array([0, 5, 9, 13, 17])  # wrist and the four knuckles
_PALM_SEGMENTS = np.array([[0, 5], [0, 9], [0, 17], [5, 17]])  # near-rigid: the hand's scale
_TO_LEAP = np.array([1.0, -1.0, 1.0])  # camera axes (x right, y down, z away) -> Leap axes


@dataclass(frozen=True)
class CameraModel:
    """Image size in pixels, horizontal field of view, and where the virtual Leap origin sits."""

    width: int = 640
    height: int = 480
    fov_deg: float = 60.0
    neutral_distance_m: float = 0.5
    neutral_height_mm: float = 180.0

    @property
    def focal(self) -> float:
        """Focal length in image widths."""
        return 0.5 / math.tan(math.radians(self.fov_deg) / 2)


def landmarks_to_hand(
    landmarks: np.ndarray,
    handedness: str,
    world_landmarks: np.ndarray,
    camera: CameraModel = CameraModel(),
    confidence: float = 1.0,
) -> tuple[str, HandState]:
    """One MediaPipe hand -> (side, HandState) in Leap axes and mm (see the module docstring).

    landmarks (21, 3): normalised image coordinates (x / width, y / height, relative depth).
    handedness: MediaPipe's label, "Left" or "Right". world_landmarks (21, 3): metres.
    confidence: MediaPipe's handedness score, kept as the hand's confidence.
    """
    image = np.asarray(landmarks, dtype=float)
    world = np.asarray(world_landmarks, dtype=float)
    if image.shape != (21, 3) or world.shape != (21, 3):
        raise ValueError(f"need (21, 3) landmarks, got {image.shape} and {world.shape}")
    side = str(handedness).lower()
    if side not in SIDES:
        raise ValueError(f"handedness must be 'Left' or 'Right', got {handedness!r}")
    in_widths = image[:, :2] * [1.0, camera.height / camera.width]
    size_image = np.linalg.norm(np.subtract(*in_widths[_PALM_SEGMENTS.T]), axis=-1).sum()
    size_world = np.linalg.norm(np.subtract(*world[_PALM_SEGMENTS.T, :2]), axis=-1).sum()
    distance = camera.focal * size_world / size_image  # metres from the camera
    centre = in_widths[PALM_LANDMARKS].mean(axis=0) - [0.5, 0.5 * camera.height / camera.width]
    x, y_down = centre * distance / camera.focal
    palm = np.array([
        1000 * x,
        camera.neutral_height_mm - 1000 * y_down,
        1000 * (distance - camera.neutral_distance_m),
    ])
    world_palm = world[PALM_LANDMARKS].mean(axis=0)
    joints = palm + 1000 * (world[FINGER_LANDMARKS] - world_palm) * _TO_LEAP
    return side, HandState(palm, confidence, finger_joints=joints)


def _points(landmark_list) -> np.ndarray:
    return np.array([[p.x, p.y, p.z] for p in landmark_list.landmark])


def detect_hands(hands, image: np.ndarray, timestamp: float, mirror: bool = True,
                 fov_deg: float = 60.0, stats: ParseStats | None = None) -> HandFrame:
    """Run a mediapipe Hands object on one BGR image -> HandFrame (counted in stats).

    mirror: flip the image horizontally first (a camera facing the user). Of two hands given
    the same side, the one with the higher handedness score is kept.
    """
    cv2 = require("cv2", "opencv-contrib-python", "webcam")
    stats = stats if stats is not None else ParseStats()
    stats.messages += 1
    if mirror:
        image = cv2.flip(image, 1)
    result = hands.process(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))
    camera = CameraModel(image.shape[1], image.shape[0], fov_deg)
    found: dict[str, HandState] = {}
    for points, world, label in zip(result.multi_hand_landmarks or (),
                                    result.multi_hand_world_landmarks or (),
                                    result.multi_handedness or ()):
        best = label.classification[0]
        side, hand = landmarks_to_hand(_points(points), best.label, _points(world), camera, best.score)
        if not hand.is_valid():
            stats.nan_hands += 1
            continue
        if side in found:
            stats.duplicate_hands += 1
            if found[side].confidence >= hand.confidence:
                continue
        found[side] = hand
    stats.frames += 1
    stats.hands += len(found)
    stats.missing_left += "left" not in found
    stats.missing_right += "right" not in found
    return HandFrame(timestamp, found.get("left"), found.get("right"))


class WebcamDevice(Device):
    """Reads a camera (index) or a video / image file (path) with OpenCV, on its own thread.

    Each image's timestamp is the receiver's clock when it was read, so a frame's latency is
    the time MediaPipe took. When the camera cannot be opened or stops sending images the
    device says so ("connecting" / "disconnected", the reason in last_error) and opens it again
    after a backoff (a file source thus plays again).
    """

    name = "webcam"

    def __init__(
        self,
        camera: int | str = 0,
        mirror: bool = True,
        width: int = 640,
        height: int = 480,
        fov_deg: float = 60.0,
        max_hands: int = 2,
        model_complexity: int = 1,
        min_detection_confidence: float = 0.5,
        min_tracking_confidence: float = 0.5,
        reconnect_min_s: float = 0.5,
        reconnect_max_s: float = 4.0,
        queue_size: int = 1024,
        clock: Clock = time.monotonic,
    ) -> None:
        super().__init__(queue_size, clock)
        self._cv2 = require("cv2", "opencv-contrib-python", "webcam")
        self._solution = require("mediapipe.python.solutions.hands", "mediapipe", "webcam")
        self.camera, self.mirror, self.fov_deg = camera, mirror, fov_deg
        self.size = (width, height)
        self._options = dict(
            static_image_mode=False,
            max_num_hands=max_hands,
            model_complexity=model_complexity,
            min_detection_confidence=min_detection_confidence,
            min_tracking_confidence=min_tracking_confidence,
        )
        self._backoff = Backoff(reconnect_min_s, reconnect_max_s)

    def _run(self) -> None:
        while not self._stopping.is_set():
            error = self._read_camera()
            if self._stopping.is_set():
                return
            lost = State.DISCONNECTED if self.connections else State.CONNECTING
            self._set_state(lost, error)
            self._stopping.wait(self._backoff.next())

    def _read_camera(self) -> str:
        """Open the camera, queue a frame per image until it stops -> why it stopped."""
        capture = self._cv2.VideoCapture(self.camera)
        try:
            if not capture.isOpened():
                return f"cannot open camera {self.camera!r}"
            if isinstance(self.camera, int):
                capture.set(self._cv2.CAP_PROP_FRAME_WIDTH, self.size[0])
                capture.set(self._cv2.CAP_PROP_FRAME_HEIGHT, self.size[1])
            with self._solution.Hands(**self._options) as hands:
                self._set_state(State.CONNECTED)
                while not self._stopping.is_set():
                    ok, image = capture.read()
                    captured = self.clock()
                    if not ok:
                        return f"camera {self.camera!r} sent no image"
                    self._backoff.reset()
                    frame = detect_hands(hands, image, captured, self.mirror, self.fov_deg, self.stats)
                    self._push(frame, device_time=captured, timestamp=captured)
            return "stopped"  # only seen by _run() as a stop
        finally:
            capture.release()
