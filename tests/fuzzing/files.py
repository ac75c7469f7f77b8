"""Recorded inputs read from files: controls files (JSON Lines of Table 2's parameters), studio
hand streams and Leap recordings (`.json`, `.jsonl`), made from a real recording and mutated; each
reader gives its frames or steps, or its typed error naming the file (and the line, for a line
format); never another exception or a warning."""
from __future__ import annotations

import json
import random
import warnings
from pathlib import Path

import numpy as np

from studio.runtime.controls import Controls, read_controls_jsonl, write_controls_jsonl
from studio.runtime.devices.replay import HandStreamError, read_hand_stream, write_hand_stream
from studio.runtime.leap import LeapFormatError, read_recording

from . import LOADED, REFUSED
from .devices import CLAPS
from .mutate import mutate_bytes, mutate_number, mutate_tree

KINDS = ("controls.jsonl", "hands.jsonl", "leap.json", "leap.jsonl")


def bases(data_dir: Path, folder: Path) -> dict[str, bytes]:
    """One small file of each kind, from the three-claps recording."""
    frames, _ = read_recording(data_dir / CLAPS)
    document = json.loads((data_dir / CLAPS).read_text())
    rng = np.random.default_rng(3)
    steps = [(1 / 60, Controls(rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 3), float(t), rng.uniform(-1, 1, 2)))
             for t in np.linspace(-0.5, 1, 8)]
    write_controls_jsonl(folder / "controls.jsonl", steps)
    write_hand_stream(folder / "hands.jsonl", frames[:6])
    (folder / "leap.json").write_text(json.dumps({"metadata": document.get("metadata", {}), "frames": document["frames"][:4]}))
    (folder / "leap.jsonl").write_text("".join(json.dumps(f) + "\n" for f in document["frames"][:4]))
    return {kind: (folder / kind).read_bytes() for kind in KINDS}


def mutate(rng: random.Random, data: bytes) -> bytes:
    """A line or the whole document edited as a JSON tree, or bytes or a number edited."""
    kind = rng.choice(["tree", "tree", "bytes", "number"])
    if kind == "bytes":
        return mutate_bytes(rng, data)
    if kind == "number":
        return mutate_number(rng, data)
    lines = data.split(b"\n")
    i = rng.randrange(len(lines))
    try:
        lines[i] = mutate_tree(rng, json.loads(lines[i])).encode("utf-8", "surrogatepass")
    except ValueError:  # a blank line
        lines[i] = mutate_tree(rng, {"t": 0}).encode()
    return b"\n".join(lines)


def check(kind: str, data: bytes, folder: Path) -> str:
    """Read `data` as a file of `kind`: LOADED (finite steps and times) or REFUSED (the reader's
    error, naming the file; a `.jsonl` Leap recording counts bad lines and never refuses)."""
    path = folder / f"mutant.{kind}"
    path.write_bytes(data)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            if kind == "controls.jsonl":
                steps = read_controls_jsonl(path)
                assert all(np.isfinite(dt) and dt >= 0 for dt, _ in steps)
            elif kind == "hands.jsonl":
                frames = read_hand_stream(path)
                assert all(np.isfinite(f.timestamp) for f in frames)
            else:
                frames, stats = read_recording(path)
                assert stats.frames == len(frames) and all(np.isfinite(f.timestamp) for f in frames)
        except (HandStreamError, LeapFormatError, ValueError) as error:
            assert kind != "leap.jsonl", "a Leap .jsonl recording counts its bad lines"
            assert str(error).startswith(str(path)), str(error)[:200]
            str(error).encode("utf-8")
            return REFUSED
    return LOADED
