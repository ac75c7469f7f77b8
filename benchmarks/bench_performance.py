"""Frame rate and input-to-display latency of the performance tab, driven by a replayed recording.

    xvfb-run -a -s "-screen 0 1280x1024x24" .venv/bin/python benchmarks/bench_performance.py \\
        [--project projects/demo] [--recording three-claps] [--seconds 10] [--sticks]

Opens the project (default: projects/demo, else the small test project written to a temporary
folder), shows the PerformanceTab at 1280x800 with the characters drawn as bodies (--sticks: stick
figures) and drives it with a looped ReplayDevice of a real Leap recording for --seconds. Measured
by the tab's own FrameMeter: paint intervals (fps) and, for every device frame, the time from its
arrival on the device thread to the paint that showed it (GL frameSwapped). Also timed: the tab's
tick (drain, hand pipeline, controller step, set the figures) and the GL paint, to say what limits
the rate. The peer, a bare pyqtgraph GLViewWidget drawing one stick figure, runs just before and
just after the tab, and the tab's fps is given as a ratio of their mean; so is each one's frame
cost, from a timer tick to the buffer swap that shows it (what a frame takes, whatever the timer
caps the rate at). Exits 1 when a target fails. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data"
RECORDINGS = DATA / "hands" / "leapjs-playback"
TARGETS = {"fps_p50": 60.0, "fps_vs_peer": 1.0, "latency_p50_ms": 20.0, "latency_p95_ms": 30.0}


def _project(path: Path | None) -> Path:
    if path is not None:
        return path
    demo = REPO / "projects" / "demo"
    if (demo / "project.json").is_file():
        return demo
    sys.path.insert(0, str(REPO / "tests"))
    from small_project import write_small_project

    return write_small_project(DATA, Path(tempfile.mkdtemp(prefix="bench_performance_")))


def _stamped(function, events: list, name: str):
    """Wrap `function` to log (name, start, end) on the monotonic clock (the devices' clock)."""
    def wrapper(*args, **kwargs):
        start = time.monotonic()
        result = function(*args, **kwargs)
        events.append((name, start, time.monotonic()))
        return result

    return wrapper


def _stages(events: list) -> np.ndarray:
    """Per shown frame (ms): the tick's own work (before it paints), the wait from the tick to
    paintGL (when the paint is not the tick's own), paintGL, paintGL end -> frameSwapped (the
    buffer swap, and the window's composition where Qt composes it)."""
    rows, tick, paint = [], None, None
    for name, start, end in sorted(events, key=lambda event: event[1]):
        if name == "tick":
            tick, paint = (start, end), None
        elif name == "paint" and tick is not None:
            paint = (start, end)
        elif name == "swap" and tick is not None and paint is not None:
            inside = paint[0] < tick[1]  # the tick painted at once
            work = (paint[0] if inside else tick[1]) - tick[0]
            rows.append((work, 0.0 if inside else paint[0] - tick[1], paint[1] - paint[0], start - paint[1]))
            tick = paint = None
    return 1000 * np.array(rows)


def _bare_viewer(app, width: int, height: int, seconds: float, positions: np.ndarray, parents) -> tuple[float, float]:
    """The peer: a bare pyqtgraph GLViewWidget of the same size drawing one stick figure from
    precomputed poses on the tab's timer (a precise one, the display's frame), nothing else (the
    least any live viewer does). Returns its fps p50 and its frame cost p50 (ms from a tick to
    the buffer swap that shows it: the paint and the window's composition)."""
    import pyqtgraph.opengl as gl
    from PySide6.QtCore import Qt, QTimer

    from studio.ui.performance_tab import frame_interval_ms

    from studio.ui.viewport import to_gl

    view = gl.GLViewWidget()
    view.resize(width, height)
    view.addItem(gl.GLGridItem())
    edges = np.array([(p, j) for j, p in enumerate(parents) if p >= 0])
    bones = gl.GLLinePlotItem(mode="lines", width=3.0)
    joints = gl.GLScatterPlotItem(size=7.0, pxMode=True)
    view.addItem(bones)
    view.addItem(joints)
    swaps: list[float] = []
    costs: list[float] = []
    ticked: list[float] = []

    def swapped():
        swaps.append(time.monotonic())
        if ticked:
            costs.append(swaps[-1] - ticked.pop())

    view.frameSwapped.connect(swapped)
    frame = [0]

    def tick():
        ticked[:] = [time.monotonic()]
        points = to_gl(positions[frame[0] % len(positions)])
        frame[0] += 1
        bones.setData(pos=points[edges].reshape(-1, 3))
        joints.setData(pos=points)

    timer = QTimer(interval=frame_interval_ms(app.primaryScreen()), timerType=Qt.TimerType.PreciseTimer)
    timer.timeout.connect(tick)
    view.show()
    timer.start()
    QTimer.singleShot(round(seconds * 1000), app.quit)
    app.exec()
    timer.stop()
    view.close()
    intervals = np.diff(swaps[len(swaps) // 10:])
    return float(1.0 / np.median(intervals)), 1000 * float(np.median(costs[len(costs) // 10:]))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--project", type=Path)
    parser.add_argument("--recording", default="three-claps", help="a name in shared/data/hands/leapjs-playback")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--size", default="1280x800", help="window size, WIDTHxHEIGHT")
    parser.add_argument("--sticks", action="store_true", help="draw stick figures (View > Stick Figures), not bodies")
    args = parser.parse_args()
    os.environ.setdefault("QT_QPA_PLATFORM", "xcb")

    from PySide6.QtCore import QTimer

    from studio.motion import bvh
    from studio.runtime.devices.replay import ReplayDevice
    from studio.runtime.timing import FrameMeter
    from studio.ui.app import application
    from studio.ui.context import ProjectContext
    from studio.ui.display import display_options
    from studio.ui.performance_tab import PerformanceTab

    app = application()
    folder = _project(args.project)
    context = ProjectContext()
    context.open(folder)
    if context.built is None:
        raise SystemExit(f"{folder}: the project does not build")
    display_options().set_sticks(args.sticks)
    width, height = (int(v) for v in args.size.split("x"))
    built = context.built
    first = context.project.motions[0]  # the peer draws the project's first motion, frame by frame
    poses = bvh.load(context.project.motion_path(first.id)).global_positions() * built.character.metres_per_unit
    peer_seconds, parents = min(args.seconds, 5.0), built.character.skeleton.parents
    peer = [_bare_viewer(app, width, height, peer_seconds, poses, parents)]  # before and after the tab
    tab = PerformanceTab(context)
    tab.resize(width, height)
    tab.show()
    events: list = []
    tab.tick = _stamped(tab.tick, events, "tick")
    tab.timer.timeout.disconnect()
    tab.timer.timeout.connect(tab.tick)
    tab.stage.view.paintGL = _stamped(tab.stage.view.paintGL, events, "paint")
    tab.stage.view.frameSwapped.connect(lambda: events.append(("swap", time.monotonic(), time.monotonic())))
    device = ReplayDevice(RECORDINGS / f"{args.recording}.json", loop=True)

    def begin():
        tab.devices.attach(device)
        tab.stage.meter = FrameMeter(window=100_000)
        events.clear()
        QTimer.singleShot(round(args.seconds * 1000), app.quit)

    QTimer.singleShot(1000, begin)  # let the window settle first
    app.exec()
    device.stop()
    summary = tab.stage.meter.summary()
    renderer = "?"
    if tab.stage.view.context() is not None:
        tab.stage.view.makeCurrent()
        from OpenGL import GL

        renderer = GL.glGetString(GL.GL_RENDERER).decode()
        tab.stage.view.doneCurrent()
    print(f"project {folder.name}: {built.character.skeleton.num_joints} joints, {len(built.actions)} action "
          f"models; recording {args.recording} looped for {args.seconds:.0f} s; window {args.size}; "
          f"renderer {renderer}; load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"paints {summary['paints']}, device frames shown {summary['inputs']} ({tab.session.hand_frames} drained, "
          f"{device.dropped} dropped)")
    print(f"fps        p50 {summary['fps_p50']:6.1f}   p5 {summary['fps_p5']:6.1f}")
    latencies = np.array(tab.stage.meter.latencies) * 1000
    print(f"latency ms p50 {summary['latency_p50_ms']:6.1f}   p95 {summary['latency_p95_ms']:6.1f}   "
          f"max {latencies.max():6.1f}")
    stages = _stages(events)
    names = ("tick (drain, pipeline, step, figures)", "tick end -> paintGL", "paintGL", "paintGL end -> swapped")
    for name, column in zip(names, stages.T):
        print(f"  {name:40s} p50 {np.median(column):6.2f}  p95 {np.percentile(column, 95):6.2f} ms")
    frame = 1000 / summary["fps_p50"]
    medians = np.median(stages, axis=0)
    pipeline = float(medians.sum())
    largest = names[int(np.argmax(medians))]
    if pipeline < 0.8 * frame:
        print(f"limited by: the wait between frames, the {1000 / tab.timer.interval():.0f} Hz timer or other processes "
              f"(tick-to-swap {pipeline:.1f} ms of each {frame:.1f} ms frame)")
    else:
        print(f"limited by: the work of a frame, tick-to-swap {pipeline:.1f} ms of each {frame:.1f} ms, most of it "
              f"{largest} ({medians.max():.1f} ms)")
    print("latency = the wait for the next tick (0 to one frame) + tick-to-swap")
    figures = "stick figures" if args.sticks else f"bodies ({tab.stage.figure.shape.count} capsules each)"
    print(f"figures drawn: {figures}")
    tab.close()
    peer.append(_bare_viewer(app, width, height, peer_seconds, poses, parents))
    (peer_fps, peer_cost) = np.mean(peer, axis=0)
    summary["fps_vs_peer"] = summary["fps_p50"] / peer_fps
    print(f"peer: a bare pyqtgraph GLViewWidget ({args.size}, one stick figure, the tab's {tab.timer.interval()} ms precise timer) p50 {peer[0][0]:.1f} fps "
          f"before the tab, {peer[1][0]:.1f} after; studio's tab reaches {summary['fps_vs_peer']:.2f}x of their mean")
    cost = float(np.median(stages.sum(axis=1)))
    print(f"frame cost, tick to buffer swap, p50: the tab {cost:.1f} ms (step, two figures, paint, swap), the peer "
          f"{peer[0][1]:.1f} and {peer[1][1]:.1f} ms (one stick figure, paint, composition, swap): {cost / peer_cost:.2f}x")
    failed = False
    for key, target in TARGETS.items():
        value = summary[key]
        ok = value >= target if key.startswith("fps") else value <= target
        failed |= not ok
        sign = ">=" if key.startswith("fps") else "<="
        print(f"{'PASS' if ok else 'FAIL'}  {key:16s} {value:7.1f}  (target {sign} {target:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
