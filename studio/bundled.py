"""Files shipped with studio, found where an installed wheel has them or where a checkout does."""
from __future__ import annotations

from importlib.resources import files
from pathlib import Path


def demo_project() -> Path:
    """The bundled demo project: `studio/demo` inside an installed package (the wheel maps the
    checkout's projects/demo there), else projects/demo beside the package in a checkout."""
    package = Path(str(files("studio")))
    installed = package / "demo"
    return installed if installed.is_dir() else package.parent / "projects" / "demo"
