"""The main window: one project, its tabs and docks, the file menu (new, open, recent, save, import),
undo/redo, autosave with recovery, drops of motion files and projects, errors in dialogs."""
from __future__ import annotations

import time
from datetime import datetime
from pathlib import Path

from PySide6.QtCore import QSettings, QStandardPaths, Qt
from PySide6.QtGui import QAction, QCloseEvent, QDragEnterEvent, QDropEvent, QIcon, QKeySequence
from PySide6.QtWidgets import (
    QDockWidget, QFileDialog, QLabel, QMainWindow, QMessageBox, QProgressBar, QTabWidget, QWidget,
)

from studio.bundled import resource
from studio.project import ProjectError
from studio.project.autosave import discard_autosave, load_autosave, newer_autosave
from studio.project.demo_copy import COPY_NAME, is_bundled_demo, user_copy
from studio.project.store import PROJECT_FILE, project_file

from .action_models_tab import ActionModelsTab
from .autosaver import Autosaver
from .context import ProjectContext
from .editor_tab import EditorTab
from .help import HelpMenu
from .importer import BVH_FILTER, import_files
from .motion_panel import MotionPanel
from .new_project_dialog import ask_new_project_folder
from .performance_tab import PerformanceTab
from .recent import RecentProjects
from .pose_tab import PoseModelTab
from .selection_editor import SelectionEditor
from .view_actions import add_view_actions

COPY_KEY = "import/copy_into_project"
ICON = "studio.svg"
"""The window icon, in resources/."""


def user_data_folder() -> Path:
    """Where studio keeps the user's files (the demo's copy): the platform's application data folder."""
    return Path(QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation))
STATUS_MS = 8000
PROGRESS_S = 0.1


def _bvh_files(paths: list[Path]) -> list[Path]:
    return [p for p in paths if p.suffix.lower() == ".bvh" and p.is_file()]


def _project_in(paths: list[Path]) -> Path | None:
    return next((p for p in paths if project_file(p).is_file() and (p.is_dir() or p.name == PROJECT_FILE)), None)


