"""What each principal component does, shared by the pose and action model tabs.

`FigureRow`: a GL view with poses side by side on the ground. `ComponentPreview`: for every
component its pose at θ_j = −1, 0, +1 (the original's Figures 4 and 5) and a sweep slider for the
selected one. `ComponentTable`: explained variance, hand DOF (editable), w_min, w_max, |ΔC|.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from PySide6.QtCore import QEvent, QObject, QSignalBlocker, Qt, Signal
from PySide6.QtGui import QColor, QVector3D
from PySide6.QtWidgets import (
    QComboBox, QFrame, QGridLayout, QHBoxLayout, QLabel, QSizePolicy, QSlider, QTableWidget, QTableWidgetItem,
    QVBoxLayout, QWidget,
)

from studio.model.character import Character
from studio.model.continuity import change_of
from studio.model.features import FeatureSpace

from .thumbnail import ThumbnailView
from .viewport import Figure

MIN_COLOR = (0.40, 0.65, 1.0, 1.0)
AVERAGE_COLOR = (0.88, 0.88, 0.92, 1.0)
MAX_COLOR = (1.0, 0.62, 0.25, 1.0)
KEY_POSE_COLOR = (0.95, 0.30, 0.30, 1.0)
SWEEP_COLOR = (0.45, 1.0, 0.55, 1.0)
GHOST_COLOR = (0.7, 0.7, 0.76, 1.0)
GHOST_ALPHA = 0.35
SELECTED_STYLE = "QFrame#cell { border: 2px solid #e8a33a; }"
CELL_STYLE = "QFrame#cell { border: 2px solid transparent; }"


def _html(color) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in color[:3])


def _ground(point: np.ndarray) -> np.ndarray:
    return np.array([point[0], 0.0, point[2]])


class FigureRow(ThumbnailView):
    """Poses side by side along x on the ground, each moved so that its anchor (e.g. the pelvis of
    the average pose) stands at its slot: shifts relative to the anchor stay visible. Optional
    ghosts (translucent bodies) share the slots; the camera frames the whole row from the front."""

    MARGIN = 0.1  # metres between neighbouring figures
    FOV = 35.0  # horizontal field of view, degrees: narrow, so near and far limbs keep their size
    FILL = 0.85  # of the view's height (or width) the row's bounding box takes

    def __init__(self, parent=None, detail: str = "coarse"):
        super().__init__(parent, detail)
        self.setMinimumSize(120, 100)
        self.figures: list[Figure] = []
        self.ghosts: list[Figure] = []
        self._character: Character | None = None
        self._hidden: tuple[int, ...] = ()
        self.slots = np.zeros(0)
        """(N,) x of each figure's slot, metres."""
        self.extent = (1.0, 1.8, 0.0)
        """Width, height and reach toward the camera of what is shown, metres."""
        self.scene.opts["fov"] = self.FOV

    def set_poses(self, character: Character, hidden: Sequence[int], poses: Sequence[np.ndarray],
                  anchors: Sequence[np.ndarray], colors: Sequence, ghosts: Sequence[np.ndarray] = ()) -> None:
        """Show poses (each (J, 3) metres, y up); anchors (N, 3) are the points put at the slots."""
        self._ensure(character, tuple(hidden), len(poses), len(ghosts))
        shifted = [np.asarray(p) - _ground(a) for p, a in zip(poses, anchors)]
        ghost_shifted = [np.asarray(g) - _ground(a) for g, a in zip(ghosts, anchors)]
        shape = (self.figures or self.ghosts)[0].shape
        every = np.concatenate([shape.outline(p) for p in shifted + ghost_shifted])
        half_width = max(np.abs(every[:, 0]).max(), 0.25)
        spacing = 2 * half_width + self.MARGIN
        self.slots = (np.arange(len(poses)) - (len(poses) - 1) / 2) * spacing
        for i, (figure, pose) in enumerate(zip(self.figures, shifted)):
            figure.set_color(colors[i])
            figure.set_pose(pose + [self.slots[i], 0.0, 0.0])
        for i, (ghost, pose) in enumerate(zip(self.ghosts, ghost_shifted)):
            ghost.set_pose(pose + [self.slots[i], 0.0, 0.0])
        self.set_extent((len(poses) * spacing, float(max(every[:, 1].max(), 0.5)), float(max(every[:, 2].max(), 0.0))))

    def set_extent(self, extent: tuple[float, float, float]) -> None:
        """Frame `extent` (width, height, reach, metres) rather than the row's own, e.g. the largest
        of several rows', so that they all show the character at one scale."""
        self.extent = extent
        self._frame()

    def move_figure(self, i: int, pose: np.ndarray, anchor: np.ndarray) -> None:
        """Re-pose figure i at its slot, keeping the row's layout and camera."""
        self.figures[i].set_pose(np.asarray(pose) - _ground(anchor) + [self.slots[i], 0.0, 0.0])

    def _ensure(self, character, hidden, count, ghost_count) -> None:
        """Figures and ghosts for this character, created or removed to match the counts."""
        if character is not self._character or self._hidden != hidden:
            for figure in self.figures + self.ghosts:
                figure.remove()
            self.figures, self.ghosts = [], []
            self._character, self._hidden = character, hidden
        while len(self.figures) > count:
            self.figures.pop().remove()
        while len(self.ghosts) > ghost_count:
            self.ghosts.pop().remove()
        while len(self.figures) < count:
            self.figures.append(self.scene.add_figure(character, hidden=hidden))
        while len(self.ghosts) < ghost_count:
            self.ghosts.append(self.scene.add_figure(character, GHOST_COLOR, hidden, alpha=GHOST_ALPHA))

    def _frame(self) -> None:
        """Camera in front of the row, far enough for its width and height to fit this view."""
        width, height, reach = self.extent
        aspect = max(self.height(), 1) / max(self.width(), 1)
        tan_half = np.tan(np.radians(self.FOV / 2))
        distance = max(width / 2 / tan_half, height / 2 / (tan_half * aspect)) / self.FILL + reach
        self.scene.setCameraPosition(pos=QVector3D(0.0, 0.0, height / 2), distance=float(distance), elevation=8,
                                     azimuth=-90)

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._frame()


