"""Qt test set-up: Xvfb (pytest-xvfb) with the xcb platform so GL views render; shared GL contexts."""
from __future__ import annotations

import os

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "xcb")


@pytest.fixture(scope="session")
def qapp_cls():
    from PySide6.QtCore import QCoreApplication, Qt
    from PySide6.QtWidgets import QApplication

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    return QApplication


@pytest.fixture(autouse=True)
def user_data(tmp_path, monkeypatch):
    """The user's data folder (where the demo is copied to be opened) in the test's temporary folder,
    never the real one: Qt's application data location follows XDG_DATA_HOME."""
    folder = tmp_path / "user-data"
    monkeypatch.setenv("XDG_DATA_HOME", str(folder))
    return folder
