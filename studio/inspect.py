"""`studio inspect FILE.bvh [--json]`: what the studio reads in a motion file, before any authoring."""
from __future__ import annotations

import json
import sys
import warnings
from pathlib import Path

import numpy as np

from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.roles import ROLES, RoleError, detect_roles
from studio.motion.units import estimate_scale

ROLE_FRAMES = 200  # frames (evenly spread) that decide left/right where the names do not


def report(path: str | Path) -> dict:
    """Joints, timing, scale, roles and reader warnings of one BVH file, as plain JSON types."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)  # kept in motion.warnings, reported below
        motion = bvh.load(path)
    skeleton = motion.skeleton
    frames = np.linspace(0, motion.num_frames - 1, min(ROLE_FRAMES, motion.num_frames)).round().astype(int)
    sample = Motion(skeleton, motion.translations[frames], motion.euler[frames], motion.frame_time)
    positions = sample.global_positions() if motion.num_frames else None
    out = {
        "file": str(path),
        "frames": motion.num_frames,
        "frame_time": motion.frame_time,
        "fps": round(1.0 / motion.frame_time, 3),
        "duration_s": round(motion.num_frames * motion.frame_time, 3),
        "joints": [
            {"name": name, "parent": skeleton.names[p] if p >= 0 else None,
             "channels": list(skeleton.channels[j]), "rotation_order": skeleton.rotation_order(j)}
            for j, (name, p) in enumerate(zip(skeleton.names, skeleton.parents))
        ],
        "warnings": list(motion.warnings),
    }
    try:
        roles = detect_roles(skeleton, positions=positions)
    except RoleError as exc:
        found, error = exc.found, str(exc)
        scale = None
    else:
        found, error = roles.index, None
        scale = estimate_scale(skeleton, roles)
    out["roles"] = {r: skeleton.names[found[r]] for r in ROLES if r in found}
    out["missing_roles"] = [r for r in ROLES if r not in found]
    out["role_error"] = error
    out.update(
        unit=scale.unit if scale else None,
        metres_per_unit=scale.metres_per_unit if scale else None,
        height_units=round(scale.height_units, 3) if scale else None,
        height_m=round(scale.height_m, 3) if scale else None,
    )
    return out


def _text(info: dict) -> str:
    lines = [info["file"],
             f"  frames      {info['frames']}, frame time {info['frame_time']:g} s "
             f"({info['fps']:g} fps), {info['duration_s']:g} s"]
    if info["unit"]:
        lines.append(f"  height      {info['height_m']:.3f} m ({info['height_units']:g} file units; "
                     f"unit {info['unit']} = {info['metres_per_unit']:g} m)")
    else:
        lines.append("  height      unknown (needs the leg roles)")
    lines.append(f"  joints      {len(info['joints'])}")
    width = max(len(j["name"]) for j in info["joints"])
    for joint in info["joints"]:
        lines.append(f"    {joint['name']:<{width}}  parent {joint['parent'] or '-':<{width}}  "
                     f"{joint['rotation_order']}  {' '.join(joint['channels'])}")
    lines.append("  roles")
    lines.extend(f"    {role:<12} {name}" for role, name in info["roles"].items())
    lines.append(f"  missing     {', '.join(info['missing_roles']) or 'none'}")
    if info["role_error"]:
        lines.append(f"  role error  {info['role_error']}")
    lines.extend(f"  warning     {w}" for w in info["warnings"])
    return "\n".join(lines)


def run(path: str | Path, as_json: bool = False) -> int:
    """Print the report (text or JSON) on stdout; 2 with the reader's message on stderr for a bad file."""
    try:
        info = report(path)
    except bvh.BVHError as exc:
        print(f"studio inspect: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(info, indent=2) if as_json else _text(info))
    return 0
