"""Recent projects, kept in the user's QSettings (never in a project)."""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMenu

from studio.project.store import project_file

KEY, LIMIT = "recent_projects", 8


class RecentProjects:
    """The last opened project folders, newest first, and the "Open Recent" menu that lists them."""

    def __init__(self, settings: QSettings, menu: QMenu, open_project: Callable[[Path], object]):
        self.settings, self.menu, self.open_project = settings, menu, open_project
        menu.aboutToShow.connect(self.fill)

    def folders(self) -> list[str]:
        value = self.settings.value(KEY, [])
        return [value] if isinstance(value, str) else list(value or [])

    def remember(self, folder: Path) -> None:
        entry = str(Path(folder).absolute())
        self.settings.setValue(KEY, ([entry] + [p for p in self.folders() if p != entry])[:LIMIT])

    def fill(self) -> None:
        """One action per folder (disabled where the project is gone)."""
        self.menu.clear()
        for path in self.folders():
            action = self.menu.addAction(path)
            action.setEnabled(project_file(path).is_file())
            action.triggered.connect(lambda checked=False, p=path: self.open_project(Path(p)))
        if self.menu.isEmpty():
            self.menu.addAction("(none)").setEnabled(False)
