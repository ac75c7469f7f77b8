"""Interaction at display rate: opening a project in the main window, and dragging timeline marks.

    xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python benchmarks/bench_interaction.py \\
        [--project projects/demo] [--motion slash_1] [--steps 40]

Open: a MainWindow (1400x900, empty) is shown, then the project (a copy in a temporary folder) is
opened as File ▸ Open does. Timed from the open request, on this (the UI) thread:
- first paint: until the motion list first paints with the project's motions in it;
- longest stall: the longest gap between two ticks of a 5 ms timer until the models are built
  (how long the window was frozen);
- built: until the models are built.
Peers, in the same run: `build_project` of the same project alone (the work that must not freeze
the window), and a bare QMainWindow with a QTreeWidget of the project's motion ids (the least a
window that lists them does): time to its first paint.

Drag: the Motions tab on --motion; the timeline's key-pose mark and the trim range's end edge
are dragged by mouse events one frame per step, `--steps` steps each way. A step is timed from the
mouse-move event to the end of the repaint it causes (the event loop drained, and for the key
mark, which poses the character at its frame, the 3D view's buffer swap). Peer: stock pyqtgraph in
a window of the same size, a GLViewWidget drawing one stick figure over a PlotWidget of the
timeline's size with the same curve, an InfiniteLine (its drag poses the figure) and a
LinearRegionItem, dragged the same way.

Targets (exit 1 when one fails): drag step median <= 16 ms (a 60 Hz frame) for each mark; first
paint <= 0.25 s; longest stall <= 100 ms. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
MOVE_GAP_S = 0.012
SWAP_WAIT_S = 0.5
TARGETS = {"key drag step p50 ms": 16.0, "trim drag step p50 ms": 16.0, "first paint s": 0.25,
           "longest stall ms": 100.0}


def _app():
    from PySide6.QtCore import QCoreApplication, Qt
    from PySide6.QtWidgets import QApplication

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    return QApplication.instance() or QApplication(sys.argv)


def _drain(app, seconds: float = 0.05) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        app.processEvents()


class _FirstPaint:
    """Records the time of the first paint of `widget` after `arm()` where `ready()` holds."""

    def __init__(self, widget, ready):
        from PySide6.QtCore import QEvent, QObject

        class Filter(QObject):
            def eventFilter(inner, watched, event):  # noqa: N805
                if event.type() == QEvent.Type.Paint and self.armed and self.time is None and ready():
                    self.time = time.perf_counter()
                return False

        self.armed, self.time = False, None
        self.filter = Filter()
        widget.installEventFilter(self.filter)

    def arm(self) -> None:
        self.armed, self.time = True, None


class _Stalls:
    """Tick times of a 5 ms timer: the gaps between them are the UI thread's stalls."""

    def __init__(self):
        from PySide6.QtCore import Qt, QTimer

        self.ticks: list[float] = []
        self.timer = QTimer(interval=5, timerType=Qt.TimerType.PreciseTimer)
        self.timer.timeout.connect(lambda: self.ticks.append(time.perf_counter()))

    def longest(self, start: float, end: float) -> float:
        inside = [t for t in self.ticks if start <= t <= end]
        return float(np.diff([start, *inside, end]).max())


