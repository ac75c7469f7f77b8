"""Help: the README's sections in the Help menu (F1 the editor's), the About box with the version and
the demo data's CC BY-NC 4.0 attribution, the window icon, and a tooltip on every control."""
from __future__ import annotations

import shutil

import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import (QAbstractButton, QAbstractItemView, QAbstractSlider, QAbstractSpinBox, QComboBox,
                               QDialogButtonBox, QGraphicsView, QHeaderView, QLineEdit, QScrollBar, QTabBar, QWidget)
from window_helpers import DEMO, dialogs, settings_file, shown, window  # noqa: F401

import studio
from studio.bundled import readme, resource
from studio.ui.calibration_dialog import CalibrationDialog
from studio.ui.export_dialog import ExportDialog
from studio.ui.help import sections

CONTROLS = (QAbstractButton, QAbstractSpinBox, QComboBox, QAbstractSlider, QLineEdit, QAbstractItemView, QGraphicsView)


def _inner(widget: QWidget) -> bool:
    """Parts of a control (a spin box's line edit, a combo's list, a tab bar's arrows, a scroll bar, a
    dock's title buttons, a dialog's standard buttons): the control's own tooltip covers them."""
    if isinstance(widget, (QScrollBar, QHeaderView)) or widget.objectName().startswith("qt_"):
        return True
    parent = widget.parentWidget()
    while parent is not None:
        if isinstance(parent, (QAbstractSpinBox, QComboBox, QTabBar, QDialogButtonBox)):
            return True
        parent = parent.parentWidget()
    return False


def _without_tooltip(root: QWidget) -> list[str]:
    return [f"{type(w).__name__} {getattr(w, 'text', lambda: '')()!r}" for w in root.findChildren(QWidget)
            if isinstance(w, CONTROLS) and not _inner(w) and not w.toolTip()]


def test_the_help_menu_holds_the_readme_sections_and_f1_opens_the_editors(qtbot, shown):
    titles = [title for title, _ in sections(readme())]
    assert "The editor" in titles and "Performing" in titles and len(titles) >= 8
    menu = shown.help.menu
    assert [a.text() for a in menu.actions() if not a.isSeparator()] == titles + ["&About studio"]
    QTest.keyClick(shown, Qt.Key.Key_F1)
    dialog = shown.help.dialogs["The editor"]
    qtbot.waitExposed(dialog)
    text = dialog.text.toPlainText()
    assert text.startswith("The editor") and "Motion list" in text and "## " not in text  # rendered Markdown


def test_the_about_box_gives_the_version_and_the_licences(qtbot, shown):
    shown.help.about.trigger()
    text = shown.help.dialogs["About studio"].text.toPlainText()
    assert f"studio {studio.__version__}" in text and "licence MIT" in text
    for library in ("PySide6-Essentials", "pyqtgraph", "numpy", "scipy", "psygnal", "PyOpenGL"):
        assert library in text
    if (DEMO / "README.md").is_file():
        assert "CC BY-NC 4.0" in text and "© 2022 Bandai Namco Research Inc." in text and "arXiv:2306.08861" in text


def test_the_window_icon_is_the_shipped_one(shown):
    assert resource("studio.svg").is_file() and not shown.windowIcon().isNull()
    assert shown.windowIcon().pixmap(64, 64).toImage().pixelColor(32, 20).alpha() == 255


def test_every_control_has_a_tooltip(qtbot, shown, tmp_path):
    if not (DEMO / "project.json").is_file():
        pytest.skip("projects/demo is not in this checkout")
    shutil.copytree(DEMO, tmp_path / "demo")
    assert shown.open_project(tmp_path / "demo")
    shown.context.select_motion("jab_1")
    for index in range(shown.tabs.count()):  # each tab builds its controls once shown
        shown.tabs.setCurrentIndex(index)
        qtbot.wait(200)
    assert _without_tooltip(shown) == []
    calibration = CalibrationDialog(shown.context, shown)
    export = ExportDialog("take-001.bvh", 30.0, shown)
    for dialog in (calibration, export):
        qtbot.addWidget(dialog)
        assert _without_tooltip(dialog) == [], type(dialog).__name__
