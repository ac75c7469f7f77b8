"""The autosave side file: ``project.json.autosave`` beside ``project.json``, the unsaved document.

Written atomically (like a save) while there are unsaved edits; removed by a save. When it is newer
than project.json on opening, the editor offers to recover it.
"""
from __future__ import annotations

from pathlib import Path

from .atomic import atomic_write
from .project import Project
from .store import dumps, project_file, project_to_dict, read_project_file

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
    return read_project_file(autosave_file(folder))


def discard_autosave(folder: str | Path) -> None:
    autosave_file(folder).unlink(missing_ok=True)
