"""The motion panel: the project's motions grouped by the model that uses them, and the author's
marks of the selected one (base foot, body orientation, pose examples). Every edit is a command."""
from __future__ import annotations

import math

from PySide6.QtCore import QSignalBlocker, Qt, Signal
from PySide6.QtWidgets import (QButtonGroup, QCheckBox, QDial, QFormLayout, QGroupBox, QHBoxLayout, QHeaderView,
                               QPushButton, QRadioButton, QSpinBox, QTreeWidget, QTreeWidgetItem, QVBoxLayout,
                               QWidget)

from studio.model.character import facing_yaw
from studio.motion.bvh import BVHError
from studio.project import ProjectError, commands

from .context import ProjectContext
from .drag import MarkDrag

ID_ROLE = Qt.ItemDataRole.UserRole


def motion_groups(project) -> list[tuple[str, list[str]]]:
    """(group title, motion ids): the pose model, each action model, then the unused motions."""
    posed = list(dict.fromkeys(e.motion for e in project.pose_model.examples))
    groups = [("Pose model", posed)] + [(f"Action: {m.name}", list(m.examples)) for m in project.action_models]
    used = {i for _, ids in groups for i in ids}
    return groups + [("Unused", [c.id for c in project.motions if c.id not in used])]


class OrientationBox(QWidget):
    """Body orientation of a motion: automatic, or a manual yaw in degrees (spin box and dial)."""

    def __init__(self, context: ProjectContext, parent: QWidget | None = None):
        super().__init__(parent)
        self.context = context
        self.auto = QCheckBox("automatic")
        self.angle = QSpinBox(minimum=-180, maximum=180, suffix="°", wrapping=True)
        self.angle.setToolTip("Facing yaw: 0° = +Z, positive toward +X")
        self.dial = QDial(minimum=-180, maximum=180, wrapping=True, notchesVisible=True)
        self.dial.setFixedSize(64, 64)
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        for widget in (self.auto, self.angle, self.dial):
            row.addWidget(widget)
        self.drag = MarkDrag(context, lambda: ("orientation", self.motion_id), self._read,
                             lambda new: commands.set_orientation(context.project, self.motion_id, new))
        self.auto.toggled.connect(self._on_auto_toggled)
        self.angle.valueChanged.connect(self._on_angle)
        self.dial.valueChanged.connect(self._on_dial)
        self.dial.sliderReleased.connect(self.drag.finished)

    @property
    def motion_id(self) -> str | None:
        return self.context.current_motion

    def show_clip(self, clip) -> None:
        """Show the clip's orientation (the automatic estimate, disabled, when it is "auto")."""
        auto = clip.orientation == "auto"
        value = self.estimate(clip) if auto else float(clip.orientation)
        with QSignalBlocker(self.auto), QSignalBlocker(self.angle), QSignalBlocker(self.dial):
            self.auto.setChecked(auto)
            self.angle.setValue(round(value))
            if not self.dial.isSliderDown():
                self.dial.setValue(round(value))
        self.angle.setEnabled(not auto)
        self.dial.setEnabled(not auto)

    def estimate(self, clip) -> float:
        """The automatic body orientation at the trim start, degrees."""
        character = self.context.character
        try:
            positions = self.context.positions(clip.id)[clip.trim[0]]
        except (BVHError, OSError, IndexError):
            return 0.0
        return math.degrees(facing_yaw(character, positions))

    def _read(self):
        return self.context.project.motion(self.motion_id).orientation

    def _on_auto_toggled(self, auto: bool) -> None:
        value = "auto" if auto else float(self.angle.value())
        self.context.push(commands.set_orientation(self.context.project, self.motion_id, value))

    def _on_angle(self, value: int) -> None:
        self.context.push(commands.set_orientation(self.context.project, self.motion_id, float(value)))

    def _on_dial(self, value: int) -> None:
        if self.dial.isSliderDown():
            self.drag.moved(float(value))  # the arrow follows; pushed once on release
            with QSignalBlocker(self.angle):
                self.angle.setValue(value)
        else:
            self._on_angle(value)  # wheel and keys: one merged step per motion


