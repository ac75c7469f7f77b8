"""Import example motions: check each BVH file against the project's character, make its MotionClip.

A file fits the character (fitting.py) when its skeleton is the character's, or when every role the
method uses is found in it and its body is alike (no leg or spine bone more than 10 % longer or
shorter relative to the leg length): then it is mapped onto the character by its roles, and
`FileCheck.fit` holds the mapping (role by role, and the joints left out) for the import dialog.
Otherwise it is refused (`ImportRefused`, with every reason). Role overrides for a file (the artist's
fix, role -> joint name) go into its clip's `joint_roles`. The first file imported into a project
with no skeleton and no motions becomes the character.

    result = import_motions(project, paths, copy=False)
    stack.push(import_command(project, result.clips))      # one undoable step
    for path, message in result.errors: ...
"""
from __future__ import annotations

import filecmp
import os
import shutil
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from studio.model.character import Character
from studio.model.pca import ModelError
from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.roles import RoleError

from . import commands
from .build import make_character, project_character
from .commands import Command
from .fitting import Fit, fit
from .parts import MotionClip
from .project import Project

MOTIONS_FOLDER = "motions"
"""Where imported files are copied inside the project folder, when copying is asked for."""


class ImportRefused(ValueError):
    """A motion file that does not fit the project; ``reasons`` says every way it does not."""

    def __init__(self, path: str | Path, reasons: Sequence[str], fit: Fit | None = None,
                 joints: Sequence[str] = ()) -> None:
        self.path, self.reasons, self.fit, self.joints = str(path), list(reasons), fit, list(joints)
        super().__init__(f"{self.path}: " + "; ".join(self.reasons))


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
class FileCheck:
    """One file as checked: its clip (None when refused, with `reason`), how it fits the character
    (`fit.mapping` None on the character's own skeleton), and its joint names (for a role fix)."""

    path: str
    clip: MotionClip | None = None
    reason: str = ""
    fit: Fit | None = None
    joints: list[str] = field(default_factory=list)


@dataclass
class ImportResult:
    """What `import_motions` found: the clips to add, the refused files with why, reader warnings,
    and every file's check."""

    clips: list[MotionClip] = field(default_factory=list)
    errors: list[tuple[str, str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    cancelled: bool = False
    checks: list[FileCheck] = field(default_factory=list)


def read_checked(project: Project, path: Path, character: Character | None,
                 overrides: dict[str, str] | None = None) -> tuple[Motion, Character, Fit]:
    """Load ``path`` and check it against ``character`` (None: it defines the project's character),
    its roles overridden by ``overrides`` (role -> joint name). Raises BVHError for an unreadable
    file, ImportRefused for one that does not fit."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        motion = bvh.load(path)
    if motion.num_frames == 0:
        raise ImportRefused(path, ["the file has no frames"])
    if character is None:
        try:
            return motion, make_character(project, motion), Fit()
        except RoleError as error:
            raise ImportRefused(path, [str(error)]) from None
    result = fit(character, motion, overrides)
    if not result.fits:
        raise ImportRefused(path, result.reasons, result, motion.skeleton.names)
    return motion, character, result


def import_motions(project: Project, paths: Sequence[str | Path], copy: bool = False,
                   progress: Callable[[int, Path], bool] | None = None,
                   overrides: Mapping[str, dict[str, str]] | None = None) -> ImportResult:
    """Check every file and make a MotionClip (trim: all frames) for those that fit; nothing is added
    to the project (push `import_command`). ``copy`` copies accepted files into ``motions/``.
    ``progress(i, path)`` is called before file i; returning False stops (``cancelled``).
    ``overrides``: str(path) -> {role: joint name}, the roles the artist fixed in that file."""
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
        roles = dict((overrides or {}).get(str(path), {}))
        try:
            motion, character, how = read_checked(project, path, character, roles)
            file = copy_into(project.folder, path) if copy else path
            clip_id = unique_id(path.stem, taken)
            clip = MotionClip(id=clip_id, path=relative_path(project.folder, file), trim=(0, motion.num_frames),
                              joint_roles=roles)
        except ImportRefused as error:
            message = "; ".join(error.reasons)
            result.errors.append((str(path), message))
            result.checks.append(FileCheck(str(path), None, message, error.fit, error.joints))
            continue
        except bvh.BVHError as error:
            where = "" if error.line is None else f"line {error.line}: "
            result.errors.append((str(path), where + error.message))
            result.checks.append(FileCheck(str(path), None, where + error.message))
            continue
        except OSError as error:
            result.errors.append((str(path), f"cannot copy: {error.strerror or error}"))
            result.checks.append(FileCheck(str(path), None, f"cannot copy: {error.strerror or error}"))
            continue
        taken.append(clip_id)
        result.clips.append(clip)
        result.checks.append(FileCheck(str(path), clip, "", how, list(motion.skeleton.names)))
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
