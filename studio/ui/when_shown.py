"""Refreshing a view only when it can be seen: a tab the user is not looking at redraws when it is
shown, so opening a project or a rebuild does not pay for every tab at once."""
from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QEvent, QObject
from PySide6.QtWidgets import QWidget


class _OnShow(QObject):
    def __init__(self, widget: QWidget, refresh: Callable[[], None]):
        super().__init__(widget)
        self.widget, self.refresh, self.pending = widget, refresh, False
        widget.installEventFilter(self)

    def run(self, *_) -> None:
        """Refresh now when the widget is visible, or when its window is not shown at all (a view
        on its own, as in tests); else once, when it is next shown."""
        if self.widget.isVisible() or not self.widget.window().isVisible():
            self.pending = False
            self.refresh()
        else:
            self.pending = True

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Show and self.pending:
            self.pending = False
            self.refresh()
        return False


def when_shown(widget: QWidget, refresh: Callable[[], None]) -> Callable[..., None]:
    """A slot that runs `refresh()` (its arguments dropped) while `widget` is visible, and puts it
    off until it is shown while it is in a hidden tab of a shown window. (A bound method of a
    child of `widget`: Qt drops its connections when the widget goes.)"""
    return _OnShow(widget, refresh).run
