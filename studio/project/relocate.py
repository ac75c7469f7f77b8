"""Pointing motions whose files moved at their new place, as one undoable step."""
from __future__ import annotations

from pathlib import Path

from . import commands
from .commands import Command, Macro
from .importing import relative_path
from .project import Project
from .references import is_file, missing_motions


def locate(project: Project, motion_id: str, file: str | Path) -> Command:
    """Point ``motion_id`` at ``file``, and every other motion whose file is not found (and the
    character's skeleton file, if it is not found) at the file of the same name in ``file``'s folder,
    when there is one there: a moved folder is found at once."""
    file = Path(file).absolute()
    paths = {motion_id: file}
    for other in missing_motions(project):
        candidate = file.parent / Path(project.motion(other).path).name
        if other != motion_id and is_file(candidate):
            paths[other] = candidate
    steps = [commands.set_motion_path(project, i, relative_path(project.folder, f)) for i, f in paths.items()]
    skeleton = project.character.skeleton
    if skeleton is not None and not is_file(project.path(skeleton)) and is_file(file.parent / Path(skeleton).name):
        steps.append(commands.set_skeleton(project, relative_path(project.folder, file.parent / Path(skeleton).name)))
    return steps[0] if len(steps) == 1 else Macro(f"Locate {len(steps)} files", steps)
