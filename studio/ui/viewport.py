"""The 3D viewport: stick figures on a ground grid, orbit/zoom camera (pyqtgraph.opengl)."""
from __future__ import annotations

import numpy as np
import pyqtgraph.opengl as gl
from PySide6.QtGui import QVector3D

Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # (x, y, z) -> (x, -z, y)


def to_gl(points: np.ndarray) -> np.ndarray:
    """(..., 3) metres, y up (BVH) -> GL's z-up axes."""
    return np.asarray(points, dtype=float) @ Y_UP_TO_Z_UP.T


class StickFigure:
    """One skeleton drawn as bones (lines between joints and their parents) and joints (dots);
    `hidden` joints (e.g. the constant root above the pelvis) and their bones are not drawn."""

    def __init__(self, view: gl.GLViewWidget, parents: np.ndarray, color=(0.85, 0.85, 0.9, 1.0), width=3.0,
                 hidden=()):
        self.parents = np.asarray(parents)
        hidden = set(hidden)
        self.shown = np.array([j for j in range(len(self.parents)) if j not in hidden], dtype=int)
        self.edges = np.array([(p, j) for j, p in enumerate(self.parents) if p >= 0 and p not in hidden
                               and j not in hidden], dtype=int).reshape(-1, 2)
        self.bones = gl.GLLinePlotItem(mode="lines", color=color, width=width, antialias=True)
        self.joints = gl.GLScatterPlotItem(size=7.0, color=color, pxMode=True)
        for item in (self.bones, self.joints):
            view.addItem(item)
        self.positions = np.zeros((len(self.parents), 3))

    def set_pose(self, positions: np.ndarray) -> None:
        """Show joint positions (J, 3), metres, y up."""
        self.positions = np.asarray(positions, dtype=float)
        points = to_gl(self.positions)
        self.bones.setData(pos=points[self.edges].reshape(-1, 3))
        self.joints.setData(pos=points[self.shown])

    def set_visible(self, visible: bool) -> None:
        self.bones.setVisible(visible)
        self.joints.setVisible(visible)

    def set_color(self, color) -> None:
        self.bones.setData(color=color)
        self.joints.setData(color=color)


class SkeletonView(gl.GLViewWidget):
    """A GL view with a 1 m ground grid, stick figures added on demand, and an optional
    local-frame marker (origin and facing arrow on the ground)."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setBackgroundColor((30, 32, 38))
        grid = gl.GLGridItem()
        grid.setSize(20, 20)
        grid.setSpacing(0.5, 0.5)
        grid.setColor((90, 95, 110, 160))
        self.addItem(grid)
        self.frame_marker = gl.GLLinePlotItem(mode="lines", color=(1.0, 0.75, 0.2, 1.0), width=3.0)
        self.addItem(self.frame_marker)
        self.frame_marker.setVisible(False)
        self.setCameraPosition(pos=QVector3D(0.0, 0.0, 0.9), distance=4.2, elevation=12, azimuth=-70)

    def add_figure(self, parents: np.ndarray, color=(0.85, 0.85, 0.9, 1.0), width=3.0, hidden=()) -> StickFigure:
        return StickFigure(self, parents, color, width, hidden)

    def show_frame(self, origin: np.ndarray, yaw: float, length: float = 0.5) -> None:
        """Mark a local frame on the ground: its origin and its facing direction (z)."""
        forward = np.array([np.sin(yaw), 0.0, np.cos(yaw)]) * length
        left = np.array([np.cos(yaw), 0.0, -np.sin(yaw)]) * 0.15
        tip = origin + forward
        segments = [origin - left, origin + left, origin, tip, tip, tip - 0.25 * forward + left,
                    tip, tip - 0.25 * forward - left]
        self.frame_marker.setData(pos=to_gl(np.array(segments)))
        self.frame_marker.setVisible(True)

    def follow(self, point: np.ndarray) -> None:
        """Keep the camera centred on a point (metres, y up), at the current angle and distance."""
        x, y, z = to_gl(point)
        self.setCameraPosition(pos=QVector3D(float(x), float(y), 0.9))
