"""View preferences shared by every viewport: the body or stick figures (View ▸ Stick Figures)."""
from __future__ import annotations

from PySide6.QtCore import QObject, Signal


class DisplayOptions(QObject):
    """How the character is drawn in all views; `sticks_changed(bool)` when that changes."""

    sticks_changed = Signal(bool)

    def __init__(self):
        super().__init__()
        self.sticks = False

    def set_sticks(self, sticks: bool) -> None:
        if sticks != self.sticks:
            self.sticks = sticks
            self.sticks_changed.emit(sticks)


_OPTIONS: list[DisplayOptions] = []


def display_options() -> DisplayOptions:
    """The application's one set of display options."""
    if not _OPTIONS:
        _OPTIONS.append(DisplayOptions())
    return _OPTIONS[0]
