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
at the end of an action that moves the body does not move a planted foot. Both feet are solved
together in small fixed-size arrays; the pins and the correction's turn per foot in plain floats.
"""
from __future__ import annotations

import math

import numpy as np

from studio.model.character import yaw_matrix
from studio.model.features import FeatureSpace
from studio.model.legs import REACH_MARGIN_M, _cross3, _dot, _norm, _scaled, _sum3, reach_shift
from studio.motion.rotations import HALF_TURN_COS, matrix_of_rotvec, rotvec_of_matrix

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


def _rodrigues(axis, angle: float) -> list:
    """3 × 3 nested lists: the rotation by `angle` about the unit `axis` (3 floats), Rodrigues'
    R = cos θ I + sin θ [k]x + (1 − cos θ) k kᵀ."""
    (x, y, z), c, s = axis, math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return [[c + t * x * x, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, c + t * z * z]]


def _least_turn(a, b) -> list | None:
    """The least rotation taking direction a onto b (3 floats each): about k = a × b / |a × b| by
    θ = atan2(|a × b|, a · b); None (no turn) where |a × b| ≤ 1e-12."""
    cross = _cross3(a, b)
    sin = math.sqrt(_dot(cross, cross))
    return _rodrigues(_scaled(cross, 1.0 / sin), math.atan2(sin, _dot(a, b))) if sin > 1e-12 else None


def _turned(rotvec, rotation) -> list:
    """matrix_of_rotvec(rotvec) @ rotation for one foot, nested lists: Rodrigues' rotation by θ =
    |v| about v / θ (none at θ = 0)."""
    angle = math.sqrt(_dot(rotvec, rotvec))
    if angle == 0.0:
        return rotation
    return _product(_rodrigues(_scaled(rotvec, 1.0 / angle), angle), rotation)


def _product(a, b) -> list:
    """a @ b of 3 × 3 nested lists."""
    return [[_dot(row, column) for column in zip(*b)] for row in a]


def _rotvec(m) -> list:
    """rotvec_of_matrix of one 3 × 3 nested list: the axis times sin θ is the antisymmetric part,
    cos θ = (tr R − 1) / 2, θ = atan2(sin θ, cos θ); near a half turn rotvec_of_matrix itself."""
    cos = 0.5 * (m[0][0] + m[1][1] + m[2][2] - 1.0)
    if cos < HALF_TURN_COS:
        return rotvec_of_matrix(np.array(m)).tolist()
    axis_sin = (0.5 * (m[2][1] - m[1][2]), 0.5 * (m[0][2] - m[2][0]), 0.5 * (m[1][0] - m[0][1]))
    sin = math.sqrt(_dot(axis_sin, axis_sin))
    return list(_scaled(axis_sin, math.atan2(sin, cos) / sin if sin > 0.0 else 0.0))


def _within(points: np.ndarray, centres: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """points (K, 3) pulled onto the spheres (centres (K, 3), radius (K,)) where outside them."""
    delta = points - centres
    return centres + delta * np.minimum(1.0, radius / np.maximum(_norm(delta), 1e-12))[:, None]


def _toward_zero(length: np.ndarray, step: float | np.ndarray) -> np.ndarray:
    """The factor that shortens vectors of `length` by `step` (to zero, never past it)."""
    return np.maximum(0.0, 1.0 - step / np.maximum(length, 1e-12))


_FOOT = np.array([0, 0, 1, 1])  # the foot of each contact point (CONTACT_POINTS)


class FootLock:
    """`apply(f, contacts, position, yaw, dt, speed_limit) -> f` with the feet pinned (`planted`
    says which points are); `reset()` frees them."""

    def __init__(self, features: FeatureSpace) -> None:
        self.features = features
        self.toe = features.toe_offsets  # (2, 3) toe in the ankle's frame
        self.toe_rows = self.toe.tolist()
        self.lever = np.maximum(_norm(self.toe), MIN_LEVER_M)
        self.levers = np.stack([np.ones(2), self.lever])  # (2, 2): what a correction's length is divided by to fade
        self.reach = features.leg_reach
        self.reset()

    def reset(self) -> None:
        self.touching = np.zeros(4, dtype=bool)  # the blend's contacts, with hysteresis
        self.low = np.zeros(4)  # seconds each contact has been below LIFT_BELOW
        self.air = np.full(4, np.inf)  # seconds since each point lifted
        self.stepping = np.zeros(2, dtype=bool)  # let go while touching (out of reach) until lifted or back on the blend
        self.planted = np.zeros(4, dtype=bool)  # touching and not stepping: pinned
        self.pelvis = np.zeros(3)  # world shift of the pelvis that lets the legs reach
        self.last_ankle: np.ndarray | None = None  # the blend's ankles at the last step (world)
        self.pins = np.full((4, 3), np.nan)  # world positions of the points (CONTACT_POINTS); NaN: not pinned
        self.correction = np.zeros((2, 2, 3))  # per foot: the world ankle shift, the world foot turn (rotation vector)

    @property
    def heel_pin(self) -> np.ndarray:
        """(2, 3) the heels' pins (a view of `pins`)."""
        return self.pins[0::2]

    @property
    def shift(self) -> np.ndarray:
        """(2, 3) the world ankle correction (a view of `correction`)."""
        return self.correction[0]

    @property
    def turn(self) -> np.ndarray:
        """(2, 3) the world foot-rotation correction, rotation vectors (a view of `correction`)."""
        return self.correction[1]

    def apply(self, f: np.ndarray, contacts: np.ndarray, position: np.ndarray, yaw: float, dt: float,
              speed_limit: float, may_step: bool = True) -> np.ndarray:
        """f (D,) in the character's frame at `position` / `yaw`; contacts (4,) in [0, 1] heel, toe
        per foot; speed_limit (m/s) no released foot exceeds while it takes up its correction;
        may_step: a foot out of reach may let go (False: pose control, the pelvis gives way).
        Returns f with the feet pinned and the pelvis shifted (its other entries as they are)."""
        dt = max(dt, 0.0)
        self.low = np.where(contacts < LIFT_BELOW, self.low + dt, 0.0)
        self.air = np.where(self.touching, 0.0, self.air + dt)
        self.touching = np.where(self.touching, self.low < LIFT_S, (contacts >= PLANT_AT) & (self.air >= LIFT_S))
        stepped = ~self.correction.any(axis=(0, 2))  # back on the blend: its correction all taken up
        self.stepping &= (self.touching[0::2] | self.touching[1::2]) & ~stepped
        self.planted = self.touching & ~self.stepping[_FOOT]
        heading = yaw_matrix(yaw)
        ankles, rotations = self.features.feet(f[None])
        ankle = ankles[0] @ heading.T + position  # the blend's feet in the world
        rotation = heading @ rotations[0]
        travel = _norm(ankle - self.last_ankle) if self.last_ankle is not None else np.zeros(2)
        self.last_ankle = ankle
        headroom = np.maximum(speed_limit * dt - travel, 0.0)  # what the limit leaves beside the blend
        step = np.minimum(TRAVEL_SHARE * travel + DRIFT_M_S * dt, headroom)  # (2,) per foot
        self.correction *= _toward_zero(_norm(self.correction), step / self.levers)[..., None]
        shift, turn = self.correction
        out_ankle = ankle + shift
        self.pins[~self.planted] = np.nan
        out_ankle, out_rotation = self._pinned(out_ankle, rotation, turn)
        new = self.planted & np.isnan(self.pins[:, 0])  # pinned where the output has them now
        if new.any():
            toe = out_ankle + (out_rotation @ self.toe[:, :, None])[..., 0]
            self.pins[new] = np.concatenate([out_ankle, toe], axis=1).reshape(4, 3)[new]
        hips = self.features.hip_positions(f[None])[0] @ heading.T + position
        if may_step:
            out_ankle, out_rotation = self._let_go(hips, ankle, rotation, out_ankle, out_rotation)
        pinned = self.pinned
        relaxed = self.pelvis * _toward_zero(_norm(self.pelvis), PELVIS_EASE * speed_limit * dt)  # eases back, then what is needed
        targets = np.where(pinned[:, None], out_ankle, ankle)
        self.pelvis = pelvis = relaxed + reach_shift((hips + relaxed)[None], targets[None], self.reach)[0]
        free = ~pinned  # a gliding foot stays within reach and above the floor: its correction gives way
        if free.any():
            within = _within(out_ankle, hips + pelvis, self.reach - REACH_MARGIN_M)
            out_ankle = np.where(free[:, None], within, out_ankle)
            out_ankle[:, 1] += np.where(free, self._above_floor(ankle, rotation, out_ankle, out_rotation), 0.0)
        self.correction[0] = out_ankle - ankle
        self.correction[1] = [_rotvec(_product(out, list(zip(*blend))))  # out · blendᵀ
                              for out, blend in zip(out_rotation.tolist(), rotation.tolist())]
        if np.abs(self.correction).max() < 1e-12 and not pelvis.any():
            return f  # the feet are where the blend has them: f as it is, to the last bit
        local_ankle = (out_ankle - position) @ heading
        local_rotation = heading.T @ out_rotation
        f = self.features.with_feet(f[None], local_ankle[None], local_rotation[None])[0]
        f[0:3] += pelvis @ heading
        return f

    def _above_floor(self, ankle, rotation, out_ankle, out_rotation) -> np.ndarray:
        """(2,) how far to raise each foot so that its heel and toe are no lower than the floor,
        or than the blend has them where the blend goes lower."""
        floor = self.features.floor.reshape(2, 2)
        toe = np.add.reduce(out_rotation[:, 1] * self.toe, axis=-1)  # the toes' heights above the ankles
        blend_toe = np.add.reduce(rotation[:, 1] * self.toe, axis=-1)
        heel_lift = np.minimum(floor[:, 0], ankle[:, 1]) - out_ankle[:, 1]
        toe_lift = np.minimum(floor[:, 1], ankle[:, 1] + blend_toe) - (out_ankle[:, 1] + toe)
        return np.maximum(0.0, np.maximum(heel_lift, toe_lift))

    @property
    def pinned(self) -> np.ndarray:
        """(2,) which feet have a heel or toe pinned."""
        on = ~np.isnan(self.pins[:, 0])
        return on[0::2] | on[1::2]

    def _let_go(self, hips, ankle, rotation, out_ankle, out_rotation):
        """Release the pins of a foot the leg could reach only by stretching more than
        MAX_STRETCH_M (the body has moved on: the foot must step); it stays free until the examples
        lift it. Returns the feet with the released ones back on the blend (plus their correction)."""
        over = self.pinned & (_norm(out_ankle - hips) - self.reach > MAX_STRETCH_M)
        self.stepping |= over
        if over.any():
            self.pins[over[_FOOT]] = np.nan
            out_ankle[over] = (ankle + self.shift)[over]
            out_rotation[over] = (matrix_of_rotvec(self.turn[over]) @ rotation[over])
        self.planted &= ~self.stepping[_FOOT]
        return out_ankle, out_rotation

    def _pinned(self, ankle: np.ndarray, rotation: np.ndarray, turn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The feet (2, 3), (2, 3, 3) turned by their correction (rotation vectors (2, 3)), then
        moved onto their pins: the heel onto its pin; with the toe pinned too, turned about the heel
        onto the toe's (the least rotation); with the toe alone, carried onto it. Per foot in plain
        floats: 3-vectors, where numpy's per-call cost dominates."""
        pins, ankles = self.pins.tolist(), ankle.tolist()
        rotations = [_turned(v, r) for v, r in zip(turn.tolist(), rotation.tolist())]
        for k, (heel, toe, offset) in enumerate(zip(pins[0::2], pins[1::2], self.toe_rows)):
            heel_on, toe_on = not math.isnan(heel[0]), not math.isnan(toe[0])
            if heel_on:
                ankles[k] = heel
            if toe_on:
                reached = [_dot(row, offset) for row in rotations[k]]  # the toe from the ankle
                if heel_on:
                    aim = _least_turn(reached, _sum3(toe, heel, -1.0))
                    if aim is not None:
                        rotations[k] = _product(aim, rotations[k])
                else:
                    ankles[k] = _sum3(toe, reached, -1.0)
        return np.array(ankles), np.array(rotations)
