"""Save a PNG of each tab of the main window on a project (the demo by default) into docs/screenshots/.

    xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python scripts/screenshots.py [PROJECT] [--out DIR]

The Motions tab shows the first action model's first example at its key pose. The window's settings
go to a temporary file, so the user's recent projects and layout are left alone. The pictures come
from the screen (the 3D views are GL windows a widget grab leaves blank); beside each file the
script prints how much of each 3D view's height the character's silhouette fills.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WIDTH, HEIGHT = 1440, 900


def settle(ms: int) -> None:
    """Let Qt run (layouts, GL paints, timers) for ``ms`` milliseconds."""
    from PySide6.QtCore import QEventLoop, QTimer

    loop = QEventLoop()
    QTimer.singleShot(ms, loop.quit)
    loop.exec()


def slug(title: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("project", nargs="?", type=Path, default=ROOT / "projects" / "demo")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "screenshots")
    args = parser.parse_args()
    os.environ.setdefault("QT_QPA_PLATFORM", "xcb")  # GL needs a real (X) display: run under xvfb-run

    from PySide6.QtCore import QSettings

    from studio.ui.app import application
    from studio.ui.main_window import MainWindow
    from studio.ui.screenshot import figure_views, grab, rect_in, silhouette_share

    app = application()
    with tempfile.TemporaryDirectory() as temp:
        window = MainWindow(QSettings(str(Path(temp) / "studio.ini"), QSettings.Format.IniFormat))
        window.resize(WIDTH, HEIGHT)
        window.show()
        window.context.open(args.project)  # no recovery question: a script must not block on a dialog
        project = window.context.project
        if project.action_models:
            window.context.select_motion(project.action_models[0].examples[0])
        args.out.mkdir(parents=True, exist_ok=True)
        for index in range(window.tabs.count()):
            window.tabs.setCurrentIndex(index)
            settle(1200)
            file = args.out / f"{slug(window.tabs.tabText(index))}.png"
            image = grab(window)
            if not image.save(str(file)):
                print(f"could not write {file}", file=sys.stderr)
                return 1
            shares = [silhouette_share(image, rect_in(window, view)) for view in figure_views(window)]
            print(file.relative_to(ROOT) if file.is_relative_to(ROOT) else file,
                  " ".join(f"{100 * share:.0f}%" for share in shares) or "")
        window.context.undo.set_clean()  # nothing to save: close without asking
        window.close()
    app.processEvents()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
