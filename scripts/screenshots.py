"""Save a PNG of each tab of the main window on a project (the demo by default) into docs/screenshots/.

    xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python scripts/screenshots.py [PROJECT] [--out DIR]

The Motions tab shows the first action model's first example at its key pose. Then the model
editing: model-editing.png (the motion list's right-click menu on three selected motions, over the
Action models tab) and moved-files.png (a copy of the project whose motions/punch folder moved away:
the missing rows, and a model that says why it is not built). The window's settings go to a
temporary file, so the user's recent projects and layout are left alone. The pictures come
from the screen (the 3D views are GL windows a widget grab leaves blank); beside each file the
script prints how much of each 3D view's height the character's silhouette fills.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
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
        for file in model_editing(window, Path(temp), args.project, args.out):
            print(file.relative_to(ROOT) if file.is_relative_to(ROOT) else file)
        window.context.undo.set_clean()  # nothing to save: close without asking
        window.close()
    app.processEvents()
    return 0


def screen(window):
    """The window's part of the screen, the popup menus over it included."""
    from PySide6.QtGui import QGuiApplication

    frame = window.frameGeometry()
    return QGuiApplication.primaryScreen().grabWindow(0, frame.x(), frame.y(), frame.width(), frame.height())


def model_editing(window, temp: Path, project: Path, out: Path) -> list[Path]:
    """The motion list's menu on three selected motions; a project whose punch files moved away."""
    context, tree = window.context, window.motion_panel.tree
    models = context.project.action_models
    if not models:
        return []
    model = next((m for m in models if m.name == "walk"), None) or next((m for m in models if len(m.examples) >= 3),
                                                                        models[0])
    window.tabs.setCurrentWidget(window.action_tab)
    window.action_tab.models.setCurrentRow(models.index(model))
    group = tree.group_item(("action", model.name))
    rows = [group.child(i) for i in range(min(3, group.childCount()))]
    tree.setCurrentItem(rows[1])
    for row in rows:
        row.setSelected(True)
    tree.scrollToItem(rows[-1])
    settle(1200)
    point = tree.visualItemRect(rows[1]).center()
    menu = window.motion_panel.actions.menu(rows[1])
    menu.popup(tree.viewport().mapToGlobal(point))
    settle(600)
    shots = [out / "model-editing.png"]
    screen(window).save(str(shots[-1]))
    menu.close()
    moved = temp / "moved" / project.name
    shutil.copytree(project, moved, ignore=shutil.ignore_patterns("takes", "*.autosave"))
    if (moved / "motions" / "punch").is_dir():
        shutil.move(moved / "motions" / "punch", temp / "moved" / "punch")
        context.open(moved)
        window.action_tab.models.setCurrentRow(0)
        tree.scrollToItem(tree.item(models[0].examples[0], 1))
        settle(1500)
        shots.append(out / "moved-files.png")
        screen(window).save(str(shots[-1]))
    return shots


if __name__ == "__main__":
    raise SystemExit(main())
