import warnings

import numpy as np
import pytest

from studio.motion import bvh

from conftest import all_bvh_files


@pytest.mark.parametrize("path", all_bvh_files(), ids=lambda p: p.name)
def test_every_shared_file_loads(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        motion = bvh.load(path)
    positions = motion.global_positions()
    assert positions.shape == (motion.num_frames, motion.skeleton.num_joints, 3)
    assert np.isfinite(positions).all()
    assert motion.frame_time > 0


def test_header_frame_count_mismatch_is_reported(data_dir):
    with pytest.warns(bvh.BVHWarning, match="declares 3069 frames but 3070 rows"):
        motion = bvh.load(data_dir / "other-skeletons" / "Boxing_Toes.bvh")
    assert motion.num_frames == 3070
    assert "3069" in motion.warnings[0]
