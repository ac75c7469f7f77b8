"""The open project shared by every tab: the document, its undo stack and its built models."""
from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QObject, QTimer, Signal

from studio.project import Project, load_project
from studio.project.commands import Command
from studio.project.build import BuiltProject


class ProjectContext(QObject):
    """Tabs take a context in their constructor and follow its signals; edits go through `push`.

    project_opened: a (different) project is now open. built_changed: the models were rebuilt
    (`built` is the new BuiltProject). build_failed(message): the last rebuild failed; `built`
    keeps the last good models.
    """

    project_opened = Signal()
    built_changed = Signal()
    build_failed = Signal(str)

    REBUILD_DELAY_MS = 300

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self.project: Project | None = None
        self.built: BuiltProject | None = None
        self._rebuild_timer = QTimer(self, singleShot=True, interval=self.REBUILD_DELAY_MS)
        self._rebuild_timer.timeout.connect(self.rebuild)

    def open(self, path: Path) -> None:
        """Load and build the project at `path`; raises ValueError/OSError and keeps the old one."""
        project = load_project(path)
        built = project.build()
        self._disconnect()
        self.project, self.built = project, built
        project.changed.connect(self.schedule_rebuild)
        self.project_opened.emit()
        self.built_changed.emit()

    def push(self, command: Command) -> None:
        """Apply an edit (it will be undoable once the undo wrapper lands)."""
        command.redo()

    def schedule_rebuild(self, *args) -> None:
        """Rebuild the models shortly after the last of a burst of edits."""
        self._rebuild_timer.start()

    def rebuild(self) -> None:
        try:
            self.built = self.project.build()
        except (ValueError, OSError) as error:
            self.build_failed.emit(str(error))
            return
        self.built_changed.emit()

    def _disconnect(self) -> None:
        if self.project is not None:
            self.project.changed.disconnect(self.schedule_rebuild)
