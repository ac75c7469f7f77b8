"""The Performance tab on a project with a pose model and no action model, and on one that does not
build: it performs the pose model, or says in one line why it cannot."""
from __future__ import annotations

import shutil

import numpy as np
import pytest
from gui_helpers import shown_performance_tab
from PySide6.QtCore import Qt

from studio.project import load_project, save_project
from studio.runtime.controller import ActionState
from studio.ui.context import ProjectContext


@pytest.fixture
def tab(qtbot):
    tab = shown_performance_tab(qtbot, ProjectContext(), (1000, 700))
    yield tab
    tab.devices.stop()


def test_a_pose_only_project_performs_with_the_sliders(tab, qtbot, pose_only_project):
    tab.context.open(pose_only_project)
    assert not tab.notice.isVisible()
    assert len(tab.sliders.theta) == tab.context.built.pose.k and tab.sliders.phi == []
    tab.timer.stop()
    tab.tick()
    before = tab.stage.figure.positions.copy()
    tab.sliders.theta[0].setValue(80)  # as the user drags it
    tab.stage.view.widget.setFocus()
    qtbot.keyClick(tab.stage.view, Qt.Key.Key_Space)  # execute: nothing to play, nothing breaks
    for _ in range(5):
        tab.tick()
    out = tab.session.output
    assert out.state is ActionState.IDLE and out.selected is None
    assert not tab.stage.key_figure.visible
    assert np.linalg.norm(tab.stage.figure.positions - before, axis=-1).max() > 0.02  # θ1 moved a joint > 2 cm
    assert tab.monitors.action.text == "—  (selected: no action model)"


def test_a_project_that_does_not_build_says_why_and_hides_the_last_character(tab, small_project, tmp_path):
    tab.context.open(small_project)
    tab.tick()
    assert tab.stage.figure.visible
    shutil.copytree(small_project, tmp_path, dirs_exist_ok=True)  # the same depth: relative motion paths
    project = load_project(tmp_path)
    while len(project.pose_model.examples) > 1:
        project.remove_pose_example(0)
    save_project(project)
    tab.context.open(tmp_path)
    assert tab.session is None and tab.notice.isVisible()
    assert tab.notice.text == "Cannot perform: pose model: needs at least 2 example poses, has 1"
    assert not tab.stage.figure.visible and not tab.stage.key_figure.visible
    tab.tick()  # the timer keeps running: nothing to step
    assert tab.session is None
