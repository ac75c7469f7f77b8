"""Load + global joint positions of a long BVH file: studio against bvhio, fairmotion and a numpy floor.

    .venv/bin/python benchmarks/bench_motion.py [--frames 100000] [--short-frames 4000] [--source FILE]

Builds a BVH file of --frames frames by tiling the MOTION rows of a real file (a Bandai walk by
default), and a --short-frames file the same way for the peers that cannot read the long one in
reasonable time. Each reader runs in its own subprocess, so its peak memory is its own; memory is
peak resident set size (getrusage ru_maxrss) less the resident size after the imports, i.e. what the
read and the forward kinematics cost, without the interpreter and libraries. Exits 1 when a target
fails. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import importlib.metadata
import importlib.util
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data"
DEFAULT_SOURCE = DATA / "bandai" / "walk" / "dataset-1_walk_normal_001.bvh"
CHECK_FRAMES = 1000  # frames whose positions every reader hands back for the agreement column
FAIRMOTION_INSTALL = ".venv/bin/pip install --no-deps fairmotion"
TARGETS = {"vs_bvhio": 10.0, "vs_fastest_peer": 2.0, "vs_floor": 1.5, "memory": 1.5}


# --- test files ---------------------------------------------------------------------------------

def tile_bvh(source: Path, frames: int, out: Path) -> None:
    """Write `source` with its MOTION rows repeated (in order, from the first) to `frames` rows."""
    lines = source.read_text(encoding="utf-8").splitlines()
    motion = next(i for i, line in enumerate(lines) if line.strip() == "MOTION")
    frame_time = lines[motion + 2]
    if not lines[motion + 1].startswith("Frames") or not frame_time.startswith("Frame Time"):
        raise SystemExit(f"{source}: expected 'Frames:' and 'Frame Time:' after MOTION")
    rows = [line for line in lines[motion + 3:] if line.strip()]
    whole, rest = divmod(frames, len(rows))
    block = "\n".join(rows) + "\n"
    with open(out, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(lines[: motion + 1]) + f"\nFrames: {frames}\n{frame_time}\n")
        for _ in range(whole):
            f.write(block)
        if rest:
            f.write("\n".join(rows[:rest]) + "\n")


# --- the numpy floor: one np.loadtxt over the rows, vectorised FK ------------------------------

def _floor_hierarchy(stream):
    """Minimal HIERARCHY scan: parents, offsets (J, 3), channels; leaves `stream` at the first row."""
    parents, offsets, channels, stack = [], [], [], []
    in_end_site = False
    for line in stream:
        tokens = line.split()
        if not tokens:
            continue
        word = tokens[0]
        if word in ("ROOT", "JOINT"):
            parents.append(stack[-1] if stack else -1)
            stack.append(len(parents) - 1)
        elif word == "End":
            in_end_site = True
        elif word == "OFFSET" and not in_end_site:
            offsets.append([float(v) for v in tokens[1:4]])
        elif word == "CHANNELS":
            channels.append(tokens[2:])
        elif word == "}":
            if in_end_site:
                in_end_site = False
            else:
                stack.pop()
        elif word.startswith("Frame") and line.split(":")[0].strip() == "Frame Time":
            break
    return np.asarray(parents), np.asarray(offsets, dtype=np.float64), channels


def _axis_matrices(axis: int, degrees: np.ndarray) -> np.ndarray:
    """(F,) degrees about axis 0/1/2 -> (F, 3, 3) rotation matrices."""
    radians = np.radians(degrees)
    c, s = np.cos(radians), np.sin(radians)
    i, j = (axis + 1) % 3, (axis + 2) % 3
    m = np.zeros((degrees.shape[0], 3, 3))
    m[:, axis, axis] = 1.0
    m[:, i, i] = c
    m[:, j, j] = c
    m[:, i, j] = -s
    m[:, j, i] = s
    return m


def floor_load(path: Path):
    """The hierarchy and the (F, C) rows, read by one np.loadtxt call."""
    with open(path, encoding="utf-8") as f:
        parents, offsets, channels = _floor_hierarchy(f)
        rows = np.loadtxt(f, dtype=np.float64, comments=None, ndmin=2)
    return parents, offsets, channels, rows


def floor_positions(loaded, block: int = 4096) -> np.ndarray:
    """(F, J, 3) world positions, chained over blocks of frames (that stay in cache)."""
    parents, offsets, channels, rows = loaded
    positions = np.empty((rows.shape[0], len(parents), 3))
    for start in range(0, rows.shape[0], block):
        positions[start:start + block] = _floor_chain(parents, offsets, channels, rows[start:start + block])
    return positions


def _floor_chain(parents, offsets, channels, rows) -> np.ndarray:
    """(F, J, 3) world positions of (F, C) rows: Euler products per joint, then the FK chain."""
    frames, joints = rows.shape[0], len(parents)
    positions = np.empty((frames, joints, 3))
    has_children = set(parents.tolist())
    world_rotations = {}
    column = 0
    for j in range(joints):
        translation = np.empty((frames, 3))
        translation[:] = offsets[j]
        rotation = None
        for name in channels[j]:
            axis = "XYZ".index(name[0])
            if name.endswith("position"):
                translation[:, axis] = rows[:, column]
            else:
                step = _axis_matrices(axis, rows[:, column])
                rotation = step if rotation is None else rotation @ step
            column += 1
        if rotation is None:
            rotation = np.broadcast_to(np.eye(3), (frames, 3, 3))
        p = parents[j]
        if p < 0:
            positions[:, j] = translation
            world = rotation
        else:
            parent = world_rotations[p]
            positions[:, j] = positions[:, p] + np.einsum("fab,fb->fa", parent, translation)
            world = parent @ rotation
        if j in has_children:
            world_rotations[j] = world
    return positions


# --- one reader in this process -----------------------------------------------------------------

def _studio():
    from studio.motion import bvh

    return lambda path: bvh.load(path), lambda motion: motion.global_positions()


def _bvhio():
    import bvhio

    def positions(root):
        joints = [joint for joint, _, _ in root.layout()]
        frames = len(root.Keyframes)
        out = np.empty((frames, len(joints), 3))
        for f in range(frames):
            root.loadPose(f)
            for k, joint in enumerate(joints):
                out[f, k] = tuple(joint.PositionWorld)
        return out

    return lambda path: bvhio.readAsHierarchy(str(path)), positions


def _fairmotion():
    from fairmotion.data import bvh as fairmotion_bvh

    return lambda path: fairmotion_bvh.load(str(path)), lambda motion: motion.positions(local=False)


def _floor():
    return floor_load, floor_positions


READERS = {"studio": _studio, "bvhio": _bvhio, "fairmotion": _fairmotion, "floor": _floor}


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def worker(reader: str, path: Path, repeat: int, check_out: Path) -> None:
    """Time one reader on one file (best of `repeat`), print a JSON line."""
    load, global_positions = READERS[reader]()
    base_rss = _rss_bytes()
    best = None
    for attempt in range(repeat):
        start = time.perf_counter()
        loaded = load(path)
        loaded_at = time.perf_counter()
        positions = global_positions(loaded)
        done = time.perf_counter()
        if best is None or done - start < best[0] + best[1]:
            best = (loaded_at - start, done - loaded_at)
        del loaded
        if attempt + 1 < repeat:
            del positions
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    np.save(check_out, np.asarray(positions[:CHECK_FRAMES], dtype=np.float64))
    print(json.dumps({
        "load_s": best[0], "positions_s": best[1], "frames": int(positions.shape[0]),
        "joints": int(positions.shape[1]), "peak_rss": peak, "base_rss": base_rss,
    }))


def run_worker(reader: str, path: Path, repeat: int, tmp: Path) -> dict | None:
    check = tmp / f"{reader}-{path.stem}.npy"
    cmd = [sys.executable, __file__, "--worker", reader, str(path), str(repeat), str(check)]
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=REPO)
    if done.returncode != 0:
        print(f"  {reader}: failed\n{done.stderr.strip()}", file=sys.stderr)
        return None
    result = json.loads(done.stdout.strip().splitlines()[-1])
    result["check"] = np.load(check)
    result["file_bytes"] = path.stat().st_size
    return result


def _fairmotion_installed() -> bool:
    return importlib.util.find_spec("fairmotion") is not None


def _version(distribution: str) -> str:
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return "?"


# --- report -------------------------------------------------------------------------------------

def _reference_bytes(result: dict, num_channels: int) -> int:
    """File text size + the decoded float arrays: rows (F, C) and positions (F, J, 3), float64."""
    frames = result["frames"]
    return result["file_bytes"] + 8 * frames * (num_channels + 3 * result["joints"])


def _verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000, help="frames of the long file")
    parser.add_argument("--short-frames", type=int, default=4000,
                        help="frames of the file for bvhio and fairmotion (they are slow and, bvhio, worse than linear)")
    parser.add_argument("--source", type=Path, default=DEFAULT_SOURCE, help="real BVH file whose rows are tiled")
    parser.add_argument("--repeat", type=int, default=2, help="runs of studio and the floor; the best is kept")
    args = parser.parse_args(argv)

    if not args.source.is_file():
        raise SystemExit(f"source file not found: {args.source}")
    with tempfile.TemporaryDirectory(prefix="bench_motion_") as tmp_name:
        tmp = Path(tmp_name)
        long_file, short_file = tmp / f"long_{args.frames}.bvh", tmp / f"short_{args.short_frames}.bvh"
        tile_bvh(args.source, args.frames, long_file)
        tile_bvh(args.source, args.short_frames, short_file)
        with open(long_file, encoding="utf-8") as f:
            num_channels = sum(len(c) for c in _floor_hierarchy(f)[2])

        print(f"source: {args.source.relative_to(REPO.parent) if args.source.is_relative_to(REPO.parent) else args.source}"
              f", rows tiled to {args.frames} frames ({long_file.stat().st_size / 1e6:.1f} MB) and "
              f"{args.short_frames} frames ({short_file.stat().st_size / 1e6:.1f} MB); {num_channels} channels")
        print(f"bvhio and fairmotion read the {args.short_frames}-frame file (about a millisecond a frame;"
              f" bvhio grows worse than linearly), so rates are compared per frame")
        print("memory: peak RSS (getrusage) of the reader's own subprocess, less its RSS after imports\n")

        plan = [("studio", long_file, args.repeat), ("floor", long_file, args.repeat),
                ("studio", short_file, 1), ("bvhio", short_file, 1)]
        missing_fairmotion = not _fairmotion_installed()
        if not missing_fairmotion:
            plan.append(("fairmotion", short_file, 1))
        results = {}
        for reader, path, repeat in plan:
            key = reader if path == long_file else f"{reader}@short"
            results[key] = run_worker(reader, path, repeat, tmp)

    if results.get("studio") is None:
        print("studio failed: no comparison possible", file=sys.stderr)
        return 1
    reference = results["studio"]["check"]
    header = (f"{'reader':<18}{'frames':>8}{'load s':>9}{'FK s':>8}{'total s':>9}{'frames/s':>11}"
              f"{'peak MB':>9}{'work MB':>9}{'mem ratio':>10}{'max |Δ| vs studio':>19}")
    print(header)
    print("-" * len(header))
    names = {"studio": "studio", "floor": "numpy floor", "studio@short": "studio",
             "bvhio@short": f"bvhio {_version('bvhio')}", "fairmotion@short": f"fairmotion {_version('fairmotion')}"}
    for key, result in results.items():
        if result is None:
            print(f"{names[key]:<18}  (failed, see above)")
            continue
        total = result["load_s"] + result["positions_s"]
        work = result["peak_rss"] - result["base_rss"]
        result["rate"] = result["frames"] / total
        result["work"] = work
        n = min(len(reference), len(result["check"]))
        delta = float(np.abs(result["check"][:n] - reference[:n]).max())
        print(f"{names[key]:<18}{result['frames']:>8}{result['load_s']:>9.2f}{result['positions_s']:>8.2f}"
              f"{total:>9.2f}{result['rate']:>11,.0f}{result['peak_rss'] / 2**20:>9.0f}{work / 2**20:>9.0f}"
              f"{work / _reference_bytes(result, num_channels):>10.2f}{delta:>19.2g}")
    print("mem ratio: work MB / (file text + rows (F, C) + positions (F, J, 3) as float64)")
    if missing_fairmotion:
        print(f"fairmotion: not installed, left out (install it with `{FAIRMOTION_INSTALL}`)")
    elif results.get("fairmotion@short") is not None:
        print("fairmotion adds position channels to OFFSET (studio, bvhio, Blender replace them); every "
              "Bandai joint repeats its offset in its position channels, hence its Δ")

    studio = results["studio"]
    print()
    failed = False

    def target(label: str, value: float, ok: bool, limit: str) -> None:
        nonlocal failed
        failed |= not ok
        print(f"{_verdict(ok)}  {label:<46}{value:>8.2f}x  (target {limit})")

    peers = {k: r for k, r in results.items() if k in ("bvhio@short", "fairmotion@short") and r}
    if "bvhio@short" in peers:
        target("studio vs bvhio, frames/s", studio["rate"] / peers["bvhio@short"]["rate"],
               studio["rate"] / peers["bvhio@short"]["rate"] >= TARGETS["vs_bvhio"], ">= 10x")
    if peers:
        fastest = max(peers, key=lambda k: peers[k]["rate"])
        ratio = studio["rate"] / peers[fastest]["rate"]
        target(f"studio vs fastest peer ({names[fastest]}), frames/s", ratio,
               ratio >= TARGETS["vs_fastest_peer"], ">= 2x")
    if results.get("floor"):
        ratio = results["floor"]["rate"] / studio["rate"]
        target("studio time vs numpy floor", ratio, ratio <= TARGETS["vs_floor"], "<= 1.5x")
    ratio = studio["work"] / _reference_bytes(studio, num_channels)
    target("studio memory vs file text + float arrays", ratio, ratio <= TARGETS["memory"], "<= 1.5x")
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "--worker":
        worker(sys.argv[2], Path(sys.argv[3]), int(sys.argv[4]), Path(sys.argv[5]))
    else:
        sys.exit(main())
