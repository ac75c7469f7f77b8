"""The world joint positions of the motion the editor shows (its file is read once, shared with the
model builds by `build.clip_motion`), so scrubbing and dragging marks reuse them."""
from __future__ import annotations

import numpy as np

from studio.model.character import Character
from studio.motion.motion import Motion


class MotionCache:
    """`positions(motion, character)`, computed once per motion and character."""

    def __init__(self):
        self._positions: tuple = (None, None, None)

    def positions(self, motion: Motion, character: Character) -> np.ndarray:
        """(F, J, 3) world joint positions in metres, y up, of every frame (the character's
        forward kinematics); kept for the last motion asked."""
        cached_motion, cached_character, positions = self._positions
        if cached_motion is not motion or cached_character is not character:
            positions = character.transforms(motion, np.arange(motion.num_frames))[0]
            self._positions = (motion, character, positions)
        return positions
