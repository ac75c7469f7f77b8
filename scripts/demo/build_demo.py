"""Regenerate projects/demo from the Bandai takes in ../shared/data: every mark by a stated rule.

    .venv/bin/python scripts/demo/build_demo.py            # copy the takes, write projects/demo/project.json
    .venv/bin/python scripts/demo/build_demo.py --table    # and print the marks as Markdown rows

The rules (why each one, in projects/demo/README.md) work on forward-kinematics joint positions in
the file's centimetres. Trims that no simple rule finds are written out below, with their reason.
"""
from __future__ import annotations

import argparse
import shutil
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.signal import find_peaks

from studio.motion import bvh
from studio.project import (ActionModelSpec, Character, MotionClip, PoseExample, PoseModelSpec, Project,
                            project_from_dict, project_to_dict, save_project)

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "bandai"
DEMO = ROOT / "projects" / "demo"
SKELETON = "motions/pose/dataset-1_bow_normal_001.bvh"
LICENCE = "CC-BY-NC-4.0_Bandai-Namco-Research-Motiondataset.txt"
STILL_FOOT = 0.8  # cm per frame (24 cm/s): an ankle slower than this is planted
SETTLED = 0.6  # cm per frame: mean joint speed of a body that has settled after a kick


def yaw(v: np.ndarray) -> float:
    """Degrees about +Y of a horizontal direction, 0 = +Z, positive toward +X."""
    return float(np.degrees(np.arctan2(v[0], v[2])))


class Take:
    """One Bandai take and the joint tracks the rules read (positions (F, 3) in cm)."""

    def __init__(self, folder: str, name: str):
        self.rel = f"{folder}/{name}.bvh"
        motion = bvh.load(DATA / self.rel)
        self.frames = motion.num_frames
        self.p = motion.global_positions()
        self.names = motion.skeleton.names
        self.bones = motion.skeleton.bone_lengths()

    def j(self, name: str) -> np.ndarray:
        return self.p[:, self.names.index(name)]

    def mid(self, a: str, b: str) -> np.ndarray:
        return (self.j(a) + self.j(b)) / 2

    @cached_property
    def joint_speed(self) -> np.ndarray:
        """(F,) mean joint speed in cm per frame."""
        return np.linalg.norm(np.gradient(self.p, axis=0), axis=2).mean(axis=1)

    def foot_speed(self, side: str) -> np.ndarray:
        return np.linalg.norm(np.gradient(self.j(f"Foot_{side}")[:, [0, 2]], axis=0), axis=1)

    def on_ground(self, side: str) -> np.ndarray:
        """(F,) the foot's ankle or ball within 2 cm of its lowest height in the take."""
        ankle, ball = self.j(f"Foot_{side}")[:, 1], self.j(f"Toes_{side}")[:, 1]
        return (ankle < ankle.min() + 2) | (ball < ball.min() + 2)

    def travel(self, trim, side: str) -> float:
        """Largest horizontal distance (cm) of the ankle from where it was at the trim's start."""
        x = self.j(f"Foot_{side}")[trim[0]:trim[1], [0, 2]]
        return float(np.linalg.norm(x - x[0], axis=1).max())

    def heading(self) -> np.ndarray:
        """(F, 2) unit direction (x, z) of the pelvis's travel, smoothed over 11 frames."""
        v = np.gradient(self.j("Hips")[:, [0, 2]], axis=0)
        v = np.stack([np.convolve(c, np.ones(11) / 11, mode="same") for c in v.T], axis=1)
        return v / np.linalg.norm(v, axis=1, keepdims=True)

    def ahead(self) -> np.ndarray:
        """(F,) how far (cm) the right ankle is ahead of the left along the travel direction."""
        d = (self.j("Foot_R") - self.j("Foot_L"))[:, [0, 2]]
        return np.einsum("fi,fi->f", d, self.heading())


