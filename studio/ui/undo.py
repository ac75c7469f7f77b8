"""The undo stack in Qt: a thin adapter over the Qt-free `studio.project.commands.UndoStack`.

The plain stack stays the one source of truth (its history, index and clean state); this object only
re-emits its changes as Qt signals and makes the Undo/Redo actions. A recovered autosave has no
history but differs from the file: `mark_modified` makes the state unclean until the next save.
"""
from __future__ import annotations

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QAction, QKeySequence

from studio.project.commands import Command, UndoStack


class QtUndoStack(QObject):
    """Qt signals and actions for an `UndoStack` (`stack`)."""

    index_changed = Signal(int)
    clean_changed = Signal(bool)
    can_undo_changed = Signal(bool)
    can_redo_changed = Signal(bool)
    undo_text_changed = Signal(str)
    redo_text_changed = Signal(str)

    def __init__(self, parent: QObject | None = None, stack: UndoStack | None = None):
        super().__init__(parent)
        self.stack = stack or UndoStack()
        self._modified = False
        self._clean_shown = True
        self.stack.index_changed.connect(self._on_index_changed)
        self.stack.clean_changed.connect(self._sync_clean)

    def push(self, command: Command) -> None:
        """Run and record ``command``; whatever it raises propagates and nothing is recorded."""
        self.stack.push(command)
        self._announce()  # a merge keeps the index but drops the redo history and renames the step

    def undo(self) -> None:
        self.stack.undo()

    def redo(self) -> None:
        self.stack.redo()

    def is_clean(self) -> bool:
        """True when the document matches the file on disk."""
        return self.stack.is_clean() and not self._modified

    def set_clean(self) -> None:
        """The document was saved."""
        self._modified = False
        self.stack.set_clean()
        self._sync_clean()

    def mark_modified(self) -> None:
        """The document differs from the file although no command says so (a recovered autosave)."""
        self._modified = True
        self._sync_clean()

    def clear(self) -> None:
        """Forget the history (a project was opened); the state counts as clean."""
        self._modified = False
        self.stack.clear()
        self._sync_clean()
        self._announce()

    def undo_action(self, parent: QObject) -> QAction:
        """An Undo action (Ctrl+Z) that follows the stack: enabled, and named after the command."""
        return self._action(parent, "Undo", QKeySequence.StandardKey.Undo, self.undo, self.stack.can_undo,
                            self.stack.undo_text, self.can_undo_changed, self.undo_text_changed)

    def redo_action(self, parent: QObject) -> QAction:
        """A Redo action (Ctrl+Shift+Z, and the platform's other redo keys)."""
        action = self._action(parent, "Redo", QKeySequence.StandardKey.Redo, self.redo, self.stack.can_redo,
                              self.stack.redo_text, self.can_redo_changed, self.redo_text_changed)
        keys = [QKeySequence("Ctrl+Shift+Z")]
        keys += [k for k in QKeySequence.keyBindings(QKeySequence.StandardKey.Redo) if k not in keys]
        action.setShortcuts(keys)
        return action

    def _action(self, parent, name, key, trigger, enabled, text, enabled_changed, text_changed) -> QAction:
        action = QAction(name, parent)
        action.setShortcut(key)
        action.triggered.connect(trigger)

        def refresh(*_):
            action.setEnabled(enabled())
            action.setText(f"{name} {text()}".strip())

        enabled_changed.connect(refresh)
        text_changed.connect(refresh)
        refresh()
        return action

    def _on_index_changed(self, index: int) -> None:
        self.index_changed.emit(index)
        self._announce()

    def _sync_clean(self, *_) -> None:
        if self.is_clean() != self._clean_shown:
            self._clean_shown = self.is_clean()
            self.clean_changed.emit(self._clean_shown)

    def _announce(self) -> None:
        self.can_undo_changed.emit(self.stack.can_undo())
        self.can_redo_changed.emit(self.stack.can_redo())
        self.undo_text_changed.emit(self.stack.undo_text())
        self.redo_text_changed.emit(self.stack.redo_text())
