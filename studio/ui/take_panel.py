"""Record / stop, the project's takes, replay and export."""
from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QGridLayout, QGroupBox, QLabel, QListWidget, QPushButton, QSizePolicy


class TakePanel(QGroupBox):
    """Buttons and the list of takes; the tab does the work (`record_toggled`, `replay_requested(i)`,
    `export_requested(i)`, `reset_requested`)."""

    record_toggled = Signal(bool)
    replay_requested = Signal(int)
    export_requested = Signal(int)
    reset_requested = Signal()

    def __init__(self, parent=None):
        super().__init__("Takes", parent)
        self.record = QPushButton("● Record")
        self.record.setCheckable(True)
        self.record.setToolTip("Record a take of what you see into the project's takes/ folder; press again to stop")
        self.reset = QPushButton("Reset character")
        self.reset.setToolTip("Put the character back at the origin in the average pose")
        self.takes = QListWidget()
        self.takes.setMaximumHeight(90)
        self.takes.setToolTip("The project's recorded takes, newest last")
        self.replay = QPushButton("Replay")
        self.replay.setToolTip("Play the selected take's controls through the models again")
        self.export = QPushButton("Export BVH…")
        self.export.setToolTip("Write the selected take as a BVH file, at a frame rate you choose")
        self.message = QLabel()
        self.message.setWordWrap(True)
        # three lines, whatever it says: a new message never moves the buttons (its tooltip holds it whole)
        self.message.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)
        self.message.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.message.setFixedHeight(3 * self.message.fontMetrics().lineSpacing() + 2)
        layout = QGridLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.addWidget(self.record, 0, 0)
        layout.addWidget(self.reset, 0, 1)
        layout.addWidget(self.takes, 1, 0, 1, 2)
        layout.addWidget(self.replay, 2, 0)
        layout.addWidget(self.export, 2, 1)
        layout.addWidget(self.message, 3, 0, 1, 2)
        self.record.toggled.connect(self._on_record_toggled)
        self.reset.clicked.connect(self.reset_requested)
        self.replay.clicked.connect(lambda: self._emit_selected(self.replay_requested))
        self.export.clicked.connect(lambda: self._emit_selected(self.export_requested))
        self.takes.currentRowChanged.connect(self._on_row_changed)
        self._on_row_changed(-1)

    def set_takes(self, takes: list[dict]) -> None:
        """Show the project's take records (newest last, selected)."""
        self.takes.clear()
        for take in takes:
            frames = take.get("frames")
            detail = f" · {frames} frames, {take.get('duration_s', 0):.1f} s" if frames else ""
            self.takes.addItem(f"{take['file']}{detail}")
        self.takes.setCurrentRow(len(takes) - 1)

    def say(self, text: str) -> None:
        """The latest outcome (recording, saved, exported, why not) under the buttons."""
        self.message.setText(text)
        self.message.setToolTip(text)

    def set_recording(self, recording: bool) -> None:
        self.record.blockSignals(True)
        self.record.setChecked(recording)
        self.record.blockSignals(False)
        self.record.setText("■ Stop" if recording else "● Record")

    def _on_record_toggled(self, checked: bool) -> None:
        self.record.setText("■ Stop" if checked else "● Record")
        self.record_toggled.emit(checked)

    def _on_row_changed(self, row: int) -> None:
        self.replay.setEnabled(row >= 0)
        self.export.setEnabled(row >= 0)

    def _emit_selected(self, signal) -> None:
        if self.takes.currentRow() >= 0:
            signal.emit(self.takes.currentRow())
