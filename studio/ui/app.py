"""The Qt application: create it, open a project, show the main window."""
from __future__ import annotations

import sys
from pathlib import Path

from PySide6.QtCore import QCoreApplication, Qt
from PySide6.QtWidgets import QApplication, QLabel, QMainWindow


def run(project: Path) -> int:
    """Start the GUI on `project` and return the exit code."""
    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QApplication.instance() or QApplication(sys.argv)
    window = QMainWindow()
    window.setWindowTitle(f"studio — {Path(project).name}")
    window.setCentralWidget(QLabel(f"Project: {project}"))
    window.resize(1280, 800)
    window.show()
    return app.exec()
