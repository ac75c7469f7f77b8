"""Importing motions (Qt-free): the skeleton check names every reason, clips get relative paths and
unique ids, the import is one undoable step, nothing changes on a refused file."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from studio.motion import bvh
from studio.project import Project, UndoStack, load_project, project_to_dict
from studio.project.build import clip_motion
from studio.project.fitting import BONE_TOLERANCE_M, skeleton_differences
from studio.project.importing import (
    import_command,
    import_motions,
    project_character,
    relocated_paths,
    unique_id,
)

KICK = "bandai/kick/dataset-1_kick_normal_001.bvh"
BOW = "bandai/pose/dataset-1_bow_normal_001.bvh"
CMU = "cmu/jump/01_01.bvh"


@pytest.fixture
def project(small_project):
    return load_project(small_project)


def _rewritten(data_dir: Path, tmp_path: Path, name: str, joint: str, factor: float = 1.0, shift=(0, 0, 0)) -> Path:
    """A short copy of the bow take with one joint's offset scaled by ``factor`` and moved by ``shift`` (cm)."""
    motion = bvh.load(data_dir / BOW).slice(0, 10)
    j = motion.skeleton.index(joint)
    offsets = motion.skeleton.offsets.copy()
    offsets[j] = offsets[j] * factor + shift
    translations = motion.translations.copy()
    translations[:, j] = translations[:, j] * factor + shift  # Bandai's position channels repeat the offsets
    motion = dataclasses.replace(motion, skeleton=dataclasses.replace(motion.skeleton, offsets=offsets),
                                 translations=translations)
    path = tmp_path / name
    bvh.save(motion, path)
    return path


def test_a_bandai_take_fits_and_gets_a_relative_path(project, data_dir):
    before = project_to_dict(project)
    result = import_motions(project, [data_dir / KICK])
    assert result.errors == [] and len(result.clips) == 1
    clip = result.clips[0]
    assert clip.id == "dataset-1_kick_normal_001" and clip.trim == (0, 358) and clip.key_frame is None
    assert not Path(clip.path).is_absolute()
    assert project.path(clip.path).resolve() == (data_dir / KICK).resolve()
    assert project_to_dict(project) == before  # checking adds nothing


def test_a_cmu_file_on_a_bandai_project_is_refused_for_its_body(project, data_dir):
    result = import_motions(project, [data_dir / CMU])
    assert result.clips == []
    [(path, reason)] = result.errors
    assert path == str(data_dir / CMU)
    assert reason == ("its body differs from the character's: the spine (Hips → Spine1) is 0.277 of the leg "
                      "length, the character's 0.309 (-10 %, more than 10 %)")
    [check] = result.checks
    assert check.clip is None and check.fit.mapping is not None and "LFingers" in check.joints


def test_a_longer_thigh_is_mapped_and_a_much_longer_one_refused(project, data_dir, tmp_path):
    long_thigh = _rewritten(data_dir, tmp_path, "long_thigh.bvh", "LowerLeg_L", factor=1.1)  # the knee's offset
    longer_thigh = _rewritten(data_dir, tmp_path, "longer_thigh.bvh", "LowerLeg_L", factor=1.3)
    moved_hips = _rewritten(data_dir, tmp_path, "moved_hips.bvh", "Hips", shift=(0, 7.0, 3.0))
    result = import_motions(project, [long_thigh, longer_thigh, moved_hips])
    assert [c.path.rsplit("/", 1)[-1] for c in result.clips] == ["long_thigh.bvh", "moved_hips.bvh"]
    mapped, refused, direct = result.checks
    skeleton = bvh.load(data_dir / BOW).skeleton
    thigh, shin = (np.linalg.norm(skeleton.offsets[skeleton.index(n)]) for n in ("LowerLeg_L", "Foot_L"))  # cm
    assert mapped.fit.mapping is not None and mapped.fit.own == [
        f"1 bone(s) differ by more than {100 * BONE_TOLERANCE_M:g} cm: "
        f"LowerLeg_L {1.1 * thigh:.1f} cm (character {thigh:.1f} cm)"]
    assert direct.fit.mapping is None and direct.fit.own == []
    # the thigh, 1.3 x as long, over the mean of both legs' thigh + shin
    ratio, ours = 1.3 * thigh / ((1.3 * thigh + shin + thigh + shin) / 2), thigh / (thigh + shin)
    assert refused.reason == (f"its body differs from the character's: the thigh l (UpperLeg_L → LowerLeg_L) is "
                              f"{ratio:.3f} of the leg length, the character's {ours:.3f} "
                              f"({100 * (ratio / ours - 1):+.0f} %, more than 10 %)")


