"""`studio propose FILE.bvh... [--json]`: the examples and marks the studio proposes for motion files."""
from __future__ import annotations

import json
import math
import sys
import warnings
from pathlib import Path

from studio.model.character import character_of
from studio.model.proposals import MotionProposal, model_no_return, propose
from studio.motion import bvh
from studio.motion.roles import RoleError


def proposal_of(path: str | Path) -> MotionProposal:
    """Read a BVH file and propose its marks; raises BVHError or RoleError."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        motion = bvh.load(path)
    return propose(character_of(motion), motion)


def report(path: str | Path, proposal: MotionProposal) -> dict:
    """The proposal as plain JSON types, with the file and the time of no return of a model built
    from its examples."""
    out = {"file": str(path), **proposal.to_dict()}
    if proposal.examples:
        no_return = model_no_return(proposal.examples)
        out["no_return"] = {"value": no_return.value, "confidence": round(no_return.confidence, 2),
                            "reason": no_return.reason}
    return out


def _text(info: dict) -> str:
    fps = 1.0 / info["frame_time"]
    kind = info["kind"]
    lines = [f"{info['file']}: {info['frames']} frames at {fps:g} fps",
             f"  kind         {kind['value']} ({kind['confidence']:.2f}): {kind['reason']}"]
    if not info["examples"]:
        lines.append("  no examples proposed")
        return "\n".join(lines)
    lines.append(f"  {'example':<8} {'trim':<16} {'key':<12} {'base foot':<14} {'orientation':<14} moves body")
    for i, ex in enumerate(info["examples"], 1):
        start, stop = ex["trim"]["value"]
        cells = [f"[{start}, {stop})", f"{ex['key_frame']['value']}", ex["base_foot"]["value"],
                 f"{math.floor(ex['orientation']['value'] + 0.5)}°"]
        confidences = [ex[k]["confidence"] for k in ("trim", "key_frame", "base_foot", "orientation")]
        shown = [f"{c} ({p:.2f})" for c, p in zip(cells, confidences)]
        lines.append(f"  {i:<8} {shown[0]:<16} {shown[1]:<12} {shown[2]:<14} {shown[3]:<14} "
                     f"{'yes' if ex['moves_body'] else 'no'}")
        for name in ("trim", "key_frame", "base_foot", "orientation"):
            lines.append(f"  {'':<8}   {name.replace('_', ' ')}: {ex[name]['reason']}")
    no_return = info["no_return"]
    lines.append(f"  no return    {no_return['value']:.2f} ({no_return['confidence']:.2f}): {no_return['reason']}")
    return "\n".join(lines)


def run(paths: list[Path], as_json: bool = False) -> int:
    """Print the proposals of every file (text or a JSON list); 2 when a file cannot be read, after the others."""
    reports, failed = [], False
    for path in paths:
        try:
            info = report(path, proposal_of(path))
        except (bvh.BVHError, RoleError, OSError) as error:
            where = "" if isinstance(error, bvh.BVHError) else f"{path}: "  # a BVHError names its file
            print(f"studio propose: {where}{error}", file=sys.stderr)
            failed = True
            continue
        reports.append(info)
        if not as_json:
            print(_text(info))
    if as_json:
        print(json.dumps(reports, indent=2))
    return 2 if failed else 0
