"""Autosave: the unsaved document goes to project.json.autosave shortly after each edit and on a
timer; the side file is removed once the document is clean again (saved, or undone to the save)."""
from __future__ import annotations

from PySide6.QtCore import QObject, QTimer, Signal

from studio.project.autosave import discard_autosave, write_autosave

from .context import ProjectContext


class Autosaver(QObject):
    """Writes the context's project beside its file while it has unsaved edits."""

    AFTER_EDIT_MS = 2000
    INTERVAL_MS = 60_000
    written = Signal(str)
    failed = Signal(str)

    def __init__(self, context: ProjectContext, parent: QObject | None = None):
        super().__init__(parent)
        self.context = context
        self._pending = False
        self.after_edit = QTimer(self, singleShot=True, interval=self.AFTER_EDIT_MS)
        self.after_edit.timeout.connect(self.write)
        self.interval = QTimer(self, interval=self.INTERVAL_MS)
        self.interval.timeout.connect(self.write)
        self.interval.start()
        context.project_changed.connect(self._on_changed)
        context.undo.clean_changed.connect(self._on_clean_changed)
        context.project_opened.connect(self._on_opened)

    def write(self) -> None:
        """Write the side file now if there are edits since the last one (and the document is unsaved)."""
        project = self.context.project
        if not self._pending or project is None or self.context.undo.is_clean():
            return
        try:
            file = write_autosave(project)
        except OSError as error:
            self.failed.emit(f"autosave failed: {error}")
            return
        self._pending = False
        self.written.emit(str(file))

    def _on_changed(self) -> None:
        self._pending = True
        self.after_edit.start()

    def _on_opened(self) -> None:
        self._pending = not self.context.undo.is_clean()  # a recovered document is written again
        self.after_edit.stop()

    def _on_clean_changed(self, clean: bool) -> None:
        if clean and self.context.project is not None:
            self._pending = False
            discard_autosave(self.context.project.folder)
