"""The primary key pose and the direction of one action in place, by the kind of action.

Each rule returns (frame or angle, confidence in [0, 1], reason in words); the criteria and why are
in `proposals`' docstring.
"""
from __future__ import annotations

import numpy as np

from .excursions import Effector, Repetition
from .tracks import Tracks, angle_between, mean_yaw, yaw_of

KINDS = {
    "reach": "a hand strike (the hand reaches out)",
    "raise": "a raised hand (the arm points up, the hand above the head)",
    "kick": "a kick (a foot leaves the ground)",
    "swing": "a two-handed swing (both hands hold one thing)",
    "bend": "a bend (the head goes down)",
    "jump": "a jump (both feet leave the ground together)",
}
TOLERANCE_S = 0.1
"""A key within this of the best frame is as good (the benchmark's ±3 frames at 30 fps)."""
PLATEAU_M = 0.01
"""Frames whose effector is within this of the extreme are all candidates for the key."""
TOP_BAND_M = 0.03
"""A raised hand that comes back within this of its highest several times (a wave) ..."""
FIRST_REACH_S = 0.7
"""... takes its key at the highest of its tops in this long after the first of them."""
RAISE_DEG = 35.0
"""A hand above the head is raised when its arm points up at least this much (shoulder to hand above
the horizontal): Bandai's raises and waves at 46-71°, Xia's high left punch at 21°."""
DIRECTION_S = 0.07
"""A strike's direction is averaged over the key ± this."""


def kind_of(tracks: Tracks, effector: Effector) -> str:
    """One of `KINDS` for the effector of an action in place."""
    role = effector.roles[0]
    if role == "head":
        return "bend"
    if role.startswith("ankle"):
        return "kick"
    if effector.held:
        return "swing"
    top = int(np.argmax(effector.excursion))
    arm = np.mean([tracks.joint(r)[top] - tracks.joint(r.replace("hand", "upper_arm"))[top] for r in effector.roles], axis=0)
    up = np.degrees(np.arcsin(arm[1] / max(float(np.linalg.norm(arm)), 1e-9)))
    above = effector.track(tracks)[top, 1] > tracks.joint("head")[top, 1]
    return "raise" if above and up >= RAISE_DEG else "reach"


def _frames(tracks: Tracks, seconds: float) -> int:
    return max(1, int(round(seconds / tracks.frame_time)))


def _extreme(tracks: Tracks, signal: np.ndarray, a: int, b: int, what: str) -> tuple[int, float, str]:
    """The frame of the largest `signal` in [a, b), with a confidence from how long it stays near it."""
    key = a + int(np.argmax(signal[a:b]))
    near = np.flatnonzero(signal[a:b] >= signal[key] - PLATEAU_M) + a
    run = near[(near >= key - _frames(tracks, 1.0)) & (near <= key + _frames(tracks, 1.0))]
    window = 2 * _frames(tracks, TOLERANCE_S) + 1
    span = int(run.max() - run.min() + 1)
    confidence = min(1.0, window / span)
    reason = f"{what}, frame {key}"
    if span > window:
        reason += f"; it stays within {100 * PLATEAU_M:g} cm of it over frames {run.min()}-{run.max()}"
    return key, confidence, reason


def key_pose(tracks: Tracks, effector: Effector, kind: str, rep: Repetition) -> tuple[int, float, str]:
    """The primary key pose of one repetition."""
    a, b = rep.core_start, rep.core_stop
    track = effector.track(tracks)
    if kind == "reach":
        distance = np.linalg.norm(track - tracks.chest, axis=1)
        return _extreme(tracks, distance, a, b, f"the {effector.name}'s farthest reach from the chest")
    if kind == "kick":
        return _extreme(tracks, track[:, 1], a, b, f"the {effector.name}'s highest point")
    if kind == "bend":
        return _extreme(tracks, -track[:, 1], a, b, "the head's lowest point")
    if kind == "jump":
        return _extreme(tracks, track[:, 1], a, b, "the pelvis's highest point, the top of the flight")
    if kind == "swing":
        speed = np.linalg.norm(tracks.velocity(track), axis=1)
        key = rep.start + int(np.argmax(speed[rep.start:rep.stop]))
        ratio = speed[key] / max(np.partition(speed[rep.start:rep.stop], -2)[-2], 1e-9)
        return key, min(1.0, 0.5 + ratio / 2), (f"the cut: the hands' fastest frame ({speed[key]:.1f} m/s), "
                                                 f"where the held thing sweeps through its target")
    return _first_top(tracks, track[:, 1], a, b, effector.name)


def _first_top(tracks: Tracks, height: np.ndarray, a: int, b: int, name: str) -> tuple[int, float, str]:
    """A raised hand's key: its first full reach to the top (a wave tops out again and again)."""
    inner = height[a:b]
    tops = [a + i for i in range(len(inner))
            if inner[i] >= inner.max() - TOP_BAND_M and inner[i] == inner[max(0, i - 2):i + 3].max()]
    first = [t for t in tops if t <= tops[0] + _frames(tracks, FIRST_REACH_S)]
    key = max(first, key=lambda t: height[t])
    reason = f"the {name}'s highest point, frame {key}"
    if len(tops) > 1:
        reason += (f"; it comes within {100 * TOP_BAND_M:g} cm of it {len(tops)} times (frames "
                   f"{', '.join(map(str, tops[:6]))}{'…' if len(tops) > 6 else ''}): the first full reach")
    return key, 1.0 if len(tops) == 1 else 0.6, reason


def _spread(yaws: np.ndarray) -> float:
    centre = mean_yaw(yaws)
    return max(angle_between(y, centre) for y in yaws)


def direction(tracks: Tracks, effector: Effector, kind: str, rep: Repetition, key: int) -> tuple[float, float, str]:
    """The body orientation of one repetition, radians: the strike's direction where it has one, else
    the facing (hips and shoulders) at the example's first frame."""
    half = _frames(tracks, DIRECTION_S)
    window = np.arange(max(rep.start, key - half), min(rep.stop, key + half + 1))
    if kind in ("reach", "swing"):
        tip = effector.track(tracks)
        root = np.mean([tracks.joint(r.replace("hand", "upper_arm")) for r in effector.roles], axis=0)
        what = f"the strike's direction ({effector.name} from the shoulder{'s' * effector.paired})"
    elif kind == "kick":
        tip, root = effector.track(tracks), tracks.joint(effector.roles[0].replace("ankle", "hip"))
        what = "the kick's direction (the foot from its hip)"
    elif kind == "bend":
        tip, root = tracks.joint("head"), tracks.joint("pelvis")
        what = "the bow's direction (the head from the pelvis)"
    else:
        window = np.arange(rep.start, min(rep.stop, rep.start + 2 * half + 1))
        yaws = tracks.facing[window]
        value = float(tracks.facing[rep.start])
        return value, _confidence(_spread(yaws)), (f"the facing (hips and shoulders) at the first frame, "
                                                   f"{np.degrees(value):.0f}°")
    yaws = yaw_of((tip - root)[window])
    value = mean_yaw(yaws) if kind != "reach" else float(yaw_of(tip[key] - root[key]))
    spread = _spread(yaws)
    return value, _confidence(spread), (f"{what} at the key pose, {np.degrees(value):.0f}°; it turns by "
                                        f"{np.degrees(spread):.0f}° within ±{DIRECTION_S:g} s")


def _confidence(spread: float) -> float:
    """1 for a direction steady within 5° around the key, falling to 0.2 at 30° and beyond."""
    return float(np.clip(1.0 - (np.degrees(spread) - 5.0) / 31.25, 0.2, 1.0))