class MainWindow(QMainWindow):
    """The editor around one `ProjectContext` (`context`); tabs and docks are added with `add_tab`
    and `add_dock`. Recent projects and the window layout live in ``settings`` (QSettings)."""

    def __init__(self, settings: QSettings | None = None):
        super().__init__()
        self.settings = settings if settings is not None else QSettings()
        self.context = ProjectContext(self)
        self.autosaver = Autosaver(self.context, self)
        self.tabs = QTabWidget()
        self.setCentralWidget(self.tabs)
        self.editor = EditorTab(self.context)
        self.add_tab(self.editor, "Motions")
        self.pose_tab = PoseModelTab(self.context)
        self.add_tab(self.pose_tab, "Pose model")
        self.action_tab = ActionModelsTab(self.context)
        self.add_tab(self.action_tab, "Action models")
        self.selection_editor = SelectionEditor(self.context)
        self.add_tab(self.selection_editor, "Selection space")
        self.performance_tab = PerformanceTab(self.context, settings=self.settings)
        self.add_tab(self.performance_tab, "Performance")
        self.motion_panel = MotionPanel(self.context)
        self.motion_dock = self.add_dock(self.motion_panel, "Motion list", Qt.DockWidgetArea.LeftDockWidgetArea)
        self.build_label = QLabel("no project")
        self.build_bar = QProgressBar(maximum=100, textVisible=False, maximumWidth=120, visible=False)
        self.statusBar().addPermanentWidget(self.build_label)
        self.statusBar().addPermanentWidget(self.build_bar)
        self._progress_shown = 0.0
        self._make_menus()
        self.setAcceptDrops(True)

        context = self.context
        context.undo.clean_changed.connect(lambda clean: self.setWindowModified(not clean))
        context.project_opened.connect(self._on_project_opened)
        context.built_changed.connect(self._on_built)
        context.build_failed.connect(self._on_build_failed)
        context.build_progress.connect(self._on_build_progress)
        context.edit_failed.connect(lambda text: self.status(f"Not changed: {text}"))
        context.message.connect(self.status)
        self.autosaver.written.connect(lambda file: self.status(f"Autosaved to {file}"))
        self.autosaver.failed.connect(self.status)
        self.motion_panel.import_requested.connect(self.import_action.trigger)
        self.setWindowTitle("studio")
        self.setWindowIcon(QIcon(str(resource(ICON))))
        self.resize(1280, 800)
        if self.settings.contains("window/geometry"):
            self.restoreGeometry(self.settings.value("window/geometry"))
            self.restoreState(self.settings.value("window/state"))

    @property
    def viewport(self):
        return self.editor.view

    @property
    def figure(self):
        return self.editor.figure

    def add_tab(self, widget: QWidget, title: str) -> None:
        self.tabs.addTab(widget, title)

    def add_dock(self, widget: QWidget, title: str, area=Qt.DockWidgetArea.RightDockWidgetArea) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(f"dock_{title.lower().replace(' ', '_')}")
        dock.setWidget(widget)
        self.addDockWidget(area, dock)
        if hasattr(self, "view_menu"):
            self.view_menu.addAction(dock.toggleViewAction())
        return dock

    def status(self, text: str) -> None:
        self.statusBar().showMessage(text, STATUS_MS)

    # --- menus ----------------------------------------------------------------------------------

    def _make_menus(self) -> None:
        file = self.menuBar().addMenu("&File")
        self._action(file, "&New Project…", self.new_project, QKeySequence.StandardKey.New)
        self._action(file, "&Open Project…", self.open_dialog, QKeySequence.StandardKey.Open)
        self.recent_menu = file.addMenu("Open &Recent")
        self.recent = RecentProjects(self.settings, self.recent_menu, self.open_project)
        self.save_action = self._action(file, "&Save", self.save, QKeySequence.StandardKey.Save)
        self.save_as_action = self._action(file, "Save &As…", self.save_as, QKeySequence.StandardKey.SaveAs)
        file.addSeparator()
        self.import_action = self._action(file, "&Import Motions…", self.import_dialog, "Ctrl+I")
        self.copy_action = self._action(file, "Copy Imported Files into the Project", None)
        self.copy_action.setCheckable(True)
        self.copy_action.setToolTip("Copy imported BVH files into the project's motions/ folder (off: refer to "
                                    "them where they are)")
        self.copy_action.setChecked(self.settings.value(COPY_KEY, True, type=bool))
        self.copy_action.toggled.connect(lambda on: self.settings.setValue(COPY_KEY, on))
        file.addSeparator()
        self._action(file, "&Quit", self.close, QKeySequence.StandardKey.Quit)
        edit = self.menuBar().addMenu("&Edit")
        self.undo_action = self.context.undo.undo_action(self)
        self.redo_action = self.context.undo.redo_action(self)
        edit.addActions([self.undo_action, self.redo_action])
        edit.addSeparator()
        edit.addActions([self.motion_panel.actions.new_model, self.motion_panel.actions.add_pose])
        edit.addSeparator()
        edit.addActions(self.editor.proposal_actions.all())
        self.motion_panel.actions.extend_menu(self.editor.proposal_actions.all())
        self.motion_panel.actions.proposals = self.editor.proposals.by_motion
        self.view_menu = self.menuBar().addMenu("&View")
        self.frame_action, self.sticks_action = add_view_actions(self)
        self.view_menu.addAction(self.motion_dock.toggleViewAction())
        self.help = HelpMenu(self)
        self._enable_project_actions(False)

    def _action(self, menu, text, slot, key=None) -> QAction:
        action = menu.addAction(text)
        if slot is not None:
            action.triggered.connect(lambda checked=False: slot())
        if key is not None:
            action.setShortcut(QKeySequence(key))
        return action

    def _enable_project_actions(self, enabled: bool) -> None:
        for action in (self.save_action, self.save_as_action, self.import_action):
            action.setEnabled(enabled)

    # --- files ----------------------------------------------------------------------------------

    def open_dialog(self) -> None:
        file, _ = QFileDialog.getOpenFileName(self, "Open project", "", "Studio project (project.json)")
        if file:
            self.open_project(Path(file))

    def open_project(self, path: Path) -> bool:
        """Open a project folder (or its project.json), offering to recover a newer autosave; on
        failure say why (file and field) and keep what was open."""
        if not self.confirm_discard():
            return False
        if is_bundled_demo(path):
            try:
                path = user_copy(user_data_folder())
            except OSError as error:
                QMessageBox.critical(self, "Cannot copy the demo", f"{user_data_folder()}\n\n{error}")
                return False
        folder = project_file(path).parent
        side = newer_autosave(folder)
        if side is not None and self._offer_recovery(side):
            try:
                self.context.set_project(load_autosave(folder), modified=True, background=True)
            except ProjectError as error:
                QMessageBox.critical(self, "Cannot recover the autosave", f"{side}\n\n{error}")
            else:
                self.recent.remember(folder)
                self.status(f"Recovered unsaved changes from {side}")
                return True
        elif side is not None:
            discard_autosave(folder)
        try:
            self.context.open(path, background=True)  # the window shows it at once; the models follow
        except (ProjectError, OSError) as error:
            QMessageBox.critical(self, "Cannot open project", f"{project_file(path)}\n\n{error}")
            return False
        self.recent.remember(folder)
        return True

    def _offer_recovery(self, side: Path) -> bool:
        when = datetime.fromtimestamp(side.stat().st_mtime).strftime("%Y-%m-%d %H:%M:%S")
        answer = QMessageBox.question(
            self, "Recover unsaved changes?",
            f"{side}\n\nholds changes autosaved at {when}, newer than the saved project. Recover them?\n"
            "(No discards the autosave.)")
        return answer == QMessageBox.StandardButton.Yes

    def new_project(self) -> bool:
        if not self.confirm_discard():
            return False
        folder = ask_new_project_folder(self)
        if folder is None:
            return False
        try:
            self.context.new(folder)
        except ProjectError as error:  # refused, or the system's reason; nothing is left half-made
            QMessageBox.critical(self, "Cannot create project", str(error))
            return False
        self.recent.remember(folder)
        return True

    def save(self) -> bool:
        try:
            file = self.context.save()
        except (ProjectError, OSError) as error:
            QMessageBox.critical(self, "Cannot save", f"{project_file(self.context.project.folder)}\n\n{error}")
            return False
        self.status(f"Saved {file}")
        return True

    def save_as(self) -> bool:
        folder = QFileDialog.getExistingDirectory(self, "Save the project into folder")
        if not folder:
            return False
        target = project_file(folder)
        if target.exists() and Path(folder).absolute() != self.context.project.folder:
            answer = QMessageBox.question(self, "Replace project?", f"{target}\n\nalready exists. Replace it?")
            if answer != QMessageBox.StandardButton.Yes:
                return False
        try:
            file = self.context.save_as(Path(folder))
        except (ProjectError, OSError) as error:
            QMessageBox.critical(self, "Cannot save", f"{target}\n\n{error}")
            return False
        self.recent.remember(Path(folder))
        self._on_project_opened()
        self.status(f"Saved {file}")
        return True

    def confirm_discard(self) -> bool:
        """True when the open document may be replaced: clean, saved now, or its edits discarded."""
        if self.context.project is None or self.context.undo.is_clean():
            return True
        answer = QMessageBox.question(
            self, "Unsaved changes", f"Save the changes to {self.context.project.name}?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel)
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        if answer == QMessageBox.StandardButton.Discard:
            discard_autosave(self.context.project.folder)
            return True
        return False

    # --- import ---------------------------------------------------------------------------------

    def import_dialog(self) -> None:
        files, _ = QFileDialog.getOpenFileNames(self, "Import motions", "", BVH_FILTER)
        if files:
            self.import_files([Path(f) for f in files])

    def import_files(self, paths: list[Path]):
        """Import motion files (the file dialog and drops both come here); returns the ImportResult."""
        if self.context.project is None:
            self.status("Open or create a project first")
            return None
        return import_files(self.context, paths, self, self.copy_action.isChecked())

    def dragEnterEvent(self, event: QDragEnterEvent) -> None:
        paths = [Path(u.toLocalFile()) for u in event.mimeData().urls() if u.isLocalFile()]
        if _bvh_files(paths) or _project_in(paths):
            event.acceptProposedAction()

    def dropEvent(self, event: QDropEvent) -> None:
        paths = [Path(u.toLocalFile()) for u in event.mimeData().urls() if u.isLocalFile()]
        event.acceptProposedAction()
        if _bvh_files(paths):
            self.import_files(_bvh_files(paths))
        elif _project_in(paths):
            self.open_project(_project_in(paths))

    # --- state ----------------------------------------------------------------------------------

    def _on_project_opened(self) -> None:
        project = self.context.project
        demo = project.folder == (Path(user_data_folder()) / COPY_NAME).absolute()
        self.setWindowTitle(f"{project.name}[*]{' (your copy of the bundled demo)' if demo else ''} — studio")
        if demo:
            self.status(f"The bundled demo, opened as your own copy in {project.folder}: edits and takes go there")
        self.setWindowModified(not self.context.undo.is_clean())
        self._enable_project_actions(True)
        self.build_label.setText("building…")

    def _on_build_progress(self, fraction: float, what: str) -> None:
        """A build under way: its step beside a progress bar in the status bar (at most every
        PROGRESS_S: each repaint of the bar costs the UI thread a few ms)."""
        now = time.monotonic()
        if fraction < 1.0 and now - self._progress_shown < PROGRESS_S:
            return
        self._progress_shown = now
        self.build_label.setText(f"{what}…")
        self.build_bar.setValue(round(100 * fraction))
        self.build_bar.setVisible(fraction < 1.0)

    def _on_built(self) -> None:
        self.build_bar.setVisible(False)
        built = self.context.built
        left_out = [name for name in built.skipped if name != "pose model"]
        self.build_label.setText(f"built: pose model k={built.pose.k}, {len(built.actions)} action model(s)"
                                 + (f"; {len(left_out)} not built (files not found)" if left_out else ""))
        self.build_label.setToolTip("\n".join(f"{name}: {why}" for name, why in built.skipped.items()))

    def _on_build_failed(self, message: str) -> None:
        self.build_bar.setVisible(False)
        stale = " (showing the last built models)" if self.context.built is not None else ""
        self.build_label.setText(f"not built{stale}")
        self.build_label.setToolTip(message)
        self.status(f"Models not built: {message}")

    def closeEvent(self, event: QCloseEvent) -> None:
        if not self.confirm_discard():
            event.ignore()
            return
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        self.performance_tab.close()  # stops a recording and the device threads
        event.accept()
