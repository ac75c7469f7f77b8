"""The Qt application: create it, open a project, show the main window."""
from __future__ import annotations

import sys
from pathlib import Path

from PySide6.QtCore import QCoreApplication, Qt
from PySide6.QtWidgets import QApplication


def application() -> QApplication:
    """The one QApplication, created with GL contexts shared (pyqtgraph keeps shaders per class)."""
    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QApplication.instance() or QApplication(sys.argv)
    app.setApplicationName("studio")
    app.setOrganizationName("studio")
    app.setDesktopFileName("studio")  # resources/studio.desktop: the desktop shows its name and icon
    return app


def run(project: Path) -> int:
    """Start the GUI on `project` and return the exit code."""
    app = application()
    from .main_window import MainWindow

    window = MainWindow()
    window.show()  # at once: the project's models build in the background, with progress below
    app.processEvents()
    window.open_project(Path(project))
    return app.exec()
