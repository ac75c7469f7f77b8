"""Actions in place (strikes, kicks, gestures, bows): the moving effector, its repetitions, its extreme.

Each end effector (both hands, both ankles, the head) is followed in a plane that turning about the
vertical does not change: its horizontal distance from the pelvis's vertical axis and its height.
Its *excursion* at a frame is its distance in that plane from where it was at rest, the take's first
`REST_S` (mocap takes start in the actor's ready stance). The moving effector is the one that goes
farthest; both hands when the other hand goes nearly as far in step with it (a two-handed raise, a
sword).

A *repetition* is a run of frames where the effector is at least `CORE_SHARE` of its farthest away,
joined with the next one unless the body came back to its ready pose in between (every effector
within `READY_M` of rest): the two halves of a sweep are one action, two jabs are two.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gait import odd_frames
from .tracks import Tracks, smooth

EFFECTORS = ("hand_l", "hand_r", "ankle_l", "ankle_r", "head")
NAMES = {"hand_l": "left hand", "hand_r": "right hand", "ankle_l": "left foot", "ankle_r": "right foot",
         "head": "head", "pelvis": "pelvis"}
AIRBORNE_S = 0.1
"""Both feet off the ground together for this long: a jump's flight ..."""
TOGETHER_S = 0.1
"""... and, in a take that travels, when they left the ground within this of each other (a
two-footed take-off; a run's flight follows a one-footed push-off, the other foot off the ground for
0.3 s already in every Bandai run and dash). In place, a leap from one foot counts (CMU 131_03's hop)."""
STAND_M = 0.02
"""A jump's pelvis this close to its height at rest stands (before the take-off's crouch, after the
landing's)."""
BOUNCE_S = 0.25
UPPER = ("hand_l", "hand_r", "head")
"""The body is in its ready pose when these are at rest (a guard, a sword stance): the feet may shuffle."""
REST_S = 0.2
CORE_SHARE = 0.5
READY_M = 0.12
"""An effector this close to where it rests is back at rest (a boxer's guard bounces by ±5 cm) ..."""
READY_S = 0.2
"""... when it stays so for this long (a hand sweeping past its rest is not back)."""
STILL = 0.05
"""m/s mean joint speed: the body stands still."""
SETTLED = 0.18
"""m/s mean joint speed, held for `SETTLE_S`: the body has settled after the action."""
SETTLE_S = 0.15
PAIR_SHARE = 0.7
"""The other hand moves with the effector when it goes at least this share as far ..."""
PAIR_CORRELATION = 0.9
"""... and its excursion follows the effector's (correlation over the take)."""
HELD_APART_M = 0.3
"""Two hands that stay closer than this through the action hold one thing (a sword): a swing."""


def plane(tracks: Tracks, role: str) -> np.ndarray:
    """(F, 2) the joint's horizontal distance from the pelvis's vertical axis, and its height (m)."""
    p, pelvis = tracks.joint(role), tracks.joint("pelvis")
    return np.stack([np.linalg.norm((p - pelvis)[:, [0, 2]], axis=1), p[:, 1]], axis=1)


def excursions(tracks: Tracks) -> dict[str, np.ndarray]:
    """Effector -> (F,) distance (m) in the `plane` from its rest at the take's start."""
    rest = max(1, int(round(REST_S / tracks.frame_time)))
    out = {}
    for role in EFFECTORS:
        q = plane(tracks, role)
        out[role] = np.linalg.norm(q - np.median(q[:rest], axis=0), axis=1)
    return out


def runs(mask: np.ndarray, shortest: int = 1) -> list[tuple[int, int]]:
    """[start, stop) of every run of True in `mask` (F,) at least `shortest` frames long."""
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(int), 0]))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2]) if b - a >= shortest]


def held(mask: np.ndarray, frames: int) -> np.ndarray:
    """`mask` (F,) with the runs of True shorter than `frames` cleared."""
    out = np.zeros_like(mask, dtype=bool)
    for a, b in runs(mask, frames):
        out[a:b] = True
    return out


