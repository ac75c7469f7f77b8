"""The timeline of the selected motion: curves of its end effectors over frames (reach from the
pelvis, height or speed of the hands, feet, head, centre of mass: `curve_picker`), the playhead, the
key-pose mark, the trim range and the pose examples; play/pause and scrub. A mark drag is previewed (view state, the
key-pose drag also moves the playhead, so the viewport shows that pose) and pushed as one undoable
command on release."""
from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from scipy.ndimage import median_filter
from PySide6.QtCore import QElapsedTimer, QSignalBlocker, Qt, QTimer
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QSpinBox, QStyle, QVBoxLayout, QWidget

from studio.model.character import local_frame
from studio.model.effectors import EFFECTORS, QUANTITIES, effector_curve
from studio.project import commands

from .context import ProjectContext
from .curve_picker import CurvePicker, pen
from .follow import follow
from .drag import MarkDrag

PLAYHEAD_PEN = pg.mkPen((255, 190, 40), width=2)
PLAYHEAD_HOVER_PEN = pg.mkPen((255, 225, 130), width=3)  # its own colour, lighter: never a mark's
KEY_PEN = pg.mkPen((235, 70, 70), width=3)
KEY_HOVER_PEN = pg.mkPen((235, 70, 70), width=5)
TRIM_BRUSH = pg.mkBrush(90, 150, 230, 45)
TRIM_PEN = pg.mkPen((90, 150, 230), width=2)
TRIM_HOVER_PEN = pg.mkPen((90, 150, 230), width=4)
TRIM_HOVER_BRUSH = pg.mkBrush(90, 150, 230, 70)


SPIKE_FRAMES = 7
SPIKE_FACTOR = 2.0
"""A value more than SPIKE_FACTOR times the highest of the curve's running median over SPIKE_FRAMES
frames is a spike of a frame or two (a CMU take's T-pose first frame jumping into its motion: 80 m/s
where the take peaks at 4): drawn, clipped, but it never sets the axis scale. A real peak of a few
frames stays well under it."""


def shown_range(trim: tuple[int, int], frames: int) -> tuple[int, int]:
    """The frames the timeline opens on: the whole file for a whole-file clip, else the clip's
    trim with half its length on either side (a clip split from a long take shows its own range)."""
    start, stop = trim
    if (start, stop) == (0, frames):
        return 0, frames
    margin = (stop - start) // 2
    return max(0, start - margin), min(frames, stop + margin)


def axis_span(values: np.ndarray) -> tuple[float, float]:
    """(low, high) of a curve for its axis, without its spikes (`SPIKE_FACTOR`)."""
    if len(values) == 0:
        return 0.0, 0.0
    smooth = median_filter(values, size=min(SPIKE_FRAMES, len(values)), mode="mirror")
    kept = values[np.abs(values) <= SPIKE_FACTOR * np.abs(smooth).max() + 1e-9]
    return float(kept.min()), float(kept.max())


def held(region: pg.LinearRegionItem) -> bool:
    """True while the user drags the region or one of its edges (not when code moves it)."""
    return region.moving or any(line.moving for line in region.lines)