# ---------------------------------------------------------------- rules for key frames and trims
def arm_extension_keys(t: Take, side: str) -> list[int]:
    """Full extensions of a punch: peaks of |hand - upper arm| / arm length >= 0.93, 8 frames apart;
    the key is the frame of largest hand-chest distance within 6 frames of each peak."""
    arm = t.bones[t.names.index(f"LowerArm_{side}")] + t.bones[t.names.index(f"Hand_{side}")]
    e = np.linalg.norm(t.j(f"Hand_{side}") - t.j(f"UpperArm_{side}"), axis=1) / arm
    reach = np.linalg.norm(t.j(f"Hand_{side}") - t.j("Chest"), axis=1)
    peaks, _ = find_peaks(np.convolve(e, np.ones(3) / 3, mode="same"), height=0.93, distance=8)
    return [int(p - 6 + np.argmax(reach[p - 6:p + 7])) for p in peaks]


def guard_runs(t: Take) -> list[tuple[int, int]]:
    """Guard stances: runs held >= 0.2 s (6 frames) with both hands above the chest and within
    0.6 arm lengths of the head."""
    arm = sum(t.bones[t.names.index(n)] for n in ("LowerArm_L", "Hand_L"))
    up = np.ones(t.frames, bool)
    for side in "LR":
        hand = t.j(f"Hand_{side}")
        up &= (hand[:, 1] > t.j("Chest")[:, 1]) & (np.linalg.norm(hand - t.j("Head"), axis=1) < 0.6 * arm)
    edges = np.flatnonzero(np.diff(np.r_[0, up.astype(int), 0]))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2]) if b - a >= 6]


def run_around(mask: np.ndarray, key: int) -> tuple[int, int]:
    """[first, last + 1) of the run of True in `mask` (F,) that holds `key`."""
    a = b = key
    while a > 0 and mask[a - 1]:
        a -= 1
    while b < len(mask) - 1 and mask[b + 1]:
        b += 1
    return a, b + 1


def kick_keys(t: Take) -> list[int]:
    """Highest points of the right ankle, at least 60 cm up and 15 frames apart."""
    peaks, _ = find_peaks(t.j("Foot_R")[:, 1], height=60, distance=15)
    return [int(p) for p in peaks]


def kick_trim(t: Take, key: int, guards) -> tuple[int, int]:
    """From the middle of the guard stance before the kick to the first settled frame after the
    kicking foot is down again (or the take's end)."""
    start = max((a + b) // 2 for a, b in guards if a < key)
    down = key + int(np.argmax(t.on_ground("R")[key:]))
    settled = np.flatnonzero(t.joint_speed[down:] < SETTLED)
    return start, (down + int(settled[0]) + 1) if len(settled) else t.frames


def slash_key(t: Take, trim) -> int:
    """The cut: the frame of farthest horizontal reach of the hands from the shoulders, within
    4 frames of the hands' fastest frame."""
    hands = t.mid("Hand_L", "Hand_R")
    speed = np.linalg.norm(np.gradient(hands, axis=0), axis=1)
    fast = trim[0] + int(np.argmax(speed[trim[0]:trim[1]]))
    reach = np.linalg.norm((hands - t.mid("UpperArm_L", "UpperArm_R"))[:, [0, 2]], axis=1)
    return int(fast - 4 + np.argmax(reach[fast - 4:fast + 5]))


def wave_key(t: Take) -> int:
    """the top of the wave: the highest of the waving hand's first three height peaks"""
    y = t.j("Hand_R")[:, 1]
    peaks, _ = find_peaks(y, prominence=1)
    return int(max(peaks[:3], key=lambda p: y[p]))


def cycle_starts(t: Take) -> list[int]:
    """Left mid-stance: frames where the right ankle passes the planted left one along the travel."""
    s = t.ahead()
    passes = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0)) + 1
    return [int(f) for f in passes if t.on_ground("L")[f]]


def stride_key(t: Take, trim) -> int:
    """The first stride peak with the left foot leading inside the trim (feet farthest apart)."""
    s = -t.ahead()[trim[0]:trim[1]]
    peaks, _ = find_peaks(s, height=0.5 * s.max())
    return trim[0] + int(peaks[0])


