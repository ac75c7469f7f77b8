"""The open project shared by every tab: the document, its undo stack, its built models, the motion
being looked at and the playhead."""
from __future__ import annotations

import traceback
import warnings
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np
from PySide6.QtCore import QObject, QTimer, Signal

from studio.model.character import Character
from studio.model.pca import ModelError
from studio.motion.motion import Motion
from studio.project import Project, ProjectError, load_project, project_from_dict, project_to_dict, save_project
from studio.project.autosave import discard_autosave
from studio.project.build import BuiltProject, build_project, clip_motion
from studio.project.controls_file import save_controls
from studio.project.commands import Command
from studio.project.errors import UnrecordedEdit
from studio.project.importing import project_character, relocated_paths

from .drag import Previews
from .undo import QtUndoStack


class ProjectContext(QObject):
    """Tabs take a context in their constructor and follow its signals; edits go through `push`.

    project_opened: a (different) project is now open (history cleared, no motion selected).
    built_changed: the models were rebuilt (`built` is the new BuiltProject).
    build_failed(message): the last build failed; `built` keeps the last good models (None when the
    project never built, e.g. a new one).
    project_changed: the document was edited (by a command: anything else warns `UnrecordedEdit`).
    edit_failed(message): a pushed command was refused; the document is as it was.
    motion_selected(id or None), frame_changed(frame): the motion shown and the playhead.
    message(text): a line for the status bar.
    """

    project_opened = Signal()
    built_changed = Signal()
    build_failed = Signal(str)
    project_changed = Signal()
    edit_failed = Signal(str)
    motion_selected = Signal(object)
    frame_changed = Signal(int)
    message = Signal(str)
    _build_done = Signal(object, int)  # (future, generation), from the worker thread

    REBUILD_DELAY_MS = 300

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self.project: Project | None = None
        self.built: BuiltProject | None = None
        self.undo = QtUndoStack(self)
        self.previews = Previews(self)  # what drags show before they are pushed
        self._relocating = False  # save as rewrites the paths: the same files, no edit
        self.current_motion: str | None = None
        self.frame = 0
        self._character: Character | None = None
        self._anchors: dict | None = None  # the last build's components, DOFs and signs (continuity.py)
        self._earlier: dict = {}  # every anchor this session built, by its inputs' key: undo restores
        self._positions: tuple = (None, None, None)
        self._rebuild_timer = QTimer(self, singleShot=True, interval=self.REBUILD_DELAY_MS)
        self._rebuild_timer.timeout.connect(self._rebuild_in_background)
        self._built_inputs: dict | None = None
        self._builder = ThreadPoolExecutor(max_workers=1, thread_name_prefix="studio-build")
        self._building = self._again = False
        self._generation = 0  # of the latest build started; older results are dropped
        self._build_done.connect(self._on_build_done)

    # --- the document ---------------------------------------------------------------------------

    def open(self, path: Path) -> None:
        """Load the project at `path` and build it; raises ProjectError (naming the file and field)
        and keeps the old one. A project that loads but does not build opens, with build_failed."""
        self.set_project(load_project(path))

    def set_project(self, project: Project, modified: bool = False) -> None:
        """Make ``project`` the open one (``modified``: it differs from its file, e.g. recovered)."""
        if self.project is not None:
            self.project.changed.disconnect(self._on_changed)
            self.project.motion_renamed.disconnect(self._on_renamed)
        self._rebuild_timer.stop()
        self.previews.clear()
        self.undo.clear()  # while the old project is open: its clean change is about it
        if self.project is not None:
            self.project.action_model_renamed.disconnect(self._on_model_renamed)
        self.project, self.built, self._character = project, None, None
        self._anchors, self._earlier = None, {}  # the next build reads the project's saved controls
        self.current_motion, self.frame = None, 0
        project.changed.connect(self._on_changed)
        project.motion_renamed.connect(self._on_renamed)
        project.action_model_renamed.connect(self._on_model_renamed)
        if modified:
            self.undo.mark_modified()
        self.project_opened.emit()
        self.rebuild()

    def new(self, folder: Path) -> None:
        """Create an empty project (its project.json) in ``folder`` and open it."""
        project = Project()
        save_project(project, folder)
        self.set_project(project)

    def save(self) -> Path:
        """Write project.json (atomically) and drop the autosave; raises ProjectError."""
        file = save_project(self.project)
        self._save_controls(self.project.folder)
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
        self._save_controls(project.folder)
        self.undo.set_clean()
        return file

    def _save_controls(self, folder: Path) -> None:
        """The built models' hand controls beside project.json, so a reopened project keeps them."""
        if self.built is not None:
            save_controls(folder, self.built.carried, self._anchors)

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
        motion, character = self.motion(motion_id), self.character
        cached_motion, cached_character, positions = self._positions
        if cached_motion is not motion or cached_character is not character:
            positions = character.transforms(motion, np.arange(motion.num_frames))[0]
            self._positions = (motion, character, positions)
        return positions

    def select_motion(self, motion_id: str | None) -> None:
        """Show clip ``motion_id`` (None: none); the playhead goes to its key frame or trim start."""
        if motion_id is not None:
            clip = self.project.motion(motion_id)
            self.frame = clip.trim[0] if clip.key_frame is None else clip.key_frame
        self.current_motion = motion_id
        self.motion_selected.emit(motion_id)
        self.frame_changed.emit(self.frame)

    def set_frame(self, frame: int) -> None:
        frame = int(frame)
        if frame != self.frame:
            self.frame = frame
            self.frame_changed.emit(frame)

    # --- building -------------------------------------------------------------------------------

    def schedule_rebuild(self, *args) -> None:
        """Rebuild the models shortly after the last of a burst of edits."""
        self._rebuild_timer.start()

    def rebuild(self) -> None:
        """Build the models now, on this thread (opening a project; tests)."""
        self._built_inputs = _model_inputs(self.project)
        self._generation += 1
        future: Future = Future()
        try:
            future.set_result(build_project(self.project, None, self._anchors, self._earlier))
        except (ValueError, OSError) as error:
            future.set_exception(error)
        self._deliver(future, self._generation)

    def _rebuild_in_background(self) -> None:
        """Build a snapshot of the document on the worker thread, so the window stays live while
        the models are rebuilt after an edit; edits made meanwhile start one more build after it."""
        if self._building:
            self._again = True
            return
        self._built_inputs = _model_inputs(self.project)
        try:
            snapshot = project_from_dict(project_to_dict(self.project))
        except ValueError as error:
            self.build_failed.emit(str(error))
            return
        snapshot.folder = self.project.folder
        self._building = True
        self._generation += 1
        generation = self._generation
        future = self._builder.submit(build_project, snapshot, None, self._anchors, dict(self._earlier))
        future.add_done_callback(lambda f: self._build_done.emit(f, generation))

    def _on_build_done(self, future: Future, generation: int) -> None:
        """A background build finished (on this thread, through the queued signal)."""
        self._building = False
        self._deliver(future, generation)
        if self._again:
            self._again = False
            self._rebuild_in_background()

    def _deliver(self, future: Future, generation: int) -> None:
        if generation != self._generation:  # overtaken by a later build, or another project
            return
        error = future.exception()
        if isinstance(error, (ValueError, OSError)):
            self.build_failed.emit(str(error))
        elif error is not None:
            raise error
        else:
            self.built = future.result()
            self._anchors = self.built.anchors()  # what the next build keeps
            self._earlier.update((a.key, a) for a in self._anchors.values())
            self.built_changed.emit()

    def _on_changed(self) -> None:
        if not (self.undo.stack.applying or self._relocating):
            warnings.warn(UnrecordedEdit(f"the document changed outside a command, {_writer()}"), stacklevel=2)
        self._character = None
        if self.current_motion is not None and self.current_motion not in {c.id for c in self.project.motions}:
            self.select_motion(None)
        self.project_changed.emit()
        if _model_inputs(self.project) != self._built_inputs:  # a take, a label or notes need no rebuild
            self.schedule_rebuild()

    def _on_renamed(self, old: str, new: str) -> None:
        if self.current_motion == old:
            self.current_motion = new

    def _on_model_renamed(self, old: str, new: str) -> None:
        if self._anchors and old in self._anchors:
            self._anchors[new] = self._anchors.pop(old)


def _writer() -> str:
    """Where the code that wrote the document is: the innermost frame outside the signal machinery."""
    frames = [f for f in traceback.extract_stack()[:-2]
              if "psygnal" not in f.filename and not f.filename.endswith(("project/project.py", "ui/context.py"))]
    return f"from {frames[-1].filename}:{frames[-1].lineno} ({frames[-1].name})" if frames else "from unknown code"


def _model_inputs(project: Project) -> dict:
    """What the built models depend on: the project without its takes, labels and notes."""
    data = project.to_dict()
    data["performance"] = {k: v for k, v in data["performance"].items() if k != "takes"}
    data["motions"] = [{k: v for k, v in clip.items() if k not in ("label", "notes")} for clip in data["motions"]]
    return data
