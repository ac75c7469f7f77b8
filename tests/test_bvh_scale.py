"""Huge, deep and long-line BVH files (issue 12): reading and writing are iterative and linear, so a
20,000-level chain loads, writes and reads back (it took 2.9 s to read and `dumps` raised
RecursionError past 5,000 levels), and 20,000 closing braces on one line read like the same file
broken into lines."""
import numpy as np
from scipy.spatial.transform import Rotation

from studio.motion import bvh
from studio.motion.rotations import euler_to_matrix


def _chain(levels: int, sep: str = "\n") -> str:
    """A root and `levels` nested joints of one Z rotation each, unit bones along y, one frame
    whose angles are 0.001°·level; the End Site and the closing braces joined by `sep`."""
    parts = ["HIERARCHY", "ROOT r", "{", "OFFSET 0 0 0", "CHANNELS 3 Xposition Yposition Zposition"]
    for i in range(levels):
        parts += [f"JOINT j{i}", "{", "OFFSET 0 1 0", "CHANNELS 1 Zrotation"]
    tail = sep.join(["End Site", "{", "OFFSET 0 1 0", "}"] + ["}"] * (levels + 1))
    angles = " ".join(f"{0.001 * i:g}" for i in range(levels))
    return "\n".join(parts + [tail]) + f"\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 {angles}\n"


def test_a_20000_level_chain_loads_writes_and_reads_back(tmp_path):
    levels = 20_000
    (tmp_path / "deep.bvh").write_text(_chain(levels))
    motion = bvh.load(tmp_path / "deep.bvh")
    assert motion.skeleton.num_joints == levels + 1
    np.testing.assert_array_equal(motion.skeleton.parents, np.arange(-1, levels))
    bvh.save(motion, tmp_path / "again.bvh")
    again = bvh.load(tmp_path / "again.bvh")
    np.testing.assert_array_equal(again.skeleton.parents, motion.skeleton.parents)
    np.testing.assert_array_equal(again.euler, motion.euler)
    np.testing.assert_array_equal(again.skeleton.end_sites, [levels])
    # the last joint of a planar chain: the bone into joint k is turned by Σ_{i<k} 0.001°·i about
    # z (its ancestors' angles, the root's none), bones of length 1 along y
    turns = np.radians(np.concatenate([[0.0], np.cumsum(0.001 * np.arange(levels - 1))]))
    tip = np.array([-np.sin(turns).sum(), np.cos(turns).sum()])
    end = again.global_positions()[0, -1, :2]
    np.testing.assert_allclose(end, tip, rtol=1e-9)


def test_a_line_of_20000_tokens_reads_as_the_same_file_broken_into_lines(tmp_path):
    """Tokens were taken from the front of a list: quadratic in a line's length."""
    (tmp_path / "lines.bvh").write_text(_chain(20_000))
    (tmp_path / "one.bvh").write_text(_chain(20_000, sep=" "))
    lines, one = bvh.load(tmp_path / "lines.bvh"), bvh.load(tmp_path / "one.bvh")
    assert one.skeleton.names == lines.skeleton.names
    np.testing.assert_array_equal(one.euler, lines.euler)


def test_a_flat_skeleton_of_50000_joints_reads_in_linear_time(tmp_path):
    """Duplicate names were looked up in a list: quadratic in the joint count."""
    joints = 50_000
    text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
    text += "".join(f"JOINT j{i}\n{{\nOFFSET 1 0 0\nCHANNELS 0\n}}\n" for i in range(joints))
    (tmp_path / "flat.bvh").write_text(text + "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n")
    skeleton = bvh.load(tmp_path / "flat.bvh").skeleton
    assert skeleton.num_joints == joints + 1 and (skeleton.parents[1:] == 0).all()
    duplicate = text.replace("JOINT j49999\n", "JOINT j7\n") + "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n"
    (tmp_path / "twice.bvh").write_text(duplicate)
    try:
        bvh.load(tmp_path / "twice.bvh")
    except bvh.BVHError as err:
        assert err.line == 6 + 5 * 49_999 and "duplicate joint name 'j7'" in err.message
    else:
        raise AssertionError("a duplicate joint name loaded")


def test_any_finite_angle_is_a_rotation():
    """Scipy squares a rotation vector's angle: 1e160° gave NaN matrices (and NaN positions)."""
    angles = np.array([[[1e160, -3e300, 7.25], [720.5, -1e17, 1e308]]])
    got = euler_to_matrix(angles, ["ZXY", "XYZ"])
    assert np.isfinite(got).all()
    reduced = np.fmod(angles, 360.0)
    for j, order in enumerate(["ZXY", "XYZ"]):
        expected = Rotation.from_euler(order, reduced[0, j], degrees=True).as_matrix()
        np.testing.assert_allclose(got[0, j], expected, atol=1e-12)
    small = np.array([[[10.0, -20.0, 30.0]]])
    np.testing.assert_array_equal(euler_to_matrix(small, ["ZXY"]), euler_to_matrix(small + 0.0, ["ZXY"]))
