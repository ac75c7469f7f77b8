"""The open project shared by every tab: the document and its undo stack, with the models built
from it (`model_builder`), the motions shown (`motion_cache`) and the playhead (`playhead`)."""
from __future__ import annotations

import traceback
import warnings
from pathlib import Path

import numpy as np
from PySide6.QtCore import QObject, Signal

from studio.model.character import Character
from studio.model.pca import ModelError
from studio.motion.motion import Motion
from studio.project import Project, ProjectError, load_project, save_project
from studio.project.autosave import discard_autosave
from studio.project.build import BuiltProject, clip_motion
from studio.project.commands import Command
from studio.project.errors import UnrecordedEdit
from studio.project.importing import project_character, relocated_paths
from studio.project.new_folder import create_project

from .drag import Previews
from .model_builder import ModelBuilder
from .motion_cache import MotionCache
from .playhead import Playhead
from .undo import QtUndoStack


class ProjectContext(QObject):
    """Tabs take a context in their constructor and follow its signals; edits go through `push`.

    project_opened: a (different) project is now open (history cleared, no motion selected).
    project_changed: the document was edited (by a command: anything else warns `UnrecordedEdit`);
    views that show one part follow the project's own fine-grained signals instead
    (`context.project.trim_changed`, ...).
    edit_failed(message): a pushed command was refused; the document is as it was.
    message(text): a line for the status bar.
    From `builder` (ModelBuilder): built_changed, build_failed(message), build_progress(fraction,
    what). From `playhead` (Playhead): motion_selected(id or None), frame_changed(frame).
    """

    project_opened = Signal()
    project_changed = Signal()
    edit_failed = Signal(str)
    message = Signal(str)
    REBUILD_DELAY_MS = ModelBuilder.DELAY_MS

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self.project: Project | None = None
        self.undo = QtUndoStack(self)
        self.previews = Previews(self)  # what drags show before they are pushed
        self.builder = ModelBuilder(self)
        self.playhead = Playhead(self)
        self.motions = MotionCache()
        self.built_changed, self.build_failed = self.builder.built_changed, self.builder.build_failed
        self.build_progress = self.builder.progress
        self.motion_selected, self.frame_changed = self.playhead.motion_selected, self.playhead.frame_changed
        self._relocating = False  # save as rewrites the paths: the same files, no edit
        self._character: Character | None = None

    # --- the document ---------------------------------------------------------------------------

    def open(self, path: Path, background: bool = False) -> None:
        """Load the project at `path` and build it (`background`: on the worker thread, the window
        showing it meanwhile); raises ProjectError (naming the file and field) and keeps the old
        one. A project that loads but does not build opens, with build_failed."""
        self.set_project(load_project(path), background=background)

    def set_project(self, project: Project, modified: bool = False, background: bool = False) -> None:
        """Make ``project`` the open one (``modified``: it differs from its file, e.g. recovered)."""
        if self.project is not None:
            self.project.changed.disconnect(self._on_changed)
            self.project.motion_renamed.disconnect(self.playhead.renamed)
            self.project.action_model_renamed.disconnect(self.builder.model_renamed)
        self.previews.clear()
        self.undo.clear()  # while the old project is open: its clean change is about it
        self.project, self._character = project, None
        self.builder.reset(project)
        self.playhead.reset()
        project.changed.connect(self._on_changed)
        project.motion_renamed.connect(self.playhead.renamed)
        project.action_model_renamed.connect(self.builder.model_renamed)
        if modified:
            self.undo.mark_modified()
        self.project_opened.emit()
        if background:
            self.builder.start()
        else:
            self.builder.rebuild()

    def new(self, folder: Path) -> None:
        """Create an empty project (its project.json) in ``folder``, made if missing, and open it;
        `ProjectError` says why not (`create_project`)."""
        self.set_project(create_project(folder))

    def save(self) -> Path:
        """Write project.json (atomically) and drop the autosave; raises ProjectError."""
        file = save_project(self.project)
        self.builder.save_controls(self.project.folder)
        self.undo.set_clean()
        discard_autosave(self.project.folder)
        return file

    def save_as(self, folder: Path) -> Path:
        """Save into another folder, with every file path rewritten to stay relative to it."""
        project, old_folder = self.project, self.project.folder
        old = project.character.skeleton, {clip.id: clip.path for clip in project.motions}
        new = relocated_paths(project, Path(folder).absolute())
        self._set_paths(*new)
        try:
            file = save_project(project, folder)
        except (ProjectError, OSError):
            self._set_paths(*old)
            project.folder = old_folder
            raise
        self.builder.save_controls(project.folder)
        self.undo.set_clean()
        return file

    def _set_paths(self, skeleton: str | None, paths: dict[str, str]) -> None:
        self._relocating = True
        try:
            self.project.set_skeleton(skeleton)
            for motion_id, path in paths.items():
                self.project.set_motion_path(motion_id, path)
        finally:
            self._relocating = False

    def push(self, command: Command) -> bool:
        """Apply an edit and record it for undo. A refused edit (ProjectError) changes nothing, emits
        edit_failed with the reason and returns False."""
        try:
            self.undo.push(command)
        except ProjectError as error:
            self.edit_failed.emit(str(error))
            return False
        return True

    def _on_changed(self) -> None:
        if not (self.undo.stack.applying or self._relocating):
            warnings.warn(UnrecordedEdit(f"the document changed outside a command, {_writer()}"), stacklevel=2)
        self._character = None
        if self.current_motion is not None and self.current_motion not in {c.id for c in self.project.motions}:
            self.select_motion(None)
        self.project_changed.emit()
        self.builder.changed()

    # --- the models -----------------------------------------------------------------------------

    @property
    def built(self) -> BuiltProject | None:
        return self.builder.built

    def rebuild(self) -> None:
        """Build the models now, on this thread (the Build buttons; tests)."""
        self.builder.rebuild()

    def schedule_rebuild(self, *args) -> None:
        """Rebuild the models on the worker thread shortly after the last of a burst of edits."""
        self.builder.changed()

    # --- what is looked at ----------------------------------------------------------------------

    @property
    def character(self) -> Character | None:
        """The built character, or (before a first build) the one the project's files give; None
        when there is none yet or it cannot be read."""
        if self.built is not None:
            return self.built.character
        if self._character is None and self.project is not None:
            try:
                self._character = project_character(self.project)
            except (ModelError, OSError):
                return None
        return self._character

    def motion(self, motion_id: str) -> Motion:
        """Clip ``motion_id``'s motion on the character's skeleton: its file's, mapped by its joint roles
        where it is another skeleton (read once, again when the file changes). Raises BVHError for a bad
        file, ModelError (a ValueError) for one that does not fit or a project without a character."""
        character = self.character
        if character is None:
            raise ModelError("the project's character cannot be read")
        return clip_motion(self.project, motion_id, character)

    def positions(self, motion_id: str) -> np.ndarray:
        """(F, J, 3) world joint positions in metres, y up, of every frame of the clip's file (the
        character's forward kinematics); raises as `motion` does. Kept for the last motion asked."""
        return self.motions.positions(self.motion(motion_id), self.character)

    @property
    def current_motion(self) -> str | None:
        return self.playhead.motion

    @property
    def frame(self) -> int:
        return self.playhead.frame

    def select_motion(self, motion_id: str | None) -> None:
        """Show clip ``motion_id`` (None: none); the playhead goes to its key frame or trim start."""
        frame = None
        if motion_id is not None:
            clip = self.project.motion(motion_id)
            frame = clip.trim[0] if clip.key_frame is None else clip.key_frame
        self.playhead.select(motion_id, frame)

    def set_frame(self, frame: int) -> None:
        self.playhead.set_frame(frame)


def _writer() -> str:
    """Where the code that wrote the document is: the innermost frame outside the signal machinery."""
    frames = [f for f in traceback.extract_stack()[:-2]
              if "psygnal" not in f.filename and not f.filename.endswith(("project/project.py", "ui/context.py"))]
    return f"from {frames[-1].filename}:{frames[-1].lineno} ({frames[-1].name})" if frames else "from unknown code"
