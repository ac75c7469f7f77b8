"""Thumbnails: a 3D scene rendered into an image by one shared offscreen GL context and shown by a
plain raster widget. Many of them cost no GL window each, no GL composition of the main window,
and a redraw only when their scene changes."""
from __future__ import annotations

import time

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QImage, QOpenGLContext, QPainter
from PySide6.QtWidgets import QWidget

from .offscreen import offscreen
from .viewport import SceneMixin


class OffscreenScene(SceneMixin, QObject):
    """A scene with no window of its own: `changed` asks its `ThumbnailView` to draw it again."""

    changed = Signal()

    def __init__(self, view: ThumbnailView, detail: str):
        super().__init__(view)
        self._view, self.DETAIL = view, detail
        self._furnish()

    def width(self) -> int:
        return self._view.width()

    def height(self) -> int:
        return self._view.height()

    def devicePixelRatio(self) -> float:
        return self._view.devicePixelRatioF()

    def update(self) -> None:
        self.changed.emit()

    def isValid(self) -> bool:
        return True

    def context(self) -> QOpenGLContext:
        return offscreen().context

    def makeCurrent(self) -> None:
        offscreen().make_current()

    def doneCurrent(self) -> None:
        offscreen().context.doneCurrent()


class ThumbnailView(QWidget):
    """Shows `scene` as an image, drawn again when the scene changes or the widget's size does (its
    bodies' capsule mesh `detail` coarse, as befits a small image, or fine);
    left-drag orbits and the wheel zooms, as in the live view. `rendered` counts the drawings and
    `rendered_at` is when the last one finished (time.perf_counter)."""

    def __init__(self, parent=None, detail: str = "coarse"):
        super().__init__(parent)
        self.scene = OffscreenScene(self, detail)
        self.scene.changed.connect(self._on_changed)
        self._image: QImage | None = None
        self.rendered, self.rendered_at = 0, 0.0

    @property
    def drawn(self) -> bool:
        """True when what is on screen is the scene as it is, at this size."""
        ratio = self.devicePixelRatioF()
        return self._image is not None and (self._image.width(), self._image.height()) == (
            round(self.width() * ratio), round(self.height() * ratio))

    def _on_changed(self) -> None:
        self._image = None
        self.update()

    def image(self) -> QImage:
        """The scene at the widget's size in device pixels (drawn now if it is out of date)."""
        if not self.drawn:
            ratio = self.devicePixelRatioF()
            self._image = offscreen().render(self.scene, round(self.width() * ratio), round(self.height() * ratio))
            self._image.setDevicePixelRatio(ratio)
            self.rendered += 1
            self.rendered_at = time.perf_counter()
        return self._image

    def renderToArray(self, size):
        """The scene at `size` (w, h) as an (h, w, 4) BGRA array (pyqtgraph's GL view API)."""
        return self.scene.renderToArray(size)

    def paintEvent(self, event) -> None:
        if self.width() > 0 and self.height() > 0:
            QPainter(self).drawImage(self.rect(), self.image())

    def mousePressEvent(self, event) -> None:
        self.scene.mousePressEvent(event)

    def mouseMoveEvent(self, event) -> None:
        self.scene.mouseMoveEvent(event)

    def wheelEvent(self, event) -> None:
        self.scene.wheelEvent(event)
