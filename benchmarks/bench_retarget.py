"""Retargeting quality: Bandai takes exported onto every other rig of ../shared/data and back.

    .venv/bin/python benchmarks/bench_retarget.py [--takes FILE.bvh ...] [--no-blender]

Each take (default: three Bandai captures, a walk, a kick and a dash, played as takes on the
Bandai character) goes onto each rig as `studio perform --target RIG.bvh` writes it
(model/rig_export.py: role mapping, the rig's proportions, units and channel orders, the feet put
on the floor where the take's are planted), and the mapping is run back onto Bandai. Per rig, the
worst over the takes:

- round trip: the largest angle (degrees) between a role bone of the take and the same bone after
  the role mapping there and back (clavicle, upper arm, forearm, thigh, shin, foot, neck); target
  <= 2°. A bone one of the two rigs lacks is left out (AV_8Walk has no neck joint: its neck -> head
  is reported apart);
- the exported file: foot height at the take's planted frames, |rig - k · take| (cm, k the leg-length
  ratio), target <= 1 cm; the largest change of any bone's length (file units), target <= 1e-6;
  the legs' turn the feet's correction costs (median and max degrees, reported);
- Blender (Debian's `blender`, as the tests run it): the largest distance between Blender's joint
  positions and studio's reading of the exported file, at the first, middle and last frame of the
  shortest take, target <= 0.01 file units;
- the named peer: the same take with its local rotations copied joint for joint by role and no
  rest-pose correction (what a name-mapping BVH retargeter does): its largest role-bone angle against
  the take, beside studio's (0 by construction before the feet's correction).
Prints a table and PASS/FAIL per target; exits 1 when one fails. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DATA = REPO.parent / "shared" / "data"
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests"))

from studio.model.character import character_of  # noqa: E402
from studio.model.rig_export import contacts, foot_heights, retarget_take, target_rig  # noqa: E402
from studio.motion import bvh  # noqa: E402
from studio.motion.retarget import map_roles, retarget  # noqa: E402
from studio.motion.rotations import matrix_to_euler  # noqa: E402

TAKES = ["bandai/walk/dataset-1_walk_normal_001.bvh", "bandai/kick/dataset-1_kick_normal_001.bvh",
         "bandai/dash/dataset-1_dash_normal_001.bvh"]
RIGS = ["cmu/jump/01_01.bvh", "cmu/walk/xia_neutral_01_000.bvh", "other-skeletons/cmu-3dsmax_131_03.bvh",
        "other-skeletons/Boxing_Toes.bvh", "other-skeletons/test_mocapbank.bvh", "other-skeletons/test_freebvh.bvh",
        "other-skeletons/AV_8Walk_Meredith_HVHA_Rep1.bvh"]
BONES = [(f"{a}_{s}", f"{b}_{s}") for s in "lr" for a, b in (
    ("clavicle", "upper_arm"), ("upper_arm", "forearm"), ("forearm", "hand"), ("hip", "knee"), ("knee", "ankle"),
    ("ankle", "toes"))] + [("neck", "head")]
TARGETS = {"round_trip_deg": 2.0, "contact_cm": 1.0, "bone_change": 1e-6, "blender": 0.01}


def _load(path: Path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        return bvh.load(path)


def _directions(positions, roles, bones):
    out = {}
    for a, b in bones:
        if a in roles.index and b in roles.index and roles[a] != roles[b]:
            d = positions[:, roles[b]] - positions[:, roles[a]]
            out[(a, b)] = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return out


def _angle(u, v) -> np.ndarray:
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.sum(u * v, axis=-1)))


def _naive(take, mapping):
    """The peer: the take's local Euler angles copied onto the rig joint for joint by role."""
    target = mapping.target.skeleton
    local = np.broadcast_to(np.eye(3), (take.num_frames, target.num_joints, 3, 3)).copy()
    source_local = take.local_rotations()
    for s, t in mapping.pairs.values():
        local[:, t] = source_local[:, s]
    out = retarget(take, mapping)
    euler = matrix_to_euler(local, [target.rotation_order(j) for j in range(target.num_joints)])
    return type(out)(target, out.translations, euler, out.frame_time)


