"""The autosave side file: ``project.json.autosave`` beside ``project.json``, the unsaved document.

Written atomically (like a save) while there are unsaved edits; removed by a save. When it is newer
than project.json on opening, the editor offers to recover it.
"""
from __future__ import annotations

import json
from pathlib import Path

from .atomic import atomic_write
from .errors import ProjectError
from .project import Project
from .references import check_files
from .store import dumps, project_file, project_from_dict, project_to_dict

SUFFIX = ".autosave"


def autosave_file(folder: str | Path) -> Path:
    """``<folder>/project.json.autosave`` (``folder`` may also name the project.json)."""
    file = project_file(folder)
    return file.with_name(file.name + SUFFIX)


def write_autosave(project: Project) -> Path:
    """Write the document beside its project.json; returns the side file."""
    file = autosave_file(project.folder)
    with atomic_write(file) as out:
        out.write(dumps(project_to_dict(project)))
    return file


def newer_autosave(folder: str | Path) -> Path | None:
    """The side file when it exists and is newer than project.json (or project.json is gone)."""
    side, main = autosave_file(folder), project_file(folder)
    if not side.is_file():
        return None
    if main.is_file() and side.stat().st_mtime <= main.stat().st_mtime:
        return None
    return side


def load_autosave(folder: str | Path) -> Project:
    """The document in the side file, with its folder set; `ProjectError` naming the side file."""
    side = autosave_file(folder)
    try:
        project = project_from_dict(json.loads(side.read_text(encoding="utf-8")))
        check_files(project, side.parent.absolute())
    except OSError as error:
        raise ProjectError(f"cannot read: {error.strerror}", file=side) from None
    except json.JSONDecodeError as error:
        raise ProjectError(f"not valid JSON: {error.msg} (line {error.lineno})", file=side) from None
    except ProjectError as error:
        raise error.in_file(side) from None
    project.folder = side.parent.absolute()
    return project


def discard_autosave(folder: str | Path) -> None:
    autosave_file(folder).unlink(missing_ok=True)