@dataclass(frozen=True)
class Effector:
    """The moving effector: `roles` (one, or both hands), its excursion (F,), `paired` when both hands
    move together, `held` when they also stay together (one thing held in both hands)."""

    roles: tuple[str, ...]
    excursion: np.ndarray
    paired: bool
    held: bool

    @property
    def name(self) -> str:
        return "both hands" if self.paired else NAMES[self.roles[0]]

    def track(self, tracks: Tracks) -> np.ndarray:
        """(F, 3) its position (the hands' midpoint when paired)."""
        return np.mean([tracks.joint(r) for r in self.roles], axis=0)


def moving_effector(tracks: Tracks, reach: dict[str, np.ndarray]) -> Effector:
    """The effector that goes farthest from rest (98th percentile of its excursion), with its partner."""
    far = {role: float(np.percentile(x, 98)) for role, x in reach.items()}
    main = max(far, key=far.get)
    if main.startswith("hand_"):
        other = "hand_r" if main == "hand_l" else "hand_l"
        correlation = np.corrcoef(reach[main], reach[other])[0, 1] if reach[other].std() > 0 else 0.0
        if far[other] >= PAIR_SHARE * far[main] and correlation >= PAIR_CORRELATION:
            moving = reach[main] >= CORE_SHARE * reach[main].max()
            apart = np.linalg.norm(tracks.joint("hand_l") - tracks.joint("hand_r"), axis=1)[moving]
            return Effector(("hand_l", "hand_r"), (reach[main] + reach[other]) / 2, True,
                            bool(apart.size) and float(apart.max()) < HELD_APART_M)
    return Effector((main,), reach[main], False, False)


def flights(tracks: Tracks, two_footed: bool = False) -> list[tuple[int, int]]:
    """[start, stop) of every run of frames with both feet off the ground at least `AIRBORNE_S` long
    (`two_footed`: after both left it within `TOGETHER_S`); flights less than `BOUNCE_S` apart are one
    (a stumble on landing)."""
    ground = {side: tracks.on_ground(side) for side in "lr"}
    airborne = ~ground["l"] & ~ground["r"]
    merged: list[tuple[int, int]] = []
    for a, b in runs(airborne, odd_frames(tracks, AIRBORNE_S)):
        left = [np.flatnonzero(ground[side][:a]) for side in "lr"]
        if two_footed and any(on.size == 0 or a - 1 - on[-1] > TOGETHER_S / tracks.frame_time for on in left):
            continue
        if merged and a - merged[-1][1] < BOUNCE_S / tracks.frame_time:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return merged


def jumping_pelvis(tracks: Tracks) -> Effector:
    """A jump's effector: the pelvis, its excursion the height it rises or sinks from rest."""
    rest = max(1, int(round(REST_S / tracks.frame_time)))
    height = tracks.joint("pelvis")[:, 1]
    return Effector(("pelvis",), np.abs(height - np.median(height[:rest])), False, False)


@dataclass(frozen=True)
class Repetition:
    """One action in the take: the effector is far out in [core_start, core_stop); the example is
    trimmed to [start, stop)."""

    start: int
    stop: int
    core_start: int
    core_stop: int
    start_reason: str
    stop_reason: str


def _cores(tracks: Tracks, excursion: np.ndarray, home: np.ndarray) -> list[tuple[int, int]]:
    """Runs of the excursion above `CORE_SHARE` of its peak, merged unless the whole body was back
    in its ready pose (`home`) between them."""
    x = smooth(excursion, odd_frames(tracks, 0.1))
    merged: list[tuple[int, int]] = []
    for a, b in runs(x >= CORE_SHARE * x.max()):
        if merged and not home[merged[-1][1]:a].any():
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return merged


