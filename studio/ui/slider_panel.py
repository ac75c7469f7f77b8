"""The mouse fallback's sliders (METHOD §8): θ of the pose model, φ of the selected action, the push
t, execute."""
from __future__ import annotations

from PySide6.QtCore import QSignalBlocker, Qt, Signal
from PySide6.QtWidgets import QGridLayout, QGroupBox, QLabel, QPushButton, QSlider

STEPS = 100
"""Slider ticks per unit: a slider runs from -STEPS to STEPS for values in [-1, 1]."""


class SliderPanel(QGroupBox):
    """θ sliders (one per pose component) and φ sliders (as many as the largest action model has;
    those the selected model lacks are disabled), in [-1, 1]; the push t in [0, 1]."""

    theta_changed = Signal(int, float)
    phi_changed = Signal(int, float)
    t_changed = Signal(float)
    execute_requested = Signal()

    def __init__(self, parent=None):
        super().__init__("Sliders (mouse fallback)", parent)
        self.grid = QGridLayout(self)
        self.grid.setContentsMargins(6, 4, 6, 4)
        self.grid.setVerticalSpacing(1)
        self.theta: list[QSlider] = []
        self.phi: list[QSlider] = []
        self.phi_labels: list[QLabel] = []
        self.t = QSlider(Qt.Orientation.Horizontal)
        self.t.setRange(0, STEPS)
        self.t.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
        self.t.setToolTip("Push the selected action through its time (also the mouse wheel over the selection "
                          "space): past 0 it starts, pull back before its time of no return to undo it")
        self.t.valueChanged.connect(lambda value: self.t_changed.emit(value / STEPS))
        self.t_label = QLabel("t push")
        self.execute = QPushButton("Execute (Space / double-click)")
        self.execute.setToolTip("Play the selected action through from its start")
        self.execute.clicked.connect(self.execute_requested)

    def set_models(self, theta_names: list[str], phi_count: int) -> None:
        """One θ slider per name, phi_count φ sliders; all at 0."""
        while self.grid.count():
            item = self.grid.takeAt(0)
            if item.widget() is not None and item.widget() not in (self.execute, self.t, self.t_label):
                item.widget().hide()  # at once: deleteLater waits for the event loop
                item.widget().deleteLater()
        self.theta = [self._slider(row, name, self.theta_changed, j) for row, (j, name) in enumerate(enumerate(theta_names))]
        self.phi, self.phi_labels = [], []
        for j in range(phi_count):
            self.phi.append(self._slider(len(theta_names) + j, f"φ{j + 1}", self.phi_changed, j))
            self.phi_labels.append(self.grid.itemAtPosition(len(theta_names) + j, 0).widget())
        row = len(theta_names) + phi_count
        self.grid.addWidget(self.t_label, row, 0)
        self.grid.addWidget(self.t, row, 1)
        self.t_label.setVisible(phi_count > 0)  # a project without action models has nothing to push
        self.t.setVisible(phi_count > 0)
        with QSignalBlocker(self.t):
            self.t.setValue(0)
        self.grid.addWidget(self.execute, row + 1, 0, 1, 2)

    def set_phi_names(self, names: list[str]) -> None:
        """Label the selected model's φ sliders; the rest are disabled."""
        for j, (slider, label) in enumerate(zip(self.phi, self.phi_labels)):
            active = j < len(names)
            label.setText(names[j] if active else f"φ{j + 1} —")
            slider.setEnabled(active)
            label.setEnabled(active)

    def set_values(self, theta, phi, t: float = 0.0) -> None:
        """Move the sliders without emitting (model -> widget)."""
        for sliders, values in ((self.theta, theta), (self.phi, phi), ([self.t], [t])):
            for slider, value in zip(sliders, values):
                with QSignalBlocker(slider):
                    slider.setValue(round(float(value) * STEPS))

    def _slider(self, row: int, name: str, signal, index: int) -> QSlider:
        slider = QSlider(Qt.Orientation.Horizontal)
        slider.setRange(-STEPS, STEPS)
        slider.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
        slider.valueChanged.connect(lambda value: signal.emit(index, value / STEPS))
        slider.setToolTip(f"{name}: a component weight in [-1, 1] (0: the average)")
        self.grid.addWidget(QLabel(name), row, 0)
        self.grid.addWidget(slider, row, 1)
        return slider
