"""Import example motions: check each BVH file against the project's character, make its MotionClip.

A file is refused (`ImportRefused`, with every reason) when its skeleton is not the character's:
missing or extra joint roles and joints, another hierarchy or channel layout, or bones below the
pelvis longer or shorter than the character's by more than `BONE_TOLERANCE_M`. The root and pelvis
offsets are positions, not bones, and differ between takes (Bandai's Hips offset), so they are not
compared. The first file imported into a project with no skeleton and no motions becomes the
character.

    result = import_motions(project, paths, copy=False)
    stack.push(import_command(project, result.clips))      # one undoable step
    for path, message in result.errors: ...
"""
from __future__ import annotations

import filecmp
import os
import shutil
import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from studio.model.character import Character
from studio.model.pca import ModelError
from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.roles import RoleError, detect_roles
from studio.motion.skeleton import Skeleton

from . import commands
from .build import make_character, project_character
from .commands import Command
from .parts import MotionClip
from .project import Project

BONE_TOLERANCE_M = 0.01
"""Largest difference in a bone's length (metres) between a motion and the character."""
MOTIONS_FOLDER = "motions"
"""Where imported files are copied inside the project folder, when copying is asked for."""
_SHOWN = 6  # names listed in a reason before "and N more"


class ImportRefused(ValueError):
    """A motion file that does not fit the project; ``reasons`` says every way it does not."""

    def __init__(self, path: str | Path, reasons: Sequence[str]) -> None:
        self.path, self.reasons = str(path), list(reasons)
        super().__init__(f"{self.path}: " + "; ".join(self.reasons))


def _listed(names: Sequence[str]) -> str:
    shown = ", ".join(names[:_SHOWN])
    return shown + (f" and {len(names) - _SHOWN} more" if len(names) > _SHOWN else "")


def _below(parents: np.ndarray, top: int) -> list[int]:
    """Joints whose chain to the root passes through ``top`` (``top`` excluded)."""
    chosen = []
    for j in range(len(parents)):
        p = parents[j]
        while p >= 0 and p != top:
            p = parents[p]
        if p == top:
            chosen.append(j)
    return chosen


def _role_names(skeleton: Skeleton) -> set[str]:
    try:
        return set(detect_roles(skeleton).index)
    except RoleError as error:
        return set(error.found)


def skeleton_differences(character: Character, skeleton: Skeleton,
                         tolerance_m: float = BONE_TOLERANCE_M) -> list[str]:
    """Every way ``skeleton`` is not the character's: roles, joints, hierarchy, channels, bone lengths
    below the pelvis (metres, at the character's scale). Empty when it fits."""
    ref = character.skeleton
    if ref.names != skeleton.names:
        reasons = []
        have, want = _role_names(skeleton), set(character.roles.index)
        for what, names in (("missing roles", [r for r in character.roles.index if r not in have]),
                            ("extra roles", sorted(have - want)),
                            ("missing joints", [n for n in ref.names if n not in skeleton.names]),
                            ("extra joints", [n for n in skeleton.names if n not in ref.names])):
            if names:
                reasons.append(f"{what}: {_listed(names)}")
        return reasons or ["the joints are in another order than the character's"]
    reasons = []
    moved = [n for n, a, b in zip(ref.names, ref.parents, skeleton.parents) if a != b]
    if moved:
        reasons.append(f"joints under another parent: {_listed(moved)}")
    rechanneled = [n for n, a, b in zip(ref.names, ref.channels, skeleton.channels) if a != b]
    if rechanneled:
        reasons.append(f"other channels on joints: {_listed(rechanneled)}")
    if moved:
        return reasons
    scale = character.metres_per_unit
    below = _below(ref.parents, character.roles["pelvis"])
    ours, theirs = ref.bone_lengths()[below] * scale, skeleton.bone_lengths()[below] * scale
    off = np.flatnonzero(np.abs(theirs - ours) > tolerance_m)
    if off.size:
        worst = off[np.argsort(-np.abs(theirs - ours)[off])]
        bones = [f"{ref.names[below[i]]} {100 * theirs[i]:.1f} cm (character {100 * ours[i]:.1f} cm)" for i in worst]
        reasons.append(f"{off.size} bone(s) differ by more than {100 * tolerance_m:g} cm: {_listed(bones)}")
    return reasons


def relative_path(folder: Path, file: Path) -> str:
    """``file`` as the project stores it: relative to ``folder``, with forward slashes."""
    return Path(os.path.relpath(Path(file).absolute(), Path(folder).absolute())).as_posix()


