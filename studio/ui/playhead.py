"""What the editor looks at: the selected motion and the frame at the playhead (view state, never
the document)."""
from __future__ import annotations

from PySide6.QtCore import QObject, Signal


class Playhead(QObject):
    """motion_selected(id or None): another motion is shown; frame_changed(frame): the playhead moved."""

    motion_selected = Signal(object)
    frame_changed = Signal(int)

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self.motion: str | None = None
        self.frame = 0

    def reset(self) -> None:
        """Another project: nothing selected, at frame 0 (no signal: the project's own says it)."""
        self.motion, self.frame = None, 0

    def select(self, motion_id: str | None, frame: int | None = None) -> None:
        """Show `motion_id` (None: none) at `frame` (None: where the playhead is)."""
        if frame is not None:
            self.frame = int(frame)
        self.motion = motion_id
        self.motion_selected.emit(motion_id)
        self.frame_changed.emit(self.frame)

    def set_frame(self, frame: int) -> None:
        frame = int(frame)
        if frame != self.frame:
            self.frame = frame
            self.frame_changed.emit(frame)

    def renamed(self, old: str, new: str) -> None:
        if self.motion == old:
            self.motion = new
