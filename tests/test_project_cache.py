"""Derived-array cache: built once, reused while the motion bytes and settings match, rebuilt otherwise."""
import shutil

import numpy as np
import pytest

from studio.motion import bvh
from studio.project.cache import cache_key, load_or_build


@pytest.fixture
def motion_file(tmp_path, data_dir):
    path = tmp_path / "jab.bvh"
    shutil.copy(data_dir / "bandai" / "punch" / "dataset-1_punch_normal_001.bvh", path)
    return path


def test_arrays_are_built_once_and_rebuilt_when_stale(tmp_path, motion_file):
    cache = tmp_path / "project" / "cache"
    builds = []

    def build():
        motion = bvh.load(motion_file)
        builds.append(motion.num_frames)
        return {"positions": motion.global_positions()[::10], "frame_time": motion.frame_time}

    key = cache_key([motion_file], {"stride": 10})
    first = load_or_build(cache, "jab_positions", key, build)
    second = load_or_build(cache, "jab_positions", key, build)
    assert builds == [224]
    assert first["positions"].shape == (23, 22, 3) and first["frame_time"].shape == ()
    np.testing.assert_array_equal(first["positions"], second["positions"])
    assert sorted(second) == ["frame_time", "positions"]
    assert sorted(p.name for p in cache.iterdir()) == ["jab_positions.npz"]

    assert cache_key([motion_file], {"stride": 5}) != key  # other settings: another key, a rebuild
    load_or_build(cache, "jab_positions", cache_key([motion_file], {"stride": 5}), build)
    assert builds == [224, 224]

    with open(motion_file, "ab") as file:  # new bytes in the motion: the old key is stale
        file.write(b"\n")
    assert cache_key([motion_file], {"stride": 10}) != key
    load_or_build(cache, "jab_positions", cache_key([motion_file], {"stride": 10}), build)
    assert len(builds) == 3

    (cache / "jab_positions.npz").write_bytes(b"not a zip")  # a damaged entry is rebuilt
    load_or_build(cache, "jab_positions", cache_key([motion_file], {"stride": 10}), build)
    (cache / "jab_positions.npz").unlink()  # and so is a missing one
    load_or_build(cache, "jab_positions", cache_key([motion_file], {"stride": 10}), build)
    assert len(builds) == 5
    assert sorted(p.name for p in cache.iterdir()) == ["jab_positions.npz"]  # no temporaries left


def test_the_key_depends_on_order_and_setting_values_not_dict_order(motion_file, tmp_path):
    other = tmp_path / "other.bvh"
    other.write_bytes(motion_file.read_bytes()[:-1])
    assert cache_key([motion_file, other], {"a": 1, "b": 2}) == cache_key([motion_file, other], {"b": 2, "a": 1})
    assert cache_key([motion_file, other], {"a": 1}) != cache_key([other, motion_file], {"a": 1})
    assert len(cache_key([motion_file], {})) == 64


def test_bad_names_are_refused(tmp_path):
    with pytest.raises(ValueError, match="cache name"):
        load_or_build(tmp_path, "../escape", "k", dict)
    with pytest.raises(ValueError, match="reserved"):
        load_or_build(tmp_path, "x", "k", lambda: {"__cache_key__": np.zeros(1)})