class MotionPanel(QWidget):
    """Lists the motions by the model using them; selecting one shows it in the context."""

    import_requested = Signal()

    def __init__(self, context: ProjectContext, parent: QWidget | None = None):
        super().__init__(parent)
        self.context = context
        self.tree = QTreeWidget()
        self.tree.setHeaderLabels(["motion", "frames", "key"])
        self.tree.setRootIsDecorated(True)
        self.tree.setUniformRowHeights(True)
        header = self.tree.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)  # long ids elide, frames and key stay
        for column in (1, 2):
            header.setSectionResizeMode(column, QHeaderView.ResizeMode.ResizeToContents)
        self.import_button = QPushButton("Import motions…")
        self.remove_button = QPushButton("Remove")
        self.remove_button.setToolTip("Remove the motion, its pose examples and its place in action models")
        buttons = QHBoxLayout()
        buttons.addWidget(self.import_button)
        buttons.addWidget(self.remove_button)

        self.marks = QGroupBox("Selected motion")
        self.left = QRadioButton("left")
        self.right = QRadioButton("right")
        self.foot = QButtonGroup(self)
        for button in (self.left, self.right):
            self.foot.addButton(button)
        feet = QHBoxLayout()
        feet.addWidget(self.left)
        feet.addWidget(self.right)
        feet.addStretch(1)
        self.orientation = OrientationBox(context)
        self.add_pose_button = QPushButton("Add current frame as pose example")
        form = QFormLayout(self.marks)
        form.addRow("Base foot", feet)
        form.addRow("Orientation", self.orientation)
        form.addRow(self.add_pose_button)

        layout = QVBoxLayout(self)
        layout.addLayout(buttons)
        layout.addWidget(self.tree, 1)
        layout.addWidget(self.marks)

        self._groups: list | None = None
        self.tree.currentItemChanged.connect(self._on_current_item)
        self.import_button.clicked.connect(self.import_requested)
        self.remove_button.clicked.connect(self._on_remove)
        self.foot.buttonClicked.connect(self._on_foot)
        self.add_pose_button.clicked.connect(self._on_add_pose)
        context.project_opened.connect(self._on_project_opened)
        context.project_changed.connect(self.refresh)
        context.motion_selected.connect(lambda _: self.refresh())
        context.frame_changed.connect(lambda _: self._refresh_add_pose())
        self.refresh()

    def item(self, motion_id: str, group: int = 0) -> QTreeWidgetItem | None:
        """The ``group``-th row showing ``motion_id`` (a motion can be in several groups)."""
        rows = [it for g in range(self.tree.topLevelItemCount()) for it in self._children(self.tree.topLevelItem(g))
                if it.data(0, ID_ROLE) == motion_id]
        return rows[group] if group < len(rows) else None

    @staticmethod
    def _children(group: QTreeWidgetItem) -> list[QTreeWidgetItem]:
        return [group.child(i) for i in range(group.childCount())]

    # --- model -> widgets -----------------------------------------------------------------------

    def _on_project_opened(self) -> None:
        self._groups = None
        self.refresh()

    def refresh(self) -> None:
        project = self.context.project
        groups = motion_groups(project) if project is not None else []
        shown = [(title, [(i, project.motion(i).trim, project.motion(i).key_frame) for i in ids])
                 for title, ids in groups]
        if shown != self._groups:
            self._fill(shown)
        self._show_current()
        clip = None if self.context.current_motion is None else project.motion(self.context.current_motion)
        self.marks.setEnabled(clip is not None)
        self.remove_button.setEnabled(clip is not None)
        self.import_button.setEnabled(project is not None)
        if clip is None:
            return
        with QSignalBlocker(self.foot):
            (self.left if clip.base_foot == "left" else self.right).setChecked(True)
        self.orientation.show_clip(clip)
        self._refresh_add_pose()

    def _fill(self, shown) -> None:
        self._groups = shown
        with QSignalBlocker(self.tree):
            self.tree.clear()
            for title, rows in shown:
                group = QTreeWidgetItem(self.tree, [title, str(len(rows)), ""])
                group.setFlags(Qt.ItemFlag.ItemIsEnabled)
                for motion_id, (start, stop), key in rows:
                    child = QTreeWidgetItem(group, [motion_id, str(stop - start), "" if key is None else str(key)])
                    child.setData(0, ID_ROLE, motion_id)
                group.setExpanded(True)

    def _show_current(self) -> None:
        """Make the tree's current row one of the selected motion's."""
        current = self.tree.currentItem()
        motion_id = self.context.current_motion
        if (current.data(0, ID_ROLE) if current else None) != motion_id:
            with QSignalBlocker(self.tree):
                self.tree.setCurrentItem(self.item(motion_id) if motion_id else None)

    def _refresh_add_pose(self) -> None:
        motion_id, frame = self.context.current_motion, self.context.frame
        if motion_id is None:
            return
        start, stop = self.context.project.motion(motion_id).trim
        taken = any(e.motion == motion_id and e.frame == frame for e in self.context.project.pose_model.examples)
        self.add_pose_button.setEnabled(start <= frame < stop and not taken)

    # --- widgets -> model -----------------------------------------------------------------------

    def _on_current_item(self, item: QTreeWidgetItem | None, _previous) -> None:
        motion_id = None if item is None else item.data(0, ID_ROLE)
        if motion_id is not None and motion_id != self.context.current_motion:
            self.context.select_motion(motion_id)

    def _on_foot(self, button) -> None:
        foot = "left" if button is self.left else "right"
        self.context.push(commands.set_base_foot(self.context.project, self.context.current_motion, foot))

    def _on_add_pose(self) -> None:
        self.context.push(commands.add_pose_example(self.context.project, self.context.current_motion,
                                                    self.context.frame))

    def _on_remove(self) -> None:
        try:
            command = commands.delete_motion(self.context.project, self.context.current_motion)
        except ProjectError as error:
            self.context.edit_failed.emit(str(error))
            return
        self.context.push(command)
