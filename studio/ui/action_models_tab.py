"""The Action models tab: the project's action models in a list (rename in place, delete), the chosen
one shown by an `ActionModelTab`. New models come from the motion list's selection."""
from __future__ import annotations

from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtWidgets import QHBoxLayout, QLabel, QListWidget, QListWidgetItem, QPushButton, QVBoxLayout, QWidget

from studio.project import commands

from .action_tab import ActionModelTab
from .context import ProjectContext

EMPTY = ("No action models yet: select 2–5 motions in the motion list, then New model "
         "(or right-click ▸ New Action Model from Selection).")


class ActionModelsTab(QWidget):
    """The list of action models and the chosen one's view; every edit is a command."""

    def __init__(self, context: ProjectContext, parent=None):
        super().__init__(parent)
        self.context = context
        self.models = QListWidget()
        self.models.setMaximumWidth(170)
        self.models.setToolTip("The action models; double-click or F2 renames one")
        self.models.setEditTriggers(QListWidget.EditTrigger.DoubleClicked | QListWidget.EditTrigger.EditKeyPressed)
        self.rename_button = QPushButton("Rename")
        self.rename_button.setToolTip("Rename the chosen action model (F2 in the list)")
        self.delete_button = QPushButton("Delete")
        self.delete_button.setToolTip("Delete the chosen action model; its motions stay in the project (undo: Ctrl+Z)")
        self.empty = QLabel(EMPTY)
        self.empty.setWordWrap(True)
        self.view = ActionModelTab(context, "")
        column = QVBoxLayout()
        column.addWidget(self.models, 1)
        column.addWidget(self.rename_button)
        column.addWidget(self.delete_button)
        layout = QHBoxLayout(self)
        layout.addLayout(column)
        layout.addWidget(self.empty, 1)
        layout.addWidget(self.view, 1)
        self.models.currentTextChanged.connect(self._on_chosen)
        self.models.itemChanged.connect(self._on_renamed)
        self.rename_button.clicked.connect(lambda: self.models.editItem(self.models.currentItem()))
        self.delete_button.clicked.connect(self._on_delete)
        for signal in (context.project_opened, context.project_changed, context.built_changed):
            signal.connect(self._on_models_changed)
        self._on_models_changed()

    def _names(self) -> list[str]:
        return [] if self.context.project is None else [spec.name for spec in self.context.project.action_models]

    def _on_models_changed(self) -> None:
        """Follow added, removed and renamed models, keeping the chosen one (or its row)."""
        names = self._names()
        if names != [self.models.item(i).text() for i in range(self.models.count())]:
            current, row = self.view.model_name, self.models.currentRow()
            row = names.index(current) if current in names else min(max(row, 0), len(names) - 1)
            with QSignalBlocker(self.models):
                self.models.clear()
                for name in names:
                    item = QListWidgetItem(name, self.models)
                    item.setFlags(item.flags() | Qt.ItemFlag.ItemIsEditable)
                self.models.setCurrentRow(row)
        row = self.models.currentRow()
        if row >= 0 and names[row] != self.view.model_name:
            self.view.set_model_name(names[row])
        for widget in (self.rename_button, self.delete_button):
            widget.setEnabled(row >= 0)
        self.empty.setVisible(not names)
        self.view.setVisible(bool(names))

    def _on_chosen(self, name: str) -> None:
        if name:
            self.view.set_model_name(name)

    def _on_renamed(self, item: QListWidgetItem) -> None:
        old, new = self._names()[self.models.row(item)], item.text().strip()
        if new != old and not (new and self.context.push(commands.rename_action_model(self.context.project, old, new))):
            with QSignalBlocker(self.models):
                item.setText(old)  # refused (empty, or the name is taken): the status bar says why

    def _on_delete(self) -> None:
        row = self.models.currentRow()
        if row >= 0:
            self.context.push(commands.remove_action_model(self.context.project, self._names()[row]))
