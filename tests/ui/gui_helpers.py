"""Helpers for the model-view tests: a context on a project folder, mouse drags on pyqtgraph plots,
and a count of drawn pixels in a GL view."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication

from studio.ui.context import ProjectContext

BACKGROUND_BGR = np.array([38, 32, 30])  # SkeletonView's background (30, 32, 38) as renderToArray's BGR


def open_context(folder: Path) -> ProjectContext:
    context = ProjectContext()
    context.open(folder)
    assert context.built is not None
    return context


def shown_performance_tab(qtbot, context: ProjectContext, size: tuple[int, int]):
    """A PerformanceTab on `context`, shown at `size` (pixels) and exposed; stop its devices after."""
    from studio.ui.performance_tab import PerformanceTab

    tab = PerformanceTab(context)
    qtbot.addWidget(tab)
    tab.resize(*size)
    tab.show()
    qtbot.waitExposed(tab)
    return tab


def drawn_pixels(view, size=(240, 200)) -> int:
    """Pixels of a GL view that stand out from its dark background (the bones and joints)."""
    image = view.renderToArray(size)  # (h, w, 4) BGRA
    return int((np.abs(image[..., :3].astype(int) - BACKGROUND_BGR).sum(-1) > 200).sum())


def pixel(plot, x: float, y: float):
    """Where the data point (x, y) of a pyqtgraph PlotWidget is, in its viewport's pixels."""
    return plot.mapFromScene(plot.getPlotItem().getViewBox().mapViewToScene(QPointF(x, y)))


def _send(target, kind, point, button, buttons) -> None:
    local = QPointF(point)
    event = QMouseEvent(kind, local, QPointF(target.mapToGlobal(point)), button, buttons,
                        Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(target, event)


def drag(qtbot, plot, start, end, steps: int = 8, during=None) -> None:
    """Press the left button at data point `start`, move in steps (slower than pyqtgraph's mouse
    rate limit) to `end`, release there; `during()`, when given, runs after each move."""
    target = plot.viewport()
    a, b = pixel(plot, *start), pixel(plot, *end)
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    _send(target, QEvent.Type.MouseMove, a, none, none)
    _send(target, QEvent.Type.MouseButtonPress, a, left, left)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        _send(target, QEvent.Type.MouseMove, a + (b - a) * (i / steps), none, left)
        if during is not None:
            qtbot.wait(15)  # pyqtgraph delivers the move on its next mouse tick
            during()
    qtbot.wait(15)
    _send(target, QEvent.Type.MouseButtonRelease, b, left, none)


def click(plot, x: float, y: float, double: bool = False) -> None:
    """A left click (or double click) at data point (x, y)."""
    target, point = plot.viewport(), pixel(plot, x, y)
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    _send(target, QEvent.Type.MouseButtonPress, point, left, left)
    _send(target, QEvent.Type.MouseButtonRelease, point, left, none)
    if double:
        _send(target, QEvent.Type.MouseButtonDblClick, point, left, left)
        _send(target, QEvent.Type.MouseButtonRelease, point, left, none)


def window_click(widget, point, button=Qt.MouseButton.LeftButton, modifiers=Qt.KeyboardModifier.NoModifier,
                 double: bool = False) -> None:
    """A click at ``point`` of ``widget`` delivered through its window, as the windowing system
    delivers it (so a right click also opens the context menu)."""
    from PySide6.QtTest import QTest

    top = widget.window()
    at = widget.mapTo(top, point)
    if double:
        QTest.mouseDClick(top.windowHandle(), button, modifiers, at)
    else:
        QTest.mouseClick(top.windowHandle(), button, modifiers, at)


def context_menu(qtbot, widget, point):
    """Right-click ``point`` of ``widget``; returns the menu that pops up."""
    window_click(widget, point, Qt.MouseButton.RightButton)
    qtbot.waitUntil(lambda: QApplication.activePopupWidget() is not None, timeout=2000)
    return QApplication.activePopupWidget()


def choose(qtbot, menu, *path: str) -> None:
    """Click the menu's action named path[0] (then, in its submenu, path[1], ...)."""
    for text in path:
        action = next(a for a in menu.actions() if a.text() == text)
        assert action.isEnabled(), f"{text!r} is disabled"
        window_click(menu, menu.actionGeometry(action).center())
        if action.menu() is not None:
            qtbot.waitUntil(lambda a=action: a.menu().isVisible(), timeout=2000)
            menu = action.menu()


def window_key(widget, key, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
    """A key press delivered through ``widget``'s window, as the windowing system delivers it: to
    the focused widget, and shortcuts (Ctrl+S) work even before any widget has the focus."""
    from PySide6.QtTest import QTest

    QTest.keyClick(widget.window().windowHandle(), key, modifiers)
