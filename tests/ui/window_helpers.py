"""Fixtures for the main-window tests: a writable copy of the small project, recorded dialogs, a
window with its own QSettings file. Import the fixtures into a test module to use them."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QFileDialog, QMessageBox

from studio.ui.main_window import MainWindow

DEMO = Path(__file__).resolve().parents[2] / "projects" / "demo"
Button = QMessageBox.StandardButton


class Dialogs:
    """Stands in for the modal dialogs: records errors and questions, answers from `answers`
    (then Discard to "Unsaved changes", No to anything else), returns `files` from file dialogs."""

    def __init__(self):
        self.errors: list[tuple[str, str]] = []
        self.questions: list[tuple[str, str]] = []
        self.answers: list = []
        self.files: list[str] = []
        self.folder = ""

    def critical(self, parent, title, text, *args, **kwargs):
        self.errors.append((title, text))
        return Button.Ok

    def question(self, parent, title, text, *args, **kwargs):
        self.questions.append((title, text))
        if self.answers:
            return self.answers.pop(0)
        return Button.Discard if title == "Unsaved changes" else Button.No


@pytest.fixture
def dialogs(monkeypatch) -> Dialogs:
    stub = Dialogs()
    monkeypatch.setattr(QMessageBox, "critical", stub.critical)
    monkeypatch.setattr(QMessageBox, "question", stub.question)
    monkeypatch.setattr(QFileDialog, "getOpenFileNames", lambda *a, **k: (list(stub.files), ""))
    monkeypatch.setattr(QFileDialog, "getExistingDirectory", lambda *a, **k: stub.folder)
    monkeypatch.setattr("studio.ui.main_window.ask_new_project_folder",
                        lambda parent: Path(stub.folder) if stub.folder else None)  # File ▸ New Project's dialog
    return stub


@pytest.fixture
def folder(small_project, tmp_path) -> Path:
    """project.json of the small project copied to a folder at the same depth (its relative motion
    paths still resolve), so tests may save and autosave there."""
    shutil.copy(small_project / "project.json", tmp_path / "project.json")
    return tmp_path


@pytest.fixture
def demo_or_small(small_project) -> Path:
    """projects/demo when it exists, else the small project (both opened read-only)."""
    return DEMO if (DEMO / "project.json").is_file() else small_project


@pytest.fixture
def settings_file(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("settings") / "studio.ini"


@pytest.fixture
def window(qtbot, dialogs, settings_file) -> MainWindow:
    """A main window, not shown (tests that draw show it)."""
    window = MainWindow(QSettings(str(settings_file), QSettings.Format.IniFormat))
    qtbot.addWidget(window)
    return window


def open_built(qtbot, window: MainWindow, path: Path) -> bool:
    """Open a project as File ▸ Open does, then wait for the models it builds in the background."""
    opened = window.open_project(path)
    qtbot.waitUntil(lambda: not window.context.builder.building, timeout=30000)
    return opened


def show_active(qtbot, window, size=(1500, 950)):
    """Show ``window`` at ``size`` and make it the active window, so that its shortcuts reach it."""
    window.resize(*size)
    window.show()
    window.activateWindow()
    qtbot.waitActive(window)
    return window


@pytest.fixture
def shown(qtbot, window) -> MainWindow:
    """The main window, shown and active."""
    return show_active(qtbot, window)
