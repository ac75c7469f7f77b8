"""The main window: the project editor and the performance stage as tabs around one project."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtWidgets import QMainWindow, QMessageBox, QTabWidget

from studio.project import load_project

from .viewport import SkeletonView


class MainWindow(QMainWindow):
    """Holds the open project and its built models; the tabs show and edit them."""

    def __init__(self):
        super().__init__()
        self.project = None
        self.built = None
        self.tabs = QTabWidget()
        self.setCentralWidget(self.tabs)
        self.viewport = SkeletonView()
        self.tabs.addTab(self.viewport, "Character")
        self.figure = None
        self.resize(1280, 800)

    def open_project(self, path: Path) -> bool:
        """Load and build a project; on failure say why and keep what was open."""
        try:
            project = load_project(path)
            built = project.build()
        except (ValueError, OSError) as error:
            QMessageBox.critical(self, "Cannot open project", f"{path}\n\n{error}")
            return False
        self.project, self.built = project, built
        self.setWindowTitle(f"studio — {project.name}")
        if self.figure is None:
            self.figure = self.viewport.add_figure(built.character.skeleton.parents, hidden=built.features.ancestors)
        self.figure.set_pose(built.pose.synthesize(np.zeros(built.pose.k)).global_positions)
        return True
