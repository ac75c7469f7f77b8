"""The Help menu: each section of the README in a window of its own (F1: the editor's), and the About
box with the version and the licences, the demo data's attribution among them."""
from __future__ import annotations

import platform
from importlib import metadata

from PySide6 import __version__ as pyside_version
from PySide6.QtCore import QUrl, qVersion
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QMainWindow, QTextBrowser, QVBoxLayout, QWidget

from studio import DISTRIBUTION, __doc__ as summary, __version__
from studio.bundled import checkout, demo_project, readme

F1_SECTION = "The editor"
LIBRARIES = (("PySide6-Essentials", "Qt for Python", "LGPL-3.0"), ("pyqtgraph", "plots and 3D views", "MIT"),
             ("numpy", "arrays", "BSD-3-Clause"), ("scipy", "rotations, linear algebra", "BSD-3-Clause"),
             ("psygnal", "the document's signals", "BSD-3-Clause"), ("PyOpenGL", "OpenGL", "BSD-3-Clause"))
"""The libraries studio is built on: distribution, what for, licence."""
DEMO_LICENCE = "Licence and attribution"
"""The section of the demo project's README that gives its data's licence and attribution."""


def sections(markdown: str, level: str = "## ") -> list[tuple[str, str]]:
    """(title, text) of each section of a Markdown document that starts with a ``level`` heading;
    the text holds its heading and its subsections."""
    found: list[tuple[str, list[str]]] = []
    for line in markdown.splitlines():
        if line.startswith(level):
            found.append((line[len(level):].strip(), [line]))
        elif found:
            found[-1][1].append(line)
    return [(title, "\n".join(lines).strip() + "\n") for title, lines in found]


def _version(distribution: str) -> str:
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return "not installed"


def about_markdown() -> str:
    """The About box: what studio is, its version, what it is built on and the licences."""
    rows = "\n".join(f"| {name} | {_version(name)} | {what} | {licence} |" for name, what, licence in LIBRARIES)
    demo = dict(sections((demo_project() / "README.md").read_text(encoding="utf-8"))
                if (demo_project() / "README.md").is_file() else [])
    attribution = demo.get(DEMO_LICENCE, "").split("\n", 1)[-1].strip() or "(the demo project is not installed)"
    return (f"# studio {__version__}\n\n{summary}\n\n"
            f"Distribution `{DISTRIBUTION}`, licence MIT. Python {platform.python_version()}, Qt {qVersion()}, "
            f"PySide6 {pyside_version}.\n\n"
            f"## Built on\n\n| library | version | for | licence |\n|---|---|---|---|\n{rows}\n\n"
            f"## The demo project's motion data\n\n{attribution}\n\n"
            f"The licence's full text: `{demo_project() / 'LICENSES'}`.\n")


class HelpDialog(QDialog):
    """A Markdown text (a README section, the About box) in a window of its own."""

    def __init__(self, title: str, markdown: str, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle(title)
        self.resize(760, 620)
        self.text = QTextBrowser()
        self.text.setOpenExternalLinks(True)
        self.text.setMarkdown(markdown)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.close)
        layout = QVBoxLayout(self)
        layout.addWidget(self.text)
        layout.addWidget(buttons)


class HelpMenu:
    """The window's Help menu; `dialogs` holds each opened window by title (shown again, not duplicated)."""

    def __init__(self, window: QMainWindow):
        self.window = window
        self.dialogs: dict[str, HelpDialog] = {}
        self.menu = window.menuBar().addMenu("&Help")
        for title, text in sections(readme()):
            action = self.menu.addAction(title)
            action.setToolTip(f"The README's section {title!r}")
            action.triggered.connect(lambda checked=False, t=title, m=text: self.show(t, m))
            if title == F1_SECTION:
                action.setShortcut(QKeySequence(QKeySequence.StandardKey.HelpContents))
        self.menu.addSeparator()
        self.about = self.menu.addAction("&About studio")
        self.about.triggered.connect(lambda: self.show("About studio", about_markdown()))

    def show(self, title: str, markdown: str) -> HelpDialog:
        dialog = self.dialogs.get(title)
        if dialog is None:
            dialog = self.dialogs[title] = HelpDialog(title, markdown, self.window)
            if checkout() is not None:  # the README's images (docs/screenshots) are there
                dialog.text.document().setBaseUrl(QUrl.fromLocalFile(f"{checkout()}/"))
        dialog.show()
        dialog.raise_()
        return dialog
