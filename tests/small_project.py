"""A small real project written into a temporary folder: 12 Bandai standing poses, a jab model
(three left jabs of punch_normal_001) and a walk model (one stride of three walk takes)."""
from __future__ import annotations

import os
from pathlib import Path

from studio.project import ActionModelSpec, MotionClip, Project, save_project

POSES = [("pose/dataset-1_bow_normal_001.bvh", 137), ("pose/dataset-1_bow_active_001.bvh", 127),
         ("pose/dataset-1_bow_angry_001.bvh", 69), ("pose/dataset-1_bow_chimpira_001.bvh", 116),
         ("pose/dataset-1_bow_giant_001.bvh", 8), ("pose/dataset-1_bow_happy_001.bvh", 137),
         ("pose/dataset-1_bow_old_001.bvh", 171), ("pose/dataset-1_bow_sad_001.bvh", 194),
         ("pose/dataset-1_call_normal_001.bvh", 164), ("pose/dataset-1_bow_normal_001.bvh", 60),
         ("punch/dataset-1_punch_normal_001.bvh", 5), ("raise/dataset-2_raise-up-both-hands_normal_001.bvh", 30)]
JABS = [(11, 52, 30), (52, 94, 71), (94, 137, 114)]
WALKS = [("walk/dataset-1_walk_normal_001.bvh", 9, 42, 25), ("walk/dataset-1_walk_active_001.bvh", 9, 41, 25),
         ("walk/dataset-1_walk_masculinity_001.bvh", 13, 46, 30)]

TURNS = [("turn/dataset-2_walk-turn-right_normal_001.bvh", 100, 50),
         ("turn/dataset-2_walk-turn-right_normal_002.bvh", 135, 75),
         ("turn/dataset-2_walk-turn-right_normal_003.bvh", 150, 80)]


def write_small_project(data: Path, folder: Path) -> Path:
    bandai = data / "bandai"
    project = Project(folder=folder)
    project.character.scale = "cm"

    def add(clip_id, rel, trim, key=None, foot="left", orientation="auto"):
        path = os.path.relpath(bandai / rel, folder)
        project.add_motion(MotionClip(id=clip_id, path=path, trim=trim, key_frame=key, base_foot=foot,
                                      orientation=orientation))

    for i, (rel, frame) in enumerate(POSES):
        add(f"pose{i}", rel, (0, frame + 1))
        project.add_pose_example(f"pose{i}", frame)
    for i, (start, stop, key) in enumerate(JABS):
        add(f"jab{i}", "punch/dataset-1_punch_normal_001.bvh", (start, stop), key, "right", 0.0)
    project.add_action_model(ActionModelSpec(name="jab", examples=("jab0", "jab1", "jab2"), no_return=0.6,
                                             position=(-0.5, 0.0)))
    for i, (rel, start, stop, key) in enumerate(WALKS):
        add(f"walk{i}", rel, (start, stop), key)
    project.add_action_model(ActionModelSpec(name="walk", examples=("walk0", "walk1", "walk2"), no_return=0.3,
                                             moves_body=True, position=(0.5, 0.0)))
    for i, (rel, frames, key) in enumerate(TURNS):
        add(f"turn{i}", rel, (0, frames), key)
    project.add_action_model(ActionModelSpec(name="turn", examples=("turn0", "turn1", "turn2"), no_return=0.3,
                                             moves_body=True, position=(0.5, 0.8)))
    save_project(project)
    return folder