def unique_id(stem: str, taken: Iterable[str]) -> str:
    """``stem`` (spaces stripped), or ``stem_2``, ``stem_3``, ... when taken."""
    stem, taken = stem.strip() or "motion", set(taken)
    candidate, n = stem, 1
    while candidate in taken:
        n += 1
        candidate = f"{stem}_{n}"
    return candidate


def copy_into(folder: Path, file: Path) -> Path:
    """Copy ``file`` into ``folder/motions`` (a file with the same bytes there is reused); returns the copy."""
    target_dir = Path(folder) / MOTIONS_FOLDER
    if Path(file).absolute().parent == target_dir.absolute():
        return Path(file)
    target_dir.mkdir(parents=True, exist_ok=True)
    stem, n = Path(file).stem, 1
    target = target_dir / Path(file).name
    while target.exists() and not filecmp.cmp(target, file, shallow=False):
        n += 1
        target = target_dir / f"{stem}_{n}{Path(file).suffix}"
    if not target.exists():
        shutil.copy2(file, target)
    return target


@dataclass
class ImportResult:
    """What `import_motions` found: the clips to add, the refused files with why, reader warnings."""

    clips: list[MotionClip] = field(default_factory=list)
    errors: list[tuple[str, str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    cancelled: bool = False


def read_checked(project: Project, path: Path, character: Character | None) -> tuple[Motion, Character]:
    """Load ``path`` and check it against ``character`` (None: it defines the project's character).
    Raises BVHError for an unreadable file, ImportRefused for one that does not fit."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        motion = bvh.load(path)
    if motion.num_frames == 0:
        raise ImportRefused(path, ["the file has no frames"])
    if character is None:
        try:
            return motion, make_character(project, motion.skeleton)
        except RoleError as error:
            raise ImportRefused(path, [str(error)]) from None
    reasons = skeleton_differences(character, motion.skeleton)
    if reasons:
        raise ImportRefused(path, reasons)
    return motion, character


def import_motions(project: Project, paths: Sequence[str | Path], copy: bool = False,
                   progress: Callable[[int, Path], bool] | None = None) -> ImportResult:
    """Check every file and make a MotionClip (trim: all frames) for those that fit; nothing is added
    to the project (push `import_command`). ``copy`` copies accepted files into ``motions/``.
    ``progress(i, path)`` is called before file i; returning False stops (``cancelled``)."""
    result = ImportResult()
    try:
        character = project_character(project)
    except (ModelError, bvh.BVHError) as error:
        result.errors = [(str(p), f"the project's character cannot be read: {error}") for p in paths]
        return result
    taken = [clip.id for clip in project.motions]
    for i, path in enumerate(map(Path, paths)):
        if progress is not None and not progress(i, path):
            result.cancelled = True
            break
        try:
            motion, character = read_checked(project, path, character)
            file = copy_into(project.folder, path) if copy else path
            clip_id = unique_id(path.stem, taken)
            result.clips.append(MotionClip(id=clip_id, path=relative_path(project.folder, file),
                                           trim=(0, motion.num_frames)))
        except ImportRefused as error:
            result.errors.append((str(path), "; ".join(error.reasons)))
            continue
        except bvh.BVHError as error:
            where = "" if error.line is None else f"line {error.line}: "
            result.errors.append((str(path), where + error.message))
            continue
        except OSError as error:
            result.errors.append((str(path), f"cannot copy: {error.strerror or error}"))
            continue
        taken.append(clip_id)
        result.warnings += [f"{path.name}: {w.split(': ', 1)[-1]}" for w in motion.warnings]
    return result


def import_command(project: Project, clips: Sequence[MotionClip]) -> Command:
    """Adding the clips, as one undoable step."""
    adds = [commands.add_motion(project, clip) for clip in clips]
    if len(adds) == 1:
        return adds[0]
    return commands.Macro(f"Import {len(adds)} motions", adds)


def relocated_paths(project: Project, folder: Path) -> tuple[str | None, dict[str, str]]:
    """The skeleton path and motion paths (id -> path) as they must read once the project lives in ``folder``."""
    skeleton = project.character.skeleton
    if skeleton is not None:
        skeleton = relative_path(folder, project.path(skeleton))
    return skeleton, {clip.id: relative_path(folder, project.path(clip.path)) for clip in project.motions}
