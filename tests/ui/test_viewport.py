"""The GL viewport draws the character (pixel check under Xvfb)."""
import numpy as np

from studio.ui.main_window import MainWindow


def test_main_window_shows_the_average_pose(qtbot, small_project, small_built):
    window = MainWindow()
    qtbot.addWidget(window)
    window.show()
    assert window.open_project(small_project)
    qtbot.waitUntil(lambda: window.context.built is not None, timeout=30000)  # built in the background
    qtbot.waitExposed(window)
    view = window.viewport
    image = view.renderToArray((320, 320))  # (h, w, 4) BGRA
    background = np.array([38, 32, 30])  # setBackgroundColor((30, 32, 38)) in BGR
    figure_pixels = (np.abs(image[..., :3].astype(int) - background).sum(-1) > 200).sum()
    assert figure_pixels > 100  # the light bones stand out from the dark background
    average = small_built.pose.synthesize(np.zeros(small_built.pose.k)).global_positions
    np.testing.assert_allclose(window.figure.positions, average)
