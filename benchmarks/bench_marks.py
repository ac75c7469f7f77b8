"""The mark proposer against two references of hand-set marks, and its speed.

    .venv/bin/python benchmarks/bench_marks.py [--project projects/demo] [--reference FILE] [--verbose]

References:
- **demo**: the action examples of `projects/demo` (trim, key frame, base foot, orientation; an
  "auto" orientation is the project's own estimate, the facing at the trim's first frame). The
  takes' repetition counts come from its README ("the take's 5th jab is left out", ...), in
  `DEMO_REPETITIONS`.
- **bandai**: `marks_reference.json` beside this file, marked by hand from Bandai takes (how each
  mark was decided is in the file). Only the takes the project does not use count: a take whose
  file name or bytes equal one of the project's motions is left out (and listed), so the reference
  measures the proposer on takes its rules were not tuned against, whatever the demo comes to hold
  (issue 16 made 8 of its takes demo examples or alternates).

Each reference example is compared with the proposed example that holds its key frame (else the
one overlapping it most; none: a miss on every figure). Figures per reference and per action, with
the issue's targets: key frame within ±3 frames (>= 85 %), base foot equal (>= 95 %), orientation
within 15° (>= 90 %), and, for takes that hold several repetitions, the repetitions found (the
take's count equal and a proposed trim overlapping the reference's by >= 80 %: shared frames over
the longer of the two trims; >= 90 %). Speed: proposing every file of `../shared/data/bandai`
(read, forward kinematics, proposer) per minute of capture (<= 1 s), against the named floor of
reading and forward kinematics alone. Exits 1 when a target fails.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import sys
import textwrap
import time
import warnings
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data" / "bandai"
sys.path.insert(0, str(REPO))

from studio.model.character import character_of, facing_yaw  # noqa: E402
from studio.model.proposals import propose  # noqa: E402
from studio.motion import bvh  # noqa: E402
from studio.project import load_project  # noqa: E402

KEY_FRAMES, FOOT, ORIENTATION_DEG, OVERLAP = 3, None, 15.0, 0.8
TARGETS = {"key": 0.85, "foot": 0.95, "orientation": 0.90, "repetitions": 0.90}
SECONDS_PER_MINUTE = 1.0
DEMO_REPETITIONS = {  # repetitions in each multi-strike take of the demo (projects/demo/README.md)
    "dataset-1_punch_normal_001.bvh": 5,  # 5 left jabs; the 5th is left out of the model
    "dataset-1_punch_normal_002.bvh": 5,  # 5 right straights; the 3rd is left out
    "dataset-1_kick_normal_001.bvh": 3,
    "dataset-1_slash_normal_001.bvh": 3,
    "dataset-1_slash_normal_002.bvh": 3,  # the 3rd sweep is left out: the take ends before its return step
}


def overlap(a: tuple[int, int], b: tuple[int, int]) -> float:
    """Shared frames over the longer of the two trims [start, stop)."""
    shared = max(0, min(a[1], b[1]) - max(a[0], b[0]))
    return shared / max(a[1] - a[0], b[1] - b[0])


def angle_deg(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


class Proposer:
    """Proposals per file, read once."""

    def __init__(self):
        self.cache: dict[Path, tuple] = {}

    def __call__(self, path: Path):
        if path not in self.cache:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", bvh.BVHWarning)
                motion = bvh.load(path)
            character = character_of(motion)
            self.cache[path] = (motion, character, propose(character, motion))
        return self.cache[path]


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def demo_reference(project_dir: Path) -> tuple[list[dict], dict, set[str]]:
    """The demo's action examples as reference rows, the repetition counts of its multi-strike takes, and
    what identifies the takes it uses (their file names and content digests)."""
    project = load_project(project_dir)
    used = {key for clip in project.motions for key in (Path(clip.path).name, digest(project.path(clip.path)))}
    rows = []
    for model in project.action_models:
        for clip_id in model.examples:
            clip = project.motion(clip_id)
            rows.append({"action": model.name, "path": project.path(clip.path), "trim": tuple(clip.trim),
                         "key": clip.key_frame, "base_foot": clip.base_foot, "orientation": clip.orientation,
                         "id": clip_id})
    counts = {project.path(c.path): DEMO_REPETITIONS[Path(c.path).name]
              for c in project.motions if Path(c.path).name in DEMO_REPETITIONS}
    return rows, counts, used


def file_reference(path: Path, used: set[str]) -> tuple[list[dict], dict, list[str], list[str]]:
    """The reference's rows and repetition counts over the takes not in `used` (file names and digests),
    and the takes kept and left out."""
    data = json.loads(path.read_text(encoding="utf-8"))
    rows, counts, kept, left_out = [], {}, [], []
    for take in data["takes"]:
        file = DATA / take["file"]
        if file.name in used or digest(file) in used:
            left_out.append(take["file"])
            continue
        kept.append(take["file"])
        for i, ex in enumerate(take["examples"]):
            rows.append({"action": take["action"], "path": file, "trim": tuple(ex["trim"]), "key": ex["key"],
                         "base_foot": ex["base_foot"], "orientation": ex["orientation"],
                         "id": f"{Path(take['file']).stem}#{i + 1}"})
        if take.get("repetitions"):
            counts[file] = take["repetitions"]
    return rows, counts, kept, left_out


def compare(rows: list[dict], counts: dict, proposer: Proposer, verbose: bool) -> dict[str, dict[str, list[bool]]]:
    """action -> figure -> one bool per example (per repetition for "repetitions")."""
    results: dict[str, dict[str, list[bool]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        motion, character, proposal = proposer(row["path"])
        examples = proposal.examples
        holding = [e for e in examples if e.trim.value[0] <= row["key"] < e.trim.value[1]]
        best = holding or sorted(examples, key=lambda e: -overlap(e.trim.value, row["trim"]))[:1]
        figures = results[row["action"]]
        if not best or overlap(best[0].trim.value, row["trim"]) == 0:
            for name in ("key", "foot", "orientation"):
                figures[name].append(False)
            if verbose:
                print(f"  MISS {row['id']}: no proposed example near {row['trim']}")
            continue
        p = best[0]
        orientation = row["orientation"]
        if orientation == "auto":
            orientation = np.degrees(facing_yaw(character, character.transforms(motion, [row["trim"][0]])[0][0]))
        ok = {"key": abs(p.key_frame.value - row["key"]) <= KEY_FRAMES,
              "foot": p.base_foot.value == row["base_foot"],
              "orientation": angle_deg(p.orientation.value, float(orientation)) <= ORIENTATION_DEG}
        for name, good in ok.items():
            figures[name].append(good)
        if verbose and not all(ok.values()):
            print(f"  {row['id']:24s} ref trim {row['trim']} key {row['key']} {row['base_foot']} {float(orientation):.0f}°"
                  f" | proposed {p.trim.value} key {p.key_frame.value} {p.base_foot.value} {p.orientation.value:.0f}°"
                  f"  [{' '.join(k for k, v in ok.items() if not v)}]")
    by_take = defaultdict(list)
    for row in rows:
        if row["path"] in counts:
            by_take[row["path"]].append(row)
    for path, take_rows in by_take.items():
        proposal = proposer(path)[2]
        count_ok = len(proposal.examples) == counts[path]
        for row in take_rows:
            found = count_ok and any(overlap(e.trim.value, row["trim"]) >= OVERLAP for e in proposal.examples)
            results[row["action"]]["repetitions"].append(found)
            if verbose and not found:
                print(f"  repetition {row['id']} {row['trim']}: {len(proposal.examples)} proposed of {counts[path]}, "
                      f"trims {[e.trim.value for e in proposal.examples]}")
    return results


def wrapped(head: str, names: list[str]) -> str:
    return textwrap.fill(", ".join(names) or "none", width=110, initial_indent=head,
                         subsequent_indent=" " * len(head), break_on_hyphens=False)


def report(name: str, results: dict[str, dict[str, list[bool]]], lines: Sequence[str] = ()) -> bool:
    print(f"\nreference {name}")
    for line in lines:
        print(line)
    print(f"  {'action':<12} {'examples':>8}  {'key ±3 f':>12} {'base foot':>12} {'orient 15°':>12} {'repetitions':>14}")
    passed = True
    totals: dict[str, list[bool]] = defaultdict(list)
    for action, figures in list(results.items()) + [("all", None)]:
        figures = totals if figures is None else figures
        cells = []
        for figure in ("key", "foot", "orientation", "repetitions"):
            values = figures.get(figure, [])
            if figures is not totals:
                totals[figure] += values
            if not values:
                cells.append(f"{'-':>12}")
                continue
            share = float(np.mean(values))
            good = share >= TARGETS[figure]
            passed &= good
            cells.append(f"{100 * share:5.0f}% {'PASS' if good else 'FAIL'}")
        n = len(figures.get("key", []))
        print(f"  {action:<12} {n:>8}  " + " ".join(f"{c:>12}" for c in cells[:3]) + f" {cells[3]:>14}")
    return passed


def timing() -> bool:
    files = sorted(DATA.glob("*/*.bvh"))
    start = time.perf_counter()
    seconds = 0.0
    for path in files:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", bvh.BVHWarning)
            motion = bvh.load(path)
        motion.global_positions()
        seconds += motion.num_frames * motion.frame_time
    floor = time.perf_counter() - start
    start = time.perf_counter()
    Proposer_ = Proposer()
    for path in files:
        Proposer_(path)
    total = time.perf_counter() - start
    minutes = seconds / 60
    rate = total / minutes
    good = rate <= SECONDS_PER_MINUTE
    print(f"\nproposing {len(files)} files, {minutes:.2f} min of capture: {total:.2f} s = {rate:.2f} s per minute; "
          f"floor (read + forward kinematics) {floor:.2f} s, proposer {total / floor:.2f}x the floor")
    print(f"{'PASS' if good else 'FAIL'}  proposing <= {SECONDS_PER_MINUTE:g} s per minute of capture")
    return good


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--project", type=Path, default=REPO / "projects" / "demo")
    parser.add_argument("--reference", type=Path, default=Path(__file__).with_name("marks_reference.json"))
    parser.add_argument("--verbose", action="store_true", help="list every example that misses a figure")
    args = parser.parse_args()
    proposer = Proposer()
    demo_rows, demo_counts, used = demo_reference(args.project)
    demo_takes = sorted({row["path"].name for row in demo_rows})
    name = args.project.name
    passed = report(f"demo ({name}: {len(demo_rows)} action examples on {len(demo_takes)} takes)",
                    compare(demo_rows, demo_counts, proposer, args.verbose))
    if args.reference.exists():
        rows, counts, kept, left_out = file_reference(args.reference, used)
        lines = [f"  {len(rows)} examples on the {len(kept)} of its {len(kept) + len(left_out)} takes that {name} "
                 "does not use", wrapped("  takes: ", [Path(t).stem for t in kept])]
        if left_out:
            lines.append(wrapped(f"  left out, {name} uses them: ", [Path(t).stem for t in left_out]))
        title = f"bandai ({args.reference.name}, takes {name} does not use)"
        if rows:
            passed &= report(title, compare(rows, counts, proposer, args.verbose), lines)
        else:
            print("\n".join([f"\nreference {title}"] + lines))
            print(f"FAIL  {name} uses every take of {args.reference.name}: nothing left to measure the proposer on")
            passed = False
    else:
        print(f"\nno {args.reference}: the second reference is left out")
        passed = False
    passed &= timing()
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
