"""Project files: the small real project and the frozen v1 file, mutated as JSON trees and as bytes;
a loaded one must save, read back equal and build (or refuse to build with a typed error), a
refused one raises `ProjectError` naming project.json and leaves the file as it was."""
from __future__ import annotations

import json
import os
import random
import warnings
from pathlib import Path

from studio.model.pca import ModelError
from studio.motion.bvh import BVHError
from studio.project import ProjectError, load_project, save_project

from . import LOADED, REFUSED
from .mutate import mutate_bytes, mutate_tree

V1 = Path(__file__).resolve().parents[1] / "data" / "project_v1"


def bases(data_dir: Path, folder: Path) -> list[dict]:
    """The small project (written to `folder`/small) and the v1 file, as data whose paths reach
    their motion files from `folder`/case, where the mutants are written."""
    from small_project import write_small_project

    small = write_small_project(data_dir, folder / "small")
    found = []
    for source in (small, V1):
        data = json.loads((source / "project.json").read_text())
        items = [(data["character"], "skeleton")] + [(m, "path") for m in data["motions"]]
        for item, key in items:
            if item.get(key) is not None:
                item[key] = os.path.relpath(os.path.normpath(source / item[key]), folder / "case")
        found.append(data)
    return found


def mutate(rng: random.Random, data: dict) -> bytes:
    """JSON-tree edits, or byte edits of the written text (a third of the cases)."""
    text = mutate_tree(rng, data).encode("utf-8", "surrogatepass")
    return mutate_bytes(rng, text) if rng.random() < 0.33 else text


def check(raw: bytes, folder: Path, build: bool = True) -> str:
    """Load `raw` as `folder`/case/project.json: LOADED (saved, read back equal, built or refused by
    the build with a typed error) or REFUSED (ProjectError naming the file, nothing written)."""
    case = folder / "case"
    case.mkdir(exist_ok=True)
    file = case / "project.json"
    file.write_bytes(raw)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            project = load_project(case)
        except ProjectError as error:
            assert error.file == str(file), str(error)
            str(error).encode("utf-8")  # printable
            assert file.read_bytes() == raw
            return REFUSED
        save_project(project)
        assert load_project(case) == project
        if build:
            try:
                project.build()
            except (ModelError, ProjectError, BVHError):
                pass
    return LOADED
