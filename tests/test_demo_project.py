"""The demo project (projects/demo): it loads, its takes are the shared Bandai files unchanged, and
its marks hold up under forward kinematics."""
from __future__ import annotations

from collections import defaultdict
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from studio.motion import bvh
from studio.project import load_project

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"
GAITS = {"walk", "turn_left", "turn_right", "step_back", "run", "dash"}


@pytest.fixture(scope="module")
def project():
    return load_project(DEMO)


@pytest.fixture(scope="module")
def takes(project):
    """path -> (motion, world positions (F, J, 3) in cm), each take loaded once."""
    loaded = {}
    for clip in project.motions:
        if clip.path not in loaded:
            motion = bvh.load(project.path(clip.path))
            loaded[clip.path] = (motion, motion.global_positions())
    return loaded


def joint(motion, name: str) -> int:
    return motion.skeleton.names.index(name)


def yaw(v: np.ndarray) -> float:
    return float(np.degrees(np.arctan2(v[0], v[2])))


def facing(motion, p: np.ndarray) -> float:
    """Degrees: left x up of the hip line plus the shoulder line (the model's automatic facing)."""
    left = sum(p[joint(motion, f"{n}_L")] - p[joint(motion, f"{n}_R")] for n in ("UpperLeg", "UpperArm"))
    return yaw(np.cross(left, [0.0, 1.0, 0.0]))


def on_ground(motion, p: np.ndarray, frame: int, side: str) -> bool:
    """The ankle or the ball of the foot within 2.5 cm of its lowest height in the take."""
    return any(p[frame, joint(motion, j), 1] < p[:, joint(motion, j), 1].min() + 2.5
               for j in (f"Foot_{side}", f"Toes_{side}"))


def test_the_project_loads_with_its_character(project):
    assert project.character.scale == "cm"
    assert project.character.skeleton.startswith("motions/")
    assert project.motion_path(project.motions[0].id).is_file()
    assert len(project.action_models) >= 10
    assert project.performance.filter_window_ms == 50.0  # performance settings left at their defaults


def test_takes_are_byte_identical_copies_of_the_shared_data(project, data_dir):
    paths = {clip.path for clip in project.motions} | {project.character.skeleton}
    for path in paths:
        original = data_dir / "bandai" / Path(path).relative_to("motions")
        assert project.path(path).read_bytes() == original.read_bytes(), path
    licence = "CC-BY-NC-4.0_Bandai-Namco-Research-Motiondataset.txt"
    assert (DEMO / "LICENSES" / licence).read_bytes() == (data_dir / "LICENSES" / licence).read_bytes()
    readme = (DEMO / "README.md").read_text(encoding="utf-8")
    assert ("Bandai-Namco-Research-Motiondataset-1, © 2022 Bandai Namco Research Inc., licensed under CC BY-NC 4.0, "
            "https://github.com/BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset — files unmodified.") in readme


def test_every_take_loads_on_the_characters_skeleton_and_holds_its_marks(project, takes):
    character = bvh.load(project.path(project.character.skeleton)).skeleton
    for clip in project.motions:
        motion, _ = takes[clip.path]
        assert motion.skeleton.same_layout(character), clip.id
        start, stop = clip.trim
        assert 0 <= start < stop <= motion.num_frames, clip.id
        if clip.key_frame is not None:
            assert start <= clip.key_frame < stop, clip.id


def test_action_models_have_two_to_five_examples_with_one_base_foot(project):
    used = defaultdict(list)
    for model in project.action_models:
        clips = [project.motion(i) for i in model.examples]
        assert 2 <= len(clips) <= 5, model.name
        assert len({c.base_foot for c in clips}) == 1, model.name
        assert all(c.key_frame is not None for c in clips), model.name
        assert model.moves_body == (model.name in GAITS | {"kick"}), model.name
        t_key = np.mean([(c.key_frame - c.trim[0]) / (c.trim[1] - 1 - c.trim[0]) for c in clips])
        assert t_key < model.no_return <= 1, model.name  # no return only after the key pose
        for i in model.examples:
            used[i].append(model.name)
    assert all(len(models) == 1 for models in used.values()), used
    assert GAITS <= {m.name for m in project.action_models}


