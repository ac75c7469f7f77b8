"""The pose control model tab: example poses, k, build status, scree plot, components and their preview."""
from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtWidgets import (
    QHBoxLayout, QHeaderView, QLabel, QPushButton, QSpinBox, QSplitter, QTableWidget, QTableWidgetItem, QVBoxLayout,
    QWidget,
)

from studio.model.assignment import POSE_DOFS
from studio.project import commands

from .component_preview import ComponentPreview, ComponentTable, component_titles, link_selection
from .context import ProjectContext
from .follow import follow
from .when_shown import when_shown

BAR = (110, 150, 220)
BAR_SELECTED = (232, 163, 58)


class PoseModelTab(QWidget):
    """Edits the pose model through commands; rebuilds its view from `context.built`."""

    def __init__(self, context: ProjectContext, parent=None):
        super().__init__(parent)
        self.context = context

        self.examples = QTableWidget(0, 2)
        self.examples.setHorizontalHeaderLabels(("Motion", "Frame"))
        self.examples.verticalHeader().hide()
        self.examples.setSelectionBehavior(QTableWidget.SelectionBehavior.SelectRows)
        self.examples.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.examples.horizontalHeader().setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        self.examples.setToolTip("The pose model's example poses; add them in the motion panel")
        self.remove_button = QPushButton("Remove pose")
        self.remove_button.setToolTip("Remove the selected example poses (one undo step)")
        self.remove_button.clicked.connect(self._on_remove)
        self.k_spin = QSpinBox()
        self.k_spin.setRange(1, 8)
        self.k_spin.setKeyboardTracking(False)
        self.k_spin.setPrefix("k = ")
        self.k_spin.valueChanged.connect(self._on_k)
        self.k_spin.setToolTip("k: how many principal components the pose model keeps (the right hand drives 6)")
        self.build_button = QPushButton("Build")
        self.build_button.setToolTip("Build the models now (they also rebuild a moment after each edit)")
        self.build_button.clicked.connect(context.rebuild)
        self.status = QLabel()
        self.status.setWordWrap(True)
        self.status.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.scree = pg.PlotWidget(background=(30, 32, 38))
        self.scree.setMenuEnabled(False)
        self.scree.setMouseEnabled(False, False)
        self.scree.setLabel("left", "explained variance", units="%")
        self.scree.setLabel("bottom", "component")
        self.scree.setMinimumHeight(160)
        self.scree.setToolTip("Explained variance per component (bars) and in total (line)")
        self.bars = pg.BarGraphItem(x=[], height=[], width=0.7)
        self.cumulative = pg.PlotDataItem(pen=pg.mkPen((200, 200, 210), width=1.5), symbol="o", symbolSize=5)
        self.scree.addItem(self.bars)
        self.scree.addItem(self.cumulative)

        self.table = ComponentTable()
        self.table.assignment_chosen.connect(self._on_assignment)
        self.preview = ComponentPreview()
        link_selection(self.table, self.preview)
        self.preview.selected_changed.connect(self._show_scree)

        left = QVBoxLayout()
        left.addWidget(QLabel("Example poses (add them in the motion panel)"))
        left.addWidget(self.examples, 2)
        left.addWidget(self.remove_button)
        row = QHBoxLayout()
        row.addWidget(self.k_spin)
        row.addWidget(self.build_button)
        left.addLayout(row)
        left.addWidget(self.status)
        left.addWidget(self.scree, 1)
        left_box = QWidget()
        left_box.setLayout(left)
        right = QSplitter(Qt.Orientation.Vertical)
        right.addWidget(self.table)
        right.addWidget(self.preview)
        right.setStretchFactor(1, 3)
        splitter = QSplitter()
        splitter.addWidget(left_box)
        splitter.addWidget(right)
        splitter.setStretchFactor(1, 3)
        splitter.setSizes([300, 980])
        right.setSizes([210, 590])
        layout = QVBoxLayout(self)
        layout.addWidget(splitter)

        refresh = when_shown(self, self._show_build)  # a hidden tab redraws when shown
        context.built_changed.connect(refresh)
        context.build_failed.connect(refresh)
        self._shown_built = None
        follow(context, self, {name: self._show_examples
                         for name in ("pose_example_added", "pose_example_removed", "motion_renamed")})
        if context.built is not None:
            self._on_built()
        elif context.project is not None:
            self._show_examples()

    # --- model -> view -------------------------------------------------------------------------

    def _show_build(self) -> None:
        """The latest models, and why the last build failed if it did."""
        if self.context.built is not None and self.context.built is not self._shown_built:
            self._on_built()
        if self.context.builder.error is not None:
            self._on_build_failed(self.context.builder.error)

    def _on_built(self) -> None:
        built, spec = self.context.built, self.context.project.pose_model
        self._shown_built = built
        pose = built.pose
        for view in (self.table, self.preview, self.scree):
            view.setEnabled(True)
        self._show_examples()
        with QSignalBlocker(self.k_spin):
            self.k_spin.setValue(spec.k)
        dropped = f"; the examples span only {pose.k} of the {spec.k} components asked for" if pose.pca.dropped else ""
        self.status.setStyleSheet("")
        self.status.setText(f"Built: {len(built.pose_examples)} poses → {pose.k} components, "
                            f"{100 * pose.pca.explained.sum():.1f} % of the variance{dropped}; "
                            f"round trip ≤ {built.round_trip_mm['pose model']:.1f} mm"
                            + (f". B{built.skipped['pose model'][1:]}" if "pose model" in built.skipped else ""))
        self.table.set_model(pose, POSE_DOFS, spec.assignment)
        self.preview.set_model(built.features, pose.k, lambda theta: pose.synthesize(theta).global_positions,
                               component_titles(pose))
        self._show_scree()

    def _on_build_failed(self, message: str) -> None:
        self._show_examples()
        for view in (self.table, self.preview, self.scree):
            view.setEnabled(self.context.built is not None)  # greyed: the last good models of this project
        self.status.setStyleSheet("color: #ff7a6a")
        self.status.setText(f"Build failed: {message}")

    def _show_examples(self) -> None:
        examples = self.context.project.pose_model.examples
        self.examples.setRowCount(len(examples))
        for i, example in enumerate(examples):
            self.examples.setItem(i, 0, QTableWidgetItem(example.motion))
            frame = QTableWidgetItem(str(example.frame))
            frame.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            self.examples.setItem(i, 1, frame)

    def _show_scree(self) -> None:
        pca = self.context.built.pose.pca
        x = np.arange(1, pca.k + 1)
        percent = 100 * pca.explained
        brushes = [BAR_SELECTED if j == self.preview.selected else BAR for j in range(pca.k)]
        self.bars.setOpts(x=x, height=percent, width=0.7, brushes=brushes, pens=[None] * pca.k)
        self.cumulative.setData(x, np.cumsum(percent))
        self.scree.setXRange(0.4, pca.k + 0.6, padding=0)
        self.scree.setYRange(0, 100, padding=0.02)
        self.scree.getAxis("bottom").setTicks([[(int(i), f"PC{i}") for i in x]])

    # --- view -> commands ----------------------------------------------------------------------

    def _push(self, command) -> None:
        if command is not None:
            self.context.push(command)

    def _on_remove(self) -> None:
        rows = sorted({index.row() for index in self.examples.selectedIndexes()}, reverse=True)
        project = self.context.project
        steps = [commands.remove_pose_example(project, row) for row in rows]
        if steps:
            self._push(steps[0] if len(steps) == 1 else commands.Macro(f"Remove {len(steps)} poses", steps))

    def _on_k(self, k: int) -> None:
        self._push(commands.component_count_command(self.context.project, None, k))

    def _on_assignment(self, component: int, dof: str | None) -> None:
        self._push(commands.assignment_command(self.context.project, None, component, dof))

