"""One QAction the way the window's menus want it: text, tooltip and status tip, an optional shortcut,
and a slot called without the checked flag."""
from __future__ import annotations

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction, QKeySequence


def make_action(parent: QObject, text: str, slot, key: str | None, tip: str) -> QAction:
    action = QAction(text, parent)
    action.setToolTip(tip)
    action.setStatusTip(tip)
    if key is not None:
        action.setShortcut(QKeySequence(key))
    action.triggered.connect(lambda checked=False: slot())
    return action