def test_punches_face_the_strike_not_the_hips(project, takes):
    """The manual orientation is where the fist goes at full extension, while the hips point
    elsewhere; the jab's base foot (right) stays put while the left foot steps in."""
    for name, side in (("jab", "L"), ("straight", "R")):
        for clip_id in project.action_model(name).examples:
            clip = project.motion(clip_id)
            motion, p = takes[clip.path]
            k = clip.key_frame
            hand = p[k, joint(motion, f"Hand_{side}")]
            arm = motion.skeleton.bone_lengths()[[joint(motion, f"LowerArm_{side}"), joint(motion, f"Hand_{side}")]].sum()
            assert np.linalg.norm(hand - p[k, joint(motion, f"UpperArm_{side}")]) > 0.97 * arm, clip_id
            strike = yaw(hand - p[k, joint(motion, f"UpperArm_{side}")])
            assert abs(strike - clip.orientation) < 1.0, clip_id
            hips = yaw(np.cross(p[k, joint(motion, "UpperLeg_L")] - p[k, joint(motion, "UpperLeg_R")], [0, 1, 0]))
            assert abs(hips - clip.orientation) > 15, clip_id
    for clip_id in project.action_model("jab").examples:
        clip = project.motion(clip_id)
        motion, p = takes[clip.path]
        a, b = clip.trim
        feet = {s: p[a:b, joint(motion, f"Foot_{s}")][:, [0, 2]] for s in "LR"}
        travel = {s: np.linalg.norm(x - x[0], axis=1).max() for s, x in feet.items()}  # cm from where it began
        assert travel["R"] < 10 < 20 < travel["L"], (clip_id, travel)


def test_gait_cycles_start_and_end_on_the_planted_base_foot(project, takes):
    for name in GAITS:
        for clip_id in project.action_model(name).examples:
            clip = project.motion(clip_id)
            motion, p = takes[clip.path]
            side = clip.base_foot[0].upper()
            for frame in (clip.trim[0], clip.trim[1] - 1):
                assert on_ground(motion, p, frame, side), (clip_id, frame)
    for clip_id in ("turn_left_1", "turn_right_1"):
        clip = project.motion(clip_id)
        motion, p = takes[clip.path]
        turn = facing(motion, p[clip.trim[1] - 1]) - facing(motion, p[clip.trim[0]])
        assert 80 < abs((turn + 180) % 360 - 180) < 110, (clip_id, turn)


def test_the_fifth_gait_takes_are_marked_but_left_out_of_their_models(project, takes):
    """With 4 examples each key pose is reproduced exactly (README); the 5th is there to try."""
    used = {i for m in project.action_models for i in m.examples} | {e.motion for e in project.pose_model.examples}
    spare = sorted(c.id for c in project.motions if c.id not in used)
    assert spare == ["back_angry", "dash_happy", "run_4"]
    for clip_id in spare:
        clip = project.motion(clip_id)
        motion, p = takes[clip.path]
        assert clip.base_foot == "left" and clip.trim[0] < clip.key_frame < clip.trim[1] - 1, clip_id
        for frame in (clip.trim[0], clip.trim[1] - 1):
            assert on_ground(motion, p, frame, "L"), (clip_id, frame)


def test_pose_examples_are_many_varied_and_standing(project, takes):
    examples = project.pose_model.examples
    assert len(examples) >= 12
    poses = []
    for example in examples:
        clip = project.motion(example.motion)
        motion, p = takes[clip.path]
        f = example.frame
        assert on_ground(motion, p, f, "L") and on_ground(motion, p, f, "R"), example
        heading = facing(motion, p[f]) if clip.orientation == "auto" else clip.orientation
        c, s = np.cos(np.radians(heading)), np.sin(np.radians(heading))
        to_local = np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])  # world -> facing +Z
        body = p[f, 1:] - p[f, joint(motion, "Hips")]  # the constant root joint left out
        poses.append(body @ to_local.T)
    spread = max(np.linalg.norm(a - b, axis=1).max() for a, b in combinations(poses, 2))
    assert spread > 30.0
    sources = {project.motion(e.motion).path for e in examples}
    assert len(sources) >= 10  # from many takes, not one idle stretch
