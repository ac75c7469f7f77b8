"""Recording a take and saving it into the project: the BVH on the character's skeleton, the
controls that drove it and, when a device did, its hand frames."""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from studio.motion import bvh

from .controller import CharacterPose
from .controls import Controls, write_controls_jsonl
from .devices.replay import write_hand_stream
from .hands import HandFrame
from .performer import Take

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

    def save(self, project_folder: Path, stem: str, character) -> dict:
        """Write into the project folder `takes/<stem>.bvh` (the take on the character's skeleton),
        `takes/<stem>.controls.jsonl` and, when a device drove it, `takes/<stem>.hands.jsonl` (the
        hand frames as a studio hand stream, replayable by the replay device); the take record."""
        if not len(self.take):
            raise ValueError("nothing was recorded")
        folder = Path(project_folder) / TAKES
        folder.mkdir(parents=True, exist_ok=True)
        motion_path, controls_path = folder / f"{stem}.bvh", folder / f"{stem}.controls.jsonl"
        bvh.save(self.take.to_motion(character), motion_path)
        write_controls_jsonl(controls_path, [(dt, c) for dt, c, _ in self.take.steps])
        record = {
            "file": f"{TAKES}/{motion_path.name}",
            "controls": f"{TAKES}/{controls_path.name}",
            "source": self.source,
            "frames": len(self.take),
            "hand_frames": len(self.frames),
            "duration_s": self.take.report()["duration_s"],
            "frame_time": self.take.frame_time,
            "notes": "",
        }
        if self.frames:
            write_hand_stream(folder / f"{stem}.hands.jsonl", self.frames)
            record["hands"] = f"{TAKES}/{stem}.hands.jsonl"
        return record


def next_take_stem(folder: Path, prefix: str = "take") -> str:
    """`take-001`, `take-002`, ...: the first number no file in folder uses."""
    folder = Path(folder)
    used = {p.name.split(".", 1)[0] for p in folder.glob(f"{prefix}-*")} if folder.is_dir() else set()
    number = 1
    while f"{prefix}-{number:03d}" in used:
        number += 1
    return f"{prefix}-{number:03d}"
