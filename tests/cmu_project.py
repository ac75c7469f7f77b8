"""A project on the CMU skeleton from real capture the demo does not use: a walk model (one gait cycle
of each of the three Xia walks) and a jump model (the first three hops of CMU 01_01 and the hop of
CMU 131_03, a 3dsMax-named skeleton mapped onto the character by its roles), with ten standing
poses. The marks are those `studio propose` gives (split, accepted) on these files; 131_03's hop as
it was proposed before the proposer took that take for a reach (apex 812, as in shared/data's
README). 01_01 and 131_03 stand about 6.5 cm higher above their floor than the Xia retargets
(model.contacts.ground_height)."""
from __future__ import annotations

import os
from pathlib import Path

from studio.project import ActionModelSpec, MotionClip, Project, save_project

WALKS = [("walk/xia_neutral_01_000.bvh", (119, 276), 236, -96.3), ("walk/xia_sexy_01_000.bvh", (0, 258), 73, 82.6),
         ("walk/xia_strutting_01_000.bvh", (38, 180), 144, -95.6)]
HOPS = [("jump/01_01.bvh", (158, 307), 249, -3.2), ("jump/01_01.bvh", (358, 526), 445, -0.1),
        ("jump/01_01.bvh", (526, 681), 616, -1.7), ("../other-skeletons/cmu-3dsmax_131_03.bvh", (752, 934), 812, -27.4)]
POSES = [("punch/xia_depressed_18_000.bvh", 103), ("punch/xia_depressed_18_000.bvh", 2), ("jump/01_01.bvh", 136),
         ("jump/01_01.bvh", 1422), ("jump/01_01.bvh", 1664), ("jump/01_01.bvh", 1943), ("jump/01_01.bvh", 2118),
         ("../other-skeletons/cmu-3dsmax_131_03.bvh", 800), ("jump/xia_neutral_16_000.bvh", 3),
         ("jump/xia_neutral_16_000.bvh", 148)]


def write_cmu_project(data: Path, folder: Path) -> Path:
    """The project written into `folder` (its motions referenced in `data`/cmu); returns `folder`."""
    cmu, project = data / "cmu", Project(folder=folder)

    def add(clip_id, rel, trim, key=None, orientation="auto"):
        path = Path(os.path.relpath(cmu / rel, folder)).as_posix()
        project.add_motion(MotionClip(id=clip_id, path=path, trim=trim, key_frame=key, orientation=orientation))

    for name, marks, no_return, at in (("walk", WALKS, 0.66, (0.5, 0.0)), ("jump", HOPS, 0.3, (-0.5, 0.0))):
        ids = [f"{name}_{i + 1}" for i in range(len(marks))]
        for clip_id, mark in zip(ids, marks):
            add(clip_id, *mark)
        project.add_action_model(ActionModelSpec(name=name, examples=tuple(ids), no_return=no_return,
                                                 moves_body=True, position=at))
    for i, (rel, frame) in enumerate(POSES):
        add(f"pose_{i + 1}", rel, (frame, frame + 1))
        project.add_pose_example(f"pose_{i + 1}", frame)
    save_project(project)
    return folder
