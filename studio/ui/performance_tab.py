"""The live performance: the character at display rate, driven by a hand device or the sliders.

Each timer tick (60 Hz) steps a `studio.runtime.session.PerformanceSession` with the real elapsed
dt (it drains the device, feeds the hand driver, steps the controller) and shows the pose on the
`PerformanceStage`, whose GL frame swap closes the input-to-display latency of the inputs shown.
Monitors and the device status refresh every few ticks; nothing is rebuilt per frame. The take
panel's work (record, replay, export) is `TakeActions`'.
"""
from __future__ import annotations

import time

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QKeySequence, QShortcut
from PySide6.QtWidgets import QFrame, QHBoxLayout, QScrollArea, QVBoxLayout, QWidget

from studio.runtime.session import PerformanceSession
from studio.runtime.timing import TickClock

from .calibration_dialog import CalibrationDialog
from .context import ProjectContext
from .device_panel import DevicePanel
from .monitors import MonitorPanel, TextLine
from .performance_stage import PerformanceStage
from .selection_editor import SelectionEditor
from .slider_panel import SliderPanel
from .take_actions import TakeActions
from .take_panel import TakePanel
from .vmc_panel import VmcPanel

RATE_HZ = 60
MONITOR_EVERY = 3
"""Ticks between refreshes of the selection point, the monitors and the device status (20 Hz at
60 Hz): each costs a raster repaint of its panel before the window is composed."""
WHEEL_T = 0.05
"""How far one notch of the mouse wheel over the selection space pushes t."""
IDLE_S = 0.5
"""With no paint for this long the rate readout says the character is still."""


def frame_interval_ms(screen) -> int:
    """The tick's period on `screen`: its refresh rate's frame, in whole milliseconds (RATE_HZ's
    where the screen does not say)."""
    return int(1000 / (screen.refreshRate() or RATE_HZ))


