"""The `studio` command: the GUI by default, headless sub-commands for scripted work."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from studio import DISTRIBUTION, __version__
from studio.bundled import demo_project


def _gui(args: argparse.Namespace) -> int:
    from studio.ui.app import run  # Qt only when the GUI is asked for

    return run(args.project or demo_project())


def _inspect(args: argparse.Namespace) -> int:
    from studio.inspect import run

    return run(args.file, as_json=args.json)


def _propose(args: argparse.Namespace) -> int:
    from studio.propose import run

    return run(args.files, as_json=args.json)


def _build(args: argparse.Namespace) -> int:
    from studio.batch import build

    return build(args.project or demo_project(), as_json=args.json)


def _install_desktop(args: argparse.Namespace) -> int:
    from studio.desktop import run

    return run(args.data_home)


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a number of frames per second > 0, got {text!r}")
    return value


def _perform(args: argparse.Namespace) -> int:
    from studio.batch import perform

    return perform(args.project, args.input, args.output, args.report, vmc=args.vmc, fps=args.fps, target=args.target)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="studio", description=__doc__)
    parser.add_argument("--version", action="version", version=f"studio {__version__} ({DISTRIBUTION})")
    sub = parser.add_subparsers(dest="command")
    gui = sub.add_parser("gui", help="open the project editor (the default)")
    gui.add_argument("project", nargs="?", type=Path, help="a project folder (default: the bundled demo)")
    gui.set_defaults(func=_gui)
    inspect = sub.add_parser("inspect", help="joints, frames, height in metres and joint roles of a BVH file")
    inspect.add_argument("file", type=Path, metavar="FILE.bvh", help="a BVH motion file")
    inspect.add_argument("--json", action="store_true", help="print JSON instead of text")
    inspect.set_defaults(func=_inspect)
    propose = sub.add_parser("propose", help="propose the examples, key poses, base feet, orientations and "
                             "time of no return of motion files")
    propose.add_argument("files", nargs="+", type=Path, metavar="FILE.bvh", help="BVH motion files")
    propose.add_argument("--json", action="store_true", help="print JSON instead of text")
    propose.set_defaults(func=_propose)
    build = sub.add_parser("build", help="build every model of a project and report on it")
    build.add_argument("project", nargs="?", type=Path, help="a project folder (default: the bundled demo)")
    build.add_argument("--json", action="store_true", help="print JSON instead of text")
    build.set_defaults(func=_build)
    perform = sub.add_parser("perform", help="re-perform a recorded hand stream or a controls file")
    perform.add_argument("project", type=Path, help="a project folder")
    perform.add_argument("--input", type=Path, required=True, help="a hand stream (Leap recording .json/.json.lz/.jsonl, "
                         "or a take's .hands.jsonl) or a controls file (JSON Lines with dt, theta, phi, t, s, execute)")
    perform.add_argument("--output", type=Path, help="write the take as BVH on the character's skeleton")
    perform.add_argument("--target", type=Path, metavar="RIG.bvh", help="write the take on this BVH file's skeleton "
                         "(mapped by joint roles: its proportions, channel orders and units, feet on the floor)")
    perform.add_argument("--fps", type=_positive, metavar="N", help="frames per second of the BVH, one frame "
                         "every 1/N s of the performance's time (default: the project's capture rate)")
    perform.add_argument("--report", action="store_true", help="print per-action counts and the path length")
    perform.add_argument("--vmc", metavar="HOST:PORT", nargs="?", const="127.0.0.1:39539",
                         help="stream the take live over the VMC protocol at its real rate (default 127.0.0.1:39539)")
    perform.set_defaults(func=_perform)
    desktop = sub.add_parser("install-desktop", help="add studio (its .desktop file and icon) to the desktop's menus")
    desktop.add_argument("--data-home", type=Path, help="where to install (default: $XDG_DATA_HOME or ~/.local/share)")
    desktop.set_defaults(func=_install_desktop)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = _parser()
    commands = {a for action in parser._subparsers._group_actions for a in action.choices}
    if not argv or (argv[0] not in commands and not argv[0].startswith("-")):
        argv.insert(0, "gui")
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except BrokenPipeError:  # stdout closed early (`studio inspect FILE | head`): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # Python's own flush at exit fails too
        return 1
