import copy
import json

import numpy as np
import pytest

from studio.runtime.calibration import Calibration, HandCalibration
from studio.runtime.hands import HandFrame, HandState
from studio.runtime.leap import ParseStats, parse_frame, parse_message, read_recording
from studio.runtime.pipeline import InputPipeline, InputSettings

NO_FILTER = InputSettings(filter_window_ms=0.0, position_dead_zone=0.0, finger_dead_zone=0.0)


@pytest.fixture(scope="module")
def folder(data_dir):
    return data_dir / "hands" / "leapjs-playback"


def run(pipeline, frames, k=6, n_phi=3):
    out = []
    for frame in frames:
        pipeline.feed(frame)
        out.append(pipeline.controls(k, n_phi))
    return out


def hand(palm, bends=(0.0,) * 5, confidence=1.0):
    return HandState(np.asarray(palm, dtype=float), confidence, finger_bends=np.asarray(bends))


def test_grab_closes_the_right_fingers_from_open_to_plus_one(folder):
    frames, _ = read_recording(folder / "grab.json")
    controls = run(InputPipeline(), frames)
    fingers = np.array([c.theta[3:6] for c in controls])  # right index, middle, ring
    assert (fingers[0] < -0.7).all()  # open hand: extended
    assert (fingers[85:111] > 0.99).all()  # fist
    grab = [f["hands"][0]["grabStrength"] for f in json.loads((folder / "grab.json").read_text())["frames"]]
    assert np.corrcoef(fingers.mean(axis=1), grab)[0, 1] > 0.9
    # no left hand in this file: phi, t and s stay at rest
    assert all(not c.phi.any() and c.t == 0 and not c.s.any() for c in controls)


def test_two_hand_recording_drives_both_hands(folder):
    frames, _ = read_recording(folder / "three-claps.json")
    pipeline = InputPipeline()
    controls = run(pipeline, frames)
    s = np.array([c.s for c in controls])
    theta_x = np.array([c.theta[0] for c in controls])
    # clapping: the hands come together and go apart, left on -x, right on +x of their neutrals
    assert s[:, 0].max() - s[:, 0].min() > 0.5
    assert theta_x.max() - theta_x.min() > 0.5
    assert pipeline.tracked == {"left": True, "right": True}
    assert pipeline.held == {"left": 0, "right": 0}


def test_forward_is_away_from_the_user_minus_z():
    cal = Calibration()
    neutral = cal.left.palm_neutral
    reach = cal.left.palm_range[2]
    pipeline = InputPipeline(cal, NO_FILTER)
    pipeline.feed(HandFrame(0.0, left=hand(neutral + [0, 0, -0.5 * reach])))  # pushed away
    assert pipeline.controls(6, 3).t == pytest.approx(0.5)
    pipeline.feed(HandFrame(1.0, left=hand(neutral + [0, 0, 0.8 * reach])))  # pulled toward the user
    assert pipeline.controls(6, 3).t == pytest.approx(-0.8)
    right = cal.right.palm_neutral
    pipeline.feed(HandFrame(2.0, right=hand(right + [0, 0, -cal.right.palm_range[2]])))
    assert pipeline.controls(6, 3).theta[2] == 1.0  # right_z: forward is positive too


def test_s_is_left_x_y_and_values_are_clamped():
    cal = Calibration()
    pipeline = InputPipeline(cal, NO_FILTER)
    palm = cal.left.palm_neutral + cal.left.palm_range * [0.25, -3.0, 0.0]
    pipeline.feed(HandFrame(0.0, left=hand(palm, bends=(0.0, 0.3, -0.6, 0.9, 0.1))))
    controls = pipeline.controls(6, 3)
    np.testing.assert_allclose(controls.s, [0.25, -1.0])
    np.testing.assert_allclose(controls.phi, [0.3, -0.6, 0.9])  # left index, middle, ring
    assert controls.execute is False


def test_theta_order_follows_the_assignment():
    cal = Calibration()
    pipeline = InputPipeline(cal, NO_FILTER, theta_dofs=["right_ring", None, "right_y"])
    palm = cal.right.palm_neutral + cal.right.palm_range * [0.0, 0.5, 0.0]
    pipeline.feed(HandFrame(0.0, right=hand(palm, bends=(0.0, 0.0, 0.0, -0.4, 0.0))))
    np.testing.assert_allclose(pipeline.controls(5, 0).theta, [-0.4, 0.0, 0.5, 0.0, 0.0])
    with pytest.raises(ValueError, match="unknown hand DOF"):
        InputPipeline(theta_dofs=["right_elbow"])
    with pytest.raises(ValueError, match="twice"):
        InputPipeline(theta_dofs=["right_x", "right_x"])


