"""Device picker and status: which hand device drives the performance (or the sliders), its
connection state, frames, malformed and dropped counts, and which hands are tracked."""
from __future__ import annotations

import importlib
from dataclasses import dataclass

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QComboBox,
    QFileDialog,
    QGridLayout,
    QGroupBox,
    QLabel,
    QLineEdit,
    QPushButton,
    QToolButton,
)

from studio.runtime.devices import DeviceUnavailable

from .monitors import TextLine

STATUS_COLORS = {"connected": "#60c070", "connecting": "#e0c050", "disconnected": "#e05040",
                 "stopped": "#9aa3b5", "error": "#e05040"}


@dataclass(frozen=True)
class DeviceKind:
    """A device the picker offers: its class by module and name, and what its one option is
    ("file": a recording's path, "url", "port": a UDP port, "camera": an index or a video path,
    or None)."""

    label: str
    module: str
    name: str
    option: str | None = None
    default: str = ""

    def create(self, option: str):
        """The device (not started); ValueError for a bad option, DeviceUnavailable without its package."""
        cls = getattr(importlib.import_module(self.module), self.name)
        if self.option == "port":
            try:
                return cls(port=int(option))
            except ValueError:
                raise ValueError(f"not a port number: {option!r}") from None
        if self.option == "camera":
            return cls(int(option) if option.isdigit() else option)
        return cls(option) if self.option else cls()


KINDS = [
    DeviceKind("Replay a recording", "studio.runtime.devices.replay", "ReplayDevice", "file"),
    DeviceKind("Ultraleap (WebSocket)", "studio.runtime.devices.ultraleap", "UltraleapDevice", "url",
               "ws://127.0.0.1:6437/v6.json"),
    DeviceKind("Webcam (MediaPipe)", "studio.runtime.devices.webcam", "WebcamDevice", "camera", "0"),
    DeviceKind("OSC (UDP)", "studio.runtime.devices.osc", "OscDevice", "port", "9000"),
]


def available_kinds() -> list[DeviceKind]:
    """The kinds whose module is on this install (an optional package is checked on connect)."""
    kinds = []
    for kind in KINDS:
        try:
            importlib.import_module(kind.module)
        except ImportError:
            continue
        kinds.append(kind)
    return kinds


class DevicePanel(QGroupBox):
    """Pick a device and connect; `device_changed(device or None)` when the driving device changes."""

    device_changed = Signal(object)
    calibrate_requested = Signal()

    def __init__(self, parent=None):
        super().__init__("Input", parent)
        self.kinds = available_kinds()
        self.device = None
        self.picker = QComboBox()
        self.picker.addItem("Sliders / mouse")
        for kind in self.kinds:
            self.picker.addItem(kind.label)
        self.picker.setToolTip("What drives the character: the sliders and mouse, or a hand device")
        self.option = QLineEdit()
        self.option.setToolTip("The device's address, camera or recording (its kind says which)")
        self.browse = QToolButton(text="…")
        self.browse.setToolTip("Choose a recording file to replay")
        self.connect_button = QPushButton("Connect")
        self.connect_button.setToolTip("Start or stop the chosen device")
        self.status = TextLine()  # state and tracked hands, coloured by the state
        self.counts = TextLine()  # frames, malformed, dropped
        self.message = QLabel()  # why a device could not be made (rare: a QLabel may re-layout)
        self.message.setWordWrap(True)
        self.message.setVisible(False)
        self.calibrate = QPushButton("Calibrate…")
        self.calibrate.setToolTip("Measure your hands' neutral position, reach and finger bends with the device")
        layout = QGridLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.addWidget(self.picker, 0, 0, 1, 2)
        layout.addWidget(self.connect_button, 0, 2)
        layout.addWidget(self.option, 1, 0, 1, 2)
        layout.addWidget(self.browse, 1, 2)
        layout.addWidget(self.status, 2, 0, 1, 3)
        layout.addWidget(self.counts, 3, 0, 1, 3)
        layout.addWidget(self.message, 4, 0, 1, 3)
        layout.addWidget(self.calibrate, 5, 0, 1, 3)
        self.picker.currentIndexChanged.connect(self._on_picked)
        self.browse.clicked.connect(self._on_browse)
        self.connect_button.clicked.connect(self._on_connect_clicked)
        self.calibrate.clicked.connect(self.calibrate_requested)
        self._on_picked(0)

    @property
    def kind(self) -> DeviceKind | None:
        index = self.picker.currentIndex()
        return self.kinds[index - 1] if index > 0 else None

    def select(self, label: str, option: str = "") -> None:
        """Pick a kind by label and set its option (path or URL)."""
        self.picker.setCurrentText(label)
        self.option.setText(option)

    def start(self) -> bool:
        """Connect the picked device (stopping the current one); False, with the reason shown, if it
        cannot be made. The sliders need no connection."""
        self.stop()
        kind = self.kind
        if kind is None:
            return True
        try:
            device = kind.create(self.option.text().strip())
        except (DeviceUnavailable, ValueError, OSError) as error:
            self.message.setText(f"<span style='color:#e05040'>{error}</span>")
            self.message.setVisible(True)
            return False
        self.message.setVisible(False)
        self.attach(device)
        return True

    def attach(self, device) -> None:
        """Drive the performance with a device made elsewhere (e.g. a looped replay); starts it."""
        self.stop()
        device.start()
        self.device = device
        self.connect_button.setText("Disconnect")
        self.device_changed.emit(device)

    def stop(self) -> None:
        """Stop the device (its queued frames stay drainable); the sliders drive again."""
        if self.device is None:
            return
        self.device.stop()
        self.device = None
        self.connect_button.setText("Connect")
        self.device_changed.emit(None)

    def refresh(self, tracked: dict[str, bool] | None = None) -> None:
        """Show the device's state, tracked hands and counts (attribute reads; repainted on change)."""
        device = self.device
        if device is None:
            self.status.set_text("The sliders and the selection space drive.")
            self.counts.set_text("")
            return
        state = device.status
        hands = "" if tracked is None else " · hands " + " ".join(
            f"{side[0].upper()}{'✓' if ok else '✗'}" for side, ok in tracked.items())
        self.status.set_text(f"{state}{hands}", STATUS_COLORS.get(state.split(":")[0], "#e05040"))
        self.counts.set_text(f"{device.frames} frames · {device.stats.malformed} malformed · {device.dropped} dropped")

    def _on_picked(self, index: int) -> None:
        kind = self.kind
        self.option.setVisible(bool(kind and kind.option))
        self.browse.setVisible(bool(kind and kind.option == "file"))
        self.option.setText(kind.default if kind else "")
        self.option.setPlaceholderText("recording (.json, .json.lz, .jsonl)" if kind and kind.option == "file" else "")
        self.connect_button.setEnabled(kind is not None)
        if kind is None:
            self.stop()
        self.refresh()

    def _on_browse(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Hand recording", "", "Recordings (*.json *.json.lz *.jsonl)")
        if path:
            self.option.setText(path)

    def _on_connect_clicked(self) -> None:
        if self.device is None:
            self.start()
        else:
            self.stop()
