"""Live readouts of the performance: θ, φ, t and s as centred bars, the action state, fps, latency."""
from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPalette
from PySide6.QtWidgets import QFormLayout, QGroupBox, QHBoxLayout, QSizePolicy, QVBoxLayout, QWidget

from studio.runtime.controller import ActionState, CharacterPose
from studio.runtime.controls import Controls

STATE_COLORS = {
    ActionState.IDLE: "#9aa3b5",
    ActionState.EXECUTING: "#e0a030",
    ActionState.PAST_NO_RETURN: "#e05040",
    ActionState.TRANSITION: "#50a0e0",
}


class ValueBars(QWidget):
    """A row of labelled horizontal bars for values in [-1, 1], centred at 0; disabled rows grey."""

    ROW = 15

    def __init__(self, names: list[str] | None = None, parent=None):
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.setMinimumWidth(170)  # two columns of bars fit beside the takes in a 1280-pixel window
        self.names: list[str] = []
        self.values = np.zeros(0)
        self.enabled_rows = 0
        self.set_names(names or [])

    def set_names(self, names: list[str]) -> None:
        self.names = list(names)
        self.values = np.zeros(len(self.names))
        self.enabled_rows = len(self.names)
        self.setFixedHeight(max(1, len(self.names)) * self.ROW + 2)
        self.update()

    def set_values(self, values: np.ndarray, enabled: int | None = None) -> None:
        """Show the first len(names) values (missing ones 0); rows past `enabled` are greyed."""
        shown = np.zeros(len(self.names))
        n = min(len(shown), len(values))
        shown[:n] = values[:n]
        enabled = len(self.names) if enabled is None else enabled
        if enabled != self.enabled_rows or not np.array_equal(shown, self.values):
            self.values, self.enabled_rows = shown, enabled
            self.update()

    def paintEvent(self, event) -> None:
        painter = QPainter(self)
        label_w = max((self.fontMetrics().horizontalAdvance(n) for n in self.names), default=0) + 8
        width = self.width() - label_w - 44
        centre = label_w + width / 2
        palette = self.palette()
        text = palette.color(QPalette.ColorRole.WindowText)
        muted = palette.color(QPalette.ColorGroup.Disabled, QPalette.ColorRole.WindowText)
        for i, (name, value) in enumerate(zip(self.names, self.values)):
            y = i * self.ROW + 1
            active = i < self.enabled_rows
            painter.setPen(text if active else muted)
            painter.drawText(QRectF(0, y, label_w - 4, self.ROW), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, name)
            painter.fillRect(QRectF(label_w, y + 3, width, self.ROW - 6), palette.color(QPalette.ColorRole.Mid))
            if active:
                painter.fillRect(QRectF(min(centre, centre + value * width / 2), y + 3, abs(value) * width / 2,
                                        self.ROW - 6), QColor("#4f8fe0" if value >= 0 else "#e07f4f"))
                painter.drawText(QRectF(label_w + width + 4, y, 40, self.ROW),
                                 Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter, f"{value:+.2f}")
            painter.fillRect(QRectF(centre, y + 1, 1, self.ROW - 2), text)


class TextLine(QWidget):
    """One line of text (or `lines`, word-wrapped) painted by itself: a new text repaints the line
    and never asks for a new layout (a QLabel's would, and the extra layout pass costs a second
    window composition)."""

    def __init__(self, text: str = "", parent=None, lines: int = 1):
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.setFixedHeight(lines * self.fontMetrics().lineSpacing() + 2)
        self.setMinimumWidth(60)
        self.text, self.color, self.lines = text, None, lines

    def set_text(self, text: str, color: str | None = None) -> None:
        if (text, color) != (self.text, self.color):
            self.text, self.color = text, color
            self.update()

    def paintEvent(self, event) -> None:
        painter = QPainter(self)
        painter.setPen(QColor(self.color) if self.color else self.palette().color(QPalette.ColorRole.WindowText))
        if self.lines > 1:
            painter.drawText(self.rect(), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop
                             | Qt.TextFlag.TextWordWrap, self.text)
            return
        painter.drawText(self.rect(), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter,
                         self.fontMetrics().elidedText(self.text, Qt.TextElideMode.ElideRight, self.width()))


class MonitorPanel(QGroupBox):
    """θ, φ, t and s bars; the action state, the running and selected action; fps and latency;
    what the left fingers do to the selected action's key pose."""

    def __init__(self, parent=None):
        super().__init__("Monitors", parent)
        self.theta = ValueBars()
        self.phi = ValueBars()
        self.time = ValueBars(["t input", "t action", "s x", "s y"])
        self.state = TextLine()
        self.action = TextLine()
        self.rate = TextLine("—")
        self.fingers = TextLine(lines=2)  # the selected action model's idle or faint fingers
        readouts = QFormLayout()
        readouts.setVerticalSpacing(2)
        readouts.addRow(self.time)
        readouts.addRow("State", self.state)
        readouts.addRow("Action", self.action)
        readouts.addRow("Display", self.rate)
        bars = QVBoxLayout()
        bars.setSpacing(4)
        bars.addWidget(self.theta)
        bars.addWidget(self.phi)
        bars.addStretch(1)
        columns = QHBoxLayout()
        columns.addLayout(bars, 3)
        columns.addLayout(readouts, 2)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.addLayout(columns)
        layout.addWidget(self.fingers)
        self._shown_state: tuple | None = None

    def set_models(self, theta_names: list[str], phi_names: list[str]) -> None:
        self.theta.set_names(theta_names)
        self.phi.set_names(phi_names)
        self.fingers.set_text("")

    def show_step(self, controls: Controls, out: CharacterPose, n_phi: int) -> None:
        """Show one step's controls and the controller's state."""
        self.theta.set_values(controls.theta)
        self.phi.set_values(controls.phi, n_phi)
        self.time.set_values(np.array([controls.t, out.t if out.action else 0.0, *controls.s]))
        shown = (out.state, out.action, out.selected)
        if shown != self._shown_state:
            self._shown_state = shown
            self.state.set_text(out.state.value, STATE_COLORS[out.state])
            self.action.set_text(f"{out.action or '—'}  (selected: {out.selected or 'no action model'})")

    def show_rate(self, fps: float, latency_p50_ms: float, latency_p95_ms: float) -> None:
        latency = "—" if math.isnan(latency_p50_ms) else f"{latency_p50_ms:.0f} / {latency_p95_ms:.0f} ms"
        self.rate.set_text(f"{fps:.0f} fps · latency {latency}")
        self.rate.setToolTip("Paints per second; input-to-display latency p50 / p95 (device frame or slider "
                             "move to the paint that shows it)")
