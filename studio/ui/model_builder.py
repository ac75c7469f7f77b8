"""Building the open project's models off the UI thread.

A build runs on one worker thread over a snapshot of the document, so the window stays live while
it runs (opening a project, and a moment after each edit); its progress comes back as a queued
signal. Edits made during a build start one more after it; a build overtaken by a later one, or
by another project, is dropped. Each build keeps the previous one's components, hand DOFs and
signs (`studio.model.continuity`) and saves them beside the project on request.
"""
from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor

from PySide6.QtCore import QObject, QTimer, Signal

from studio.project import Project, project_from_dict, project_to_dict
from studio.project.build import BuiltProject, build_project
from studio.project.controls_file import save_controls


class ModelBuilder(QObject):
    """The built models of `project` (`built`).

    built_changed: `built` is new. build_failed(message): the last build failed (`error` says
    why until a build succeeds); `built` keeps the last good models (None when the project never
    built). progress(fraction, what): a build under way (0..1, e.g. "building action model 'jab'").
    """

    built_changed = Signal()
    build_failed = Signal(str)
    progress = Signal(float, str)
    _done = Signal(object, int)  # (future, generation), from the worker thread
    _progress = Signal(float, str, int)  # (fraction, what, generation), from the worker thread

    DELAY_MS = 300

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self.project: Project | None = None
        self.built: BuiltProject | None = None
        self.error: str | None = None
        self._anchors: dict | None = None  # the last build's components, DOFs and signs (continuity.py)
        self._earlier: dict = {}  # every anchor this session built, by its inputs' key: undo restores
        self._inputs: dict | None = None  # what the latest build started from (model_inputs)
        self._timer = QTimer(self, singleShot=True, interval=self.DELAY_MS)
        self._timer.timeout.connect(self.start)
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="studio-build")
        self._building = self._again = False
        self._generation = 0  # of the latest build started; older results are dropped
        self._done.connect(self._on_done)
        self._progress.connect(self._on_progress)

    def reset(self, project: Project) -> None:
        """Another project: no models yet; a build under way is dropped; the next one reads the
        project's saved controls."""
        self._timer.stop()
        self.project, self.built, self.error = project, None, None
        self._anchors, self._earlier, self._inputs = None, {}, None
        self._generation += 1

    @property
    def running(self) -> bool:
        """A build runs on the worker thread."""
        return self._building

    @property
    def building(self) -> bool:
        """A build runs or is scheduled."""
        return self._building or self._timer.isActive()

    def changed(self) -> None:
        """The document changed: rebuild shortly after the last of a burst of edits, unless the
        models do not depend on what changed (a take, a label, notes)."""
        if model_inputs(self.project) != self._inputs:
            self._timer.start()

    def rebuild(self) -> None:
        """Build the models now, on this thread (the Build button; tests)."""
        self._timer.stop()
        self._inputs = model_inputs(self.project)
        self._generation += 1
        future: Future = Future()
        try:
            future.set_result(build_project(self.project, None, self._anchors, self._earlier))
        except (ValueError, OSError) as error:
            future.set_exception(error)
        self._deliver(future, self._generation)

    def start(self) -> None:
        """Build a snapshot of the document on the worker thread now."""
        self._timer.stop()
        if self._building:
            self._again = True
            return
        self._inputs = model_inputs(self.project)
        try:
            snapshot = project_from_dict(project_to_dict(self.project))
        except ValueError as error:
            self._failed(str(error))
            return
        snapshot.folder = self.project.folder
        self._building = True
        self._generation += 1
        generation = self._generation

        def report(fraction: float, what: str) -> None:
            self._progress.emit(fraction, what, generation)

        future = self._pool.submit(build_project, snapshot, report, self._anchors, dict(self._earlier))
        future.add_done_callback(lambda f: self._done.emit(f, generation))

    def save_controls(self, folder) -> None:
        """The built models' hand controls beside project.json, so a reopened project keeps them."""
        if self.built is not None:
            save_controls(folder, self.built.carried, self._anchors)

    def model_renamed(self, old: str, new: str) -> None:
        if self._anchors and old in self._anchors:
            self._anchors[new] = self._anchors.pop(old)

    def _on_progress(self, fraction: float, what: str, generation: int) -> None:
        if generation == self._generation:
            self.progress.emit(fraction, what)

    def _on_done(self, future: Future, generation: int) -> None:
        """A background build finished (on this thread, through the queued signal)."""
        self._building = False
        self._deliver(future, generation)
        if self._again:
            self._again = False
            self.start()

    def _deliver(self, future: Future, generation: int) -> None:
        if generation != self._generation:  # overtaken by a later build, or another project
            return
        error = future.exception()
        if isinstance(error, (ValueError, OSError)):
            self._failed(str(error))
        elif error is not None:
            raise error
        else:
            self.built, self.error = future.result(), None
            self._anchors = self.built.anchors()  # what the next build keeps
            self._earlier.update((a.key, a) for a in self._anchors.values())
            self.built_changed.emit()


    def _failed(self, message: str) -> None:
        self.error = message
        self.build_failed.emit(message)


def model_inputs(project: Project) -> dict:
    """What the built models depend on: the project without its takes, labels and notes."""
    data = project.to_dict()
    data["performance"] = {k: v for k, v in data["performance"].items() if k != "takes"}
    data["motions"] = [{k: v for k, v in clip.items() if k not in ("label", "notes")} for clip in data["motions"]]
    return data
