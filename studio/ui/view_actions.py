"""View ▸ Frame Character (F) and View ▸ Stick Figures: the viewports' actions in the main window."""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence

from .display import display_options

STICKS_KEY = "view/stick_figures"


def add_view_actions(window) -> tuple[QAction, QAction]:
    """Add the two actions to `window.view_menu`; the stick-figure choice is kept in `window.settings`."""
    menu = window.view_menu
    frame = menu.addAction("&Frame Character")
    frame.setShortcut(QKeySequence(Qt.Key.Key_F))
    frame.setToolTip("Fill the current tab's view with the character")
    frame.triggered.connect(lambda: _frame_current(window))
    sticks = menu.addAction("&Stick Figures")
    sticks.setCheckable(True)
    sticks.setToolTip("Draw the characters as stick figures instead of shaded bodies")
    options = display_options()
    sticks.setChecked(window.settings.value(STICKS_KEY, False, type=bool))
    options.set_sticks(sticks.isChecked())
    sticks.toggled.connect(options.set_sticks)
    sticks.toggled.connect(lambda on: window.settings.setValue(STICKS_KEY, on))
    options.sticks_changed.connect(sticks.setChecked)
    menu.addSeparator()
    return frame, sticks


def _frame_current(window) -> None:
    frame = getattr(window.tabs.currentWidget(), "frame_character", None)
    if frame is not None:
        frame()
