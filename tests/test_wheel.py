"""The package people install: build the wheel, install it into a fresh virtual environment outside
the checkout, and run `studio --version` and `studio build` on the demo it ships.

To stay fast and offline the new environment borrows this one's installed dependencies through a
.pth file (which does not activate this checkout's editable install) and pip installs the wheel
with --no-deps; everything named `studio` it imports must come from the wheel.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

import studio

ROOT = Path(__file__).resolve().parents[1]


def _run(args, cwd, **kwargs) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=300, **kwargs)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel built from a copy of the checkout's files (git's view: tracked and not ignored), so
    nothing is written into the checkout and nothing ignored there gets in."""
    source, out = tmp_path_factory.mktemp("source"), tmp_path_factory.mktemp("dist")
    listed = _run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], ROOT).stdout
    for name in filter(None, listed.split("\0")):
        if (ROOT / name).is_file():  # a file deleted but not yet committed is listed too
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, source / name)
    result = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                   "-w", str(out), str(source)], cwd=out)
    assert result.returncode == 0, result.stderr
    (path,) = out.glob("handpuppet_studio-*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """A fresh venv with the wheel installed; returns its folder."""
    home = tmp_path_factory.mktemp("elsewhere")
    env = home / "venv"
    venv.EnvBuilder(with_pip=False).create(env)
    python = env / "bin" / "python"
    purelib = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], home)
    (Path(purelib.stdout.strip()) / "borrowed_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    result = _run([str(python), "-m", "pip", "install", "-q", "--no-deps", "--no-index", str(wheel)], home)
    assert result.returncode == 0, result.stderr
    return env


def test_the_wheel_holds_every_subpackage_the_demo_and_py_typed(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    packages = {str(p.parent.relative_to(ROOT)) for p in (ROOT / "studio").rglob("__init__.py")}
    assert packages and all(f"{package}/__init__.py" in names for package in packages), packages
    tracked = _run(["git", "ls-files", "projects/demo"], ROOT).stdout.split()
    assert len(tracked) > 40
    assert {f"studio/demo/{Path(f).relative_to('projects/demo')}" for f in tracked} <= names
    assert "studio/py.typed" in names
    metadata = zipfile.ZipFile(wheel).read(f"handpuppet_studio-{studio.__version__}.dist-info/METADATA").decode()
    assert "Name: handpuppet-studio" in metadata
    assert 'Requires-Dist: mediapipe==0.10.14; python_version < "3.13" and extra == "webcam"' in metadata


def test_the_installed_studio_reports_its_version_and_builds_its_demo(installed):
    home = installed.parent
    bin_dir = installed / "bin"
    where = _run([str(bin_dir / "python"), "-c",
                  "import studio, studio.bundled as b; print(studio.__file__); print(b.demo_project())"], home)
    module, demo = where.stdout.split()
    assert Path(module).is_relative_to(installed) and Path(demo).is_relative_to(installed), where.stdout
    assert not Path(demo).is_relative_to(ROOT)

    version = _run([str(bin_dir / "studio"), "--version"], home)
    assert version.returncode == 0 and version.stdout.strip() == f"studio {studio.__version__} (handpuppet-studio)"

    before = sorted((p.relative_to(demo), p.stat().st_mtime_ns) for p in Path(demo).rglob("*"))
    built = _run([str(bin_dir / "studio"), "build", "--json"], home)
    assert built.returncode == 0, built.stderr
    report = json.loads(built.stdout)
    assert report["pose_model"]["examples"] >= 15 and len(report["action_models"]) >= 8
    assert max(m["round_trip_max_mm"] for m in [report["pose_model"], *report["action_models"]]) < 1.0
    assert sorted((p.relative_to(demo), p.stat().st_mtime_ns) for p in Path(demo).rglob("*")) == before

    # `studio` with no argument opens the GUI on that demo (the GUI entry point itself is stubbed:
    # this environment has no display to show it on)
    gui = _run([str(bin_dir / "python"), "-c",
                "import studio.ui.app as app, studio.cli as cli\n"
                "app.run = lambda project: print(project) or 0\n"
                "raise SystemExit(cli.main([]))"], home)
    assert gui.returncode == 0 and gui.stdout.strip() == demo, gui.stderr


def test_the_installed_studio_finds_its_icon_desktop_entry_and_readme(wheel, installed):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"studio/resources/studio.svg", "studio/resources/studio.desktop"} <= names
    found = _run([str(installed / "bin" / "python"), "-c",
                  "import studio.bundled as b; print(b.resource('studio.svg')); print(b.checkout());"
                  "print(len(b.readme())); print('## The editor' in b.readme())"], installed.parent)
    icon, checkout, length, editor = found.stdout.split()
    assert Path(icon).is_relative_to(installed) and Path(icon).read_bytes() == (ROOT / "resources/studio.svg").read_bytes()
    assert checkout == "None" and int(length) > 5000 and editor == "True"  # the README, from the wheel's metadata
