"""Proposed marks: the examples in one motion, with their key pose, base foot, orientation and time of
no return (METHOD §1, §3, §6), each with a confidence in [0, 1] and its reason in words.

The criteria, and why:

- **Locomotion or action in place.** A take with a jump's flight (below) is a jump, however far it
  travels (Xia's forward jump travels in 89% of its frames). Else it is locomotion when the pelvis
  travels faster than `TRAVEL_SPEED` in at least three quarters of its frames: every Bandai gait (walks, runs, dashes,
  walking backward, turning) travels at 0.5 m/s or more at its 25th percentile, every strike,
  gesture and bow at 0.15 m/s or less.
- **Locomotion** (`gait`). The examples are gait cycles from one mid-stance of the base foot to the
  next (the other ankle passing the planted one along the travel; a pass within a frame of either end
  of the take counts, so a take that starts or ends on a mid-stance keeps that whole cycle), so every
  example begins and ends in the same phase, planted, and the examples of one model line up in
  normalised time. The base
  foot is the left one for every cycle, for the same reason (a cycle from right mid-stance would be
  half a cycle out of phase). Key pose: the stride peak with the base foot leading (the feet
  farthest apart, its heel strike), the sharpest extreme of a stride. Orientation: the facing
  (hips and shoulders) averaged over the whole cycle, where the stride's swing of the hips cancels;
  walking backward then faces away from the travel, as the body does. A take whose facing turns by
  `TURN_DEG` or more is a turn: its example is the run of consecutive cycles that turns the most,
  one cycle per `TURN_DEG` of the take's turn, oriented by the facing at its first frame (where the
  turn starts from). A take too short to hold a whole cycle is one example from end to end.
- **Action in place** (`excursions`). The moving effector is the hand, foot or head that goes
  farthest from where it rests; its repetitions are the runs of frames where it is far out,
  separated by returns of the whole body to its ready pose. Each example runs from the ready pose
  before the action (its last still frame, or the middle of a restless guard, which the body never
  leaves still) to the moment the effector and the feet are back and the body stands still or has
  settled (or the middle of the restless guard after it); frames at rest between repetitions are
  left out. The key pose is the effector's extreme, by the kind of action (`key_poses.KINDS`): a
  strike's farthest reach of the hand from the chest, a kick's highest point of the foot, a raised
  hand's (the arm pointing up, `key_poses.RAISE_DEG`) first full reach to the top (a wave tops out
  again and again; its first top is the pose the gesture is recognised by), a bow's lowest head, and a two-handed swing's fastest frame (the
  cut, where the blade passes through its target, not the wind-up above the head). Orientation:
  the direction of the strike where it has one (hand from shoulder at the key, foot from hip and
  hands from shoulders around it, head from pelvis in a bow), because the hips of a fighter point
  far from where the fist goes (the jabs' hips yaw -71...-79° while the fist goes to 0°); else the
  facing at the first frame. Base foot: the foot planted at the key pose; where both are, the one
  that moves less through the example; where neither moves, the left (the convention).
- **Jumps**. A take where both feet stay off the ground for `AIRBORNE_S` is a jump; one that
  travels, only when they left it within `TOGETHER_S` of each other (a run's flights follow a
  one-footed push-off; in place, CMU 131_03's hop leaps from one foot to the other): each flight is a
  repetition, trimmed from where the pelvis starts to sink into the take-off's crouch to where it has
  risen out of the landing's (`excursions.jumps`; the arms swing on between hops, so the body never
  settles), its key the pelvis's highest point, its time of no return the take-off (once in the air
  the jump cannot be taken back), its base foot the left (both feet take off and land together), its
  orientation the facing at the first frame. A foot is on the ground within `GROUND_BAND_M` of where
  it stands (`tracks.STANDS_SPEED`), not of its lowest: CMU 01_01's landings press the ankles 3 cm
  lower, and the standing between hops read as 13 flights for its 10 hops.
- **Time of no return**, per action model: where the effector heads back, the first frame after
  the key at which its excursion has fallen `HEADS_BACK` below its value at the key (a wave's hand
  comes down only at the end: its no return is late), in the model's normalised time (METHOD §6's
  piecewise warp with the mean key time), averaged over the examples; for locomotion, just after
  the key (`GAIT_NO_RETURN` later): once the base foot strikes, the stride is committed.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from studio.motion.motion import Motion

from . import gait
from .character import Character
from .excursions import Effector, Repetition, excursions, flights, jumping_pelvis, jumps, moving_effector, repetitions
from .key_poses import KINDS, direction, key_pose, kind_of
from .tracks import Tracks, mean_yaw

TRAVEL_SPEED = 0.3
"""m/s: the pelvis's horizontal speed in three quarters of a locomotion take's frames."""
TURN_DEG = 45.0
SPIN_DEG_PER_M = 90.0
"""A cycle that turns the body more than this per metre of the pelvis's path turns on the spot (turns
round), not along a walking turn (Bandai's walking turns: at most 65° per metre)."""
MOVES_M = 0.1
"""An effector that never goes farther than this from rest: nothing to propose."""
MOVED_BODY_M, MOVED_BODY_DEG = 0.15, 15.0
"""An example that ends this far from where it began, or turned this much, moves the body."""
HEADS_BACK = 0.1
GAIT_NO_RETURN = 0.05
STILL_FOOT_M = 0.05
LESS_SHARE = 0.85
"""A foot that moves at most this share of the other's distance through an example is the support."""
AROUND_KEY_S = 0.2


@dataclass(frozen=True)
class Proposed:
    """A proposed value with its confidence in [0, 1] and the reason, in words."""

    value: Any
    confidence: float
    reason: str


@dataclass(frozen=True)
class ExampleProposal:
    """One proposed example: trim [start, stop), key frame, base foot ("left"/"right"), orientation
    (degrees, 0 = +Z, toward +X positive), and the frame after which the action cannot be stopped."""

    trim: Proposed
    key_frame: Proposed
    base_foot: Proposed
    orientation: Proposed
    no_return_frame: Proposed
    moves_body: bool

    MARKS = ("trim", "key_frame", "base_foot", "orientation")
    """The marks Accept sets (the no return is the model's)."""

    @property
    def weakest(self) -> tuple[str, Proposed]:
        """The mark (name, proposal) the proposer is least sure of: the example's confidence."""
        return min(((name, getattr(self, name)) for name in self.MARKS), key=lambda pair: pair[1].confidence)


@dataclass(frozen=True)
class MotionProposal:
    """What the proposer found in one motion: its kind (`KINDS`, "gait", or "still"), the moving
    effector, and the examples in order."""

    kind: Proposed
    effector: str
    examples: tuple[ExampleProposal, ...]
    frames: int
    frame_time: float

    @property
    def moves_body(self) -> bool:
        return sum(e.moves_body for e in self.examples) * 2 > len(self.examples)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON types; orientation rounded to 0.1°, confidences to 0.01."""
        def mark(p: Proposed) -> dict[str, Any]:
            value = list(p.value) if isinstance(p.value, tuple) else p.value
            value = round(value, 1) if isinstance(value, float) else value
            return {"value": value, "confidence": round(p.confidence, 2), "reason": p.reason}

        examples = [{f.name: (mark(v) if isinstance(v := getattr(e, f.name), Proposed) else v) for f in fields(e)}
                    for e in self.examples]
        return {"kind": mark(self.kind), "effector": self.effector, "frames": self.frames,
                "frame_time": self.frame_time, "moves_body": self.moves_body, "examples": examples}


def propose(character: Character, motion: Motion) -> MotionProposal:
    """The proposed examples and marks of one motion (see the module docstring)."""
    tracks = Tracks.of(character, motion)
    if tracks.frames < 3:
        return _nothing(tracks, "the motion has fewer than 3 frames")
    share = float(np.mean(tracks.pelvis_speed >= TRAVEL_SPEED))
    airborne = flights(tracks, two_footed=share >= 0.75)
    if share >= 0.75 and not airborne:
        why = f"locomotion: the pelvis travels faster than {TRAVEL_SPEED:g} m/s in {100 * share:.0f}% of the frames"
        return MotionProposal(Proposed("gait", min(1.0, share), why), "feet", _gait_examples(tracks),
                              tracks.frames, tracks.frame_time)
    reach = excursions(tracks)
    effector = jumping_pelvis(tracks) if airborne else moving_effector(tracks, reach)
    far = float(effector.excursion.max())
    if far < MOVES_M:
        return _nothing(tracks, f"nothing moves: no hand, foot or head goes {100 * MOVES_M:g} cm from where it rests")
    kind = "jump" if airborne else kind_of(tracks, effector)
    moved = (f"both feet leave the ground together {len(airborne)} time(s)" if airborne else
             f"the {effector.name} goes farthest from rest ({100 * far:.0f} cm)")
    why = f"{KINDS[kind]}: {moved}; the pelvis travels in only {100 * share:.0f}% of the frames"
    found = jumps(tracks, airborne) if airborne else repetitions(tracks, reach, effector)
    examples = tuple(_in_place(tracks, effector, kind, rep, airborne) for rep in found)
    return MotionProposal(Proposed(kind, 0.8, why), effector.name, examples, tracks.frames, tracks.frame_time)


def _nothing(tracks: Tracks, why: str) -> MotionProposal:
    return MotionProposal(Proposed("still", 1.0, why), "", (), tracks.frames, tracks.frame_time)


def _moves_body(tracks: Tracks, start: int, stop: int) -> bool:
    pelvis = tracks.joint("pelvis")[[start, stop - 1]][:, [0, 2]]
    turn = np.degrees(abs(np.unwrap(tracks.facing[[start, stop - 1]])[1] - tracks.facing[start]))
    return bool(np.linalg.norm(pelvis[1] - pelvis[0]) >= MOVED_BODY_M or turn >= MOVED_BODY_DEG)


# --- locomotion -------------------------------------------------------------------------------


def _gait_examples(tracks: Tracks) -> tuple[ExampleProposal, ...]:
    cycles = gait.cycles(tracks, "l")
    if not cycles:
        key = gait.stride_peak(gait.lead(tracks), 0, tracks.frames) or tracks.frames // 2
        whole = gait.Cycle(0, tracks.frames, key, 0.0)
        return (_gait_example(tracks, whole, 0.4, "the take holds no whole cycle from one left mid-stance to "
                                                "the next: the whole take", turn=False),)
    spins = [abs(np.degrees(c.turn)) > SPIN_DEG_PER_M * gait.path_length(tracks, c.start, c.stop) for c in cycles]
    turn = float(np.degrees(sum(c.turn for c, spin in zip(cycles, spins) if not spin)))
    if abs(turn) >= TURN_DEG:
        return (_turn_example(tracks, cycles, spins, turn),)
    lengths = np.array([c.stop - c.start for c in cycles])
    typical = float(np.median(lengths))
    return tuple(_gait_example(tracks, c, float(np.clip(1 - abs(c.stop - c.start - typical) / typical, 0.2, 1)),
                               f"cycle {i + 1} of {len(cycles)}: left mid-stance to left mid-stance "
                               f"({c.stop - c.start} frames; the take's cycles take {typical:.0f})", turn=False)
                 for i, c in enumerate(cycles))


def _turn_example(tracks: Tracks, cycles: list[gait.Cycle], spins: list[bool], turn: float) -> ExampleProposal:
    """The consecutive cycles that turn most the way the take turns, one per `TURN_DEG` of its turn,
    none of them a turn on the spot."""
    n = max(1, min(len(cycles), int(round(abs(turn) / TURN_DEG))))
    windows = [i for i in range(len(cycles) - n + 1) if not any(spins[i:i + n])] or [0]
    best = max(windows, key=lambda i: np.sign(turn) * sum(c.turn for c in cycles[i:i + n]))
    chosen = cycles[best:best + n]
    held = float(np.degrees(sum(c.turn for c in chosen)))
    span = gait.Cycle(chosen[0].start, chosen[-1].stop, chosen[0].key, float(np.radians(held)))
    skipped = f"; {sum(spins)} cycle(s) turning on the spot left out" if any(spins) else ""
    return _gait_example(tracks, span, float(np.clip(held / turn, 0.2, 1.0)),
                         f"a walking turn of {turn:.0f}° over the take: the {n} consecutive cycle(s) that turn most "
                         f"({held:.0f}°), left mid-stance to left mid-stance{skipped}", turn=True)


def _gait_example(tracks: Tracks, cycle: gait.Cycle, confidence: float, why: str, turn: bool) -> ExampleProposal:
    start, stop, key = cycle.start, cycle.stop, cycle.key
    if turn:
        yaw = float(tracks.facing[start])
        orientation = Proposed(float(np.degrees(yaw)), 0.8, "a turn: the facing (hips and shoulders) at the first "
                               "frame, where the turn starts from")
    else:
        yaw = mean_yaw(tracks.facing[start:stop])
        travel = gait.travel_yaw(tracks, start, stop)
        backward = abs(np.degrees(np.angle(np.exp(1j * (travel - yaw))))) > 90
        orientation = Proposed(float(np.degrees(yaw)), 0.9, "the facing (hips and shoulders) averaged over the "
                               f"cycle; the pelvis travels {'backward' if backward else 'along'} it")
    frames = max(stop - 1 - key, 0)
    no_return = key + int(round(GAIT_NO_RETURN * (stop - 1 - start))) if frames else key
    return ExampleProposal(
        trim=Proposed((start, stop), confidence, why),
        key_frame=Proposed(key, 0.9, "the stride peak with the left foot leading (the feet farthest apart "
                                     "along the travel)"),
        base_foot=Proposed("left", 0.9, "gait examples run from left mid-stance to left mid-stance, so their "
                                        "phases match: the left foot is planted at both ends"),
        orientation=orientation,
        no_return_frame=Proposed(min(no_return, stop - 1), 0.6, "just after the key pose: once the base foot "
                                                                "strikes, the stride is committed"),
        moves_body=True,
    )


# --- actions in place -------------------------------------------------------------------------


def _in_place(tracks: Tracks, effector: Effector, kind: str, rep: Repetition,
              airborne: list[tuple[int, int]]) -> ExampleProposal:
    key, key_confidence, key_why = key_pose(tracks, effector, kind, rep)
    yaw, yaw_confidence, yaw_why = direction(tracks, effector, kind, rep, key)
    length = rep.stop - rep.start
    trim_why = f"{rep.start_reason}, {rep.stop_reason}"
    return ExampleProposal(
        trim=Proposed((rep.start, rep.stop), 0.8 if length > 2 * (rep.core_stop - rep.core_start) else 0.6, trim_why),
        key_frame=Proposed(key, key_confidence, key_why),
        base_foot=(Proposed("left", 0.5, "both feet leave the ground and land together: the left, by convention")
                   if kind == "jump" else _base_foot(tracks, rep, key)),
        orientation=Proposed(float(np.degrees(yaw)), yaw_confidence, yaw_why),
        no_return_frame=_take_off(rep, airborne, key) if kind == "jump" else _heads_back(effector, rep, key),
        moves_body=_moves_body(tracks, rep.start, rep.stop),
    )


def _base_foot(tracks: Tracks, rep: Repetition, key: int) -> Proposed:
    """The support: the only foot on the ground at the key; else the one that moves clearly less
    through the example (`LESS_SHARE`); else the one planted longer around the key."""
    names = {"l": "left", "r": "right"}
    ground = {side: bool(tracks.on_ground(side)[key]) for side in "lr"}
    if ground["l"] != ground["r"]:
        side = "l" if ground["l"] else "r"
        return Proposed(names[side], 0.95, f"the only foot on the ground at the key pose (the "
                                           f"{names['r' if side == 'l' else 'l']} one is lifted)")
    travel = {side: tracks.foot_travel(side, rep.start, rep.stop) for side in "lr"}
    if max(travel.values()) < STILL_FOOT_M:
        return Proposed("left", 0.5, f"neither foot moves {100 * STILL_FOOT_M:g} cm: the left, by convention")
    side = min(travel, key=travel.get)
    other = "r" if side == "l" else "l"
    moved = f"the {names[side]} moves {100 * travel[side]:.0f} cm through the example, the {names[other]} " \
            f"{100 * travel[other]:.0f} cm"
    if travel[side] <= LESS_SHARE * travel[other]:
        return Proposed(names[side], float(np.clip(1.5 - travel[side] / travel[other], 0.5, 0.95)),
                        f"both feet on the ground at the key pose; {moved}")
    half = max(1, int(round(AROUND_KEY_S / tracks.frame_time)))
    window = slice(max(rep.start, key - half), min(rep.stop, key + half + 1))
    share = {s: float(tracks.planted(s)[window].mean()) for s in "lr"}
    side = max(share, key=share.get)
    return Proposed(names[side], 0.5, f"{moved}, about as much; the {names[side]} is planted longer within "
                                      f"±{AROUND_KEY_S:g} s of the key ({100 * share[side]:.0f}% of the frames)")


def _heads_back(effector: Effector, rep: Repetition, key: int) -> Proposed:
    x = effector.excursion
    after = np.flatnonzero(x[key:rep.stop] <= (1 - HEADS_BACK) * x[key])
    frame = key + int(after[0]) if after.size else rep.stop - 1
    return Proposed(frame, 0.7, f"the {effector.name} heads back: {100 * HEADS_BACK:g}% closer to rest than at "
                                f"the key pose, frame {frame}")


def _take_off(rep: Repetition, airborne: list[tuple[int, int]], key: int) -> Proposed:
    frame = next((a for a, b in airborne if rep.start <= a <= key < b), key)
    return Proposed(frame, 0.8, f"the take-off: once both feet leave the ground (frame {frame}) the jump goes on "
                                "by itself")


def model_no_return(examples: Sequence[ExampleProposal]) -> Proposed:
    """The time of no return of an action model built from `examples` (trim, key and no-return frames
    of each), in the model's normalised time (the piecewise warp of METHOD §6 with the mean key time)."""
    starts, stops, keys, frames = (np.array(v, dtype=float) for v in zip(
        *[(e.trim.value[0], e.trim.value[1] - 1, e.key_frame.value, e.no_return_frame.value) for e in examples]))
    t_key = float(np.mean((keys - starts) / np.maximum(stops - starts, 1)))
    before = t_key * (frames - starts) / np.maximum(keys - starts, 1)
    after = t_key + (1 - t_key) * (frames - keys) / np.maximum(stops - keys, 1)
    times = np.clip(np.where(frames <= keys, before, after), 0.0, 1.0)
    value = round(float(times.mean()), 2)
    spread = float(times.max() - times.min())
    return Proposed(value, float(np.clip(1 - 2 * spread, 0.2, 1.0)),
                    f"{examples[0].no_return_frame.reason.split(':')[0]}: at normalised time {value:.2f} "
                    f"(the examples' {times.min():.2f}-{times.max():.2f}; key at {t_key:.2f})")