class PerformanceTab(QWidget):
    """Perform the open project's built models live; record takes into the project; stream the
    character over the VMC protocol (its address kept in `settings`)."""

    def __init__(self, context: ProjectContext, parent=None, settings=None):
        super().__init__(parent)
        self.context = context
        self.session: PerformanceSession | None = None
        self._project = None
        self.stage = PerformanceStage()
        self.selection = SelectionEditor(context, editable=False)
        self.selection.info.setVisible(False)  # the authoring readout of its picked model, not the selected one
        self.selection.setFixedHeight(310)
        self.sliders = SliderPanel()
        self.monitors = MonitorPanel()
        self.devices = DevicePanel()
        self.vmc = VmcPanel(settings)
        self.takes = TakePanel()
        self.notice = TextLine()  # why the project cannot perform (or performs its last good models)
        self.notice.setVisible(False)
        self.take_actions = TakeActions(context, self.takes, self, self._source)
        self.calibration: CalibrationDialog | None = None
        self.ticks = TickClock()
        self.frames = 0
        self._selected: str | None = None
        self._pelvis = 0
        self._layout()
        self.timer = QTimer(self, interval=round(1000 / RATE_HZ), timerType=Qt.TimerType.PreciseTimer)
        self.timer.timeout.connect(self.tick)
        self.sliders.theta_changed.connect(lambda j, v: self.session and self.session.manual.set_theta(j, v))
        self.sliders.phi_changed.connect(lambda j, v: self.session and self.session.manual.set_phi(j, v))
        self.sliders.t_changed.connect(lambda v: self.session and self.session.manual.set_t(v))
        self.sliders.execute_requested.connect(self.execute)
        self.selection.clicked.connect(self._on_selection_clicked)
        self.selection.double_clicked.connect(self._on_selection_double_clicked)
        self.selection.wheeled.connect(self._on_selection_wheeled)
        self.devices.device_changed.connect(self._on_device_changed)
        self.devices.calibrate_requested.connect(self.open_calibration)
        self.takes.reset_requested.connect(self.reset_character)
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
        for widget in (self.devices, self.vmc, self.selection, self.sliders):
            column.addWidget(widget)
        column.addStretch(1)
        scroll = QScrollArea()
        scroll.setWidget(side)
        scroll.setWidgetResizable(True)
        scroll.setFixedWidth(330)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        scroll.setFrameShape(QFrame.Shape.NoFrame)
        bottom = QHBoxLayout()
        bottom.addWidget(self.monitors, 3)
        bottom.addWidget(self.takes, 2)
        centre = QVBoxLayout()
        centre.addWidget(self.notice)
        centre.addWidget(self.stage.view.widget, 1)
        centre.addLayout(bottom)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addLayout(centre, 1)
        layout.addWidget(scroll)

    # --- the per-frame path --------------------------------------------------------------------

    def tick(self) -> None:
        """One display frame: step the session with the real dt, set the figures, refresh readouts."""
        session = self.session
        if session is None:
            return
        dt = self.ticks.tick()
        out = session.step(dt)
        self.vmc.send(out.pose)
        self.stage.show(out.global_positions, session.key_pose(), self._pelvis, dt, session.take_arrivals())
        self.frames += 1
        if self.frames % MONITOR_EVERY == 0:  # after the figures: the pose is on screen first
            self._refresh_readouts()

    def _refresh_readouts(self) -> None:
        """The selection point, monitors and device status (raster widgets: their repaints are queued
        and flushed apart from the GL view's own swap)."""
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
            self.monitors.fingers.set_text(f"{model.name}: {model.fingers_effect()}" if model is not None else "")
        self.monitors.show_step(session.controls, out, n_phi)
        meter = self.stage.meter
        if meter.paints and time.monotonic() - meter.paints[-1] > IDLE_S:
            self.monitors.rate.set_text("still: nothing to repaint")
        else:
            self.monitors.show_rate(meter.fps(), meter.latency_ms(50), meter.latency_ms(95))
        self.devices.refresh(session.driver.pipeline.tracked if session.device is not None else None)
        self.vmc.refresh()
        self.take_actions.refresh()

    # --- actions -------------------------------------------------------------------------------

    def execute(self) -> None:
        """Play the selected action through (Space, double-click, the Execute button)."""
        if self.session is not None:
            self.session.manual.execute()

    def frame_character(self) -> None:
        """View ▸ Frame Character (F)."""
        self.stage.frame_character()

    def reset_character(self) -> None:
        if self.session is not None:
            self.session.reset()
            self.stage.reset_camera()

    def _source(self) -> str:
        """What drives the performance now: the device's kind, or the sliders."""
        kind = self.devices.kind
        return kind.label if kind and self.devices.device else "sliders"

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
        self.take_actions.discard("The project changed: the recording was discarded.")
        self.session = None
        self.vmc.set_controller(None)
        self.take_actions.bind(None)
        self.stage.hide_figures()  # the previous project's character goes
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
        if self.take_actions.recording:
            self.take_actions.stop()
        controller = built.controller()
        self.session = PerformanceSession(controller, built.hand_driver(controller))
        self.vmc.set_controller(controller)
        self.take_actions.bind(self.session, built)
        self.session.device = self.devices.device
        if self.calibration is not None:
            self.session.taps.append(self.calibration.feed)
        self.stage.set_character(built.character, built.features.ancestors)
        theta_names = [f"θ{j + 1} {built.pose.assignment.dof_of(j) or '—'}" for j in range(built.pose.k)]
        n_phi = controller.max_phi
        self.sliders.set_models(theta_names, n_phi)
        self.monitors.set_models(theta_names, [f"φ{j + 1}" for j in range(n_phi)])
        if old is not None:
            controller.reset(old.controller.position, old.controller.yaw)
            self._carry_inputs(old.manual, self.session.manual)
        else:
            self.stage.reset_camera()
        self._selected = None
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
        new.t = old.t
        self.sliders.set_values(new.theta, new.phi, new.t)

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

    def _on_selection_wheeled(self, notches: float) -> None:
        """The wheel pushes t as the t slider does (forward: further through the action)."""
        if self.session is not None and self.session.device is None and self.session.controller.actions:
            manual = self.session.manual
            manual.set_t(manual.t + WHEEL_T * notches)
            self.sliders.set_values(manual.theta, manual.phi, manual.t)

    def _on_calibration_finished(self) -> None:
        if self.session is not None and self.calibration.feed in self.session.taps:
            self.session.taps.remove(self.calibration.feed)
        self.calibration.deleteLater()
        self.calibration = None

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.timer.setInterval(frame_interval_ms(self.screen()))
        self.ticks.restart()
        self.timer.start()

    def hideEvent(self, event) -> None:
        super().hideEvent(event)
        self.timer.stop()

    def closeEvent(self, event) -> None:
        if self.take_actions.recording:
            self.take_actions.stop()
        self.devices.stop()
        self.vmc.stop()
        super().closeEvent(event)
