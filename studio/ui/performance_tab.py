"""The live performance: the character at display rate, driven by a hand device or the sliders.

Each timer tick (60 Hz) steps a `studio.runtime.session.PerformanceSession` with the real elapsed
dt (it drains the device, feeds the hand driver, steps the controller) and sets the stick figures;
the GL view's `frameSwapped` closes the input-to-display latency of the inputs that tick showed.
Monitors and the device status refresh every few ticks; nothing is rebuilt per frame.
"""
from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QKeySequence, QShortcut
from PySide6.QtWidgets import QFileDialog, QFrame, QHBoxLayout, QScrollArea, QVBoxLayout, QWidget

from studio.project import commands
from studio.runtime.controls import read_controls_jsonl
from studio.runtime.session import TAKES, FrameMeter, PerformanceSession, TickClock, next_take_stem

from .calibration_dialog import CalibrationDialog
from .context import ProjectContext
from .device_panel import DevicePanel
from .monitors import MonitorPanel, TextLine
from .selection_editor import SelectionEditor
from .slider_panel import SliderPanel
from .take_panel import TakePanel
from .viewport import SkeletonView

RATE_HZ = 60
MONITOR_EVERY = 3
"""Ticks between refreshes of the selection point, the monitors and the device status (20 Hz at
60 Hz): each costs a raster repaint of its panel before the window is composed."""
KEY_POSE_COLOR = (0.95, 0.25, 0.2, 0.9)
CAMERA_DISTANCE = 3.4
FOLLOW_S = 0.3
IDLE_S = 0.5
"""With no paint for this long the rate readout says the character is still."""