def _blender(paths, frames, folder) -> dict:
    from test_blender_export import SCRIPT

    (folder / "read.py").write_text(SCRIPT)
    subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                    str(folder / "read.py"), "--", str(folder / "out.json"), json.dumps(frames), *map(str, paths)],
                   check=True, capture_output=True, timeout=600)
    return json.loads((folder / "out.json").read_text())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--takes", nargs="+", type=Path, default=[DATA / t for t in TAKES])
    parser.add_argument("--no-blender", action="store_true", help="skip the Blender check")
    args = parser.parse_args()
    use_blender = not args.no_blender and shutil.which("blender") is not None
    takes = [(path, _load(path)) for path in args.takes]
    rows, exported = {}, []
    folder = Path(tempfile.mkdtemp(prefix="bench_retarget_"))
    seconds = frames_done = 0
    for rig_name in RIGS:
        rig = target_rig(DATA / rig_name)
        row = rows[rig_name] = {"round": 0.0, "neck": None, "contact": 0.0, "bones": 0.0, "legs": [], "naive": 0.0}
        for take_path, take in takes:
            character = character_of(take)
            mapping = map_roles(character.rig, rig.rig)
            start = time.perf_counter()
            out = retarget_take(take, character, rig)
            seconds += time.perf_counter() - start
            frames_done += take.num_frames
            path = folder / f"{take_path.stem}_on_{Path(rig_name).stem}.bvh"
            bvh.save(out, path)
            exported.append((rig_name, path))
            # round trip of the role mapping
            back = retarget(retarget(take, mapping), mapping.reversed())
            want = _directions(take.global_positions(), character.roles, BONES)
            got = _directions(back.global_positions(), character.roles, BONES)
            paired = [b for b in want if all(a in mapping.pairs for a in b)]
            for bone in paired:
                angle = float(_angle(want[bone], got[bone]).max())
                row["round"] = max(row["round"], angle)
            if "neck" not in mapping.pairs:
                row["neck"] = max(row["neck"] or 0.0, float(_angle(want[("neck", "head")], got[("neck", "head")]).max()))
            # the exported file
            planted = contacts(character, take)
            k = mapping.scale * rig.metres_per_unit / character.metres_per_unit
            take_feet = foot_heights(character, take.global_positions() * character.metres_per_unit)
            positions = out.global_positions()
            rig_feet = foot_heights(rig, positions * rig.metres_per_unit)
            row["contact"] = max(row["contact"], 100 * float(np.abs(rig_feet - k * take_feet)[planted].max()))
            parents, mover = rig.skeleton.parents, rig.skeleton.mover(rig.roles["pelvis"])
            still = [j for j in range(rig.skeleton.num_joints) if parents[j] >= 0 and j != mover]
            lengths = np.linalg.norm(positions[:, still] - positions[:, parents[still]], axis=-1)
            row["bones"] = max(row["bones"], float(np.abs(lengths - rig.skeleton.bone_lengths()[still]).max()))
            plain = retarget(take, mapping).global_positions()
            legs = [b for b in BONES if b[0].startswith(("hip", "knee"))]
            before, after = _directions(plain, rig.roles, legs), _directions(positions, rig.roles, legs)
            row["legs"].append(np.concatenate([_angle(before[b], after[b]) for b in before]))
            naive = _directions(_naive(take, mapping).global_positions(), rig.roles, BONES)
            row["naive"] = max(row["naive"], max(float(_angle(want[b], naive[b]).max()) for b in paired if b in naive))
    blender = {}
    if use_blender:
        shortest = min(take.num_frames for _, take in takes)
        frames = [0, shortest // 2, shortest - 1]
        seen = _blender([p for _, p in exported], frames, folder)
        for rig_name, path in exported:
            ours = bvh.load(path)
            positions = ours.global_positions()
            worst = max(float(np.abs(np.array([seen[str(path)][str(f)][n] for n in ours.skeleton.names])
                                     - positions[f]).max()) for f in frames)
            blender[rig_name] = max(blender.get(rig_name, 0.0), worst)
    shutil.rmtree(folder, ignore_errors=True)

    print(f"takes: {', '.join(p.name for p, _ in takes)} ({frames_done // len(RIGS)} frames each rig)")
    print(f"{'rig':34} {'round trip °':>12} {'feet cm':>8} {'bone Δ':>8} {'legs ° med/max':>15} "
          f"{'Blender':>8} {'peer °':>7}")
    for rig_name, row in rows.items():
        legs = np.concatenate(row["legs"])
        neck = f" (neck {row['neck']:.1f})" if row["neck"] is not None else ""
        print(f"{Path(rig_name).name:34} {row['round']:12.3f} {row['contact']:8.3f} {row['bones']:8.1e} "
              f"{np.median(legs):7.2f}/{legs.max():6.2f} "
              f"{blender.get(rig_name, float('nan')):8.1e} {row['naive']:7.1f}{neck}")
    print(f"studio retarget_take: {1000 * seconds / frames_done:.3f} ms per frame "
          f"({frames_done / seconds:,.0f} frames/s, feet included)")
    results = {"round_trip_deg": max(r["round"] for r in rows.values()),
               "contact_cm": max(r["contact"] for r in rows.values()),
               "bone_change": max(r["bones"] for r in rows.values())}
    if blender:
        results["blender"] = max(blender.values())
    else:
        print("Blender not found (or --no-blender): its check left out")
    failed = False
    for name, value in results.items():
        ok = value <= TARGETS[name]
        failed |= not ok
        print(f"{'PASS' if ok else 'FAIL'}  {name:16} {value:10.3g}  (target <= {TARGETS[name]:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
