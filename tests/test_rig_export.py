"""Takes exported onto other rigs (model/rig_export.py, `studio perform --target`): the rig's joints,
channel orders and units; no bone changes length; the arms point as the take's; the feet at the
take's height, times the leg-length ratio, wherever the take's feet are planted."""
from __future__ import annotations

import functools
import json
import warnings

import numpy as np
import pytest

from studio.cli import main
from studio.model.rig_export import contacts, foot_heights, retarget_take, target_rig
from studio.motion import bvh
from studio.motion.retarget import map_roles
from studio.runtime.controls import read_controls_jsonl
from studio.runtime.performer import perform_controls

RIGS = ["cmu/jump/01_01.bvh", "cmu/walk/xia_neutral_01_000.bvh", "other-skeletons/cmu-3dsmax_131_03.bvh",
        "other-skeletons/Boxing_Toes.bvh", "other-skeletons/test_mocapbank.bvh", "other-skeletons/test_freebvh.bvh",
        "other-skeletons/AV_8Walk_Meredith_HVHA_Rep1.bvh"]
ARMS = [(f"{a}_{s}", f"{b}_{s}") for s in "lr" for a, b in (("clavicle", "upper_arm"), ("upper_arm", "forearm"),
                                                            ("forearm", "hand"))]
WALK = [{"dt": 1 / 60, "t": 0.0, "s": [0.5, 0.0]}] * 10 + [{"dt": 1 / 60, "t": 1.0, "s": [0.5, 0.0]}] * 120


def _controls(path):
    path.write_text("\n".join(json.dumps(s) for s in WALK) + "\n")
    return path


@pytest.fixture(scope="module")
def walk_take(small_built, tmp_path_factory):
    """A walk performed on the small project's Bandai character, at 30 fps."""
    path = _controls(tmp_path_factory.mktemp("walk") / "walk.jsonl")
    take = perform_controls(small_built.controller(), read_controls_jsonl(path, small_built.pose.k, 3))
    return take.to_motion(small_built.character, 30)


@functools.cache
def _rig(data_dir, name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        return target_rig(data_dir / name)


def _directions(positions, roles, bones):
    return {bone: (positions[:, roles[bone[1]]] - positions[:, roles[bone[0]]])
            / np.linalg.norm(positions[:, roles[bone[1]]] - positions[:, roles[bone[0]]], axis=-1, keepdims=True)
            for bone in bones if all(r in roles.index for r in bone)}


@pytest.mark.parametrize("name", RIGS)
def test_a_walk_on_every_rig_keeps_its_feet_on_the_floor(small_built, walk_take, data_dir, name):
    character, rig = small_built.character, _rig(data_dir, name)
    out = retarget_take(walk_take, character, rig)
    assert out.skeleton is rig.skeleton and out.num_frames == walk_take.num_frames
    assert out.frame_time == walk_take.frame_time
    planted = contacts(character, walk_take)
    assert planted.sum(axis=0).min() >= 10  # the walk's stance frames, each foot
    ratio = map_roles(character.rig, rig.rig).scale * rig.metres_per_unit / character.metres_per_unit
    take_feet = foot_heights(character, walk_take.global_positions() * character.metres_per_unit)
    positions = out.global_positions()
    rig_feet = foot_heights(rig, positions * rig.metres_per_unit)
    assert 100 * np.abs(rig_feet - ratio * take_feet)[planted].max() < 1.0  # cm
    parents = rig.skeleton.parents
    lengths = np.linalg.norm(positions[:, 1:] - positions[:, parents[1:]], axis=-1)
    mover = rig.skeleton.mover(rig.roles["pelvis"])
    still = [j - 1 for j in range(1, rig.skeleton.num_joints) if j != mover]
    np.testing.assert_allclose(lengths[:, still], np.broadcast_to(rig.skeleton.bone_lengths()[1:][still],
                                                                 lengths[:, still].shape), atol=1e-9)
    want = _directions(walk_take.global_positions(), character.roles, ARMS)
    got = _directions(positions, rig.roles, ARMS)
    for bone in want.keys() & got.keys():
        assert np.abs(np.sum(want[bone] * got[bone], axis=-1) - 1).max() < 1e-9, bone


def test_perform_writes_the_take_on_the_target_rig(small_project, data_dir, tmp_path):
    stream = _controls(tmp_path / "walk.jsonl")
    out, own = tmp_path / "walk_on_mixamo.bvh", tmp_path / "walk.bvh"
    target = data_dir / "other-skeletons/test_freebvh.bvh"
    assert main(["perform", str(small_project), "--input", str(stream), "--output", str(own)]) == 0
    assert main(["perform", str(small_project), "--input", str(stream), "--output", str(out),
                 "--target", str(target), "--fps", "24"]) == 0
    motion, rig = bvh.load(out), bvh.load(target)
    assert motion.skeleton.names == rig.skeleton.names and motion.skeleton.channels == rig.skeleton.channels
    np.testing.assert_allclose(motion.skeleton.offsets, rig.skeleton.offsets)  # in its units: centimetres
    duration = (bvh.load(own).num_frames - 1) / 30  # the same performance, at the project's 30 fps
    assert motion.frame_time == pytest.approx(1 / 24) and abs((motion.num_frames - 1) / 24 - duration) <= 1 / 24
    hips = motion.global_positions()[:, 0, 1]
    assert 80 < np.median(hips) < 110  # Mixamo's hips, in centimetres, about 0.95 m above the floor


def test_a_bad_target_is_a_clear_error(small_project, data_dir, tmp_path, capsys):
    stream = _controls(tmp_path / "walk.jsonl")
    lines = (data_dir / RIGS[0]).read_text().splitlines()
    lines[10] = "  OFFSET 1.0 two 3.0"
    bad = tmp_path / "bad.bvh"
    bad.write_text("\n".join(lines) + "\n")
    assert main(["perform", str(small_project), "--input", str(stream), "--output", str(tmp_path / "x.bvh"),
                 "--target", str(bad)]) == 1
    assert capsys.readouterr().err.startswith(f"studio perform: {bad}, line 11: ")
    assert not (tmp_path / "x.bvh").exists()
