"""One real file of each skeleton family in ../shared/data, for the role and retargeting tests."""
from pathlib import Path

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
FILES = {
    "bandai": "bandai/walk/dataset-1_walk_normal_001.bvh",
    "bandai_moved_root": "bandai/walk/dataset-1_walk_tired_001.bvh",  # Hips OFFSET z = -452 cm
    "cmu": "cmu/jump/01_01.bvh",
    "xia": "cmu/walk/xia_neutral_01_000.bvh",
    "cmu_3dsmax": "other-skeletons/cmu-3dsmax_131_03.bvh",
    "boxing": "other-skeletons/Boxing_Toes.bvh",
    "mocapbank": "other-skeletons/test_mocapbank.bvh",
    "freebvh": "other-skeletons/test_freebvh.bvh",
    "av_walk": "other-skeletons/AV_8Walk_Meredith_HVHA_Rep1.bvh",
}