def measure_open(app, project: Path) -> dict:
    from PySide6.QtCore import QSettings

    from studio.ui.main_window import MainWindow

    settings = QSettings(str(Path(tempfile.mkdtemp(prefix="bench_settings_")) / "s.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings)
    window.resize(1400, 900)
    window.show()
    _drain(app, 0.5)
    tree = window.motion_panel.tree
    first = _FirstPaint(tree.viewport(), lambda: window.context.project is not None and tree.topLevelItemCount() > 0)
    stalls = _Stalls()
    stalls.timer.start()
    _drain(app, 0.1)
    first.arm()
    start = time.perf_counter()
    window.open_project(project)
    deadline = start + 60.0
    while (window.context.built is None or first.time is None) and time.perf_counter() < deadline:
        app.processEvents()
    built = time.perf_counter()
    stalls.timer.stop()
    result = {"first paint s": (first.time or built) - start, "longest stall ms": 1000 * stalls.longest(start, built),
              "built s": built - start, "window": window}
    return result


def peer_window(app, project: Path) -> float:
    """A bare QMainWindow with a QTreeWidget of the project's motion ids: seconds to its first paint."""
    from PySide6.QtWidgets import QMainWindow, QTreeWidget, QTreeWidgetItem

    from studio.project import load_project

    window = QMainWindow()
    tree = QTreeWidget()
    window.setCentralWidget(tree)
    window.resize(1400, 900)
    window.show()
    _drain(app, 0.3)
    first = _FirstPaint(tree.viewport(), lambda: tree.topLevelItemCount() > 0)
    first.arm()
    start = time.perf_counter()
    tree.addTopLevelItems([QTreeWidgetItem([clip.id]) for clip in load_project(project).motions])
    while first.time is None and time.perf_counter() < start + 10:
        app.processEvents()
    window.close()
    return first.time - start


def peer_build(project: Path) -> float:
    from studio.project import load_project
    from studio.project.build import build_project

    start = time.perf_counter()
    build_project(load_project(project))
    return time.perf_counter() - start


def _mouse(target, kind, point, buttons) -> None:
    from PySide6.QtCore import QPointF, Qt
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    button = Qt.MouseButton.LeftButton if kind != QMouseEvent.Type.MouseMove else Qt.MouseButton.NoButton
    event = QMouseEvent(kind, QPointF(point), QPointF(target.mapToGlobal(point)), button, buttons,
                        Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(target, event)


def drag_steps(app, plot, frames: list[float], y: float, gl_view=None) -> np.ndarray:
    """Press at data (frames[0], y) of a pyqtgraph PlotWidget, move through the other frames (one
    step each, timed to the end of its repaint: the event loop drained and, with `gl_view`, that
    view's next frameSwapped) and release; (steps, 2) ms: each step's time, and of it the time the
    move event's handlers took (the rest is the repaint). Moves are spaced by MOVE_GAP_S:
    pyqtgraph drops mouse moves closer than 10 ms (its mouseRateLimit)."""
    from PySide6.QtCore import QEvent, QPoint, QPointF, Qt

    view, box = plot.viewport(), plot.getPlotItem().getViewBox()

    def pixel(x):
        return plot.mapFromScene(box.mapViewToScene(QPointF(x, y)))

    swaps = [0]
    if gl_view is not None:
        gl_view.frameSwapped.connect(lambda: swaps.__setitem__(0, swaps[0] + 1))
    held = Qt.MouseButton.LeftButton
    _mouse(view, QEvent.Type.MouseMove, pixel(frames[0]), Qt.MouseButton.NoButton)
    _drain(app, MOVE_GAP_S)
    _mouse(view, QEvent.Type.MouseButtonPress, pixel(frames[0]), held)
    _drain(app, MOVE_GAP_S)
    _mouse(view, QEvent.Type.MouseMove, pixel(frames[0]) + QPoint(0, 8), held)  # past the drag threshold
    times = []
    for x in frames[1:]:
        _drain(app, MOVE_GAP_S)
        start, swapped = time.perf_counter(), swaps[0]
        _mouse(view, QEvent.Type.MouseMove, pixel(x), held)
        handled = time.perf_counter()
        app.processEvents()
        while gl_view is not None and swaps[0] == swapped and time.perf_counter() - start < SWAP_WAIT_S:
            app.processEvents()  # a GL window paints on its update request, a moment later
        times.append((time.perf_counter() - start, handled - start))
    _drain(app, MOVE_GAP_S)
    _mouse(view, QEvent.Type.MouseButtonRelease, pixel(frames[-1]), Qt.MouseButton.NoButton)
    app.processEvents()
    return 1000 * np.array(times).reshape(-1, 2)


def _there_and_back(start: int, stop: int, steps: int) -> list[float]:
    """start -> stop -> start, one frame a step, `steps` steps each way at most."""
    way = list(range(start, stop, 1 if stop > start else -1))[: steps + 1]
    return [float(f) for f in way + way[-2::-1]]


def measure_drags(app, window, motion_id: str, steps: int) -> dict:
    context = window.context
    window.tabs.setCurrentWidget(window.editor)
    context.select_motion(motion_id)
    _drain(app, 0.5)
    timeline = window.editor.timeline
    clip = context.project.motion(motion_id)
    top = timeline.plot.getPlotItem().getViewBox().viewRange()[1]
    y = 0.5 * (top[0] + top[1])
    key = clip.key_frame
    key_times = drag_steps(app, timeline.plot, _there_and_back(key, clip.trim[0] + 1, steps), y, window.editor.view)
    _drain(app, 0.3)
    end = clip.trim[1]
    trim_times = drag_steps(app, timeline.plot, _there_and_back(end, key + 2, steps), y)
    _drain(app, 0.3)
    return {"key": key_times, "trim": trim_times, "curve": next(c for c in timeline.curves.values() if c.isVisible()).getData(), "frames": (clip.trim, key),
            "positions": context.positions(motion_id), "parents": context.character.skeleton.parents,
            "size": (timeline.plot.width(), timeline.plot.height())}


def peer_drags(app, drags: dict, steps: int) -> dict:
    """Stock pyqtgraph in one 1400x900 window: a GLViewWidget (grid, one stick figure) over a
    PlotWidget with the same curve, an InfiniteLine and a LinearRegionItem; the line's drag poses
    the figure at its frame, as studio's key-pose drag does."""
    import pyqtgraph as pg
    import pyqtgraph.opengl as gl
    from PySide6.QtCore import Qt
    from PySide6.QtWidgets import QSplitter

    (trim, key), positions, parents = drags["frames"], drags["positions"], drags["parents"]
    edges = np.array([(p, j) for j, p in enumerate(parents) if p >= 0])
    window = QSplitter(Qt.Orientation.Vertical)
    view = gl.GLViewWidget()
    view.addItem(gl.GLGridItem())
    figure = gl.GLLinePlotItem(mode="lines", width=3.0, antialias=True)
    view.addItem(figure)
    view.setCameraPosition(distance=4.0)
    plot = pg.PlotWidget()
    plot.setMouseEnabled(x=True, y=False)
    plot.plot(*drags["curve"])
    region = pg.LinearRegionItem(trim)
    line = pg.InfiniteLine(key, movable=True)
    line.sigPositionChanged.connect(
        lambda item: figure.setData(pos=positions[int(round(item.value()))][:, [0, 2, 1]][edges].reshape(-1, 3)))
    plot.addItem(region)
    plot.addItem(line)
    window.addWidget(view)
    window.addWidget(plot)
    window.resize(1400, 900)
    window.setSizes([900 - drags["size"][1], drags["size"][1]])
    window.show()
    xs, ys = drags["curve"]
    plot.setXRange(0, len(xs) + 1, padding=0.02)
    plot.setYRange(0, max(float(np.max(ys, initial=0.0)), 0.5), padding=0.05)
    _drain(app, 0.5)
    top = plot.getPlotItem().getViewBox().viewRange()[1]
    y = 0.5 * (top[0] + top[1])
    key_times = drag_steps(app, plot, _there_and_back(key, trim[0] + 1, steps), y, view)
    trim_times = drag_steps(app, plot, _there_and_back(trim[1], key + 2, steps), y)
    window.close()
    return {"key": key_times, "trim": trim_times}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--project", type=Path, default=REPO / "projects" / "demo")
    parser.add_argument("--motion", default="slash_1", help="the motion whose marks are dragged")
    parser.add_argument("--steps", type=int, default=40, help="frames moved each way per drag")
    args = parser.parse_args()
    app = _app()
    folder = Path(tempfile.mkdtemp(prefix="bench_interaction_")) / args.project.name
    shutil.copytree(args.project, folder)  # opening the copy writes nothing into the project given

    build_s = peer_build(folder)
    peer_paint_s = peer_window(app, folder)
    opened = measure_open(app, folder)
    window = opened.pop("window")
    drags = measure_drags(app, window, args.motion, args.steps)
    peer = peer_drags(app, drags, args.steps)
    window.close()

    print(f"project {args.project} ({len(window.context.project.motions)} motions, "
          f"{len(window.context.project.action_models)} action models); window 1400x900")
    print(f"open: first paint {opened['first paint s']:.3f} s, longest UI stall {opened['longest stall ms']:.0f} ms, "
          f"built after {opened['built s']:.3f} s")
    print(f"  peers: build_project alone {build_s:.3f} s; a bare QMainWindow + QTreeWidget of the motions: first "
          f"paint {peer_paint_s:.3f} s")
    print(f"  first paint / bare window {opened['first paint s'] / peer_paint_s:.1f}x; longest stall / build "
          f"{opened['longest stall ms'] / 1000 / build_s:.2f}x")
    print(f"drag on {args.motion} (timeline {drags['size'][0]}x{drags['size'][1]}), ms per step:")
    for name in ("key", "trim"):
        (ours, handlers), theirs = drags[name].T, peer[name][:, 0]
        print(f"  {name:4s} studio p50 {np.median(ours):6.1f}  p90 {np.percentile(ours, 90):6.1f}  (handlers p50 "
              f"{np.median(handlers):5.1f}, {len(ours)} steps) | stock pyqtgraph p50 {np.median(theirs):6.1f}  "
              f"p90 {np.percentile(theirs, 90):6.1f}  ratio {np.median(ours) / np.median(theirs):.1f}x")
    values = {"key drag step p50 ms": float(np.median(drags["key"][:, 0])),
              "trim drag step p50 ms": float(np.median(drags["trim"][:, 0])),
              "first paint s": opened["first paint s"], "longest stall ms": opened["longest stall ms"]}
    failed = False
    for name, target in TARGETS.items():
        ok = values[name] <= target
        failed |= not ok
        print(f"{'PASS' if ok else 'FAIL'}  {name:22s} {values[name]:8.3f}  (target <= {target:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
