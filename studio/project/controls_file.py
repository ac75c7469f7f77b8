"""The hand controls of the last saved build: `controls.json` beside `project.json`.

Derived, like a cache: every model's components with the hand DOF and sign of each
(`continuity.Anchor`), written when the project is saved and read by the first build after it is
opened, so that a reopened project keeps the mapping the performer learned (continuity.py). Only
a build that kept something a build from scratch would not give needs it; otherwise there is no
file. A missing or unreadable file only means the components are assigned afresh by Eq. 4
(METHOD §5).
"""
from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from studio.model.continuity import Anchor

from .atomic import atomic_write

FILE = "controls.json"
VERSION = 1


def save_controls(folder: str | Path, carried: bool, anchors: Mapping[str, Anchor]) -> Path | None:
    """Beside project.json: the built models' `anchors` where the build `carried` something
    (`BuiltProject.carried`), else no file."""
    if carried:
        return write_anchors(folder, anchors)
    (Path(folder) / FILE).unlink(missing_ok=True)
    return None


def write_anchors(folder: str | Path, anchors: Mapping[str, Anchor]) -> Path:
    """Write `anchors` (model name -> Anchor) into `folder`/controls.json, atomically."""
    models = {name: {"dofs": list(a.dofs), "signs": list(a.signs),
                     "components": [[float(f"{x:.9g}") for x in column] for column in a.components.T]}
              for name, a in anchors.items()}
    file = Path(folder) / FILE
    with atomic_write(file) as out:
        json.dump({"controls_version": VERSION, "about": "derived by studio on save: the hand DOF and sign of every "
                   "model component, kept across rebuilds; safe to delete", "models": models}, out)
        out.write("\n")
    return file


def read_anchors(folder: str | Path) -> dict[str, Anchor]:
    """The anchors saved in `folder`/controls.json; {} when it is missing, unreadable or of another version."""
    try:
        data = json.loads((Path(folder) / FILE).read_text(encoding="utf-8"))
        if data.get("controls_version") != VERSION:
            return {}
        anchors = {}
        for name, model in data["models"].items():
            components = np.array(model["components"], dtype=float).reshape(len(model["dofs"]), -1).T
            dofs = tuple(d if isinstance(d, str) else None for d in model["dofs"])
            anchors[str(name)] = Anchor(components, dofs, tuple(float(s) for s in model["signs"]))
        return anchors
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        return {}
