"""An action control model tab: its examples and key poses, its components, and the time of no return."""
from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtWidgets import (
    QCheckBox, QDoubleSpinBox, QHBoxLayout, QHeaderView, QLabel, QMenu, QSpinBox, QSplitter, QTableWidget,
    QTableWidgetItem, QVBoxLayout, QWidget,
)

from studio.model.action_model import ActionModel, warp
from studio.model.assignment import ACTION_DOFS
from studio.project import ProjectError, authoring, commands

from .component_preview import (
    KEY_POSE_COLOR, ComponentPreview, ComponentTable, FigureRow,
    component_titles, link_selection,
)
from .context import ProjectContext
from .when_shown import when_shown
from .drag import MarkDrag

NO_RETURN_COLOR = (232, 163, 58)
CURVE_COLOR = (120, 170, 235)
KEY_MARK_COLOR = tuple(round(255 * c) for c in KEY_POSE_COLOR[:3])
SAMPLES = 241  # points per curve over normalised time
ROW_HEIGHT = 0.7  # of each example's row (1.0) taken by its curve


def fastest_joint_speed(model: ActionModel, example, t: np.ndarray) -> np.ndarray:
    """Speed (m/s) of the example's fastest joint at normalised times t (N,), through the model's time warp."""
    positions = model.features.decode(example.features).global_positions  # (T, J, 3)
    speed = np.linalg.norm(np.diff(positions, axis=0), axis=-1).max(axis=1) / example.frame_time  # (T-1,)
    frames = warp(t, model.t_key, example.key, len(example.features))
    return np.interp(frames, np.arange(len(speed)) + 0.5, speed)


class TimelineStrip(pg.PlotWidget):
    """Every example on one normalised-time axis (0, t_key, 1 aligned by the warp): one row each with
    its fastest joint's speed, its key pose mark at t_key, and the draggable time of no return."""

    def __init__(self, parent=None):
        super().__init__(parent, background=(30, 32, 38))
        self.setMenuEnabled(False)
        self.setMouseEnabled(False, False)
        self.hideButtons()
        self.getAxis("left").hide()
        self.setLabel("bottom", "normalised action time t")
        self.setToolTip("Every example on one time axis, aligned at the key pose: each row's curve is the speed of "
                        "its fastest joint (one scale for all rows); drag the orange line to set the time of no return")
        self.setMinimumHeight(150)
        self.region = pg.LinearRegionItem((0.5, 1.0), movable=False, brush=(*NO_RETURN_COLOR, 35),
                                          pen=pg.mkPen(None))
        self.key_line = pg.InfiniteLine(angle=90, movable=False,
                                        pen=pg.mkPen(KEY_MARK_COLOR, style=Qt.PenStyle.DashLine),
                                        label="key pose", labelOpts={"position": 0.05, "color": KEY_MARK_COLOR})
        self.line = pg.InfiniteLine(0.5, angle=90, movable=True, bounds=(0.0, 1.0),
                                    pen=pg.mkPen(NO_RETURN_COLOR, width=3), hoverPen=pg.mkPen((255, 220, 150), width=5),
                                    label="no return {value:.2f}",
                                    labelOpts={"position": 0.96, "color": NO_RETURN_COLOR, "fill": (30, 32, 38, 200)})
        self.marks = pg.ScatterPlotItem(size=9, brush=KEY_MARK_COLOR, pen=None)
        for item in (self.region, self.key_line, self.marks, self.line):
            self.addItem(item)
        self.curves: list[pg.PlotDataItem] = []
        self.labels: list[pg.TextItem] = []

    def set_model(self, model: ActionModel, labels: list[str]) -> None:
        """One row per example (the first on top); curves share one speed scale."""
        t = np.linspace(0.0, 1.0, SAMPLES)
        speeds = [fastest_joint_speed(model, e, t) for e in model.examples]
        scale = ROW_HEIGHT / max(max(s.max() for s in speeds), 1e-9)
        for item in self.curves + self.labels:
            self.removeItem(item)
        self.curves, self.labels = [], []
        m = len(speeds)
        key_y = []
        for i, (speed, label) in enumerate(zip(speeds, labels)):
            base = m - 1 - i
            curve = pg.PlotDataItem(t, base + 0.05 + scale * speed, pen=pg.mkPen(CURVE_COLOR, width=1.5))
            text = pg.TextItem(f"{label} · fastest joint: {speed.max():.1f} m/s at most", color=(210, 210, 220),
                               anchor=(0, 0),
                               fill=(30, 32, 38, 170))
            text.setPos(0.005, base + 1.0)
            self.curves.append(curve)
            self.labels.append(text)
            self.addItem(curve)
            self.addItem(text)
            key_y.append(base + 0.05 + scale * np.interp(model.t_key, t, speed))
        self.marks.setData([model.t_key] * m, key_y)
        self.key_line.setValue(model.t_key)
        self.setXRange(0.0, 1.0, padding=0.01)
        self.setYRange(0.0, m + 0.3, padding=0.02)
        self.set_no_return(model.no_return)

    def set_no_return(self, value: float) -> None:
        """Move the mark and the shaded 'plays out by itself' region (no signals)."""
        self.line.setValue(value)  # emits no sigDragged / sigPositionChangeFinished, so no edit
        self.region.setRegion((value, 1.0))


