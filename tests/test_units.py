"""Scale estimation: the unit of each skeleton family of ../shared/data, and a plausible stature."""
import warnings

import numpy as np
import pytest

from studio.motion import bvh
from studio.motion.roles import detect_roles
from studio.motion.units import KNOWN_UNITS, estimate_scale

# The units: Bandai is documented as cm, CMU/Xia as CMU units (data README). The 3dsMax release of
# CMU 131_03 has the same bone lengths as CMU 01_01 to within 10 % (shin 7.29 vs 7.16) and a pelvis
# 16.4 units above the ankles: 0.93 m in CMU units, 0.42 m in inches, so it is CMU units too.
# AV_8Walk's legs (32.3 units) make a 1.67 m person in inches, 0.66 m in cm. Mixamo, Boxing and
# MocapBank legs are 83-88 units: cm. The frames check each unit independently of the stature rule.
CASES = [
    ("bandai/walk/dataset-1_walk_normal_001.bvh", "cm", 1.631),
    ("bandai/walk/dataset-1_walk_tired_001.bvh", "cm", 1.631),
    ("cmu/jump/01_01.bvh", "cmu", 1.701),
    ("cmu/walk/xia_neutral_01_000.bvh", "cmu", 1.701),
    ("other-skeletons/cmu-3dsmax_131_03.bvh", "cmu", 1.632),
    ("other-skeletons/test_freebvh.bvh", "cm", 1.684),
    ("other-skeletons/Boxing_Toes.bvh", "cm", 1.744),
    ("other-skeletons/test_mocapbank.bvh", "cm", 1.779),
    ("other-skeletons/AV_8Walk_Meredith_HVHA_Rep1.bvh", "inch", 1.670),
]


def _load(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        return bvh.load(path)


@pytest.mark.parametrize("name, unit, height_m", CASES, ids=[c[0].split("/")[-1] for c in CASES])
def test_unit_and_stature(data_dir, name, unit, height_m):
    motion = _load(data_dir / name)
    roles = detect_roles(motion.skeleton)
    scale = estimate_scale(motion.skeleton, roles)
    assert scale.unit == unit
    assert scale.metres_per_unit == KNOWN_UNITS[unit]
    assert scale.height_m == pytest.approx(height_m, abs=0.001)
    assert 1.5 <= scale.height_m <= 1.95
    assert scale.height_m == pytest.approx(scale.height_units * scale.metres_per_unit)
    # independent of the stature rule: in these units the pelvis is a human 0.65-1.0 m above the ankles
    positions = motion.global_positions()[::5]
    ankles = np.minimum(positions[:, roles["ankle_l"], 1], positions[:, roles["ankle_r"], 1])
    pelvis_m = np.median(positions[:, roles["pelvis"], 1] - ankles) * scale.metres_per_unit
    assert 0.65 <= pelvis_m <= 1.0


def test_overrides(data_dir):
    skeleton = _load(data_dir / "other-skeletons" / "Boxing_Toes.bvh").skeleton
    roles = detect_roles(skeleton)
    estimated = estimate_scale(skeleton, roles)
    mm = estimate_scale(skeleton, roles, "mm")
    assert (mm.unit, mm.metres_per_unit) == ("mm", 0.001)
    assert mm.height_units == estimated.height_units and mm.height_m == pytest.approx(0.1744, abs=1e-4)
    assert estimate_scale(skeleton, roles, 0.0254).unit == "inch"
    custom = estimate_scale(skeleton, roles, 0.011)
    assert custom.unit == "custom" and custom.height_m == pytest.approx(1.919, abs=0.001)
    with pytest.raises(ValueError, match="known units are m, cm, mm, inch, cmu"):
        estimate_scale(skeleton, roles, "feet")
    with pytest.raises(ValueError, match="positive"):
        estimate_scale(skeleton, roles, -1.0)