def test_dead_zone_keeps_small_inputs_at_zero():
    cal = Calibration()
    settings = InputSettings(filter_window_ms=0.0, position_dead_zone=0.1, finger_dead_zone=0.2)
    pipeline = InputPipeline(cal, settings)
    palm = cal.left.palm_neutral + cal.left.palm_range * [0.08, 0.55, 0.0]
    pipeline.feed(HandFrame(0.0, left=hand(palm, bends=(0.0, 0.15, 0.6, -1.0, 0.0))))
    controls = pipeline.controls(6, 3)
    np.testing.assert_allclose(controls.s, [0.0, 0.5])
    np.testing.assert_allclose(controls.phi, [0.0, 0.5, -1.0])


def test_missing_nan_low_confidence_and_malformed_hold_that_hand_only(folder):
    raw = json.loads((folder / "three-claps.json").read_text())["frames"]
    stats = ParseStats()
    pipeline = InputPipeline()
    for obj in raw[:50]:
        pipeline.feed(parse_frame(obj, stats))
    before = pipeline.hand_inputs("left")

    nan_left = copy.deepcopy(raw[50])
    next(h for h in nan_left["hands"] if h["type"] == "left")["palmPosition"][0] = float("nan")
    no_left = copy.deepcopy(raw[51])
    no_left["hands"] = [h for h in no_left["hands"] if h["type"] == "right"]
    low = copy.deepcopy(raw[52])
    next(h for h in low["hands"] if h["type"] == "left")["confidence"] = 0.01
    messages = [json.dumps(nan_left), json.dumps(no_left), json.dumps(raw[53])[:-40], json.dumps(low)]
    rights = []
    for message in messages:
        frame = parse_message(message, stats)
        if frame is not None:
            pipeline.feed(frame)
        np.testing.assert_array_equal(pipeline.hand_inputs("left"), before)
        rights.append(pipeline.hand_inputs("right"))
    assert (stats.nan_hands, stats.missing_left, stats.malformed) == (1, 2, 1)
    assert pipeline.held == {"left": 3, "right": 0}
    assert pipeline.tracked == {"left": False, "right": True}
    assert not np.array_equal(rights[0], rights[-1])  # the right hand went on
    pipeline.feed(parse_frame(raw[54], stats))
    assert not np.array_equal(pipeline.hand_inputs("left"), before)  # and the left comes back


def test_step_through_the_pipeline_reaches_the_value_after_the_window():
    cal = Calibration()
    settings = InputSettings(filter_window_ms=62.5, position_dead_zone=0.0, finger_dead_zone=0.0)
    pipeline = InputPipeline(cal, settings)
    rest = cal.left.palm_neutral
    step = rest + cal.left.palm_range * [0.5, 0.0, 0.0]
    xs = []
    for i in range(30):
        pipeline.feed(HandFrame(i / 128, left=hand(rest if i < 10 else step)))
        xs.append(pipeline.controls(6, 3).s[0])
    assert xs[9] == 0.0 and 0.0 < xs[10] < xs[16] < 0.5
    assert xs[17] == pytest.approx(0.5, abs=1e-12)  # 62.5 ms after the last rest sample (9)
    assert xs[29] == pytest.approx(0.5, abs=1e-12)


def display(frames, rate):
    """Drain the device queue at every display tick of `rate` Hz; controls per tick."""
    pipeline = InputPipeline()
    start, end = frames[0].timestamp, frames[-1].timestamp
    ticks = np.arange(0, int((end - start) * rate) + 1)
    queue = list(frames)
    out = {}
    for tick in ticks:
        now = start + tick / rate
        while queue and queue[0].timestamp <= now:
            pipeline.feed(queue.pop(0))
        out[round(tick / rate, 9)] = pipeline.controls(6, 3)
    return out


def test_controls_do_not_depend_on_the_display_rate(folder):
    frames, _ = read_recording(folder / "flapping.json")
    slow, fast = display(frames, 30), display(frames, 144)
    common = sorted(set(slow) & set(fast))
    assert len(common) == 19  # every 1/6 s over 3.1 s
    assert all(slow[t] == fast[t] for t in common)
    moved = [not np.array_equal(slow[a].theta, slow[b].theta) for a, b in zip(common, common[1:])]
    assert sum(moved) >= 15  # the controls really change between the compared instants


def test_older_frames_are_ignored():
    cal = Calibration()
    pipeline = InputPipeline(cal, NO_FILTER)
    pipeline.feed(HandFrame(1.0, left=hand(cal.left.palm_neutral)))
    pipeline.feed(HandFrame(0.5, left=hand(cal.left.palm_neutral + 40)))
    assert pipeline.stale_frames == 1 and not pipeline.controls(6, 3).s.any()


def test_settings_round_trip_and_validate():
    settings = InputSettings(filter_window_ms=80.0, min_confidence=0.3)
    assert InputSettings.from_dict(json.loads(json.dumps(settings.to_dict()))) == settings
    with pytest.raises(ValueError, match="unknown"):
        InputSettings.from_dict({"window": 3})
    with pytest.raises(ValueError, match="dead zone"):
        InputSettings(finger_dead_zone=1.0)
    with pytest.raises(ValueError, match="ms"):
        InputSettings(filter_window_ms=-5.0)
    assert HandCalibration.default("left").palm_neutral[0] < 0 < HandCalibration.default("right").palm_neutral[0]
