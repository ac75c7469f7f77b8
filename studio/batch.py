"""Headless sub-commands: `studio build PROJECT` and `studio perform PROJECT --input STREAM`."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from studio.model.rig_export import retarget_take, target_rig
from studio.motion import bvh
from studio.project import load_project
from studio.runtime.controls import read_controls_jsonl
from studio.runtime.devices.replay import load_stream
from studio.runtime.devices.base import DeviceUnavailable
from studio.runtime.performer import perform_controls, perform_hands
from studio.runtime.take_quality import measure
from studio.runtime.vmc import VmcSender, parse_address, play, rig_for


def _load_built(project: Path):
    built = load_project(project).build()
    return built


def build(project: Path, as_json: bool = False) -> int:
    """Build every model and print the report; exit 1 with the reason when one cannot be built (also
    when a model is left out or built without some poses because a motion file is not found)."""
    try:
        report = _load_built(project).report()
    except (ValueError, OSError) as error:
        print(f"studio build: {error}", file=sys.stderr)
        return 1
    if as_json:
        print(json.dumps(report, indent=2))
        return 1 if report["skipped"] else 0
    print(f"character: {report['character']['joints']} joints, {report['character']['metres_per_unit']} m per unit, "
          f"{report['character']['features']} features")
    models = [("pose model", report["pose_model"])] + [(a["name"], a) for a in report["action_models"]]
    for name, model in models:
        print(f"\n{name}: {model['examples']} examples, round trip max {model['round_trip_max_mm']:.4f} mm"
              + (f", {model['dropped']} component(s) without variance dropped" if model["dropped"] else ""))
        if "fingers" in model:
            print(f"  {model['fingers']}")
        print(f"  {'':>3} {'var %':>7} {'hand DOF':<13} {'w_min':>8} {'w_max':>8} {'|dC| m':>7} {'joint m':>7}")
        for c in model["components"]:
            pc = f"PC{c['component'] + 1}"  # numbered from 1, as in the GUI's tables
            print(f"  {pc:>3} {100 * c['explained_variance']:>7.2f} {c['hand_dof'] or '-':<13} "
                  f"{c['w_min']:>8.3f} {c['w_max']:>8.3f} {c['com_shift_m']:>7.3f} {c['max_joint_shift_m']:>7.3f}")
    for name, why in report["skipped"].items():
        print(f"studio build: {name}: {why}", file=sys.stderr)
    return 1 if report["skipped"] else 0


def _is_controls_file(path: Path) -> bool:
    """A .jsonl whose first non-blank line is a JSON object with "dt" (a hand stream starts with its header)."""
    if path.suffix != ".jsonl":
        return False
    with path.open("rb") as f:  # bytes: a line that is not UTF-8 is left to the stream reader, which names it
        for line in f:
            if line.strip():
                try:
                    first = json.loads(line)
                except ValueError:
                    return False
                return isinstance(first, dict) and "dt" in first
    return False


def _stream(take, controller, address: tuple[str, int]) -> None:
    """Send the take's poses to a VMC receiver at their real rate (Ctrl+C stops it)."""
    sender = VmcSender(rig_for(controller), *address)
    sender.start()
    if sender.status.startswith("error"):
        raise ValueError(f"VMC output: {sender.status[len('error: '):]}")
    print(f"studio perform: sending {len(take)} poses to {sender.address} over VMC", file=sys.stderr)
    try:
        seconds = play(((dt, out.pose) for dt, _, out in take.steps), sender)
    except KeyboardInterrupt:
        seconds = None
    finally:
        sender.stop()
    failed = f", {sender.failed} failed" if sender.failed else ""
    took = "stopped" if seconds is None else f"in {seconds:.2f} s"
    print(f"studio perform: sent {sender.sent} bundles {took}{failed}", file=sys.stderr)


def perform(project: Path, stream: Path, output: Path | None, report: bool, vmc: str | None = None,
            fps: float | None = None, target: Path | None = None) -> int:
    """Re-perform a hand stream (a Leap recording or a take's hand stream recorded by studio) or a
    controls file; optionally write the take as BVH at `fps` (default: the project's capture rate),
    on the character's skeleton or on the `target` rig's (a BVH file), and stream it live to a VMC
    receiver at HOST:PORT."""
    try:
        if output is not None and not output.parent.is_dir():  # before the performance, not after it
            raise ValueError(f"{output}: the folder {output.parent} does not exist")
        address = None if vmc is None else parse_address(vmc)
        rig = None if target is None else target_rig(target)
        built = _load_built(project)
        controller = built.controller()
        if _is_controls_file(stream):
            take = perform_controls(controller, read_controls_jsonl(stream, built.pose.k, controller.max_phi))
            stats = None
        else:
            frames, stats = load_stream(stream)
            if not frames:
                raise ValueError(f"{stream}: no hand frames in it ({stats.malformed} of {stats.messages} "
                                 "message(s) malformed)")
            missing = _missing_hands(stream, frames)
            if missing:
                print(f"studio perform: warning: {missing}", file=sys.stderr)
            take = perform_hands(controller, frames, built.hand_driver(controller))
        motion = take.to_motion(built.character, fps or built.capture_fps) if output or report else None
        if output is not None:
            bvh.save(motion if rig is None else retarget_take(motion, built.character, rig), output)
        if address is not None:
            _stream(take, controller, address)
    except (ValueError, OSError, DeviceUnavailable) as error:
        print(f"studio perform: {_message(error)}", file=sys.stderr)
        return 1
    if not (report or output or address):
        print(f"studio perform: performed {len(take.steps)} step(s), {take.duration:.2f} s; nothing written "
              "(give --output take.bvh, --report or --vmc)", file=sys.stderr)
    if report:
        result = take.report()
        if len(take):
            result["quality"] = {key: round(value, 4) if isinstance(value, float) else value
                                 for key, value in measure(take, motion, built.character, built.features).items()}
        if stats is not None:
            result["input"] = {k: v for k, v in vars(stats).items()}
        print(json.dumps(result, indent=2))
    return 0


def _missing_hands(stream: Path, frames: list) -> str:
    """Why a hand stream cannot act (no hand at all, or never the left one, which picks and pushes the
    actions), in one line; empty when both hands appear."""
    lefts, rights = sum(f.left is not None for f in frames), sum(f.right is not None for f in frames)
    if not lefts and not rights:
        return f"{stream}: no hand in any of its {len(frames)} frame(s): the character stays in its idle pose"
    if not lefts:
        return (f"{stream}: the left hand never appears in its {len(frames)} frame(s) (the right in {rights}): "
                "no action can be played, the right hand only poses the character")
    return ""


def _message(error: Exception) -> str:
    """An error in one line: an OSError as `file: reason` (not Python's "[Errno 2] ..." form)."""
    if isinstance(error, OSError) and error.filename is not None and error.strerror:
        return f"{error.filename}: {error.strerror}"
    return str(error)
