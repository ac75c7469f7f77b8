"""The autosave side file (Qt-free): written beside project.json, newer or not, read back, removed."""
from __future__ import annotations

import os
import shutil

import pytest

from studio.project import ProjectError, load_project, project_to_dict, save_project
from studio.project.autosave import autosave_file, discard_autosave, load_autosave, newer_autosave, write_autosave


@pytest.fixture
def project(small_project, tmp_path):
    """A copy of the small project's file at the same depth (its relative motion paths still resolve)."""
    shutil.copy(small_project / "project.json", tmp_path / "project.json")
    return load_project(tmp_path)


def test_the_side_file_holds_the_unsaved_edit(project):
    project.set_key_frame("jab1", 60)
    side = write_autosave(project)
    assert side == project.folder / "project.json.autosave"
    os.utime(project.folder / "project.json", (0, 0))  # the save is older
    assert newer_autosave(project.folder) == side
    recovered = load_autosave(project.folder)
    assert recovered.motion("jab1").key_frame == 60 and recovered.folder == project.folder
    assert project_to_dict(recovered) == project_to_dict(project)
    assert load_project(project.folder).motion("jab1").key_frame == 71  # project.json untouched


def test_a_save_after_the_autosave_makes_it_stale(project):
    write_autosave(project)
    os.utime(autosave_file(project.folder), (0, 0))
    save_project(project)
    assert newer_autosave(project.folder) is None
    discard_autosave(project.folder)
    assert not autosave_file(project.folder).exists()
    discard_autosave(project.folder)  # nothing there: no error


def test_a_broken_side_file_names_itself(project):
    autosave_file(project.folder).write_text('{"schema_version": 1, "motions": 3}')
    with pytest.raises(ProjectError) as error:
        load_autosave(project.folder)
    assert error.value.file == str(autosave_file(project.folder)) and error.value.field == "motions"
