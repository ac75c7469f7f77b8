"""The motion editor tab: the 3D viewport over the timeline of the selected motion."""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QSplitter, QVBoxLayout, QWidget

from studio.model.character import Character, local_frame

from .context import ProjectContext
from .follow import follow
from .proposal_actions import ProposalActions
from .proposal_bar import ProposalBar
from .proposal_marks import ProposalMarks
from .proposer import ProposalService
from .timeline import TimelineView
from .viewport import Figure, SkeletonView


def joints_above(parents: np.ndarray, joint: int) -> list[int]:
    """The chain of joints above ``joint`` (its parent up to the root): hidden in stick figures."""
    chain, j = [], int(parents[joint])
    while j >= 0:
        chain.append(j)
        j = int(parents[j])
    return chain


class EditorTab(QWidget):
    """Shows the selected motion at the playhead (FK of its BVH frame, metres), the example's local
    frame (base-foot origin and body orientation arrow) and follows the pelvis; with no motion
    selected, the pose model's average pose."""

    def __init__(self, context: ProjectContext, parent: QWidget | None = None):
        super().__init__(parent)
        self.context = context
        self.view = SkeletonView()
        self.timeline = TimelineView(context)
        self.proposals = ProposalService(context, self)
        self.proposal_marks = ProposalMarks(self.timeline, self.proposals)
        self.proposal_actions = ProposalActions(context, self.proposals, self)
        self.proposal_bar = ProposalBar(context, self.proposals, self.proposal_actions)
        below = QWidget()
        column = QVBoxLayout(below)
        column.setContentsMargins(0, 0, 0, 0)
        column.addWidget(self.timeline, 1)
        column.addWidget(self.proposal_bar)
        splitter = QSplitter(Qt.Orientation.Vertical)
        splitter.addWidget(self.view.widget)
        splitter.addWidget(below)
        splitter.setStretchFactor(0, 3)
        splitter.setStretchFactor(1, 1)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(splitter)
        self.figure: Figure | None = None
        self._figure_character: Character | None = None
        self._framed: str | None = None  # what the camera last framed: a motion id, "" for the average pose
        self._shown: tuple | None = None  # what the view shows of the selected motion
        for signal in (context.project_opened, context.built_changed, context.motion_selected, context.frame_changed):
            signal.connect(self.refresh)
        clip = {name: self._on_clip_changed for name in (
            "trim_changed", "base_foot_changed", "orientation_changed", "motion_path_changed", "motion_joint_role_changed")}
        whole = {name: self.refresh for name in (
            "pose_example_added", "pose_example_removed", "skeleton_changed", "scale_changed", "joint_role_changed")}
        follow(context, self, clip | whole)
        context.previews.changed.connect(self._on_preview)

    def refresh(self, *_) -> None:
        character = self.context.character
        self._ensure_figure(character)
        if self.context.current_motion is None or character is None:
            self._shown = None
        if character is None:
            self.view.frame_marker.setVisible(False)
            return
        motion_id = self.context.current_motion
        if motion_id is None:
            self.view.frame_marker.setVisible(False)
            built = self.context.built
            self.figure.set_visible(built is not None)
            if built is not None:
                self.figure.set_pose(built.pose.synthesize(np.zeros(built.pose.k)).global_positions)
                self._frame_once("")
            return
        try:
            positions = self.context.positions(motion_id)
            motion = self.context.motion(motion_id)
        except (ValueError, OSError) as error:  # BVHError, or a file that does not fit the character
            self._shown = None
            self.figure.set_visible(False)
            self.context.message.emit(str(error))
            return
        frame = min(max(self.context.frame, 0), len(positions) - 1)
        clip, previews = self.context.project.motion(motion_id), self.context.previews
        trim = previews.get(("trim", motion_id), clip.trim)
        orientation = previews.get(("orientation", motion_id), clip.orientation)
        start = frame if self._is_pose_example(motion_id, frame) else trim[0]
        yaw = None if orientation == "auto" else float(orientation)
        shown = (positions, self.figure, (frame, start, clip.base_foot, yaw))
        if self._shown is not None and all(a is b for a, b in zip(shown[:2], self._shown[:2])) \
                and shown[2] == self._shown[2]:
            return  # e.g. a drag of the trim's end: the view would draw the same again
        self._shown = shown
        self.figure.set_visible(True)
        self.figure.set_pose(positions[frame])
        local = local_frame(character, motion, start, clip.base_foot, yaw)
        self.view.show_frame(local.origin, local.yaw)
        if not self._frame_once(motion_id):
            self.view.follow(positions[frame, character.roles["pelvis"]])

    def _frame_once(self, shown: str) -> bool:
        """Frame the character when the view shows another motion (or the average pose, ""); True if it did."""
        if self._framed == shown:
            return False
        self._framed = shown
        self.frame_character()
        return True

    def frame_character(self) -> None:
        """Fill the view with the character (View ▸ Frame Character, F)."""
        if self.figure is not None and self.figure.visible:
            self.view.frame_character(self.figure, self._figure_character.roles["pelvis"])

    def _on_clip_changed(self, motion_id: str) -> None:
        """An edit of a motion's marks: the local frame moves when it is the one shown."""
        if motion_id == self.context.current_motion:
            self.refresh()

    def _on_preview(self, key) -> None:
        """A drag of the orientation or the trim (whose start places the local frame) moves the arrow."""
        if key in (("orientation", self.context.current_motion), ("trim", self.context.current_motion)):
            self.refresh()

    def _is_pose_example(self, motion_id: str, frame: int) -> bool:
        return any(e.motion == motion_id and e.frame == frame for e in self.context.project.pose_model.examples)

    def _ensure_figure(self, character: Character | None) -> None:
        """One stick figure for the character's skeleton (a new one when the skeleton changes)."""
        same = (self._figure_character is not None and character is not None
                and np.array_equal(self._figure_character.skeleton.parents, character.skeleton.parents)
                and self._figure_character.roles.index == character.roles.index)
        if same:
            self._figure_character = character
            return
        if self.figure is not None:
            self.figure.remove()
            self.figure = None
        self._figure_character, self._framed = character, None
        if character is not None:
            hidden = joints_above(character.skeleton.parents, character.roles["pelvis"])
            self.figure = self.view.add_figure(character, hidden=hidden)
