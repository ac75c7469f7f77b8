"""Takes as the next tool sees them: every action of a project performed from idle, through the
action and back to idle, exported as BVH and read back, measured as an animator would in Blender.

    .venv/bin/python benchmarks/bench_takes.py [--project projects/demo | --cmu] [--fps 30] [--actions jab walk]

--cmu: the CMU-skeleton project of tests/cmu_project.py (Xia walks, CMU 01_01 and 131_03 hops: capture
the demo does not use, on other skeletons), written into a temporary folder.

Per action: φ = 0 and the 8 corners of [-1, 1]³ (as many φ as the model has), each stepped at
60 Hz and at display-like jittered dt (uniform 8–40 ms, seeded), 0.5 s idle, the action played
through (the fallback's execute), back to idle and 0.5 s more; each take exported at --fps, saved
and read back. The worst of the 18 takes per figure (studio.runtime.take_quality):

| figure | target |
|---|---|
| duration error: the file's (frames − 1) / fps against the performance's time, in frames | ≤ 1 |
| fastest joint in the take / fastest joint in the examples (the source capture, m/s) | ≤ 1.2 |
| the base foot's slide: the longest a heel or toe moves within one planted run (cm) | ≤ 1 |
| IK miss: the largest distance between an ankle target and the ankle reached (mm) | ≤ 1 |

The peer is the source capture itself: its fastest joint, and its base foot's slide within the
runs the contact detector (model.contacts) finds planted in it. Also counted, with no target: how
often a planted foot lets go in a take (take_quality.lifts; the most of its takes) against how often
one lifts in an example (the most of its examples). Exits 1 when a target fails.
"""
from __future__ import annotations

import argparse
import itertools
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from studio.model.contacts import CONTACT_POINTS, detect_contacts  # noqa: E402
from studio.motion import bvh  # noqa: E402
from studio.project import load_project  # noqa: E402
from studio.project.build import example_frames  # noqa: E402
from studio.runtime.controller import ActionState  # noqa: E402
from studio.runtime.controls import Controls  # noqa: E402
from studio.runtime.take import Take  # noqa: E402
from studio.runtime.take_quality import joint_speeds, lifts, measure, slide  # noqa: E402

TARGETS = {"duration_error_frames": 1.0, "speed_ratio": 1.2, "slide_cm": 1.0, "ik_miss_mm": 1.0}
IDLE_S, LIMIT_S = 0.5, 30.0


def perform_through(built, position, phi, dts) -> Take:
    """Idle, execute, until idle again, IDLE_S more: one take (dts: an endless dt iterator)."""
    controller, take = built.controller(), Take()
    elapsed, executed, after = 0.0, False, None
    for i, dt in enumerate(dts):
        dt = dt if i else 0.0
        elapsed += dt
        go = not executed and elapsed >= IDLE_S
        executed |= go
        controls = Controls(np.zeros(built.pose.k), phi, 0.0, position, execute=go)
        out = controller.step(controls, dt)
        take.record(dt, controls, out)
        if executed and after is None and out.state is ActionState.IDLE:
            after = elapsed
        if (after is not None and elapsed - after >= IDLE_S) or elapsed > LIMIT_S:
            return take
    return take


def regular(dt):
    return itertools.repeat(dt)


def jittered(seed):
    rng = np.random.default_rng(seed)
    while True:
        yield float(rng.uniform(0.008, 0.040))


def capture_figures(project, built, name) -> tuple[float, float, str, int]:
    """The source capture's fastest joint (m/s), its base foot's slide (cm), the base foot, the most
    lifts of a foot in one example: each example read as the build reads it (on the character, in
    its local frame on the character's floor)."""
    spec = project.action_model(name)
    joints = built.features.contact_joints
    fastest, slid, lifted = 0.0, 0.0, 0
    base = project.motion(spec.examples[0]).base_foot
    for clip_id in spec.examples:
        positions, _, _, frame_time = example_frames(project, built.character, clip_id)
        fastest = max(fastest, float(joint_speeds(positions, frame_time).max()))
        contacts = detect_contacts(positions[:, joints], frame_time, built.features.floor)
        lifted = max(lifted, lifts(contacts))
        side = project.motion(clip_id).base_foot[0]
        points = [k for k, point in enumerate(CONTACT_POINTS) if point[-1] == side]
        slid = max([slid] + [slide(positions[:, joints[k]], contacts[:, k]) for k in points])
    return fastest, 100.0 * slid, base, lifted


