"""The motion panel: the project's motions grouped by the model that uses them (`MotionTree`, with
its authoring actions), and the author's marks of the selected one (base foot, body orientation,
pose examples). Every edit is a command."""
from __future__ import annotations

import math

from PySide6.QtCore import QSignalBlocker, Qt, Signal
from PySide6.QtWidgets import (QButtonGroup, QCheckBox, QDial, QFormLayout, QGroupBox, QHBoxLayout, QLabel,
                               QPushButton, QRadioButton, QSpinBox, QTreeWidgetItem, QVBoxLayout, QWidget)

from studio.model.character import facing_yaw
from studio.project import commands
from studio.project.references import missing_motions

from .context import ProjectContext
from .drag import MarkDrag
from .import_dialog import edit_roles
from .motion_actions import MotionActions
from .motion_tree import ID_ROLE, MotionTree


class OrientationBox(QWidget):
    """Body orientation of a motion: automatic, or a manual yaw in degrees (spin box and dial)."""

    def __init__(self, context: ProjectContext, parent: QWidget | None = None):
        super().__init__(parent)
        self.context = context
        self.auto = QCheckBox("automatic")
        self.auto.setToolTip("The body orientation from the hips and shoulders at the trim start; off: set it by hand")
        self.angle = QSpinBox(minimum=-180, maximum=180, suffix="°", wrapping=True)
        self.angle.setToolTip("Facing yaw: 0° = +Z, positive toward +X")
        self.dial = QDial(minimum=-180, maximum=180, wrapping=True, notchesVisible=True)
        self.dial.setFixedSize(64, 64)
        self.dial.setToolTip("Drag to turn the facing arrow; released, it is one undo step")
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
        except (ValueError, OSError, IndexError):  # BVHError, or a file that does not fit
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
    """Lists the motions by the model using them; selecting one shows it in the context. Right-click
    a row or a group for what can be done with it; drag motions onto a group to add them there."""

    import_requested = Signal()

    def __init__(self, context: ProjectContext, parent: QWidget | None = None):
        super().__init__(parent)
        self.context = context
        self.tree = MotionTree()
        self.actions = MotionActions(context, self.tree, self)
        for action in (self.actions.new_model, self.actions.rename):
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            self.addAction(action)
        self.import_button = QPushButton("Import motions…")
        self.import_button.setToolTip("Add BVH files to the project (Ctrl+I; or drop them on the window)")
        self.new_model_button = QPushButton("New model")
        self.new_model_button.setToolTip(self.actions.new_model.toolTip() + " (Ctrl+Shift+N)")
        self.remove_button = QPushButton("Remove")
        self.remove_button.setToolTip(self.actions.remove_motion.toolTip())
        buttons = QHBoxLayout()
        for button in (self.import_button, self.new_model_button, self.remove_button):
            buttons.addWidget(button)
        self.missing = QLabel()
        self.missing.setWordWrap(True)
        self.missing.setStyleSheet("color: #ff7a6a")
        self.locate_button = QPushButton("Locate…")
        self.locate_button.setToolTip("Find the first missing motion's file; the others in its folder follow")
        missing_row = QHBoxLayout()
        missing_row.addWidget(self.missing, 1)
        missing_row.addWidget(self.locate_button)

        self.marks = QGroupBox("Selected motion")
        self.left = QRadioButton("left")
        self.right = QRadioButton("right")
        self.foot = QButtonGroup(self)
        for button in (self.left, self.right):
            button.setToolTip("The base foot: the local frame's origin is where it stands at the trim start")
            self.foot.addButton(button)
        feet = QHBoxLayout()
        feet.addWidget(self.left)
        feet.addWidget(self.right)
        feet.addStretch(1)
        self.orientation = OrientationBox(context)
        self.add_pose_button = QPushButton("Add current frame as pose example")
        self.add_pose_button.setToolTip("Add the pose at the playhead to the pose model's examples")
        self.roles_button = QPushButton("Joint roles…")
        self.roles_button.setToolTip("How the file's joints map onto the character's, role by role; fix a role")
        form = QFormLayout(self.marks)
        form.addRow("Base foot", feet)
        form.addRow("Orientation", self.orientation)
        form.addRow(self.add_pose_button)
        form.addRow(self.roles_button)

        layout = QVBoxLayout(self)
        layout.addLayout(buttons)
        layout.addLayout(missing_row)
        layout.addWidget(self.tree, 1)
        layout.addWidget(self.marks)

        self.tree.currentItemChanged.connect(self._on_current_item)
        self.tree.customContextMenuRequested.connect(self._on_context_menu)
        self.tree.itemSelectionChanged.connect(self._refresh_buttons)
        self.import_button.clicked.connect(self.import_requested)
        self.new_model_button.clicked.connect(self.actions.create_model)
        self.remove_button.clicked.connect(self.actions.remove_selected)
        self.locate_button.clicked.connect(lambda: self.actions.locate_current(self._missing[0]))
        self.foot.buttonClicked.connect(self._on_foot)
        self.add_pose_button.clicked.connect(self._on_add_pose)
        self.roles_button.clicked.connect(lambda: edit_roles(self.context, self.context.current_motion, self))
        context.project_opened.connect(self.refresh)
        context.project_changed.connect(self.refresh)
        context.motion_selected.connect(self._on_motion_selected)
        context.frame_changed.connect(lambda _: self._refresh_add_pose())
        self._follow = False
        self._missing: list[str] = []
        self.refresh()

    def item(self, motion_id: str, group: int = 0) -> QTreeWidgetItem | None:
        """The ``group``-th row showing ``motion_id`` (a motion can be in several groups)."""
        return self.tree.item(motion_id, group)

    # --- model -> widgets -----------------------------------------------------------------------

    def refresh(self) -> None:
        project = self.context.project
        self._missing = [] if project is None else missing_motions(project)
        self.tree.fill(project, set(self._missing))
        self.missing.setText(f"{len(self._missing)} motion file(s) not found (red): right-click ▸ Locate File…"
                             if self._missing else "")
        for widget in (self.missing, self.locate_button):
            widget.setVisible(bool(self._missing))
        self._show_current()
        clip = None if self.context.current_motion is None else project.motion(self.context.current_motion)
        self.marks.setEnabled(clip is not None)
        self.import_button.setEnabled(project is not None)
        self._refresh_buttons()
        if clip is None:
            return
        with QSignalBlocker(self.foot):
            (self.left if clip.base_foot == "left" else self.right).setChecked(True)
        self.orientation.show_clip(clip)
        self.roles_button.setEnabled(clip.id not in self._missing)
        self._refresh_add_pose()

    def _on_motion_selected(self, _motion_id) -> None:
        self._follow = True  # another view chose the motion: the tree follows, even from a group
        try:
            self.refresh()
        finally:
            self._follow = False

    def _refresh_buttons(self) -> None:
        self.actions.refresh()
        self.new_model_button.setEnabled(self.actions.new_model.isEnabled())
        self.remove_button.setEnabled(self.actions.remove_motion.isEnabled())

    def _show_current(self) -> None:
        """Make the tree's current row one of the selected motion's (unless a model's group is current,
        to be renamed or deleted)."""
        current = self.tree.currentItem()
        motion_id = self.context.current_motion
        if current is not None and current.parent() is None and not self._follow:
            return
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

    def _on_context_menu(self, point) -> None:
        if self.context.project is not None:
            self.actions.menu(self.tree.itemAt(point)).popup(self.tree.viewport().mapToGlobal(point))

    def _on_foot(self, button) -> None:
        foot = "left" if button is self.left else "right"
        self.context.push(commands.set_base_foot(self.context.project, self.context.current_motion, foot))

    def _on_add_pose(self) -> None:
        self.context.push(commands.add_pose_example(self.context.project, self.context.current_motion,
                                                    self.context.frame))
