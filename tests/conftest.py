"""Shared fixtures: the real data in ../shared/data (the suite fails loudly without it)."""
from __future__ import annotations

from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"


def _data_dir() -> Path:
    if not (DATA / "README.md").is_file():
        raise RuntimeError(f"the shared data folder is missing: expected it at {DATA}")
    return DATA


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """../shared/data, or a loud failure."""
    return _data_dir()


def all_bvh_files() -> list[Path]:
    files = sorted(_data_dir().rglob("*.bvh"))
    if len(files) < 60:
        raise RuntimeError(f"expected the 68 BVH files of {DATA}, found {len(files)}")
    return files


@pytest.fixture(scope="session")
def small_project(data_dir, tmp_path_factory) -> Path:
    """A real project folder (see small_project.py), written once per session."""
    from small_project import write_small_project

    return write_small_project(data_dir, tmp_path_factory.mktemp("small_project"))


@pytest.fixture(scope="session")
def small_built(small_project):
    from studio.project import load_project

    return load_project(small_project).build()


@pytest.fixture(scope="session")
def pose_only_project(small_project, tmp_path_factory) -> Path:
    """The small project without its action models: a pose model alone, in a folder of the same depth."""
    import shutil

    from studio.project import load_project, save_project

    folder = tmp_path_factory.mktemp("pose_only")
    shutil.copytree(small_project, folder, dirs_exist_ok=True)
    project = load_project(folder)
    for spec in list(project.action_models):
        project.remove_action_model(spec.name)
    save_project(project)
    return folder
