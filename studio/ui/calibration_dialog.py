"""The guided calibration (METHOD §2): neutral hands, range of reach, fingers relaxed / bent /
extended, captured from the current device; the result is stored in the project (undoable)."""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QGridLayout,
    QLabel,
    QListWidget,
    QProgressBar,
    QPushButton,
)

from studio.project import commands
from studio.runtime.calibration import Calibration
from studio.runtime.hands import SIDES, HandFrame
from studio.runtime.calibration_capture import CALIBRATION_STEPS, CalibrationCapture

from .context import ProjectContext

STEP_TEXTS = {
    "neutral": ("Neutral hands", "Hold both hands relaxed above the device, where a performance starts."),
    "reach": ("Range of reach", "Move both hands over the whole range you will use: left and right, up and "
              "down, forward and back."),
    "relaxed": ("Fingers relaxed", "Keep the hands still, the fingers relaxed and slightly bent."),
    "bent": ("Fingers bent", "Make fists: bend every finger as far as it goes."),
    "extended": ("Fingers extended", "Open the hands flat: stretch every finger out."),
}
"""Per calibration step (studio.runtime.calibration_capture.CALIBRATION_STEPS): title, instruction."""


class CalibrationDialog(QDialog):
    """Feed it device frames (`feed`); Capture records the current step for its duration, then
    moves on; Store pushes `set_setting(project, "calibration", ...)` and closes."""

    def __init__(self, context: ProjectContext, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Calibrate the hands")
        self.context = context
        self.capture = CalibrationCapture()
        self.step = 0
        self.steps = QListWidget()
        self.steps.setFixedWidth(self.steps.fontMetrics().horizontalAdvance("✓ Fingers extended") + 36)
        for key, _ in CALIBRATION_STEPS:
            self.steps.addItem(STEP_TEXTS[key][0])
        self.instruction = QLabel()
        self.instruction.setWordWrap(True)
        self.instruction.setMinimumWidth(320)
        self.instruction.setStyleSheet("font-size: 14px")
        self.progress = QProgressBar()
        self.progress.setFormat("%v / %m s")
        self.counts = QLabel()
        self.result = QLabel()
        self.result.setTextFormat(Qt.TextFormat.RichText)
        self.capture_button = QPushButton("Capture")
        self.capture_button.setToolTip("Record the device's frames for this step while you hold the pose")
        self.steps.setToolTip("The calibration steps; click one to capture it again")
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Cancel)
        self.store = self.buttons.addButton("Store calibration", QDialogButtonBox.ButtonRole.AcceptRole)
        layout = QGridLayout(self)
        layout.addWidget(self.steps, 0, 0, 5, 1)
        layout.addWidget(self.instruction, 0, 1)
        layout.addWidget(self.progress, 1, 1)
        layout.addWidget(self.counts, 2, 1)
        layout.addWidget(self.capture_button, 3, 1)
        layout.addWidget(self.result, 4, 1)
        layout.addWidget(self.buttons, 5, 0, 1, 2)
        self.steps.currentRowChanged.connect(self._on_step_picked)
        self.capture_button.clicked.connect(self.start_capture)
        self.store.clicked.connect(self.store_calibration)
        self.buttons.rejected.connect(self.reject)
        self.steps.setCurrentRow(0)
        self._update()

    @property
    def key(self) -> str:
        return CALIBRATION_STEPS[self.step][0]

    def start_capture(self) -> None:
        """Capture the current step from the next frame on."""
        self.capture.begin(self.key)
        self._update()

    def feed(self, frames: list[HandFrame]) -> None:
        """Device frames as the performance drains them."""
        if self.capture.current is None:
            return
        if self.capture.add(frames) and self.step + 1 < len(CALIBRATION_STEPS):
            self.steps.setCurrentRow(self.step + 1)
        self._update()

    def measured(self) -> tuple[Calibration, list[str]]:
        """The calibration from the captured steps, and notes on hands kept as they were."""
        base = self.context.built.calibration if self.context.built is not None else Calibration()
        return self.capture.calibration(base)

    def store_calibration(self) -> None:
        calibration, _ = self.measured()
        project = self.context.project
        self.context.push(commands.set_setting(project, "calibration", calibration.to_dict()))
        self.accept()

    def _on_step_picked(self, row: int) -> None:
        if row >= 0:
            self.step = row
            self._update()

    def _update(self) -> None:
        key, seconds = CALIBRATION_STEPS[self.step]
        title, instruction = STEP_TEXTS[key]
        capturing = self.capture.current == key
        self.instruction.setText(f"<b>{self.step + 1}. {title}</b><br>{instruction}")
        self.progress.setRange(0, round(seconds * 10))
        self.progress.setValue(round(min(self.capture.spans[key], seconds) * 10))
        self.progress.setFormat(f"{min(self.capture.spans[key], seconds):.1f} / {seconds:.0f} s")
        counts = self.capture.counts(key)
        self.counts.setText(" · ".join(f"{side} hand: {counts[side]} samples" for side in SIDES))
        self.capture_button.setText("Capturing…" if capturing else ("Capture again" if self.capture.done(key) else "Capture"))
        self.capture_button.setEnabled(not capturing)
        for row, (step_key, _) in enumerate(CALIBRATION_STEPS):
            mark = "✓ " if self.capture.done(step_key) else ("● " if self.capture.current == step_key else "   ")
            self.steps.item(row).setText(mark + STEP_TEXTS[step_key][0])
        complete = all(self.capture.done(k) for k, _ in CALIBRATION_STEPS)
        self.store.setEnabled(complete)
        self.result.setText(self._summary() if complete else "")

    def _summary(self) -> str:
        calibration, notes = self.measured()
        rows = []
        for side in SIDES:
            hand = calibration.hand(side)
            rows.append(f"<tr><td><b>{side}</b></td><td>{_mm(hand.palm_neutral)}</td><td>±{_mm(hand.palm_range)}</td>"
                        f"<td>{hand.finger_extended_deg[1]:.0f}° / {hand.finger_neutral_deg[1]:.0f}° / "
                        f"{hand.finger_bent_deg[1]:.0f}°</td></tr>")
        table = ("<table cellspacing=4><tr><th></th><th>neutral (mm)</th><th>range (mm)</th>"
                 "<th>index flat / relaxed / fist</th></tr>" + "".join(rows) + "</table>")
        return table + "".join(f"<br><i>{note}</i>" for note in notes)


def _mm(values: np.ndarray) -> str:
    return ", ".join(f"{v:.0f}" for v in values)
