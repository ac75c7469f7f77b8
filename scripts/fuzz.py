"""Fuzz studio's readers: N mutated inputs per target, each checked by its oracle (tests/fuzzing/).

    .venv/bin/python scripts/fuzz.py [all|bvh|project|files|leap|osc|controller ...] [--cases 10000] [--seed 0]

Targets: `bvh` (mutated real BVH files: load, positions, save, read back), `project` (mutated
project.json files: load, save, read back, build), `files` (mutated controls files, hand streams
and Leap recordings: read, or the reader's error naming the file), `leap` and `osc` (mutated Leap WebSocket
messages and OSC datagrams between good frames, parsed, clocked and piped; then all of them
streamed live to a started device over loopback, whose counts must equal the offline ones),
`controller` (random steps with non-finite and extreme dt and controls). Case i uses
random.Random(seed + i), so `--seed S --cases 1` replays case S. Prints per target: tried, loaded,
typed errors (the reader's error, or the stream's count of a bad input), anything else (must be 0:
any other exception, a failed check, a case over --timeout seconds) and the time. A case in
"anything else" is written to --keep (default: fuzz-failures/) and the command exits 1.
Not part of the test suite (which runs a few hundred cases of each with hypothesis).
"""
from __future__ import annotations

import argparse
import random
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data"
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests"))

from fuzzing import LOADED, REFUSED  # noqa: E402
from fuzzing import bvh as fuzz_bvh  # noqa: E402
from fuzzing import controller as fuzz_controller  # noqa: E402
from fuzzing import devices as fuzz_devices  # noqa: E402
from fuzzing import files as fuzz_files  # noqa: E402
from fuzzing import project as fuzz_project  # noqa: E402


class CaseTimeout(Exception):
    pass


def _alarm(signum, frame):
    raise CaseTimeout("the case ran past --timeout")


def bvh_target(folder: Path):
    bases = fuzz_bvh.bases(DATA)

    def case(rng):
        data = fuzz_bvh.mutate(rng, rng.choice(bases))
        return data, lambda: fuzz_bvh.check(data, folder)

    return case


def project_target(folder: Path):
    bases = fuzz_project.bases(DATA, folder)

    def case(rng):
        raw = fuzz_project.mutate(rng, rng.choice(bases))
        return raw, lambda: fuzz_project.check(raw, folder)

    return case


def files_target(folder: Path):
    bases = fuzz_files.bases(DATA, folder)

    def case(rng):
        kind = rng.choice(fuzz_files.KINDS)
        data = fuzz_files.mutate(rng, bases[kind])
        return (kind, data), lambda: fuzz_files.check(kind, data, folder)

    return case


def stream_target(kind: str):
    bases = fuzz_devices.leap_bases(DATA) if kind == "leap" else fuzz_devices.glove_bases(DATA)
    mutate = fuzz_devices.mutate_leap if kind == "leap" else fuzz_devices.mutate_osc
    check = fuzz_devices.check_leap if kind == "leap" else fuzz_devices.check_osc

    def case(rng):
        at = rng.randrange(fuzz_devices.AROUND, len(bases) - fuzz_devices.AROUND)
        mutant = mutate(rng, bases[at])
        return mutant, lambda: check(mutant, bases, at)

    return case


def controller_target(folder: Path):
    from small_project import write_small_project
    from studio.project import load_project

    built = load_project(write_small_project(DATA, folder / "small")).build()
    controller, k = built.controller(), built.pose.k

    def case(rng):
        step = fuzz_controller.mutate(rng, k)
        return step, lambda: fuzz_controller.check(controller, k, *step)

    return case


def run_target(name: str, make_case, cases: int, seed: int, timeout: float, keep: Path) -> dict:
    counts = {LOADED: 0, REFUSED: 0, "else": 0}
    slowest, started, mutants = 0.0, time.perf_counter(), []
    for i in range(cases):
        rng = random.Random(seed + i)
        case_input, run = make_case(rng)
        if name in ("leap", "osc"):
            mutants.append(case_input)
        begun = time.perf_counter()
        signal.setitimer(signal.ITIMER_REAL, timeout)
        try:
            counts[run()] += 1
        except Exception:  # noqa: BLE001 - anything but the oracle's two outcomes is a finding
            counts["else"] += 1
            keep.mkdir(parents=True, exist_ok=True)
            report = traceback.format_exc().encode("utf-8", "backslashreplace").decode("utf-8")
            (keep / f"{name}-{seed + i}.txt").write_text(f"{case_input!r}\n\n{report}", errors="backslashreplace")
            print(f"  {name} case {seed + i}: {report.strip().splitlines()[-1][:200]}")
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
        slowest = max(slowest, time.perf_counter() - begun)
    result = {"tried": cases, **counts, "seconds": time.perf_counter() - started, "slowest": slowest}
    if mutants:
        result.update(_live(name, mutants))
    return result


def _live(name: str, mutants: list) -> dict:
    """All the target's mutants, each between two good frames, streamed to a started device."""
    import json

    started = time.perf_counter()
    if name == "leap":
        good = [json.dumps(f) for f in fuzz_devices.leap_bases(DATA)[:2]]
        live, offline, printed = fuzz_devices.live_leap([m for mutant in mutants for m in (good[0], mutant, good[1])])
    else:
        frames = fuzz_devices.glove_bases(DATA)
        good = fuzz_devices.osc_bundle(fuzz_devices.osc_frame(frames[0]))
        datagrams = [d for mutant in mutants for d in [good, *fuzz_devices.udp_sized(mutant)]]
        live, offline, printed = fuzz_devices.live_osc(datagrams)
    same = live == offline and not printed
    if not same:
        print(f"  {name} live: {live}\n  offline: {offline}\n  printed: {printed[:500]!r}")
    return {"live messages": live.messages, "live same": same, "live seconds": time.perf_counter() - started}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="*", default=["all"])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--timeout", type=float, default=30.0, help="seconds a case may take")
    parser.add_argument("--keep", type=Path, default=Path("fuzz-failures"))
    args = parser.parse_args()
    names = ["bvh", "project", "files", "leap", "osc", "controller"] if args.targets == ["all"] else args.targets
    signal.signal(signal.SIGALRM, _alarm)
    failed = False
    print(f"{'target':<11}{'tried':>7}{'loaded':>8}{'typed errors':>14}{'anything else':>15}{'seconds':>9}"
          f"{'slowest case':>14}  live stream")
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            folder = Path(tmp) / name
            folder.mkdir()
            make = {"bvh": bvh_target, "project": project_target, "files": files_target,
                    "controller": controller_target}.get(name)
            make_case = make(folder) if make else stream_target(name)
            r = run_target(name, make_case, args.cases, args.seed, args.timeout, args.keep)
            live = (f"  {r['live messages']} messages in {r['live seconds']:.1f} s, counts as offline: "
                    f"{'yes' if r['live same'] else 'NO'}") if "live same" in r else ""
            print(f"{name:<11}{r['tried']:>7}{r[LOADED]:>8}{r[REFUSED]:>14}{r['else']:>15}{r['seconds']:>9.1f}"
                  f"{r['slowest']:>13.2f}s{live}", flush=True)
            failed |= r["else"] > 0 or r.get("live same") is False
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
