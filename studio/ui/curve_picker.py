"""What the timeline plots: one quantity (reach from the pelvis, height or speed) of the end
effectors the user picks (hands, feet, head, centre of mass), each in its own colour. View state:
it never touches the document."""
from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor, QIcon, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QComboBox, QHBoxLayout, QToolButton, QWidget

from studio.model.effectors import EFFECTORS, QUANTITIES

LEFT, RIGHT = (70, 215, 215), (235, 110, 205)
STYLES = {"left hand": (LEFT, Qt.PenStyle.SolidLine), "right hand": (RIGHT, Qt.PenStyle.SolidLine),
          "left foot": (LEFT, Qt.PenStyle.DashLine), "right foot": (RIGHT, Qt.PenStyle.DashLine),
          "head": ((235, 235, 240), Qt.PenStyle.SolidLine), "centre of mass": ((150, 160, 180), Qt.PenStyle.DotLine)}
"""Each effector's line: the colour says the side (cyan left, pink right), the dashes the feet;
none near the marks' colours (key pose red, trim blue, pose examples green, playhead amber)."""
SHOWN = ("left hand", "right hand", "left foot", "right foot")
QUANTITY = "reach from the pelvis"


class CurvePicker(QWidget):
    """A quantity box and a toggle per effector; changed() when either changes."""

    changed = Signal()

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.quantity_box = QComboBox()
        self.quantity_box.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
        for quantity, unit in QUANTITIES.items():
            self.quantity_box.addItem(f"{quantity} ({unit})", quantity)
        self.quantity_box.setCurrentIndex(list(QUANTITIES).index(QUANTITY))
        self.quantity_box.setToolTip("What the curves show, in the motion's local frame (its ground at "
                                     "height 0): find the key pose where a hand or foot reaches out, rises or stops")
        self.quantity_box.currentIndexChanged.connect(self.changed)
        self.buttons: dict[str, QToolButton] = {}
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(2)
        layout.addWidget(self.quantity_box)
        for name in EFFECTORS:
            button = QToolButton(text=name, checkable=True, checked=name in SHOWN, autoRaise=True)
            button.setIcon(_swatch(*STYLES[name]))
            button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
            button.setToolTip(f"Show the {name}'s curve")
            button.toggled.connect(self.changed)
            self.buttons[name] = button
            layout.addWidget(button)
        layout.addStretch(1)

    @property
    def quantity(self) -> str:
        return self.quantity_box.currentData()

    @property
    def effectors(self) -> list[str]:
        """The effectors shown, in EFFECTORS' order."""
        return [name for name, button in self.buttons.items() if button.isChecked()]


def pen(name: str, width: float = 1.5) -> QPen:
    """The line effector `name` is drawn with."""
    colour, style = STYLES[name]
    line = QPen(QColor(*colour), width, style)
    line.setCosmetic(True)
    return line


def _swatch(colour, style) -> QIcon:
    """A short line in the curve's colour and dashes, on the dark of the plot."""
    pixmap = QPixmap(22, 12)
    pixmap.fill(QColor(0, 0, 0))
    painter = QPainter(pixmap)
    painter.setPen(QPen(QColor(*colour), 2, style))
    painter.drawLine(2, 6, 20, 6)
    painter.end()
    return QIcon(pixmap)
