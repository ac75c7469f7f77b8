"""load -> save -> load reproduces every shared BVH file: layout, offsets, timing, channel values."""
import warnings

import numpy as np
import pytest

from studio.motion import bvh

from conftest import all_bvh_files


def _load(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)  # Boxing_Toes: 3069 declared, 3070 rows
        return bvh.load(path)


@pytest.mark.parametrize("path", all_bvh_files(), ids=lambda p: p.name)
def test_save_and_reload_reproduces_the_file(path, tmp_path):
    original = _load(path)
    out = tmp_path / path.name
    bvh.save(original, out)
    with warnings.catch_warnings():
        warnings.simplefilter("error", bvh.BVHWarning)  # the saved file must be clean
        again = bvh.load(out)
    a, b = original.skeleton, again.skeleton
    assert b.names == a.names
    np.testing.assert_array_equal(b.parents, a.parents)
    assert b.channels == a.channels
    assert again.rotation_orders == original.rotation_orders
    np.testing.assert_array_equal(b.end_sites, a.end_sites)
    np.testing.assert_allclose(b.offsets, a.offsets, rtol=0, atol=1e-6)
    np.testing.assert_allclose(b.end_offsets, a.end_offsets, rtol=0, atol=1e-6)
    assert again.frame_time == original.frame_time
    assert again.num_frames == original.num_frames
    np.testing.assert_allclose(again.translations, original.translations, rtol=0, atol=1e-6)
    np.testing.assert_allclose(again.euler, original.euler, rtol=0, atol=1e-6)


def test_saved_values_are_exact_for_file_precision(data_dir, tmp_path):
    """A value written with <= 9 significant digits comes back bit for bit."""
    original = _load(data_dir / "cmu" / "jump" / "xia_neutral_16_000.bvh")
    bvh.save(original, tmp_path / "a.bvh")
    again = bvh.load(tmp_path / "a.bvh")
    assert np.array_equal(again.euler, original.euler)
    assert np.array_equal(again.translations, original.translations)