class ComponentPreview(QWidget):
    """A grid of `FigureRow`s (component j at θ_j = −1, 0, +1, the others 0) and a sweep view:
    the selected component at the slider's θ_j over a ghost of the average pose."""

    selected_changed = Signal(int)
    TITLE_HEIGHT = 20  # pixels above each cell's view

    def __init__(self, parent=None, average_color=AVERAGE_COLOR, symbol: str = "θ"):
        super().__init__(parent)
        self.average_color, self.symbol = average_color, symbol
        self.cells: list[tuple[QFrame, QLabel, FigureRow]] = []
        self.selected = 0
        self._count = 0
        self._pose_of: Callable[[np.ndarray], np.ndarray] | None = None
        self._average = self._anchor = None
        self._titles: list[str] = []

        self.grid = QGridLayout()
        self.grid.setSpacing(4)
        self.legend = QLabel(" · ".join(
            f"<span style='color:{_html(color)}'>■</span> {symbol}<sub>j</sub> = {value}"
            for color, value in ((MIN_COLOR, "−1"), (average_color, "0"), (MAX_COLOR, "+1"))))
        self.legend.setStyleSheet("background: #1e2026; color: #d8d8de; padding: 2px 6px;")
        grid_column = QVBoxLayout()
        grid_column.setContentsMargins(0, 0, 0, 0)
        grid_column.addWidget(self.legend)
        grid_column.addLayout(self.grid)
        grid_column.addStretch(1)
        self.grid_box = grid_box = QWidget()
        grid_box.setLayout(grid_column)
        self._columns = 0
        self.sweep_title = QLabel()
        self.sweep_title.setWordWrap(True)
        self.sweep_view = FigureRow(detail="fine")
        self.sweep_view.setMinimumSize(220, 260)
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setRange(-100, 100)
        self.slider.setPageStep(25)
        self.slider.setTickPosition(QSlider.TickPosition.TicksBelow)
        self.slider.setTickInterval(50)
        self.slider.valueChanged.connect(self._update_sweep)
        self.slider.setToolTip("Sweep the selected component's weight from -1 to +1, the others at 0")
        self.sweep_label = QLabel()
        sweep = QVBoxLayout()
        sweep.addWidget(self.sweep_title)
        sweep.addWidget(self.sweep_view, 1)
        sweep.addWidget(self.slider)
        sweep.addWidget(self.sweep_label)
        sweep_box = QWidget()
        sweep_box.setLayout(sweep)
        sweep_box.setMaximumWidth(340)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(grid_box, 3)
        layout.addWidget(sweep_box, 1)

    @property
    def sweep_value(self) -> float:
        """The selected component's coefficient in the sweep view, in [-1, 1]."""
        return self.slider.value() / 100

    def set_model(self, features: FeatureSpace, count: int, pose_of: Callable[[np.ndarray], np.ndarray],
                  titles: Sequence[str]) -> None:
        """Show `count` components; pose_of maps coefficients (count,) to joint positions (J, 3)."""
        self._count, self._pose_of, self._titles = count, pose_of, list(titles)
        character, hidden = features.character, features.ancestors
        self._average = pose_of(np.zeros(count))
        self._anchor = self._average[features.pelvis]
        while len(self.cells) < count:
            self._add_cell()
        for j, (cell, title, row) in enumerate(self.cells):
            cell.setVisible(j < count)
            if j >= count:
                continue
            unit = np.eye(count)[j]
            poses = [pose_of(-unit), self._average, pose_of(unit)]
            title.setText(titles[j])
            row.set_poses(character, hidden, poses, [self._anchor] * 3, [MIN_COLOR, self.average_color, MAX_COLOR])
        rows = [row for _, _, row in self.cells[:count]]
        shared = tuple(max(row.extent[i] for row in rows) for i in range(3))
        for row in rows:  # one scale in every cell: the components compare at a glance
            row.set_extent(shared)
        self.sweep_view.set_poses(character, hidden, [self._average], [self._anchor], [SWEEP_COLOR],
                                  ghosts=[self._average])
        self._columns = 0
        self._arrange()
        self.select(min(self.selected, count - 1), force=True)

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._arrange()

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self._columns = 0  # laid out while hidden: choose the columns for the real size
        self._arrange()

    def _arrange(self) -> None:
        """Lay the cells out in the number of columns that shows the figures largest, each view just
        as tall as its row of figures needs at its width (so that they fill its height)."""
        if not self._count:
            return
        width, height = self.cells[0][2].extent[:2]
        room_w, room_h = self.grid_box.width(), self.grid_box.height() - self.legend.height()
        spacing = self.grid.spacing()

        def view_size(columns: int) -> tuple[float, float]:
            rows = -(-self._count // columns)
            view_w = (room_w - spacing * (columns - 1)) / columns - 6  # the cell's frame and margins
            return view_w, min(view_w * height / width, (room_h - spacing * (rows - 1)) / rows - self.TITLE_HEIGHT)

        laid_out = self.isVisible() and room_w > 0 and room_h > 0
        columns = max(range(1, self._count + 1), key=lambda c: view_size(c)[1]) if laid_out else min(3, self._count)
        if laid_out:
            view_height = max(round(view_size(columns)[1]), 60)
            for _, _, row in self.cells[:self._count]:
                row.setFixedHeight(view_height)
        if columns == self._columns:
            return
        self._columns = columns
        for j, (cell, _, _) in enumerate(self.cells[:self._count]):
            self.grid.removeWidget(cell)
            self.grid.addWidget(cell, j // columns, j % columns)
        for i in range(self.grid.columnCount()):
            self.grid.setColumnStretch(i, int(i < columns))

    def select(self, j: int, force: bool = False) -> None:
        """Make component j the swept one (highlighted)."""
        if (j == self.selected and not force) or not 0 <= j < self._count:
            return
        changed = j != self.selected
        self.selected = j
        for i, (cell, _, _) in enumerate(self.cells):
            style = SELECTED_STYLE if i == j else CELL_STYLE
            if cell.styleSheet() != style:  # a new style sheet costs a restyle of the cell
                cell.setStyleSheet(style)
        self.sweep_title.setText(f"Sweep: {self._titles[j]}")
        self._update_sweep()
        if changed:
            self.selected_changed.emit(j)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if event.type() == QEvent.Type.MouseButtonPress:
            for j, (cell, title, row) in enumerate(self.cells):
                if watched in (title, row):
                    self.select(j)
        return False

    def _add_cell(self) -> None:
        cell = QFrame()
        cell.setObjectName("cell")
        cell.setStyleSheet(CELL_STYLE)
        title = QLabel()
        title.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        row = FigureRow()
        for widget in (title, row):
            widget.installEventFilter(self)
        box = QVBoxLayout(cell)
        box.setContentsMargins(2, 2, 2, 2)
        box.setSpacing(1)
        box.addWidget(title)
        box.addWidget(row, 1)
        self.cells.append((cell, title, row))

    def _update_sweep(self) -> None:
        if not self._count:
            return
        value = self.sweep_value
        coefficients = np.zeros(self._count)
        coefficients[self.selected] = value
        self.sweep_view.move_figure(0, self._pose_of(coefficients), self._anchor)
        self.sweep_label.setText(f"{self.symbol}{self.selected + 1} = {value:+.2f}")


def component_titles(model, symbol: str = "PC") -> list[str]:
    """'PC1 · 56% · right_index' for each component of a pose or action model."""
    return [f"{symbol}{j + 1} · {100 * model.pca.explained[j]:.0f}% · {model.assignment.dof_of(j) or 'no DOF'}"
            for j in range(model.pca.k)]


class ComponentTable(QTableWidget):
    """One row per component: explained variance, the hand DOF that drives it (a combo: "auto: …"
    follows Eq. 4, a DOF name pins it), w_min, w_max, |ΔC| in cm, and how the last rebuild changed
    it (continuity.py). Edits come out as `assignment_chosen(component, dof or None)`."""

    assignment_chosen = Signal(int, object)
    HEADERS = ("Component", "Explained", "Hand DOF", "w_min", "w_max", "|ΔC| (cm)", "Last rebuild")
    CHANGES = {"same": ("unchanged", None, "The same component as before the last rebuild"),
               "changed": ("changed · cos {cos:.4f}", "#e8c060", "Its examples changed; it continues the previous "
                           "component (|cos| ≥ 0.9) and keeps its hand DOF and sign"),
               "new": ("new", "#ff9a5a", "No previous component matches it (|cos| < 0.9): its hand DOF is "
                       "assigned afresh by Eq. 4")}

    def __init__(self, parent=None):
        super().__init__(0, len(self.HEADERS), parent)
        self.setHorizontalHeaderLabels(self.HEADERS)
        self.verticalHeader().hide()
        self.setSelectionBehavior(QTableWidget.SelectionBehavior.SelectRows)
        self.setSelectionMode(QTableWidget.SelectionMode.SingleSelection)
        self.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.horizontalHeader().setStretchLastSection(True)
        self.setToolTip("The principal components: select one to see it below; pick the hand DOF that drives it")
        self.combos: list[QComboBox] = []

    def set_model(self, model, dofs: Sequence[str], overrides: dict[str, int]) -> None:
        """Fill from a built pose or action model and the project's overrides (DOF -> component)."""
        with QSignalBlocker(self):
            self._fill(model, dofs, overrides)

    def _fill(self, model, dofs: Sequence[str], overrides: dict[str, int]) -> None:
        selected = self.currentRow()
        self.setRowCount(model.pca.k)
        self.combos = []
        for j in range(model.pca.k):
            values = [f"PC{j + 1}", f"{100 * model.pca.explained[j]:.1f} %", None,
                      f"{model.pca.w_min[j]:.3f}", f"{model.pca.w_max[j]:.3f}",
                      f"{100 * np.linalg.norm(model.shifts[j]):.1f}", None]
            for column, text in enumerate(values):
                if text is not None:
                    item = QTableWidgetItem(text)
                    item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
                    self.setItem(j, column, item)
            self._show_change(j, change_of(model.continuity, j), model.continuity)
            pinned = next((d for d, c in overrides.items() if c == j), None)
            combo = QComboBox()
            combo.addItem(f"auto: {model.assignment.dof_of(j) or '—'}", None)
            for dof in dofs:
                combo.addItem(dof, dof)
            combo.setCurrentIndex(0 if pinned is None else 1 + list(dofs).index(pinned))
            combo.setToolTip(f"The hand DOF that drives PC{j + 1}: auto (by centre-of-mass movement, Eq. 4) "
                             "or one you pin")
            combo.activated.connect(
                lambda index, j=j, combo=combo: self.assignment_chosen.emit(j, combo.itemData(index)))
            self.setCellWidget(j, 2, combo)
            self.combos.append(combo)
        self.resizeColumnsToContents()
        self.selectRow(min(max(selected, 0), model.pca.k - 1))


    def _show_change(self, j: int, change: str | None, cos) -> None:
        text, colour, tip = self.CHANGES.get(change, ("", None, "Built without a previous build to compare with"))
        item = QTableWidgetItem(text.format(cos=cos[j]) if cos is not None else text)
        item.setToolTip(tip)
        if colour:
            item.setForeground(QColor(colour))
        self.setItem(j, len(self.HEADERS) - 1, item)


def link_selection(table: ComponentTable, preview: ComponentPreview) -> None:
    """Selecting a component in the table selects it in the preview, and the other way round."""
    def to_preview() -> None:
        if table.currentRow() >= 0:
            preview.select(table.currentRow())

    def to_table(j: int) -> None:
        with QSignalBlocker(table):
            table.selectRow(j)

    table.itemSelectionChanged.connect(to_preview)
    preview.selected_changed.connect(to_table)
