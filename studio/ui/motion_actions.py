"""What the motion list does to the document, each gesture one command (`studio.project.authoring`):
new action model from the selected motions, add them to a model or to the pose model, take them out,
rename in place, delete a model, remove a motion, locate a moved file; its context menu also holds
the actions other parts add (`extend_menu`: the proposed marks'). Drops on the tree's groups come
here too."""
from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QMenu, QTreeWidgetItem

from studio.project import ProjectError, authoring, commands, relocate
from studio.model.proposals import MotionProposal
from studio.project.commands import Command, Macro
from studio.project.proposing import proposed_moves_body
from studio.project.references import missing_motions

from .actions import make_action
from .context import ProjectContext
from .importer import BVH_FILTER
from .motion_tree import ACTION, ID_ROLE, POSE, UNUSED, MotionTree


class MotionActions(QObject):
    """The motion list's actions (menus and shortcuts) on ``tree``; `menu(item)` is its context menu."""

    def __init__(self, context: ProjectContext, tree: MotionTree, parent: QObject | None = None):
        super().__init__(parent)
        self.context, self.tree = context, tree
        self.new_model = make_action(self, "New Action Model from Selection", self.create_model, "Ctrl+Shift+N",
                                     "Make an action model of the 2–5 selected motions (key poses they lack "
                                     "start at the middle of their trim; it moves the body when most of them "
                                     "are proposed to travel or turn)")
        self.add_pose = make_action(self, "Add as Pose Examples", self._on_add_pose, None,
                                    "Add the selected motions' poses to the pose model: the playhead's frame "
                                    "for the motion shown, the key pose (or the trim's middle) for the others")
        self.rename = make_action(self, "Rename", self._on_rename_action, "F2",
                                  "Rename the motion or the action model in place")
        self.delete_model = make_action(self, "Delete Action Model", self._on_delete_model, None,
                                        "Delete the action model (its motions stay in the project)")
        self.remove_motion = make_action(self, "Remove Motion from Project", self.remove_selected, None,
                                         "Remove the motion, its pose examples and its place in action models")
        self.locate = make_action(self, "Locate File…", self.locate_current, None,
                                  "Find the motion's moved file; other missing files in that folder are "
                                  "found too")
        self.proposals: Callable[[], Mapping[str, MotionProposal]] = dict
        """Motion id -> proposal of its file (the proposer's, set by the window): a new model of
        walks moves the body."""
        tree.dropped.connect(self._on_dropped)
        tree.rename_requested.connect(self._on_rename)
        tree.itemSelectionChanged.connect(self.refresh)
        self._menu: QMenu | None = None
        self._more: list[QAction] = []
        self.refresh()

    def extend_menu(self, actions: list[QAction]) -> None:
        """Show ``actions`` (other parts' actions on the current motion) in the context menu, after a separator."""
        self._more += actions

    def refresh(self) -> None:
        ids = self.tree.selected_motions()
        project = self.context.project
        self.new_model.setEnabled(project is not None and authoring.MIN_EXAMPLES <= len(ids) <= authoring.MAX_EXAMPLES)
        self.add_pose.setEnabled(bool(ids))
        self.remove_motion.setEnabled(bool(ids))
        current = self.tree.currentItem()
        self.rename.setEnabled(current is not None and bool(current.flags() & current.flags().ItemIsEditable))
        self.delete_model.setEnabled(self._model_at(current) is not None)
        self.locate.setEnabled(self._missing_at(current) is not None)

    # --- the context menu ---------------------------------------------------------------------

    def menu(self, item: QTreeWidgetItem | None) -> QMenu:
        """The context menu for a right-click on ``item`` (a row, a group or nothing)."""
        self.refresh()
        menu = QMenu(self.tree)
        ids, group = self.tree.selected_motions(), self.tree.group_of(item)
        menu.addAction(self.new_model)
        add_to = menu.addMenu("Add to Action Model")
        add_to.setToolTipsVisible(True)
        for spec in self.context.project.action_models if self.context.project else []:
            action = add_to.addAction(spec.name)
            action.setEnabled(bool(set(ids) - set(spec.examples)))
            action.triggered.connect(lambda checked=False, name=spec.name: self.add_to_model(name, ids))
        add_to.setEnabled(bool(ids) and not add_to.isEmpty())
        menu.addAction(self.add_pose)
        if ids and group is not None and group[0] in (ACTION, POSE) and item.parent() is not None:
            title = f"Remove from {group[1]}" if group[0] == ACTION else "Remove Pose Examples"
            remove = menu.addAction(title)
            remove.triggered.connect(lambda checked=False: self._push(self._take_out(ids, [group])))
        if self._missing_at(item) is not None:
            menu.addAction(self.locate)
        menu.addSeparator()
        menu.addAction(self.rename)
        if self._model_at(item) is not None:
            menu.addAction(self.delete_model)
        menu.addSeparator()
        menu.addAction(self.remove_motion)
        if self._more and ids:
            menu.addSeparator()
            menu.addActions(self._more)
        self._menu = menu  # kept alive while it shows (it is shown with popup, which does not block)
        return menu

    # --- gestures -> commands -----------------------------------------------------------------

    def create_model(self) -> bool:
        """A new action model of the selected motions; its name is then edited in place."""
        project, ids = self.context.project, self.tree.selected_motions()
        try:
            command = authoring.new_action_model(project, ids,
                                                 moves_body=proposed_moves_body(project, ids, self.proposals()))
        except ProjectError as error:
            self.context.edit_failed.emit(str(error))
            return False
        if not self.context.push(command):
            return False
        name = self.context.project.action_models[-1].name
        group = self.tree.group_item((ACTION, name))
        if group is not None:
            self.tree.setCurrentItem(group)
            self.tree.editItem(group, 0)
        return True

    def add_to_model(self, name: str, ids: list[str]) -> None:
        self._push(self._guard(lambda: authoring.add_action_examples(self.context.project, name, ids)))

    def remove_selected(self) -> None:
        """Remove the selected motions from the project, with their pose examples and model places."""
        project = self.context.project
        try:
            steps = [commands.delete_motion(project, i) for i in self.tree.selected_motions()]
        except ProjectError as error:
            self.context.edit_failed.emit(str(error))
            return
        self._push(steps[0] if len(steps) == 1 else Macro(f"Remove {len(steps)} motions", steps) if steps else None)

    def locate_current(self, motion_id: str | None = None) -> bool:
        """Ask where the (current, or given) missing motion's file is now and point it there."""
        motion_id = motion_id or self._missing_at(self.tree.currentItem())
        if motion_id is None:
            return False
        project = self.context.project
        name = Path(project.motion(motion_id).path).name
        file, _ = QFileDialog.getOpenFileName(self.tree, f"Locate {name} (motion {motion_id})", str(project.folder),
                                              BVH_FILTER)
        if not file:
            return False
        command = relocate.locate(project, motion_id, Path(file))
        if not self.context.push(command):
            return False
        self.context.message.emit(f"{command.text}: {Path(file).parent}")
        return True

    def _missing_at(self, item: QTreeWidgetItem | None) -> str | None:
        motion_id = None if item is None else item.data(0, ID_ROLE)
        if motion_id is None or self.context.project is None:
            return None
        return motion_id if motion_id in missing_motions(self.context.project) else None

    def _on_add_pose(self) -> None:
        frames = [(i, self._pose_frame(i)) for i in self.tree.selected_motions()]
        self._push(authoring.add_pose_examples(self.context.project, frames))

    def _pose_frame(self, motion_id: str) -> int:
        clip = self.context.project.motion(motion_id)
        if motion_id == self.context.current_motion and clip.trim[0] <= self.context.frame < clip.trim[1]:
            return self.context.frame
        return clip.key_frame if clip.key_frame is not None else authoring.default_key_frame(clip.trim)

    def _on_dropped(self, ids: list[str], target: tuple, sources: list[tuple]) -> None:
        kind, name = target
        if kind == ACTION:
            self.add_to_model(name, ids)
        elif kind == POSE:
            self._push(authoring.add_pose_examples(self.context.project, [(i, self._pose_frame(i)) for i in ids]))
        elif kind == UNUSED:
            self._push(self._take_out(ids, sources))

    def _take_out(self, ids: list[str], groups: list[tuple]) -> Command | None:
        """Taking ``ids`` out of each of ``groups`` (action models, the pose model), as one step."""
        def build():
            project, steps = self.context.project, []
            for kind, name in groups:
                if kind == ACTION:
                    steps.append(authoring.remove_action_examples(project, name, ids))
                elif kind == POSE:
                    steps.append(authoring.remove_pose_examples(project, ids))
            steps = [s for s in steps if s is not None]
            return steps[0] if len(steps) == 1 else Macro(f"Take out {len(ids)} motions", steps) if steps else None
        return self._guard(build)

    def _on_rename_action(self) -> None:
        item = self.tree.currentItem()
        if item is not None:
            self.tree.editItem(item, 0)

    def _on_rename(self, key: tuple, old: str, new: str) -> None:
        project = self.context.project
        if key[0] == ACTION:
            self._push(commands.rename_action_model(project, old, new))
        else:
            self._push(commands.rename_motion(project, old, new))

    def _on_delete_model(self) -> None:
        name = self._model_at(self.tree.currentItem())
        if name is not None:
            self._push(commands.remove_action_model(self.context.project, name))

    def _model_at(self, item: QTreeWidgetItem | None) -> str | None:
        group = self.tree.group_of(item)
        return group[1] if group is not None and group[0] == ACTION and item.parent() is None else None

    def _guard(self, build) -> Command | None:
        """``build()``, or None after saying why it was refused."""
        try:
            return build()
        except ProjectError as error:
            self.context.edit_failed.emit(str(error))
            return None

    def _push(self, command: Command | None) -> None:
        if command is not None:
            self.context.push(command)
