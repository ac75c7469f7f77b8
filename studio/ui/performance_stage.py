"""The performance's 3D stage: the character and its translucent red key pose, the camera that
frames the character and follows its pelvis, and the frame meter that closes each shown input's
latency when the GL frame is swapped."""
from __future__ import annotations

import numpy as np

from studio.model.character import Character
from studio.runtime.timing import FrameMeter

from .viewport import SkeletonView, framed_points, to_gl

KEY_POSE_COLOR = (0.95, 0.25, 0.2, 1.0)
KEY_POSE_ALPHA = 0.4
FOLLOW_S = 0.3
APART_M = 0.3
"""A key pose whose pelvis stands this far from the character's is framed beside it (seen side-on)."""


class PerformanceStage:
    """`show(...)` per tick sets only what changed; a still character costs no GL frame."""

    def __init__(self) -> None:
        self.view = SkeletonView()
        self.figure = self.key_figure = None
        self.meter = FrameMeter()
        self._figure_key = None
        self._shown_key = None
        self._camera: np.ndarray | None = None
        self._pelvis = 0
        self._unpainted: list[float] = []
        self._drawn = False
        self.view.frameSwapped.connect(self._on_frame_swapped)

    def set_character(self, character: Character, hidden) -> None:
        """The figures of a character (`hidden`: joints not drawn), kept while its skeleton, roles
        and scale stay; the character shown, the key pose hidden until a `show` gives one."""
        key = (character.skeleton.parents.tobytes(), tuple(character.roles.index.items()), character.metres_per_unit)
        if key != self._figure_key:
            for figure in (self.figure, self.key_figure):
                if figure is not None:
                    figure.remove()
            self.key_figure = self.view.add_figure(character, KEY_POSE_COLOR, hidden, KEY_POSE_ALPHA)
            self.figure = self.view.add_figure(character, hidden=hidden)
            self._figure_key = key
        self.figure.set_visible(True)
        self.key_figure.set_visible(False)
        self._shown_key = None

    def hide_figures(self) -> None:
        """No character until the next character's first `show`."""
        for figure in (self.figure, self.key_figure):
            if figure is not None:
                figure.set_visible(False)
        self._shown_key = None

    def reset_camera(self) -> None:
        """The next `show` frames the character instead of easing the camera toward it."""
        self._camera = None

    def frame_character(self) -> None:
        """Fill the view with the character and its key pose while shown, centred between their
        pelvises (View ▸ Frame Character, F): the ghost is never cut off at the view's edge, and one
        that stands apart (a walk's, a stride ahead) is seen beside the character, not over it."""
        if self.figure is not None and self.figure.visible:
            azimuth = self._side_on()
            if azimuth is not None:
                self.view.setCameraPosition(azimuth=azimuth)
            self.view.frame_character(self.figure, self._pelvis, (self.key_figure,))
            self._camera = self._centre()

    def _side_on(self) -> float | None:
        """The camera azimuth (degrees) nearest the view's from which the key pose stands beside the
        character; None while it is hidden or stands within APART_M of the character's pelvis."""
        if not self.key_figure.visible:
            return None
        offset = to_gl(self.key_figure.positions[self._pelvis] - self.figure.positions[self._pelvis])[:2]
        if np.linalg.norm(offset) < APART_M:
            return None
        along, current = np.degrees(np.arctan2(offset[1], offset[0])), self.view.opts["azimuth"]
        return float(min((along + 90, along - 90), key=lambda a: abs((a - current + 180) % 360 - 180)))

    def _centre(self) -> np.ndarray:
        """Where the camera looks: between the pelvises of the character and its key pose while shown."""
        return framed_points([self.figure, self.key_figure], self._pelvis)[1]

    def show(self, positions: np.ndarray, key: np.ndarray | None, pelvis: int, dt: float,
             arrivals: list[float]) -> None:
        """The character's (J, 3) positions, the key pose (None: hidden), the camera eased toward
        the pelvis over dt; `arrivals` are the input times this pose shows (for the meter)."""
        changed = not np.array_equal(positions, self.figure.positions)
        if changed:
            self.figure.set_pose(positions)
        if key is not self._shown_key:
            changed = True
            self._shown_key = key
            self.key_figure.set_visible(key is not None)
            if key is not None:
                self.key_figure.set_pose(key)
        self._pelvis = pelvis
        changed |= self._follow(self._centre(), dt)
        if changed:  # else nothing is painted
            self._unpainted.extend(arrivals)
            self._drawn = True
            self.view.paint_now()

    def _follow(self, centre: np.ndarray, dt: float) -> bool:
        """Ease the camera toward `centre` over the ground (time constant FOLLOW_S); True if it
        moved. The first pose (and the first after a reset) is framed."""
        if self._camera is None:
            self.frame_character()
            return True
        step = (centre - self._camera) * min(1.0, dt / FOLLOW_S)
        if np.abs(step).max() < 1e-5:
            return False
        self._camera += step
        self.view.follow(self._camera)
        return True

    def _on_frame_swapped(self) -> None:
        """The first composition after a shown change closes its inputs; others (a panel repainting) do not count."""
        if self._drawn:
            self._drawn = False
            self.meter.painted(self._unpainted)
            self._unpainted = []
