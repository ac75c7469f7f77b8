"""One OpenGL context on an offscreen surface, shared with every view's (AA_ShareOpenGLContexts):
it draws scenes into images (the thumbnails, and any view's image whether it is on screen or not)."""
from __future__ import annotations

import numpy as np
from OpenGL import GL
from PySide6.QtGui import QImage, QOffscreenSurface, QOpenGLContext, QSurfaceFormat
from PySide6.QtOpenGL import QOpenGLFramebufferObject, QOpenGLFramebufferObjectFormat

SAMPLES = 0
"""Multisampling of the images: none, it costs a software renderer (Mesa's llvmpipe) 2-4 times the
image."""
FRAMEBUFFERS = 4
"""Framebuffers kept, one per image size: the thumbnails of a tab share a size."""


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
        self._fbos: dict[tuple[int, int], QOpenGLFramebufferObject] = {}

    def make_current(self) -> None:
        self.context.makeCurrent(self.surface)

    def render(self, scene, width: int, height: int) -> QImage:
        """A pyqtgraph GL scene (GLViewMixin) drawn at width x height pixels."""
        self.make_current()
        fbo = self._fbos.pop((width, height), None)
        if fbo is None:
            fmt = QOpenGLFramebufferObjectFormat()
            fmt.setAttachment(QOpenGLFramebufferObject.Attachment.Depth)
            fmt.setSamples(SAMPLES)
            fbo = QOpenGLFramebufferObject(width, height, fmt)
        self._fbos[(width, height)] = fbo  # the most recent last
        while len(self._fbos) > FRAMEBUFFERS:
            self._fbos.pop(next(iter(self._fbos)))
        fbo.bind()
        GL.glViewport(0, 0, width, height)
        for item in scene.items:
            if not item.isInitialized():
                item.initialize()
        scene.paint(region=(0, 0, width, height), viewport=(0, 0, width, height))
        image = fbo.toImage(True)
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
