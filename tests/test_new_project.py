"""Where File ▸ New Project may create a project (Qt-free): a missing folder is made with its
parents, an empty one is used; the root, a file, a folder of other things, a project already there
and a place that cannot be written are refused in words, and a failed creation leaves nothing."""
from __future__ import annotations

from pathlib import Path

import pytest

from studio.project import ProjectError, load_project
from studio.project.new_folder import create_project, new_project_problem


def test_a_missing_folder_is_made_with_its_parents(tmp_path):
    folder = tmp_path / "shows" / "puppet"
    assert new_project_problem(folder) is None
    project = create_project(folder)
    assert project.folder == folder and load_project(folder).motions == []
    assert sorted(p.name for p in folder.iterdir()) == ["project.json"]


def test_an_empty_folder_is_used(tmp_path):
    assert create_project(tmp_path).folder == tmp_path


@pytest.mark.parametrize("case, words", [
    ("root", "is the root of the file system"),
    ("file", "is a file, not a folder"),
    ("busy", "is not empty and holds no project"),
    ("project", "already holds a project: open it instead"),
])
def test_refused_folders_say_why_and_nothing_is_written(tmp_path, case, words):
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    (tmp_path / "file").write_text("a file")
    create_project(tmp_path / "project")
    folder = {"root": Path("/"), "file": tmp_path / "file", "busy": tmp_path / "busy",
              "project": tmp_path / "project"}[case]
    before = sorted(str(p) for p in tmp_path.rglob("*"))
    assert words in new_project_problem(folder)
    with pytest.raises(ProjectError, match=words):
        create_project(folder)
    assert sorted(str(p) for p in tmp_path.rglob("*")) == before


def test_a_place_that_cannot_be_written_is_refused_in_words():
    """/proc takes no new folders, even from root: the system's reason, and no folder left."""
    with pytest.raises(ProjectError, match="cannot create the project in /proc/studio-test/new: "):
        create_project(Path("/proc/studio-test/new"))
    assert not Path("/proc/studio-test").exists()


def test_a_save_that_fails_removes_the_folders_it_made(tmp_path, monkeypatch):
    """The folders are made, then project.json cannot be written (a full disk): both go again."""
    import errno

    from studio.project import new_folder, save_project

    def full(project, folder):
        Path(folder).mkdir(parents=True)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(new_folder, "save_project", full)
    with pytest.raises(ProjectError, match="No space left on device"):
        create_project(tmp_path / "a" / "b")
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(new_folder, "save_project", save_project)
    assert create_project(tmp_path / "a" / "b").folder == tmp_path / "a" / "b"
