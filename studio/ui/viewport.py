"""The 3D viewports: characters drawn as lit bodies (or stick figures) on a ground, an orbit/zoom camera
that frames the character (pyqtgraph.opengl's camera and item tree).

`SkeletonView` is a `QOpenGLWindow` shown through a window container (`view.widget` goes into
layouts): it swaps its own buffer, so the rest of the window stays raster and is never composed with
OpenGL each frame, which a `QOpenGLWidget` forces. `SceneMixin` holds what it shares with the
offscreen thumbnails (`thumbnail.py`): the ground, the figures, framing.
"""
from __future__ import annotations

import numpy as np
import pyqtgraph.opengl as gl
from pyqtgraph.opengl.GLViewWidget import GLViewMixin
from OpenGL import GL
from PySide6.QtCore import QCoreApplication, QEvent, Qt
from PySide6.QtGui import QSurfaceFormat, QVector3D, QWindow
from PySide6.QtOpenGL import QOpenGLWindow
from PySide6.QtWidgets import QWidget

from studio.model.character import Character

from .body_shape import CENTRE, LEFT, body_shape
from .display import display_options
from .gl_body import BodyItem, GroundItem
from .offscreen import bgra, offscreen

Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # (x, y, z) -> (x, -z, y)
BACKGROUND = (30, 32, 38)
BODY_COLOR = (0.82, 0.82, 0.85, 1.0)
LEFT_TINT, RIGHT_TINT, TINT = np.array([0.42, 0.62, 1.0]), np.array([1.0, 0.66, 0.36]), 0.3
"""The left limbs lean toward blue, the right ones toward amber, by this share."""
BALL_SHADE = 0.8
FILL = 0.75
"""Share of the view's height the framed character's bounding box takes."""
ELEVATION, AZIMUTH, FOV = 12.0, -70.0, 40.0
CONTAINER_NAME = "skeleton_view"
"""Object name of the live views' window containers."""
_NURSERY: list[QWindow] = []


def _nursery() -> QWindow:
    """A parent for the live views' windows until their containers adopt them: a window made with a
    parent belongs to Qt, so Python never deletes it under its container (PySide leaves a window
    owned by Python after createWindowContainer; Python's clean-up at exit then deletes it first)."""
    if not _NURSERY:
        _NURSERY.append(QWindow())
    return _NURSERY[0]


def to_gl(points: np.ndarray) -> np.ndarray:
    """(..., 3) metres, y up (BVH) -> GL's z-up axes."""
    return np.asarray(points, dtype=float) @ Y_UP_TO_Z_UP.T


def surface_format() -> QSurfaceFormat:
    """A depth buffer, no multisampling (it costs a software renderer like Mesa's llvmpipe several
    times the frame; the small images have it, `offscreen.SAMPLES`)."""
    fmt = QSurfaceFormat()
    fmt.setDepthBufferSize(24)
    return fmt