def bench_action(project, built, name, fps, folder) -> dict:
    model = built.action(name)
    position = np.array(project.action_model(name).position)
    fastest, capture_slide, base, capture_lifts = capture_figures(project, built, name)
    corners = [np.zeros(model.n_phi)] + sorted({c[: model.n_phi] for c in itertools.product((-1.0, 1.0), repeat=3)})
    worst = {"duration_error_frames": 0.0, "fastest_joint_m_s": 0.0, "slide_cm": 0.0, "ik_miss_mm": 0.0,
             "both_feet_slide_cm": 0.0, "pin_releases": 0}
    runs = 0
    for phi in corners:
        for dts in (regular(1 / 60), jittered(runs)):
            take = perform_through(built, position, np.array(phi), dts)
            path = folder / f"{name}-{runs}.bvh"
            bvh.save(take.to_motion(built.character, fps), path)
            motion = bvh.load(path)
            figures = measure(take, motion, built.character, built.features, base)
            both = measure(take, motion, built.character, built.features)["slide_cm"]
            for key in ("duration_error_frames", "fastest_joint_m_s", "slide_cm", "ik_miss_mm", "pin_releases"):
                worst[key] = max(worst[key], figures[key])
            worst["both_feet_slide_cm"] = max(worst["both_feet_slide_cm"], both)
            runs += 1
    return {"action": name, "runs": runs, "examples_fastest_m_s": fastest, "capture_slide_cm": capture_slide,
            "capture_lifts": capture_lifts,
            "speed_ratio": worst["fastest_joint_m_s"] / fastest, **worst}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--project", type=Path, default=REPO / "projects" / "demo")
    which.add_argument("--cmu", action="store_true", help="the CMU-skeleton project of tests/cmu_project.py")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--actions", nargs="*", help="action model names (default: all)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if args.cmu:
            sys.path.insert(0, str(REPO / "tests"))
            from cmu_project import write_cmu_project
            args.project = write_cmu_project(REPO.parent / "shared" / "data", Path(tmp) / "cmu")
        return bench(args, load_project(args.project), Path(tmp))


def bench(args, project, folder: Path) -> int:
    built = project.build()
    names = args.actions or [a.name for a in built.actions]
    start = time.perf_counter()
    header = (f"{'action':11s} {'runs':>4s} {'dur err fr':>10s} {'fastest m/s':>11s} {'examples':>8s} "
              f"{'ratio':>6s} {'slide cm':>8s} {'both ft':>7s} {'IK mm':>6s} {'capture slide':>13s} "
              f"{'lifts':>5s} {'capture':>7s}  verdict")
    print(f"project {args.project.name}: {len(names)} actions, exported at {args.fps:g} fps; targets: duration "
          f"error <= 1 frame, fastest/examples <= 1.2, base-foot slide <= 1 cm, IK miss <= 1 mm")
    print(header)
    print("-" * len(header))
    failed = False
    for name in names:
        row = bench_action(project, built, name, args.fps, folder)
        verdicts = [("duration", row["duration_error_frames"] <= TARGETS["duration_error_frames"]),
                    ("speed", row["speed_ratio"] <= TARGETS["speed_ratio"]),
                    ("slide", row["slide_cm"] <= TARGETS["slide_cm"]),
                    ("IK", row["ik_miss_mm"] <= TARGETS["ik_miss_mm"])]
        failed |= not all(ok for _, ok in verdicts)
        verdict = " ".join(f"{'PASS' if ok else 'FAIL'}:{what}" for what, ok in verdicts)
        print(f"{name:11s} {row['runs']:>4d} {row['duration_error_frames']:>10.2f} "
              f"{row['fastest_joint_m_s']:>11.2f} {row['examples_fastest_m_s']:>8.2f} {row['speed_ratio']:>6.2f} "
              f"{row['slide_cm']:>8.2f} {row['both_feet_slide_cm']:>7.2f} {row['ik_miss_mm']:>6.2f} "
              f"{row['capture_slide_cm']:>13.2f} {row['pin_releases']:>5d} {row['capture_lifts']:>7d}  {verdict}",
              flush=True)
    print(f"({time.perf_counter() - start:.0f} s; 'both ft': the slide of either foot; 'capture slide': the source "
          f"capture's base foot within its own detected planted runs; 'lifts': a planted foot letting go in a take, "
          f"'capture': a foot lifting in an example)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
