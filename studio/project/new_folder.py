"""Where a new project may go: a folder that does not exist yet (made, with its missing parents) or an
empty one; never the root of a file system, a file, a folder that holds other things, or a project
already there. Creating it is all or nothing: a folder that cannot be written leaves no new folder."""
from __future__ import annotations

import contextlib
import os
from pathlib import Path

from .errors import ProjectError
from .project import Project
from .store import PROJECT_FILE, save_project


def new_project_problem(folder: str | Path) -> str | None:
    """Why ``folder`` cannot take a new project, in words; None when it can (it is missing or empty)."""
    folder = Path(folder).expanduser().absolute()
    if folder == Path(folder.anchor):
        return f"{folder} is the root of the file system: name a folder for the project"
    if (folder / PROJECT_FILE).exists():
        return f"{folder} already holds a project: open it instead (File ▸ Open Project…)"
    if folder.exists() and not folder.is_dir():
        return f"{folder} is a file, not a folder"
    if folder.is_dir() and any(folder.iterdir()):
        return f"{folder} is not empty and holds no project: pick an empty folder or name a new one"
    existing = next(p for p in (folder, *folder.parents) if p.exists())
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        return f"{existing} cannot be written: pick a folder of yours"
    return None


def create_project(folder: str | Path) -> Project:
    """An empty project saved into ``folder`` (made if missing), or `ProjectError` saying why not:
    `new_project_problem`, or the system's reason when a folder or the file cannot be made, in
    which case every folder it made is removed again."""
    folder = Path(folder).expanduser().absolute()
    problem = new_project_problem(folder)
    if problem is not None:
        raise ProjectError(problem)
    made = [p for p in (folder, *folder.parents) if not p.exists()]
    project = Project()
    try:
        save_project(project, folder)
    except (OSError, ProjectError) as error:
        for path in made:  # deepest first
            with contextlib.suppress(OSError):
                path.rmdir()
        why = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        raise ProjectError(f"cannot create the project in {folder}: {why}") from None
    return project
