"""The selection space [-1, 1]² (METHOD §7): models as draggable points with radius circles over the
RBF field of `studio.model.selection.SelectionSpace`, and an optional current control point."""
from __future__ import annotations

import colorsys
from collections.abc import Sequence

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QRectF, Qt, Signal
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QVBoxLayout, QWidget

from studio.model.selection import SelectionSpace
from studio.project import commands

from .context import ProjectContext
from .follow import follow
from .when_shown import when_shown
from .drag import MarkDrag

GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0  # hue step: consecutive models get far-apart hues, none repeats
POINT_COLOR = (40, 120, 255)
RESOLUTION = 161  # field pixels per side
MIN_RADIUS, MAX_RADIUS = 0.05, 2.0 * np.sqrt(2.0)
HANDLE_ANGLES = np.radians([45, 135, 315, 225, 90, 0, 270, 180])  # where the radius handle may sit, in order


def palette(count: int) -> np.ndarray:
    """(count, 3) distinct RGB colours (0..255), one per model, hues spread by the golden ratio."""
    return np.array([colorsys.hsv_to_rgb((k * GOLDEN) % 1.0, 0.7, 0.95) for k in range(count)]) * 255.0


def field_image(space: SelectionSpace, resolution: int = RESOLUTION) -> np.ndarray:
    """(resolution, resolution, 3) uint8 over [-1, 1]², row 0 at y = -1: the winner's colour, its
    brightness by the winner's score d_k (Eq. 9, from `SelectionSpace.field`)."""
    centres = -1.0 + (np.arange(resolution) + 0.5) * 2.0 / resolution
    winner, score = space.field(centres, centres)
    return (palette(len(space))[winner] * (0.12 + 0.88 * score)[..., None]).astype(np.uint8)


def _handle_position(centre: np.ndarray, radius: float) -> np.ndarray:
    """The first point of the circle at HANDLE_ANGLES inside [-1, 1]², else the one nearest the origin."""
    points = centre + radius * np.stack([np.cos(HANDLE_ANGLES), np.sin(HANDLE_ANGLES)], axis=1)
    inside = np.abs(points).max(axis=1) <= 0.97
    return points[np.argmax(inside)] if inside.any() else points[np.argmin(np.abs(points).max(axis=1))]


class _Marker(pg.TargetItem):
    """A TargetItem that also reports left clicks."""

    sigClicked = Signal(object)

    def mouseClickEvent(self, ev):
        super().mouseClickEvent(ev)
        if ev.button() == Qt.MouseButton.LeftButton:
            ev.accept()
            self.sigClicked.emit(self)


class _ModelItems:
    """One model's centre marker, radius circle and radius handle."""

    def __init__(self, plot: pg.PlotItem, name: str, colour, editable: bool):
        self.name, self.colour = name, colour
        self.centre = _Marker(size=14, symbol="o", movable=editable, pen=pg.mkPen("w", width=2),
                              brush=(*colour, 255), hoverPen=pg.mkPen((255, 255, 0), width=3),
                              hoverBrush=(*colour, 255), label=name,
                              labelOpts={"offset": (10, -10), "color": (240, 240, 245), "anchor": (0, 1),
                                         "fill": (20, 20, 25, 150)})
        self.circle = pg.PlotCurveItem()
        self.handle = _Marker(size=10, symbol="s", movable=editable, pen=pg.mkPen("w", width=1),
                              brush=(*colour, 200), hoverBrush=(255, 255, 0, 255))
        self.editable = editable
        for item in (self.circle, self.centre, self.handle):
            plot.addItem(item)

    def remove(self, plot: pg.PlotItem) -> None:
        for item in (self.circle, self.centre, self.handle):
            plot.removeItem(item)

    def place(self, position: np.ndarray, radius: float, automatic: bool, selected: bool) -> None:
        angles = np.linspace(0.0, 2 * np.pi, 97)
        self.circle.setData(position[0] + radius * np.cos(angles), position[1] + radius * np.sin(angles))
        pen = pg.mkPen((*self.colour, 255 if selected else 150), width=3.0 if selected else 1.2,
                       style=Qt.PenStyle.DashLine if automatic else Qt.PenStyle.SolidLine)
        self.circle.setPen(pen)
        self.handle.setVisible(self.editable and selected)
        if not self.centre.moving:
            self.centre.setPos(*position)
        if not self.handle.moving:
            self.handle.setPos(*_handle_position(position, radius))


