"""The Performance tab's live output: switched on by the user, one VMC bundle per displayed pose."""
from __future__ import annotations

import shutil

import numpy as np
import pytest
from PySide6.QtCore import QSettings, Qt

from studio.runtime.devices import DeviceUnavailable
from studio.runtime.timing import TickClock
from studio.ui import vmc_panel
from studio.ui.context import ProjectContext
from studio.ui.performance_tab import PerformanceTab

from vmc_receiver import Receiver, messages, rebuild, studio_joint


class FakeClock:
    now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture
def settings(tmp_path):
    return QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)


@pytest.fixture
def tab(qtbot, small_project, tmp_path, settings):
    shutil.copytree(small_project, tmp_path, dirs_exist_ok=True)  # same depth: its motion paths are relative
    context = ProjectContext()
    context.open(tmp_path)
    tab = PerformanceTab(context, settings=settings)
    qtbot.addWidget(tab)
    tab.resize(1100, 760)
    tab.show()
    qtbot.waitExposed(tab)
    tab.timer.stop()  # the test ticks by hand
    clock = FakeClock()
    tab.ticks = TickClock(clock)
    tab.ticks.tick()

    def run(n):
        for _ in range(n):
            clock.now += 1 / 60
            tab.tick()

    tab.run = run
    yield tab
    tab.vmc.stop()


def _type_port(qtbot, spin, port: int) -> None:
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, str(port))
    qtbot.keyClick(spin, Qt.Key.Key_Return)  # editingFinished


def test_switched_on_it_sends_each_displayed_pose_and_a_receiver_rebuilds_it(tab, qtbot, settings):
    receiver = Receiver()
    _type_port(qtbot, tab.vmc.port, receiver.port)
    tab.run(5)  # off: nothing goes out
    qtbot.mouseClick(tab.vmc.enabled, Qt.MouseButton.LeftButton)
    assert tab.vmc.enabled.isChecked() and tab.vmc.sender is not None
    tab.sliders.theta[0].setValue(70)
    tab.run(30)
    shown = tab.stage.figure.positions.copy()
    tab.run(2)
    assert tab.vmc.status.text.startswith(f"sending to 127.0.0.1:{receiver.port}")  # the tab refreshes it
    tab.vmc.refresh()
    assert tab.vmc.status.text == f"sending to 127.0.0.1:{receiver.port} · 32 poses"
    qtbot.mouseClick(tab.vmc.enabled, Qt.MouseButton.LeftButton)
    tab.run(10)  # off again
    datagrams = receiver.close(32)
    assert len(datagrams) == 32
    bundle = messages(datagrams[29])  # the 30th pose sent is the one the figure showed after 30 ticks
    rest = {args[0]: np.array(args[1:4]) for address, args in bundle if address == "/VMC/Ext/Bone/Pos"}
    roles = tab.context.built.character.roles
    for name, position in rebuild(bundle, rest).items():
        np.testing.assert_allclose(position * [-1, 1, 1], shown[studio_joint(roles, name)], atol=1e-4)
    assert settings.value("vmc/port", type=int) == receiver.port


def test_the_address_is_kept_for_the_next_session(tab, qtbot, settings):
    tab.vmc.host.setText("192.168.1.40")
    tab.vmc.host.editingFinished.emit()
    _type_port(qtbot, tab.vmc.port, 39600)
    panel = vmc_panel.VmcPanel(settings)
    assert (panel.host.text(), panel.port.value()) == ("192.168.1.40", 39600)
    assert panel.status.text == "off"


def test_without_python_osc_it_says_what_to_install(tab, qtbot, monkeypatch):
    def missing(*args, **kwargs):
        raise DeviceUnavailable("VMC output needs the optional package python-osc: "
                                "pip install 'handpuppet-studio[osc]'")

    monkeypatch.setattr(vmc_panel, "VmcSender", missing)
    qtbot.mouseClick(tab.vmc.enabled, Qt.MouseButton.LeftButton)
    assert not tab.vmc.enabled.isChecked() and tab.vmc.sender is None
    assert "handpuppet-studio[osc]" in tab.vmc.message.text() and tab.vmc.message.isVisible()
