"""Live output over the VMC protocol: on/off, the receiver's host and port, and how sending goes.

The panel owns the `studio.runtime.vmc.VmcSender`; the tab hands it each displayed pose. The
address is the user's (kept in QSettings, never in a project); the stream starts off.
"""
from __future__ import annotations

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QCheckBox, QGridLayout, QGroupBox, QLabel, QLineEdit, QSpinBox

from studio.runtime.devices import DeviceUnavailable
from studio.runtime.vmc import DEFAULT_HOST, DEFAULT_PORT, VmcSender, rig_for

from .monitors import TextLine

HOST_KEY, PORT_KEY = "vmc/host", "vmc/port"


class VmcPanel(QGroupBox):
    """Send the performance to a VMC receiver (VSeeFace, Warudo, Blender's VMC4B, Unity's EVMC4U)."""

    def __init__(self, settings: QSettings | None = None, parent=None):
        super().__init__("Live output (VMC)", parent)
        self.settings = settings
        self.sender: VmcSender | None = None
        self.controller = None
        self.enabled = QCheckBox("Send to")
        self.enabled.setToolTip("Stream every displayed pose over the VMC protocol (OSC over UDP)")
        self.host = QLineEdit(str(self._setting(HOST_KEY, DEFAULT_HOST)))
        self.host.setToolTip("The receiver's machine: 127.0.0.1 for this one, or its name or IP address")
        self.port = QSpinBox(minimum=1, maximum=65535, value=int(self._setting(PORT_KEY, DEFAULT_PORT)))
        self.port.setToolTip("The receiver's UDP port (39539 is the VMC protocol's usual one)")
        self.status = TextLine()
        self.message = QLabel()  # why the stream cannot start (a missing package)
        self.message.setWordWrap(True)
        self.message.setVisible(False)
        layout = QGridLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.addWidget(self.enabled, 0, 0)
        layout.addWidget(self.host, 0, 1)
        layout.addWidget(self.port, 0, 2)
        layout.addWidget(self.status, 1, 0, 1, 3)
        layout.addWidget(self.message, 2, 0, 1, 3)
        self.enabled.toggled.connect(self._restart)
        self.host.editingFinished.connect(self._on_address_edited)
        self.port.editingFinished.connect(self._on_address_edited)
        self.refresh()

    def _setting(self, key: str, default):
        return default if self.settings is None else self.settings.value(key, default)

    def set_controller(self, controller) -> None:
        """The performance's controller (its character and pose model make the humanoid); a
        running stream goes on with the new one."""
        self.controller = controller
        if self.enabled.isChecked():
            self._restart()

    def send(self, pose) -> None:
        """Send one displayed pose, when the stream is on."""
        if self.sender is not None:
            self.sender.send(pose)

    def stop(self) -> None:
        if self.sender is not None:
            self.sender.stop()
        self.sender = None

    def refresh(self) -> None:
        """Show where the stream goes and how many bundles went out (attribute reads)."""
        sender = self.sender
        if sender is None:
            waiting = self.enabled.isChecked() and self.controller is None
            self.status.set_text("waiting for the models" if waiting else "off", "#9aa3b5")
        elif sender.status.startswith("error"):
            self.status.set_text(f"{sender.status} · {sender.sent} sent, {sender.failed} failed", "#e05040")
        else:
            self.status.set_text(f"sending to {sender.address} · {sender.sent} poses", "#60c070")

    def _restart(self) -> None:
        self.stop()
        if self.enabled.isChecked() and self.controller is not None:
            try:
                self.sender = VmcSender(rig_for(self.controller), *self._address())
            except DeviceUnavailable as error:
                self.message.setText(f"<span style='color:#e05040'>{error}</span>")
                self.message.setVisible(True)
                self.enabled.blockSignals(True)
                self.enabled.setChecked(False)
                self.enabled.blockSignals(False)
            else:
                self.message.setVisible(False)
                self.sender.start()
        self.refresh()

    def _address(self) -> tuple[str, int]:
        return self.host.text().strip() or DEFAULT_HOST, self.port.value()

    def _on_address_edited(self) -> None:
        host, port = self._address()
        if self.settings is not None:
            self.settings.setValue(HOST_KEY, host)
            self.settings.setValue(PORT_KEY, port)
        if self.sender is not None and (self.sender.host, self.sender.port) != (host, port):
            self._restart()
