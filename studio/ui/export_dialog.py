"""Export a take: where to, at what frame rate, on which skeleton (one row per option, so more can join)."""
from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLineEdit,
    QPushButton,
    QWidget,
)


class ExportDialog(QDialog):
    """`path`, `fps` and `target` once accepted; OK is enabled while a file name is given."""

    def __init__(self, name: str, fps: float, parent=None):
        super().__init__(parent)
        self.setWindowTitle(f"Export {name}")
        self.setMinimumWidth(560)
        self.file = QLineEdit(str(Path.home() / Path(name).name))
        self.file.setToolTip("The BVH file to write")
        self.rate = QDoubleSpinBox()
        self.rate.setRange(1.0, 1000.0)
        self.rate.setDecimals(2)
        self.rate.setSuffix(" fps")
        self.rate.setValue(fps)
        self.rate.setToolTip("One frame every 1/N s of the performance's real time; the default is the "
                             "project's capture rate")
        self.rig = QLineEdit()
        self.rig.setPlaceholderText("the character's own")
        self.rig.setToolTip("A BVH file of another rig (CMU, Mixamo, 3ds Max…): the take is mapped onto its "
                            "skeleton by joint roles, in its proportions, channel orders and units, feet on the floor")
        self.form = QFormLayout(self)
        self.form.addRow("File", with_browse(self.file, self._browse))
        self.form.addRow("Frame rate", self.rate)
        self.form.addRow("Skeleton", with_browse(self.rig, self._browse_rig))
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.form.addRow(self.buttons)
        self.file.textChanged.connect(self._on_file_changed)
        self._on_file_changed(self.file.text())

    @property
    def path(self) -> Path:
        return Path(self.file.text()).expanduser()

    @property
    def fps(self) -> float:
        return self.rate.value()

    @property
    def target(self) -> Path | None:
        """The rig to play the take on (a BVH file), None for the character's own skeleton."""
        return Path(self.rig.text()).expanduser() if self.rig.text().strip() else None

    def _browse_rig(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Export onto the skeleton of", self.rig.text(),
                                              "BVH (*.bvh *.BVH)")
        if path:
            self.rig.setText(path)

    def _browse(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self, "Export take", self.file.text(), "BVH (*.bvh)")
        if path:
            self.file.setText(path)

    def _on_file_changed(self, text: str) -> None:
        self.buttons.button(QDialogButtonBox.StandardButton.Ok).setEnabled(bool(text.strip()))


def with_browse(line: QLineEdit, browse) -> QWidget:
    """A file name's line edit with its Browse… button, as one form field."""
    button = QPushButton("Browse…")
    button.setToolTip("Choose the file in a dialog")
    button.clicked.connect(browse)
    row = QHBoxLayout()
    row.setContentsMargins(0, 0, 0, 0)
    row.addWidget(line, 1)
    row.addWidget(button)
    field = QWidget()
    field.setLayout(row)
    return field
