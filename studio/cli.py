"""The `studio` command: the GUI by default, headless sub-commands for scripted work."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

DEMO_PROJECT = Path(__file__).resolve().parent.parent / "projects" / "demo"


def _gui(args: argparse.Namespace) -> int:
    from studio.ui.app import run  # Qt only when the GUI is asked for

    return run(args.project)


def _inspect(args: argparse.Namespace) -> int:
    from studio.inspect import run

    return run(args.file, as_json=args.json)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="studio", description=__doc__)
    sub = parser.add_subparsers(dest="command")
    gui = sub.add_parser("gui", help="open the project editor (the default)")
    gui.add_argument("project", nargs="?", type=Path, default=DEMO_PROJECT)
    gui.set_defaults(func=_gui)
    inspect = sub.add_parser("inspect", help="joints, frames, height in metres and joint roles of a BVH file")
    inspect.add_argument("file", type=Path)
    inspect.add_argument("--json", action="store_true", help="print JSON instead of text")
    inspect.set_defaults(func=_inspect)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = _parser()
    commands = {a for action in parser._subparsers._group_actions for a in action.choices}
    if not argv or (argv[0] not in commands and not argv[0].startswith("-")):
        argv.insert(0, "gui")
    args = parser.parse_args(argv)
    return args.func(args)
