"""`studio install-desktop`: the shipped resources/studio.desktop and icon installed for the user,
so that the desktop's menus list studio (XDG: $XDG_DATA_HOME/applications and icons/hicolor)."""
from __future__ import annotations

import os
import re
import shutil
import sys
from pathlib import Path

from studio.bundled import resource

DESKTOP_FILE, ICON_FILE = "studio.desktop", "studio.svg"


def data_home() -> Path:
    """$XDG_DATA_HOME, else ~/.local/share."""
    return Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share")


def desktop_entry(python: str = sys.executable, icon: Path | None = None) -> str:
    """The shipped .desktop file with Exec running this studio (``python -m studio``) and, given,
    Icon the icon's absolute path."""
    lines = []
    for line in resource(DESKTOP_FILE).read_text(encoding="utf-8").splitlines():
        if line.startswith("Exec="):
            line = f"Exec={_quoted(python)} -m studio %f"
        elif line.startswith("Icon=") and icon is not None:
            line = f"Icon={icon}"
        lines.append(line)
    return "\n".join(lines) + "\n"


def _quoted(argument: str) -> str:
    """An Exec argument as the Desktop Entry spec wants it: in double quotes where it needs them,
    with ", `, $ and \\ escaped, then every backslash doubled (the string escape rule)."""
    if not re.search(r'[\s"\'\\><~|&;$*?#()`]', argument):
        return argument
    quoted = '"' + re.sub(r'(["`$\\])', r"\\\1", argument) + '"'
    return quoted.replace("\\", "\\\\")


def install(home: Path | None = None) -> list[Path]:
    """Write the icon and the .desktop file under ``home`` (default `data_home`); returns both paths."""
    home = data_home() if home is None else Path(home)
    icon = home / "icons" / "hicolor" / "scalable" / "apps" / ICON_FILE
    entry = home / "applications" / DESKTOP_FILE
    icon.parent.mkdir(parents=True, exist_ok=True)
    entry.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(resource(ICON_FILE), icon)
    entry.write_text(desktop_entry(icon=icon), encoding="utf-8")
    return [icon, entry]


def run(home: Path | None = None) -> int:
    try:
        written = install(home)
    except OSError as error:
        print(f"studio install-desktop: {error}", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0
