"""Drags of marks: the value shown while the mouse moves is view state (`Previews`); the document
changes once, on release, through one command. Programmatic moves of a pyqtgraph item (a redraw, new
bounds) are not drags: only the item's own ``moving`` flag says a user holds it."""
from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

from PySide6.QtCore import QObject, Signal

from studio.project import commands

_NONE = object()


class Previews(QObject):
    """What drags show before they are pushed, by key (e.g. ``("trim", motion_id)``); never the document.

    changed(key): a preview was shown, moved or dropped.
    """

    changed = Signal(object)

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self._values: dict[Hashable, Any] = {}

    def get(self, key: Hashable, default: Any = None) -> Any:
        """The previewed value of ``key``, else ``default`` (what the document holds)."""
        return self._values.get(key, default)

    def show(self, key: Hashable, value: Any) -> None:
        if self._values.get(key, _NONE) != value:
            self._values[key] = value
            self.changed.emit(key)

    def drop(self, key: Hashable) -> Any:
        """Stop previewing ``key``; returns the value it showed (None when none)."""
        value = self._values.pop(key, _NONE)
        if value is _NONE:
            return None
        self.changed.emit(key)
        return value

    def clear(self) -> None:
        for key in list(self._values):
            self.drop(key)


class MarkDrag:
    """One draggable mark: `moved(value)` previews ``value`` under ``key()`` (taken at the first move),
    `finished()` pushes ``command(value)`` once when it differs from ``read()``, the document's value."""

    def __init__(self, context, key: Callable[[], Hashable], read: Callable[[], Any],
                 command: Callable[[Any], commands.Command]):
        self.context, self.key, self.read, self.command = context, key, read, command
        self._key: Hashable | None = None

    @property
    def active(self) -> bool:
        return self._key is not None

    def moved(self, value: Any) -> None:
        if self._key is None:
            self._key = self.key()
        self.context.previews.show(self._key, value)

    def finished(self) -> bool:
        """Push the previewed value; True when a command was pushed and taken."""
        if self._key is None:
            return False
        key, self._key = self._key, None
        value = self.context.previews.get(key)
        try:
            return value != self.read() and self.context.push(self.command(value))
        finally:
            self.context.previews.drop(key)
