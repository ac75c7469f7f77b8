"""project.json on disk: load through migration and validation, save atomically in a diff-friendly layout."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from studio import json_reading

from . import migrations
from .atomic import atomic_write
from .errors import ProjectError
from .parts import parse
from .project import Project
from .references import check_consistency, check_files
from .values import check_nesting

PROJECT_FILE = "project.json"
_INLINE_WIDTH = 80


def project_file(path: str | Path) -> Path:
    """``path`` itself when it names a .json file, else ``path/project.json``."""
    path = Path(path)
    return path if path.suffix == ".json" and not path.is_dir() else path / PROJECT_FILE


def project_from_dict(data: Any) -> Project:
    """A project from file data of any known schema version (migrated, then checked); no folder set."""
    data = migrations.migrate(data)
    del data["schema_version"]
    project = parse(Project, data, "")
    check_consistency(project)
    return project


def project_to_dict(project: Project) -> dict[str, Any]:
    return {"schema_version": migrations.CURRENT_VERSION, **project.to_dict()}


def load_project(path: str | Path) -> Project:
    """Read a project folder (or its project.json). Raises `ProjectError` naming the file and field,
    or saying that `path` is no project folder (a file, or a folder without project.json)."""
    file = project_file(path)
    if file.name == PROJECT_FILE and not file.exists():
        if file.parent.is_file():
            raise ProjectError(f"{file.parent}: a file, not a project folder (a folder with a {PROJECT_FILE})")
        if file.parent.is_dir():
            raise ProjectError(f"{file.parent}: not a studio project folder (it has no {PROJECT_FILE})")
    return read_project_file(file)


def read_project_file(file: Path) -> Project:
    """The project in ``file`` (a project.json or its autosave), its folder set to the file's. Any
    unreadable file raises `ProjectError` naming the file, and the field or line."""
    folder = file.parent.absolute()
    try:
        data = read_json(file)
        check_nesting(data, "")
        project = project_from_dict(data)
        check_files(project, folder)
    except ProjectError as error:
        raise error.in_file(file) from None
    project.folder = folder
    return project


def read_json(file: Path) -> Any:
    """The JSON data of a UTF-8 file (`json_reading`: integers past 100 digits are LongIntegers,
    which no checker accepts); `ProjectError` for a file that cannot be read or decoded."""
    try:
        raw = file.read_bytes()
    except OSError as error:
        raise ProjectError(f"cannot read: {error.strerror}") from None
    try:
        return json_reading.loads(json_reading.decode(raw))
    except ValueError as error:
        raise ProjectError(str(error)) from None


def save_project(project: Project, path: str | Path | None = None) -> Path:
    """Write ``project`` to ``path`` (a folder or its project.json; default: the project's folder) and
    make that its folder. Refuses (before touching the disk) what `load_project` would refuse there
    (a file not found is not refused: its path is kept, and the project opens with it marked); the
    write is atomic, so a failed save leaves the old file as it was. Returns the file written."""
    if path is None and project.folder is None:
        raise ProjectError("the project has no folder yet: give save_project a path")
    file = project_file(project.folder if path is None else path)
    folder = file.parent.absolute()
    data = project_to_dict(project)
    try:
        check_files(project_from_dict(data), folder)
    except ProjectError as error:
        raise error.in_file(file) from None
    folder.mkdir(parents=True, exist_ok=True)
    with atomic_write(file) as out:
        out.write(dumps(data))
    project.folder = folder
    return file


def dumps(data: Any) -> str:
    """JSON with sorted keys, two-space indents, and short lists of scalars ([11, 52]) on one line."""
    return _format(data, "") + "\n"


def _format(value: Any, indent: str) -> str:
    inner = indent + "  "
    if isinstance(value, dict) and value:
        items = (f"{inner}{json.dumps(k)}: {_format(value[k], inner)}" for k in sorted(value))
        return "{\n" + ",\n".join(items) + "\n" + indent + "}"
    if isinstance(value, (list, tuple)) and value:
        if not any(isinstance(v, (dict, list, tuple)) for v in value):
            line = json.dumps(list(value), ensure_ascii=False)
            if len(inner) + len(line) <= _INLINE_WIDTH:
                return line
        return "[\n" + ",\n".join(inner + _format(v, inner) for v in value) + "\n" + indent + "]"
    return json.dumps(value, ensure_ascii=False, allow_nan=False)
