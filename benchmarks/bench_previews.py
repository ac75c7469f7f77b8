"""Time to draw the pose model tab's component previews: 6 components x (theta = -1, 0, +1) = 18
thumbnails of the character's body, and the sweep view, as after every rebuild.

    xvfb-run -a -s "-screen 0 1280x1024x24" .venv/bin/python benchmarks/bench_previews.py \\
        [--project projects/demo] [--repeats 20]

Shows the PoseModelTab at 1280x800 and, --repeats times, gives its preview the model again
(`ComponentPreview.set_model`: the 19 poses synthesized, the figures posed, the rows framed) and
runs the event loop until every thumbnail shows its new image: the wall time from the call to the
last image. The named peer, in the same run: six bare pyqtgraph GLViewWidgets of the same size in
the same window (the previews before the thumbnails were images), each drawing three stick
figures of the same poses, timed from setting their data to the last of their frame swaps.
Target: all 18 in <= 100 ms (median). Exits 1 when it fails. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
TARGET_MS = 100.0


def _until(app, done, timeout: float = 10.0) -> float:
    """Run the event loop until done(); the seconds it took."""
    start = time.perf_counter()
    while not done():
        app.processEvents()
        if time.perf_counter() - start > timeout:
            raise SystemExit("the views did not draw within 10 s")
    return time.perf_counter() - start


def _peer_ms(app, sizes: list[tuple[int, int]], rows: list[list[np.ndarray]], parents, repeats: int) -> list[float]:
    """Six GLViewWidgets (one per component) in a window, three stick figures each."""
    import pyqtgraph.opengl as gl
    from PySide6.QtWidgets import QGridLayout, QWidget

    from studio.ui.viewport import to_gl

    window = QWidget()
    grid = QGridLayout(window)
    edges = np.array([(p, j) for j, p in enumerate(parents) if p >= 0])
    views, items = [], []
    for i, (width, height) in enumerate(sizes):
        view = gl.GLViewWidget()
        view.setFixedSize(width, height)
        view.addItem(gl.GLGridItem())
        lines = [gl.GLLinePlotItem(mode="lines", width=3.0) for _ in range(3)]
        for line in lines:
            view.addItem(line)
        grid.addWidget(view, i // 2, i % 2)
        views.append(view)
        items.append(lines)
    swapped = [0] * len(views)
    for i, view in enumerate(views):
        view.frameSwapped.connect(lambda i=i: swapped.__setitem__(i, swapped[i] + 1))
    window.show()
    _until(app, lambda: all(swapped))
    times = []
    for r in range(repeats + 1):
        start = time.perf_counter()
        swapped[:] = [0] * len(views)
        for lines, poses in zip(items, rows):
            for k, (line, pose) in enumerate(zip(lines, poses)):
                line.setData(pos=to_gl(pose + [0.6 * (k - 1) + 0.001 * r, 0, 0])[edges].reshape(-1, 3))
        _until(app, lambda: all(swapped))
        times.append(1000 * (time.perf_counter() - start))
    window.close()
    return times[1:]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--project", type=Path, default=REPO / "projects" / "demo")
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    os.environ.setdefault("QT_QPA_PLATFORM", "xcb")

    from studio.ui.app import application
    from studio.ui.component_preview import component_titles
    from studio.ui.context import ProjectContext
    from studio.ui.pose_tab import PoseModelTab

    app = application()
    context = ProjectContext()
    context.open(args.project)
    built = context.built
    if built is None:
        raise SystemExit(f"{args.project}: the project does not build")
    pose = built.pose
    tab = PoseModelTab(context)
    tab.resize(1280, 800)
    tab.show()
    preview = tab.preview
    cells = [row for cell, _, row in preview.cells[:pose.k]]
    views = cells + [preview.sweep_view]
    _until(app, lambda: all(view.drawn for view in views))

    def synthesize(theta: np.ndarray) -> np.ndarray:
        return pose.synthesize(theta).global_positions

    times = []
    for _ in range(args.repeats + 1):
        start = time.perf_counter()
        preview.set_model(built.features, pose.k, synthesize, component_titles(pose))
        _until(app, lambda: all(view.drawn for view in views))
        times.append(1000 * (time.perf_counter() - start))
    times = times[1:]  # the first may still settle the layout
    sizes = [(view.width(), view.height()) for view in cells]
    unit = np.eye(pose.k)
    rows = [[synthesize(-unit[j]), synthesize(0 * unit[j]), synthesize(unit[j])] for j in range(pose.k)]
    tab.close()
    peer = _peer_ms(app, sizes, rows, built.character.skeleton.parents, args.repeats)
    count = 3 * pose.k
    print(f"project {args.project.name}: pose model k={pose.k}, {count} thumbnails of {sizes[0][0]}x{sizes[0][1]} px "
          f"and the sweep view; load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"studio thumbnails (bodies, offscreen images)   median {np.median(times):6.1f} ms   "
          f"p95 {np.percentile(times, 95):6.1f} ms   (x{args.repeats})")
    print(f"peer: {pose.k} bare GLViewWidgets, 3 stick figures each   median {np.median(peer):6.1f} ms   "
          f"p95 {np.percentile(peer, 95):6.1f} ms")
    print(f"  studio / peer: {np.median(times) / np.median(peer):.2f}x")
    ok = np.median(times) <= TARGET_MS
    print(f"{'PASS' if ok else 'FAIL'}  all {count} thumbnails drawn in {np.median(times):.1f} ms (target <= {TARGET_MS:g} ms)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