class SelectionEditor(QWidget):
    """Drag a model to move it; click it to select it, then drag the square on its circle to set its
    radius, or "Auto radius" to give it back to the nearest-neighbour rule. Each drag is previewed
    live (view state: the field follows) and pushed as one command on release. `editable=False` shows the same space read-only (performance tab).
    clicked(x, y) / double_clicked(x, y): the user clicked that point of the space; wheeled(notches):
    the mouse wheel turned over it (positive away from the user; it never zooms the space)."""

    clicked = Signal(float, float)
    double_clicked = Signal(float, float)
    wheeled = Signal(float)

    def __init__(self, context: ProjectContext, editable: bool = True, parent=None):
        super().__init__(parent)
        self.context, self.editable = context, editable
        self.items: list[_ModelItems] = []
        self.selected: str | None = None
        self.space: SelectionSpace | None = None
        self._drag: MarkDrag | None = None
        self._point: tuple[float, float] | None = None

        self.plot = pg.PlotWidget(background=(30, 32, 38))
        self.plot.setMenuEnabled(False)
        self.plot.setToolTip("Each action model's place s_k and radius r_k (Eq. 9): drag a model to move it, "
                             "click it, then drag its square to set the radius" if editable else
                             "Click to move the selection point s; double-click (or Space) plays the action")
        self.plot.setMouseEnabled(False, False)
        self.plot.hideButtons()
        self.plot.setAspectLocked(True)
        self.plot.setRange(xRange=(-1, 1), yRange=(-1, 1), padding=0.02)
        self.plot.setLabel("bottom", "s_x (left hand x)")
        self.plot.setLabel("left", "s_y (left hand y)")
        self.image = pg.ImageItem(axisOrder="row-major")
        self.plot.addItem(self.image)
        self.point = pg.ScatterPlotItem(size=14, brush=POINT_COLOR, pen=pg.mkPen("w", width=2))
        self.point.setZValue(20)
        self.point.setVisible(False)
        self.plot.addItem(self.point)
        self.plot.scene().sigMouseClicked.connect(self._on_scene_clicked)
        self.plot.viewport().installEventFilter(self)

        self.info = QLabel()
        self.auto_button = QPushButton("Auto radius")
        self.auto_button.setToolTip("Radius from the distance to the nearest other model")
        self.auto_button.clicked.connect(self._on_auto_radius)
        self.auto_button.setVisible(editable)
        bar = QHBoxLayout()
        bar.addWidget(self.info, 1)
        bar.addWidget(self.auto_button)
        layout = QVBoxLayout(self)
        layout.addWidget(self.plot, 1)
        layout.addLayout(bar)

        self._refresh_soon = when_shown(self, self.refresh)  # a hidden tab redraws when shown
        context.project_opened.connect(self._refresh_soon)
        follow(context, self, {name: self._refresh_soon for name in (
            "action_model_added", "action_model_removed", "action_model_renamed", "selection_moved",
            "selection_radius_changed")} | {"setting_changed": self._on_setting})
        if editable:
            context.previews.changed.connect(self._on_preview)
        if context.project is not None:
            self.refresh()

    # --- public --------------------------------------------------------------------------------

    def set_point(self, s: Sequence[float] | None) -> None:
        """Show the current control point s (2,) as a blue dot (redrawn only when it moved); None hides it."""
        point = None if s is None else (float(s[0]), float(s[1]))
        if point != self._point:
            self._point = point
            self.point.setVisible(point is not None)
            if point is not None:
                self.point.setData([point[0]], [point[1]])

    def refresh(self) -> None:
        """Redraw from the project's models (positions, radii, basis) and their Eq. 9 field."""
        project = self.context.project
        specs = project.action_models
        if [i.name for i in self.items] != [s.name for s in specs]:
            for item in self.items:
                item.remove(self.plot.getPlotItem())
            colours = palette(len(specs)).astype(int)
            self.items = [self._add(spec.name, tuple(colours[k])) for k, spec in enumerate(specs)]
            if self.selected not in [s.name for s in specs]:
                self.selected = specs[0].name if specs else None
        self.image.setVisible(bool(specs))
        if not specs:
            self.space = None
            self.info.setText("No action models")
            return
        shown = [(self._shown(s.name, "selection", s.position), self._shown(s.name, "radius", s.radius)) for s in specs]
        positions = np.array([position for position, _ in shown], dtype=float)
        radii = [None if radius == "auto" else float(radius) for _, radius in shown]
        self.space = SelectionSpace(positions, radii, project.performance.selection_basis)
        self.image.setImage(field_image(self.space), levels=(0, 255))
        self.image.setRect(QRectF(-1.0, -1.0, 2.0, 2.0))
        for item, spec, (_, shown_radius), position, radius in zip(self.items, specs, shown, positions,
                                                                    self.space.radii):
            item.place(position, float(radius), shown_radius == "auto", spec.name == self.selected)
        self._show_info()

    # --- internals -----------------------------------------------------------------------------

    def _on_setting(self, key: str) -> None:
        if key == "selection_basis":
            self._refresh_soon()

    def _add(self, name: str, colour: tuple[int, int, int]) -> _ModelItems:
        item = _ModelItems(self.plot.getPlotItem(), name, colour, self.editable)
        item.centre.sigPositionChanged.connect(lambda _, n=name: self._on_moved(n, "position"))
        item.handle.sigPositionChanged.connect(lambda _, n=name: self._on_moved(n, "radius"))
        item.centre.sigPositionChangeFinished.connect(lambda _: self._on_released())
        item.handle.sigPositionChangeFinished.connect(lambda _: self._on_released())
        item.centre.sigClicked.connect(lambda _, n=name: self._select(n))
        return item

    def _shown(self, name: str, what: str, value):
        """The value a drag previews for model ``name`` (``what``: "selection" or "radius"), else ``value``."""
        return self.context.previews.get((what, name), value)

    def _item(self, name: str) -> _ModelItems:
        return next(i for i in self.items if i.name == name)

    def _select(self, name: str) -> None:
        self.selected = name
        self.refresh()

    def _show_info(self) -> None:
        if self.selected is None:
            return
        spec = self.context.project.action_model(self.selected)
        k = [s.name for s in self.context.project.action_models].index(self.selected)
        x, y = self.space.positions[k]
        automatic = self._shown(spec.name, "radius", spec.radius) == "auto"
        self.info.setText(f"{spec.name}: s = ({x:+.2f}, {y:+.2f}), r = {self.space.radii[k]:.2f} "
                          f"({'auto' if automatic else 'set'}) · basis {self.space.basis}")
        self.auto_button.setEnabled(spec.radius != "auto")

    def _on_moved(self, name: str, what: str) -> None:
        """A marker moved: while the user drags it, preview the new position or radius."""
        item = self._item(name)
        marker = item.centre if what == "position" else item.handle
        if not marker.moving:  # placed by `refresh`, not dragged
            return
        if self._drag is None:
            self._drag = self._mark_drag(name, what)
            self.selected = name
        point = np.array([marker.pos().x(), marker.pos().y()])
        if what == "position":
            x, y = np.round(np.clip(point, -1.0, 1.0), 3)
            self._drag.moved((float(x), float(y)))
        else:
            centre = self._shown(name, "selection", self.context.project.action_model(name).position)
            radius = np.clip(np.linalg.norm(point - np.array(centre)), MIN_RADIUS, MAX_RADIUS)
            self._drag.moved(round(float(radius), 3))

    def _mark_drag(self, name: str, what: str) -> MarkDrag:
        project = self.context.project
        if what == "position":
            return MarkDrag(self.context, lambda: ("selection", name), lambda: project.action_model(name).position,
                            lambda new: commands.set_selection_position(project, name, *new))
        return MarkDrag(self.context, lambda: ("radius", name), lambda: project.action_model(name).radius,
                        lambda new: commands.set_selection_radius(project, name, new))

    def _on_released(self) -> None:
        drag, self._drag = self._drag, None
        if drag is not None:
            drag.finished()
        self.refresh()

    def _on_preview(self, key) -> None:
        if key[0] in ("selection", "radius"):
            self.refresh()

    def _on_auto_radius(self) -> None:
        if self.selected is not None:
            command = commands.set_selection_radius(self.context.project, self.selected, "auto")
            command.merge_id = None  # a click is its own step, not the continuation of a radius drag
            self.context.push(command)

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Wheel and watched is self.plot.viewport():
            self.wheeled.emit(event.angleDelta().y() / 120.0)
            return True
        return super().eventFilter(watched, event)

    def _on_scene_clicked(self, event) -> None:
        if event.button() != Qt.MouseButton.LeftButton:
            return
        view = self.plot.getPlotItem().getViewBox()
        if not view.sceneBoundingRect().contains(event.scenePos()):
            return
        point = view.mapSceneToView(event.scenePos())
        x, y = float(np.clip(point.x(), -1.0, 1.0)), float(np.clip(point.y(), -1.0, 1.0))
        (self.double_clicked if event.double() else self.clicked).emit(x, y)
