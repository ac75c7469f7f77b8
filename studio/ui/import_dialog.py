"""The import dialog: shown when files of another skeleton are imported. Per file, whether it is
used as it is, mapped onto the character by its joint roles (role by role: the file's joint and the
character's, and the joints left out), or refused and why; a role's joint can be changed, which
checks the file again. OK imports the files that fit, as one undoable step."""
from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QListWidget,
    QSplitter,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from studio.motion.rig import ANCHORS
from studio.project import commands
from studio.project.fitting import listed
from studio.project.importing import FileCheck, import_motions

from .context import ProjectContext

AUTOMATIC = "(found)"
"""The role finder's choice, in a role's list of joints."""


def status(check: FileCheck) -> str:
    """One line: what becomes of the file."""
    if check.clip is None:
        return "refused"
    if check.fit is None or check.fit.mapping is None:
        return "the character's skeleton"
    return "mapped by joint roles"


class ImportDialog(QDialog):
    """The checked files of one import (`checks`); `accepted_checks()` are those to import, with their
    role fixes in their clips (`FileCheck.clip.joint_roles`). `rechecked(i)` after a role changed."""

    rechecked = Signal(int)

    def __init__(self, context: ProjectContext, checks: list[FileCheck], parent: QWidget | None = None,
                 ok_text: str | None = None):
        """ok_text: the OK button's label (default: "Import N motion(s)")."""
        super().__init__(parent)
        self.context, self.checks, self.ok_text = context, list(checks), ok_text
        self._overrides: dict[int, dict[str, str]] = {}  # role fixes of refused files, by index
        self.setWindowTitle("Import motions")
        self.resize(1000, 640)
        self.files = QListWidget()
        self.files.setToolTip("The files to import; select one to see how its joints map onto the character")
        self.summary = QLabel()
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.table = QTableWidget(0, 3)
        self.table.setHorizontalHeaderLabels(["Role", "Joint in the file", "Joint of the character"])
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        self.table.horizontalHeader().setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        self.table.verticalHeader().setVisible(False)
        self.table.setToolTip("Each joint role: the file's joint that plays it and the character's; fix a "
                              "wrong one in its menu")
        self.left_out = QLabel()
        self.left_out.setWordWrap(True)
        detail = QWidget()
        column = QVBoxLayout(detail)
        column.setContentsMargins(0, 0, 0, 0)
        column.addWidget(self.summary)
        column.addWidget(self.table, 1)  # the roles take the height; the joints left out are listed short
        column.addWidget(self.left_out)
        self.split = QSplitter()
        self.split.addWidget(self.files)
        self.split.addWidget(detail)
        self.split.setStretchFactor(1, 1)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(self.split, 1)
        row = QHBoxLayout()
        row.addStretch(1)
        row.addWidget(self.buttons)
        layout.addLayout(row)
        self.files.currentRowChanged.connect(self._show)
        self._fill_files()
        self.files.setCurrentRow(0)
        names = self.files.sizeHintForColumn(0) + 2 * self.files.frameWidth() + 4
        self.split.setSizes([min(names, self.width() // 2), self.width() - min(names, self.width() // 2)])

    def accepted_checks(self) -> list[FileCheck]:
        return [check for check in self.checks if check.clip is not None]

    def set_role(self, index: int, role: str, joint: str | None) -> None:
        """Play `role` by `joint` of file `index` (None: the automatic finder) and check it again."""
        check = self.checks[index]
        roles = dict(check.clip.joint_roles if check.clip is not None else self._overrides.get(index, {}))
        if joint is None:
            roles.pop(role, None)
        else:
            roles[role] = joint
        self._overrides[index] = roles
        [again] = import_motions(self.context.project, [check.path], overrides={check.path: roles}).checks
        self.checks[index] = again
        self._fill_files()
        self.files.setCurrentRow(index)
        self.rechecked.emit(index)

    # --- views ----------------------------------------------------------------------------------

    def _fill_files(self) -> None:
        row = self.files.currentRow()
        self.files.blockSignals(True)
        self.files.clear()
        for check in self.checks:
            self.files.addItem(f"{'✓' if check.clip is not None else '✗'} {Path(check.path).name} — {status(check)}")
        self.files.blockSignals(False)
        self.files.setCurrentRow(max(row, 0))
        accepted = len(self.accepted_checks())
        ok = self.buttons.button(QDialogButtonBox.StandardButton.Ok)
        ok.setText(self.ok_text or f"Import {accepted} motion(s)")
        ok.setEnabled(accepted > 0)

    def _show(self, index: int) -> None:
        self.table.setRowCount(0)
        self.left_out.clear()
        if index < 0:
            return
        check = self.checks[index]
        mapping = check.fit.mapping if check.fit is not None else None
        text = f"{check.path}\n{status(check).capitalize()}"
        if check.clip is None:
            text += f": {check.reason}"
        elif mapping is not None and check.fit.own:
            text += f" (not the character's own skeleton: {'; '.join(check.fit.own)})"
        self.summary.setText(text)
        if not check.joints:
            return
        fixed = check.clip.joint_roles if check.clip is not None else self._overrides.get(index, {})
        rows = {role: (source, target) for role, source, target in mapping.rows()} if mapping is not None else {}
        character = self.context.character
        roles = [r for r in ANCHORS if r != "chest" and (r in rows or (character and r in character.roles.index))]
        self.table.setRowCount(len(roles))
        for i, role in enumerate(roles):
            source, target = rows.get(role, (None, None))
            if target is None and character is not None and role in character.roles.index:
                target = character.skeleton.names[character.roles[role]]
            self.table.setItem(i, 0, QTableWidgetItem(role.replace("_", " ")))
            choice = QComboBox()
            choice.addItems([AUTOMATIC] + check.joints)
            choice.setCurrentText(fixed.get(role, AUTOMATIC))
            choice.setToolTip(f"found: {source or 'none'}")
            if role not in fixed and source is not None:
                choice.setItemText(0, f"{source} {AUTOMATIC}")
            choice.currentIndexChanged.connect(
                lambda k, r=role, c=choice: self.set_role(index, r, None if k == 0 else c.currentText()))
            self.table.setCellWidget(i, 1, choice)
            self.table.setItem(i, 2, QTableWidgetItem(target or "—"))
        if mapping is not None:
            out, rest = listed(mapping.left_out) or "nothing", listed(mapping.at_rest) or "none"
            self.left_out.setText(f"Left out of the file: {out}.\nThe character's joints kept at rest: {rest}.")
            self.left_out.setToolTip(f"Left out of the file: {', '.join(mapping.left_out) or 'nothing'}.\n"
                                     f"The character's joints kept at rest: {', '.join(mapping.at_rest) or 'none'}.")


def edit_roles(context: ProjectContext, motion_id: str, parent: QWidget | None = None) -> ImportDialog:
    """The dialog on an imported clip's file: its mapping onto the character, its roles to fix; OK
    stores the changed roles in the clip as one undoable step."""
    project = context.project
    clip = project.motion(motion_id)
    path = str(project.motion_path(motion_id))
    [check] = import_motions(project, [path], overrides={path: dict(clip.joint_roles)}).checks
    dialog = ImportDialog(context, [check], parent, ok_text="Apply")
    dialog.setWindowTitle(f"Joint roles of {motion_id}")

    def apply() -> None:
        new = dialog.checks[0].clip.joint_roles
        old = project.motion(motion_id).joint_roles
        steps = [commands.set_motion_joint_role(project, motion_id, role, new.get(role))
                 for role in sorted(set(old) | set(new)) if old.get(role) != new.get(role)]
        if steps:
            context.push(steps[0] if len(steps) == 1 else commands.Macro(f"Set joint roles of {motion_id}", steps))

    dialog.accepted.connect(apply)
    dialog.finished.connect(dialog.deleteLater)
    dialog.open()
    return dialog
