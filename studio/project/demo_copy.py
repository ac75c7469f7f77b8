"""The bundled demo is opened as the user's own copy, so that editing, saving and recording never
write into a checkout's projects/demo (nor into an installed package, which may be read-only).
Where the bundled demo is, is `studio.bundled.demo_project`'s to say."""
from __future__ import annotations

import shutil
from pathlib import Path

from studio.bundled import demo_project

from .store import PROJECT_FILE, project_file

COPY_NAME = "demo"
"""The copy's folder in the user's data folder."""
SHIPPED = ("project.json", "README.md", "LICENSES", "motions")
"""What a copy takes from the bundled demo (not takes, autosaves or other files left in a checkout)."""


def is_bundled_demo(path: str | Path, bundled: Path | None = None) -> bool:
    """True when ``path`` (a project folder or its project.json) is the bundled demo."""
    bundled = demo_project() if bundled is None else bundled
    folder = project_file(path).parent
    try:
        return folder.resolve() == Path(bundled).resolve()
    except OSError:
        return False


def user_copy(data_folder: str | Path, bundled: Path | None = None) -> Path:
    """The user's copy of the bundled demo, ``data_folder/demo``: made on first use (copied beside,
    then renamed into place, so an interrupted copy is never taken for a project), reused after,
    with the user's edits and takes. Raises OSError when it cannot be written."""
    bundled = demo_project() if bundled is None else Path(bundled)
    target = Path(data_folder) / COPY_NAME
    if (target / PROJECT_FILE).is_file():
        return target
    partial = target.with_name(f".{COPY_NAME}.partial")
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir(parents=True)
    for name in SHIPPED:
        source = bundled / name
        if source.is_dir():
            shutil.copytree(source, partial / name)
        elif source.is_file():
            shutil.copy2(source, partial / name)
    if target.exists():  # a folder without a project.json: kept aside, nothing is lost
        n = 1
        while target.with_name(f"{COPY_NAME}.old-{n}").exists():
            n += 1
        target.rename(target.with_name(f"{COPY_NAME}.old-{n}"))
    partial.rename(target)
    return target