class ActionModelTab(QWidget):
    """One action model; edits go through commands, the view follows `context.built`."""

    def __init__(self, context: ProjectContext, model_name: str, parent=None):
        super().__init__(parent)
        self.context, self.model_name = context, model_name
        self.no_return_drag = MarkDrag(context, lambda: ("no_return", self.model_name),
                                       lambda: context.project.action_model(self.model_name).no_return,
                                       lambda new: commands.set_no_return(context.project, self.model_name, new))

        self.title = QLabel()
        self.title.setTextFormat(Qt.TextFormat.RichText)
        self.statement = QLabel()
        self.statement.setWordWrap(True)
        self.statement.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.components_spin = QSpinBox()
        self.components_spin.setRange(1, 5)
        self.components_spin.setPrefix("components n' = ")
        self.components_spin.setKeyboardTracking(False)
        self.components_spin.valueChanged.connect(self._on_components)
        self.components_spin.setToolTip("n': how many key-pose components the left fingers control (METHOD §6)")
        self.moves_body = QCheckBox("moves the body")
        self.moves_body.setToolTip("A walk, step or jump: when it completes, the character stays where it ended")
        self.moves_body.toggled.connect(self._on_moves_body)
        self.no_return_spin = QDoubleSpinBox(minimum=0.0, maximum=1.0, singleStep=0.01, decimals=2)
        self.no_return_spin.setPrefix("no return t = ")
        self.no_return_spin.setKeyboardTracking(False)
        self.no_return_spin.setToolTip("Time of no return (normalised action time): past it the action plays out "
                                       "by itself; or drag the orange line below")
        self.no_return_spin.valueChanged.connect(self._on_no_return_spin)
        self.examples = QTableWidget(0, 4)
        self.examples.setHorizontalHeaderLabels(("Motion", "Trim", "Key", "Duration"))
        self.examples.horizontalHeaderItem(2).setToolTip("The frame of the primary key pose")
        self.examples.verticalHeader().hide()
        self.examples.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        columns = self.examples.horizontalHeader()  # a long motion id elides; trim, key and duration stay whole
        columns.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        for column in (1, 2, 3):
            columns.setSectionResizeMode(column, QHeaderView.ResizeMode.ResizeToContents)
        self.examples.setSelectionBehavior(QTableWidget.SelectionBehavior.SelectRows)
        self.examples.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.examples.customContextMenuRequested.connect(self._on_examples_menu)
        self.examples.setToolTip("The model's example motions; right-click to remove one. Add more by dragging "
                                 "motions onto the model's group in the motion list")
        self._menu: QMenu | None = None
        self.key_poses = FigureRow()
        self.table = ComponentTable()
        self.table.assignment_chosen.connect(self._on_assignment)
        self.preview = ComponentPreview(average_color=KEY_POSE_COLOR, symbol="φ")
        link_selection(self.table, self.preview)
        self.timeline = TimelineStrip()
        self.timeline.line.sigDragged.connect(self._on_no_return_dragged)
        self.timeline.line.sigPositionChangeFinished.connect(self._on_no_return_released)

        header = QHBoxLayout()
        header.addWidget(self.title, 1)
        header.addWidget(self.components_spin)
        header.addWidget(self.no_return_spin)
        header.addWidget(self.moves_body)
        left = QSplitter(Qt.Orientation.Vertical)
        left.addWidget(self.examples)
        key_box = QWidget()
        key_layout = QVBoxLayout(key_box)
        key_layout.setContentsMargins(0, 0, 0, 0)
        key_layout.addWidget(QLabel("Primary key poses of the examples"))
        key_layout.addWidget(self.key_poses, 1)
        left.addWidget(key_box)
        right = QSplitter(Qt.Orientation.Vertical)
        right.addWidget(self.table)
        right.addWidget(self.preview)
        right.setSizes([120, 400])
        top = QSplitter()
        top.addWidget(left)
        top.addWidget(right)
        top.setSizes([330, 950])
        self.body = body = QSplitter(Qt.Orientation.Vertical)
        body.addWidget(top)
        body.addWidget(self.timeline)
        body.setSizes([560, 200])
        layout = QVBoxLayout(self)
        layout.addLayout(header)
        layout.addWidget(self.statement)
        layout.addWidget(body, 1)

        refresh = when_shown(self, self._on_built)  # a hidden tab redraws when shown
        context.built_changed.connect(refresh)
        context.build_failed.connect(refresh)
        self._on_built()

    def set_model_name(self, name: str) -> None:
        self.model_name = name
        self._on_built()

    @property
    def model(self) -> ActionModel | None:
        """The built model of this name, None where it is not built (or no longer in the project)."""
        built, project = self.context.built, self.context.project
        if built is None or self.model_name not in {spec.name for spec in project.action_models}:
            return None
        return next((a for a in built.actions if a.name == self.model_name), None)

    # --- model -> view -------------------------------------------------------------------------

    def _on_built(self, *_message) -> None:
        model, project = self.model, self.context.project
        spec = next((m for m in project.action_models if m.name == self.model_name), None) if project else None
        self.setEnabled(spec is not None)
        self.body.setVisible(model is not None)  # never another model's views
        if spec is not None:  # its settings may be edited while it is not built
            with QSignalBlocker(self.components_spin), QSignalBlocker(self.no_return_spin), \
                    QSignalBlocker(self.moves_body):
                self.components_spin.setValue(spec.components)
                self.no_return_spin.setValue(spec.no_return)
                self.moves_body.setChecked(spec.moves_body)
        if model is None:
            built = self.context.built
            why = (built.skipped.get(self.model_name) if built is not None else None) or ""
            why = why.removeprefix("not built: ")
            if spec is None:
                self.title.setText(f"No action model named {self.model_name!r}")
                self.statement.clear()
            elif why:
                self.title.setText(f"<b>{self.model_name}</b>: not built")
                self.statement.setText(f"{why[:1].upper()}{why[1:]}. Right-click its red motions in the motion "
                                       "list ▸ Locate File…")
            else:
                self.title.setText(f"<b>{self.model_name}</b>: not built yet")
                self.statement.setText("The models build a moment after each edit; the status bar says why when "
                                       "they cannot.")
            return
        clips = [project.motion(i) for i in spec.examples]
        self.title.setText(f"<b>{model.name}</b> — {len(model.examples)} examples, "
                           f"key pose at t = {model.t_key:.2f}, "
                           f"round trip ≤ {self.context.built.round_trip_mm[model.name]:.1f} mm")
        self.statement.setText(model.fingers_statement())
        self._show_examples(model, clips)
        self.table.set_model(model, ACTION_DOFS, spec.assignment)
        self.preview.set_model(model.features, model.n_phi, lambda phi: model.key_pose(phi).global_positions,
                               component_titles(model, "φ"))
        labels = [f"{c.id} · frames {c.trim[0]}–{c.trim[1]} · key {c.key_frame}" for c in clips]
        self.timeline.set_model(model, labels)

    def _show_examples(self, model: ActionModel, clips) -> None:
        self.examples.setRowCount(len(clips))
        for i, (clip, example) in enumerate(zip(clips, model.examples)):
            values = (clip.id, f"{clip.trim[0]}–{clip.trim[1]}", str(clip.key_frame), f"{example.duration:.2f} s")
            for column, text in enumerate(values):
                self.examples.setItem(i, column, QTableWidgetItem(text))
            self.examples.item(i, 0).setToolTip(clip.id)
        features = model.features
        keys = [features.decode(e.features[e.key]).global_positions for e in model.examples]
        self.key_poses.set_poses(features.character, features.ancestors, keys,
                                 [k[features.pelvis] for k in keys], [KEY_POSE_COLOR] * len(keys))

    # --- view -> commands ----------------------------------------------------------------------

    def _push(self, command) -> None:
        if command is not None:
            self.context.push(command)

    def _on_components(self, count: int) -> None:
        self._push(commands.component_count_command(self.context.project, self.model_name, count))

    def _on_moves_body(self, moves: bool) -> None:
        self._push(commands.set_moves_body(self.context.project, self.model_name, moves))

    def _on_assignment(self, component: int, dof: str | None) -> None:
        self._push(commands.assignment_command(self.context.project, self.model_name, component, dof))

    def _on_no_return_spin(self, value: float) -> None:
        command = commands.set_no_return(self.context.project, self.model_name, round(value, 3))
        command.merge_id = None  # typed: its own step, not the continuation of a drag
        self._push(command)

    def _on_examples_menu(self, point) -> None:
        rows = sorted({index.row() for index in self.examples.selectedIndexes()})
        ids = [self.examples.item(row, 0).text() for row in rows]
        if not ids:
            return
        menu = QMenu(self.examples)
        remove = menu.addAction(f"Remove {', '.join(ids)} from {self.model_name}")
        remove.triggered.connect(lambda: self._remove_examples(ids))
        self._menu = menu
        menu.popup(self.examples.viewport().mapToGlobal(point))

    def _remove_examples(self, ids: list[str]) -> None:
        try:
            self._push(authoring.remove_action_examples(self.context.project, self.model_name, ids))
        except ProjectError as error:
            self.context.edit_failed.emit(str(error))

    def _on_no_return_dragged(self) -> None:
        """The shaded region follows the line; the one command comes on release."""
        value = round(float(self.timeline.line.value()), 3)
        self.no_return_drag.moved(value)
        self.timeline.region.setRegion((value, 1.0))

    def _on_no_return_released(self) -> None:
        if not self.no_return_drag.finished() and self.model is not None:
            self.timeline.set_no_return(self.context.project.action_model(self.model_name).no_return)
