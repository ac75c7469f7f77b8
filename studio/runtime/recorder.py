"""Recording a take and saving it into the project: the BVH on the character's skeleton at a
fixed frame rate, its steps at their real times (so that it can be exported at any rate), the
controls that drove it and, when a device did, its hand frames."""
from __future__ import annotations

import zipfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.resample import resample

from .controller import CharacterPose
from .controls import Controls, write_controls_jsonl
from .devices.replay import write_hand_stream
from .hands import HandFrame
from .take import Take

TAKES = "takes"
"""The folder of a project that holds its recorded takes."""


class TakeRecorder:
    """The steps of a take and the hand frames that drove it, kept until `save`."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.take = Take()
        self.frames: list[HandFrame] = []

    def record(self, dt: float, controls: Controls, output: CharacterPose, frames: Sequence[HandFrame]) -> None:
        self.take.record(dt, controls, output)
        self.frames.extend(frames)

    def save(self, project_folder: Path, stem: str, character, fps: float) -> dict:
        """Write into the project folder `takes/<stem>.bvh` (the take on the character's skeleton at
        `fps`), `takes/<stem>.steps.npz` (its steps' channels and real times, for `take_motion`),
        `takes/<stem>.controls.jsonl` and, when a device drove it, `takes/<stem>.hands.jsonl` (the
        hand frames as a studio hand stream, replayable by the replay device); the take record."""
        if not len(self.take):
            raise ValueError("nothing was recorded")
        folder = Path(project_folder) / TAKES
        folder.mkdir(parents=True, exist_ok=True)
        motion_path, controls_path = folder / f"{stem}.bvh", folder / f"{stem}.controls.jsonl"
        steps_path = folder / f"{stem}.steps.npz"
        steps = self.take.step_motion(character)
        motion = resample(steps, self.take.times, fps)
        bvh.save(motion, motion_path)
        with steps_path.open("wb") as handle:
            np.savez_compressed(handle, times=self.take.times, translations=steps.translations, euler=steps.euler)
        write_controls_jsonl(controls_path, [(dt, c) for dt, c, _ in self.take.steps])
        record = {
            "file": f"{TAKES}/{motion_path.name}",
            "steps": f"{TAKES}/{steps_path.name}",
            "controls": f"{TAKES}/{controls_path.name}",
            "source": self.source,
            "frames": motion.num_frames,
            "fps": float(fps),
            "hand_frames": len(self.frames),
            "duration_s": round(self.take.duration, 4),
            "notes": "",
        }
        if self.frames:
            write_hand_stream(folder / f"{stem}.hands.jsonl", self.frames)
            record["hands"] = f"{TAKES}/{stem}.hands.jsonl"
        return record


def take_motion(project_folder: Path, record: dict, fps: float) -> Motion:
    """A recorded take (its project record) at `fps`: resampled from its steps at their real times,
    or, for a take saved without them, from its BVH's frames."""
    folder = Path(project_folder)
    motion = bvh.load(folder / record["file"])
    if "steps" not in record:
        return resample(motion, np.arange(motion.num_frames) * motion.frame_time, fps)
    try:
        with np.load(folder / record["steps"]) as steps:
            times, translations, euler = steps["times"], steps["translations"], steps["euler"]
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise ValueError(f"{folder / record['steps']}: cannot read the take's steps ({error})") from None
    if translations.shape[1:] != motion.translations.shape[1:]:
        raise ValueError(f"{folder / record['steps']}: its joints differ from {record['file']}'s")
    return resample(Motion(motion.skeleton, translations, euler, 1.0), times, fps)


def next_take_stem(folder: Path, prefix: str = "take") -> str:
    """`take-001`, `take-002`, ...: the first number no file in folder uses."""
    folder = Path(folder)
    used = {p.name.split(".", 1)[0] for p in folder.glob(f"{prefix}-*")} if folder.is_dir() else set()
    number = 1
    while f"{prefix}-{number:03d}" in used:
        number += 1
    return f"{prefix}-{number:03d}"
