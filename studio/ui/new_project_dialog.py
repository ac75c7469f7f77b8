"""File ▸ New Project: the folder to create the project in, typed or browsed to. It may not exist yet
(it is made); it says at once why a folder cannot take a project (`new_project_problem`), and OK
waits until one can."""
from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import QDialog, QDialogButtonBox, QFileDialog, QFormLayout, QLabel, QLineEdit

from studio.project.new_folder import new_project_problem

from .export_dialog import with_browse

PROBLEM_STYLE = "color: #ff7a6a"


def free_folder(parent: Path, stem: str = "new-project") -> Path:
    """``parent/stem``, or ``stem-2``, ``stem-3``… when taken."""
    candidate, n = parent / stem, 1
    while candidate.exists():
        n += 1
        candidate = parent / f"{stem}-{n}"
    return candidate


class NewProjectDialog(QDialog):
    """`folder` once accepted; `status` says what OK will do, or why it cannot."""

    def __init__(self, parent=None, start: Path | None = None):
        super().__init__(parent)
        self.setWindowTitle("New project")
        self.setMinimumWidth(600)
        self.line = QLineEdit(str(start or free_folder(Path.home())))
        self.line.setToolTip("The project's folder: a new one (it is made) or an empty one")
        self.status = QLabel()
        self.status.setWordWrap(True)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        form = QFormLayout(self)
        form.addRow("Folder", with_browse(self.line, self._browse))
        form.addRow(self.status)
        form.addRow(self.buttons)
        self.line.textChanged.connect(self._check)
        self._check()

    @property
    def folder(self) -> Path:
        return Path(self.line.text().strip()).expanduser().absolute()

    def _browse(self) -> None:
        """Pick a folder: an empty one is taken as it is, another gets a new folder of this name inside."""
        chosen = QFileDialog.getExistingDirectory(self, "Where the new project goes", str(self.folder.parent))
        if chosen:
            chosen = Path(chosen)
            self.line.setText(str(chosen if not any(chosen.iterdir()) else free_folder(chosen, self.folder.name)))

    def _check(self) -> None:
        problem = new_project_problem(self.folder) if self.line.text().strip() else "Name the project's folder"
        if problem is None:
            made = "Uses the empty folder" if self.folder.is_dir() else "Makes the folder"
            self.status.setText(f"{made} {self.folder}")
        else:
            self.status.setText(problem)
        self.status.setStyleSheet(PROBLEM_STYLE if problem else "")
        self.buttons.button(QDialogButtonBox.StandardButton.Ok).setEnabled(problem is None)


def ask_new_project_folder(parent) -> Path | None:
    """The folder the user accepts in a `NewProjectDialog`, None when cancelled."""
    dialog = NewProjectDialog(parent)
    return dialog.folder if dialog.exec() == QDialog.DialogCode.Accepted else None
