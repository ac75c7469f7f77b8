import json

import numpy as np
import pytest

from studio.runtime.calibration import Calibration, HandCalibration, calibrate_hand
from studio.runtime.filters import MovingAverage, dead_zone
from studio.runtime.hands import HandState, finger_flexion
from studio.runtime.leap import read_recording


def bent_finger(pip_deg: float, dip_deg: float) -> np.ndarray:
    """mcp, pip, dip, tip of a finger bending in the y-z plane, 40/25/20 mm bones."""
    angles = np.radians([0.0, pip_deg, pip_deg + dip_deg])
    directions = np.stack([np.zeros(3), -np.sin(angles), -np.cos(angles)], axis=1)
    lengths = np.array([40.0, 25.0, 20.0])[:, None]
    return np.concatenate([np.zeros((1, 3)), np.cumsum(directions * lengths, axis=0)])


def test_flexion_sums_the_pip_and_dip_angles():
    assert finger_flexion(bent_finger(0, 0)) == pytest.approx(0.0, abs=1e-6)
    assert finger_flexion(bent_finger(60, 30)) == pytest.approx(90.0)
    batch = np.stack([bent_finger(10, 5), bent_finger(90, 70)])
    np.testing.assert_allclose(finger_flexion(batch), [15.0, 160.0])
    assert np.isnan(finger_flexion(np.zeros((4, 3))))


def test_bends_are_zero_at_neutral_and_one_at_the_limits():
    cal = HandCalibration.default("right")
    neutral, bent, extended = cal.finger_neutral_deg, cal.finger_bent_deg, cal.finger_extended_deg
    np.testing.assert_allclose(cal.bends_from_angles(neutral), 0.0)
    np.testing.assert_allclose(cal.bends_from_angles(bent), 1.0)
    np.testing.assert_allclose(cal.bends_from_angles(extended), -1.0)
    np.testing.assert_allclose(cal.bends_from_angles(bent + 40), 1.0)  # clamped
    half = cal.bends_from_angles((neutral + bent) / 2)
    np.testing.assert_allclose(half, 0.5)
    np.testing.assert_allclose(cal.bends_from_angles((neutral + extended) / 2), -0.5)


def test_palm_normalisation_and_clamping():
    cal = HandCalibration(palm_neutral=[10.0, 200.0, 0.0], palm_range=[50.0, 100.0, 25.0])
    np.testing.assert_allclose(cal.normalise_position([35.0, 100.0, 50.0]), [0.5, -1.0, 1.0])


def test_calibration_round_trips_through_json_and_fills_defaults():
    cal = Calibration(right=HandCalibration(palm_neutral=[1.0, 2.0, 3.0], palm_range=[9.0, 8.0, 7.0]))
    data = json.loads(json.dumps(cal.to_dict()))
    back = Calibration.from_dict(data)
    np.testing.assert_array_equal(back.right.palm_range, [9.0, 8.0, 7.0])
    assert back.to_dict() == cal.to_dict()
    partial = Calibration.from_dict({"right": {"palm_neutral": [0, 150, 0]}})
    np.testing.assert_array_equal(partial.right.palm_neutral, [0, 150, 0])
    np.testing.assert_array_equal(partial.left.palm_neutral, HandCalibration.default("left").palm_neutral)
    with pytest.raises(ValueError, match="palm_range"):
        Calibration.from_dict({"left": {"palm_range": [1, 2]}})
    with pytest.raises(ValueError, match="extended < neutral < bent"):
        HandCalibration(palm_neutral=[0, 0, 0], finger_bent_deg=[10] * 5)


def test_calibrate_from_the_grab_recording(data_dir):
    frames, _ = read_recording(data_dir / "hands" / "leapjs-playback" / "grab.json")
    hands = [f.right for f in frames]
    cal = calibrate_hand(hands[:10], hands, "right")
    palms = np.array([h.palm_position for h in hands])
    np.testing.assert_allclose(cal.palm_neutral, np.median(palms[:10], axis=0))
    reach = np.abs(palms - cal.palm_neutral).max(axis=0)
    np.testing.assert_allclose(cal.palm_range, np.maximum(reach, 20.0))
    assert cal.palm_range[0] == pytest.approx(reach[0]) and cal.palm_range[0] > 20
    angles = finger_flexion(np.array([h.finger_joints for h in hands]))
    assert (cal.finger_bent_deg[1:4] > 160).all()  # the fist: index, middle, ring
    assert (cal.finger_neutral_deg[1:4] < 15).all()  # starts open and flat
    np.testing.assert_allclose(cal.bends(hands[int(np.argmax(angles[:, 1]))])[1], 1.0)


def test_calibration_without_joints_keeps_finger_defaults():
    hands = [HandState([0, 180 + i, 0], finger_bends=np.zeros(5)) for i in range(5)]
    cal = calibrate_hand(hands, hands, "left", min_range=20.0)
    np.testing.assert_array_equal(cal.palm_range, [20.0, 20.0, 20.0])
    np.testing.assert_array_equal(cal.finger_bent_deg, HandCalibration.default("left").finger_bent_deg)


def test_moving_average_step_reaches_the_value_exactly_after_the_window():
    dt = 1 / 128  # exact in binary, like 62.5 ms below
    window_ms = 62.5
    times = np.arange(40) * dt
    step_at = 10
    values = np.where(np.arange(40) >= step_at, 0.75, -0.25)
    moving = MovingAverage(window_ms)
    out = np.array([moving.feed(t, [v])[0] for t, v in zip(times, values)])
    assert (out[:step_at] == -0.25).all()
    # the last pre-step sample leaves the window 62.5 ms after it was taken
    reached = int(np.argmax(out == 0.75))
    assert times[reached] - times[step_at - 1] == pytest.approx(window_ms / 1000)
    assert (out[reached:] == 0.75).all()
    assert (out[step_at:reached] < 0.75).all() and (np.diff(out[step_at - 1 : reached + 1]) > 0).all()
    # eight samples in a 62.5 ms window at 128 Hz: one step sample in moves the mean by 1/8
    assert out[step_at] == pytest.approx(-0.25 + 1 / 8)


def test_moving_average_window_is_in_time_not_samples():
    # a ramp v = t sampled every dt: the mean over the last 100 ms is t - (0.1 - dt) / 2
    for rate in (500, 50):
        moving = MovingAverage(100.0)
        for i in range(int(0.48 * rate) + 1):
            moving.feed(i / rate, [i / rate])
        assert moving.value[0] == pytest.approx(0.48 - (0.1 - 1 / rate) / 2, abs=1e-12)
    with pytest.raises(ValueError, match="earlier"):
        moving.feed(0.1, [0.0])


def test_dead_zone_is_continuous_and_keeps_the_ends():
    x = np.array([-1.0, -0.3, -0.1, 0.05, 0.1, 0.55, 1.0])
    np.testing.assert_allclose(dead_zone(x, 0.1), [-1.0, -2 / 9, 0.0, 0.0, 0.0, 0.5, 1.0])
    np.testing.assert_array_equal(dead_zone(x, 0.0), x)
