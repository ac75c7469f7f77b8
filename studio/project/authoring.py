"""The authoring edits the motion list offers, each one undoable step built from `commands`: an action
model made from motions, examples added to and removed from a model, pose examples added and removed.

An action example needs its primary key pose, so a motion that has none when it joins an action
model gets the middle frame of its trim in the same step (the author then drags the mark to the
real key pose). A new model sits at the free place of the selection space (`free_position`).
"""
from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from studio.model.selection import free_position

from . import commands
from .commands import Command, Macro
from .errors import ProjectError
from .importing import unique_id
from .parts import ActionModelSpec
from .project import Project
from .values import describe

MIN_EXAMPLES, MAX_EXAMPLES = 2, 5
"""Examples of one action model (METHOD.md §1)."""


def default_key_frame(trim: tuple[int, int]) -> int:
    """The middle frame of a trim [start, stop)."""
    return (trim[0] + trim[1] - 1) // 2


def model_name(project: Project, motion_ids: Sequence[str]) -> str:
    """A free name for a model of these motions: their common prefix without trailing digits and
    separators ("jab_1", "jab_2" -> "jab"), else "action"; "_2", "_3", ... when taken."""
    prefix = motion_ids[0] if motion_ids else ""
    for motion_id in motion_ids[1:]:
        while not motion_id.startswith(prefix):
            prefix = prefix[:-1]
    stem = re.sub(r"[\s_\-.0-9]+$", "", prefix) or "action"
    return unique_id(stem, (m.name for m in project.action_models))


def _with_key_frames(project: Project, motion_ids: Iterable[str], text: str, last: Command) -> Command:
    """``last``, after key frames for the motions that lack one, as one step named ``text``."""
    steps = [commands.set_key_frame(project, i, default_key_frame(project.motion(i).trim))
             for i in motion_ids if project.motion(i).key_frame is None]
    last.text = text
    return Macro(text, [*steps, last]) if steps else last


def _count(n: int, name: str, at: str) -> None:
    if not MIN_EXAMPLES <= n <= MAX_EXAMPLES:
        raise ProjectError(f"an action model needs {MIN_EXAMPLES} to {MAX_EXAMPLES} example motions; "
                           f"{describe(name)} would have {n}", field=at)


def new_action_model(project: Project, motion_ids: Sequence[str], name: str | None = None,
                     moves_body: bool = False) -> Command:
    """Add an action model of ``motion_ids`` (2 to 5) at the free place of the selection space;
    ``moves_body``: completing it leaves the character where it ended (a walk's, a step's)."""
    ids = list(dict.fromkeys(motion_ids))
    name = name or model_name(project, ids)
    _count(len(ids), name, "action_models")
    for i in ids:
        project.motion(i)  # each exists
    spec = ActionModelSpec(name=name, examples=tuple(ids), moves_body=moves_body,
                           position=free_position([m.position for m in project.action_models]))
    return _with_key_frames(project, ids, f"New action model {name}", commands.add_action_model(project, spec))


def add_action_examples(project: Project, name: str, motion_ids: Iterable[str]) -> Command | None:
    """Add the motions (those not in it yet) to model ``name``; None when all are in it already."""
    old = project.action_model(name).examples
    added = [i for i in dict.fromkeys(motion_ids) if i not in old]
    if not added:
        return None
    _count(len(old) + len(added), name, "action_models")
    return _with_key_frames(project, added, f"Add {', '.join(added)} to {name}",
                            commands.set_action_examples(project, name, [*old, *added]))


def remove_action_examples(project: Project, name: str, motion_ids: Iterable[str]) -> Command | None:
    """Take the motions out of model ``name``; None when none of them is in it."""
    old = project.action_model(name).examples
    gone = set(motion_ids) & set(old)
    if not gone:
        return None
    rest = [i for i in old if i not in gone]
    if len(rest) < MIN_EXAMPLES:
        raise ProjectError(f"action model {describe(name)} would keep {len(rest)} example(s), fewer than "
                           f"{MIN_EXAMPLES}: delete the model instead", field="action_models")
    change = commands.set_action_examples(project, name, rest)
    change.text = f"Remove {', '.join(i for i in old if i in gone)} from {name}"
    return change


def add_pose_examples(project: Project, frames: Iterable[tuple[str, int]]) -> Command | None:
    """Add (motion id, frame) pose examples that are not examples yet; None when there is none."""
    have = {(e.motion, e.frame) for e in project.pose_model.examples}
    new = [pose for pose in dict.fromkeys(frames) if pose not in have]
    start = len(project.pose_model.examples)
    steps = [commands.add_pose_example(project, m, f, start + n) for n, (m, f) in enumerate(new)]
    if len(steps) <= 1:
        return steps[0] if steps else None
    return Macro(f"Add {len(steps)} poses", steps)


def remove_pose_examples(project: Project, motion_ids: Iterable[str]) -> Command | None:
    """Remove every pose example of the motions; None when they have none."""
    ids = set(motion_ids)
    examples = project.pose_model.examples
    steps = [commands.remove_pose_example(project, i) for i in reversed(range(len(examples)))
             if examples[i].motion in ids]
    if len(steps) <= 1:
        return steps[0] if steps else None
    return Macro(f"Remove {len(steps)} poses", steps)
