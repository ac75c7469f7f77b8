"""Planted feet stay planted: a heel or toe the examples keep on the ground stays fixed in the
world while it is planted, whatever the blend does (METHOD §3, §6: the feet stay where the
examples had them, across actions, pose control and the transitions between them).

Per step and foot, from the feature vector the controller decoded and how planted its heel and
toe are (model.contacts.CONTACT_POINTS: the examples' contacts blended as their poses are, in
[0, 1]): a point plants at PLANT_AT and lifts once below LIFT_BELOW for LIFT_S seconds, and once
lifted stays up LIFT_S at least, so a blend hovering about one value (an extrapolating φ mixes
contacts unevenly) does not lift a foot for a step and set it down elsewhere; then
- a point that becomes planted is pinned where the output has it now (so pinning never moves it);
- heel pinned: the ankle stays there; toe pinned too: the foot turns (least rotation) so that the
  toe stays on its pin; toe pinned alone: the foot keeps the blend's rotation, the ankle is placed
  so that the toe stays (the heel rises about the ball of the foot);
- the difference between the pinned foot and the blend's foot is kept as a correction that, once
  nothing pins the foot, it takes up gradually as it moves, as far as the speed limit leaves room
  beside the blend's own motion of the foot: a released foot glides back into the blend instead
  of jumping;
- a pinned foot the leg cannot reach is reached by moving the pelvis (legs.reach_shift), and one
  out of reach by more than MAX_STRETCH_M lets go (the body has moved on: it must step), except
  in pose control, whose examples all stand where they are (the pelvis then gives way); it is
  planted again once the examples lift it and set it down, or once it has glided back onto the
  blend's foot (its correction all taken up), there, so that pose control, whose examples never lift
  a foot, does not leave the feet gliding with the blend for good.
Pins and corrections are held in world coordinates, so a change of the character's coordinates
at the end of an action that moves the body does not move a planted foot. Each foot is solved on
plain floats (studio.motion.vec3): a few 3-vectors, where numpy's cost per call would be most of
the time.
"""
from __future__ import annotations

import math

import numpy as np

from studio.model.features import FeatureSpace
from studio.model.legs import REACH_MARGIN_M, reach_shift
from studio.motion import vec3

PLANT_AT, LIFT_BELOW, LIFT_S = 0.5, 0.25, 0.07
MIN_LEVER_M = 0.05
"""A foot's rotation correction fades at the fade speed over at least this lever (its toe)."""
TRAVEL_SHARE = 0.15
DRIFT_M_S = 0.1
"""A released foot takes up its correction by TRAVEL_SHARE of its own travel a step and DRIFT_M_S,
as far as the speed limit leaves room beside the blend's own motion of it."""
PELVIS_EASE = 0.15
"""The pelvis eases back from a shift that let the legs reach at this share of the speed limit."""
MAX_STRETCH_M = 0.1
"""A pinned foot further than this beyond its leg's reach lets go (the pelvis takes up less)."""
_ZERO = (0.0, 0.0, 0.0)


def _toward_zero(v, step: float) -> tuple:
    """v shortened by `step` (to zero, never past it)."""
    return vec3.scaled(v, max(0.0, 1.0 - step / max(vec3.norm(v), 1e-12)))


def _within(point, centre, radius: float) -> tuple:
    """point pulled onto the sphere (centre, radius) where outside it."""
    delta = vec3.add(point, centre, -1.0)
    return vec3.add(centre, delta, min(1.0, radius / max(vec3.norm(delta), 1e-12)))


