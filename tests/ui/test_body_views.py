"""The character as the animator sees it: a shaded body that fills each tab's views (measured on
screenshots), View ▸ Stick Figures, View ▸ Frame Character (F), a camera that follows a walk."""
from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from window_helpers import dialogs, open_built, settings_file, window  # noqa: F401

from studio.runtime.controller import ActionState
from studio.ui.screenshot import figure_views, grab, rect_in, silhouette_share
from studio.ui.view_actions import STICKS_KEY
from studio.ui.viewport import SkeletonView, to_gl

SHARE = 0.6  # of a view's height the character must fill


@pytest.fixture
def shown(qtbot, window, small_project):
    window.resize(1280, 800)
    window.show()
    qtbot.waitExposed(window)
    assert open_built(qtbot, window, small_project)
    qtbot.waitUntil(lambda: window.context.built is not None)
    return window


def show_tab(qtbot, window, index: int) -> list:
    """Make tab `index` current and wait until its views show their scenes (thumbnails drawn at
    their size, GL windows swapped once more); its views."""
    window.tabs.setCurrentIndex(index)
    qtbot.wait(1)  # a tab that was hidden draws its models when shown (when_shown): let it lay them out
    views = figure_views(window)
    swaps = {}
    for view in views:
        if not hasattr(view, "drawn"):
            gl = next(v for v in (window.editor.view, window.performance_tab.stage.view) if v.widget is view)
            count = swaps[id(view)] = [0]
            gl.frameSwapped.connect(lambda count=count: count.__setitem__(0, count[0] + 1))
            gl.update()
    qtbot.waitUntil(lambda: all(view.drawn if hasattr(view, "drawn") else swaps[id(view)][0] > 0
                                for view in views), timeout=20000)
    return views


def test_each_tab_shows_bodies_that_fill_their_views(qtbot, shown, tmp_path):
    window = shown
    window.context.select_motion("jab1")
    measured = {}
    for index in range(window.tabs.count()):
        views = show_tab(qtbot, window, index)
        image = grab(window)
        assert image.width() >= 1280 and image.save(str(tmp_path / f"{index}.png"))
        measured[window.tabs.tabText(index)] = [silhouette_share(image, rect_in(window, view)) for view in views]
    # one live view; 6 components and the sweep; 2 components, the sweep and the key poses; none; one
    assert [len(shares) for shares in measured.values()] == [1, 7, 4, 0, 1]
    for title, shares in measured.items():
        assert all(SHARE <= share <= 0.98 for share in shares), (title, shares)  # large, not cut off


def test_stick_figures_are_a_view_toggle_kept_in_the_settings(qtbot, shown):
    window = shown
    tab = window.performance_tab
    show_tab(qtbot, window, window.tabs.indexOf(tab))
    body = tab.stage.figure.item.instances.copy()
    window.sticks_action.trigger()
    assert tab.stage.figure.sticks and tab.stage.key_figure.sticks and window.editor.figure.sticks
    assert all(figure.sticks for _, _, row in window.pose_tab.preview.cells for figure in row.figures)
    sticks = tab.stage.figure.item.instances
    assert sticks[:, 6:8].max() < 0.3 * body[:, 6:8].max()  # thin bones and dots, no limbs
    assert len(tab.stage.figure.item.blobs) == 0  # and no contact shadow
    assert window.settings.value(STICKS_KEY, type=bool)
    window.sticks_action.trigger()
    assert not tab.stage.figure.sticks and not window.settings.value(STICKS_KEY, type=bool)
    np.testing.assert_allclose(tab.stage.figure.item.instances, body)


def wheel(delta: int) -> QWheelEvent:
    return QWheelEvent(QPointF(10, 10), QPointF(10, 10), QPoint(0, 0), QPoint(0, delta), Qt.MouseButton.NoButton,
                       Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase, False)


def test_frame_character_f_after_zooming_out(qtbot, shown):
    window = shown
    index = window.tabs.indexOf(window.performance_tab)
    views = show_tab(qtbot, window, index)
    view: SkeletonView = window.performance_tab.stage.view
    framed = view.opts["distance"]
    view.wheelEvent(wheel(-1440))  # zoomed far out, as with the mouse wheel
    assert view.opts["distance"] > 3 * framed
    show_tab(qtbot, window, index)
    assert silhouette_share(grab(window), rect_in(window, views[0])) < 0.35
    with qtbot.waitActive(window):
        window.activateWindow()
    view.widget.setFocus()
    qtbot.keyClick(view, Qt.Key.Key_F)  # the key goes to the GL window, the View menu's shortcut acts
    assert view.opts["distance"] == pytest.approx(framed, rel=0.05)
    show_tab(qtbot, window, index)
    assert silhouette_share(grab(window), rect_in(window, views[0])) >= SHARE


def test_the_camera_follows_a_walk_smoothly(qtbot, shown):
    window = shown
    tab = window.performance_tab
    show_tab(qtbot, window, window.tabs.indexOf(tab))
    tab.timer.stop()
    tab.ticks.tick = lambda: 1 / 60  # ticks of exactly one 60 Hz frame
    tab.selection.clicked.emit(0.5, 0.0)  # the walk
    tab.execute()
    centres, pelvis = [], []
    for _ in range(240):  # 4 s
        tab.tick()
        centre = tab.stage.view.opts["center"]
        centres.append((centre.x(), centre.y()))
        pelvis.append(to_gl(tab.session.output.global_positions[tab._pelvis])[:2])
        if tab.session.output.state is ActionState.IDLE and len(centres) > 60:
            break
    centres, pelvis = np.array(centres), np.array(pelvis)
    assert np.linalg.norm(pelvis[-1] - pelvis[0]) > 0.3  # the character walked
    steps = np.linalg.norm(np.diff(centres, axis=0), axis=1)
    assert steps.max() < 0.03  # no jumps: at most 3 cm a frame (1.8 m/s)
    for _ in range(60):
        tab.tick()
    centre, stage = tab.stage.view.opts["center"], tab.stage
    assert stage.key_figure.visible  # idle again: the key pose shows, the camera frames both
    between = (pelvis[-1] + to_gl(stage.key_figure.positions[tab._pelvis])[:2]) / 2
    assert np.linalg.norm(np.array([centre.x(), centre.y()]) - between) < 0.05  # it caught up
