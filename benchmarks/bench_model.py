"""Per-call cost of pose synthesis and of one full performance step, against named references.

    .venv/bin/python benchmarks/bench_model.py [--project PROJECT] [--calls 3000] [--steps 20000] \
        [--peer-tree DIR [--peer-rounds 4]]

- synthesize: θ -> Eq. 3 -> Eq. 2 -> feature vector -> two-bone leg IK -> FK (studio's
  PoseModel.synthesize), median and p99 per call; target median <= 0.5 ms, p99 <= 1 ms. The peer is
  fairmotion's forward kinematics of one pose of the same skeleton (`Pose.to_matrix(local=False)`,
  FK only: no PCA, no IK), printed with the ratio.
- step: one device sample -> calibration, moving average, dead zone -> θ, φ, t, s -> controller
  (foot lock, blend limit, reach) -> feature vector -> IK -> FK, median and p99; targets (issue 15)
  median <= 0.3 ms, p99 <= 1 ms, against the 8.3 ms a 120 Hz device frame leaves; "flat in take
  length": the median of the last 1,000 steps of a --steps long take is compared with the first
  1,000. Its peers, in the same run: fairmotion's FK of one pose (the step's median in those
  units), and with --peer-tree DIR the same step of another studio checkout (e.g. `git archive
  75b6e53 | tar -x -C DIR`, the step issue 15 measured), on the same project and recording: then
  both sides' step figures come from --peer-rounds rounds of subprocesses taken in turn, one per
  side and round, as ratios (overall and per round). Each side runs the take once first (the
  models' caches warm, as in a performance that has met those φ); this process's own first pass
  is timed too and printed (a φ cell met first costs one duration, a few ms, which a live session
works out ahead on a thread: runtime.warming).
synthesize runs --rounds times over the same θ and the fastest round is reported (the first one
warms up caches and the CPU clock). Exits 1 when a target fails. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data"
sys.path.insert(0, os.environ.get("BENCH_MODEL_TREE", str(REPO)))  # a --peer-tree run imports that checkout

from studio.project import load_project  # noqa: E402
from studio.runtime.leap import read_recording  # noqa: E402

TARGETS = {"synth_median": 0.5, "synth_p99": 1.0, "step_median": 0.3, "step_p99": 1.0, "flat": 1.25}


def _timed(calls) -> np.ndarray:
    """(n, 2) ms each call took: wall clock, and this thread's CPU time (on a shared machine the
    wall clock also counts the waits while other processes run)."""
    times = []
    for call in calls:
        start, cpu = time.perf_counter(), time.thread_time()
        call()
        times.append((time.perf_counter() - start, time.thread_time() - cpu))
    return np.array(times) * 1000.0


def _fairmotion_fk(calls: int):
    try:
        from fairmotion.data import bvh as fairmotion_bvh
    except ImportError:
        return None
    pose = fairmotion_bvh.load(str(DATA / "bandai/pose/dataset-1_bow_normal_001.bvh")).poses[0]
    return _timed([lambda: pose.to_matrix(local=False)] * calls)[:, 0]


def _stepper(built):
    """step(i): device sample i of the looped three-claps recording -> pose, on one controller."""
    frames, _ = read_recording(DATA / "hands/leapjs-playback/three-claps.json")
    span = frames[-1].timestamp - frames[0].timestamp + 0.01
    controller = built.controller()
    driver = built.hand_driver(controller)

    def step(i: int):
        frame = frames[i % len(frames)]
        sample = type(frame)(frame.timestamp + (i // len(frames)) * span, frame.left, frame.right)
        driver.feed(sample)
        controller.step(driver.controls(), 1 / 110)

    return step


def _step_times(built, first: int, steps: int) -> np.ndarray:
    """ms per step of samples first.. first + steps on a new controller, after one untimed pass
    over them (the models' caches warm, as in a running performance)."""
    warm = _stepper(built)
    for i in range(first, first + steps):
        warm(i)
    step = _stepper(built)
    return _timed([lambda i=i: step(i) for i in range(first, first + steps)])


def _steps_of(tree: Path, project: Path, steps: int) -> np.ndarray:
    """(steps, 2) ms per step, wall and CPU, of the take timed with the studio of `tree`, in a
    subprocess of its own (_step_times, from the take's start)."""
    env = dict(os.environ, BENCH_MODEL_TREE=str(tree.resolve()))
    command = [sys.executable, __file__, "--project", str(project), "--steps", str(steps), "--steps-only"]
    out = subprocess.run(command, env=env, check=True, capture_output=True, text=True).stdout
    return np.array(json.loads(out.splitlines()[-1]))


def _alternated(trees: tuple[Path, Path], project: Path, steps: int, rounds: int) -> list[list[np.ndarray]]:
    """Per tree, its take timed `rounds` times, the two trees taking turns (each round's order
    the other way round from the last): both measured alike, each in a fresh process busy from its
    start, under the same load. In one process interleaved with the other's subprocess, a side
    that waited steps up to 1.4x slower for a while after (this machine's virtual CPUs: 1,000
    steps after a 3 s sleep 0.41-0.48 ms median, back to back 0.29-0.32 ms)."""
    runs: list[list[np.ndarray]] = [[], []]
    for r in range(rounds):
        for k in ((0, 1) if r % 2 == 0 else (1, 0)):
            runs[k].append(_steps_of(trees[k], project, steps))
    return runs


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--project", type=Path, default=REPO / "projects" / "demo")
    parser.add_argument("--calls", type=int, default=3000)
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--rounds", type=int, default=3, help="synthesize rounds; the fastest is kept")
    parser.add_argument("--peer-tree", type=Path, help="another studio checkout whose step is timed too")
    parser.add_argument("--peer-rounds", type=int, default=4, help="with --peer-tree: rounds each side is timed")
    parser.add_argument("--steps-only", action="store_true", help=argparse.SUPPRESS)  # a --peer-tree subprocess
    args = parser.parse_args()
    built = load_project(args.project).build()
    if args.steps_only:
        print(json.dumps(_step_times(built, 0, args.steps).tolist()))
        return 0
    rng = np.random.default_rng(0)
    thetas = rng.uniform(-1, 1, (args.calls, built.pose.k))
    rounds = [_timed([lambda th=th: built.pose.synthesize(th) for th in thetas])[:, 0] for _ in range(args.rounds)]
    synth = min(rounds, key=np.median)  # the first round also warms caches up
    peer = _fairmotion_fk(args.calls)

    warm = _stepper(built)  # one pass over the take with the caches cold, then the take timed again on a new controller
    cold = _timed([lambda i=i: warm(i) for i in range(args.steps)])[:, 0]
    if args.peer_tree:  # both sides alike, in alternating subprocesses
        ours, theirs = _alternated((Path(os.environ.get("BENCH_MODEL_TREE", REPO)), args.peer_tree), args.project,
                                   args.steps, args.peer_rounds)
        rounds_ratio = [np.median(a[:, 0]) / np.median(b[:, 0]) for a, b in zip(ours, theirs)]
        steps, cpu = np.concatenate(ours).T
        peer_steps, peer_cpu = np.concatenate(theirs).T
        takes = [a[:, 0] for a in ours]
    else:
        step = _stepper(built)
        steps, cpu = _timed([lambda i=i: step(i) for i in range(args.steps)]).T
        peer_steps = peer_cpu = None
        takes = [steps]

    def row(name, ms, cpu=None):
        print(f"{name:<34} median {np.median(ms):7.3f} ms   p99 {np.percentile(ms, 99):7.3f} ms" +
              (f"   (CPU time median {np.median(cpu):.3f}, p99 {np.percentile(cpu, 99):.3f})" if cpu is not None else ""))

    print(f"project {args.project} ({built.character.skeleton.num_joints} joints, {built.features.size} features)")
    row(f"studio synthesize (x{args.calls}, best of {args.rounds})", synth)
    if peer is not None:
        row(f"fairmotion FK of one pose (x{args.calls})", peer)
        print(f"  studio synthesize / fairmotion FK: {np.median(synth) / np.median(peer):.2f}x "
              "(studio also does Eq. 2-3 and the leg IK)")
    else:
        print("  fairmotion not installed (pip install --no-deps fairmotion): no peer row")
    row(f"studio full step (x{args.steps})", steps, cpu)
    print(f"  its first pass, caches cold: median {np.median(cold):.3f} ms, p99 {np.percentile(cold, 99):.3f} ms, "
          f"max {cold.max():.2f} ms, {int((cold > 2.0).sum())} steps over 2 ms (a φ cell met first costs its "
          "duration, ActionModel.duration, here in the step; a live session works it out ahead, runtime.warming)")
    if peer is not None:
        print(f"  studio full step / fairmotion FK of one pose: {np.median(steps) / np.median(peer):.2f}x")
    if peer_steps is not None:
        row(f"peer {args.peer_tree.name} full step", peer_steps, peer_cpu)
        print(f"  studio full step / peer's: median {np.median(steps) / np.median(peer_steps):.2f}x, "
              f"p99 {np.percentile(steps, 99) / np.percentile(peer_steps, 99):.2f}x; CPU time median "
              f"{np.median(cpu) / np.median(peer_cpu):.2f}x, p99 {np.percentile(cpu, 99) / np.percentile(peer_cpu, 99):.2f}x; "
              f"per round {', '.join(f'{r:.2f}' for r in rounds_ratio)}, their median {np.median(rounds_ratio):.2f}x "
              f"(x{args.steps} each side, {args.peer_rounds} rounds)")
        fastest = [min(np.median(take[:, 0]) for take in side) for side in (ours, theirs)]
        print(f"  fastest round's median (the least interference): studio {fastest[0]:.3f} ms, peer {fastest[1]:.3f} ms, "
              f"{fastest[0] / fastest[1]:.2f}x")
    first, last = (np.median([np.median(take[part]) for take in takes]) for part in (slice(0, 1000), slice(-1000, None)))
    print(f"  step budget of a 120 Hz device frame: 8.33 ms, studio uses {np.median(steps) / 8.333:.1%}")
    print(f"  flat in take length: last 1000 / first 1000 steps = {last / first:.2f}x")
    checks = [
        ("synthesize median <= 0.5 ms", np.median(synth) <= TARGETS["synth_median"]),
        ("synthesize p99 <= 1 ms", np.percentile(synth, 99) <= TARGETS["synth_p99"]),
        ("step median <= 0.3 ms", np.median(steps) <= TARGETS["step_median"]),
        ("step p99 <= 1 ms", np.percentile(steps, 99) <= TARGETS["step_p99"]),
        ("step flat in take length (<= 1.25x)", last / first <= TARGETS["flat"]),
    ]
    for name, ok in checks:
        print(f"{'PASS' if ok else 'FAIL'}  {name}")
    return 0 if all(ok for _, ok in checks) else 1


if __name__ == "__main__":
    raise SystemExit(main())