# ---------------------------------------------------------------- the demo's models
@dataclass
class Clip:
    id: str
    take: Take
    trim: tuple[int, int]
    key: int | None
    base_foot: str
    orientation: float | str
    label: str
    notes: str = ""

    def clip(self) -> MotionClip:
        orientation = self.orientation if self.orientation == "auto" else float(round(self.orientation))
        return MotionClip(id=self.id, path=f"motions/{self.take.rel}", trim=self.trim, key_frame=self.key,
                          base_foot=self.base_foot, orientation=orientation, label=self.label, notes=self.notes)


def strike_yaw(t: Take, frames, tip: str, root: str) -> float:
    """The strike's direction: the horizontal direction from `root` to `tip`, averaged over `frames`."""
    return yaw((t.j(tip) - t.j(root))[frames].mean(axis=0))


def kick_top(t: Take, key: int) -> np.ndarray:
    """The frames around the key where the kicking foot is within 6 cm of its top (the foot sweeps
    sideways through the top at about 18 degrees a frame, so one frame is not a direction)."""
    return np.arange(*run_around(t.j("Foot_R")[:, 1] >= t.j("Foot_R")[key, 1] - 6, key))


def travel_yaw(t: Take, trim, backwards: bool = False) -> float:
    """The facing of a straight gait cycle: the pelvis's displacement over it (reversed for walk-back)."""
    d = t.j("Hips")[trim[1] - 1] - t.j("Hips")[trim[0]]
    return yaw(-d if backwards else d)