def jumps(tracks: Tracks, airborne: list[tuple[int, int]]) -> list[Repetition]:
    """One repetition per flight, from where the pelvis starts to sink into the take-off's crouch to
    where it has risen out of the landing's: its last frame at its standing height (within `STAND_M`
    of rest) or at the top before the crouch (where, smoothed over 0.1 s, it turns from rising to
    sinking), to the first such frame after the landing's bottom. The arms swing on between hops and
    the body never stands still, so the trims of actions in place would run from one flight to the
    next, turn-arounds included."""
    dip = jumping_pelvis(tracks).excursion
    rise = smooth(tracks.velocity(tracks.joint("pelvis")[:, 1]), odd_frames(tracks, 0.1))
    found: list[Repetition] = []
    for i, (a, b) in enumerate(airborne):
        low = found[-1].stop if found else 0
        high = airborne[i + 1][0] if i + 1 < len(airborne) else tracks.frames
        start = a
        while start > low and rise[start - 1] > 0:  # back through the push up to the crouch's bottom
            start -= 1
        while start > low and dip[start] >= STAND_M and rise[start - 1] < 0:  # and up to standing, or the top
            start -= 1
        stop = b
        while stop < high - 1 and rise[stop] < 0:  # on through the landing's sink to its bottom
            stop += 1
        while stop < high - 1 and dip[stop] >= STAND_M and rise[stop] > 0:  # and up to standing, or the top
            stop += 1
        stop += 1
        found.append(Repetition(
            start, stop, a, b,
            "from where the pelvis starts to sink into the take-off's crouch" if start > low else
            "from the previous jump's end" if low else "from the take's start",
            "to where the pelvis has risen out of the landing" if stop < high else
            "to the take's end" if high == tracks.frames else "to where the next jump begins"))
    return found


def repetitions(tracks: Tracks, reach: dict[str, np.ndarray], effector: Effector) -> list[Repetition]:
    """The repetitions of the effector's action, each trimmed (see `_start`, `_stop`)."""
    hold = odd_frames(tracks, READY_S)
    home = held(np.max(list(reach.values()), axis=0) < READY_M, hold)
    ready = held(np.max([reach[r] for r in UPPER], axis=0) < READY_M, hold)
    back = held(np.max([effector.excursion, reach["ankle_l"], reach["ankle_r"]], axis=0) < READY_M, hold)
    speed = smooth(tracks.body_speed, odd_frames(tracks, 0.1))
    settled = held(speed < SETTLED, odd_frames(tracks, SETTLE_S))
    cores = _cores(tracks, effector.excursion, home)
    found: list[Repetition] = []
    for i, (a, b) in enumerate(cores):
        low = found[-1].stop if found else 0
        high = cores[i + 1][0] if i + 1 < len(cores) else tracks.frames
        start, why_start = _start(ready, speed, low, a)
        stop, why_stop = _stop(back, ready, speed, settled, b, high)
        found.append(Repetition(start, max(stop, b), a, b, why_start, why_stop))
    return found


def _start(ready: np.ndarray, speed: np.ndarray, low: int, core: int) -> tuple[int, str]:
    """From the ready pose before the core: its last still frame, else the middle of the ready run."""
    before = [(a, b) for a, b in runs(ready[:core]) if b > low]
    if not before:
        return low, "no ready pose before it: from the previous action's end" if low else "from the take's start"
    a, b = before[-1]
    still = np.flatnonzero(speed[max(a, low):b] < STILL)
    if still.size:
        return max(a, low) + int(still[-1]), "from the last still frame of the ready pose before it"
    return max(low, (a + b) // 2), "from the middle of the ready pose before it (the body never stands still there)"


def _stop(back: np.ndarray, ready: np.ndarray, speed: np.ndarray, settled: np.ndarray, core: int,
          high: int) -> tuple[int, str]:
    """Once the effector and the feet are back: at the first still frame, else the first settled
    frame; else at the middle of the ready pose after it; else where the next action begins."""
    for a, b in runs(back[core:high]):
        a, b = a + core, b + core
        still = np.flatnonzero(speed[a:b] < STILL)
        if still.size:
            return a + int(still[0]) + 1, "to the first still frame after the effector is back"
        calm = np.flatnonzero(settled[a:b])
        if calm.size:
            return a + int(calm[0]) + 1, "to where the body has settled after the effector is back"
    after = runs(ready[core:high])
    if after:
        a, b = after[0][0] + core, after[0][1] + core
        return (a + b + 1) // 2, "to the middle of the ready pose after it (the body never stands still there)"
    return high, "to the take's end" if high == len(back) else "to where the next action begins"
