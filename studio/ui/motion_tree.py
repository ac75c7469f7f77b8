"""The motion list's tree: the project's motions grouped by the model that uses them. Rows are
dragged onto groups and renamed in place; the tree only reports those gestures (`dropped`,
`rename_requested`), the panel turns them into commands, and the tree refills from the document."""
from __future__ import annotations

import json

from PySide6.QtCore import QMimeData, QSignalBlocker, Qt, QTimer, Signal
from PySide6.QtGui import QDropEvent, QFont
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QStyledItemDelegate, QTreeWidget, QTreeWidgetItem

ID_ROLE = Qt.ItemDataRole.UserRole
"""A motion row's motion id."""
GROUP_ROLE = Qt.ItemDataRole.UserRole + 1
"""A group's key: ("pose", None), ("action", model name) or ("unused", None)."""
POSE, ACTION, UNUSED = "pose", "action", "unused"
MIME_TYPE = "application/x-studio-motions"
"""What a drag of rows carries: JSON {"motions": [ids], "sources": [group keys]}."""


def _counted(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def motion_groups(project) -> list[tuple[tuple[str, str | None], str, list[str]]]:
    """(group key, title, motion ids): the pose model, each action model, then the unused motions;
    each title says how many examples (poses, examples, motions) the group holds."""
    poses = project.pose_model.examples
    posed = list(dict.fromkeys(e.motion for e in poses))
    groups = [((POSE, None), f"Pose model · {_counted(len(poses), 'pose')}", posed)]
    groups += [((ACTION, m.name), f"Action: {m.name} · {_counted(len(m.examples), 'example')}", list(m.examples))
               for m in project.action_models]
    used = {i for _, _, ids in groups for i in ids}
    unused = [c.id for c in project.motions if c.id not in used]
    return groups + [((UNUSED, None), f"Unused · {_counted(len(unused), 'motion')}", unused)]


class _NameDelegate(QStyledItemDelegate):
    """Edits a motion id or a model name in place; the edit becomes a request, never a write."""

    def __init__(self, tree: MotionTree):
        super().__init__(tree)
        self.tree = tree

    def setEditorData(self, editor, index) -> None:
        editor.setText(self.tree.name_of(self.tree.itemFromIndex(index)) or "")

    def setModelData(self, editor, model, index) -> None:
        item = self.tree.itemFromIndex(index)
        old, new = self.tree.name_of(item), editor.text().strip()
        if new and new != old:
            key = (ACTION, old) if item.data(0, GROUP_ROLE) else ("motion", old)
            QTimer.singleShot(0, lambda: self.tree.rename_requested.emit(key, old, new))  # after the editor closes


class MotionTree(QTreeWidget):
    """Rows: motions (several may be selected, the current one is shown); groups: the models.

    dropped(motion ids, target group key, source group keys): motions dragged onto a group.
    rename_requested(("motion", id) or ("action", name), old, new): an in-place edit was committed.
    """

    dropped = Signal(list, tuple, list)
    rename_requested = Signal(tuple, str, str)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setHeaderLabels(["motion", "frames", "key"])
        self.setRootIsDecorated(True)
        self.setUniformRowHeights(True)
        self.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.setDragDropMode(QAbstractItemView.DragDropMode.DragDrop)
        self.setDefaultDropAction(Qt.DropAction.CopyAction)
        self.setEditTriggers(QAbstractItemView.EditTrigger.EditKeyPressed
                             | QAbstractItemView.EditTrigger.DoubleClicked)
        self.setItemDelegateForColumn(0, _NameDelegate(self))
        self.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.setToolTip("The motions by the model using them: select several with Ctrl or Shift, drag them "
                        "onto a group to add them there, right-click for more")
        header = self.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)  # long ids elide, frames and key stay
        for column, label in ((1, "frames"), (2, "key")):  # wide enough for 5 digits and the label, always:
            header.setSectionResizeMode(column, QHeaderView.ResizeMode.Fixed)  # (to contents sees only rows shown)
            digits = self.fontMetrics().horizontalAdvance("00000")
            header.resizeSection(column, max(digits, header.fontMetrics().horizontalAdvance(label)) + 14)
        self._shown: list | None = None

    # --- filling --------------------------------------------------------------------------------

    def fill(self, project, missing: set[str] = frozenset()) -> None:
        """Show the project's groups (only when they changed: a refill loses the scroll position).
        ``missing``: ids of motions whose file is not found, shown struck through."""
        groups = motion_groups(project) if project is not None else []
        shown = [(key, title, [self._row(project, i, i in missing) for i in ids]) for key, title, ids in groups]
        if shown == self._shown:
            return
        self._shown = shown
        current = self.currentItem()
        current_id = current.data(0, ID_ROLE) if current is not None else None
        with QSignalBlocker(self):
            self.clear()
            for key, title, rows in shown:
                self._add_group(key, title, rows)
            if current_id is not None and self.item(current_id) is not None:
                self.setCurrentItem(self.item(current_id))

    @staticmethod
    def _row(project, motion_id: str, missing: bool) -> tuple:
        clip = project.motion(motion_id)
        return motion_id, clip.trim, clip.key_frame, clip.path, clip.label, missing

    def _add_group(self, key, title: str, rows) -> None:
        group = QTreeWidgetItem(self, [title])
        group.setFirstColumnSpanned(True)  # the count is in the title, never read as frames
        group.setData(0, GROUP_ROLE, key)
        flags = Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsDropEnabled
        if key[0] == ACTION:
            flags |= Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEditable
        group.setFlags(flags)
        font = QFont(group.font(0))
        font.setBold(True)
        group.setFont(0, font)
        group.setToolTip(0, _group_tip(key, len(rows)))
        for motion_id, (start, stop), key_frame, path, label, missing in rows:
            child = QTreeWidgetItem(group, [motion_id, str(stop - start), "" if key_frame is None else str(key_frame)])
            child.setData(0, ID_ROLE, motion_id)
            child.setFlags(Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsDragEnabled
                           | Qt.ItemFlag.ItemIsEditable)
            tip = f"{motion_id}\n{path}" + (f"\n{label}" if label else "")
            if missing:
                child.setForeground(0, Qt.GlobalColor.red)
                font = QFont(child.font(0))
                font.setStrikeOut(True)
                child.setFont(0, font)
                tip += "\nfile not found: right-click ▸ Locate…"
            child.setToolTip(0, tip + "\nF2 or double-click renames it")
            child.setToolTip(1, "frames in the trim range")
            child.setToolTip(2, "frame of the primary key pose")
        group.setExpanded(True)

    # --- queries ------------------------------------------------------------------------------

    def item(self, motion_id: str, group: int = 0) -> QTreeWidgetItem | None:
        """The ``group``-th row showing ``motion_id`` (a motion can be in several groups)."""
        rows = [row for g in self.groups() for row in _children(g) if row.data(0, ID_ROLE) == motion_id]
        return rows[group] if group < len(rows) else None

    def groups(self) -> list[QTreeWidgetItem]:
        return [self.topLevelItem(i) for i in range(self.topLevelItemCount())]

    def group_item(self, key: tuple) -> QTreeWidgetItem | None:
        return next((g for g in self.groups() if g.data(0, GROUP_ROLE) == key), None)

    @staticmethod
    def group_of(item: QTreeWidgetItem | None) -> tuple | None:
        """The key of the group a row (or a group) belongs to."""
        if item is None:
            return None
        while item.parent() is not None:
            item = item.parent()
        return item.data(0, GROUP_ROLE)

    @staticmethod
    def name_of(item: QTreeWidgetItem | None) -> str | None:
        """A row's motion id or an action group's model name."""
        if item is None:
            return None
        key = item.data(0, GROUP_ROLE)
        return key[1] if key is not None else item.data(0, ID_ROLE)

    def selected_motions(self) -> list[str]:
        """The selected rows' motion ids, in list order, each once."""
        rows = [row for g in self.groups() for row in _children(g) if row.isSelected()]
        return list(dict.fromkeys(row.data(0, ID_ROLE) for row in rows))

    # --- drags and drops ----------------------------------------------------------------------

    def mimeTypes(self) -> list[str]:
        return [MIME_TYPE]

    def mimeData(self, items) -> QMimeData:
        """The dragged rows' motion ids and the groups they come from."""
        rows = [item for item in items if item.parent() is not None]
        payload = {"motions": list(dict.fromkeys(row.data(0, ID_ROLE) for row in rows)),
                   "sources": [list(k) for k in dict.fromkeys(self.group_of(row) for row in rows)]}
        data = QMimeData()
        data.setData(MIME_TYPE, json.dumps(payload).encode())
        return data

    def _drop(self, event) -> tuple[list[str], tuple, list[tuple]] | None:
        """(motion ids, target group, source groups) of a drag over the tree, None where it cannot land."""
        if not event.mimeData().hasFormat(MIME_TYPE):
            return None
        payload = json.loads(bytes(event.mimeData().data(MIME_TYPE)).decode())
        target = self.group_of(self.itemAt(event.position().toPoint()))
        sources = [tuple(k) for k in payload["sources"]]
        if target is None or target in sources or not payload["motions"]:
            return None
        return payload["motions"], target, sources

    def dragMoveEvent(self, event) -> None:
        super().dragMoveEvent(event)  # autoscroll and the drop indicator
        if self._drop(event) is None:
            event.ignore()
        else:
            event.setDropAction(Qt.DropAction.CopyAction)
            event.accept()

    def dropEvent(self, event: QDropEvent) -> None:
        """Report the drop; nothing moves here (the document decides, then the tree refills)."""
        drop = self._drop(event)
        if drop is None:
            event.ignore()
            return
        event.setDropAction(Qt.DropAction.CopyAction)
        event.accept()
        QTimer.singleShot(0, lambda: self.dropped.emit(*drop))  # after the drag returns


def _children(group: QTreeWidgetItem) -> list[QTreeWidgetItem]:
    return [group.child(i) for i in range(group.childCount())]


def _group_tip(key: tuple, count: int) -> str:
    kind, name = key
    if kind == POSE:
        return "Motions with example poses of the pose model; drop motions here to add a pose"
    if kind == ACTION:
        return (f"Examples of the action model {name!r} ({count} of 2–5); drop motions here to add them. "
                "F2 or double-click renames the model")
    return "Motions no model uses; drop examples here to take them out of their model"