def framing(points: np.ndarray, fov: float, aspect: float, fill: float = FILL,
            around: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """Camera centre (3,) and distance (GL axes) at which points (N, 3) fill `fill` of the view's
    height (`aspect` = height / width, `fov` the horizontal field of view in degrees) and, at most,
    0.9 of its width; the centre is over `around` (x, y) when given, else over the points' box."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    if around is not None:
        centre[:2] = around[:2]
    tan_half = np.tan(np.radians(fov) / 2)
    reach = float(np.linalg.norm(points[:, :2] - centre[:2], axis=1).max())
    distance = max((high[2] - low[2]) / 2 / (fill * tan_half * aspect), reach / (0.9 * tan_half)) + reach
    return centre, float(distance)


class Figure:
    """One character in a scene: a lit body (capsules, joints, left/right tint, contact shadow) or,
    while View ▸ Stick Figures is on, its stick figure. `alpha` < 1 makes it a translucent ghost."""

    def __init__(self, scene: SceneMixin, character: Character, color=BODY_COLOR, hidden=(), alpha: float = 1.0):
        self.scene, self.character, self.hidden = scene, character, tuple(int(h) for h in hidden)
        self.item = BodyItem(alpha, detail=scene.DETAIL)
        scene.addItem(self.item)
        self.color = tuple(color)
        self.positions = np.zeros((character.skeleton.num_joints, 3))
        self.set_sticks(display_options().sticks)

    def set_sticks(self, sticks: bool) -> None:
        self.sticks = sticks
        self.shape = body_shape(self.character, self.hidden, sticks)
        self.item.lit = not sticks
        self._tint()

    def set_color(self, color) -> None:
        if tuple(color) != self.color:
            self.color = tuple(color)
            self._tint()

    def _tint(self) -> None:
        shape, base = self.shape, np.asarray(self.color, dtype=float)
        colors = np.tile(base, (shape.count, 1))
        if not self.sticks:
            for side, tint in ((LEFT, LEFT_TINT), (-LEFT, RIGHT_TINT)):
                colors[shape.sides == side, :3] = (1 - TINT) * base[:3] + TINT * tint
            colors[shape.balls & (shape.sides != CENTRE), :3] *= BALL_SHADE
        self.colors = colors
        self.set_pose(self.positions)

    def set_pose(self, positions: np.ndarray) -> None:
        """Show joint positions (J, 3), metres, y up."""
        self.positions = np.asarray(positions, dtype=float)
        points = to_gl(self.positions)
        starts, ends = self.shape.capsules(points)
        self.item.set_capsules(starts, ends, self.shape.radii, self.colors)
        self.item.set_shadow(np.zeros((0, 4)) if self.sticks else self._shadow(points))

    def _shadow(self, points: np.ndarray) -> np.ndarray:
        """Blobs (M, 4) under the points near the ground (x, y, radius, darkness) and one under the body."""
        contacts = self.shape.points(points)[self.shape.contacts]
        height = np.maximum(contacts[:, 2], 0.0)
        near = 1 - np.minimum(height / 0.35, 1.0)
        blobs = np.column_stack([contacts[:, :2], 0.08 + 0.3 * height, 0.55 * near ** 2 * self.item.alpha])
        body = [*contacts[:, :2].mean(axis=0), 0.35, 0.3 * near.max() * self.item.alpha]
        return np.vstack([blobs[near > 0], body])

    @property
    def visible(self) -> bool:
        return self.item.visible()

    def set_visible(self, visible: bool) -> None:
        self.item.setVisible(visible)

    def remove(self) -> None:
        self.scene.remove_figure(self)


def framed_points(figures: list[Figure], pelvis: int) -> tuple[np.ndarray, np.ndarray]:
    """The body outlines (N, 3) of the shown figures (the first always) and the mean of their pelvises."""
    shown = [f for i, f in enumerate(figures) if i == 0 or f.visible]
    points = np.vstack([f.shape.outline(f.positions) for f in shown])
    return points, np.mean([f.positions[pelvis] for f in shown], axis=0)


class SceneMixin(GLViewMixin):
    """Characters on a ground under pyqtgraph's orbit camera; framing keeps the character large."""

    DETAIL = "fine"
    """The capsule mesh of its bodies (`gl_body.DETAIL`)."""

    def _furnish(self) -> None:
        self.setBackgroundColor(BACKGROUND)
        self.opts["fov"] = FOV
        self.ground = GroundItem()
        self.addItem(self.ground)
        self.figures_shown: list[Figure] = []
        self.setCameraPosition(pos=QVector3D(0.0, 0.0, 0.85), distance=5.5, elevation=ELEVATION, azimuth=AZIMUTH)
        display_options().sticks_changed.connect(self._on_sticks_changed)

    def add_figure(self, character: Character, color=BODY_COLOR, hidden=(), alpha: float = 1.0) -> Figure:
        figure = Figure(self, character, color, hidden, alpha)
        self.figures_shown.append(figure)
        return figure

    def remove_figure(self, figure: Figure) -> None:
        self.removeItem(figure.item)
        self.figures_shown.remove(figure)

    def _on_sticks_changed(self, sticks: bool) -> None:
        for figure in self.figures_shown:
            figure.set_sticks(sticks)

    def devicePixelRatioF(self) -> float:
        return float(self.devicePixelRatio())

    def renderToArray(self, size) -> np.ndarray:
        """The scene at `size` (w, h) as (h, w, 4) BGRA, drawn offscreen whether or not the view is
        on screen (pyqtgraph's method needs the view's own context, made at its first paint)."""
        return bgra(offscreen().render(self, *map(int, size)))

    def frame(self, points: np.ndarray, around: np.ndarray | None = None, fill: float = FILL) -> None:
        """Centre the camera on points (N, 3) (metres, y up; over `around` if given), near enough
        that they fill `fill` of the view's height. Not before the view has a size."""
        if self.width() <= 0 or self.height() <= 0:
            return
        centre, distance = framing(to_gl(points), self.opts["fov"], self.height() / max(self.width(), 1), fill,
                                   None if around is None else to_gl(around))
        self.setCameraPosition(pos=QVector3D(*map(float, centre)), distance=distance)

    def follow(self, point: np.ndarray) -> None:
        """Keep the camera centred over a point (metres, y up) at its height, angle and distance."""
        x, y, _ = to_gl(point)
        self.setCameraPosition(pos=QVector3D(float(x), float(y), self.opts["center"].z()))


class SkeletonView(SceneMixin, QOpenGLWindow):
    """The live 3D view (put `widget`, its window container, into layouts), with an optional
    local-frame marker on the ground. `frame_character(figure)` frames a figure's body (centred over
    its pelvis; with the figures beside it, all of them) and keeps it framed through resizes until the user orbits or zooms."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(QOpenGLWindow.UpdateBehavior.NoPartialUpdate, _nursery())
        self.setFormat(surface_format())
        self.widget = QWidget.createWindowContainer(self, parent)
        self.widget.setObjectName(CONTAINER_NAME)
        self.widget.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.widget.setMinimumSize(160, 120)
        self.widget.setToolTip("Left-drag orbits, the wheel zooms")
        self._furnish()
        self._framed: tuple[Figure, int, tuple[Figure, ...]] | None = None
        self.frame_marker = gl.GLLinePlotItem(mode="lines", color=(1.0, 0.75, 0.2, 1.0), width=3.0)
        self.frame_marker.setDepthValue(5)
        self.frame_marker.translate(0.0, 0.0, 0.004)  # just above the floor
        self.addItem(self.frame_marker)
        self.frame_marker.setVisible(False)

    def frame_character(self, figure: Figure, pelvis: int, beside: tuple[Figure, ...] = ()) -> None:
        """Frame the figure's body, and those of the `beside` figures shown (a key-pose ghost), centred
        over their pelvises."""
        self._framed = figure, pelvis, beside
        self.frame(*framed_points([figure, *beside], pelvis))

    def show_frame(self, origin: np.ndarray, yaw: float, length: float = 0.5) -> None:
        """Mark a local frame on the ground: its origin and its facing direction (z)."""
        forward = np.array([np.sin(yaw), 0.0, np.cos(yaw)]) * length
        left = np.array([np.cos(yaw), 0.0, -np.sin(yaw)]) * 0.15
        tip = origin + forward
        segments = [origin - left, origin + left, origin, tip, tip, tip - 0.25 * forward + left,
                    tip, tip - 0.25 * forward - left]
        self.frame_marker.setData(pos=to_gl(np.array(segments)))
        self.frame_marker.setVisible(True)

    def paint_now(self) -> None:
        """Draw and swap now rather than at the next turn of the event loop: a live pose is on
        screen a few milliseconds sooner."""
        if self.isExposed():
            QCoreApplication.sendEvent(self, QEvent(QEvent.Type.UpdateRequest))

    def paintGL(self) -> None:
        GL.glViewport(0, 0, self.deviceWidth(), self.deviceHeight())
        super().paintGL()

    def resizeGL(self, width: int, height: int) -> None:
        if self._framed is not None:
            self.frame_character(*self._framed)

    def mousePressEvent(self, event) -> None:
        self._framed = None  # the user takes the camera
        super().mousePressEvent(event)

    def wheelEvent(self, event) -> None:
        self._framed = None
        super().wheelEvent(event)
