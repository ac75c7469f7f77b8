"""Files shipped with studio, found where an installed wheel has them or where a checkout does."""
from __future__ import annotations

from importlib import metadata
from importlib.resources import files
from pathlib import Path

from studio import DISTRIBUTION


def _package() -> Path:
    return Path(str(files("studio")))


def demo_project() -> Path:
    """The bundled demo project: `studio/demo` inside an installed package (the wheel maps the
    checkout's projects/demo there), else projects/demo beside the package in a checkout."""
    package = _package()
    installed = package / "demo"
    return installed if installed.is_dir() else package.parent / "projects" / "demo"


def resource(name: str) -> Path:
    """A file of the top-level resources/ folder (the icon, the .desktop file): `studio/resources`
    inside an installed package (the wheel maps resources/ there), else resources/ in a checkout."""
    package = _package()
    installed = package / "resources" / name
    return installed if installed.is_file() else package.parent / "resources" / name


def checkout() -> Path | None:
    """The source checkout studio runs from (its pyproject.toml and README.md beside the package);
    None for an installed package."""
    root = _package().parent
    return root if (root / "pyproject.toml").is_file() and (root / "README.md").is_file() else None


def readme() -> str:
    """The README: a checkout's README.md, else the installed distribution's long description (the
    wheel's metadata carries it); "" when neither is there."""
    if checkout() is not None:
        return (checkout() / "README.md").read_text(encoding="utf-8")
    try:
        found = metadata.metadata(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return ""
    return found.get("Description") or found.get_payload() or ""
