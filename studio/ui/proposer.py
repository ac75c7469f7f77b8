"""Proposed marks of the open project's motion files, worked out on a worker thread with progress:
each file as it is imported (added), and the selected motion's when it has none yet. Views read
`of_motion`."""
from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

from PySide6.QtCore import QObject, Signal

from studio.model.proposals import MotionProposal
from studio.model.pca import ModelError
from studio.motion.bvh import BVHError
from studio.project.importing import project_character
from studio.project.proposing import propose_file

from .context import ProjectContext


class ProposalService(QObject):
    """proposed(path): the proposal of a motion file is ready (or failed: `error_of`).
    progress(done, total): files proposed in the current batch; done == total when it is idle."""

    proposed = Signal(str)
    progress = Signal(int, int)
    _finished = Signal(object, object, int)  # (path, future, generation), from the worker thread

    def __init__(self, context: ProjectContext, parent: QObject | None = None):
        super().__init__(parent)
        self.context = context
        self._proposals: dict[Path, MotionProposal] = {}
        self._errors: dict[Path, str] = {}
        self._queue: list[Path] = []
        self._running: Path | None = None
        self._done = self._total = 0
        self._generation = 0
        self._character = None
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="studio-propose")
        self._finished.connect(self._on_finished)
        context.project_opened.connect(self._on_project_opened)
        context.motion_selected.connect(self._on_motion_selected)
        if context.project is not None:
            self._on_project_opened()

    # --- queries -------------------------------------------------------------------------------

    def path_of(self, motion_id: str) -> Path:
        return self.context.project.motion_path(motion_id).resolve()

    def of_motion(self, motion_id: str) -> MotionProposal | None:
        """The proposal of the motion's file; None while it is being worked out or when it failed."""
        return self._proposals.get(self.path_of(motion_id))

    def error_of(self, motion_id: str) -> str | None:
        return self._errors.get(self.path_of(motion_id))

    def by_motion(self) -> dict[str, MotionProposal]:
        """Motion id -> proposal, for every motion whose file has one."""
        found = {clip.id: self._proposals.get(self.path_of(clip.id)) for clip in self.context.project.motions}
        return {motion_id: p for motion_id, p in found.items() if p is not None}

    @property
    def busy(self) -> bool:
        return self._running is not None

    # --- work ----------------------------------------------------------------------------------

    def request(self, paths) -> None:
        """Queue motion files that have no proposal yet (each once)."""
        for path in map(Path, paths):
            path = path.resolve()
            if path in self._proposals or path in self._errors or path in self._queue or path == self._running:
                continue
            self._queue.append(path)
            self._total += 1
        self._next()

    def _on_project_opened(self) -> None:
        self._forget()
        project = self.context.project
        project.motion_added.connect(self._on_motion_added)
        for signal in (project.skeleton_changed, project.scale_changed, project.joint_role_changed):
            signal.connect(self._on_character_changed)

    def _forget(self) -> None:
        """Drop every proposal and the queue; a job still running is ignored when it ends."""
        self._generation += 1
        self._proposals, self._errors, self._queue, self._running = {}, {}, [], None
        self._done = self._total = 0
        self._character = None

    def _on_character_changed(self, *_) -> None:
        """Another skeleton, scale or joint role: the proposals were made for the old character."""
        self._forget()
        self.proposed.emit("")
        self._on_motion_selected(self.context.current_motion)

    def _on_motion_added(self, motion_id: str, _index: int) -> None:
        self.request([self.context.project.motion_path(motion_id)])

    def _on_motion_selected(self, motion_id: str | None) -> None:
        if motion_id is not None:
            self.request([self.context.project.motion_path(motion_id)])

    def _next(self) -> None:
        if self._running is not None:
            return
        character = self._project_character()
        if not self._queue or character is None:
            self.progress.emit(self._done, self._total)
            if not self._queue:
                self._done = self._total = 0
            return
        self._running = path = self._queue.pop(0)
        self.progress.emit(self._done, self._total)
        generation = self._generation
        future = self._worker.submit(propose_file, path, character)
        future.add_done_callback(lambda f: self._finished.emit(path, f, generation))

    def _project_character(self):
        """The character the project's files give now (not the last build's, which lags an edit)."""
        if self._character is None:
            try:
                self._character = project_character(self.context.project)
            except (ModelError, BVHError, OSError):
                return None
        return self._character

    def _on_finished(self, path: Path, future: Future, generation: int) -> None:
        if generation != self._generation:  # another project was opened meanwhile
            return
        self._running = None
        self._done += 1
        error = future.exception()
        if error is None:
            self._proposals[path] = future.result()
        elif isinstance(error, (BVHError, OSError, ValueError)):
            self._errors[path] = str(error)
        else:
            raise error
        self.proposed.emit(str(path))
        self._next()