def punches(name: str, side: str, base: str, model: str, label: str) -> list[tuple[Clip, tuple[int, int]]]:
    """Each full extension, from the middle of the guard stance before it to the middle of the one
    after; with the frames around the key where the base foot is planted."""
    t = Take("punch", name)
    mids = [(a + b) // 2 for a, b in guard_runs(t)]
    clips = []
    for key in arm_extension_keys(t, side):
        trim = (max(m for m in mids if m < key), min(m for m in mids if m > key))
        clips.append((Clip(f"{model}_{len(clips) + 1}", t, trim, key, base,
                           strike_yaw(t, [key], f"Hand_{side}", f"UpperArm_{side}"), label,
                           "trim: guard middle to guard middle; key: full extension; facing: hand - upper arm at key"),
                      run_around(t.foot_speed(base[0].upper()) < STILL_FOOT, key)))
    return clips


def jabs() -> list[Clip]:
    """Left jabs; the right foot stays planted, the left steps in and back with each."""
    return [c for c, _ in punches("dataset-1_punch_normal_001", "L", "right", "jab", "left jab")]


def straights() -> list[Clip]:
    """Right straights; the left (front) foot steps in, is the stance foot through the strike and
    steps back. A straight whose step-in lands < 3 frames before the key (punch and step at once)
    is left out."""
    found = punches("dataset-1_punch_normal_002", "R", "left", "straight", "right straight")
    clips = [c for c, window in found if c.key - window[0] >= 3]
    for i, c in enumerate(clips):
        c.id = f"straight_{i + 1}"
    return clips


def kicks() -> list[Clip]:
    t = Take("kick", "dataset-1_kick_normal_001")
    guards = guard_runs(t)
    return [Clip(f"kick_{i + 1}", t, kick_trim(t, key, guards), key, "left",
                 strike_yaw(t, kick_top(t, key), "Foot_R", "UpperLeg_R"), "right front kick",
                 "trim: guard middle to settled after landing; key: foot highest; facing: foot - hip at the top")
            for i, key in enumerate(kick_keys(t))]


# Slash trims, read off the mean joint speed: from the last still frame (< 0.15 cm/frame) of the
# sword stance before the wind-up to the first still frame after both feet have stepped back.
# The third sweep of slash_normal_002 is left out: the take ends before its return step does.
SLASH_TRIMS = {"dataset-1_slash_normal_001": [(30, 142), (165, 266), (309, 402)],
               "dataset-1_slash_normal_002": [(14, 145), (164, 292)]}


def slashes(name: str, model: str, label: str) -> list[Clip]:
    t = Take("slash", name)
    clips = []
    for i, trim in enumerate(SLASH_TRIMS[name]):
        key = slash_key(t, trim)
        # the hands sweep about 7 degrees a frame through the cut: their direction over key +- 2
        facing = yaw((t.mid("Hand_L", "Hand_R") - t.mid("UpperArm_L", "UpperArm_R"))[key - 2:key + 3].mean(axis=0))
        clips.append(Clip(f"{model}_{i + 1}", t, trim, key, "left", facing, label,
                          "trim: still stance to still stance; key: farthest reach in the cut; facing: hands - shoulders"))
    return clips


def gestures(folder: str, name: str, model: str, label: str, numbers, key_rule) -> list[Clip]:
    """Whole takes standing still (both feet planted: the left one is the base)."""
    clips = []
    for n in numbers:
        t = Take(folder, f"{name}_{n:03d}")
        clips.append(Clip(f"{model}_{n}", t, (0, t.frames), key_rule(t), "left", "auto", label,
                          f"whole take, feet still; key: {key_rule.__doc__.strip()}"))
    return clips


def raise_key(t: Take) -> int:
    """both hands highest (mean height)"""
    return int(np.argmax(t.mid("Hand_L", "Hand_R")[:, 1]))


def gait(folder: str, label: str, takes, cycles: int = 1, backwards: bool = False,
         facing: str = "travel") -> list[Clip]:
    """One (or `cycles`) gait cycle(s) from left mid-stance to left mid-stance, base foot left.
    `takes`: (clip id, take name, which cycle start to use or a fixed trim)."""
    clips = []
    for clip_id, name, pick in takes:
        t = Take(folder, name)
        if isinstance(pick, tuple):
            trim = pick
        else:
            starts = cycle_starts(t)
            trim = (starts[pick], starts[pick + cycles])
        yaw_deg = travel_yaw(t, trim, backwards) if facing == "travel" else "auto"
        clips.append(Clip(clip_id, t, trim, stride_key(t, trim), "left", yaw_deg, label,
                          f"trim: {cycles} cycle(s), left mid-stance to left mid-stance; key: left stride peak; "
                          f"facing: {'pelvis travel' if facing == 'travel' else 'auto'}"))
    return clips


# Fifth takes, marked like the others but kept out of their model: with m <= n' + 1 = 4 examples
# every key pose is reproduced exactly (METHOD §6), with 5 the blend misses the examples' own key
# poses by up to 41 cm (step back), 16 cm (dash) and 6 cm (run), and the run's third finger weakens
# to 5 cm. Of each pair, the model keeps the take that leaves its weakest finger the larger effect
# (largest joint shift between phi = -1 and +1 at the key: step back 52 against 39 cm, run 9.5
# against 8.5 cm, dash 24 against 18 cm).
ALTERNATES = {"back_angry", "run_4", "dash_happy"}


def action_models() -> list[tuple[ActionModelSpec, list[Clip]]]:
    """Each model with its clips (its examples, then its ALTERNATES); no_return just after the
    mean normalised key time of its examples."""
    w = "dataset-1_walk"
    table = [
        ("jab", (-0.8, 0.8), False, jabs()[:4]),
        ("straight", (-0.4, 0.8), False, straights()),
        ("kick", (-0.8, 0.45), True, kicks()),  # the spin after the kick lands ~26 cm away, turned ~20 deg
        ("slash", (-0.4, 0.45), False, slashes("dataset-1_slash_normal_001", "slash", "overhead cut")),
        ("sweep", (-0.75, 0.1), False, slashes("dataset-1_slash_normal_002", "sweep", "lunging sweep")),
        ("wave", (0.4, 0.8), False, gestures("wave", "dataset-2_wave-right-hand_normal", "wave",
                                             "right-hand wave", range(1, 5), wave_key)),
        ("raise", (0.8, 0.8), False, gestures("raise", "dataset-2_raise-up-both-hands_normal", "raise",
                                              "both hands up", range(1, 5), raise_key)),
        ("walk", (0.0, -0.3), True, gait("walk", "walk cycle", [
            ("walk_normal", f"{w}_normal_001", 1), ("walk_active", f"{w}_active_001", 1),
            ("walk_tired", f"{w}_tired_001", 1), ("walk_masculinity", f"{w}_masculinity_001", 1)])),
        ("turn_left", (-0.5, -0.4), True, gait("turn", "walking turn left", [
            (f"turn_left_{n}", f"dataset-2_walk-turn-left_normal_00{n}", pick) for n, pick in ((1, 0), (2, 0), (3, 0), (4, 0))],
            cycles=2, facing="auto")),
        ("turn_right", (0.5, -0.4), True, gait("turn", "walking turn right", [
            (f"turn_right_{n}", f"dataset-2_walk-turn-right_normal_00{n}", pick) for n, pick in ((1, 0), (2, 1), (3, 1), (4, 1))],
            cycles=2, facing="auto")),
        ("step_back", (-0.3, 0.1), True, gait("step", "step back", [
            ("back_normal", f"{w}-back_normal_001", (0, 31)), ("back_active", f"{w}-back_active_001", 1),
            ("back_tired", f"{w}-back_tired_001", 1), ("back_angry", f"{w}-back_angry_001", 1),
            ("back_childish", f"{w}-back_childish_001", 1)], backwards=True)),
        ("run", (-0.25, -0.8), True, gait("run", "run cycle", [
            (f"run_{n}", f"dataset-2_run_normal_00{n}", 0) for n in (1, 2, 3, 4, 5)])),
        ("dash", (0.25, -0.8), True, gait("dash", "dash cycle", [
            ("dash_normal", "dataset-1_dash_normal_001", (0, 20)), ("dash_active", "dataset-1_dash_active_001", 1),
            ("dash_tired", "dataset-1_dash_tired_001", 1), ("dash_angry", "dataset-1_dash_angry_001", 1),
            ("dash_happy", "dataset-1_dash_happy_001", 1)])),
    ]
    models = []
    for name, position, moves, clips in table:
        examples = [c for c in clips if c.id not in ALTERNATES]
        clips = examples + [c for c in clips if c.id in ALTERNATES]
        t_key = np.mean([(c.key - c.trim[0]) / (c.trim[1] - 1 - c.trim[0]) for c in examples])
        no_return = 0.85 if name == "wave" else round(min(t_key + 0.05, 1.0), 2)
        spec = ActionModelSpec(name=name, examples=tuple(c.id for c in examples), no_return=float(no_return),
                               moves_body=moves, position=position, radius="auto")
        models.append((spec, clips))
    return models


# ---------------------------------------------------------------- the pose model's examples
def standing_frame(t: Take) -> int:
    """The stillest upright frame (9-frame mean joint speed) with both feet down and both hands
    below the chest; upright = the head at >= 97 % of its 99th-percentile height."""
    head = t.j("Head")[:, 1]
    ok = (head >= 0.97 * np.percentile(head, 99)) & t.on_ground("L") & t.on_ground("R")
    for side in "LR":
        ok &= t.j(f"Hand_{side}")[:, 1] < t.j("Chest")[:, 1]
    speed = np.convolve(np.pad(t.joint_speed, 4, mode="edge"), np.ones(9) / 9, mode="valid")
    return int(np.argmin(np.where(ok, speed, np.inf)))


def bow_bottom(t: Take) -> int:
    """The lowest head with both feet down."""
    return int(np.argmin(np.where(t.on_ground("L") & t.on_ground("R"), t.j("Head")[:, 1], np.inf)))


def bow_direction(t: Take) -> float:
    """Where the actor faces in a bow take: the direction of the head from the hips at the bow's bottom."""
    f = bow_bottom(t)
    return yaw(t.j("Head")[f] - t.j("Hips")[f])


def pose_clips(actions: dict[str, Clip]) -> tuple[list[Clip], list[tuple[str, int]]]:
    """Clips that only hold pose examples, and every pose example as (clip id, frame)."""
    clips, examples = [], []
    for style, bottom in (("normal", True), ("old", False), ("chimpira", False), ("feminine", False),
                          ("proud", False), ("not-confident", False), ("happy", False), ("giant", False),
                          ("sad", False), ("childish", True)):
        t = Take("pose", f"dataset-1_bow_{style}_001")
        clips.append(Clip(f"bow_{style}", t, (0, t.frames), None, "left", bow_direction(t), f"bow, {style} style",
                          "pose examples: stillest upright frame (and the bow's bottom); facing: bow direction"))
        examples += [(f"bow_{style}", standing_frame(t))] + ([(f"bow_{style}", bow_bottom(t))] if bottom else [])
    t = Take("pose", "dataset-1_call_normal_001")
    clips.append(Clip("call", t, (0, t.frames), None, "left", bow_direction(t), "calling out",
                      "pose example: the lowest head (hands at the mouth, leaning in); facing: that lean"))
    examples.append(("call", bow_bottom(t)))
    t = Take("punch", "dataset-1_punch_normal_001")
    first = guard_runs(t)[0]
    clips.append(Clip("guard_jab", t, first, None, "left", 0.0, "guard stance before the jabs",
                      "the take's first guard run; facing 0: where the jabs go"))
    examples.append(("guard_jab", sum(first) // 2))
    kick = actions["kick_1"]
    examples.append(("kick_1", kick.trim[0]))  # its first frame: the guard stance's middle
    examples += [("raise_1", actions["raise_1"].key), ("wave_1", actions["wave_1"].key)]
    slash = actions["slash_1"]  # the wide, low stance held after the cut: the lowest pelvis
    examples.append(("slash_1", slash.key + int(np.argmin(slash.take.j("Hips")[slash.key:slash.trim[1], 1]))))
    return clips, examples


def build(folder: Path = DEMO) -> tuple[Project, list[Clip]]:
    """Copy the takes (byte-identical) to `folder`/motions, the licence to `folder`/LICENSES, and
    write `folder`/project.json."""
    models = action_models()
    action_clips = [c for _, clips in models for c in clips]
    extra, examples = pose_clips({c.id: c for c in action_clips})
    clips = action_clips + extra
    for rel in sorted({c.take.rel for c in clips}):
        (folder / "motions" / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(DATA / rel, folder / "motions" / rel)
    (folder / "LICENSES").mkdir(parents=True, exist_ok=True)
    shutil.copyfile(DATA.parent / "LICENSES" / LICENCE, folder / "LICENSES" / LICENCE)
    project = project_from_dict(project_to_dict(Project(  # through the file's checkers: stored forms
        character=Character(skeleton=SKELETON, scale="cm"),
        motions=[c.clip() for c in clips],
        pose_model=PoseModelSpec(examples=[PoseExample(motion=m, frame=f) for m, f in examples], k=6),
        action_models=[spec for spec, _ in models],
    )))
    save_project(project, folder)
    return project, clips


def table(project: Project, clips: list[Clip]) -> str:
    """The marks as Markdown rows: model | clip | take | trim | key | base foot | orientation (deg);
    a model's ALTERNATES follow its examples, their clip id in italics."""
    by_id = {c.id: c for c in clips}
    labels = {}
    for c in clips:
        labels.setdefault(c.label, []).append(c.id)
    rows = []
    for spec in project.action_models:
        alternates = [i for i in labels[by_id[spec.examples[0]].label] if i in ALTERNATES]
        for i, clip_id in enumerate(spec.examples + tuple(alternates)):
            c, m = by_id[clip_id], project.motion(clip_id)
            head = (f"**{spec.name}** no return {spec.no_return:g}{', moves body' if spec.moves_body else ''}, "
                    f"at ({spec.position[0]:g}, {spec.position[1]:g})") if i == 0 else ""
            shown = f"*{clip_id}* (not in the model)" if clip_id in ALTERNATES else clip_id
            rows.append(f"| {head} | {shown} | `{c.take.rel}` | [{m.trim[0]}, {m.trim[1]}) | {m.key_frame} "
                        f"| {m.base_foot} | {m.orientation if m.orientation == 'auto' else f'{m.orientation:g}'} |")
    return "\n".join(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", action="store_true", help="print the action marks as Markdown rows")
    parser.add_argument("--folder", type=Path, default=DEMO, help="where to write the project")
    args = parser.parse_args()
    project, clips = build(args.folder)
    print(f"wrote {args.folder / 'project.json'}: {len(project.motions)} clips, "
          f"{len(project.pose_model.examples)} pose examples, {len(project.action_models)} action models")
    if args.table:
        print(table(project, clips))


if __name__ == "__main__":
    main()