class TimelineView(QWidget):
    """Shows the context's current motion; the playhead is `context.frame`."""

    def __init__(self, context: ProjectContext, parent: QWidget | None = None):
        super().__init__(parent)
        self.context = context
        self.plot = pg.PlotWidget()
        self.plot.setMouseEnabled(x=True, y=False)
        self.plot.setLabel("bottom", "frame")
        self.plot.getAxis("left").enableAutoSIPrefix(False)  # m and m/s on every motion, never mm/s
        self.plot.showGrid(x=True, y=False, alpha=0.25)
        self.plot.setMenuEnabled(False)
        self.plot.setToolTip("Click or drag to move the playhead; drag the red key-pose line, the blue trim "
                             "edges or the whole range; the wheel zooms in time")
        self.picker = CurvePicker()
        self.curves = {name: self.plot.plot(pen=pen(name)) for name in EFFECTORS}
        self.trim = pg.LinearRegionItem(brush=TRIM_BRUSH, pen=TRIM_PEN, hoverBrush=TRIM_HOVER_BRUSH,
                                        hoverPen=TRIM_HOVER_PEN)
        self.trim.setZValue(-10)
        self.key = pg.InfiniteLine(movable=True, pen=KEY_PEN, hoverPen=KEY_HOVER_PEN, label="key pose",
                                   labelOpts={"position": 0.92, "color": (235, 70, 70)})
        self.playhead = pg.InfiniteLine(movable=True, pen=PLAYHEAD_PEN, hoverPen=PLAYHEAD_HOVER_PEN)
        self.key.setZValue(5)  # above the playhead, which a click anywhere also moves
        self.poses = pg.ScatterPlotItem(symbol="t", size=11, brush=pg.mkBrush(120, 220, 140), pen=None)
        for item in (self.trim, self.poses, self.key, self.playhead):
            self.plot.addItem(item)

        self.play_button = QPushButton()
        self.play_button.setCheckable(True)
        self.play_button.setToolTip("Play / pause the trim range")
        self.frame_box = QSpinBox()
        self.frame_box.setPrefix("frame ")
        self.frame_box.setToolTip("The playhead's frame")
        self.time_label = QLabel()
        self.key_button = QPushButton("Key pose here")
        self.key_button.setToolTip("Set the primary key pose to the playhead's frame")
        row = QHBoxLayout()
        for widget in (self.play_button, self.frame_box, self.time_label):
            row.addWidget(widget)
        row.addStretch(1)
        row.addWidget(self.key_button)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(row)
        layout.addWidget(self.picker)
        layout.addWidget(self.plot, 1)

        self.key_drag = MarkDrag(context, lambda: ("key_frame", self.motion_id), lambda: self._clip().key_frame,
                                 lambda new: commands.set_key_frame(context.project, self.motion_id, new))
        self.trim_drag = MarkDrag(context, lambda: ("trim", self.motion_id), lambda: self._clip().trim,
                                  lambda new: commands.set_trim(context.project, self.motion_id, *new))
        self.key.sigDragged.connect(self._on_key_dragged)
        self.key.sigPositionChangeFinished.connect(lambda line: self._finished(self.key_drag))
        self.trim.sigRegionChanged.connect(self._on_trim_changed)
        self.trim.sigRegionChangeFinished.connect(lambda region: self._finished(self.trim_drag))
        self.playhead.sigPositionChanged.connect(lambda line: context.set_frame(self._clamp_frame(line.value())))
        self.plot.scene().sigMouseClicked.connect(self._on_clicked)
        self.frame_box.valueChanged.connect(context.set_frame)
        self.play_button.toggled.connect(self.set_playing)
        self.key_button.clicked.connect(self._on_key_here)
        self.picker.changed.connect(self._show_curves)

        self._clock = QElapsedTimer()
        self._play_from = 0
        self._timer = QTimer(self, interval=15)
        self._timer.timeout.connect(self._on_tick)
        context.motion_selected.connect(self._on_motion_selected)
        context.frame_changed.connect(self._on_frame_changed)
        follow(context, self, {"trim_changed": self._on_clip_changed, "key_frame_changed": self._on_clip_changed,
                               "pose_example_added": self._refresh_marks, "pose_example_removed": self._refresh_marks})
        context.project_opened.connect(lambda: self._on_motion_selected(None))
        self._on_motion_selected(None)

    @property
    def motion_id(self) -> str | None:
        return self.context.current_motion

    # --- playback -------------------------------------------------------------------------------

    def set_playing(self, playing: bool) -> None:
        """Play the trim range in a loop from the playhead, at the file's frame time."""
        playing = playing and self.motion_id is not None
        with QSignalBlocker(self.play_button):
            self.play_button.setChecked(playing)
        icon = QStyle.StandardPixmap.SP_MediaPause if playing else QStyle.StandardPixmap.SP_MediaPlay
        self.play_button.setIcon(self.style().standardIcon(icon))
        if playing:
            self._play_from = self.context.frame
            self._clock.start()
            self._timer.start()
        else:
            self._timer.stop()

    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    def _on_tick(self) -> None:
        start, stop = self._trim()
        frame_time = self.context.motion(self.motion_id).frame_time
        steps = int(self._clock.elapsed() / 1000.0 / frame_time)
        offset = min(max(self._play_from, start), stop - 1) - start
        self.context.set_frame(start + (offset + steps) % (stop - start))

    # --- model -> widgets -----------------------------------------------------------------------

    def _on_motion_selected(self, motion_id: str | None) -> None:
        self.set_playing(False)
        enabled = motion_id is not None and self.context.character is not None
        for widget in (self.plot, self.play_button, self.frame_box, self.key_button):
            widget.setEnabled(enabled)
        if not enabled:
            for curve in self.curves.values():
                curve.setData([], [])
            for item in (self.trim, self.key, self.playhead, self.poses):
                item.setVisible(False)
            return
        try:
            positions = self.context.positions(motion_id)
        except (ValueError, OSError):  # an unreadable file, or one that does not fit: the viewport says why
            return self._on_motion_selected(None)
        frames = len(positions)
        for item in (self.trim, self.playhead):
            item.setVisible(True)
        with QSignalBlocker(self.playhead), QSignalBlocker(self.trim):  # new bounds are no drag
            self.playhead.setBounds((0, frames - 1))
            self.trim.setBounds((0, frames))
        with QSignalBlocker(self.frame_box):
            self.frame_box.setRange(0, frames - 1)
        self.plot.setXRange(*shown_range(self._clip().trim, frames), padding=0.02)
        self._show_curves()
        self._on_frame_changed(self.context.frame)

    def _show_curves(self) -> None:
        """The picked effectors' curves of the picked quantity, in the motion's local frame at its
        trim start (m, m/s); the y axis fits them over the frames shown, spikes of one or two frames
        left out (`axis_span`). (No local frame changes a height, a speed or a reach: its origin is
        on the ground and it turns about y, so a new trim, base foot or orientation leaves the curves
        as they are.)"""
        if self.motion_id is None or not self.plot.isEnabled():
            return
        quantity, shown = self.picker.quantity, self.picker.effectors
        self.plot.setLabel("left", quantity.split()[0], units=QUANTITIES[quantity])  # "reach (m)": the box says more
        character, motion = self.context.character, self.context.motion(self.motion_id)
        positions, clip = self.context.positions(self.motion_id), self._clip()
        frame = local_frame(character, motion, clip.trim[0], clip.base_foot,
                            None if clip.orientation == "auto" else float(clip.orientation))
        low, high = 0.0, 0.5 if quantity == "speed" else 0.2
        start, stop = shown_range(clip.trim, len(positions))
        for name, curve in self.curves.items():
            curve.setVisible(name in shown)
            if name not in shown:
                continue
            values = effector_curve(positions, character.roles, frame, motion.frame_time, name, quantity)
            curve.setData(np.arange(len(values)), values)
            span = axis_span(values[start:stop])
            low, high = min(low, span[0]), max(high, span[1])
        self.plot.setYRange(low, high, padding=0.05)
        self._refresh_marks()  # the pose examples' marks sit near the top

    def _refresh_marks(self) -> None:
        if self.motion_id is None or not self.plot.isEnabled():
            return
        trim, key = self._trim(), self._key_frame()
        with QSignalBlocker(self.trim), QSignalBlocker(self.key):
            self.trim.setRegion(trim)
            self.key.setVisible(key is not None)
            if key is not None:
                self.key.setBounds((trim[0], trim[1] - 1))
                self.key.setValue(key)
        frames = [e.frame for e in self.context.project.pose_model.examples if e.motion == self.motion_id]
        top = self.plot.getViewBox().viewRange()[1][1]
        self.poses.setData(frames, [0.93 * top] * len(frames))
        self.poses.setVisible(bool(frames))

    def _on_clip_changed(self, motion_id: str) -> None:
        if motion_id == self.motion_id:
            self._refresh_marks()

    def _on_frame_changed(self, frame: int) -> None:
        with QSignalBlocker(self.playhead), QSignalBlocker(self.frame_box):
            self.playhead.setValue(frame)
            self.frame_box.setValue(frame)
        if self.motion_id is not None and self.plot.isEnabled():
            seconds = frame * self.context.motion(self.motion_id).frame_time
            self.time_label.setText(f"{seconds:6.2f} s")

    # --- widgets -> model -----------------------------------------------------------------------

    def _clip(self):
        return self.context.project.motion(self.motion_id)

    def _key_frame(self) -> int | None:
        """The key frame shown: a drag's preview, else the document's."""
        return self.context.previews.get(("key_frame", self.motion_id), self._clip().key_frame)

    def _trim(self) -> tuple[int, int]:
        """The trim shown: a drag's preview, else the document's."""
        return self.context.previews.get(("trim", self.motion_id), self._clip().trim)

    def _snap(self, x: float) -> int:
        start, stop = self._trim()
        return min(max(int(round(x)), start), stop - 1)

    def _clamp_frame(self, x: float) -> int:
        return min(max(int(round(x)), 0), len(self.context.positions(self.motion_id)) - 1)

    def _snap_trim(self, region: tuple[float, float]) -> tuple[int, int]:
        """The region as [start, stop) frames, kept around the key pose and the pose examples."""
        frames = len(self.context.positions(self.motion_id))
        marks = [e.frame for e in self.context.project.pose_model.examples if e.motion == self.motion_id]
        marks += [] if self._key_frame() is None else [self._key_frame()]
        start = min(max(int(round(region[0])), 0), min(marks, default=frames - 1))
        stop = max(min(int(round(region[1])), frames), max(marks, default=start) + 1, start + 1)
        return start, stop

    def _on_key_dragged(self, line) -> None:
        """The user drags the key pose: preview it, and show that pose at the playhead."""
        frame = self._snap(line.value())
        self.key_drag.moved(frame)
        self._refresh_marks()  # the mark snaps to whole frames
        self.context.set_frame(frame)

    def _on_trim_changed(self, region) -> None:
        if held(region):
            self.trim_drag.moved(self._snap_trim(region.getRegion()))
            self._refresh_marks()

    def _finished(self, drag) -> None:
        drag.finished()
        self._refresh_marks()

    def _on_clicked(self, event) -> None:
        if self.motion_id is None or event.button() != Qt.MouseButton.LeftButton:
            return
        point = self.plot.getViewBox().mapSceneToView(event.scenePos())
        self.context.set_frame(self._clamp_frame(point.x()))

    def _on_key_here(self) -> None:
        self.context.push(commands.set_key_frame(self.context.project, self.motion_id, self._snap(self.context.frame)))