def test_a_bone_within_the_tolerance_fits(project, data_dir, tmp_path):
    character = project_character(project)
    shin = character.skeleton.index("LowerLeg_L")
    length_m = character.skeleton.bone_lengths()[shin] * character.metres_per_unit
    factor = 1 + 0.5 * BONE_TOLERANCE_M / length_m  # half a tolerance longer
    path = _rewritten(data_dir, tmp_path, "slightly_long.bvh", "LowerLeg_L", factor=factor)
    assert skeleton_differences(character, bvh.load(path).skeleton) == []


def test_a_corrupted_file_names_its_line(project, data_dir, tmp_path):
    lines = (data_dir / BOW).read_text().splitlines()
    lines[40] = "    OFFSET 1.0 two 3.0"
    bad = tmp_path / "bad.bvh"
    bad.write_text("\n".join(lines) + "\n")
    result = import_motions(project, [bad])
    assert result.clips == []
    [(path, reason)] = result.errors
    assert path == str(bad) and reason.startswith("line 41: ")


def test_the_first_file_of_an_empty_project_defines_the_character(data_dir, tmp_path):
    project = Project(folder=tmp_path)
    result = import_motions(project, [data_dir / BOW, data_dir / CMU, data_dir / KICK])
    assert [c.id for c in result.clips] == ["dataset-1_bow_normal_001", "dataset-1_kick_normal_001"]
    assert [p for p, _ in result.errors] == [str(data_dir / CMU)]


def test_the_import_is_one_step_and_undo_removes_it(project, data_dir):
    before = project_to_dict(project)
    result = import_motions(project, [data_dir / KICK, data_dir / KICK])
    assert [c.id for c in result.clips] == ["dataset-1_kick_normal_001", "dataset-1_kick_normal_001_2"]
    stack = UndoStack()
    stack.push(import_command(project, result.clips))
    assert len(stack) == 1 and stack.undo_text() == "Import 2 motions"
    assert [c.id for c in project.motions[-2:]] == [c.id for c in result.clips]
    stack.undo()
    assert project_to_dict(project) == before
    stack.redo()
    assert len(project.motions) == len(before["motions"]) + 2


def test_copy_puts_the_file_in_motions_once(data_dir, tmp_path):
    project = Project(folder=tmp_path)
    first = import_motions(project, [data_dir / KICK], copy=True)
    again = import_motions(project, [data_dir / KICK], copy=True)
    assert first.clips[0].path == again.clips[0].path == "motions/dataset-1_kick_normal_001.bvh"
    assert (tmp_path / "motions").iterdir().__next__().read_bytes() == (data_dir / KICK).read_bytes()
    assert len(list((tmp_path / "motions").iterdir())) == 1


def test_unique_ids():
    assert unique_id("jab", ["walk"]) == "jab"
    assert unique_id("jab", ["jab", "jab_2"]) == "jab_3"
    assert unique_id("  ", []) == "motion"


def test_relocated_paths_point_at_the_same_files(project, tmp_path):
    skeleton, paths = relocated_paths(project, tmp_path / "elsewhere")
    assert skeleton is None
    for clip in project.motions:
        assert (tmp_path / "elsewhere" / paths[clip.id]).resolve() == project.motion_path(clip.id).resolve()


def test_a_skeleton_without_toes_is_refused_for_its_legs_not_its_toes(project, data_dir):
    [(_, reason)] = import_motions(project, [data_dir / "other-skeletons/test_mocapbank.bvh"]).errors
    assert "toes" not in reason
    assert [part.split(" (")[0] for part in reason.split("; ")] == [
        f"its body differs from the character's: the {bone}" for bone in ("thigh l", "thigh r", "shin l", "shin r")]
