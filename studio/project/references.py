"""Checks across fields: unique ids, references between parts, marks inside trims, files on disk."""
from __future__ import annotations

import os
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

from studio.motion.bvh import BVHError, frame_count

from .errors import ProjectError
from .values import describe

if TYPE_CHECKING:
    from .parts import MotionClip
    from .project import Project


def check_consistency(project: Project) -> None:
    """Raise `ProjectError` (with the field path) at the first broken cross-field rule."""
    clips = _unique(project.motions, "id", "motions")
    for i, clip in enumerate(project.motions):
        if clip.key_frame is not None:
            _in_trim(clip, clip.key_frame, f"motions[{i}].key_frame")
    pose = project.pose_model
    seen = {}
    for i, example in enumerate(pose.examples):
        at = f"pose_model.examples[{i}]"
        clip = _motion(clips, example.motion, f"{at}.motion")
        _in_trim(clip, example.frame, f"{at}.frame")
        if example in seen:
            raise ProjectError(f"the same pose as pose_model.examples[{seen[example]}]", field=at)
        seen[example] = i
    _components(pose.assignment, pose.k, "pose_model.assignment", "k")
    _unique(project.action_models, "name", "action_models")
    for i, model in enumerate(project.action_models):
        at = f"action_models[{i}]"
        for j, motion_id in enumerate(model.examples):
            clip = _motion(clips, motion_id, f"{at}.examples[{j}]")
            if motion_id in model.examples[:j]:
                raise ProjectError(f"motion {describe(motion_id)} is listed twice", field=f"{at}.examples[{j}]")
            if clip.key_frame is None:
                raise ProjectError(
                    f"motion {describe(motion_id)} has no key_frame (an action example needs its primary key pose)",
                    field=f"{at}.examples[{j}]",
                )
        _components(model.assignment, model.components, f"{at}.assignment", "components")


def uses_of(project: Project, motion_id: str) -> list[str]:
    """Field paths of every reference to motion ``motion_id``."""
    uses = [f"pose_model.examples[{i}]" for i, e in enumerate(project.pose_model.examples) if e.motion == motion_id]
    for i, model in enumerate(project.action_models):
        uses += [f"action_models[{i}].examples[{j}]" for j, m in enumerate(model.examples) if m == motion_id]
    return uses


def resolve(folder: Path, relative: str) -> Path:
    """A stored relative path made absolute: joined to the project folder, '..' removed lexically
    (so it works for a folder not created yet)."""
    return Path(os.path.normpath(folder / relative))


def is_file(path: Path) -> bool:
    """`Path.is_file`, but False too where the system cannot look the path up at all (one longer
    than PATH_MAX raises ENAMETOOLONG)."""
    try:
        return path.is_file()
    except OSError:
        return False


def missing_motions(project: Project) -> list[str]:
    """Ids of the motions whose file is not found from the project's folder (the project opens and
    the models that need them are not built; `relocate.locate` points them at their new place)."""
    return [clip.id for clip in project.motions if not is_file(project.path(clip.path))]


def check_files(project: Project, folder: Path) -> None:
    """Raise `ProjectError` where a motion's trim runs past its file's last frame. A file not found
    is no error (`missing_motions` names it), nor one whose header cannot be read (the build says)."""
    for i, clip in enumerate(project.motions):
        path = resolve(folder, clip.path)
        try:
            stat = path.stat()
        except OSError:
            continue
        try:
            frames = _frame_count(str(path), stat.st_mtime_ns, stat.st_size)
        except BVHError:
            continue
        check_trim(clip, frames, f"motions[{i}].trim")


def check_trim(clip: MotionClip, frames: int, at: str) -> None:
    """Raise `ProjectError` when ``clip``'s trim runs past the ``frames`` frames of its motion (its
    key frame and pose examples lie inside the trim, so they are then inside the motion too)."""
    start, stop = clip.trim
    if stop > frames:
        raise ProjectError(f"expected [start, stop) with stop <= {frames}, the frames of {clip.path}, "
                           f"found [{start}, {stop})", field=at)


@lru_cache(maxsize=256)
def _frame_count(path: str, mtime_ns: int, size: int) -> int:
    """A BVH file's frame count, read once per version of the file."""
    return frame_count(path)


def _unique(items: list, key: str, at: str) -> dict:
    found: dict = {}
    for i, item in enumerate(items):
        value = getattr(item, key)
        if value in found:
            raise ProjectError(f"duplicate {key} {describe(value)} (also {at}[{found[value]}])", field=f"{at}[{i}].{key}")
        found[value] = i
    return {value: items[i] for value, i in found.items()}


def _motion(clips: Mapping[str, MotionClip], motion_id: str, at: str) -> MotionClip:
    if motion_id not in clips:
        raise ProjectError(f"no motion with id {describe(motion_id)}", field=at)
    return clips[motion_id]


def _in_trim(clip: MotionClip, frame: int, at: str) -> None:
    start, stop = clip.trim
    if not start <= frame < stop:
        raise ProjectError(f"expected a frame in the trim range [{start}, {stop}) of motion {describe(clip.id)}, found {frame}", field=at)


def _components(assignment: Mapping[str, int], count: int, at: str, count_name: str) -> None:
    owner: dict[int, str] = {}
    for dof, component in assignment.items():
        if component >= count:
            raise ProjectError(
                f"expected a component index in [0, {count}) ({count_name} = {count}), found {component}",
                field=f"{at}.{dof}",
            )
        if component in owner:
            raise ProjectError(f"component {component} is already assigned to {owner[component]}", field=f"{at}.{dof}")
        owner[component] = dof
