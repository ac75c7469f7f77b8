"""Screenshots as the user sees them, and how tall the drawn character stands in one.

`QWidget.grab()` paints widgets only: the live 3D views are GL windows in containers, so it would
leave them blank. `grab` takes the window's pixels from the screen instead (with every view in it).
"""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPoint, QRect
from PySide6.QtGui import QGuiApplication, QImage
from PySide6.QtWidgets import QWidget
from scipy import ndimage

from .thumbnail import ThumbnailView
from .viewport import BACKGROUND, CONTAINER_NAME

LIT = 200
"""A pixel belongs to a lit body when its R+G+B is this far from the background's: the floor, its grid
lines, the shadows and the translucent key pose stay below it."""


def grab(window: QWidget) -> QImage:
    """The window as it is on the screen, GL views included."""
    return QGuiApplication.primaryScreen().grabWindow(window.winId()).toImage()


def rect_in(window: QWidget, widget: QWidget) -> QRect:
    """Where `widget` is in `window`'s screenshot."""
    return QRect(widget.mapTo(window, QPoint(0, 0)), widget.size())


def figure_views(window: QWidget) -> list[QWidget]:
    """The widgets of `window` on screen now that draw characters: live views' containers, thumbnails."""
    views = window.findChildren(QWidget, CONTAINER_NAME) + window.findChildren(ThumbnailView)
    return [view for view in views if view.isVisible()]


def silhouette_share(image: QImage, rect: QRect) -> float:
    """The height of the tallest lit figure inside `rect` of a screenshot, as a share of the rect's
    height (0 when nothing is drawn there)."""
    part = image.copy(rect).convertToFormat(QImage.Format.Format_RGB32)
    pixels = np.frombuffer(part.constBits(), np.uint8).reshape(part.height(), part.bytesPerLine() // 4, 4)
    rgb = pixels[:, :part.width(), 2::-1].astype(int)  # Format_RGB32 is BGRA in memory
    lit = ndimage.binary_closing(np.abs(rgb - BACKGROUND).sum(axis=-1) > LIT, np.ones((25, 9)))  # bridge shading gaps
    labels, count = ndimage.label(lit)
    if not count:
        return 0.0
    rows = ndimage.find_objects(labels)
    return max(r.stop - r.start for r, _ in rows) / part.height()