class PerformanceTab(QWidget):
    """Perform the open project's built models live; record takes into the project."""

    def __init__(self, context: ProjectContext, parent=None):
        super().__init__(parent)
        self.context = context
        self.session: PerformanceSession | None = None
        self._project = self._built = None
        self.view = SkeletonView()
        self.view.setCameraPosition(distance=CAMERA_DISTANCE)
        self.figure = self.key_figure = None
        self._parents = None
        self.selection = SelectionEditor(context, editable=False)
        self.selection.info.setVisible(False)  # the authoring readout of its picked model, not the selected one
        self.selection.setFixedHeight(310)
        self.sliders = SliderPanel()
        self.monitors = MonitorPanel()
        self.devices = DevicePanel()
        self.takes = TakePanel()
        self.notice = TextLine()  # why the project cannot perform (or performs its last good models)
        self.notice.setVisible(False)
        self.calibration: CalibrationDialog | None = None
        self.ticks, self.meter = TickClock(), FrameMeter()
        self.frames = 0
        self._unpainted: list[float] = []
        self._drawn = False
        self._selected: str | None = None
        self._shown_key = None
        self._camera: np.ndarray | None = None
        self._pelvis = 0
        self._layout()
        self.timer = QTimer(self, interval=round(1000 / RATE_HZ), timerType=Qt.TimerType.PreciseTimer)
        self.timer.timeout.connect(self.tick)
        self.view.frameSwapped.connect(self._on_frame_swapped)
        self.sliders.theta_changed.connect(lambda j, v: self.session and self.session.manual.set_theta(j, v))
        self.sliders.phi_changed.connect(lambda j, v: self.session and self.session.manual.set_phi(j, v))
        self.sliders.execute_requested.connect(self.execute)
        self.selection.clicked.connect(self._on_selection_clicked)
        self.selection.double_clicked.connect(self._on_selection_double_clicked)
        self.devices.device_changed.connect(self._on_device_changed)
        self.devices.calibrate_requested.connect(self.open_calibration)
        self.takes.record_toggled.connect(self._on_record_toggled)
        self.takes.reset_requested.connect(self.reset_character)
        self.takes.replay_requested.connect(self.replay_take)
        self.takes.export_requested.connect(self._on_export_requested)
        self.space = QShortcut(QKeySequence(Qt.Key.Key_Space), self)
        self.space.setContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)  # only while the tab has focus
        self.space.activated.connect(self.execute)
        context.project_opened.connect(self._on_project_opened)
        context.built_changed.connect(self._on_built_changed)
        context.build_failed.connect(self._on_build_failed)
        if context.project is not None:
            self._on_project_opened()
        if context.built is not None:
            self._on_built_changed()

    def _layout(self) -> None:
        side = QWidget()
        column = QVBoxLayout(side)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(4)
        for widget in (self.devices, self.selection, self.sliders):
            column.addWidget(widget)
        column.addStretch(1)
        scroll = QScrollArea()
        scroll.setWidget(side)
        scroll.setWidgetResizable(True)
        scroll.setFixedWidth(360)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        scroll.setFrameShape(QFrame.Shape.NoFrame)
        bottom = QHBoxLayout()
        bottom.addWidget(self.monitors, 3)
        bottom.addWidget(self.takes, 2)
        stage = QVBoxLayout()
        stage.addWidget(self.notice)
        stage.addWidget(self.view, 1)
        stage.addLayout(bottom)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addLayout(stage, 1)
        layout.addWidget(scroll)

    # --- the per-frame path --------------------------------------------------------------------

    def tick(self) -> None:
        """One display frame: step the session with the real dt, set the figures, refresh readouts."""
        session = self.session
        if session is None:
            return
        dt = self.ticks.tick()
        out = session.step(dt)
        self.frames += 1
        if self.frames % MONITOR_EVERY == 0:  # before the figures: see _refresh_readouts
            self._refresh_readouts()
        changed = not np.array_equal(out.global_positions, self.figure.positions)
        if changed:
            self.figure.set_pose(out.global_positions)
        key = session.key_pose()
        if key is not self._shown_key:
            changed = True
            self._shown_key = key
            self.key_figure.set_visible(key is not None)
            if key is not None:
                self.key_figure.set_pose(key)
        changed |= self._follow(out.global_positions[self._pelvis], dt)
        arrivals = session.take_arrivals()
        if changed:  # else nothing is painted: a still character costs no GL frame
            self._unpainted.extend(arrivals)
            self._drawn = True

    def _follow(self, pelvis: np.ndarray, dt: float) -> bool:
        """Ease the camera toward the pelvis over the ground (time constant FOLLOW_S); True if it moved."""
        if self._camera is None:
            self._camera = pelvis.copy()
        else:
            step = (pelvis - self._camera) * min(1.0, dt / FOLLOW_S)
            if np.abs(step).max() < 1e-5:
                return False
            self._camera += step
        self.view.follow(self._camera)
        return True

    def _on_frame_swapped(self) -> None:
        """The first composition after a tick shows its pose; others (a panel repainting) do not count."""
        if self._drawn:
            self._drawn = False
            self.meter.painted(self._unpainted)
            self._unpainted = []

    def _refresh_readouts(self) -> None:
        """The selection point, monitors and device status. The selection view goes first: pyqtgraph
        queues its repaint, so queued before the GL view's update it joins the same composition."""
        session = self.session
        self.selection.set_point(session.controls.s)
        out = session.output
        model = session.selected_model
        n_phi = model.n_phi if model is not None else 0
        if out.selected != self._selected:
            self._selected = out.selected
            names = [f"φ{j + 1} {model.assignment.dof_of(j) or '—'}" for j in range(n_phi)]
            self.sliders.set_phi_names(names)
            self.monitors.phi.set_names(names + [f"φ{j + 1}" for j in range(len(names), len(self.sliders.phi))])
        self.monitors.show_step(session.controls, out, n_phi)
        if self.meter.paints and time.monotonic() - self.meter.paints[-1] > IDLE_S:
            self.monitors.rate.set_text("still: nothing to repaint")
        else:
            self.monitors.show_rate(self.meter.fps(), self.meter.latency_ms(50), self.meter.latency_ms(95))
        self.devices.refresh(session.driver.pipeline.tracked if session.device is not None else None)
        if session.playback is None and self.takes.message.text().startswith("Replaying"):
            self.takes.message.setText("Replay finished.")

    # --- actions -------------------------------------------------------------------------------

    def execute(self) -> None:
        """Play the selected action through (Space, double-click, the Execute button)."""
        if self.session is not None:
            self.session.manual.execute()

    def reset_character(self) -> None:
        if self.session is not None:
            self.session.reset()
            self._camera = None

    @property
    def recording(self) -> bool:
        return self.session is not None and self.session.recorder is not None

    def start_recording(self) -> None:
        if self.session is None or self.context.project is None or self.context.project.folder is None:
            self.takes.set_recording(False)
            self.takes.message.setText("Open (or save) a project first: takes go into its folder.")
            return
        kind = self.devices.kind
        self.session.start_recording(kind.label if kind and self.devices.device else "sliders")
        self.takes.set_recording(True)
        self.takes.message.setText("Recording…")

    def stop_recording(self) -> dict | None:
        """Save the take into the project's takes/ and add its record (undoable); the record."""
        recorder = self.session.stop_recording() if self.session is not None else None
        self.takes.set_recording(False)
        if recorder is None:
            return None
        if not len(recorder.take):
            self.takes.message.setText("Nothing was recorded.")
            return None
        project = self.context.project
        record = recorder.save(project.folder, next_take_stem(project.folder / TAKES), self._built.character)
        self.context.push(commands.add_take(project, record))
        self.takes.message.setText(f"Saved {record['file']} ({record['frames']} frames).")
        return record

    def replay_take(self, index: int) -> None:
        """Replay a take's controls from the start at real speed."""
        record = self.context.project.performance.takes[index]
        if self.session is None:
            return
        if "controls" not in record:
            self.takes.message.setText(f"{record['file']} has no controls file to replay.")
            return
        built = self._built
        try:
            steps = read_controls_jsonl(self.context.project.path(record["controls"]), built.pose.k,
                                        self.session.controller.max_phi)
        except (ValueError, OSError) as error:
            self.takes.message.setText(str(error))
            return
        self.session.replay(steps)
        self.takes.message.setText(f"Replaying {record['file']}…")

    def export_take(self, index: int, path: Path) -> None:
        """Copy a take's BVH to `path`."""
        record = self.context.project.performance.takes[index]
        shutil.copyfile(self.context.project.path(record["file"]), path)
        self.takes.message.setText(f"Exported {record['file']} to {path}.")

    def open_calibration(self) -> CalibrationDialog:
        """Open the calibration dialog on the frames of the current device."""
        if self.calibration is None:
            self.calibration = CalibrationDialog(self.context, self)
            self.calibration.finished.connect(self._on_calibration_finished)
            if self.session is not None:
                self.session.taps.append(self.calibration.feed)
        self.calibration.show()
        return self.calibration

    # --- handlers ------------------------------------------------------------------------------

    def _on_project_opened(self) -> None:
        """Another project: its takes; the performance waits for its models (built_changed)."""
        if self._project is not None:
            self._project.take_added.disconnect(self._on_takes_changed)
            self._project.take_removed.disconnect(self._on_takes_changed)
        if self.recording:
            self.session.stop_recording()
            self.takes.set_recording(False)
            self.takes.message.setText("The project changed: the recording was discarded.")
        self.session = self._built = None
        for figure in (self.figure, self.key_figure):  # the previous project's character goes
            if figure is not None:
                figure.set_visible(False)
        self.sliders.set_models([], 0)
        self.monitors.set_models([], [])
        self._show_notice("Building the models…")
        self._project = project = self.context.project
        self.takes.set_takes(project.performance.takes)
        project.take_added.connect(self._on_takes_changed)
        project.take_removed.connect(self._on_takes_changed)

    def _on_takes_changed(self, *args) -> None:
        self.takes.set_takes(self.context.project.performance.takes)

    def _on_built_changed(self) -> None:
        """New models (any edit rebuilds them): a new session, where the character stands and the
        sliders kept."""
        built, old = self.context.built, self.session
        self._show_notice(None)
        if self.recording:
            self.stop_recording()
        controller = built.controller()
        self.session = PerformanceSession(controller, built.hand_driver(controller))
        self._built = built  # the models the session performs (a take is saved on their character)
        self.session.device = self.devices.device
        if self.calibration is not None:
            self.session.taps.append(self.calibration.feed)
        self._set_figures(built)
        theta_names = [f"θ{j + 1} {built.pose.assignment.dof_of(j) or '—'}" for j in range(built.pose.k)]
        n_phi = controller.max_phi
        self.sliders.set_models(theta_names, n_phi)
        self.monitors.set_models(theta_names, [f"φ{j + 1}" for j in range(n_phi)])
        if old is not None:
            controller.reset(old.controller.position, old.controller.yaw)
            self._carry_inputs(old.manual, self.session.manual)
        else:
            self._camera = None
        self._selected = self._shown_key = None  # no key pose shown yet: the next tick shows it
        self.figure.set_visible(True)
        self.key_figure.set_visible(False)
        self._pelvis = built.features.pelvis
        self.ticks.restart()
        self.tick()

    def _on_build_failed(self, message: str) -> None:
        if self.session is None:
            self._show_notice(f"Cannot perform: {message}")
        else:
            self._show_notice(f"Performing the last built models; the project does not build: {message}")

    def _show_notice(self, text: str | None) -> None:
        """One line above the character (None hides it); the full text as its tooltip."""
        self.notice.set_text(text or "", "#e0a040")
        self.notice.setToolTip(text or "")
        self.notice.setVisible(text is not None)

    def _carry_inputs(self, old, new) -> None:
        """The slider and selection inputs into the new session, as far as the new models have them."""
        for name in ("theta", "phi"):
            values, kept = getattr(new, name), getattr(old, name)
            n = min(len(values), len(kept))
            values[:n] = kept[:n]
        new.s[:] = old.s
        self.sliders.set_values(new.theta, new.phi)

    def _set_figures(self, built) -> None:
        parents = built.character.skeleton.parents
        if self._parents is not None and self._parents.shape == parents.shape and (self._parents == parents).all():
            return
        for figure in (self.figure, self.key_figure):
            if figure is not None:
                self.view.removeItem(figure.bones)
                self.view.removeItem(figure.joints)
        hidden = built.features.ancestors
        self.key_figure = self.view.add_figure(parents, KEY_POSE_COLOR, 2.0, hidden)
        self.figure = self.view.add_figure(parents, hidden=hidden)
        self._parents = parents.copy()

    def _on_device_changed(self, device) -> None:
        if self.session is not None:
            self.session.device = device
        self.sliders.setEnabled(device is None)

    def _on_selection_clicked(self, x: float, y: float) -> None:
        if self.session is not None:
            self.session.manual.set_point(x, y)

    def _on_selection_double_clicked(self, x: float, y: float) -> None:
        self._on_selection_clicked(x, y)
        self.execute()

    def _on_record_toggled(self, checked: bool) -> None:
        if checked:
            self.start_recording()
        else:
            self.stop_recording()

    def _on_export_requested(self, index: int) -> None:
        record = self.context.project.performance.takes[index]
        path, _ = QFileDialog.getSaveFileName(self, "Export take", Path(record["file"]).name, "BVH (*.bvh)")
        if path:
            self.export_take(index, Path(path))

    def _on_calibration_finished(self) -> None:
        if self.session is not None and self.calibration.feed in self.session.taps:
            self.session.taps.remove(self.calibration.feed)
        self.calibration.deleteLater()
        self.calibration = None

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.ticks.restart()
        self.timer.start()

    def hideEvent(self, event) -> None:
        super().hideEvent(event)
        self.timer.stop()

    def closeEvent(self, event) -> None:
        if self.recording:
            self.stop_recording()
        self.devices.stop()
        super().closeEvent(event)
