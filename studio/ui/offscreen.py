"""One OpenGL context on an offscreen surface, shared with every view's (AA_ShareOpenGLContexts):
it draws scenes into images (the thumbnails, and any view's image whether it is on screen or not)."""
from __future__ import annotations

import numpy as np
from OpenGL import GL
from PySide6.QtCore import QRect
from PySide6.QtGui import QImage, QOffscreenSurface, QOpenGLContext, QSurfaceFormat
from PySide6.QtOpenGL import QOpenGLFramebufferObject, QOpenGLFramebufferObjectFormat

SAMPLES = 4
"""Multisampling of the images: thumbnails are small, so smooth edges cost little."""


class Offscreen:
    """The surface, the context and one framebuffer (grown to the largest image asked for)."""

    def __init__(self):
        fmt = QSurfaceFormat()
        fmt.setDepthBufferSize(24)
        self.surface = QOffscreenSurface()
        self.surface.setFormat(fmt)
        self.surface.create()
        self.context = QOpenGLContext()
        self.context.setFormat(fmt)
        self.context.setShareContext(QOpenGLContext.globalShareContext())
        if not self.context.create():
            raise RuntimeError("no OpenGL context for drawing images of the scenes")
        self._fbo: QOpenGLFramebufferObject | None = None

    def make_current(self) -> None:
        self.context.makeCurrent(self.surface)

    def render(self, scene, width: int, height: int) -> QImage:
        """A pyqtgraph GL scene (GLViewMixin) drawn at width x height pixels."""
        self.make_current()
        if self._fbo is None or self._fbo.width() < width or self._fbo.height() < height:
            fmt = QOpenGLFramebufferObjectFormat()
            fmt.setAttachment(QOpenGLFramebufferObject.Attachment.Depth)
            fmt.setSamples(SAMPLES)
            old = (self._fbo.width(), self._fbo.height()) if self._fbo else (0, 0)
            self._fbo = QOpenGLFramebufferObject(max(width, old[0]), max(height, old[1]), fmt)
        fbo = self._fbo
        fbo.bind()
        GL.glViewport(0, 0, width, height)
        for item in scene.items:
            if not item.isInitialized():
                item.initialize()
        scene.paint(region=(0, 0, width, height), viewport=(0, 0, width, height))
        # the image is the framebuffer's lower left corner, the top rows of its (top-down) image
        image = fbo.toImage(True).copy(QRect(0, fbo.height() - height, width, height))
        fbo.release()
        self.context.doneCurrent()
        return image


def bgra(image: QImage) -> np.ndarray:
    """(h, w, 4) uint8 BGRA pixels of an image (pyqtgraph's renderToArray layout)."""
    image = image.convertToFormat(QImage.Format.Format_ARGB32)
    pixels = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine() // 4, 4)
    return pixels[:, :image.width()].copy()


_OFFSCREEN: list[Offscreen] = []


def offscreen() -> Offscreen:
    """The application's one offscreen renderer (made on first use)."""
    if not _OFFSCREEN:
        _OFFSCREEN.append(Offscreen())
    return _OFFSCREEN[0]
