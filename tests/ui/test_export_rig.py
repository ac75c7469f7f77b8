"""The export dialog writes a recorded take on another rig: chosen as a BVH file in its Skeleton row,
the file has that rig's joints, channel orders and units; a bad rig file is said in the take panel
and writes nothing."""
from __future__ import annotations

import os

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDialogButtonBox
from test_performance_tab import manual_ticks, project_copy, tab  # noqa: F401

from studio.motion import bvh
from studio.ui.export_dialog import ExportDialog

RIG = "other-skeletons/cmu-3dsmax_131_03.bvh"


def _record(tab, qtbot) -> None:
    run = manual_ticks(tab, dt=1 / 50)
    tab.sliders.theta[0].setValue(70)
    qtbot.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    run(60)
    qtbot.mouseClick(tab.takes.record, Qt.MouseButton.LeftButton)
    tab.takes.takes.setCurrentRow(0)
    qtbot.mouseClick(tab.takes.export, Qt.MouseButton.LeftButton)


def test_a_take_exported_onto_the_3ds_max_cmu_rig(tab, qtbot, data_dir, tmp_path):
    _record(tab, qtbot)
    dialog = tab.findChild(ExportDialog)
    assert dialog.target is None and dialog.rig.placeholderText() == "the character's own"
    exported = tmp_path / "take_on_cmu.bvh"
    dialog.file.setText(str(exported))
    dialog.rig.setText(str(data_dir / RIG))
    dialog.grab().save(os.environ.get("STUDIO_SCREENSHOT_DIR", str(tmp_path)) + "/export_dialog.png")
    qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok), Qt.MouseButton.LeftButton)
    motion, rig = bvh.load(exported), bvh.load(data_dir / RIG)
    assert motion.skeleton.names == rig.skeleton.names and motion.skeleton.channels == rig.skeleton.channels
    assert motion.num_frames == 36 and motion.frame_time == pytest.approx(1 / 30)  # 1.18 s at the capture rate
    hips = motion.global_positions()[:, 0, 1] * 0.056444  # CMU units
    assert 0.8 < np.median(hips) < 1.05  # metres above the floor
    assert tab.takes.message.text().endswith(f"on the skeleton of {RIG.split('/')[-1]} (36 frames at 30 fps).")


def test_a_rig_file_without_a_body_is_said_and_writes_nothing(tab, qtbot, tmp_path):
    _record(tab, qtbot)
    dialog = tab.findChild(ExportDialog)
    nobody = tmp_path / "nobody.bvh"
    nobody.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
                      "  End Site\n  {\n    OFFSET 0 10 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.0333\n0 0 0\n")
    dialog.file.setText(str(tmp_path / "out.bvh"))
    dialog.rig.setText(str(nobody))
    qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok), Qt.MouseButton.LeftButton)
    assert not (tmp_path / "out.bvh").exists()
    assert tab.takes.message.text().startswith(f"Could not export takes/take-001.bvh: {nobody}: could not find")
