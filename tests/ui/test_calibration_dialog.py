"""The guided calibration on a real two-hand recording: each step captured for its duration, the
result stored in the project, undo takes it back."""
from __future__ import annotations

import dataclasses
import shutil

import numpy as np
import pytest
from PySide6.QtCore import Qt

from studio.runtime.calibration import Calibration
from studio.runtime.leap import read_recording
from studio.runtime.calibration_capture import CALIBRATION_STEPS, NEUTRAL_STEPS
from studio.ui.calibration_dialog import CalibrationDialog
from studio.ui.context import ProjectContext


def endless(frames):
    """The recording again and again, timestamps running on."""
    period = frames[-1].timestamp - frames[0].timestamp + 0.01
    cycle = 0
    while True:
        for frame in frames:
            yield dataclasses.replace(frame, timestamp=frame.timestamp + cycle * period)
        cycle += 1


@pytest.fixture
def context(small_project, tmp_path):
    shutil.copytree(small_project, tmp_path, dirs_exist_ok=True)
    context = ProjectContext()
    context.open(tmp_path)
    return context


def test_the_steps_make_a_calibration_that_is_stored_and_undone(qtbot, context, data_dir):
    frames, _ = read_recording(data_dir / "hands/leapjs-playback/flapping.json")
    stream = endless(frames)
    dialog = CalibrationDialog(context)
    qtbot.addWidget(dialog)
    dialog.show()
    fed = {}
    for row, (key, seconds) in enumerate(CALIBRATION_STEPS):
        assert dialog.step == row and not dialog.store.isEnabled()
        qtbot.mouseClick(dialog.capture_button, Qt.MouseButton.LeftButton)
        assert not dialog.capture_button.isEnabled()  # capturing
        fed[key] = []
        while dialog.capture.current == key:
            frame = next(stream)  # one at a time: the frame that fills the step is its last
            fed[key].append(frame)
            dialog.feed([frame])
        assert fed[key][-1].timestamp - fed[key][0].timestamp >= seconds
        assert dialog.capture.counts(key) == {"left": len(fed[key]), "right": len(fed[key])}
    assert dialog.store.isEnabled() and "neutral (mm)" in dialog.result.text()

    calibration, notes = dialog.measured()
    assert notes == []
    right = calibration.right
    neutral_palms = np.array([f.right.palm_position for k in NEUTRAL_STEPS for f in fed[k]])
    np.testing.assert_allclose(right.palm_neutral, np.median(neutral_palms, axis=0))
    sweep_palms = np.array([f.right.palm_position for k, _ in CALIBRATION_STEPS if k not in NEUTRAL_STEPS
                            for f in fed[k]])
    np.testing.assert_allclose(right.palm_range,
                               np.maximum(np.abs(sweep_palms - right.palm_neutral).max(axis=0), 20.0))
    assert right.palm_range[1] > 40  # flapping moves the hands up and down by more than 4 cm
    assert not np.allclose(right.palm_neutral, Calibration().right.palm_neutral)

    project = context.project
    assert project.performance.calibration == {}
    qtbot.mouseClick(dialog.store, Qt.MouseButton.LeftButton)
    stored = Calibration.from_dict(project.performance.calibration)  # the project keeps 12 digits
    for side in ("left", "right"):
        for name, values in calibration.hand(side).to_dict().items():
            np.testing.assert_allclose(stored.hand(side).to_dict()[name], values, rtol=1e-9)
    assert not dialog.isVisible()
    context.undo.undo()
    assert project.performance.calibration == {}


def test_a_hand_never_seen_keeps_its_calibration(qtbot, context, data_dir):
    frames, _ = read_recording(data_dir / "hands/leapjs-playback/grab.json")  # the right hand only
    stream = endless(frames)
    dialog = CalibrationDialog(context)
    qtbot.addWidget(dialog)
    for key, _ in CALIBRATION_STEPS:
        dialog.start_capture()
        while dialog.capture.current == key:
            dialog.feed([next(stream)])
    calibration, notes = dialog.measured()
    assert notes == ["the left hand was not seen: its calibration is kept"]
    assert calibration.left.to_dict() == context.built.calibration.left.to_dict()
    assert calibration.right.to_dict() != context.built.calibration.right.to_dict()