class FootLock:
    """`apply(f, contacts, position, yaw, dt, speed_limit) -> f` with the feet pinned (`planted`
    says which points are); `reset()` frees them."""

    def __init__(self, features: FeatureSpace) -> None:
        self.features = features
        self.toe = features.toe_offsets.tolist()  # per foot: the toe in the ankle's frame
        self.lever = [max(vec3.norm(toe), MIN_LEVER_M) for toe in self.toe]
        self.reach = features.leg_reach.tolist()
        self.floor = features.floor.reshape(2, 2).tolist()  # per foot: heel, toe
        self.reset()

    def reset(self) -> None:
        self.touching = [False] * 4  # the blend's contacts (CONTACT_POINTS), with hysteresis
        self.low = [0.0] * 4  # seconds each contact has been below LIFT_BELOW
        self.air = [math.inf] * 4  # seconds since each point lifted
        self.stepping = [False] * 2  # let go while touching (out of reach) until lifted or back on the blend
        self.points = [False] * 4  # touching and not stepping: pinned
        self.pelvis_shift = _ZERO  # world shift of the pelvis that lets the legs reach
        self.last_ankle: list | None = None  # the blend's ankles at the last step (world)
        self.pins: list = [None] * 4  # world positions of the points; None: not pinned
        self.shifts, self.turns = [_ZERO] * 2, [_ZERO] * 2  # per foot: the world ankle shift, foot turn (rotation vector)

    @property
    def planted(self) -> np.ndarray:
        """(4,) which points (heel, toe per foot) are planted."""
        return np.array(self.points)

    @property
    def heel_pin(self) -> np.ndarray:
        """(2, 3) the heels' pins, NaN where a heel is not pinned."""
        return np.array([pin or (math.nan,) * 3 for pin in self.pins[0::2]])

    @property
    def shift(self) -> np.ndarray:
        """(2, 3) the world ankle correction."""
        return np.array(self.shifts)

    @property
    def turn(self) -> np.ndarray:
        """(2, 3) the world foot-rotation correction, rotation vectors."""
        return np.array(self.turns)

    @property
    def pelvis(self) -> np.ndarray:
        """(3,) the world shift of the pelvis that lets the legs reach."""
        return np.array(self.pelvis_shift)

    def apply(self, f: np.ndarray, contacts: np.ndarray, position: np.ndarray, yaw: float, dt: float,
              speed_limit: float, may_step: bool = True) -> np.ndarray:
        """f (D,) in the character's frame at `position` / `yaw`; contacts (4,) in [0, 1] heel, toe
        per foot; speed_limit (m/s) no released foot exceeds while it takes up its correction;
        may_step: a foot out of reach may let go (False: pose control, the pelvis gives way).
        Returns f with the feet pinned and the pelvis shifted (its other entries as they are)."""
        dt = max(dt, 0.0)
        self._hysteresis(contacts.tolist(), dt)
        heading, origin = vec3.yaw_rows(yaw), tuple(position.tolist())
        blend = [(vec3.add(origin, vec3.apply(heading, ankle)), vec3.product(heading, rotation))
                 for ankle, rotation in self.features.foot_frames(f)]  # the blend's feet in the world
        hips = [vec3.add(origin, vec3.apply(heading, hip)) for hip in self.features.hip_positions(f)]
        last, self.last_ankle = self.last_ankle, [ankle for ankle, _ in blend]
        feet = []
        for k, (ankle, rotation) in enumerate(blend):
            travel = 0.0 if last is None else vec3.norm(vec3.add(ankle, last[k], -1.0))
            headroom = max(speed_limit * dt - travel, 0.0)  # what the limit leaves beside the blend
            step = min(TRAVEL_SHARE * travel + DRIFT_M_S * dt, headroom)
            self.shifts[k] = _toward_zero(self.shifts[k], step)
            self.turns[k] = _toward_zero(self.turns[k], step / self.lever[k])
            feet.append(self._pinned(k, ankle, rotation, hips[k], may_step))
        pinned = [self.pins[2 * k] is not None or self.pins[2 * k + 1] is not None for k in range(2)]
        ease = PELVIS_EASE * speed_limit * dt  # the pelvis eases back, then moves by what is needed
        relaxed = _toward_zero(self.pelvis_shift, ease)
        targets = [out if on else ankle for (out, _), (ankle, _), on in zip(feet, blend, pinned)]
        self.pelvis_shift = pelvis = vec3.add(relaxed, reach_shift([vec3.add(h, relaxed) for h in hips], targets, self.reach))
        for k, ((out_ankle, out_rotation), (ankle, rotation)) in enumerate(zip(feet, blend)):
            if not pinned[k]:  # a gliding foot stays within reach and above the floor: its correction gives way
                out_ankle = _within(out_ankle, vec3.add(hips[k], pelvis), self.reach[k] - REACH_MARGIN_M)
                out_ankle = vec3.add(out_ankle, (0.0, self._above_floor(k, ankle, rotation, out_ankle, out_rotation), 0.0))
                feet[k] = out_ankle, out_rotation
            self.shifts[k] = vec3.add(out_ankle, ankle, -1.0)
            self.turns[k] = vec3.rotvec(vec3.product_transposed(out_rotation, rotation))  # out · blendᵀ
        if max(abs(x) for v in self.shifts + self.turns for x in v) < 1e-12 and not any(pelvis):
            return f  # the feet are where the blend has them: f as it is, to the last bit
        local = [(vec3.apply_transposed(heading, vec3.add(out_ankle, origin, -1.0)), vec3.product(vec3.transposed(heading), out_rotation))
                 for out_ankle, out_rotation in feet]
        f = self.features.with_feet(f, local)
        f[0:3] += vec3.apply_transposed(heading, pelvis)
        return f

    def _hysteresis(self, contacts: list, dt: float) -> None:
        """Which points touch (PLANT_AT, LIFT_BELOW for LIFT_S, LIFT_S in the air at least), which
        feet still step (let go while touching, until lifted or back on the blend) and so which
        points are planted."""
        for i, contact in enumerate(contacts):
            self.low[i] = self.low[i] + dt if contact < LIFT_BELOW else 0.0
            self.air[i] = 0.0 if self.touching[i] else self.air[i] + dt
            self.touching[i] = self.low[i] < LIFT_S if self.touching[i] else contact >= PLANT_AT and self.air[i] >= LIFT_S
        for k in range(2):
            on_blend = not any(self.shifts[k]) and not any(self.turns[k])  # its correction all taken up
            self.stepping[k] = self.stepping[k] and (self.touching[2 * k] or self.touching[2 * k + 1]) and not on_blend
        self.points = [touching and not self.stepping[i // 2] for i, touching in enumerate(self.touching)]

    def _pinned(self, k: int, ankle, rotation, hip, may_step: bool) -> tuple:
        """Foot k's ankle and rotation: the blend's (ankle, rotation) with its correction, then moved
        onto its pins: the heel onto its pin; with the toe pinned too, turned about the heel onto
        the toe's (the least rotation); with the toe alone, carried onto it. A point planted now is
        pinned where the foot is (so pinning never moves it); a pinned foot the leg could reach
        only by stretching more than MAX_STRETCH_M is let go (the body has moved on: the foot must
        step) where may_step, and stays free until the examples lift it."""
        corrected = vec3.add(ankle, self.shifts[k]), vec3.turned(self.turns[k], rotation)
        heel, toe = (pin if planted else None for pin, planted in zip(self.pins[2 * k:2 * k + 2], self.points[2 * k:2 * k + 2]))
        out_ankle, out_rotation = corrected
        if heel is not None:
            out_ankle = heel
        if toe is not None:
            reached = vec3.apply(out_rotation, self.toe[k])  # the toe from the ankle
            if heel is not None:
                aim = vec3.least_turn(reached, vec3.add(toe, heel, -1.0))
                out_rotation = out_rotation if aim is None else vec3.product(aim, out_rotation)
            else:
                out_ankle = vec3.add(toe, reached, -1.0)
        if self.points[2 * k] and heel is None:
            heel = out_ankle
        if self.points[2 * k + 1] and toe is None:
            toe = vec3.add(out_ankle, vec3.apply(out_rotation, self.toe[k]))
        self.pins[2 * k:2 * k + 2] = heel, toe
        pinned = heel is not None or toe is not None
        if may_step and pinned and vec3.norm(vec3.add(out_ankle, hip, -1.0)) - self.reach[k] > MAX_STRETCH_M:
            self.stepping[k] = True
            self.pins[2 * k:2 * k + 2], self.points[2 * k:2 * k + 2] = (None, None), (False, False)
            return corrected
        return out_ankle, out_rotation

    def _above_floor(self, k: int, ankle, rotation, out_ankle, out_rotation) -> float:
        """How far to raise foot k so that its heel and toe are no lower than the floor, or than the
        blend has them where the blend goes lower."""
        (heel_floor, toe_floor), toe = self.floor[k], self.toe[k]
        heel_lift = min(heel_floor, ankle[1]) - out_ankle[1]
        toe_lift = min(toe_floor, ankle[1] + vec3.dot(rotation[1], toe)) - (out_ankle[1] + vec3.dot(out_rotation[1], toe))
        return max(0.0, heel_lift, toe_lift)
